//! Stacked x-y panels: one title over several [`XyPlot`]s drawn one above the
//! other, each with its own y range and label, so quantities of different
//! units share the x axis but never a y axis.

use crate::font::FONT_FAMILY;
use crate::write::MAX_SIDE;
use crate::{xy, VizError, XyPanels};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Height of one panel [pixels].
pub const PANEL_HEIGHT: u32 = 300;
/// Smallest panel height when many panels share the largest image [pixels].
pub const MIN_PANEL_HEIGHT: u32 = 150;
/// Height of the title band above the panels [pixels].
pub const TITLE_HEIGHT: u32 = 40;

/// The image height for `n` panels [pixels]: [`PANEL_HEIGHT`] each, shrunk
/// to fit the largest image side, but never below [`MIN_PANEL_HEIGHT`] (the
/// size check then refuses the image).
pub fn image_height(n: usize) -> u32 {
    let n = n.max(1) as u32;
    let fit = (MAX_SIDE - TITLE_HEIGHT) / n;
    TITLE_HEIGHT + n * PANEL_HEIGHT.min(fit).max(MIN_PANEL_HEIGHT)
}

/// Validated panels: the axis ranges of each.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    pub panels: Vec<xy::Prepared>,
}

impl Prepared {
    /// Validates every panel as [`xy::Prepared::new`] does; at least one panel.
    pub fn new(p: &XyPanels) -> Result<Self, VizError> {
        if p.panels.is_empty() {
            return Err(VizError::BadData(format!(
                "plot '{}' has no panels",
                p.title
            )));
        }
        Ok(Self {
            panels: p
                .panels
                .iter()
                .map(xy::Prepared::new)
                .collect::<Result<_, _>>()?,
        })
    }
}

/// Draws the title and the panels, top to bottom, on `root`.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: &XyPanels,
    prep: &Prepared,
) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (title, body) = root.split_vertically(TITLE_HEIGHT);
    title
        .titled(&p.title, (FONT_FAMILY, 24))
        .map_err(|x| e(&x))?;
    for ((area, plot), range) in body
        .split_evenly((p.panels.len(), 1))
        .iter()
        .zip(&p.panels)
        .zip(&prep.panels)
    {
        xy::draw(area, plot, range)?;
    }
    Ok(())
}
