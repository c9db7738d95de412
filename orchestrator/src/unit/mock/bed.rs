//! `mock_bed`: steady fields of a bubbling bed with the CFD unit's output
//! names and shapes (`alpha_s`, `u_face`, `u_face_east`, `w_face`,
//! `w_face_north`, `theta`, all `[n_phases, ...]`), for testing the
//! tribocharge field unit without the CFD (planar, uniform grid on
//! [0, lx] x [0, lz]).
//!
//! - a_s = alpha_bed (1 - 0.2 sin^2(pi x/lx)) below `bed_height` (looser in
//!   the middle, where the bubbles rise), `alpha_freeboard` above;
//! - a solids circulation, up in the middle and down at both walls, from the
//!   stream function of the solid volume flux
//!   psi = Psi0 sin(2 pi x/lx) sin(pi min(z, H)/H), a_s u = dpsi/dz,
//!   a_s w = -dpsi/dx, taken as differences of psi at the cell corners, so
//!   that the discrete volume flux is divergence-free and zero on the
//!   boundary; the face velocity is that flux over the upwind a_s (the
//!   upwind mass flux of the field unit then satisfies the discrete solid
//!   continuity equation to round-off). Psi0 = circulation_speed alpha_bed H / pi;
//! - Theta = theta_wall + (theta_max - theta_wall) sin(pi x/lx) in the bed and
//!   theta_wall above (the expected 1e-3 to 1e-2 m^2/s^2 of a bubbling
//!   Geldart-B bed, physics.md 3.4).
//!
//! Every phase gets the same fields divided by n_phases (a_s) or equal (u, w, Theta).

use super::{finite, float_var, MAX_MOCK_LEN};
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::{Causality, CoSimUnit, Dimension, ModelFacts, Place, StepReport, UnitError};
use std::f64::consts::PI;

/// A steady bubbling-bed stand-in.
pub struct MockBed {
    nx: u64,
    nz: u64,
    n_phases: u64,
    lx: f64,
    lz: f64,
    bed_height: f64,
    alpha_bed: f64,
    alpha_freeboard: f64,
    circulation_speed: f64,
    theta_max: f64,
    theta_wall: f64,
    time: f64,
    alpha: Vec<f64>,
    u_face: Vec<f64>,
    u_face_east: Vec<f64>,
    w_face: Vec<f64>,
    w_face_north: Vec<f64>,
    theta: Vec<f64>,
}

impl Default for MockBed {
    fn default() -> Self {
        Self {
            nx: 8,
            nz: 16,
            n_phases: 1,
            lx: 0.1,
            lz: 0.4,
            bed_height: 0.2,
            alpha_bed: 0.45,
            alpha_freeboard: 1e-3,
            circulation_speed: 0.05,
            theta_max: 1e-2,
            theta_wall: 1e-3,
            time: 0.0,
            alpha: vec![],
            u_face: vec![],
            u_face_east: vec![],
            w_face: vec![],
            w_face_north: vec![],
            theta: vec![],
        }
    }
}

impl MockBed {
    fn set_size(&mut self, which: fmu_glue::ValueRef, value: u64) -> Result<(), UnitError> {
        let (mut nx, mut nz, mut n_phases) = (self.nx, self.nz, self.n_phases);
        match which {
            vr::NX => nx = value,
            vr::NZ => nz = value,
            _ => n_phases = value,
        }
        if value == 0 || value > 1 << 16 || nx * nz * n_phases > MAX_MOCK_LEN {
            return Err(UnitError::InvalidValue {
                name: match which {
                    vr::NX => "nx",
                    vr::NZ => "nz",
                    _ => "n_phases",
                }
                .into(),
                reason: format!("{value}: sizes 1..=65536, at most {MAX_MOCK_LEN} values"),
            });
        }
        (self.nx, self.nz, self.n_phases) = (nx, nz, n_phases);
        Ok(())
    }

