//! Tribocharge / wall-layer unit (physics.md sec. 3).

pub mod analysis;
