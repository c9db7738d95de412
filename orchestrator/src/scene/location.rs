//! Where something is in a scene file: byte offsets to line and column, and the
//! error type that names file, line, column and key.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// The text of a scene file and its name, for turning byte spans into lines and
/// columns.
#[derive(Debug, Clone)]
pub struct SourceText {
    /// The file name as given by the user.
    pub path: PathBuf,
    /// The whole file.
    pub text: String,
    /// Byte offset of the start of each line.
    line_starts: Vec<usize>,
}

impl SourceText {
    /// Wraps a file's text.
    pub fn new(path: &Path, text: String) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Self {
            path: path.to_path_buf(),
            text,
            line_starts,
        }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let line = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let start = self.line_starts[line];
        // Column in characters; a span that starts inside a multi-byte
        // character counts from the character boundary before it.
        let mut end = offset;
        while !self.text.is_char_boundary(end) {
            end -= 1;
        }
        let column = self.text[start..end].chars().count() + 1;
        (line + 1, column)
    }

    /// An error at a byte span.
    pub fn error(&self, span: Range<usize>, key: &str, message: impl Into<String>) -> SceneError {
        let (line, column) = self.line_column(span.start);
        SceneError {
            file: self.path.clone(),
            line,
            column,
            key: key.to_string(),
            message: message.into(),
        }
    }
}

/// One problem in a scene file.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column (characters).
    pub column: usize,
    /// The offending key, e.g. `connection[2].to` or `unit.poisson.native`.
    pub key: String,
    /// What is wrong and, where possible, how to fix it.
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: `{}`: {}",
            self.file.display(),
            self.line,
            self.column,
            self.key,
            self.message
        )
    }
}

/// Every problem found in a scene file (validation does not stop at the first).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneErrors(pub Vec<SceneError>);

impl fmt::Display for SceneErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.0.len();
        writeln!(f, "scene has {n} error{}:", if n == 1 { "" } else { "s" })?;
        for (i, e) in self.0.iter().enumerate() {
            if i + 1 < n {
                writeln!(f, "  {e}")?;
            } else {
                write!(f, "  {e}")?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for SceneErrors {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_of_offsets() {
        let s = SourceText::new(Path::new("a.toml"), "ab\ncdé\nf".to_string());
        assert_eq!(s.line_column(0), (1, 1));
        assert_eq!(s.line_column(1), (1, 2));
        assert_eq!(s.line_column(3), (2, 1));
        // 'é' is two bytes; 'f' is the first char of line 3.
        assert_eq!(s.line_column(8), (3, 1));
        assert_eq!(s.line_column(7), (2, 4));
        assert_eq!(s.line_column(1000), (3, 2));
        let e = s.error(3..4, "unit.x", "bad");
        assert_eq!(e.to_string(), "a.toml:2:1: `unit.x`: bad");
    }
}
