//! Readers for the two lab CSV formats (data/lab/README.md).
//!
//! The files are plain comma-separated text with one header line, no quoting and no
//! embedded commas, so a small hand-written reader is enough (no `csv` dependency).
//! Columns are found by their header name (order free, extra columns ignored); blank
//! lines are skipped, fields are trimmed, a UTF-8 byte-order mark and CR line ends are
//! accepted. Every error names the file, the 1-based line (header = line 1) and, for a
//! field, the 1-based column and its header name.

use crate::error::AnalysisError;
use std::path::{Path, PathBuf};

/// One data line of a CSV file: its 1-based line number and its trimmed fields.
#[derive(Debug, Clone)]
pub struct CsvRow {
    pub line: usize,
    pub fields: Vec<String>,
}

/// A CSV file split into header and data rows (every row has the header's field count).
#[derive(Debug, Clone)]
pub struct CsvTable {
    pub path: PathBuf,
    pub header: Vec<String>,
    pub rows: Vec<CsvRow>,
}

impl CsvTable {
    /// Parses `text` as the content of the file `path` (the path is only used in errors).
    pub fn parse(path: &Path, text: &str) -> Result<Self, AnalysisError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text.lines().enumerate();
        let header = loop {
            match lines.next() {
                None => {
                    return Err(AnalysisError::EmptyFile {
                        path: path.to_path_buf(),
                    })
                }
                Some((_, l)) if l.trim().is_empty() => continue,
                Some((_, l)) => break split_fields(l),
            }
        };
        let mut rows = Vec::new();
        for (i, l) in lines {
            if l.trim().is_empty() {
                continue;
            }
            let fields = split_fields(l);
            if fields.len() != header.len() {
                return Err(AnalysisError::FieldCount {
                    path: path.to_path_buf(),
                    line: i + 1,
                    expected: header.len(),
                    found: fields.len(),
                });
            }
            rows.push(CsvRow {
                line: i + 1,
                fields,
            });
        }
        if rows.is_empty() {
            return Err(AnalysisError::NoData {
                path: path.to_path_buf(),
            });
        }
        Ok(Self {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    /// Reads and parses the file at `path`.
    pub fn read(path: &Path) -> Result<Self, AnalysisError> {
        let text = std::fs::read_to_string(path).map_err(|source| AnalysisError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(path, &text)
    }

    /// 0-based index of the column named `name` (exact, case-sensitive).
    pub fn column(&self, name: &str) -> Result<usize, AnalysisError> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| AnalysisError::MissingColumn {
                path: self.path.clone(),
                column: name.to_string(),
                found: self.header.join(","),
            })
    }

    /// The field of `row` in column `col` (0-based) as text.
    pub fn text<'a>(&self, row: &'a CsvRow, col: usize) -> &'a str {
        &row.fields[col]
    }

    /// The field of `row` in column `col` (0-based) as a finite number.
    pub fn number(&self, row: &CsvRow, col: usize) -> Result<f64, AnalysisError> {
        let value = &row.fields[col];
        match value.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(AnalysisError::NotANumber {
                path: self.path.clone(),
                line: row.line,
                column: col + 1,
                name: self.header[col].clone(),
                value: value.clone(),
            }),
        }
    }

    /// An error for the field of `row` in column `col` (0-based) with a reason.
    pub fn bad_value(&self, row: &CsvRow, col: usize, reason: impl Into<String>) -> AnalysisError {
        AnalysisError::BadValue {
            path: self.path.clone(),
            line: row.line,
            column: col + 1,
            name: self.header[col].clone(),
            reason: reason.into(),
        }
    }

    /// The field of `row` in column `col` as a number that must be > 0.
    fn positive(&self, row: &CsvRow, col: usize) -> Result<f64, AnalysisError> {
        let x = self.number(row, col)?;
        if x > 0.0 {
            Ok(x)
        } else {
            Err(self.bad_value(row, col, format!("{x} must be > 0")))
        }
    }

    /// The field of `row` in column `col` as a number that must be >= 0.
    fn non_negative(&self, row: &CsvRow, col: usize) -> Result<f64, AnalysisError> {
        let x = self.number(row, col)?;
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(self.bad_value(row, col, format!("{x} must be >= 0")))
        }
    }

    /// The field of `row` in column `col` as a non-empty label.
    fn label(&self, row: &CsvRow, col: usize) -> Result<String, AnalysisError> {
        let s = self.text(row, col);
        if s.is_empty() {
            Err(self.bad_value(row, col, "empty field"))
        } else {
            Ok(s.to_string())
        }
    }
}

