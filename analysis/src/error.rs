//! Errors of the lab-data analysis (CSV reading, fits, output files).

use std::path::PathBuf;
use thiserror::Error;

/// Everything that can go wrong while reading the lab CSVs, fitting them or writing results.
///
/// Line numbers are 1-based and count the header as line 1; column numbers are 1-based
/// field positions (the n-th comma-separated field), and the column's header name is given
/// where it is known.
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file has no header line.
    #[error("{path}: line 1: empty file (expected a header line)")]
    EmptyFile { path: PathBuf },
    /// A column the format needs is absent from the header.
    #[error("{path}: line 1: missing column `{column}` in the header (found: {found})")]
    MissingColumn {
        path: PathBuf,
        column: String,
        found: String,
    },
    /// A data line has a different number of fields than the header.
    #[error("{path}: line {line}: expected {expected} comma-separated fields (as in the header), found {found}")]
    FieldCount {
        path: PathBuf,
        line: usize,
        expected: usize,
        found: usize,
    },
    /// A field that must be a finite number is not.
    #[error("{path}: line {line}, column {column} (`{name}`): `{value}` is not a finite number")]
    NotANumber {
        path: PathBuf,
        line: usize,
        column: usize,
        name: String,
        value: String,
    },
    /// A field has a value outside what the quantity allows (e.g. a non-positive mass).
    #[error("{path}: line {line}, column {column} (`{name}`): {reason}")]
    BadValue {
        path: PathBuf,
        line: usize,
        column: usize,
        name: String,
        reason: String,
    },
    /// The file has a header but no data line.
    #[error("{path}: no data lines after the header")]
    NoData { path: PathBuf },
    /// A fit was asked of data that cannot determine it.
    #[error("cannot fit: {0}")]
    BadFitInput(String),
}
