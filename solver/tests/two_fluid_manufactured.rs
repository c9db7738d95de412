//! A manufactured steady solution of the two-fluid equations (gas + one
//! solid phase, variable volume fraction), planar and axisymmetric r-z: the
//! discrete solution must converge to it at second order.
//!
//! Construction (closed box of side L, walls all round; the axis on the west
//! side in r-z):
//! - a_s(x, z) smooth in [0.15, 0.25] (so a_g > 0.7: the Wen-Yu branch of the
//!   default drag law, away from its switch, and far from the friction onset);
//! - Theta(x, z) smooth, held fixed (`GranularTemperatureModel::Prescribed`),
//!   so the solids pressure and viscosities are known closures of the fields;
//! - each phase's volume flux a_k U_k is the curl of a stream function that
//!   vanishes with its normal derivative on the walls (and goes as r^2 at the
//!   axis): both continuity equations hold exactly with no mass source, and
//!   both phases stick to the walls;
//! - the gas pressure p(x, z) smooth.
//!
//! The momentum source of each phase is the residual of its continuous
//! momentum equation for these fields, with the model's own closures
//! (drag, g0, kinetic-theory pressure and viscosities) evaluated pointwise
//! and the derivatives of the closure-weighted terms taken by fourth-order
//! central differences (truncation ~1e-12 of the field scales, far below the
//! discretization error). It enters through `set_phase_force` on the
//! velocity faces. The model starts from the exact fields sampled on the
//! grid and is marched to its steady state; the error of the steady
//! discrete state against the exact fields must fall at L2 order >= 1.8
//! between 16^2 and 128^2 cells (issue 8), with second-order (van Leer)
//! convection of both momentum and volume fraction.
//!
//! The continuous equations the model discretizes (momentum.rs), steady,
//! phase k (gas g, solid s), with K the exchange coefficient:
//!
//! ```text
//!   rho_k a_k (U_k . grad) U_k = -a_k grad p + div(mu_k grad U_k) [- 2 mu_k u_r / r^2 e_r]
//!                                + K (U_other - U_k) - a_k rho_k g e_z + F_k
//!                                [solids: - grad P_s + grad((lambda_s - 2/3 mu_s) div U_s)]
//! ```
//!
//! with mu_g = a_g mu_gas (the effective gas viscosity) and the transpose
//! part of the stress left out (the model's default).

use solver::two_fluid::kinetic_theory as kt;
use solver::two_fluid::{
    drag, GranularTemperatureModel, InitialState, TimeStepPolicy, TwoFluidConfig, TwoFluidModel,
};
use solver::{Boundaries, BoundaryKind, Geometry, Grid};
use std::f64::consts::PI;

/// Side of the box [m].
const L: f64 = 0.02;
/// Stream-function amplitudes of the gas and the solids [m/s].
const A_GAS: f64 = 3.0;
const A_SOLID: f64 = -1.5;
/// Asymmetry of each stream function along x [-].
const B_GAS: f64 = 0.5;
const B_SOLID: f64 = -0.3;
/// The r-z stream functions are divided by this, so that the velocities
/// (largest on the axis, where (1/r) dpsi/dr peaks) are of the planar case's
/// size [-].
const RZ_SCALE: f64 = 8.0;
/// Granular temperature scale [m^2/s^2].
const THETA0: f64 = 1.0;
/// Amplitude of the dynamic pressure [Pa].
const P1: f64 = 20.0;

fn q(t: f64) -> f64 {
    t * t * (1.0 - t) * (1.0 - t)
}
fn dq(t: f64) -> f64 {
    2.0 * t * (1.0 - t) * (1.0 - 2.0 * t)
}
/// R(X) / X and R'(X) / X of R(X) = X^2 (1 - X)^2 (1 + b X).
fn r_over_x(x: f64, b: f64) -> f64 {
    x * (1.0 - x) * (1.0 - x) * (1.0 + b * x)
}
fn dr_over_x(x: f64, b: f64) -> f64 {
    2.0 * (1.0 - x).powi(2) * (1.0 + b * x) - 2.0 * x * (1.0 - x) * (1.0 + b * x)
        + b * x * (1.0 - x).powi(2)
}

/// The manufactured fields and the model's closures, pointwise.
struct Manufactured {
    cfg: TwoFluidConfig,
    axisymmetric: bool,
}