fn split_fields(line: &str) -> Vec<String> {
    line.split(',').map(|f| f.trim().to_string()).collect()
}

/// One row of `charge_kinetics.csv`: a Faraday-cup measurement of one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct ChargeSample {
    /// Material name (SGB, MGB, CGB, CB; cases.md).
    pub material: String,
    /// "dropped" or "wall" (physics.md 3.7).
    pub category: String,
    /// Relative humidity of the fluidizing air [%].
    pub rh_percent: f64,
    /// Superficial velocity over the minimum fluidization velocity [-].
    pub u_over_umf: f64,
    /// Fluidization time before the sample was taken [min].
    pub fluidization_time_min: f64,
    /// Charge of the sample [nC].
    pub charge_nc: f64,
    /// Mass of the sample [g].
    pub sample_mass_g: f64,
    /// Name of the measurement series (rh_sweep, velocity_sweep).
    pub series: String,
    /// 1-based line in the file (for messages).
    pub line: usize,
}

impl ChargeSample {
    /// Charge per mass Q_m = charge / mass [uC/kg] (nC/g = uC/kg; physics.md 3.7).
    pub fn charge_per_mass_uc_per_kg(&self) -> f64 {
        self.charge_nc / self.sample_mass_g
    }
}

/// Reads `charge_kinetics.csv` (columns: material, category, rh_percent, u_over_umf,
/// fluidization_time_min, charge_nC, sample_mass_g, series).
pub fn read_charge_kinetics(path: &Path) -> Result<Vec<ChargeSample>, AnalysisError> {
    parse_charge_kinetics(&CsvTable::read(path)?)
}

/// Converts a parsed table into charge samples (see [`read_charge_kinetics`]).
pub fn parse_charge_kinetics(t: &CsvTable) -> Result<Vec<ChargeSample>, AnalysisError> {
    let c_mat = t.column("material")?;
    let c_cat = t.column("category")?;
    let c_rh = t.column("rh_percent")?;
    let c_u = t.column("u_over_umf")?;
    let c_t = t.column("fluidization_time_min")?;
    let c_q = t.column("charge_nC")?;
    let c_m = t.column("sample_mass_g")?;
    let c_s = t.column("series")?;
    t.rows
        .iter()
        .map(|r| {
            Ok(ChargeSample {
                material: t.label(r, c_mat)?,
                category: t.label(r, c_cat)?,
                rh_percent: t.non_negative(r, c_rh)?,
                u_over_umf: t.positive(r, c_u)?,
                fluidization_time_min: t.non_negative(r, c_t)?,
                charge_nc: t.number(r, c_q)?,
                sample_mass_g: t.positive(r, c_m)?,
                series: t.label(r, c_s)?,
                line: r.line,
            })
        })
        .collect()
}

/// One row of `umf_pressure_drop.csv`: bed pressure drop at one superficial velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureDropPoint {
    /// Material name (cases.md).
    pub material: String,
    /// Relative humidity of the fluidizing air [%].
    pub rh_percent: f64,
    /// Volume flow as read on the rotameter [Nm^3/h].
    pub flow_nm3_per_h: f64,
    /// Volume flow [m^3/s].
    pub flow_m3_per_s: f64,
    /// Superficial gas velocity [m/s].
    pub u_superficial_m_per_s: f64,
    /// Pressure drop between the distributor and the first tap [mbar] (1 mbar = 100 Pa).
    pub dp_mbar: f64,
    /// 1-based line in the file.
    pub line: usize,
}

