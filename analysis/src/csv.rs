//! Readers for the two lab CSV formats (data/lab/README.md).
//!
//! The files are comma-separated text with one header line, read with the `csv`
//! crate (the workspace's one CSV layer: RFC 4180 quoting is understood, so a quoted
//! field may hold a comma). Columns are found by their header name (order free, extra columns ignored); blank
//! lines are skipped, fields are trimmed, a UTF-8 byte-order mark and CR line ends are
//! accepted. Every error names the file, the 1-based line (header = line 1) and, for a
//! field, the 1-based column and its header name.

use crate::error::AnalysisError;
use std::collections::VecDeque;
use std::fs::File;
use std::io::{BufReader, Read};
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
        Self::from_reader(CsvReader::new(path, text.as_bytes())?)
    }

    /// Reads and parses the file at `path`.
    pub fn read(path: &Path) -> Result<Self, AnalysisError> {
        Self::from_reader(CsvReader::open(path)?)
    }

    fn from_reader<R: Read>(mut r: CsvReader<R>) -> Result<Self, AnalysisError> {
        let mut rows = Vec::new();
        while let Some(l) = r.next_line()? {
            rows.push(CsvRow {
                line: l.line,
                fields: (0..l.len()).map(|c| l.field(c).to_string()).collect(),
            });
        }
        let CsvHeader { path, names } = r.header;
        Ok(Self {
            path,
            header: names,
            rows,
        })
    }

    /// 0-based index of the column named `name` (exact, case-sensitive).
    pub fn column(&self, name: &str) -> Result<usize, AnalysisError> {
        column_index(&self.path, &self.header, name)
    }

    /// The field of `row` in column `col` (0-based) as text.
    pub fn text<'a>(&self, row: &'a CsvRow, col: usize) -> &'a str {
        &row.fields[col]
    }

    /// The field of `row` in column `col` (0-based) as a finite number.
    pub fn number(&self, row: &CsvRow, col: usize) -> Result<f64, AnalysisError> {
        number(&self.path, &self.header, row.line, col, &row.fields[col])
    }

    /// An error for the field of `row` in column `col` (0-based) with a reason.
    pub fn bad_value(&self, row: &CsvRow, col: usize, reason: impl Into<String>) -> AnalysisError {
        bad_value(&self.path, &self.header, row.line, col, reason)
    }
}

/// `value` (line `line`, column `col` 0-based, of the file `path` with header `names`) as
/// a finite number.
fn number(
    path: &Path,
    names: &[String],
    line: usize,
    col: usize,
    value: &str,
) -> Result<f64, AnalysisError> {
    match value.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(AnalysisError::NotANumber {
            path: path.to_path_buf(),
            line,
            column: col + 1,
            name: names[col].clone(),
            value: value.to_string(),
        }),
    }
}

fn bad_value(
    path: &Path,
    names: &[String],
    line: usize,
    col: usize,
    reason: impl Into<String>,
) -> AnalysisError {
    AnalysisError::BadValue {
        path: path.to_path_buf(),
        line,
        column: col + 1,
        name: names[col].clone(),
        reason: reason.into(),
    }
}

/// `value` as a finite number `x` for which `holds(x)`; else the error
/// "{x} must be {rule}".
fn bounded(
    path: &Path,
    names: &[String],
    line: usize,
    col: usize,
    value: &str,
    holds: impl Fn(f64) -> bool,
    rule: &str,
) -> Result<f64, AnalysisError> {
    let x = number(path, names, line, col, value)?;
    if holds(x) {
        Ok(x)
    } else {
        Err(bad_value(
            path,
            names,
            line,
            col,
            format!("{x} must be {rule}"),
        ))
    }
}

fn label<'a>(
    path: &Path,
    names: &[String],
    line: usize,
    col: usize,
    value: &'a str,
) -> Result<&'a str, AnalysisError> {
    if value.is_empty() {
        Err(bad_value(path, names, line, col, "empty field"))
    } else {
        Ok(value)
    }
}