/// Every field and closure at one point.
#[derive(Clone, Copy)]
struct Point {
    /// Volume fraction, velocity (x, z) per phase (gas 0, solid 1).
    a: [f64; 2],
    u: [f64; 2],
    w: [f64; 2],
    /// Effective viscosity per phase [Pa s].
    mu: [f64; 2],
    /// Exchange coefficient [kg/(m^3 s)].
    k_gs: f64,
    /// Solids pressure [Pa] and bulk viscosity [Pa s].
    p_s: f64,
    lambda: f64,
}

impl Manufactured {
    fn new(axisymmetric: bool) -> Self {
        let mut cfg = TwoFluidConfig::bubbling_bed();
        cfg.inlet = None;
        cfg.gas.density = 1.0;
        cfg.gas.viscosity = 1e-3;
        let s = &mut cfg.solids[0];
        s.density = 500.0;
        s.diameter = 5e-4;
        s.restitution = 0.9;
        cfg.granular_temperature = GranularTemperatureModel::Prescribed;
        cfg.convection = solver::operators::Limiter::VanLeer;
        cfg.momentum_convection = solver::operators::Limiter::VanLeer;
        cfg.time_step = TimeStepPolicy {
            dt_max: 1.0,
            ..Default::default()
        };
        cfg.outer.max_iterations = 30;
        cfg.outer.tolerance = 1e-6;
        cfg.outer.pressure_change_tolerance = 1e-6;
        cfg.outer.pressure_tolerance = 1e-6;
        cfg.outer.volume_fraction_tolerance = 1e-8;
        cfg.outer.skip_solids_free_rows = false;
        Self { cfg, axisymmetric }
    }

    fn alpha_s(&self, x: f64, z: f64) -> f64 {
        0.2 + 0.05 * (PI * x / L).cos() * (PI * z / L).cos()
    }

    fn theta(&self, x: f64, z: f64) -> f64 {
        THETA0 * (1.0 + 0.3 * (PI * x / L).cos() * (0.5 * PI * z / L).sin())
    }

    /// Gas pressure [Pa]: hydrostatic of the mean mixture plus a dynamic part.
    fn pressure(&self, x: f64, z: f64) -> f64 {
        let rho_m = 0.2 * self.cfg.solids[0].density + 0.8 * self.cfg.gas.density;
        rho_m * self.cfg.gravity * (L - z) + P1 * (PI * x / L).cos() * (PI * z / L).cos()
    }

    /// Volume flux a_k U_k of phase k [m/s].
    fn volume_flux(&self, k: usize, x: f64, z: f64) -> (f64, f64) {
        let (amp, b) = if k == 0 {
            (A_GAS, B_GAS)
        } else {
            (A_SOLID, B_SOLID)
        };
        let (xn, zn) = (x / L, z / L);
        if self.axisymmetric {
            // psi = A L^2 R(r/L) q(z/L) / RZ_SCALE: a u_r = -(1/r) dpsi/dz,
            // a u_z = (1/r) dpsi/dr.
            let amp = amp / RZ_SCALE;
            (
                -amp * r_over_x(xn, b) * dq(zn),
                amp * dr_over_x(xn, b) * q(zn),
            )
        } else {
            // psi = A L R(x/L) q(z/L): a u = dpsi/dz, a w = -dpsi/dx.
            let r = xn * r_over_x(xn, b);
            let dr = xn * dr_over_x(xn, b);
            (amp * r * dq(zn), -amp * dr * q(zn))
        }
    }

    fn point(&self, x: f64, z: f64) -> Point {
        let cfg = &self.cfg;
        let ph = &cfg.solids[0];
        let a_s = self.alpha_s(x, z);
        let a = [1.0 - a_s, a_s];
        let mut u = [0.0; 2];
        let mut w = [0.0; 2];
        for k in 0..2 {
            let (fu, fw) = self.volume_flux(k, x, z);
            u[k] = fu / a[k];
            w[k] = fw / a[k];
        }
        let th = self.theta(x, z);
        let g0 = kt::radial_distribution(a_s, cfg.alpha_max);
        let slip = ((u[0] - u[1]).powi(2) + (w[0] - w[1]).powi(2)).sqrt();
        let xd = drag::slip_times_drag_coefficient(
            cfg.drag,
            a[0],
            cfg.gas.density,
            cfg.gas.viscosity,
            ph.diameter,
            slip,
        );
        let per_volume = 0.75 * cfg.gas.density * xd / ph.diameter;
        let tau_f = ph.density / per_volume;
        let itc = kt::collision_frequency(a_s, g0, ph.diameter, th);
        let e = ph.restitution;
        Point {
            a,
            u,
            w,
            mu: [
                a[0] * cfg.gas.viscosity,
                kt::shear_viscosity(
                    kt::CollisionalState {
                        alpha_s: a_s,
                        g0,
                        theta: th,
                        tau_f,
                        inv_tau_c: itc,
                    },
                    ph.density,
                    ph.diameter,
                    e,
                ),
            ],
            k_gs: a_s * per_volume,
            p_s: kt::granular_pressure(a_s, ph.density, th, e, g0),
            lambda: kt::bulk_viscosity(a_s, ph.density, ph.diameter, e, g0, th),
        }
    }

