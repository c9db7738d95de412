//! PNG plots through the `viz` crate: a CSV time series (every column against
//! time, one panel per unit so that no axis mixes units) and profile CSVs
//! (one series per height). Axis labels carry the units of the variables'
//! declarations. A plot that cannot be drawn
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

/// Largest ratio of magnitudes on one panel: a column more than this much
/// smaller than another of its unit would be a flat line beside it, so it
/// gets a panel of its own.
pub const MAX_MAGNITUDE_RATIO: f64 = 10.0;

/// The panels of a time series, in the order their first column appears:
/// the columns that share a unit (from the variables' declarations) and
/// whose largest magnitudes (`magnitudes`, max |value| of each column) lie
/// within [`MAX_MAGNITUDE_RATIO`] of each other on one panel (an all-zero
/// column joins the first panel of its unit), and each column without a
/// unit (dimensionless or a count, whose magnitudes have nothing in common)
/// on its own. Indices are into `units`.
pub fn unit_groups<'a>(
    units: &'a [Option<String>],
    magnitudes: &[f64],
) -> Vec<(Option<&'a str>, Vec<usize>)> {
    // Per panel: unit, columns, smallest and largest non-zero magnitude.
    let mut groups: Vec<(Option<&str>, Vec<usize>, f64, f64)> = Vec::new();
    for (j, unit) in units.iter().enumerate() {
        let unit = unit.as_deref();
        let m = magnitudes.get(j).copied().unwrap_or(0.0);
        let fits = |&(u, _, lo, hi): &(Option<&str>, Vec<usize>, f64, f64)| {
            unit.is_some()
                && u == unit
                && (m == 0.0 || hi == 0.0 || m.max(hi) <= MAX_MAGNITUDE_RATIO * m.min(lo))
        };
        match groups.iter_mut().find(|g| fits(g)) {
            Some((_, cols, lo, hi)) => {
                cols.push(j);
                if m > 0.0 {
                    *lo = if *hi == 0.0 { m } else { lo.min(m) };
                    *hi = hi.max(m);
                }
            }
            None => groups.push((unit, vec![j], m, m)),
        }
    }
    groups
        .into_iter()
        .map(|(u, cols, _, _)| (u, cols))
        .collect()
}

/// `name [unit]`, with `[-]` for a quantity without a unit.
pub fn axis_label(name: &str, unit: Option<&str>) -> String {
    format!("{name} [{}]", unit.unwrap_or("-"))
}

/// The plot of time-series columns against `time`: one panel per unit and
/// magnitude ([`unit_groups`]), its y axis labelled with the unit (and the variable's
/// name when the panel holds one column; a legend when it holds several).
/// `header` and `cols` include the time column first; `units` has one entry
/// per column after it.
pub fn time_series_panels(
    title: &str,
    header: &[String],
    cols: &[Vec<f64>],
    units: &[Option<String>],
) -> viz::XyPanels {
    let (time, data) = (&cols[0], &cols[1..]);
    let magnitudes: Vec<f64> = data
        .iter()
        .map(|c| {
            c.iter()
                .filter(|x| x.is_finite())
                .fold(0.0, |m: f64, x| m.max(x.abs()))
        })
        .collect();
    let panels = unit_groups(units, &magnitudes)
        .into_iter()
        .map(|(unit, members)| {
            let single = members.len() == 1;
            let y_label = if single {
                axis_label(&header[members[0] + 1], unit)
            } else {
                axis_label("value", unit)
            };
            XyPlot {
                title: String::new(),
                x_label: "time [s]".into(),
                y_label,
                series: members
                    .iter()
                    .map(|&j| Series {
                        label: if single {
                            String::new()
                        } else {
                            header[j + 1].clone()
                        },
                        x: time.clone(),
                        y: data[j].clone(),
                        y_err: None,
                        style: SeriesStyle::Line,
                    })
                    .collect(),
                log_x: false,
                log_y: false,
            }
        })
        .collect();
    viz::XyPanels {
        title: title.to_string(),
        panels,
    }
}

/// Plots every column of a time-series CSV against its `time` column, one
/// panel per unit ([`time_series_panels`]); `units` has one entry per column
/// after `time`.
pub fn time_series(csv: &Path, png: &Path, units: &[Option<String>]) -> Result<(), String> {
    let (header, cols) = read_columns(csv)?;
    if cols.len() < 2 {
        return Err(format!("plot {}: nothing to plot", png.display()));
    }
    if units.len() + 1 != cols.len() {
        return Err(format!(
            "plot {}: {} columns but {} units",
            png.display(),
            cols.len() - 1,
            units.len()
        ));
    }
    let title = csv
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let panels = time_series_panels(&title, &header, &cols, units);
    viz::write_xy_panels_png(png, &panels, &viz::XyOptions::default())
        .map_err(|e| format!("plot {}: {e}", png.display()))
}

