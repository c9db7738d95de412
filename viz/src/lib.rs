//! PNG plots (plotters, bitmap backend, embedded font: no system font needed).
//!
//! Three kinds: [`XyPlot`] (lines and/or points with optional error bars, optional
//! log axes), [`XyPanels`] (x-y plots stacked one above the other, e.g. one
//! per physical unit, so that no axis mixes units) and [`Heatmap`] (a cell field on a structured grid with a labelled
//! colour bar). Inputs are validated first (lengths, finite values, empty data:
//! [`VizError::BadData`]); the PNG is drawn into a temporary file beside the
//! target and renamed into place, so a failed plot never leaves a corrupt PNG.
//!
//! - [`font`]: the embedded DejaVu Sans, registered once with plotters.
//! - [`colormap`]: viridis (sequential) and cool-warm (diverging, for signed data).
//! - [`xy`], [`panels`] and [`heatmap`]: drawing, generic over the plotters backend.

pub mod colormap;
pub mod font;
pub mod heatmap;
pub mod panels;
pub mod ticks;
mod write;
pub mod xy;

pub use colormap::{ColorScale, Colormap};

use std::path::Path;
use thiserror::Error;

/// Plotting errors.
#[derive(Debug, Error)]
pub enum VizError {
    /// The data cannot be plotted (empty, mismatched lengths, non-finite).
    #[error("cannot plot: {0}")]
    BadData(String),
    /// Drawing or writing the PNG failed.
    #[error("writing plot {path}: {reason}")]
    Write { path: String, reason: String },
}

impl From<atomic_write::AtomicError> for VizError {
    fn from(e: atomic_write::AtomicError) -> Self {
        VizError::Write {
            path: e.path.display().to_string(),
            reason: e.source.to_string(),
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    Line,
    Points,
    LineAndPoints,
}

/// One data series.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Half-widths of vertical error bars, same length as `y`.
    pub y_err: Option<Vec<f64>>,
    pub style: SeriesStyle,
}

/// An x-y plot.
#[derive(Debug, Clone, Default)]
pub struct XyPlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub log_x: bool,
    pub log_y: bool,
}

/// x-y plots stacked top to bottom under one title, each with its own y axis
/// (and label with its unit): the way to show quantities of different units
/// against one x without flattening all but the largest.
#[derive(Debug, Clone, Default)]
pub struct XyPanels {
    pub title: String,
    pub panels: Vec<XyPlot>,
}

/// A cell field on a structured grid, drawn as coloured cells with a colour bar.
#[derive(Debug, Clone)]
pub struct Heatmap {
    pub title: String,
    pub x_label: String,
    pub z_label: String,
    /// Label of the colour bar, with the unit, e.g. "phi [V]".
    pub value_label: String,
    /// Face coordinates along x (length nx + 1) and z (length nz + 1).
    pub x_faces: Vec<f64>,
    pub z_faces: Vec<f64>,
    /// Row-major values (`i` fastest), length nx * nz.
    pub values: Vec<f64>,
}

/// Image size of an x-y plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct XyOptions {
    /// Width [pixels].
    pub width: u32,
    /// Height [pixels].
    pub height: u32,
}

impl Default for XyOptions {
    fn default() -> Self {
        Self {
            width: 900,
            height: 600,
        }
    }
}

/// Image size and colour map of a heat map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatmapOptions {
    /// Width [pixels]; 0 chooses it from `height` so that the cells keep the
    /// domain's aspect ratio (within 220..1400 pixels for the plot area).
    pub width: u32,
    /// Height [pixels].
    pub height: u32,
    /// Colour map ([`Colormap::Auto`]: diverging about 0 for signed data).
    pub colormap: Colormap,
}

impl Default for HeatmapOptions {
    fn default() -> Self {
        Self {
            width: 0,
            height: 800,
            colormap: Colormap::Auto,
        }
    }
}

/// Writes an x-y plot to `path` (PNG) with the default size ([`XyOptions`]).
pub fn write_xy_png(path: &Path, plot: &XyPlot) -> Result<(), VizError> {
    write_xy_png_with(path, plot, &XyOptions::default())
}

/// Writes an x-y plot to `path` (PNG) with the given size.
pub fn write_xy_png_with(path: &Path, plot: &XyPlot, opts: &XyOptions) -> Result<(), VizError> {
    let prepared = xy::Prepared::new(plot)?;
    let size = write::checked_size(opts.width, opts.height)?;
    write::atomic_png(path, size, |root| xy::draw(root, plot, &prepared))
}