    /// div U of phase k [1/s].
    fn divergence(&self, k: usize, x: f64, z: f64) -> f64 {
        let du = ddx(|x, z| self.point(x, z).u[k], x, z);
        let dw = ddz(|x, z| self.point(x, z).w[k], x, z);
        let hoop = if self.axisymmetric {
            self.point(x, z).u[k] / x
        } else {
            0.0
        };
        du + dw + hoop
    }

    /// div(mu grad c) of a velocity component c of phase k (no hoop term).
    fn viscous(&self, k: usize, comp: impl Fn(&Point) -> f64 + Copy, x: f64, z: f64) -> f64 {
        let metric = |x: f64| if self.axisymmetric { x } else { 1.0 };
        let flux_x = |x: f64, z: f64| {
            metric(x) * self.point(x, z).mu[k] * ddx(|x, z| comp(&self.point(x, z)), x, z)
        };
        let flux_z =
            |x: f64, z: f64| self.point(x, z).mu[k] * ddz(|x, z| comp(&self.point(x, z)), x, z);
        ddx(flux_x, x, z) / metric(x) + ddz(flux_z, x, z)
    }

    /// The momentum source [N/m^3] of phase k at (x, z) along x (`along_x`)
    /// or z: the residual of the steady continuous equation.
    fn source(&self, k: usize, along_x: bool, x: f64, z: f64) -> f64 {
        let cfg = &self.cfg;
        let rho = if k == 0 {
            cfg.gas.density
        } else {
            cfg.solids[0].density
        };
        let pt = self.point(x, z);
        // The velocity component along the source's direction of phase j.
        let comp_of = move |p: &Point, j: usize| if along_x { p.u[j] } else { p.w[j] };
        let comp = move |p: &Point| comp_of(p, k);
        let d_along =
            |f: &dyn Fn(f64, f64) -> f64| if along_x { ddx(f, x, z) } else { ddz(f, x, z) };
        let c = comp(&pt);
        let convection = rho
            * pt.a[k]
            * (pt.u[k] * ddx(|x, z| comp(&self.point(x, z)), x, z)
                + pt.w[k] * ddz(|x, z| comp(&self.point(x, z)), x, z));
        let mut viscous = self.viscous(k, comp, x, z);
        if self.axisymmetric && along_x {
            viscous -= 2.0 * pt.mu[k] * c / (x * x);
        }
        let pressure = -pt.a[k] * d_along(&|x, z| self.pressure(x, z));
        let drag = pt.k_gs * (comp_of(&pt, 1 - k) - c);
        let gravity = if along_x {
            0.0
        } else {
            -pt.a[k] * rho * cfg.gravity
        };
        let mut rhs = pressure + viscous + drag + gravity;
        if k == 1 {
            rhs -= d_along(&|x, z| self.point(x, z).p_s);
            rhs += d_along(&|x, z| {
                let p = self.point(x, z);
                (p.lambda - 2.0 / 3.0 * p.mu[1]) * self.divergence(1, x, z)
            });
        }
        convection - rhs
    }
}

/// Finite-difference step of the source evaluation [m].
const FD: f64 = 1e-3 * L;

fn ddx(f: impl Fn(f64, f64) -> f64, x: f64, z: f64) -> f64 {
    (8.0 * (f(x + FD, z) - f(x - FD, z)) - (f(x + 2.0 * FD, z) - f(x - 2.0 * FD, z))) / (12.0 * FD)
}
fn ddz(f: impl Fn(f64, f64) -> f64, x: f64, z: f64) -> f64 {
    (8.0 * (f(x, z + FD) - f(x, z - FD)) - (f(x, z + 2.0 * FD) - f(x, z - 2.0 * FD))) / (12.0 * FD)
}