/// The header line of a CSV file: the file's path (for messages) and the column names.
#[derive(Debug, Clone)]
pub struct CsvHeader {
    pub path: PathBuf,
    pub names: Vec<String>,
}

impl CsvHeader {
    /// 0-based index of the column named `name` (exact, case-sensitive).
    pub fn column(&self, name: &str) -> Result<usize, AnalysisError> {
        column_index(&self.path, &self.names, name)
    }

    /// 0-based indices of the columns `names`, in that order (the first
    /// missing one is the error).
    pub fn columns<const N: usize>(&self, names: [&str; N]) -> Result<[usize; N], AnalysisError> {
        let mut cols = [0; N];
        for (col, name) in cols.iter_mut().zip(names) {
            *col = self.column(name)?;
        }
        Ok(cols)
    }
}

/// 0-based index of the column `name` among `names` (the header of the file
/// at `path`); [`AnalysisError::MissingColumn`] lists the columns found.
fn column_index(path: &Path, names: &[String], name: &str) -> Result<usize, AnalysisError> {
    names
        .iter()
        .position(|h| h == name)
        .ok_or_else(|| AnalysisError::MissingColumn {
            path: path.to_path_buf(),
            column: name.to_string(),
            found: names.join(","),
        })
}

/// The input, noting the offsets of its line ends as the parser reads it: the `csv`
/// crate's own line count does not count the blank lines it skips, so a record's line
/// is found from its byte position here. Holds the offsets read ahead of the record
/// being parsed (at most the parser's buffer), not all of them.
struct LineEnds<R> {
    input: R,
    /// Bytes read so far.
    read: u64,
    /// Offsets of the `\n` bytes read but not yet passed by [`LineEnds::line_of`].
    ahead: VecDeque<u64>,
    /// `\n` bytes passed.
    passed: u64,
}

impl<R: Read> Read for LineEnds<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.input.read(buf)?;
        let at = self.read;
        let ends = buf[..n].iter().enumerate().filter(|(_, b)| **b == b'\n');
        self.ahead.extend(ends.map(|(i, _)| at + i as u64));
        self.read += n as u64;
        Ok(n)
    }
}

impl<R> LineEnds<R> {
    /// The 1-based line of the byte at `offset` (asked in increasing order).
    fn line_of(&mut self, offset: u64) -> usize {
        while self.ahead.front().is_some_and(|&e| e < offset) {
            self.ahead.pop_front();
            self.passed += 1;
        }
        self.passed as usize + 1
    }
}

/// Reads a CSV file one record at a time (the rules of the module doc), holding only
/// the current record: for files too large to hold as a [`CsvTable`].
pub struct CsvReader<R> {
    header: CsvHeader,
    input: csv::Reader<LineEnds<R>>,
    /// The current record and the 1-based line it starts on.
    record: csv::StringRecord,
    line: usize,
    rows: usize,
}

/// One data line of a [`CsvReader`], borrowed from its buffer.
pub struct CsvLine<'a> {
    header: &'a CsvHeader,
    /// 1-based line number (header = line 1).
    pub line: usize,
    record: &'a csv::StringRecord,
}

impl CsvLine<'_> {
    /// Number of fields (the header's).
    pub fn len(&self) -> usize {
        self.record.len()
    }

    /// True for a line without fields (never: a line has at least one).
    pub fn is_empty(&self) -> bool {
        self.record.is_empty()
    }

    /// The trimmed field in column `col` (0-based).
    pub fn field(&self, col: usize) -> &str {
        &self.record[col]
    }

    /// The field in column `col` as a finite number.
    pub fn number(&self, col: usize) -> Result<f64, AnalysisError> {
        let h = self.header;
        number(&h.path, &h.names, self.line, col, self.field(col))
    }

    /// The field in column `col` as a number that must be > 0.
    pub fn positive(&self, col: usize) -> Result<f64, AnalysisError> {
        let h = self.header;
        let (line, value) = (self.line, self.field(col));
        bounded(&h.path, &h.names, line, col, value, |x| x > 0.0, "> 0")
    }

    /// The field in column `col` as a number that must be >= 0.
    pub fn non_negative(&self, col: usize) -> Result<f64, AnalysisError> {
        let h = self.header;
        let (line, value) = (self.line, self.field(col));
        bounded(&h.path, &h.names, line, col, value, |x| x >= 0.0, ">= 0")
    }

    /// The field in column `col` as a non-empty label.
    pub fn label(&self, col: usize) -> Result<&str, AnalysisError> {
        let h = self.header;
        label(&h.path, &h.names, self.line, col, self.field(col))
    }
}

