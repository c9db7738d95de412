//! Analysis of the lab measurements (physics.md 1.8, 3.7): charging-kinetics
//! fits and minimum fluidization velocity.
