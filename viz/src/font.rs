//! The embedded font (DejaVu Sans, see `viz/fonts/DejaVuSans-LICENSE.txt`).
//!
//! plotters is built without system fonts (`ab_glyph` feature), so every text
//! it draws needs a font registered under the family name it asks for. We
//! register DejaVu Sans once, under the family used by every plot here.

use crate::VizError;
use plotters::style::FontStyle;
use std::sync::OnceLock;

/// The family name every plot in this crate uses for its text.
pub const FONT_FAMILY: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
static REGISTERED: OnceLock<bool> = OnceLock::new();

/// Registers the embedded font with plotters (once per process; later calls
/// only report the result of the first).
pub fn ensure_font() -> Result<(), VizError> {
    let ok = *REGISTERED.get_or_init(|| {
        // Bold and italic fall back to the normal face.
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(VizError::BadData(
            "the embedded font (DejaVu Sans) could not be parsed".into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_font_registers() {
        assert!(FONT_BYTES.len() > 100_000);
        ensure_font().unwrap();
        ensure_font().unwrap();
    }
}
