//! Reading and parsing a scene file; TOML and schema errors get file, line,
//! column and key.

use super::location::{SceneError, SceneErrors, SourceText};
use super::schema::SceneFile;
use serde::Deserialize;
use std::ops::Range;
use std::path::Path;
use toml::de::{DeArray, DeString, DeTable, DeValue};
use toml::Spanned;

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

/// Most schema errors reported from one file (each one found costs a pass
/// over the document).
pub const MAX_SCHEMA_ERRORS: usize = 50;

/// Parses the text into the schema types, reporting every schema error (a
/// wrong type, an unknown or a missing key), not only the first: serde stops
/// at the first, so each one found is recorded, the parsed document is
/// repaired at that place (the wrong value replaced by a placeholder of a type
/// that fits, the unknown key dropped, the missing key added) and parsed
/// again. Placeholders never reach validation: a file with any schema error is
/// refused with the list. A TOML syntax error stops at the first.
pub fn parse(source: &SourceText) -> Result<SceneFile, SceneErrors> {
    let mut root =
        DeTable::parse(&source.text).map_err(|e| SceneErrors(vec![scene_error(source, &e)]))?;
    let mut errors = Vec::new();
    let mut result = deserialize(&root);
    // Errors inside placeholders are not counted: bound the passes as well.
    for _ in 0..4 * MAX_SCHEMA_ERRORS {
        let e = match result {
            Ok(file) if errors.is_empty() => return Ok(file),
            Ok(_) => break,
            Err(e) => e,
        };
        // An error inside a placeholder (a missing key of a table put in
        // place of a wrong value) is a consequence of one already reported.
        if e.span() != Some(PLACEHOLDER) {
            errors.push(scene_error(source, &e));
        }
        if errors.len() >= MAX_SCHEMA_ERRORS {
            break;
        }
        match repaired(&root, &e) {
            Some((doc, next)) => (root, result) = (doc, next),
            None => break,
        }
    }
    errors.sort_by_key(|e| (e.line, e.column));
    errors.dedup();
    Err(SceneErrors(errors))
}

/// The span given to placeholder values (beyond any file).
const PLACEHOLDER: Range<usize> = usize::MAX - 1..usize::MAX;

type Doc<'i> = Spanned<DeTable<'i>>;
type Parsed = Result<SceneFile, toml::de::Error>;

fn deserialize(root: &Doc<'_>) -> Parsed {
    SceneFile::deserialize(toml::de::Deserializer::from(root.clone()))
}

/// A serde or syntax error as a scene error at its span.
fn scene_error(source: &SourceText, e: &toml::de::Error) -> SceneError {
    let span = e.span().filter(|s| *s != PLACEHOLDER).unwrap_or(0..0);
    let message = e.message().trim().to_string();
    let key = key_of_message(&message).unwrap_or_else(|| key_at(source, span.start));
    source.error(span, &key, message)
}

/// Values tried in place of a wrong or missing one: first the type serde
/// says it expected, then the others.
fn placeholders<'i>(message: &str) -> Vec<DeValue<'i>> {
    let mut all = vec![
        DeValue::Integer(Default::default()),
        DeValue::Float(Default::default()),
        DeValue::String("".into()),
        DeValue::Boolean(false),
        DeValue::Array(DeArray::new()),
        DeValue::Table(DeTable::new()),
    ];
    let expected = message.rsplit_once("expected ").map_or("", |(_, x)| x);
    let first = match expected {
        x if x.starts_with('u') || x.starts_with('i') || x.contains("integer") => 0,
        x if x.starts_with('f') || x.contains("float") => 1,
        x if x.contains("string") => 2,
        x if x.contains("boolean") => 3,
        x if x.contains("sequence") || x.contains("array") => 4,
        x if x.contains("struct") || x.contains("map") || x.contains("table") => 5,
        _ => 0,
    };
    all.swap(0, first);
    all
}

