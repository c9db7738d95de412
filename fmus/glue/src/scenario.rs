//! The fixed scenario of an FMU's regression reference and its native
//! (in-process) run; [`crate::reference_csv`] keeps the result as CSV beside
//! the FMU crate, and tests/fmpy/check_fmu.py runs the same scenario in fmpy.
//!
//! The native run drives the same [`Instance`] state machine the C API
//! uses, with the call sequence of fmpy 0.3.32's `simulateCS`: parameters in
//! Instantiated, inputs in Initialization Mode, then at every communication
//! point t_m = m * dt (computed as fmpy does: `start + m * interval`) the
//! inputs are set and the step t_m -> t_{m+1} is taken. Inputs are constant
//! in time, so fmpy's linear interpolation of the input table is exact.

use crate::instance::Instance;
use crate::unit::CoSimUnit;
use crate::variable::{Causality, VarType};

/// What fmpy is asked to do, with values by variable name.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Communication step [s].
    pub step: f64,
    /// Number of steps.
    pub steps: usize,
    /// Scalar Float64 parameters to set (start_values in fmpy).
    pub parameters: Vec<(String, f64)>,
    /// Float64 inputs (full arrays at the default sizes), held constant.
    pub inputs: Vec<(String, Vec<f64>)>,
    /// Relative tolerance of the comparison with the committed reference:
    /// a value passes when it is within `tolerance` times the largest
    /// magnitude of its variable in the reference (see
    /// [`crate::reference_csv`]).
    pub tolerance: f64,
}

/// The native run of a scenario: every output at every communication point.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioRun {
    /// The unit's model name.
    pub model_name: String,
    /// Communication points t_m = 0 + m * step [s], m = 0..=steps.
    pub times: Vec<f64>,
    /// Every output (causality output), in value-reference order: its name
    /// and its values at each communication point (row-major for arrays;
    /// Booleans as 0 or 1, UInt64 as f64).
    pub outputs: Vec<(String, Vec<Vec<f64>>)>,
}

/// Runs the scenario natively through [`Instance`] (see the module docs for
/// the call sequence) and records every output at every communication
/// point. A non-finite Float64 output is an error.
pub fn run<U: CoSimUnit + Default>(scenario: &Scenario) -> Result<ScenarioRun, String> {
    let mut inst = Instance::<U>::new();
    let vr_of = |inst: &Instance<U>, name: &str| {
        inst.info()
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.vr)
            .ok_or_else(|| format!("scenario names unknown variable '{name}'"))
    };
    for (name, value) in &scenario.parameters {
        let vr = vr_of(&inst, name)?;
        inst.set_float64(&[vr], &[*value])?;
    }
    inst.enter_initialization_mode(0.0)?;
    let inputs: Vec<(u32, Vec<f64>)> = scenario
        .inputs
        .iter()
        .map(|(n, v)| Ok((vr_of(&inst, n)?, v.clone())))
        .collect::<Result<_, String>>()?;
    let apply = |inst: &mut Instance<U>| -> Result<(), String> {
        for (vr, v) in &inputs {
            inst.set_float64(&[*vr], v)?;
        }
        Ok(())
    };
    apply(&mut inst)?;
    inst.exit_initialization_mode()?;
    let outputs: Vec<_> = inst
        .info()
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .cloned()
        .collect();
    let mut rows: Vec<Vec<Vec<f64>>> = vec![Vec::new(); outputs.len()];
    let record = |inst: &Instance<U>, rows: &mut Vec<Vec<Vec<f64>>>| -> Result<(), String> {
        for (k, v) in outputs.iter().enumerate() {
            let row = match v.ty {
                VarType::Float64 => {
                    let mut buf = vec![0.0; inst.len_of(v)?];
                    inst.get_float64(&[v.vr], &mut buf)?;
                    if let Some(bad) = buf.iter().find(|x| !x.is_finite()) {
                        return Err(format!("output '{}' is not finite: {bad}", v.name));
                    }
                    buf
                }
                VarType::UInt64 => {
                    let mut buf = [0u64];
                    inst.get_uint64(&[v.vr], &mut buf)?;
                    vec![buf[0] as f64]
                }
                VarType::Boolean => {
                    let mut buf = [false];
                    inst.get_boolean(&[v.vr], &mut buf)?;
                    vec![f64::from(u8::from(buf[0]))]
                }
            };
            rows[k].push(row);
        }
        Ok(())
    };
    record(&inst, &mut rows)?;
    let mut times = vec![0.0];
    for m in 0..scenario.steps {
        let t = 0.0 + m as f64 * scenario.step;
        let next = 0.0 + (m + 1) as f64 * scenario.step;
        apply(&mut inst)?;
        inst.do_step(t, next - t)?;
        record(&inst, &mut rows)?;
        times.push(next);
    }
    Ok(ScenarioRun {
        model_name: inst.info().model_name.clone(),
        times,
        outputs: outputs
            .iter()
            .zip(rows)
            .map(|(v, r)| (v.name.clone(), r))
            .collect(),
    })
}
