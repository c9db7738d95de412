//! A reference unit with an exact solution, to prove the glue (C API, state
//! machine, XML, packaging, fmpy) independently of the physics units.
//!
//! `Decay`: `n` independent first-order relaxations toward an input,
//! dx_i/dt = -k (x_i - u_i), advanced exactly over each step with u held
//! constant: x_i(t + dt) = u_i + (x_i(t) - u_i) exp(-k dt).

use crate::error::UnitError;
use crate::state_bytes::{StateReader, StateWriter};
use crate::unit::{CoSimUnit, StepReport, UnitInfo};
use crate::variable::{Dimension, ValueRef, VarType, Variability, Variable};

/// Value references of [`Decay`].
pub mod vr {
    use crate::variable::ValueRef;
    pub const TIME: ValueRef = 0;
    pub const N: ValueRef = 1;
    pub const K: ValueRef = 2;
    pub const X0: ValueRef = 3;
    pub const U: ValueRef = 4;
    pub const X: ValueRef = 5;
    pub const X_SUM: ValueRef = 6;
    pub const STEPS: ValueRef = 7;
    pub const SKIPPED: ValueRef = 8;
    pub const PANIC_ON_STEP: ValueRef = 9;
}

/// Default number of relaxations (structural parameter `n`).
pub const DEFAULT_N: u64 = 3;
/// Default rate `k` [1/s].
pub const DEFAULT_K: f64 = 2.0;
/// Default initial value `x0`.
pub const DEFAULT_X0: f64 = 1.0;

/// `n` exact relaxations toward the input `u` (see the module docs).
#[derive(Debug, Clone)]
pub struct Decay {
    /// Number of relaxations (array length).
    n: u64,
    /// Relaxation rate [1/s].
    k: f64,
    /// Initial value of every x_i (dimensionless).
    x0: f64,
    /// Target values u_i (input).
    u: Vec<f64>,
    /// State x_i (output); empty before initialization.
    x: Vec<f64>,
    steps: u64,
    skipped: bool,
    /// Test hook: when true the next step panics (proves that no panic
    /// crosses the C boundary).
    panic_on_step: bool,
}

impl Default for Decay {
    fn default() -> Self {
        Self {
            n: DEFAULT_N,
            k: DEFAULT_K,
            x0: DEFAULT_X0,
            u: vec![0.0; DEFAULT_N as usize],
            x: Vec::new(),
            steps: 0,
            skipped: false,
            panic_on_step: false,
        }
    }
}

impl Decay {
    fn initialized(&self) -> bool {
        !self.x.is_empty()
    }

    fn check_len(&self, vr: ValueRef, name: &str, got: usize) -> Result<(), UnitError> {
        if got == self.n as usize {
            Ok(())
        } else {
            Err(UnitError::WrongLength {
                name: name.into(),
                vr,
                expected: self.n as usize,
                got,
            })
        }
    }
}

fn scalar(vr: ValueRef, name: &str, v: &[f64]) -> Result<f64, UnitError> {
    match v {
        [x] => Ok(*x),
        _ => Err(UnitError::WrongLength {
            name: name.into(),
            vr,
            expected: 1,
            got: v.len(),
        }),
    }
}

