//! Heat maps: a cell field on a structured (possibly stretched) grid drawn as
//! coloured cells, with a labelled colour bar on the right.

use crate::colormap::{ColorScale, Colormap};
use crate::font::FONT_FAMILY;
use crate::ticks::format_tick;
use crate::write::check_finite;
use crate::{Heatmap, HeatmapOptions, VizError};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Width of the colour-bar panel [pixels].
const BAR_PANEL: u32 = 170;
/// Pixels taken around the cell area: y-label area + margins, and x-label area + caption + margins.
const EXTRA_W: u32 = 80 + 30;
const EXTRA_H: u32 = 55 + 45 + 30;

/// A validated heat map: its colour scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prepared {
    /// The colour scale resolved against the data range.
    pub scale: ColorScale,
}

fn check_faces(what: &str, f: &[f64]) -> Result<(), VizError> {
    if f.len() < 2 {
        return Err(VizError::BadData(format!(
            "{what} needs at least two face coordinates, got {}",
            f.len()
        )));
    }
    check_finite(what, f)?;
    if let Some(j) = f.windows(2).position(|w| w[1] <= w[0]) {
        return Err(VizError::BadData(format!(
            "{what} must strictly increase: [{j}] = {} >= [{}] = {}",
            f[j],
            j + 1,
            f[j + 1]
        )));
    }
    Ok(())
}

impl Prepared {
    /// Validates `map` (increasing finite faces, `nx * nz` finite values) and
    /// resolves the colour map.
    pub fn new(map: &Heatmap, colormap: Colormap) -> Result<Self, VizError> {
        check_faces("x_faces", &map.x_faces)?;
        check_faces("z_faces", &map.z_faces)?;
        let (nx, nz) = (map.x_faces.len() - 1, map.z_faces.len() - 1);
        if map.values.len() != nx * nz {
            return Err(VizError::BadData(format!(
                "heat map '{}': {} values for a {nx}x{nz} grid (expected {})",
                map.title,
                map.values.len(),
                nx * nz
            )));
        }
        check_finite("values", &map.values)?;
        let lo = map.values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = map.values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(Self {
            scale: ColorScale::new(colormap, lo, hi),
        })
    }
}

/// The image size for `map` under `opts`: with `width == 0` the cells keep the
/// domain's aspect ratio.
pub fn image_size(map: &Heatmap, opts: &HeatmapOptions) -> (u32, u32) {
    if opts.width > 0 {
        return (opts.width, opts.height);
    }
    let span = |f: &[f64]| match (f.first(), f.last()) {
        (Some(a), Some(b)) if b > a => b - a,
        _ => 1.0,
    };
    let aspect = span(&map.x_faces) / span(&map.z_faces);
    let plot_h = opts.height.saturating_sub(EXTRA_H).max(50) as f64;
    let plot_w = (plot_h * aspect).clamp(220.0, 1400.0);
    (plot_w.round() as u32 + EXTRA_W + BAR_PANEL, opts.height)
}

/// Draws `map` on `root` (any plotters backend) with the colour scale of `prep`.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    map: &Heatmap,
    prep: &Prepared,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    // The title spans the whole image (cells and colour bar), not only the cells.
    let root = root
        .titled(&map.title, (FONT_FAMILY, 20))
        .map_err(|x| e(&x))?;
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w.saturating_sub(BAR_PANEL).max(1));
    let nx = map.x_faces.len() - 1;
    let (x0, x1) = (map.x_faces[0], map.x_faces[nx]);
    let nz = map.z_faces.len() - 1;
    let (z0, z1) = (map.z_faces[0], map.z_faces[nz]);
    let mut chart = ChartBuilder::on(&main)
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, z0..z1)
        .map_err(|x| e(&x))?;
    let scale = prep.scale;
    chart
        .draw_series((0..nz).flat_map(|k| {
            let (xf, zf, v) = (&map.x_faces, &map.z_faces, &map.values);
            (0..nx).map(move |i| {
                Rectangle::new(
                    [(xf[i], zf[k]), (xf[i + 1], zf[k + 1])],
                    scale.color(v[k * nx + i]).filled(),
                )
            })
        }))
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label.as_str())
        .y_desc(map.z_label.as_str())
        .x_labels(6)
        .y_labels(8)
        .x_label_formatter(&|v| format_tick(*v, x1 - x0))
        .y_label_formatter(&|v| format_tick(*v, z1 - z0))
        .label_style((FONT_FAMILY, 14))
        .axis_desc_style((FONT_FAMILY, 16))
        .draw()
        .map_err(|x| e(&x))?;

    // Colour bar: 256 bands over [min, max], ticks on the right.
    let (vmin, vmax) = (scale.min, scale.max);
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(15)
        .margin_bottom(70)
        .margin_left(30)
        .margin_right(5)
        .set_label_area_size(LabelAreaPosition::Right, 80)
        .build_cartesian_2d(0.0..1.0, vmin..vmax)
        .map_err(|x| e(&x))?;
    let bands = 256;
    cb.draw_series((0..bands).map(|j| {
        let a = vmin + (vmax - vmin) * j as f64 / bands as f64;
        let b = vmin + (vmax - vmin) * (j + 1) as f64 / bands as f64;
        Rectangle::new([(0.0, a), (1.0, b)], scale.color(0.5 * (a + b)).filled())
    }))
    .map_err(|x| e(&x))?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(7)
        .y_label_formatter(&|v| format_tick(*v, vmax - vmin))
        .y_desc(map.value_label.as_str())
        .label_style((FONT_FAMILY, 14))
        .axis_desc_style((FONT_FAMILY, 16))
        .draw()
        .map_err(|x| e(&x))?;
    Ok(())
}