impl CsvReader<BufReader<File>> {
    /// Opens the file at `path` and reads its header.
    pub fn open(path: &Path) -> Result<Self, AnalysisError> {
        let f = File::open(path).map_err(|source| AnalysisError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::new(path, BufReader::new(f))
    }
}

impl<R: Read> CsvReader<R> {
    /// Reads the header from `input`, the content of the file `path` (used in errors).
    pub fn new(path: &Path, input: R) -> Result<Self, AnalysisError> {
        let input = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(LineEnds {
                input,
                read: 0,
                ahead: VecDeque::new(),
                passed: 0,
            });
        let mut r = Self {
            header: CsvHeader {
                path: path.to_path_buf(),
                names: Vec::new(),
            },
            input,
            record: csv::StringRecord::new(),
            line: 0,
            rows: 0,
        };
        if !r.read_record()? {
            return Err(AnalysisError::EmptyFile {
                path: path.to_path_buf(),
            });
        }
        r.header.names = r.record.iter().map(str::to_string).collect();
        if let Some(first) = r.header.names.first_mut() {
            // A byte-order mark (csv strips whitespace, not U+FEFF).
            if let Some(rest) = first.strip_prefix('\u{feff}') {
                *first = rest.trim().to_string();
            }
        }
        Ok(r)
    }

    /// The header.
    pub fn header(&self) -> &CsvHeader {
        &self.header
    }

    /// Reads the next non-blank record into `record` (`csv` skips empty lines; a line
    /// of blanks is one empty field here); false at the end of the input.
    fn read_record(&mut self) -> Result<bool, AnalysisError> {
        loop {
            let more = self.input.read_record(&mut self.record).map_err(|e| {
                let line = e.position().map(|p| p.line() as usize);
                AnalysisError::Io {
                    path: self.header.path.clone(),
                    source: match e.into_kind() {
                        csv::ErrorKind::Io(io) => io,
                        other => std::io::Error::new(
                            std::io::ErrorKind::InvalidData,
                            match line {
                                Some(l) => format!("line {l}: {other:?}"),
                                None => format!("{other:?}"),
                            },
                        ),
                    },
                }
            })?;
            if !more {
                return Ok(false);
            }
            // The parser stops after the record's terminator's first byte (or at the
            // end): that byte is on the record's last line; less the line ends inside
            // its quoted fields, its first.
            let end = self.input.position().byte().saturating_sub(1);
            let inside: usize = self.record.iter().map(|f| f.matches('\n').count()).sum();
            self.line = self.input.get_mut().line_of(end).saturating_sub(inside);
            let blank = self.record.len() == 1 && self.record[0].trim().is_empty();
            if !blank {
                return Ok(true);
            }
        }
    }

    /// The next data line (blank lines skipped); `None` at the end of the file, an error
    /// if the file has no data line at all or a line has the wrong number of fields.
    pub fn next_line(&mut self) -> Result<Option<CsvLine<'_>>, AnalysisError> {
        if !self.read_record()? {
            if self.rows == 0 {
                return Err(AnalysisError::NoData {
                    path: self.header.path.clone(),
                });
            }
            return Ok(None);
        }
        if self.record.len() != self.header.names.len() {
            return Err(AnalysisError::FieldCount {
                path: self.header.path.clone(),
                line: self.line,
                expected: self.header.names.len(),
                found: self.record.len(),
            });
        }
        self.rows += 1;
        Ok(Some(CsvLine {
            header: &self.header,
            line: self.line,
            record: &self.record,
        }))
    }
}

