//! PNG plots through the `viz` crate: a CSV time series (every column against
//! time) and profile CSVs (one series per height). A plot that cannot be drawn
//! is a warning in the run summary, never a failed run.

use std::path::Path;
use viz::{Series, SeriesStyle, XyPlot};

/// Reads a CSV written by the observers: header and numeric columns.
fn read_columns(csv: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text =
        std::fs::read_to_string(csv).map_err(|e| format!("plot of {}: {e}", csv.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut cols = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, v) in line.split(',').enumerate() {
            if let Some(col) = cols.get_mut(c) {
                col.push(v.parse::<f64>().unwrap_or(f64::NAN));
            }
        }
    }
    Ok((header, cols))
}

/// Plots every column of a time-series CSV against its `time` column.
pub fn time_series(csv: &Path, png: &Path) -> Result<(), String> {
    let (header, cols) = read_columns(csv)?;
    if cols.len() < 2 {
        return Err(format!("plot {}: nothing to plot", png.display()));
    }
    let plot = XyPlot {
        title: csv
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        x_label: "time [s]".into(),
        y_label: "value".into(),
        series: header[1..]
            .iter()
            .zip(&cols[1..])
            .map(|(h, y)| Series {
                label: h.clone(),
                x: cols[0].clone(),
                y: y.clone(),
                y_err: None,
                style: SeriesStyle::Line,
            })
            .collect(),
        log_x: false,
        log_y: false,
    };
    viz::write_xy_png(png, &plot).map_err(|e| format!("plot {}: {e}", png.display()))
}

/// Plots a profile CSV: one line per height against x.
pub fn profiles(csv: &Path, png: &Path, variable: &str) -> Result<(), String> {
    let (header, cols) = read_columns(csv)?;
    if cols.len() < 2 {
        return Err(format!("plot {}: nothing to plot", png.display()));
    }
    let plot = XyPlot {
        title: format!("time-averaged {variable}"),
        x_label: "x [m]".into(),
        y_label: variable.to_string(),
        series: header[1..]
            .iter()
            .zip(&cols[1..])
            .map(|(h, y)| Series {
                label: h.clone(),
                x: cols[0].clone(),
                y: y.clone(),
                y_err: None,
                style: SeriesStyle::LineAndPoints,
            })
            .collect(),
        log_x: false,
        log_y: false,
    };
    viz::write_xy_png(png, &plot).map_err(|e| format!("plot {}: {e}", png.display()))
}