/// Plots a profile CSV: one line per height against x; the y axis carries
/// the variable's unit.
pub fn profiles(csv: &Path, png: &Path, variable: &str, unit: Option<&str>) -> Result<(), String> {
    let (header, cols) = read_columns(csv)?;
    if cols.len() < 2 {
        return Err(format!("plot {}: nothing to plot", png.display()));
    }
    let plot = XyPlot {
        title: format!("time-averaged {variable}"),
        x_label: "x [m]".into(),
        y_label: axis_label(variable, unit),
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

#[cfg(test)]
mod tests {
    use super::*;

    fn units(list: &[Option<&str>]) -> Vec<Option<String>> {
        list.iter().map(|u| u.map(str::to_string)).collect()
    }

    #[test]
    fn columns_of_one_unit_and_magnitude_share_a_panel_and_others_get_their_own() {
        // Scene B's columns: phi:min, phi:max [V], gauss_residual [-],
        // total_charge [C], field_energy [J], a second charge.
        let u = units(&[Some("V"), Some("V"), None, Some("C"), Some("J"), Some("C")]);
        let m = [7351.0, 2000.0, 8e-12, 2.2e-6, 3.9e-3, 1e-6];
        assert_eq!(
            unit_groups(&u, &m),
            vec![
                (Some("V"), vec![0, 1]),
                (None, vec![2]),
                (Some("C"), vec![3, 5]),
                (Some("J"), vec![4]),
            ]
        );
        // phi:max at -69 V beside phi:min at -7351 V would be flat at zero:
        // its own panel, still labelled V. An all-zero column joins its unit.
        let m = [7351.0, 69.0, 8e-12, 2.2e-6, 3.9e-3, 0.0];
        assert_eq!(
            unit_groups(&u, &m),
            vec![
                (Some("V"), vec![0]),
                (Some("V"), vec![1]),
                (None, vec![2]),
                (Some("C"), vec![3, 5]),
                (Some("J"), vec![4]),
            ]
        );
        // Quantities without a unit never share a panel (a count and a
        // fraction have nothing in common); a unit seen again joins its
        // panel, also when a zero column opened it.
        let u = units(&[None, Some("m"), None, Some("m"), Some("m")]);
        assert_eq!(
            unit_groups(&u, &[1.0, 0.0, 1.0, 0.3, 0.1]),
            vec![(None, vec![0]), (Some("m"), vec![1, 3, 4]), (None, vec![2])]
        );
        // The ratio is checked against the whole panel, not only its last member.
        assert_eq!(
            unit_groups(&u, &[1.0, 1.0, 1.0, 8.0, 0.15]),
            vec![
                (None, vec![0]),
                (Some("m"), vec![1, 3]),
                (None, vec![2]),
                (Some("m"), vec![4])
            ]
        );
    }

    #[test]
    fn a_mixed_unit_time_series_is_several_panels_labelled_with_their_units() {
        let header: Vec<String> = ["time", "es.phi:min", "es.phi:max", "es.q", "es.w"]
            .map(str::to_string)
            .to_vec();
        let t = vec![0.0, 1.0, 2.0];
        let cols = vec![
            t.clone(),
            vec![-7e3, -7.1e3, -7.2e3],
            vec![-1e3, -1.2e3, -1.1e3],
            vec![-2e-6, -2e-6, -2e-6],
            vec![3e-3, 3e-3, 3e-3],
        ];
        let u = units(&[Some("V"), Some("V"), Some("C"), Some("J")]);
        let p = time_series_panels("b", &header, &cols, &u);
        assert_eq!(p.panels.len(), 3);
        let labels: Vec<&str> = p.panels.iter().map(|x| x.y_label.as_str()).collect();
        assert_eq!(labels, ["value [V]", "es.q [C]", "es.w [J]"]);
        // The shared panel has a legend with both names; a single one needs none.
        let names: Vec<&str> = p.panels[0]
            .series
            .iter()
            .map(|s| s.label.as_str())
            .collect();
        assert_eq!(names, ["es.phi:min", "es.phi:max"]);
        assert_eq!(p.panels[1].series[0].label, "");
        assert!(p.panels.iter().all(|x| x.x_label == "time [s]"));
        assert_eq!(p.panels[2].series[0].y, cols[4]);
    }

    #[test]
    fn a_plot_whose_units_do_not_match_its_columns_is_an_error() {
        let dir = std::env::temp_dir().join(format!("tribobed-plot-units-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let csv = dir.join("s.csv");
        std::fs::write(&csv, "time,a,b\n0,1,2\n1,2,3\n").unwrap();
        let png = dir.join("s.png");
        let e = time_series(&csv, &png, &units(&[Some("V")])).unwrap_err();
        assert!(e.contains("2 columns but 1 units"), "{e}");
        time_series(&csv, &png, &units(&[Some("V"), Some("C")])).unwrap();
        assert!(png.exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