/// The document changed so that the error `e` is gone and deserialization gets
/// further, with the result of that deserialization; `None` if no change does.
fn repaired<'i>(root: &Doc<'i>, e: &toml::de::Error) -> Option<(Doc<'i>, Parsed)> {
    let span = e.span()?;
    let message = e.message();
    let key = key_of_message(message);
    let mut tries: Vec<Box<dyn Fn() -> Option<Doc<'i>> + '_>> = Vec::new();
    if message.starts_with("unknown field") {
        let key = key?;
        let span = span.clone();
        tries.push(Box::new(move || {
            let mut doc = root.clone();
            edit_tables(&mut doc, &mut |span_t, t| {
                let found = t
                    .iter()
                    .map(|(k, _)| k)
                    .find(|k| k.get_ref() == key.as_str() && (k.span() == span || span_t == span))
                    .cloned();
                found.is_some_and(|k| t.remove(&k).is_some())
            })
            .then_some(doc)
        }));
    } else if message.starts_with("missing field") {
        let key = key?;
        for p in placeholders(message) {
            let (key, span) = (key.clone(), span.clone());
            tries.push(Box::new(move || {
                let mut doc = root.clone();
                edit_tables(&mut doc, &mut |span_t, t| {
                    if span_t != span || t.iter().any(|(k, _)| k.get_ref() == key.as_str()) {
                        return false;
                    }
                    let k = Spanned::new(PLACEHOLDER, DeString::from(key.clone()));
                    t.insert(k, Spanned::new(PLACEHOLDER, p.clone()));
                    true
                })
                .then_some(doc)
            }));
        }
    } else {
        for p in placeholders(message) {
            let span = span.clone();
            tries.push(Box::new(move || {
                let mut doc = root.clone();
                edit_values(&mut doc, &mut |v| {
                    if v.span() != span {
                        return false;
                    }
                    *v = Spanned::new(PLACEHOLDER, p.clone());
                    true
                })
                .then_some(doc)
            }));
        }
    }
    tries.iter().filter_map(|make| make()).find_map(|doc| {
        let next = deserialize(&doc);
        let progress = match &next {
            Ok(_) => true,
            Err(n) => {
                let same = n.span() == Some(span.clone()) && n.message() == message;
                let in_placeholder =
                    n.span() == Some(PLACEHOLDER) && !n.message().starts_with("missing field");
                !same && !in_placeholder
            }
        };
        progress.then_some((doc, next))
    })
}

/// Calls `f` on every value of the document (depth first) until it returns
/// true; says whether it did.
fn edit_values<'i>(
    doc: &mut Doc<'i>,
    f: &mut dyn FnMut(&mut Spanned<DeValue<'i>>) -> bool,
) -> bool {
    fn walk<'i>(
        v: &mut Spanned<DeValue<'i>>,
        f: &mut dyn FnMut(&mut Spanned<DeValue<'i>>) -> bool,
    ) -> bool {
        if f(v) {
            return true;
        }
        match v.get_mut() {
            DeValue::Table(t) => t.iter_mut().any(|(_, v)| walk(v, f)),
            DeValue::Array(a) => a.iter_mut().any(|v| walk(v, f)),
            _ => false,
        }
    }
    doc.get_mut().iter_mut().any(|(_, v)| walk(v, f))
}

/// Calls `f` on every table of the document (with its span; innermost first)
/// until it returns true; says whether it did.
fn edit_tables<'i>(
    doc: &mut Doc<'i>,
    f: &mut dyn FnMut(Range<usize>, &mut DeTable<'i>) -> bool,
) -> bool {
    fn walk<'i>(
        v: &mut Spanned<DeValue<'i>>,
        f: &mut dyn FnMut(Range<usize>, &mut DeTable<'i>) -> bool,
    ) -> bool {
        let span = v.span();
        match v.get_mut() {
            DeValue::Table(t) => t.iter_mut().any(|(_, v)| walk(v, f)) || f(span, t),
            DeValue::Array(a) => a.iter_mut().any(|v| walk(v, f)),
            _ => false,
        }
    }
    let span = doc.span();
    doc.get_mut().iter_mut().any(|(_, v)| walk(v, f)) || f(span, doc.get_mut())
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
    let key = if line.starts_with('[') {
        line.trim_matches(|c| c == '[' || c == ']').trim()
    } else {
        line.split_once('=').map_or("", |(k, _)| k.trim())
    };
    // A line such as `= 4` or `[]` names no key.
    if key.is_empty() {
        "<syntax>".to_string()
    } else {
        key.to_string()
    }
}