    /// Fills every output array.
    fn fill(&mut self) {
        let (nx, nz, np) = (self.nx as usize, self.nz as usize, self.n_phases as usize);
        let (dx, dz) = (self.lx / nx as f64, self.lz / nz as f64);
        let h = self.bed_height;
        let psi0 = self.circulation_speed * self.alpha_bed * h / PI;
        let psi = |i: usize, k: usize| {
            let (x, z) = (i as f64 * dx, (k as f64 * dz).min(h));
            psi0 * (2.0 * PI * x / self.lx).sin() * (PI * z / h).sin()
        };
        let alpha = |i: usize, k: usize| {
            let (x, z) = ((i as f64 + 0.5) * dx, (k as f64 + 0.5) * dz);
            if z < h {
                self.alpha_bed * (1.0 - 0.2 * (PI * x / self.lx).sin().powi(2))
            } else {
                self.alpha_freeboard
            }
        };
        let theta = |i: usize, k: usize| {
            let (x, z) = ((i as f64 + 0.5) * dx, (k as f64 + 0.5) * dz);
            if z < h {
                self.theta_wall + (self.theta_max - self.theta_wall) * (PI * x / self.lx).sin()
            } else {
                self.theta_wall
            }
        };
        // Volume flux over the upwind a_s (0 on boundary faces: psi = 0 there).
        let over_upwind = |flux: f64, a_minus: f64, a_plus: f64| {
            let a = if flux > 0.0 { a_minus } else { a_plus };
            if flux == 0.0 || a <= 0.0 {
                0.0
            } else {
                flux / a
            }
        };
        let n = nx * nz;
        for s in 0..np {
            for k in 0..nz {
                for i in 0..nx {
                    let c = s * n + k * nx + i;
                    self.alpha[c] = alpha(i, k) / np as f64;
                    self.theta[c] = theta(i, k);
                    let fx = (psi(i, k + 1) - psi(i, k)) / dz;
                    self.u_face[c] = if i == 0 {
                        0.0
                    } else {
                        over_upwind(fx, alpha(i - 1, k), alpha(i, k))
                    };
                    let fz = -(psi(i + 1, k) - psi(i, k)) / dx;
                    self.w_face[c] = if k == 0 {
                        0.0
                    } else {
                        over_upwind(fz, alpha(i, k - 1), alpha(i, k))
                    };
                }
                self.u_face_east[s * nz + k] = 0.0;
            }
            for i in 0..nx {
                self.w_face_north[s * nx + i] = 0.0;
            }
        }
    }
}

/// (n_phases, nz, nx).
const CELLS: &[fmu_glue::ValueRef] = &[vr::NPH, vr::NZ, vr::NX];

fn parameter(
    name: &str,
    r: u32,
    start: f64,
    unit: Option<&str>,
    description: &str,
) -> fmu_glue::Variable {
    float_var(
        name,
        r,
        Causality::Parameter,
        Some(start),
        vec![],
        unit,
        description,
    )
}

fn output(
    name: &str,
    r: u32,
    dims: Vec<Dimension>,
    unit: Option<&str>,
    description: &str,
) -> fmu_glue::Variable {
    float_var(name, r, Causality::Output, None, dims, unit, description)
}

