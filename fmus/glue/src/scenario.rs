//! The fmpy check scenario of an FMU and its native (in-process) reference
//! run, written as JSON for tests/fmpy/check_fmu.py.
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
use std::fmt::Write;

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
}

fn json_f64(x: f64) -> String {
    // Rust's shortest round-trip representation; Python's float() reads it
    // back bit for bit. JSON has no NaN/inf: they are an error upstream.
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "null".into()
    }
}

fn json_list(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| json_f64(x)).collect();
    format!("[{}]", items.join(","))
}

/// Runs the scenario natively and returns the JSON document
/// `{ "step", "steps", "stop_time", "parameters": {..}, "inputs": {..},
///    "outputs": { name: [row per communication point: [values..]] } }`.
pub fn reference_json<U: CoSimUnit + Default>(scenario: &Scenario) -> Result<String, String> {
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
    let mut rows: Vec<Vec<String>> = vec![Vec::new(); outputs.len()];
    let record = |inst: &Instance<U>, rows: &mut Vec<Vec<String>>| -> Result<(), String> {
        for (k, v) in outputs.iter().enumerate() {
            let row = match v.ty {
                VarType::Float64 => {
                    let mut buf = vec![0.0; inst.len_of(v)?];
                    inst.get_float64(&[v.vr], &mut buf)?;
                    if let Some(bad) = buf.iter().find(|x| !x.is_finite()) {
                        return Err(format!("output '{}' is not finite: {bad}", v.name));
                    }
                    json_list(&buf)
                }
                VarType::UInt64 => {
                    let mut buf = [0u64];
                    inst.get_uint64(&[v.vr], &mut buf)?;
                    format!("[{}]", buf[0])
                }
                VarType::Boolean => {
                    let mut buf = [false];
                    inst.get_boolean(&[v.vr], &mut buf)?;
                    format!("[{}]", buf[0])
                }
            };
            rows[k].push(row);
        }
        Ok(())
    };
    record(&inst, &mut rows)?;
    for m in 0..scenario.steps {
        let t = 0.0 + m as f64 * scenario.step;
        let next = 0.0 + (m + 1) as f64 * scenario.step;
        apply(&mut inst)?;
        inst.do_step(t, next - t)?;
        record(&inst, &mut rows)?;
    }
    let mut out = String::new();
    let stop = scenario.steps as f64 * scenario.step;
    write!(
        out,
        "{{\"model\":\"{}\",\"step\":{},\"steps\":{},\"stop_time\":{},",
        inst.info().model_name,
        json_f64(scenario.step),
        scenario.steps,
        json_f64(stop)
    )
    .expect("write to String");
    let params: Vec<String> = scenario
        .parameters
        .iter()
        .map(|(n, v)| format!("\"{n}\":{}", json_f64(*v)))
        .collect();
    write!(out, "\"parameters\":{{{}}},", params.join(",")).expect("write");
    let ins: Vec<String> = scenario
        .inputs
        .iter()
        .map(|(n, v)| format!("\"{n}\":{}", json_list(v)))
        .collect();
    write!(out, "\"inputs\":{{{}}},", ins.join(",")).expect("write");
    let outs: Vec<String> = outputs
        .iter()
        .zip(&rows)
        .map(|(v, r)| format!("\"{}\":[{}]", v.name, r.join(",")))
        .collect();
    write!(out, "\"outputs\":{{{}}}}}", outs.join(",")).expect("write");
    Ok(out)
}