/// Relative L2 errors of the steady state on an n x n grid: a_s, p, u_g,
/// w_g, u_s, w_s (each RMS over its points divided by the field's largest
/// magnitude), with the steps taken and each field's change over the last
/// tenth of the run (relative likewise).
struct Errors {
    fields: [f64; 6],
    steps: usize,
    drift: [f64; 6],
}

/// One compared field: (now, a tenth of the run before, exact, which of its
/// points are solved).
type FieldSet<'a> = (&'a [f64], &'a [f64], &'a [f64], &'a dyn Fn(usize) -> bool);

const NAMES: [&str; 6] = ["a_s", "p", "u_g", "w_g", "u_s", "w_s"];

fn run(mms: &Manufactured, n: usize, t_end: f64) -> Errors {
    let (geometry, boundaries) = if mms.axisymmetric {
        let mut b = Boundaries::closed_box();
        b.west = BoundaryKind::Axis;
        (Geometry::Axisymmetric, b)
    } else {
        (Geometry::Planar, Boundaries::closed_box())
    };
    let grid = Grid::uniform(geometry, n, n, L, L, boundaries).unwrap();
    let (xc, zc) = (
        (0..n).map(|i| grid.xc(i)).collect::<Vec<_>>(),
        (0..n).map(|k| grid.zc(k)).collect::<Vec<_>>(),
    );
    let xf = grid.x_faces().to_vec();
    let zf = grid.z_faces().to_vec();
    let cells = |f: &dyn Fn(f64, f64) -> f64| -> Vec<f64> {
        (0..n * n).map(|c| f(xc[c % n], zc[c / n])).collect()
    };
    let init = InitialState {
        alpha_s: vec![cells(&|x, z| mms.alpha_s(x, z))],
        theta: vec![cells(&|x, z| mms.theta(x, z))],
    };
    let mut model = TwoFluidModel::new(grid, mms.cfg.clone(), init).unwrap();
    // Exact face velocities, pressure, and the sources, on the faces.
    let on_x = |f: &dyn Fn(f64, f64) -> f64| -> Vec<f64> {
        (0..(n + 1) * n)
            .map(|j| {
                let (i, k) = (j % (n + 1), j / (n + 1));
                if i == 0 || i == n {
                    0.0
                } else {
                    f(xf[i], zc[k])
                }
            })
            .collect()
    };
    let on_z = |f: &dyn Fn(f64, f64) -> f64| -> Vec<f64> {
        (0..n * (n + 1))
            .map(|j| {
                let (i, k) = (j % n, j / n);
                if k == 0 || k == n {
                    0.0
                } else {
                    f(xc[i], zf[k])
                }
            })
            .collect()
    };
    let mut snap = model.snapshot();
    let mut exact_u = Vec::new();
    let mut exact_w = Vec::new();
    for k in 0..2 {
        exact_u.push(on_x(&|x, z| mms.point(x, z).u[k]));
        exact_w.push(on_z(&|x, z| mms.point(x, z).w[k]));
        let sx = on_x(&|x, z| mms.source(k, true, x, z));
        let sz = on_z(&|x, z| mms.source(k, false, x, z));
        model.set_phase_force(k, &sx, &sz).unwrap();
    }
    snap.state.u.clone_from(&exact_u);
    snap.state.w.clone_from(&exact_w);
    let exact_p = cells(&|x, z| mms.pressure(x, z));
    snap.state.pressure.clone_from(&exact_p);
    let exact_a = snap.state.alpha[1].clone();
    model.restore(&snap).unwrap();

    model.advance_to(0.9 * t_end).unwrap();
    let before = model.state().clone();
    model.advance_to(t_end).unwrap();
    let st = model.state();

    // RMS of a - b over the active points, relative to the largest |exact|.
    let rms = |a: &[f64], b: &[f64], exact: &[f64], active: &dyn Fn(usize) -> bool| -> f64 {
        let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (mut sum, mut count) = (0.0, 0usize);
        for j in 0..exact.len() {
            if active(j) {
                sum += (a[j] - b[j]).powi(2);
                count += 1;
            }
        }
        (sum / count as f64).sqrt() / scale
    };
    let all = |_: usize| true;
    let x_active = |j: usize| !j.is_multiple_of(n + 1) && j % (n + 1) != n;
    let z_active = |j: usize| j / n != 0 && j / n != n;
    let demean = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        v.iter().map(|x| x - m).collect::<Vec<_>>()
    };
    // Per field: (now, a tenth of the run before, exact, where it is solved),
    // in the order of NAMES; the pressure without its mean (a closed box).
    let p_exact = demean(&exact_p);
    let (p_now, p_before) = (demean(&st.pressure), demean(&before.pressure));
    let x_set: &dyn Fn(usize) -> bool = &x_active;
    let z_set: &dyn Fn(usize) -> bool = &z_active;
    let sets: [FieldSet; 6] = [
        (&st.alpha[1], &before.alpha[1], &exact_a, &all),
        (&p_now, &p_before, &p_exact, &all),
        (&st.u[0], &before.u[0], &exact_u[0], x_set),
        (&st.w[0], &before.w[0], &exact_w[0], z_set),
        (&st.u[1], &before.u[1], &exact_u[1], x_set),
        (&st.w[1], &before.w[1], &exact_w[1], z_set),
    ];
    let fields = sets.map(|(now, _, exact, act)| rms(now, exact, exact, act));
    // Steadiness: the change over the last tenth, relative as the errors.
    let drift = sets.map(|(now, earlier, exact, act)| rms(now, earlier, exact, act));
    Errors {
        fields,
        steps: model.step_counts().0,
        drift,
    }
}

