//! Multirate: each unit steps every `every` macro steps, from the time it last
//! reached to the end of the current macro step (integer ticks, so a unit with
//! a 10x longer step meets the others exactly).

use crate::time::Ticks;

/// Where a unit is in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitClock {
    /// Macro steps per unit step.
    pub every: u64,
    /// Macro steps done since the unit last stepped.
    pub since: u64,
    /// Time the unit has reached [ticks].
    pub reached: Ticks,
}

impl UnitClock {
    /// A clock at `start`.
    pub fn new(every: u64, start: Ticks) -> Self {
        Self {
            every,
            since: 0,
            reached: start,
        }
    }

    /// Whether the unit steps in the macro step ending at `end` (the last macro
    /// step of the run always catches every unit up to the stop time).
    pub fn due(&self, end: Ticks, stop: Ticks) -> bool {
        self.since + 1 >= self.every || end >= stop
    }

    /// Advances the clock after a macro step ending at `end`; `stepped` says
    /// whether the unit took its step.
    pub fn advance(&mut self, end: Ticks, stepped: bool) {
        if stepped {
            self.since = 0;
            self.reached = end;
        } else {
            self.since += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_tenth_macro_step() {
        let mut c = UnitClock::new(10, 0);
        let mut calls = 0;
        for k in 1..=1000u64 {
            let end = k * 7;
            let due = c.due(end, u64::MAX);
            if due {
                calls += 1;
                assert_eq!(end - c.reached, 70);
            }
            c.advance(end, due);
        }
        assert_eq!(calls, 100);
    }

    #[test]
    fn last_step_catches_up() {
        let mut c = UnitClock::new(10, 0);
        for k in 1..=3u64 {
            let d = c.due(k, 3);
            c.advance(k, d);
        }
        assert_eq!(c.reached, 3);
    }
}