/// One row of `charge_kinetics.csv`: a Faraday-cup measurement of one sample. Its
/// labels `S` are owned (`String`), or borrowed from the line being read in a
/// [`ChargeRow`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChargeSample<S = String> {
    /// Material name (SGB, MGB, CGB, CB; cases.md).
    pub material: S,
    /// "dropped" or "wall" (physics.md 3.7).
    pub category: S,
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
    pub series: S,
    /// 1-based line in the file (for messages).
    pub line: usize,
}

/// One row of `charge_kinetics.csv` as [`ChargeSample`], its labels borrowed from the
/// line being read.
pub type ChargeRow<'a> = ChargeSample<&'a str>;

impl<S> ChargeSample<S> {
    /// Charge per mass Q_m = charge / mass [uC/kg] (nC/g = uC/kg; physics.md 3.7).
    pub fn charge_per_mass_uc_per_kg(&self) -> f64 {
        self.charge_nc / self.sample_mass_g
    }

    /// The same sample with each label given by `label` (borrowed from an owned
    /// sample, or owned from a borrowed row).
    pub fn map_labels<'a, T>(&'a self, label: impl Fn(&'a S) -> T) -> ChargeSample<T> {
        ChargeSample {
            material: label(&self.material),
            category: label(&self.category),
            rh_percent: self.rh_percent,
            u_over_umf: self.u_over_umf,
            fluidization_time_min: self.fluidization_time_min,
            charge_nc: self.charge_nc,
            sample_mass_g: self.sample_mass_g,
            series: label(&self.series),
            line: self.line,
        }
    }
}

/// Reads `charge_kinetics.csv` (columns: material, category, rh_percent, u_over_umf,
/// fluidization_time_min, charge_nC, sample_mass_g, series).
pub fn read_charge_kinetics(path: &Path) -> Result<Vec<ChargeSample>, AnalysisError> {
    let mut samples = Vec::new();
    for_each_charge_row(path, |r| {
        samples.push(r.to_sample());
        Ok(())
    })?;
    Ok(samples)
}

impl ChargeRow<'_> {
    /// The row as an owned sample.
    pub fn to_sample(&self) -> ChargeSample {
        self.map_labels(|label| label.to_string())
    }
}