fmu_glue::variables! {
    unit MockBed, facts ModelFacts {
        model_name: "mock_bed",
        instantiation_token: "{mock-bed-1}",
        description: "Steady bubbling-bed fields with the CFD unit's output names",
        default_step: 1e-2,
    };
    NX = 0 => structural("nx", "cells in x", |u| Ok(u.nx), |u, n| u.set_size(vr::NX, n));
    NZ = 1 => structural("nz", "cells in z", |u| Ok(u.nz), |u, n| u.set_size(vr::NZ, n));
    NPH = 2 => structural("n_phases", "solid phases", |u| Ok(u.n_phases), |u, n| u.set_size(vr::NPH, n));
    LX = 3 => custom(
        |r| parameter("lx", r, 0.1, Some("m"), "domain width"),
        Place::Float64(|u| Ok(u.lx), Some(|u, x| { u.lx = positive("lx", x)?; Ok(()) })),
    );
    LZ = 4 => custom(
        |r| parameter("lz", r, 0.4, Some("m"), "domain height"),
        Place::Float64(|u| Ok(u.lz), Some(|u, x| { u.lz = positive("lz", x)?; Ok(()) })),
    );
    BED_HEIGHT = 5 => custom(
        |r| parameter("bed_height", r, 0.2, Some("m"), "bed height H"),
        Place::Float64(|u| Ok(u.bed_height), Some(|u, x| { u.bed_height = positive("bed_height", x)?; Ok(()) })),
    );
    ALPHA_BED = 6 => custom(
        |r| parameter("alpha_bed", r, 0.45, None, "total a_s at the walls in the bed"),
        Place::Float64(|u| Ok(u.alpha_bed), Some(|u, x| { u.alpha_bed = fraction("alpha_bed", x)?; Ok(()) })),
    );
    ALPHA_FREEBOARD = 7 => custom(
        |r| parameter("alpha_freeboard", r, 1e-3, None, "total a_s above the bed"),
        Place::Float64(|u| Ok(u.alpha_freeboard), Some(|u, x| { u.alpha_freeboard = fraction("alpha_freeboard", x)?; Ok(()) })),
    );
    CIRCULATION = 8 => custom(
        |r| parameter("circulation_speed", r, 0.05, Some("m/s"), "scale of the solids circulation velocity"),
        Place::Float64(|u| Ok(u.circulation_speed), Some(|u, x| { u.circulation_speed = finite("circulation_speed", x)?; Ok(()) })),
    );
    THETA_MAX = 9 => custom(
        |r| parameter("theta_max", r, 1e-2, Some("m2/s2"), "Theta in the middle of the bed"),
        Place::Float64(|u| Ok(u.theta_max), Some(|u, x| { u.theta_max = non_negative("theta_max", x)?; Ok(()) })),
    );
    THETA_WALL = 10 => custom(
        |r| parameter("theta_wall", r, 1e-3, Some("m2/s2"), "Theta at the walls and above the bed"),
        Place::Float64(|u| Ok(u.theta_wall), Some(|u, x| { u.theta_wall = non_negative("theta_wall", x)?; Ok(()) })),
    );
    ALPHA = 20 => custom(
        |r| output("alpha_s", r, Dimension::shape(CELLS), None, "solid volume fraction per phase and cell"),
        Place::Float64Array(|u| Ok(&u.alpha), None),
    );
    U_FACE = 21 => custom(
        |r| output("u_face", r, Dimension::shape(CELLS), Some("m/s"), "solids x velocity on the west face of each cell"),
        Place::Float64Array(|u| Ok(&u.u_face), None),
    );
    U_FACE_EAST = 22 => custom(
        |r| output("u_face_east", r, vec![Dimension::Structural(vr::NPH), Dimension::Structural(vr::NZ)], Some("m/s"), "solids x velocity on the east boundary face of each row"),
        Place::Float64Array(|u| Ok(&u.u_face_east), None),
    );
    W_FACE = 23 => custom(
        |r| output("w_face", r, Dimension::shape(CELLS), Some("m/s"), "solids z velocity on the south face of each cell"),
        Place::Float64Array(|u| Ok(&u.w_face), None),
    );
    W_FACE_NORTH = 24 => custom(
        |r| output("w_face_north", r, vec![Dimension::Structural(vr::NPH), Dimension::Structural(vr::NX)], Some("m/s"), "solids z velocity on the top boundary face of each column"),
        Place::Float64Array(|u| Ok(&u.w_face_north), None),
    );
    THETA = 25 => custom(
        |r| output("theta", r, Dimension::shape(CELLS), Some("m2/s2"), "granular temperature per phase and cell"),
        Place::Float64Array(|u| Ok(&u.theta), None),
    );
}

fn positive(name: &str, x: f64) -> Result<f64, UnitError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(UnitError::InvalidValue {
            name: name.into(),
            reason: format!("{x} must be finite and > 0"),
        })
    }
}

fn non_negative(name: &str, x: f64) -> Result<f64, UnitError> {
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(UnitError::InvalidValue {
            name: name.into(),
            reason: format!("{x} must be finite and >= 0"),
        })
    }
}

fn fraction(name: &str, x: f64) -> Result<f64, UnitError> {
    if (0.0..1.0).contains(&x) {
        Ok(x)
    } else {
        Err(UnitError::InvalidValue {
            name: name.into(),
            reason: format!("{x} must be in [0, 1)"),
        })
    }
}

impl CoSimUnit for MockBed {
    fmu_glue::dispatch_variables!();
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        let (nx, nz, np) = (self.nx as usize, self.nz as usize, self.n_phases as usize);
        self.time = start_time;
        self.alpha = vec![0.0; np * nx * nz];
        self.u_face = vec![0.0; np * nx * nz];
        self.w_face = vec![0.0; np * nx * nz];
        self.theta = vec![0.0; np * nx * nz];
        self.u_face_east = vec![0.0; np * nz];
        self.w_face_north = vec![0.0; np * nx];
        self.fill();
        Ok(())
    }
    fn do_step(&mut self, t: f64, dt: f64) -> Result<StepReport, UnitError> {
        self.time = t + dt;
        Ok(StepReport::default())
    }
    fn serialize_state(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.f64(self.time);
        w.finish()
    }
    fn deserialize_state(&mut self, state: &[u8]) -> Result<(), UnitError> {
        let mut r = StateReader::new(state);
        let time = r.f64()?;
        r.finish()?;
        self.time = time;
        Ok(())
    }
}
