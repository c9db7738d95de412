//! PNG plots (plotters, bitmap backend, embedded font: no system font needed).
//!
//! Two kinds: [`XyPlot`] (lines and/or points with optional error bars) and
//! [`Heatmap`] (a cell field on a structured grid with a colour bar).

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

/// Writes an x-y plot to `path` (PNG).
pub fn write_xy_png(_path: &Path, _plot: &XyPlot) -> Result<(), VizError> {
    Err(VizError::BadData("not implemented yet".into()))
}

/// Writes a heat map with colour bar to `path` (PNG).
pub fn write_heatmap_png(_path: &Path, _map: &Heatmap) -> Result<(), VizError> {
    Err(VizError::BadData("not implemented yet".into()))
}
