//! The progress bar: simulated time, wall time and estimated time left.

use crate::time::{ticks_to_seconds, Ticks};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A progress bar over simulated time (hidden when not wanted or not a terminal).
pub struct Progress {
    bar: ProgressBar,
    start: Ticks,
    stop: Ticks,
}

impl Progress {
    /// A bar from `start` to `stop` [ticks]; `visible` false hides it.
    pub fn new(start: Ticks, stop: Ticks, visible: bool) -> Self {
        // Position in microseconds of simulated time (fits u64 comfortably).
        let len = (stop - start) / 1000;
        let bar = ProgressBar::with_draw_target(
            Some(len.max(1)),
            if visible {
                ProgressDrawTarget::stderr()
            } else {
                ProgressDrawTarget::hidden()
            },
        );
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:30} {msg}  wall {elapsed_precise}  left {eta_precise}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self { bar, start, stop }
    }

    /// Shows the time reached.
    pub fn update(&self, t: Ticks) {
        self.bar.set_position((t - self.start) / 1000);
        self.bar.set_message(format!(
            "t = {:.6} s / {} s",
            ticks_to_seconds(t),
            ticks_to_seconds(self.stop)
        ));
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
