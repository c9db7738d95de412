//! `mock_cfd`: a stand-in for the CFD unit with its coupling interface and
//! realistic array sizes, for the coupling-overhead bench and Rokkam-order
//! tests. It publishes per phase and cell `alpha_s[n_phases, nz, nx]`
//! (alpha_total / n_phases, modulated by a travelling wave in time) and
//! `q_s` (constant per phase), takes the force `f_es_x`, `f_es_z` [N/m3] as
//! inputs (lagged, as in Rokkam's algorithm), accumulates the impulse they
//! give (`impulse` [N s/m3], sum over cells), and publishes a stable step
//! `max_stable_step` [s].

use super::{finite, float_var, MAX_MOCK_LEN};
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{Causality, CoSimUnit, Dimension, ModelFacts, Place, StepReport, UnitError};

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
    /// Sets the structural size `which` (nx, nz or n_phases): 1..=65536, at
    /// most MAX_MOCK_LEN values per array.
    fn set_size(&mut self, which: fmu_glue::ValueRef, value: u64) -> Result<(), UnitError> {
        if value == 0 || value > 1 << 16 {
            return Err(UnitError::InvalidValue {
                name: "size".into(),
                reason: format!("{value} outside 1..=65536"),
            });
        }
        let (mut nx, mut nz, mut n_phases) = (self.nx, self.nz, self.n_phases);
        match which {
            vr::NX => nx = value,
            vr::NZ => nz = value,
            _ => n_phases = value,
        }
        if nx * nz * n_phases > MAX_MOCK_LEN {
            return Err(UnitError::InvalidValue {
                name: "size".into(),
                reason: "too many cells".into(),
            });
        }
        (self.nx, self.nz, self.n_phases) = (nx, nz, n_phases);
        Ok(())
    }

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

/// (n_phases, nz, nx).
const CELLS: &[fmu_glue::ValueRef] = &[vr::NPH, vr::NZ, vr::NX];

fmu_glue::variables! {
    unit MockCfd, facts ModelFacts {
        model_name: "mock_cfd",
        instantiation_token: "{mock-cfd-1}",
        description: "CFD stand-in with the coupling interface",
        default_step: 1e-3,
    };
    NX = 0 => structural("nx", "cells in x", |u| Ok(u.nx), |u, n| u.set_size(vr::NX, n));
    NZ = 1 => structural("nz", "cells in z", |u| Ok(u.nz), |u, n| u.set_size(vr::NZ, n));
    NPH = 2 => structural("n_phases", "solid phases", |u| Ok(u.n_phases), |u, n| u.set_size(vr::NPH, n));
    ALPHA_TOTAL = 3 => custom(
        |r| float_var("alpha_total", r, Causality::Parameter, Some(0.4), vec![], None, "total solid volume fraction"),
        Place::Float64(|u| Ok(u.alpha_total), Some(|u, x| { u.alpha_total = finite("alpha_total", x)?; Ok(()) })),
    );
    Q = 4 => custom(
        |r| float_var("q", r, Causality::Parameter, Some(-5.5e-4), vec![], Some("C/m3"), "charge density of every phase"),
        Place::Float64(|u| Ok(u.q), Some(|u, x| { u.q = finite("q", x)?; Ok(()) })),
    );
    ALPHA = 10 => custom(
        |r| float_var("alpha_s", r, Causality::Output, None, Dimension::shape(CELLS), None, "solid volume fraction per phase and cell"),
        Place::Float64Array(|u| Ok(&u.alpha), None),
    );
    QS = 11 => custom(
        |r| float_var("q_s", r, Causality::Output, None, Dimension::shape(CELLS), Some("C/m3"), "charge density per phase and cell"),
        Place::Float64Array(|u| Ok(&u.q_s), None),
    );
    FX = 12 => custom(
        |r| float_var("f_es_x", r, Causality::Input, Some(0.0), Dimension::shape(CELLS), Some("N/m3"), "electrostatic force, x"),
        Place::Float64Array(|u| Ok(&u.f_x), Some(|u, v| { u.f_x.copy_from_slice(v); Ok(()) })),
    );
    FZ = 13 => custom(
        |r| float_var("f_es_z", r, Causality::Input, Some(0.0), Dimension::shape(CELLS), Some("N/m3"), "electrostatic force, z"),
        Place::Float64Array(|u| Ok(&u.f_z), Some(|u, v| { u.f_z.copy_from_slice(v); Ok(()) })),
    );
    IMPULSE = 14 => custom(
        |r| float_var("impulse", r, Causality::Output, None, vec![], Some("N s/m3"), "sum over cells and steps of |f| dt"),
        Place::Float64(|u| Ok(u.impulse), None),
    );
    MAX_STEP = 15 => custom(
        |r| float_var("max_stable_step", r, Causality::Output, None, vec![], Some("s"), "largest stable step"),
        Place::Float64(|_| Ok(1e-3), None),
    );
}

impl CoSimUnit for MockCfd {
    fmu_glue::dispatch_variables!();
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
        let mut w = StateWriter::new();
        w.f64(self.time)
            .f64(self.impulse)
            .f64s(&self.f_x)
            .f64s(&self.f_z);
        w.finish()
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let n = self.f_x.len();
        let mut r = StateReader::new(state);
        let (time, impulse) = (r.f64()?, r.f64()?);
        let (fx, fz) = (r.f64s(Some(n))?, r.f64s(Some(n))?);
        r.finish()?;
        self.time = time;
        self.impulse = impulse;
        self.f_x = fx;
        self.f_z = fz;
        self.update();
        Ok(())
    }
}
