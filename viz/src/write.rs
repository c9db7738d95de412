//! Atomic PNG output: draw into a temporary file beside the target, then rename.

use crate::font::ensure_font;
use crate::VizError;
use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, IntoDrawingArea};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Largest accepted image side [pixels].
pub(crate) const MAX_SIDE: u32 = 8000;

/// Checks an image size.
pub(crate) fn checked_size(width: u32, height: u32) -> Result<(u32, u32), VizError> {
    if !(16..=MAX_SIDE).contains(&width) || !(16..=MAX_SIDE).contains(&height) {
        return Err(VizError::BadData(format!(
            "image size {width}x{height} pixels is outside 16..={MAX_SIDE}"
        )));
    }
    Ok((width, height))
}

fn temp_path(path: &Path) -> Result<PathBuf, VizError> {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| VizError::Write {
            path: path.display().to_string(),
            reason: "the path has no file name".into(),
        })?;
    // Unique per process and call (threads may plot at once); keep the .png
    // extension: plotters picks the encoder from it.
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    Ok(path.with_file_name(format!(".{name}.tmp-{}-{n}.png", std::process::id())))
}

/// Draws with `draw` into a temporary PNG of `size` pixels and renames it to
/// `path`. On any error the temporary file is removed and `path` is untouched.
pub(crate) fn atomic_png<F>(path: &Path, size: (u32, u32), draw: F) -> Result<(), VizError>
where
    F: FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
{
    ensure_font()?;
    let write_err = |reason: String| VizError::Write {
        path: path.display().to_string(),
        reason,
    };
    let ext_ok = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !ext_ok {
        return Err(write_err("the file name must end in .png".into()));
    }
    let tmp = temp_path(path)?;
    let result = (|| {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        draw(&root)?;
        root.present().map_err(|e| e.to_string())
    })();
    match result {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            write_err(format!("renaming {} into place: {e}", tmp.display()))
        }),
        Err(reason) => {
            let _ = std::fs::remove_file(&tmp);
            Err(write_err(reason))
        }
    }
}

/// Checks that every value is finite, naming the first bad one.
pub(crate) fn check_finite(what: &str, v: &[f64]) -> Result<(), VizError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(j) => Err(VizError::BadData(format!(
            "{what}[{j}] = {} is not finite",
            v[j]
        ))),
    }
}
