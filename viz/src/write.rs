//! Atomic PNG output: draw into a temporary file beside the target, then rename
//! (the workspace's one atomic writer, `atomic_write`).

use crate::font::ensure_font;
use crate::VizError;
use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, IntoDrawingArea};
use std::path::Path;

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
    // The temporary name keeps the .png extension: plotters picks the
    // encoder from it.
    atomic_write::write_via_temporary(path, |tmp| {
        let root = BitMapBackend::new(tmp, size).into_drawing_area();
        draw(&root).map_err(write_err)?;
        root.present().map_err(|e| write_err(e.to_string()))
    })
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
