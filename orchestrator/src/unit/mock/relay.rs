//! `mock_relay`: `output = gain * input` (fields `[nz, nx]`), evaluated in each
//! step from the input as set before the step. With `tolerance > 0` it skips
//! the "solve" (reports `StepReport::skipped`) when no input value changed by
//! more than the tolerance since the last solve; `work` adds busy work per
//! solve so that skipping saves measurable time.

use super::field_size::FieldSize;
use super::state::{StateReader, StateWriter};
use super::{copy_out, float_var, scalar};
use fmu_glue::{Causality, CoSimUnit, StepReport, UnitError, UnitInfo, ValueRef};

const VR_N: u32 = 0;
const VR_GAIN: u32 = 1;
const VR_INPUT: u32 = 2;
const VR_OUTPUT: u32 = 3;
const VR_TOLERANCE: u32 = 4;
const VR_SOLVES: u32 = 5;
const VR_WORK: u32 = 6;
const VR_NZ: u32 = 7;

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
            size: FieldSize::new(VR_N, VR_NZ),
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

impl CoSimUnit for Relay {
    fn info(&self) -> UnitInfo {
        UnitInfo {
            model_name: "mock_relay".into(),
            instantiation_token: "{mock-relay-1}".into(),
            description: "output = gain * input".into(),
            default_step: 1e-3,
            variables: self
                .size
                .vars()
                .into_iter()
                .chain([
                    float_var(
                        "gain",
                        VR_GAIN,
                        Causality::Parameter,
                        Some(1.0),
                        vec![],
                        None,
                        "output / input",
                    ),
                    float_var(
                        "input",
                        VR_INPUT,
                        Causality::Input,
                        None,
                        self.size.dimensions(),
                        None,
                        "input field [nz, nx]",
                    ),
                    float_var(
                        "output",
                        VR_OUTPUT,
                        Causality::Output,
                        None,
                        self.size.dimensions(),
                        None,
                        "gain * input",
                    ),
                    float_var(
                        "tolerance",
                        VR_TOLERANCE,
                        Causality::Parameter,
                        Some(0.0),
                        vec![],
                        None,
                        "skip when max |input change| <= tolerance (0: never skip)",
                    ),
                    float_var(
                        "solves",
                        VR_SOLVES,
                        Causality::Local,
                        None,
                        vec![],
                        None,
                        "number of solves so far",
                    ),
                    float_var(
                        "work",
                        VR_WORK,
                        Causality::Parameter,
                        Some(0.0),
                        vec![],
                        None,
                        "busy-work iterations per solve",
                    ),
                ])
                .collect(),
        }
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            VR_GAIN => self.gain = scalar("gain", vr, values)?,
            VR_TOLERANCE => self.tolerance = scalar("tolerance", vr, values)?,
            VR_WORK => {
                let w = scalar("work", vr, values)?;
                if !(0.0..=1e9).contains(&w) {
                    return Err(UnitError::InvalidValue {
                        name: "work".into(),
                        reason: format!("{w} outside 0..=1e9"),
                    });
                }
                self.work = w;
            }
            VR_INPUT => {
                if !self.initialized {
                    return Err(UnitError::NotAllowed("input before initialization".into()));
                }
                if values.len() != self.input.len() {
                    return Err(UnitError::WrongLength {
                        name: "input".into(),
                        vr,
                        expected: self.input.len(),
                        got: values.len(),
                    });
                }
                self.input.copy_from_slice(values);
            }
            VR_OUTPUT | VR_SOLVES => return Err(UnitError::NotAllowed("not settable".into())),
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            VR_GAIN => copy_out("gain", vr, &[self.gain], out),
            VR_TOLERANCE => copy_out("tolerance", vr, &[self.tolerance], out),
            VR_WORK => copy_out("work", vr, &[self.work], out),
            VR_INPUT => copy_out("input", vr, &self.input, out),
            VR_OUTPUT => copy_out("output", vr, &self.output, out),
            VR_SOLVES => copy_out("solves", vr, &[self.solves], out),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        self.size.set(vr, value, self.initialized)
    }
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        self.size.get(vr)
    }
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
        let mut w = StateWriter::default();
        w.f64s(&self.input)
            .f64s(&self.solved_input)
            .f64s(&self.output)
            .f64(self.solves);
        w.0
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let n = self.size.n_values();
        let mut r = StateReader::new(state);
        let input = r.f64s(n)?;
        let solved = r.f64s(n)?;
        let output = r.f64s(n)?;
        let solves = r.f64()?;
        r.finish()?;
        self.input = input;
        self.solved_input = solved;
        self.output = output;
        self.solves = solves;
        Ok(())
    }
}
