#![allow(clippy::needless_range_loop)] // index loops over cells and faces are the clearest form of a stencil
//! The two-fluid (Euler-Euler) CFD model: one gas and N solid phases with the
//! kinetic theory of granular flow (physics.md sec. 1), on a staggered grid,
//! 2-D planar or axisymmetric r-z. Organised by equation, as MFiX is:
//!
//! | file | what |
//! |---|---|
//! | [`config`] | phases, closures, boundary data, numerical policy (validated, keys named) |
//! | [`kinetic_theory`] | g0, granular pressure, viscosities, conductivity, dissipation (physics.md 1.3) |
//! | [`drag`] | Wen-Yu / Ergun drag in the cancelled form (physics.md 1.2) |
//! | [`friction`] | frictional / plastic solids pressure and viscosity near packing |
//! | [`closures`] | the closure pass: every closure once per outer iteration into arrays |
//! | [`momentum`] | momentum predictor of every phase on the faces |
//! | [`lagged_coefficients`] | the later outer iterations' face equations from the first one's coefficients (the default) |
//! | [`momentum_convection`] | limited momentum convection by deferred correction |
//! | [`viscous_transpose`] | the transpose part of the viscous stress, explicit |
//! | [`partial_elimination`] | the face-local drag elimination (Spalding) |
//! | [`pressure_correction`] | mixture volume balance -> Poisson equation for p' |
//! | [`volume_fraction`] | solids continuity with the implicit solids-pressure correction |
//! | [`granular_energy`] | the Theta equation, implicit with linearised sinks |
//! | [`solids_region`] | the rows the solids can reach in a step (the freeboard above is skipped) |
//! | [`time_step`] | the time-step policy (Courant target, growth, rejection) |
//! | [`model`] | one step as outer iterations; rejection and retry; mass bookkeeping |
//! | [`diagnostics`] | bed pressure drop, taps, bed height, regime, batch-means averages |
//!
//! Known simplifications (documented where they live): by default the
//! transpose part of the viscous stress, div(mu (grad u)^T), is left out
//! (`full_viscous_stress` adds it, explicitly; on scene A that costs
//! rejected steps and moves the bed dP, see its documentation); one g0 of the total
//! solids fraction serves every solid phase; the frictional pressure is shared
//! among solid phases in proportion to their volume fractions.

/// Evaluates `$body` with `$n` bound to `$count` (a phase count, gas
/// included), as a literal for the common counts (gas + 1..3 solids), so
/// that inlining turns the per-face phase loops of `$body` and the drag
/// elimination into straight-line code: the momentum sweeps, the dhat
/// update and the volume fraction's solids-pressure response. Defined
/// before the modules so that all of them see it.
macro_rules! with_phase_count {
    ($count:expr, |$n:ident| $body:expr) => {
        match $count {
            2 => {
                let $n = 2;
                $body
            }
            3 => {
                let $n = 3;
                $body
            }
            4 => {
                let $n = 4;
                $body
            }
            $n => $body,
        }
    };
}

pub mod closures;
pub mod config;
pub mod diagnostics;
pub mod drag;
pub mod error;
pub mod five_point;
pub mod friction;
pub mod granular_energy;
pub mod kinetic_theory;
pub mod lagged_coefficients;
pub mod memory;
pub mod mesh;
pub mod model;
pub mod momentum;
pub mod momentum_convection;
pub mod partial_elimination;
pub mod pressure_correction;
pub mod row_jacobi_sweep;
pub mod samples;
pub mod solids_region;
pub mod state;
#[cfg(test)]
mod test_fixtures;
pub mod time_step;
pub mod viscous_transpose;
pub mod volume_fraction;

pub use config::{
    ClosureUpdate, GasPhase, GranularTemperatureModel, Inlet, OuterIteration, SolidPhase,
    SolidsPressureResponse, SweepOrder, TwoFluidConfig,
};
pub use diagnostics::BatchMeans;
pub use drag::DragLaw;
pub use error::TwoFluidError;
pub use friction::{FrictionModel, FrictionalViscosity};
pub use model::{
    InitialState, MassBalance, PreviousStep, Snapshot, StepReport, Timings, TwoFluidModel,
};
pub use state::FlowState;
pub use time_step::{MomentumTimeScheme, TimeStepPolicy};
