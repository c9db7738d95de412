//! Writes one x-y plot (log axes, error bars) and one heat map into the folder
//! given as the first argument (default `out/viz-gallery`), to look at by eye:
//! `cargo run -p viz --example gallery -- /tmp/gallery`.

use std::path::PathBuf;
use viz::{write_heatmap_png, write_xy_png, Heatmap, Series, SeriesStyle, XyPlot};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "out/viz-gallery".into()),
    );
    std::fs::create_dir_all(&dir)?;
    let h: Vec<f64> = [16.0, 32.0, 64.0, 128.0].to_vec();
    let plot = XyPlot {
        title: "Convergence (example data)".into(),
        x_label: "cells per side".into(),
        y_label: "L2 error [V]".into(),
        series: vec![
            Series {
                label: "second order".into(),
                x: h.clone(),
                y: h.iter().map(|n| 10.0 / (n * n)).collect(),
                y_err: None,
                style: SeriesStyle::Line,
            },
            Series {
                label: "measured +- 20 %".into(),
                x: h.clone(),
                y: h.iter().map(|n| 12.0 / (n * n)).collect(),
                y_err: Some(h.iter().map(|n| 2.4 / (n * n)).collect()),
                style: SeriesStyle::LineAndPoints,
            },
        ],
        log_x: true,
        log_y: true,
    };
    write_xy_png(&dir.join("xy.png"), &plot)?;
    let (nx, nz) = (40, 100);
    let xf: Vec<f64> = (0..=nx).map(|i| 0.1 * i as f64 / nx as f64).collect();
    let zf: Vec<f64> = (0..=nz).map(|k| 0.5 * k as f64 / nz as f64).collect();
    let mut values = Vec::with_capacity(nx * nz);
    for k in 0..nz {
        for i in 0..nx {
            let (x, z) = (0.5 * (xf[i] + xf[i + 1]), 0.5 * (zf[k] + zf[k + 1]));
            values.push(
                (std::f64::consts::PI * x / 0.1).sin() * (std::f64::consts::PI * z / 0.5).sin()
                    - 0.3,
            );
        }
    }
    let map = Heatmap {
        title: "signed example field".into(),
        x_label: "x [m]".into(),
        z_label: "z [m]".into(),
        value_label: "u [V]".into(),
        x_faces: xf,
        z_faces: zf,
        values,
    };
    write_heatmap_png(&dir.join("heatmap.png"), &map)?;
    println!(
        "wrote {}/xy.png and {}/heatmap.png",
        dir.display(),
        dir.display()
    );
    Ok(())
}
