//! CSV files written atomically: a `csv::Writer` (the workspace's one CSV
//! layer, RFC 4180 quoting where a field needs it) over an [`AtomicFile`].

use crate::{AtomicError, AtomicFile};
use std::path::Path;

/// A CSV file being written; nothing is at its path until [`commit`].
pub type CsvFile = csv::Writer<AtomicFile>;

/// Starts the CSV file `path` (its folder created if missing).
pub fn create(path: &Path) -> Result<CsvFile, AtomicError> {
    Ok(csv::Writer::from_writer(AtomicFile::create(path)?))
}

/// Writes one record (`fields` in order) to `w`.
pub fn record<I, T>(w: &mut CsvFile, fields: I) -> Result<(), AtomicError>
where
    I: IntoIterator<Item = T>,
    T: AsRef<[u8]>,
{
    w.write_record(fields)
        .map_err(|e| error(w.get_ref().path(), e))
}

/// Flushes `w` and renames its file into place.
pub fn commit(w: CsvFile) -> Result<(), AtomicError> {
    let path = w.get_ref().path().to_path_buf();
    w.into_inner()
        .map_err(|e| error(&path, e.into_error().into()))?
        .commit()
}

fn error(path: &Path, e: csv::Error) -> AtomicError {
    AtomicError {
        path: path.to_path_buf(),
        source: match e.into_kind() {
            csv::ErrorKind::Io(io) => io,
            other => std::io::Error::other(format!("{other:?}")),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_quoted_only_where_needed_and_nothing_shows_before_commit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.csv");
        let mut w = create(&p).unwrap();
        record(&mut w, ["a", "b,c", "say \"hi\""]).unwrap();
        record(&mut w, ["1e-3", "", "x"]).unwrap();
        assert!(!p.exists());
        commit(w).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(text, "a,\"b,c\",\"say \"\"hi\"\"\"\n1e-3,,x\n");
        let mut r = csv::Reader::from_path(&p).unwrap();
        assert_eq!(r.headers().unwrap(), vec!["a", "b,c", "say \"hi\""]);
    }
}