impl CoSimUnit for Decay {
    fn info(&self) -> UnitInfo {
        let n = Dimension::Structural(vr::N);
        let mut panic_hook = Variable::parameter(
            vr::PANIC_ON_STEP,
            "panic_on_step",
            0.0,
            None,
            "Test hook: the next step panics",
        );
        panic_hook.ty = VarType::Boolean;
        panic_hook.variability = Variability::Tunable;
        panic_hook.start = crate::variable::Start::Boolean(false);
        UnitInfo {
            model_name: "decay".into(),
            instantiation_token: "{tribobed-decay-reference-1}".into(),
            description: "Reference unit: n exact relaxations dx/dt = -k (x - u)".into(),
            default_step: 0.1,
            variables: vec![
                Variable::time(vr::TIME),
                Variable::structural(vr::N, "n", DEFAULT_N, "Number of relaxations"),
                Variable::parameter(vr::K, "k", DEFAULT_K, Some("1/s"), "Relaxation rate"),
                Variable::parameter(vr::X0, "x0", DEFAULT_X0, None, "Initial value of every x"),
                Variable::input(vr::U, "u", vec![0.0], None, vec![n], "Target values"),
                Variable::output(vr::X, "x", None, vec![n], "Relaxing values"),
                Variable::output(vr::X_SUM, "x_sum", None, vec![], "Sum of x"),
                Variable::discrete_output(vr::STEPS, "steps", VarType::UInt64, "Steps taken"),
                Variable::discrete_output(
                    vr::SKIPPED,
                    "skipped",
                    VarType::Boolean,
                    "Last step changed nothing (x == u)",
                ),
                panic_hook,
            ],
        }
    }

    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            vr::K => {
                let k = scalar(vr, "k", values)?;
                if !(k >= 0.0 && k.is_finite()) {
                    return Err(UnitError::InvalidValue {
                        name: "k".into(),
                        reason: format!("{k} must be finite and >= 0"),
                    });
                }
                self.k = k;
            }
            vr::X0 => self.x0 = scalar(vr, "x0", values)?,
            vr::U => {
                self.check_len(vr, "u", values.len())?;
                self.u.copy_from_slice(values);
            }
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }

    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            vr::K => out.copy_from_slice(&[self.k]),
            vr::X0 => out.copy_from_slice(&[self.x0]),
            vr::U => {
                self.check_len(vr, "u", out.len())?;
                out.copy_from_slice(&self.u);
            }
            vr::X => {
                self.check_len(vr, "x", out.len())?;
                if !self.initialized() {
                    return Err(UnitError::NotAllowed("x before initialization".into()));
                }
                out.copy_from_slice(&self.x);
            }
            vr::X_SUM => {
                if out.len() != 1 {
                    return Err(UnitError::WrongLength {
                        name: "x_sum".into(),
                        vr,
                        expected: 1,
                        got: out.len(),
                    });
                }
                out[0] = self.x.iter().sum();
            }
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }

    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        match vr {
            vr::N => {
                if value == 0 || value > 1 << 24 {
                    return Err(UnitError::InvalidValue {
                        name: "n".into(),
                        reason: format!("{value} must be in 1..=2^24"),
                    });
                }
                if self.initialized() {
                    return Err(UnitError::NotAllowed("n after initialization".into()));
                }
                self.n = value;
                self.u = vec![0.0; value as usize];
                Ok(())
            }
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        match vr {
            vr::N => Ok(self.n),
            vr::STEPS => Ok(self.steps),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        match vr {
            vr::PANIC_ON_STEP => {
                self.panic_on_step = value;
                Ok(())
            }
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn get_boolean(&self, vr: ValueRef) -> Result<bool, UnitError> {
        match vr {
            vr::SKIPPED => Ok(self.skipped),
            vr::PANIC_ON_STEP => Ok(self.panic_on_step),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn enter_initialization(&mut self, _start_time: f64) -> Result<(), UnitError> {
        self.x = vec![self.x0; self.n as usize];
        Ok(())
    }

    fn do_step(&mut self, _t: f64, dt: f64) -> Result<StepReport, UnitError> {
        if self.panic_on_step {
            panic!("deliberate panic (panic_on_step = true)");
        }
        let decay = (-self.k * dt).exp();
        let mut changed = false;
        for (x, &u) in self.x.iter_mut().zip(&self.u) {
            let new = u + (*x - u) * decay;
            changed |= new != *x;
            *x = new;
        }
        self.steps += 1;
        self.skipped = !changed;
        Ok(StepReport {
            skipped: self.skipped,
        })
    }

    fn serialize_state(&self) -> Vec<u8> {
        StateWriter::new()
            .u64(self.n)
            .f64(self.k)
            .f64(self.x0)
            .f64s(&self.u)
            .f64s(&self.x)
            .u64(self.steps)
            .bool(self.skipped)
            .bool(self.panic_on_step)
            .finish()
    }

    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        let n = r.u64()?;
        if n != self.n {
            return Err(UnitError::InvalidState(format!(
                "state has n = {n}, this instance n = {}",
                self.n
            )));
        }
        let k = r.f64()?;
        let x0 = r.f64()?;
        let u = r.f64s(Some(n as usize))?;
        let x = r.f64s(Some(n as usize))?;
        let steps = r.u64()?;
        let skipped = r.bool()?;
        let panic_on_step = r.bool()?;
        r.finish()?;
        // All read and checked: only now change the unit.
        *self = Self {
            n,
            k,
            x0,
            u,
            x,
            steps,
            skipped,
            panic_on_step,
        };
        Ok(())
    }
}

/// The regression reference of the reference FMU (tests/data/decay_*.csv,
/// native and fmpy): non-default rate, mixed targets; exact solution, so a
/// tolerance of 1e-12 of each variable's largest magnitude.
pub fn reference_scenario() -> crate::scenario::Scenario {
    crate::scenario::Scenario {
        step: 0.05,
        steps: 20,
        tolerance: 1e-12,
        parameters: vec![("k".into(), 3.5), ("x0".into(), -0.25)],
        inputs: vec![("u".into(), vec![1.0, -2.0, 0.125])],
    }
}
