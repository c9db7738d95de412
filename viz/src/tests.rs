//! Tests: the PNGs exist with the asked size and real content; bad data is an
//! error and leaves no file behind.

use super::*;
use plotters::prelude::{BitMapBackend, IntoDrawingArea};
use std::path::PathBuf;

fn scratch_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("viz-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Width and height from a PNG's IHDR chunk (after checking the signature).
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn count_color(buf: &[u8], c: (u8, u8, u8)) -> usize {
    buf.chunks(3)
        .filter(|p| p[0] == c.0 && p[1] == c.1 && p[2] == c.2)
        .count()
}

fn sample_plot() -> XyPlot {
    let x: Vec<f64> = (1..=20).map(|j| j as f64).collect();
    XyPlot {
        title: "test plot".into(),
        x_label: "x [m]".into(),
        y_label: "y [V]".into(),
        series: vec![
            Series {
                label: "line".into(),
                x: x.clone(),
                y: x.iter().map(|v| v * v).collect(),
                y_err: None,
                style: SeriesStyle::Line,
            },
            Series {
                label: "points with error".into(),
                x: x.clone(),
                y: x.iter().map(|v| 2.0 * v + 50.0).collect(),
                y_err: Some(vec![10.0; x.len()]),
                style: SeriesStyle::Points,
            },
        ],
        log_x: false,
        log_y: false,
    }
}

fn sample_map(nx: usize, nz: usize) -> Heatmap {
    let x_faces: Vec<f64> = (0..=nx).map(|i| 0.1 * i as f64 / nx as f64).collect();
    let z_faces: Vec<f64> = (0..=nz).map(|k| 0.5 * k as f64 / nz as f64).collect();
    let values = (0..nx * nz).map(|p| (p % nx) as f64).collect();
    Heatmap {
        title: "phi".into(),
        x_label: "x [m]".into(),
        z_label: "z [m]".into(),
        value_label: "phi [V]".into(),
        x_faces,
        z_faces,
        values,
    }
}

#[test]
fn xy_png_has_the_asked_size_and_draws_the_series() {
    let dir = scratch_dir("xy");
    let path = dir.join("plot.png");
    let plot = sample_plot();
    let opts = XyOptions {
        width: 640,
        height: 480,
    };
    write_xy_png_with(&path, &plot, &opts).unwrap();
    assert_eq!(png_size(&path), (640, 480));
    // Only the PNG is left in the folder (the temporary file was renamed).
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);

    // The same drawing into memory: both series colours are present in quantity.
    let (w, h) = (640u32, 480u32);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        font::ensure_font().unwrap();
        xy::draw(&root, &plot, &xy::Prepared::new(&plot).unwrap()).unwrap();
        root.present().unwrap();
    }
    for j in 0..2 {
        let c = xy::series_color(j);
        let n = count_color(&buf, (c.0, c.1, c.2));
        assert!(n > 200, "series {j} colour drawn on only {n} pixels");
    }
    let white = count_color(&buf, (255, 255, 255));
    assert!(white > (w * h / 2) as usize && white < (w * h) as usize);
    // Text was drawn (anti-aliased dark pixels from the axis labels and title).
    let dark = buf
        .chunks(3)
        .filter(|p| p[0] < 80 && p[1] < 80 && p[2] < 80)
        .count();
    assert!(dark > 500, "only {dark} dark pixels: no text or axes?");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn xy_log_axes_work_and_reject_non_positive_values() {
    let dir = scratch_dir("xylog");
    let mut plot = sample_plot();
    plot.log_x = true;
    plot.log_y = true;
    let path = dir.join("log.png");
    write_xy_png(&path, &plot).unwrap();
    assert_eq!(png_size(&path), (900, 600));
    // Error bars reaching below zero on a log axis are clipped, not an error.
    plot.series[1].y_err = Some(vec![1000.0; 20]);
    write_xy_png(&path, &plot).unwrap();
    plot.series[0].y[3] = 0.0;
    assert!(matches!(
        write_xy_png(&dir.join("bad.png"), &plot),
        Err(VizError::BadData(_))
    ));
    assert!(!dir.join("bad.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_xy_data_is_an_error_and_writes_nothing() {
    let dir = scratch_dir("xybad");
    let path = dir.join("bad.png");
    let mut cases = Vec::new();
    cases.push(XyPlot::default());
    let mut p = sample_plot();
    p.series[0].y.pop();
    cases.push(p);
    let mut p = sample_plot();
    p.series[0].x[2] = f64::NAN;
    cases.push(p);
    let mut p = sample_plot();
    p.series[1].y_err = Some(vec![1.0; 3]);
    cases.push(p);
    let mut p = sample_plot();
    p.series[1].y_err.as_mut().unwrap()[0] = -1.0;
    cases.push(p);
    let mut p = sample_plot();
    p.series[0].x.clear();
    p.series[0].y.clear();
    cases.push(p);
    for (j, plot) in cases.iter().enumerate() {
        let r = write_xy_png(&path, plot);
        assert!(matches!(r, Err(VizError::BadData(_))), "case {j}: {r:?}");
    }
    // Bad sizes and a non-PNG name are errors too.
    let plot = sample_plot();
    let tiny = XyOptions {
        width: 0,
        height: 10,
    };
    assert!(matches!(
        write_xy_png_with(&path, &plot, &tiny),
        Err(VizError::BadData(m)) if m.starts_with("image size 0x10 pixels is outside 16..=")
    ));
    assert!(matches!(
        write_xy_png(&dir.join("plot.jpg"), &plot),
        Err(VizError::Write { reason, .. }) if reason == "the file name must end in .png"
    ));
    // A folder that does not exist: a Write error, no panic.
    assert!(matches!(
        write_xy_png(&dir.join("missing").join("p.png"), &plot),
        Err(VizError::Write { .. })
    ));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn heatmap_png_keeps_aspect_and_colours_cells() {
    let dir = scratch_dir("heat");
    let map = sample_map(4, 10);
    let path = dir.join("heat.png");
    write_heatmap_png(&path, &map).unwrap();
    let (w, h) = png_size(&path);
    assert_eq!(
        (w, h),
        heatmap::image_size(&map, &HeatmapOptions::default())
    );
    assert_eq!(h, 800);
    // Domain 0.1 x 0.5: the cell area is 5 times taller than wide, so the
    // image is much narrower than tall.
    assert!(w < h, "{w}x{h}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);

    // In memory: the lowest and highest colours of the scale fill large areas
    // (each is a column of cells plus its band of the colour bar).
    let opts = HeatmapOptions {
        width: 600,
        height: 600,
        colormap: Colormap::Viridis,
    };
    let prep = heatmap::Prepared::new(&map, opts.colormap).unwrap();
    assert_eq!((prep.scale.min, prep.scale.max), (0.0, 3.0));
    let mut buf = vec![0u8; 600 * 600 * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (600, 600)).into_drawing_area();
        font::ensure_font().unwrap();
        heatmap::draw(&root, &map, &prep).unwrap();
        root.present().unwrap();
    }
    for v in [0.0, 3.0] {
        let c = prep.scale.color(v);
        let n = count_color(&buf, (c.0, c.1, c.2));
        assert!(n > 5000, "value {v}: colour on only {n} pixels");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn signed_heatmap_uses_diverging_map_and_stretched_faces_work() {
    let dir = scratch_dir("heatsigned");
    let mut map = sample_map(6, 6);
    map.x_faces = vec![0.0, 0.01, 0.03, 0.06, 0.1, 0.15, 0.21];
    map.values.iter_mut().for_each(|v| *v -= 2.0);
    let prep = heatmap::Prepared::new(&map, Colormap::Auto).unwrap();
    assert!(prep.scale.is_diverging());
    assert_eq!((prep.scale.min, prep.scale.max), (-3.0, 3.0));
    write_heatmap_png(&dir.join("s.png"), &map).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_heatmap_data_is_an_error_and_writes_nothing() {
    let dir = scratch_dir("heatbad");
    let path = dir.join("bad.png");
    let mut cases = Vec::new();
    let mut m = sample_map(3, 3);
    m.values.pop();
    cases.push(m);
    let mut m = sample_map(3, 3);
    m.values[4] = f64::INFINITY;
    cases.push(m);
    let mut m = sample_map(3, 3);
    m.x_faces[2] = m.x_faces[1];
    cases.push(m);
    let mut m = sample_map(3, 3);
    m.z_faces = vec![0.0];
    m.values.clear();
    cases.push(m);
    for (j, map) in cases.iter().enumerate() {
        let r = write_heatmap_png(&path, map);
        assert!(matches!(r, Err(VizError::BadData(_))), "case {j}: {r:?}");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn heatmap_gif_has_one_frame_per_map_and_refuses_no_frames() {
    let dir = scratch_dir("gif");
    let path = dir.join("anim.gif");
    let a = sample_map(4, 6);
    let mut b = a.clone();
    for v in b.values.iter_mut() {
        *v *= 2.0;
    }
    let opts = HeatmapOptions {
        height: 200,
        ..Default::default()
    };
    write_heatmap_gif(&path, &[a.clone(), b, a], &opts, 10).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    // One graphic control extension (delay) per frame.
    let frames = bytes
        .windows(3)
        .filter(|w| w == &[0x21, 0xF9, 0x04])
        .count();
    assert_eq!(frames, 3);
    let (w, h) = (
        u16::from_le_bytes([bytes[6], bytes[7]]) as u32,
        u16::from_le_bytes([bytes[8], bytes[9]]) as u32,
    );
    assert_eq!((w, h), heatmap::image_size(&sample_map(4, 6), &opts));
    let none = dir.join("none.gif");
    assert!(matches!(
        write_heatmap_gif(&none, &[], &opts, 10),
        Err(VizError::BadData(m)) if m == "an animation needs at least one frame"
    ));
    assert!(!none.exists());
}

/// Rows of the image `w` pixels wide in `rows` holding colour `c`.
fn rows_with_color(buf: &[u8], w: u32, rows: std::ops::Range<u32>, c: (u8, u8, u8)) -> usize {
    rows.filter(|&r| {
        let row = &buf[(r * w * 3) as usize..((r + 1) * w * 3) as usize];
        count_color(row, c) > 0
    })
    .count()
}

#[test]
fn panels_give_each_unit_its_own_y_axis() {
    // A potential of hundreds of volts and a charge of nanocoulombs: on one
    // axis the charge would be a flat line at zero.
    let t: Vec<f64> = (0..50).map(|j| j as f64 * 0.1).collect();
    let panel = |label: &str, y_label: &str, y: Vec<f64>| XyPlot {
        y_label: y_label.into(),
        x_label: "time [s]".into(),
        series: vec![Series {
            label: label.into(),
            x: t.clone(),
            y,
            y_err: None,
            style: SeriesStyle::Line,
        }],
        ..Default::default()
    };
    let panels = XyPanels {
        title: "scalars".into(),
        panels: vec![
            panel("phi", "phi [V]", t.iter().map(|x| 400.0 * x).collect()),
            panel("q", "q [C]", t.iter().map(|x| 1e-9 * x * x).collect()),
        ],
    };
    let dir = scratch_dir("panels");
    let path = dir.join("panels.png");
    write_xy_panels_png(&path, &panels, &XyOptions::default()).unwrap();
    let h = panels::image_height(2);
    assert_eq!(h, panels::TITLE_HEIGHT + 2 * panels::PANEL_HEIGHT);
    assert_eq!(png_size(&path), (900, h));

    // Drawn into memory: in each panel the curve spans most of the panel's
    // height (its own range), not one flat row.
    let w = 900u32;
    let mut buf = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        font::ensure_font().unwrap();
        let prep = panels::Prepared::new(&panels).unwrap();
        panels::draw(&root, &panels, &prep).unwrap();
        root.present().unwrap();
    }
    let c = xy::series_color(0);
    let top = panels::TITLE_HEIGHT..panels::TITLE_HEIGHT + panels::PANEL_HEIGHT;
    let bottom = top.end..h;
    for (name, rows) in [("top", top), ("bottom", bottom)] {
        let n = rows_with_color(&buf, w, rows, (c.0, c.1, c.2));
        assert!(n > 150, "{name} panel: the curve covers only {n} rows");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn panels_without_data_are_an_error_and_many_panels_shrink_to_fit() {
    let dir = scratch_dir("panelsbad");
    let path = dir.join("bad.png");
    let none = XyPanels {
        title: "empty".into(),
        panels: vec![],
    };
    let r = write_xy_panels_png(&path, &none, &XyOptions::default());
    assert!(
        matches!(r, Err(VizError::BadData(ref m)) if m.contains("no panels")),
        "{r:?}"
    );
    let mut bad = sample_plot();
    bad.series[0].y[0] = f64::INFINITY;
    let one_bad = XyPanels {
        title: "bad".into(),
        panels: vec![sample_plot(), bad],
    };
    let r = write_xy_panels_png(&path, &one_bad, &XyOptions::default());
    assert!(
        matches!(r, Err(VizError::BadData(ref m)) if m.contains("not finite")),
        "{r:?}"
    );
    assert!(!path.exists());
    // 40 panels fit the largest image with smaller panels; 60 do not fit.
    assert!(panels::image_height(40) <= write::MAX_SIDE);
    assert!(panels::image_height(60) > write::MAX_SIDE);
    std::fs::remove_dir_all(&dir).unwrap();
}
