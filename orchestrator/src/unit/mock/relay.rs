//! `mock_relay`: `output = gain * input` (fields `[nz, nx]`), evaluated in each
//! step from the input as set before the step. With `tolerance > 0` it skips
//! the "solve" (reports `StepReport::skipped`) when no input value changed by
//! more than the tolerance since the last solve; `work` adds busy work per
//! solve so that skipping saves measurable time.

use super::field_size::FieldSize;
use super::{finite, float_var, size_var};
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{Causality, CoSimUnit, ModelFacts, Place, StepReport, UnitError};

/// Multiplies its input by a gain.
pub struct Relay {
    size: FieldSize,
    gain: f64,
    tolerance: f64,
    work: f64,
    input: Vec<f64>,
    solved_input: Vec<f64>,
    output: Vec<f64>,
    solves: f64,
    initialized: bool,
}

impl Default for Relay {
    fn default() -> Self {
        Self {
            size: FieldSize::new(vr::N, vr::NZ),
            gain: 1.0,
            tolerance: 0.0,
            work: 0.0,
            input: vec![],
            solved_input: vec![],
            output: vec![],
            solves: 0.0,
            initialized: false,
        }
    }
}

impl Relay {
    fn solve(&mut self) {
        let mut acc = 0.0f64;
        for k in 0..self.work as u64 {
            acc = std::hint::black_box(acc + (k as f64).sqrt());
        }
        std::hint::black_box(acc);
        for (o, i) in self.output.iter_mut().zip(&self.input) {
            *o = self.gain * i;
        }
        self.solved_input.clone_from(&self.input);
        self.solves += 1.0;
    }
}

fmu_glue::variables! {
    unit Relay, facts ModelFacts {
        model_name: "mock_relay",
        instantiation_token: "{mock-relay-1}",
        description: "output = gain * input",
        default_step: 1e-3,
    };
    N = 0 => custom(
        |r| size_var("nx", r, 4, "cells along x"),
        Place::UInt64(|u| Ok(u.size.nx), Some(|u, n| u.size.set(vr::N, n, u.initialized))),
    );
    GAIN = 1 => custom(
        |r| float_var("gain", r, Causality::Parameter, Some(1.0), vec![], None, "output / input"),
        Place::Float64(|u| Ok(u.gain), Some(|u, x| { u.gain = finite("gain", x)?; Ok(()) })),
    );
    INPUT = 2 => custom(
        |r| float_var("input", r, Causality::Input, None, FieldSize::dimensions(vr::N, vr::NZ), None, "input field [nz, nx]"),
        Place::Float64Array(
            |u| {
                if u.initialized {
                    Ok(&u.input)
                } else {
                    Err(UnitError::NotAllowed("input before initialization".into()))
                }
            },
            Some(|u, v| {
                u.input.copy_from_slice(v);
                Ok(())
            }),
        ),
    );
    OUTPUT = 3 => custom(
        |r| float_var("output", r, Causality::Output, None, FieldSize::dimensions(vr::N, vr::NZ), None, "gain * input"),
        Place::Float64Array(|u| Ok(&u.output), None),
    );
    TOLERANCE = 4 => custom(
        |r| float_var("tolerance", r, Causality::Parameter, Some(0.0), vec![], None, "skip when max |input change| <= tolerance (0: never skip)"),
        Place::Float64(|u| Ok(u.tolerance), Some(|u, x| { u.tolerance = finite("tolerance", x)?; Ok(()) })),
    );
    SOLVES = 5 => custom(
        |r| float_var("solves", r, Causality::Local, None, vec![], None, "number of solves so far"),
        Place::Float64(|u| Ok(u.solves), None),
    );
    WORK = 6 => custom(
        |r| float_var("work", r, Causality::Parameter, Some(0.0), vec![], None, "busy-work iterations per solve"),
        Place::Float64(|u| Ok(u.work), Some(|u, w| {
            if !(0.0..=1e9).contains(&w) {
                return Err(UnitError::InvalidValue {
                    name: "work".into(),
                    reason: format!("{w} outside 0..=1e9"),
                });
            }
            u.work = w;
            Ok(())
        })),
    );
    NZ = 7 => custom(
        |r| size_var("nz", r, 1, "cells along z"),
        Place::UInt64(|u| Ok(u.size.nz), Some(|u, n| u.size.set(vr::NZ, n, u.initialized))),
    );
}

impl CoSimUnit for Relay {
    fmu_glue::dispatch_variables!();
    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        let n = self.size.n_values();
        self.input = vec![0.0; n];
        self.output = vec![0.0; n];
        self.initialized = true;
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.solve();
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _dt: f64) -> Result<StepReport, UnitError> {
        if self.tolerance > 0.0 {
            let change = self
                .input
                .iter()
                .zip(&self.solved_input)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            if change <= self.tolerance {
                return Ok(StepReport { skipped: true });
            }
        }
        self.solve();
        Ok(StepReport::default())
    }
    fn serialize_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.f64s(&self.input)
            .f64s(&self.solved_input)
            .f64s(&self.output)
            .f64(self.solves);
        w.finish()
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let n = self.size.n_values();
        let mut r = StateReader::new(state);
        let input = r.f64s(Some(n))?;
        let solved = r.f64s(Some(n))?;
        let output = r.f64s(Some(n))?;
        let solves = r.f64()?;
        r.finish()?;
        self.input = input;
        self.solved_input = solved;
        self.output = output;
        self.solves = solves;
        Ok(())
    }
}