/// Runs the sizes in turn, prints each line, and asserts that every field
/// converges at L2 order >= 1.8 between each pair of sizes and that each run
/// reached its steady state (its change over the last tenth of the run is
/// below a hundredth of its error, field by field).
fn convergence(axisymmetric: bool, sizes: &[usize], t_end: f64) {
    let mms = Manufactured::new(axisymmetric);
    let mut prev: Option<Errors> = None;
    for &n in sizes {
        let e = run(&mms, n, t_end);
        let drift = (0..6).map(|f| e.drift[f] / e.fields[f]).fold(0.0, f64::max);
        let mut line = format!("n {n:4} steps {:5} drift/error {drift:.1e}:", e.steps);
        let mut orders = [0.0; 6];
        for (f, name) in NAMES.iter().enumerate() {
            line += &format!(" {name} {:.3e}", e.fields[f]);
            if let Some(p) = &prev {
                orders[f] = (p.fields[f] / e.fields[f]).log2();
                line += &format!(" ({:.2})", orders[f]);
            }
        }
        println!("{line}");
        assert!(
            drift < 1e-2,
            "n = {n}: not steady at t = {t_end} s (a field changed by {drift:.2e} of its error over the last tenth of the run)"
        );
        if prev.is_some() {
            for (f, name) in NAMES.iter().enumerate() {
                assert!(
                    orders[f] >= 1.8,
                    "n = {n}: {name} converges at order {:.2} (< 1.8): {line}",
                    orders[f]
                );
            }
        }
        prev = Some(e);
    }
}

/// The steady state is reached by t = 0.6 s: the slowest transient decays
/// with a time constant of about 0.09 s (measured: the change over the last
/// tenth of the run falls 15-fold from t = 0.25 to 0.5 s), and the 64^2
/// errors at 0.5 s and at 2 s agree to 3e-4 of their value.
const T_STEADY: f64 = 0.6;

#[test]
fn planar_manufactured_solution_converges_at_second_order() {
    convergence(false, &[16, 32, 64], T_STEADY);
}

#[test]
fn axisymmetric_manufactured_solution_converges_at_second_order() {
    convergence(true, &[16, 32, 64], T_STEADY);
}

/// The 128^2 end of the ladder (about a CPU-minute per geometry): run by
/// `cargo xtask validate mms`.
#[test]
#[ignore]
fn manufactured_solution_at_128_squared() {
    convergence(false, &[32, 64, 128], T_STEADY);
    convergence(true, &[32, 64, 128], T_STEADY);
}

/// With the momentum convection left first-order upwind the velocities
/// converge at first order only: the test above can tell.
#[test]
fn first_order_momentum_convection_is_caught() {
    let mut mms = Manufactured::new(false);
    mms.cfg.momentum_convection = solver::operators::Limiter::Upwind;
    let coarse = run(&mms, 32, T_STEADY);
    let fine = run(&mms, 64, T_STEADY);
    let order = (coarse.fields[2] / fine.fields[2]).log2();
    println!("upwind momentum convection: u_g order {order:.2}");
    assert!(
        order < 1.3,
        "u_g order {order:.2} with upwind momentum convection"
    );
}