/// Reads `charge_kinetics.csv` one line at a time (nothing but the current line is held)
/// and hands each row, validated as by [`read_charge_kinetics`], to `each`; stops at the
/// first error (of the file or of `each`).
pub fn for_each_charge_row(
    path: &Path,
    each: impl FnMut(ChargeRow<'_>) -> Result<(), AnalysisError>,
) -> Result<(), AnalysisError> {
    charge_rows(CsvReader::open(path)?, each)
}

/// Reads the samples of `charge_kinetics.csv` text (`path` names it in errors).
pub fn parse_charge_kinetics(path: &Path, text: &str) -> Result<Vec<ChargeSample>, AnalysisError> {
    let mut samples = Vec::new();
    charge_rows(CsvReader::new(path, text.as_bytes())?, |r| {
        samples.push(r.to_sample());
        Ok(())
    })?;
    Ok(samples)
}

fn charge_rows<R: Read>(
    mut r: CsvReader<R>,
    mut each: impl FnMut(ChargeRow<'_>) -> Result<(), AnalysisError>,
) -> Result<(), AnalysisError> {
    let [c_mat, c_cat, c_rh, c_u, c_t, c_q, c_m, c_s] = r.header().columns([
        "material",
        "category",
        "rh_percent",
        "u_over_umf",
        "fluidization_time_min",
        "charge_nC",
        "sample_mass_g",
        "series",
    ])?;
    while let Some(l) = r.next_line()? {
        each(ChargeRow {
            material: l.label(c_mat)?,
            category: l.label(c_cat)?,
            rh_percent: l.non_negative(c_rh)?,
            u_over_umf: l.positive(c_u)?,
            fluidization_time_min: l.non_negative(c_t)?,
            charge_nc: l.number(c_q)?,
            sample_mass_g: l.positive(c_m)?,
            series: l.label(c_s)?,
            line: l.line,
        })?;
    }
    Ok(())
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
    pressure_drop_rows(CsvReader::open(path)?)
}

/// Reads the points of `umf_pressure_drop.csv` text (`path` names it in errors).
pub fn parse_pressure_drop(
    path: &Path,
    text: &str,
) -> Result<Vec<PressureDropPoint>, AnalysisError> {
    pressure_drop_rows(CsvReader::new(path, text.as_bytes())?)
}

fn pressure_drop_rows<R: Read>(
    mut r: CsvReader<R>,
) -> Result<Vec<PressureDropPoint>, AnalysisError> {
    let [c_mat, c_rh, c_fn, c_fs, c_u, c_dp] = r.header().columns([
        "material",
        "rh_percent",
        "flow_nm3_per_h",
        "flow_m3_per_s",
        "u_superficial_m_per_s",
        "dp_mbar",
    ])?;
    let mut points = Vec::new();
    while let Some(l) = r.next_line()? {
        points.push(PressureDropPoint {
            material: l.label(c_mat)?.to_string(),
            rh_percent: l.non_negative(c_rh)?,
            flow_nm3_per_h: l.non_negative(c_fn)?,
            flow_m3_per_s: l.non_negative(c_fs)?,
            u_superficial_m_per_s: l.positive(c_u)?,
            dp_mbar: l.number(c_dp)?,
            line: l.line,
        });
    }
    Ok(points)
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
        let pts = parse_pressure_drop(p(), text).unwrap();
        assert_eq!(pts.len(), 1);
        assert_eq!(pts[0].material, "MGB");
        assert_eq!(pts[0].dp_mbar, 1.5);
        assert_eq!(pts[0].u_superficial_m_per_s, 0.0127);
        assert_eq!(pts[0].line, 3);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let text = "material,rh_percent,flow_nm3_per_h,flow_m3_per_s,u_superficial_m_per_s,dp_mbar\nMGB,5,0.1,1e-4,0.01,abc\n";
        let e = parse_pressure_drop(p(), text).unwrap_err().to_string();
        assert!(e.contains("x.csv") && e.contains("line 2") && e.contains("column 6"));
        assert!(e.contains("dp_mbar") && e.contains("abc"), "{e}");

        let e = CsvTable::parse(p(), "a,b\n1,2,3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("expected 2") && e.contains("found 3"));

        let e = parse_pressure_drop(p(), "material,rh_percent\nMGB,5\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing column `flow_nm3_per_h`"), "{e}");

        let text = "material,category,rh_percent,u_over_umf,fluidization_time_min,charge_nC,sample_mass_g,series\nMGB,wall,5,2.2,2,-3,0,rh\n";
        let e = parse_charge_kinetics(p(), text).unwrap_err().to_string();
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
        assert!(matches!(
            e.number(&e.rows[0], 0),
            Err(AnalysisError::NotANumber { line: 2, column: 1, name, value, .. })
                if name == "a" && value == "NaN"
        ));
    }

    #[test]
    fn quoted_fields_may_hold_commas_and_lines_count_from_the_header() {
        let t = CsvTable::parse(p(), "name,x\n  \n\"a, b\",2\n\nc,3\n").unwrap();
        assert_eq!(t.rows.len(), 2);
        assert_eq!(t.text(&t.rows[0], 0), "a, b");
        assert_eq!((t.rows[0].line, t.rows[1].line), (3, 5));
        let e = CsvTable::parse(p(), "a,b\n1,2\n\n3\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 4") && e.contains("found 1"), "{e}");
        // CR LF line ends, blank lines, a quoted field over two lines, no final line end.
        let t = CsvTable::parse(p(), "a,b\r\n\r\n1,2\r\n\"x\ny\",3\r\n\r\n4,5").unwrap();
        let lines: Vec<usize> = t.rows.iter().map(|r| r.line).collect();
        assert_eq!(lines, [3, 4, 7]);
        assert_eq!(t.text(&t.rows[1], 0), "x\ny");
    }
}
