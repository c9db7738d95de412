//! `mock_cfd`: a stand-in for the CFD unit with its coupling interface and
//! realistic array sizes, for the coupling-overhead bench and Rokkam-order
//! tests. It publishes per phase and cell `alpha_s[n_phases, nz, nx]`
//! (alpha_total / n_phases, modulated by a travelling wave in time) and
//! `q_s` (constant per phase), takes the force `f_es_x`, `f_es_z` [N/m3] as
//! inputs (lagged, as in Rokkam's algorithm), accumulates the impulse they
//! give (`impulse` [N s/m3], sum over cells), and publishes a stable step
//! `max_stable_step` [s].

use super::state::{StateReader, StateWriter};
use super::{copy_out, float_var, scalar, size_var, MAX_MOCK_LEN};
use fmu_glue::{Causality, CoSimUnit, Dimension, StepReport, UnitError, UnitInfo, ValueRef};

const VR_NX: u32 = 0;
const VR_NZ: u32 = 1;
const VR_NPH: u32 = 2;
const VR_ALPHA_TOTAL: u32 = 3;
const VR_Q: u32 = 4;
const VR_ALPHA: u32 = 10;
const VR_QS: u32 = 11;
const VR_FX: u32 = 12;
const VR_FZ: u32 = 13;
const VR_IMPULSE: u32 = 14;
const VR_MAX_STEP: u32 = 15;

/// A CFD stand-in.
pub struct MockCfd {
    nx: u64,
    nz: u64,
    n_phases: u64,
    alpha_total: f64,
    q: f64,
    time: f64,
    alpha: Vec<f64>,
    q_s: Vec<f64>,
    f_x: Vec<f64>,
    f_z: Vec<f64>,
    impulse: f64,
}

impl Default for MockCfd {
    fn default() -> Self {
        Self {
            nx: 16,
            nz: 16,
            n_phases: 1,
            alpha_total: 0.4,
            q: -5.5e-4,
            time: 0.0,
            alpha: vec![],
            q_s: vec![],
            f_x: vec![],
            f_z: vec![],
            impulse: 0.0,
        }
    }
}

impl MockCfd {
    fn update(&mut self) {
        let (nx, nz) = (self.nx as usize, self.nz as usize);
        let per = self.alpha_total / self.n_phases as f64;
        for p in 0..self.n_phases as usize {
            for k in 0..nz {
                let wave =
                    0.05 * (2.0 * std::f64::consts::PI * (k as f64 / nz as f64 - self.time)).sin();
                for i in 0..nx {
                    self.alpha[(p * nz + k) * nx + i] = per * (1.0 + wave);
                }
            }
        }
    }
}

