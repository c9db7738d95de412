//! x-y plots: lines, points, vertical error bars, legend, optional log axes.

use crate::font::FONT_FAMILY;
use crate::ticks::format_tick;
use crate::write::check_finite;
use crate::{SeriesStyle, VizError, XyPlot};
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Series colours (the "tab10" qualitative palette).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour of series `j`.
pub fn series_color(j: usize) -> RGBColor {
    PALETTE[j % PALETTE.len()]
}

/// Validated axis ranges of a plot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prepared {
    /// x axis range (data units).
    pub x: (f64, f64),
    /// y axis range (data units).
    pub y: (f64, f64),
}

fn padded(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = if b - a > 1e-12 { 0.05 * (b - a) } else { 0.5 };
        (10f64.powf(a - pad), 10f64.powf(b + pad))
    } else {
        let span = hi - lo;
        let pad = if span > 1e-300 && span > 1e-12 * hi.abs().max(lo.abs()) {
            0.05 * span
        } else if lo != 0.0 {
            0.1 * lo.abs()
        } else {
            1.0
        };
        (lo - pad, hi + pad)
    }
}

impl Prepared {
    /// Validates `plot` (at least one non-empty series, equal lengths, finite
    /// values, non-negative error bars, positive values on log axes) and
    /// computes padded axis ranges.
    pub fn new(plot: &XyPlot) -> Result<Self, VizError> {
        if plot.series.is_empty() {
            return Err(VizError::BadData(format!(
                "plot '{}' has no series",
                plot.title
            )));
        }
        let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &plot.series {
            let name = format!("series '{}'", s.label);
            if s.x.is_empty() {
                return Err(VizError::BadData(format!("{name} is empty")));
            }
            if s.x.len() != s.y.len() {
                return Err(VizError::BadData(format!(
                    "{name}: x has {} values but y has {}",
                    s.x.len(),
                    s.y.len()
                )));
            }
            check_finite(&format!("{name} x"), &s.x)?;
            check_finite(&format!("{name} y"), &s.y)?;
            if plot.log_x {
                if let Some(v) = s.x.iter().find(|v| **v <= 0.0) {
                    return Err(VizError::BadData(format!(
                        "{name}: x = {v} cannot go on a log axis"
                    )));
                }
            }
            if plot.log_y {
                if let Some(v) = s.y.iter().find(|v| **v <= 0.0) {
                    return Err(VizError::BadData(format!(
                        "{name}: y = {v} cannot go on a log axis"
                    )));
                }
            }
            for (&x, &y) in s.x.iter().zip(&s.y) {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
            if let Some(err) = &s.y_err {
                if err.len() != s.y.len() {
                    return Err(VizError::BadData(format!(
                        "{name}: y_err has {} values but y has {}",
                        err.len(),
                        s.y.len()
                    )));
                }
                check_finite(&format!("{name} y_err"), err)?;
                if let Some(e) = err.iter().find(|e| **e < 0.0) {
                    return Err(VizError::BadData(format!(
                        "{name}: error bar half-width {e} is negative"
                    )));
                }
                for (&y, &e) in s.y.iter().zip(err) {
                    y1 = y1.max(y + e);
                    // On a log axis a bar reaching <= 0 is clipped at the lowest value.
                    if !plot.log_y || y - e > 0.0 {
                        y0 = y0.min(y - e);
                    }
                }
            }
        }
        Ok(Self {
            x: padded(x0, x1, plot.log_x),
            y: padded(y0, y1, plot.log_y),
        })
    }
}

/// Draws `plot` on `root` (any plotters backend) with the ranges of `prep`.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &XyPlot,
    prep: &Prepared,
) -> Result<(), String> {
    let (x, y) = (prep.x.0..prep.x.1, prep.y.0..prep.y.1);
    match (plot.log_x, plot.log_y) {
        (false, false) => draw_in(root, plot, prep, x, y),
        (true, false) => draw_in(root, plot, prep, x.log_scale(), y),
        (false, true) => draw_in(root, plot, prep, x, y.log_scale()),
        (true, true) => draw_in(root, plot, prep, x.log_scale(), y.log_scale()),
    }
}

fn draw_in<DB, XR, YR>(
    root: &DrawingArea<DB, Shift>,
    plot: &XyPlot,
    prep: &Prepared,
    x_range: XR,
    y_range: YR,
) -> Result<(), String>
where
    DB: DrawingBackend,
    XR: AsRangedCoord<Value = f64>,
    YR: AsRangedCoord<Value = f64>,
    XR::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    YR::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let (x_span, y_span) = (prep.x.1 - prep.x.0, prep.y.1 - prep.y.0);
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let mut builder = ChartBuilder::on(root);
    // An untitled plot (a panel under a shared title) gives the space to the data.
    if !plot.title.is_empty() {
        builder.caption(&plot.title, (FONT_FAMILY, 24));
    }
    let mut chart = builder
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x_range, y_range)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc(plot.x_label.as_str())
        .y_desc(plot.y_label.as_str())
        .label_style((FONT_FAMILY, 15))
        .axis_desc_style((FONT_FAMILY, 17))
        .light_line_style(RGBColor(235, 235, 235))
        .x_label_formatter(&|v| format_tick(*v, x_span))
        .y_label_formatter(&|v| format_tick(*v, y_span))
        .draw()
        .map_err(|x| e(&x))?;
    let y_floor = prep.y.0;
    let mut any_label = false;
    for (j, s) in plot.series.iter().enumerate() {
        let color = series_color(j);
        let line_style = color.stroke_width(2);
        let pts: Vec<(f64, f64)> = s.x.iter().copied().zip(s.y.iter().copied()).collect();
        let lines = matches!(s.style, SeriesStyle::Line | SeriesStyle::LineAndPoints);
        let points = matches!(s.style, SeriesStyle::Points | SeriesStyle::LineAndPoints);
        let labelled = !s.label.is_empty();
        any_label |= labelled;
        if lines {
            let ann = chart
                .draw_series(LineSeries::new(pts.iter().copied(), line_style))
                .map_err(|x| e(&x))?;
            if labelled {
                ann.label(s.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
        }
        if points {
            let ann = chart
                .draw_series(
                    pts.iter()
                        .map(|&(x, y)| Circle::new((x, y), 4, color.filled())),
                )
                .map_err(|x| e(&x))?;
            if labelled && !lines {
                ann.label(s.label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, color.filled()));
            }
        }
        if let Some(err) = &s.y_err {
            // Vertical bar from y - d to y + d with 8-pixel caps (plotters'
            // ErrorBar needs a feature we do not build).
            let bar_style = color.stroke_width(1);
            let bars: Vec<(f64, f64, f64)> = pts
                .iter()
                .zip(err)
                .map(|(&(x, y), &d)| {
                    let lo = if plot.log_y && y - d <= 0.0 {
                        y_floor
                    } else {
                        y - d
                    };
                    (x, lo, y + d)
                })
                .collect();
            chart
                .draw_series(
                    bars.iter()
                        .map(|&(x, lo, hi)| PathElement::new(vec![(x, lo), (x, hi)], bar_style)),
                )
                .map_err(|x| e(&x))?;
            chart
                .draw_series(bars.iter().flat_map(|&(x, lo, hi)| {
                    [lo, hi].map(|yc| {
                        EmptyElement::at((x, yc))
                            + PathElement::new(vec![(-4, 0), (4, 0)], bar_style)
                    })
                }))
                .map_err(|x| e(&x))?;
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .label_font((FONT_FAMILY, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|x| e(&x))?;
    }
    Ok(())
}