/// Writes stacked panels to `path` (PNG): `opts.width` wide, each panel
/// [`panels::PANEL_HEIGHT`] pixels high (less when many panels would pass
/// the largest image, never under [`panels::MIN_PANEL_HEIGHT`]).
pub fn write_xy_panels_png(
    path: &Path,
    panels: &XyPanels,
    opts: &XyOptions,
) -> Result<(), VizError> {
    let prepared = panels::Prepared::new(panels)?;
    let size = write::checked_size(opts.width, panels::image_height(panels.panels.len()))?;
    write::atomic_png(path, size, |root| panels::draw(root, panels, &prepared))
}

/// Writes a heat map with colour bar to `path` (PNG) with the default options
/// ([`HeatmapOptions`]: aspect-preserving size, automatic colour map).
pub fn write_heatmap_png(path: &Path, map: &Heatmap) -> Result<(), VizError> {
    write_heatmap_png_with(path, map, &HeatmapOptions::default())
}

/// Writes a heat map with colour bar to `path` (PNG) with the given options.
pub fn write_heatmap_png_with(
    path: &Path,
    map: &Heatmap,
    opts: &HeatmapOptions,
) -> Result<(), VizError> {
    let prepared = heatmap::Prepared::new(map, opts.colormap)?;
    let (w, h) = heatmap::image_size(map, opts);
    let size = write::checked_size(w, h)?;
    write::atomic_png(path, size, |root| heatmap::draw(root, map, &prepared))
}

/// Writes an animated GIF of heat maps (one frame each, in order) to `path`,
/// all on one colour scale (the range over every frame), `delay_cs`
/// hundredths of a second per frame, looping. Each frame is drawn as
/// [`write_heatmap_png_with`] draws it (cells, title, colour bar), at the
/// size of the first frame under `opts`. Written to a temporary file and
/// renamed: on error `path` is untouched.
pub fn write_heatmap_gif(
    path: &Path,
    frames: &[Heatmap],
    opts: &HeatmapOptions,
    delay_cs: u16,
) -> Result<(), VizError> {
    let first = frames
        .first()
        .ok_or_else(|| VizError::BadData("an animation needs at least one frame".into()))?;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for f in frames {
        heatmap::Prepared::new(f, opts.colormap)?;
        lo = f.values.iter().copied().fold(lo, f64::min);
        hi = f.values.iter().copied().fold(hi, f64::max);
    }
    let prepared = heatmap::Prepared {
        scale: colormap::ColorScale::new(opts.colormap, lo, hi),
    };
    let (w, h) = heatmap::image_size(first, opts);
    let (w, h) = write::checked_size(w, h)?;
    if w > u16::MAX as u32 || h > u16::MAX as u32 {
        return Err(VizError::BadData(format!(
            "GIF frames are at most 65535 pixels, got {w}x{h}"
        )));
    }
    font::ensure_font()?;
    let write_err = |reason: String| VizError::Write {
        path: path.display().to_string(),
        reason,
    };
    atomic_write::write_via_temporary(path, |tmp| {
        let encode = || -> Result<(), String> {
            let file = std::fs::File::create(tmp).map_err(|e| e.to_string())?;
            let mut enc = gif::Encoder::new(std::io::BufWriter::new(file), w as u16, h as u16, &[])
                .map_err(|e| e.to_string())?;
            enc.set_repeat(gif::Repeat::Infinite)
                .map_err(|e| e.to_string())?;
            let mut buf = vec![0u8; (w * h * 3) as usize];
            for f in frames {
                {
                    use plotters::prelude::IntoDrawingArea;
                    let root = plotters::prelude::BitMapBackend::with_buffer(&mut buf, (w, h))
                        .into_drawing_area();
                    heatmap::draw(&root, f, &prepared)?;
                    root.present().map_err(|e| e.to_string())?;
                }
                let mut frame = gif::Frame::from_rgb_speed(w as u16, h as u16, &buf, 10);
                frame.delay = delay_cs;
                enc.write_frame(&frame).map_err(|e| e.to_string())?;
            }
            let mut out = enc.into_inner().map_err(|e| e.to_string())?;
            std::io::Write::flush(&mut out).map_err(|e| e.to_string())?;
            Ok(())
        };
        encode().map_err(write_err)
    })
}

#[cfg(test)]
mod tests;