/// Reads `umf_pressure_drop.csv` (columns: material, rh_percent, flow_nm3_per_h,
/// flow_m3_per_s, u_superficial_m_per_s, dp_mbar).
pub fn read_pressure_drop(path: &Path) -> Result<Vec<PressureDropPoint>, AnalysisError> {
    parse_pressure_drop(&CsvTable::read(path)?)
}

/// Converts a parsed table into pressure-drop points (see [`read_pressure_drop`]).
pub fn parse_pressure_drop(t: &CsvTable) -> Result<Vec<PressureDropPoint>, AnalysisError> {
    let c_mat = t.column("material")?;
    let c_rh = t.column("rh_percent")?;
    let c_fn = t.column("flow_nm3_per_h")?;
    let c_fs = t.column("flow_m3_per_s")?;
    let c_u = t.column("u_superficial_m_per_s")?;
    let c_dp = t.column("dp_mbar")?;
    t.rows
        .iter()
        .map(|r| {
            Ok(PressureDropPoint {
                material: t.label(r, c_mat)?,
                rh_percent: t.non_negative(r, c_rh)?,
                flow_nm3_per_h: t.non_negative(r, c_fn)?,
                flow_m3_per_s: t.non_negative(r, c_fs)?,
                u_superficial_m_per_s: t.positive(r, c_u)?,
                dp_mbar: t.number(r, c_dp)?,
                line: r.line,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("x.csv")
    }

    #[test]
    fn reads_columns_in_any_order_with_blank_lines_and_crlf() {
        let text = "\u{feff}dp_mbar,material,rh_percent,flow_nm3_per_h,flow_m3_per_s,u_superficial_m_per_s\r\n\r\n1.5, MGB ,5,0.1,1e-4,0.0127\r\n";
        let t = CsvTable::parse(p(), text).unwrap();
        let pts = parse_pressure_drop(&t).unwrap();
        assert_eq!(pts.len(), 1);
        assert_eq!(pts[0].material, "MGB");
        assert_eq!(pts[0].dp_mbar, 1.5);
        assert_eq!(pts[0].u_superficial_m_per_s, 0.0127);
        assert_eq!(pts[0].line, 3);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let text = "material,rh_percent,flow_nm3_per_h,flow_m3_per_s,u_superficial_m_per_s,dp_mbar\nMGB,5,0.1,1e-4,0.01,abc\n";
        let t = CsvTable::parse(p(), text).unwrap();
        let e = parse_pressure_drop(&t).unwrap_err().to_string();
        assert!(e.contains("x.csv") && e.contains("line 2") && e.contains("column 6"));
        assert!(e.contains("dp_mbar") && e.contains("abc"), "{e}");

        let e = CsvTable::parse(p(), "a,b\n1,2,3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("expected 2") && e.contains("found 3"));

        let t = CsvTable::parse(p(), "material,rh_percent\nMGB,5\n").unwrap();
        let e = parse_pressure_drop(&t).unwrap_err().to_string();
        assert!(e.contains("missing column `flow_nm3_per_h`"), "{e}");

        let text = "material,category,rh_percent,u_over_umf,fluidization_time_min,charge_nC,sample_mass_g,series\nMGB,wall,5,2.2,2,-3,0,rh\n";
        let t = CsvTable::parse(p(), text).unwrap();
        let e = parse_charge_kinetics(&t).unwrap_err().to_string();
        assert!(
            e.contains("line 2, column 7") && e.contains("must be > 0"),
            "{e}"
        );
        assert!(matches!(
            CsvTable::parse(p(), "\n\n"),
            Err(AnalysisError::EmptyFile { .. })
        ));
        assert!(matches!(
            CsvTable::parse(p(), "a,b\n"),
            Err(AnalysisError::NoData { .. })
        ));
        let e = CsvTable::parse(p(), "a\nNaN\n").unwrap();
        assert!(e.number(&e.rows[0], 0).is_err());
    }
}
