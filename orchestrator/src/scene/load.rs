//! Reading and parsing a scene file; TOML and schema errors get file, line,
//! column and key.

use super::location::{SceneError, SceneErrors, SourceText};
use super::schema::SceneFile;
use std::path::Path;

/// Largest scene file accepted [bytes].
pub const MAX_SCENE_BYTES: u64 = 4 << 20;

/// Reads a scene file.
pub fn read(path: &Path) -> Result<SourceText, SceneErrors> {
    let fail = |message: String| {
        SceneErrors(vec![SceneError {
            file: path.to_path_buf(),
            line: 1,
            column: 1,
            key: "<file>".into(),
            message,
        }])
    };
    let meta =
        std::fs::metadata(path).map_err(|e| fail(format!("cannot read the scene file: {e}")))?;
    if meta.len() > MAX_SCENE_BYTES {
        return Err(fail(format!(
            "scene file is {} bytes, more than the {} allowed",
            meta.len(),
            MAX_SCENE_BYTES
        )));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| fail(format!("cannot read the scene file: {e}")))?;
    Ok(SourceText::new(path, text))
}

/// Parses the text into the schema types.
pub fn parse(source: &SourceText) -> Result<SceneFile, SceneErrors> {
    toml::from_str::<SceneFile>(&source.text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        let message = e.message().trim().to_string();
        let key = key_of_message(&message).unwrap_or_else(|| key_at(source, span.start));
        SceneErrors(vec![source.error(span, &key, message)])
    })
}

/// The key a serde message names (`unknown field `x``, `missing field `y``).
fn key_of_message(message: &str) -> Option<String> {
    if !(message.starts_with("unknown field")
        || message.starts_with("missing field")
        || message.starts_with("duplicate key"))
    {
        return None;
    }
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(message[start..start + len].to_string())
}

/// The key (or table header) written at a byte offset: the text of that line
/// up to `=`, or the header in brackets.
fn key_at(source: &SourceText, offset: usize) -> String {
    let offset = offset.min(source.text.len());
    let mut start = offset;
    while start > 0 && source.text.as_bytes()[start - 1] != b'\n' {
        start -= 1;
    }
    let end = source.text[start..]
        .find('\n')
        .map_or(source.text.len(), |i| start + i);
    let line = source.text[start..end].trim();
    if line.starts_with('[') {
        return line
            .trim_matches(|c| c == '[' || c == ']')
            .trim()
            .to_string();
    }
    match line.split_once('=') {
        Some((k, _)) => k.trim().to_string(),
        None => "<syntax>".to_string(),
    }
}
