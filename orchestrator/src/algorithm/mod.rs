//! Master algorithms and the run loop.
//!
//! - [`rokkam`]: ordered Gauss-Seidel (physics.md sec. 2): the due units step in
//!   order, each reading the newest outputs; a `lagged` connection reads the
//!   previous exchange (the force applied in the next CFD step);
//! - [`jacobi`]: every due unit reads the outputs of the previous exchange;
//! - [`macro_step`]: what a macro step works on, and the pass over the due units;
//! - [`multirate`]: each unit steps every N macro steps; time is integer ticks;
//! - [`step_size`]: fixed or adaptive macro steps, retry smaller on failure;
//! - [`exchange`]: the values crossing between units (one copy per step);
//! - [`simulation`]: instantiation, initialization, the loop, checkpoints.

pub mod exchange;
pub mod jacobi;
pub mod macro_step;
pub mod multirate;
pub mod rokkam;
pub mod simulation;
pub mod step_size;

pub use simulation::{run_file, RunOptions, RunSummary, Simulation};