impl CoSimUnit for MockCfd {
    fn info(&self) -> UnitInfo {
        let cells = vec![
            Dimension::Structural(VR_NPH),
            Dimension::Structural(VR_NZ),
            Dimension::Structural(VR_NX),
        ];
        UnitInfo {
            model_name: "mock_cfd".into(),
            instantiation_token: "{mock-cfd-1}".into(),
            description: "CFD stand-in with the coupling interface".into(),
            default_step: 1e-3,
            variables: vec![
                size_var("nx", VR_NX, 16, "cells in x"),
                size_var("nz", VR_NZ, 16, "cells in z"),
                size_var("n_phases", VR_NPH, 1, "solid phases"),
                float_var(
                    "alpha_total",
                    VR_ALPHA_TOTAL,
                    Causality::Parameter,
                    Some(0.4),
                    vec![],
                    None,
                    "total solid volume fraction",
                ),
                float_var(
                    "q",
                    VR_Q,
                    Causality::Parameter,
                    Some(-5.5e-4),
                    vec![],
                    Some("C/m3"),
                    "charge density of every phase",
                ),
                float_var(
                    "alpha_s",
                    VR_ALPHA,
                    Causality::Output,
                    None,
                    cells.clone(),
                    None,
                    "solid volume fraction per phase and cell",
                ),
                float_var(
                    "q_s",
                    VR_QS,
                    Causality::Output,
                    None,
                    cells.clone(),
                    Some("C/m3"),
                    "charge density per phase and cell",
                ),
                float_var(
                    "f_es_x",
                    VR_FX,
                    Causality::Input,
                    Some(0.0),
                    cells.clone(),
                    Some("N/m3"),
                    "electrostatic force, x",
                ),
                float_var(
                    "f_es_z",
                    VR_FZ,
                    Causality::Input,
                    Some(0.0),
                    cells,
                    Some("N/m3"),
                    "electrostatic force, z",
                ),
                float_var(
                    "impulse",
                    VR_IMPULSE,
                    Causality::Output,
                    None,
                    vec![],
                    Some("N s/m3"),
                    "sum over cells and steps of |f| dt",
                ),
                float_var(
                    "max_stable_step",
                    VR_MAX_STEP,
                    Causality::Output,
                    None,
                    vec![],
                    Some("s"),
                    "largest stable step",
                ),
            ],
        }
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match vr {
            VR_ALPHA_TOTAL => self.alpha_total = scalar("alpha_total", vr, values)?,
            VR_Q => self.q = scalar("q", vr, values)?,
            VR_FX | VR_FZ => {
                let dst = if vr == VR_FX {
                    &mut self.f_x
                } else {
                    &mut self.f_z
                };
                if values.len() != dst.len() {
                    return Err(UnitError::WrongLength {
                        name: "f_es".into(),
                        vr,
                        expected: dst.len(),
                        got: values.len(),
                    });
                }
                dst.copy_from_slice(values);
            }
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        Ok(())
    }
    fn get_float64(&self, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match vr {
            VR_ALPHA => copy_out("alpha_s", vr, &self.alpha, out),
            VR_QS => copy_out("q_s", vr, &self.q_s, out),
            VR_FX => copy_out("f_es_x", vr, &self.f_x, out),
            VR_FZ => copy_out("f_es_z", vr, &self.f_z, out),
            VR_IMPULSE => copy_out("impulse", vr, &[self.impulse], out),
            VR_MAX_STEP => copy_out("max_stable_step", vr, &[1e-3], out),
            VR_ALPHA_TOTAL => copy_out("alpha_total", vr, &[self.alpha_total], out),
            VR_Q => copy_out("q", vr, &[self.q], out),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        if value == 0 || value > 1 << 16 {
            return Err(UnitError::InvalidValue {
                name: "size".into(),
                reason: format!("{value} outside 1..=65536"),
            });
        }
        match vr {
            VR_NX => self.nx = value,
            VR_NZ => self.nz = value,
            VR_NPH => self.n_phases = value,
            _ => return Err(UnitError::UnknownValueReference(vr)),
        }
        if self.nx * self.nz * self.n_phases > MAX_MOCK_LEN {
            return Err(UnitError::InvalidValue {
                name: "size".into(),
                reason: "too many cells".into(),
            });
        }
        Ok(())
    }
    fn get_uint64(&self, vr: ValueRef) -> Result<u64, UnitError> {
        match vr {
            VR_NX => Ok(self.nx),
            VR_NZ => Ok(self.nz),
            VR_NPH => Ok(self.n_phases),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        let n = (self.nx * self.nz * self.n_phases) as usize;
        self.time = start_time;
        self.alpha = vec![0.0; n];
        self.q_s = vec![self.q; n];
        self.f_x = vec![0.0; n];
        self.f_z = vec![0.0; n];
        self.update();
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<(), UnitError> {
        self.q_s.iter_mut().for_each(|q| *q = self.q);
        self.update();
        Ok(())
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        let force: f64 = self
            .f_x
            .iter()
            .zip(&self.f_z)
            .map(|(x, z)| x.hypot(*z))
            .sum();
        self.impulse += force * dt;
        self.time = t + dt;
        self.update();
        Ok(StepReport::default())
    }
    fn serialize_state(&self) -> Vec<u8> {
        let mut w = StateWriter::default();
        w.f64(self.time)
            .f64(self.impulse)
            .f64s(&self.f_x)
            .f64s(&self.f_z);
        w.0
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let n = self.f_x.len();
        let mut r = StateReader::new(state);
        let (time, impulse) = (r.f64()?, r.f64()?);
        let (fx, fz) = (r.f64s(n)?, r.f64s(n)?);
        r.finish()?;
        self.time = time;
        self.impulse = impulse;
        self.f_x = fx;
        self.f_z = fz;
        self.update();
        Ok(())
    }
}
