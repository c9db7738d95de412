//! End-to-end checks of the packaged FMUs (`<target>/fmus/*.fmu`): loaded
//! with the `fmi` crate (and, for the calls it does not wrap, with fmi-sys's
//! raw bindings on the same unpacked library), stepped and compared with the
//! native units (the same `CoSimUnit` in-process, through the same state
//! machine without the C layer).
//!
//! The .fmu files are built by `cargo xtask fmus` (`cargo xtask test` runs it
//! before the workspace tests). If they are missing, every test here FAILS
//! with a message saying so: an FMU check that silently passes without FMUs
//! would prove nothing.

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{binding as c, CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use fmu_electrostatics::{vr as es, ElectrostaticsUnit};
use fmu_glue::{CoSimUnit, Instance};
use fmu_tribocharge_field::{vr as tf, TribochargeFieldUnit};
use fmu_tribocharging::{vr as tc, TribochargingUnit};
use std::path::PathBuf;
use std::ptr::{null, null_mut};

fn fmu_path(name: &str) -> PathBuf {
    // CARGO_TARGET_TMPDIR is <target>/tmp.
    let target = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("target dir")
        .to_path_buf();
    let p = target.join("fmus").join(format!("{name}.fmu"));
    assert!(
        p.exists(),
        "{} is missing: run `cargo xtask fmus` first (cargo xtask test does)",
        p.display()
    );
    p
}

fn import(name: &str) -> Fmi3Import {
    fmi::import::from_path(fmu_path(name)).expect("import")
}

/// The raw fmi-sys binding of an imported FMU's shared library.
fn raw(imp: &Fmi3Import, id: &str) -> c::Fmi3Binding {
    let lib = imp
        .archive_path()
        .join(imp.shared_lib_path(id).expect("path"));
    unsafe { c::Fmi3Binding::new(lib) }.expect("load library")
}

fn es_inputs(nx: usize, nz: usize, n_phases: usize) -> (Vec<f64>, Vec<f64>) {
    let cells = nx * nz;
    let mut alpha = vec![0.0; cells * n_phases];
    let mut q = vec![0.0; cells * n_phases];
    for s in 0..n_phases {
        for k in 0..nz {
            for i in 0..nx {
                let (x, z) = ((i as f64 + 0.5) / nx as f64, (k as f64 + 0.5) / nz as f64);
                let c = s * cells + i + nx * k;
                alpha[c] = (0.1 + 0.2 * x * z) / n_phases as f64;
                q[c] = if s % 2 == 0 { 0.1 } else { -0.05 } * (1.0 + x - z);
            }
        }
    }
    (alpha, q)
}

/// phi, f_es_x, e_wall_west and iterations of an instance with `nx`, `nz`
/// and `np`: the native [`Instance`] and the imported FMU's have the same
/// getters, on two types.
macro_rules! es_outputs {
    ($inst:expr, $nx:expr, $nz:expr, $np:expr) => {{
        let n = ($nx * $nz) as usize;
        let mut phi = vec![0.0; n];
        let mut f = vec![0.0; n * $np as usize];
        let mut w = vec![0.0; $nz as usize];
        $inst.get_float64(&[es::PHI], &mut phi).unwrap();
        $inst.get_float64(&[es::F_ES_X], &mut f).unwrap();
        $inst.get_float64(&[es::E_WALL_WEST], &mut w).unwrap();
        let mut it = [0];
        $inst.get_uint64(&[es::ITERATIONS], &mut it).unwrap();
        (phi, f, w, it[0])
    }};
}

/// phi, f_es_x, e_wall_west and iterations after `steps` steps, natively.
fn es_native(nx: u64, nz: u64, np: u64, steps: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, u64) {
    let mut inst = Instance::<ElectrostaticsUnit>::new();
    inst.set_uint64(&[es::NX, es::NZ, es::N_PHASES], &[nx, nz, np])
        .unwrap();
    inst.enter_initialization_mode(0.0).unwrap();
    let (a, q) = es_inputs(nx as usize, nz as usize, np as usize);
    inst.set_float64(&[es::ALPHA_S, es::Q_S], &[a, q].concat())
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    for m in 0..steps {
        inst.do_step(m as f64 * 1e-3, 1e-3).unwrap();
    }
    es_outputs!(inst, nx, nz, np)
}

type EsInstance = <Fmi3Import as Fmi3Model>::InstanceCS;

fn es_fmu_instance(imp: &Fmi3Import, nx: u64, nz: u64, np: u64) -> EsInstance {
    let mut inst = imp
        .instantiate_cs("es", false, false, false, false, &[])
        .expect("instantiate");
    inst.set_uint64(&[es::NX, es::NZ, es::N_PHASES], &[nx, nz, np])
        .expect("structural parameters");
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    let (a, q) = es_inputs(nx as usize, nz as usize, np as usize);
    inst.set_float64(&[es::ALPHA_S, es::Q_S], &[a, q].concat())
        .expect("inputs");
    inst.exit_initialization_mode().unwrap();
    inst
}

fn es_fmu_step(inst: &mut EsInstance, m: usize) {
    let (mut a, mut b, mut e, mut last) = (false, false, false, 0.0);
    inst.do_step(
        m as f64 * 1e-3,
        1e-3,
        true,
        &mut a,
        &mut b,
        &mut e,
        &mut last,
    )
    .expect("step");
}

fn es_fmu_outputs(
    inst: &mut EsInstance,
    nx: u64,
    nz: u64,
    np: u64,
) -> (Vec<f64>, Vec<f64>, Vec<f64>, u64) {
    es_outputs!(inst, nx, nz, np)
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The FMU at the default grid and at other grids (sizes only the fmi path
/// can exercise: fmpy uses the start values) equals the native unit bit for
/// bit, and the solve is a real one (charge gives a non-zero potential that
/// satisfies Gauss's law).
#[test]
fn electrostatics_fmu_equals_native_on_several_grids() {
    let imp = import("electrostatics");
    for (nx, nz, np) in [(16, 16, 1), (8, 12, 2), (5, 20, 3)] {
        let mut inst = es_fmu_instance(&imp, nx, nz, np);
        for m in 0..2 {
            es_fmu_step(&mut inst, m);
        }
        let got = es_fmu_outputs(&mut inst, nx, nz, np);
        let want = es_native(nx, nz, np, 2);
        assert!(
            same_bits(&got.0, &want.0),
            "phi differs at {nx}x{nz}x{np} (a stale .fmu? run `cargo xtask fmus`)"
        );
        assert!(
            same_bits(&got.1, &want.1),
            "force differs at {nx}x{nz}x{np}"
        );
        assert!(same_bits(&got.2, &want.2), "wall field differs");
        assert_eq!(got.3, want.3);
        assert!(got.0.iter().any(|p| p.abs() > 0.0), "charged box, phi = 0?");
        let mut gauss = [0.0];
        inst.get_float64(&[es::GAUSS_RESIDUAL], &mut gauss).unwrap();
        assert!(gauss[0] < 1e-6, "Gauss residual {}", gauss[0]);
        // Wrong array length for this grid is refused through fmi too.
        let mut short = vec![0.0; (nx * nz) as usize - 1];
        assert!(matches!(
            inst.get_float64(&[es::PHI], &mut short),
            Err(fmi::fmi3::Fmi3Error::Error)
        ));
    }
}

/// Each permittivity model (physics.md sec. 2), chosen by the parameters
/// `permittivity_model` and its constants, gives through the packaged FMU the
/// native unit's phi bit for bit (the native unit equals the library: tests/unit.rs),
/// and the models give different potentials.
#[test]
fn electrostatics_fmu_permittivity_models_equal_native() {
    let imp = import("electrostatics");
    let (nx, nz, np) = (8u64, 12u64, 1u64);
    let models: [(u64, Vec<(u32, f64)>); 4] = [
        (0, vec![]),
        (
            0,
            vec![(es::LINEAR_SLOPE, 3.0), (es::LINEAR_INTERCEPT, 1.2)],
        ),
        (1, vec![(es::EPS_PARTICLE, 7.0), (es::EPS_GAS, 1.0006)]),
        (2, vec![(es::EPS_CONSTANT, 3.0)]),
    ];
    let (a, q) = es_inputs(nx as usize, nz as usize, np as usize);
    let mut phis: Vec<Vec<f64>> = Vec::new();
    for (code, params) in &models {
        let mut inst = imp
            .instantiate_cs("es", false, false, false, false, &[])
            .expect("instantiate");
        inst.set_uint64(&[es::NX, es::NZ, es::N_PHASES], &[nx, nz, np])
            .unwrap();
        inst.set_uint64(&[es::PERMITTIVITY_MODEL], &[*code])
            .unwrap();
        let mut native = Instance::<ElectrostaticsUnit>::new();
        native
            .set_uint64(&[es::NX, es::NZ, es::N_PHASES], &[nx, nz, np])
            .unwrap();
        native
            .set_uint64(&[es::PERMITTIVITY_MODEL], &[*code])
            .unwrap();
        for (r, x) in params {
            inst.set_float64(&[*r], &[*x]).unwrap();
            native.set_float64(&[*r], &[*x]).unwrap();
        }
        inst.enter_initialization_mode(None, 0.0, None).unwrap();
        inst.set_float64(&[es::ALPHA_S, es::Q_S], &[a.clone(), q.clone()].concat())
            .unwrap();
        inst.exit_initialization_mode().unwrap();
        native.enter_initialization_mode(0.0).unwrap();
        native
            .set_float64(&[es::ALPHA_S, es::Q_S], &[a.clone(), q.clone()].concat())
            .unwrap();
        native.exit_initialization_mode().unwrap();
        let n = (nx * nz) as usize;
        let (mut got, mut want) = (vec![0.0; n], vec![0.0; n]);
        inst.get_float64(&[es::PHI], &mut got).unwrap();
        native.get_float64(&[es::PHI], &mut want).unwrap();
        assert!(
            same_bits(&got, &want),
            "model {code} {params:?}: FMU phi differs from native (a stale .fmu? run `cargo xtask fmus`)"
        );
        phis.push(got);
    }
    for i in 0..phis.len() {
        for j in 0..i {
            assert!(
                !same_bits(&phis[i], &phis[j]),
                "models {i} and {j} gave one phi"
            );
        }
    }
    // An unknown model code is refused through the C API too.
    let mut bad = imp
        .instantiate_cs("es", false, false, false, false, &[])
        .expect("instantiate");
    assert!(matches!(
        bad.set_uint64(&[es::PERMITTIVITY_MODEL], &[7]),
        Err(fmi::fmi3::Fmi3Error::Error)
    ));
}

/// The insulating wall (wall_model 1) through the C API: the same phi,
/// wall field and wall surface potential as the native unit, bit for bit,
/// over steps whose wall charge changes.
#[test]
fn electrostatics_fmu_insulating_wall_equals_native() {
    let imp = import("electrostatics");
    let (nx, nz, np) = (7u64, 11u64, 1u64);
    let (a, q) = es_inputs(nx as usize, nz as usize, np as usize);
    let mut inst = imp
        .instantiate_cs("es", false, false, false, false, &[])
        .expect("instantiate");
    let mut native = Instance::<ElectrostaticsUnit>::new();
    let params = [es::WALL_THICKNESS, es::WALL_PERMITTIVITY];
    let values = [4e-3, 3.2];
    inst.set_uint64(
        &[es::NX, es::NZ, es::N_PHASES, es::WALL_MODEL],
        &[nx, nz, np, 1],
    )
    .unwrap();
    inst.set_float64(&params, &values).unwrap();
    native
        .set_uint64(
            &[es::NX, es::NZ, es::N_PHASES, es::WALL_MODEL],
            &[nx, nz, np, 1],
        )
        .unwrap();
    native.set_float64(&params, &values).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    native.enter_initialization_mode(0.0).unwrap();
    let sigma = |m: usize| -> Vec<f64> {
        let side =
            |n: u64, a: f64| (0..n).map(move |j| a * (1.0 + 0.1 * j as f64) * (m + 1) as f64);
        side(nz, -1e-6)
            .chain(side(nz, 2e-7))
            .chain(side(nx, -5e-7))
            .chain(side(nx, 1e-7))
            .collect()
    };
    let sigma_vrs = [
        es::SIGMA_WALL_WEST,
        es::SIGMA_WALL_EAST,
        es::SIGMA_WALL_SOUTH,
        es::SIGMA_WALL_NORTH,
    ];
    let all = [a, q, sigma(0)].concat();
    let vrs = [&[es::ALPHA_S, es::Q_S][..], &sigma_vrs[..]].concat();
    inst.set_float64(&vrs, &all).unwrap();
    native.set_float64(&vrs, &all).unwrap();
    inst.exit_initialization_mode().unwrap();
    native.exit_initialization_mode().unwrap();
    let n = (nx * nz) as usize;
    for m in 0..3 {
        let s = sigma(m + 1);
        inst.set_float64(&sigma_vrs, &s).unwrap();
        native.set_float64(&sigma_vrs, &s).unwrap();
        es_fmu_step(&mut inst, m);
        native.do_step(m as f64 * 1e-3, 1e-3).unwrap();
        for (r, len) in [
            (es::PHI, n),
            (es::E_WALL_SOUTH, nx as usize),
            (es::PHI_WALL_WEST, nz as usize),
            (es::PHI_WALL_NORTH, nx as usize),
            (es::WALL_CHARGE, 1),
        ] {
            let (mut got, mut want) = (vec![0.0; len], vec![0.0; len]);
            inst.get_float64(&[r], &mut got).unwrap();
            native.get_float64(&[r], &mut want).unwrap();
            assert!(
                same_bits(&got, &want),
                "vr {r} step {m}: FMU differs from native (a stale .fmu? run `cargo xtask fmus`)"
            );
            assert!(want.iter().any(|v| *v != 0.0), "vr {r}: all zero");
        }
    }
    let mut bad = imp
        .instantiate_cs("es", false, false, false, false, &[])
        .expect("instantiate");
    assert!(matches!(
        bad.set_uint64(&[es::WALL_MODEL], &[2]),
        Err(fmi::fmi3::Fmi3Error::Error)
    ));
    assert!(matches!(
        bad.set_float64(&[es::WALL_THICKNESS], &[-1.0]),
        Err(fmi::fmi3::Fmi3Error::Error)
    ));
}

/// Two instances of one FMU in one process, different grids, interleaved:
/// each equals its own native run.
#[test]
fn two_electrostatics_instances_are_independent() {
    let imp = import("electrostatics");
    let mut a = es_fmu_instance(&imp, 6, 9, 1);
    let mut b = es_fmu_instance(&imp, 10, 7, 2);
    for m in 0..3 {
        es_fmu_step(&mut a, m);
        es_fmu_step(&mut b, m);
    }
    let ga = es_fmu_outputs(&mut a, 6, 9, 1);
    let gb = es_fmu_outputs(&mut b, 10, 7, 2);
    assert!(same_bits(&ga.0, &es_native(6, 9, 1, 3).0));
    assert!(same_bits(&gb.0, &es_native(10, 7, 2, 3).0));
}

/// The 0-D tribocharging FMU equals the native unit and the closed form
/// chi(t) = chi_eq (1 - exp(-r t)) of the plain law from zero charge.
#[test]
fn tribocharging_fmu_follows_the_charging_kinetics() {
    let imp = import("tribocharging");
    let mut inst = imp
        .instantiate_cs("tc", false, false, false, false, &[])
        .unwrap();
    let mut native = Instance::<TribochargingUnit>::new();
    let rate = 1.0 / 225.0;
    inst.set_float64(&[tc::RATE_DROPPED], &[rate]).unwrap();
    native.set_float64(&[tc::RATE_DROPPED], &[rate]).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    native.enter_initialization_mode(0.0).unwrap();
    native.exit_initialization_mode().unwrap();
    let dt = 15.0;
    for m in 0..60 {
        let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
        inst.do_step(m as f64 * dt, dt, true, &mut a, &mut b, &mut e, &mut l)
            .unwrap();
        native.do_step(m as f64 * dt, dt).unwrap();
    }
    let vrs = [tc::CHI_DROPPED, tc::CHI_WALL, tc::Q_TOTAL];
    let mut got = [0.0; 3];
    let mut want = [0.0; 3];
    inst.get_float64(&vrs, &mut got).unwrap();
    native.get_float64(&vrs, &mut want).unwrap();
    assert!(same_bits(&got, &want));
    let t = 60.0 * dt;
    let exact = fmu_tribocharging::DEFAULT_CHI_EQ_DROPPED * (1.0 - (-rate * t).exp());
    assert!(
        ((got[0] - exact) / exact).abs() < 1e-12,
        "{} vs {exact}",
        got[0]
    );
}

/// The tribocharge field FMU equals the native unit bit for bit on a
/// two-phase 5 x 7 column with a wall-normal gradient, wall fields and the
/// wall's own charge on (its state round trip: fmus/tribocharge-field/tests/unit.rs).
#[test]
fn tribocharge_field_fmu_equals_native() {
    let (nx, nz, np) = (5usize, 7usize, 2usize);
    let n = nx * nz;
    let mut alpha = vec![0.0; n * np];
    let mut theta = vec![0.0; n * np];
    let mut w = vec![0.0; n * np];
    for s in 0..np {
        for k in 0..nz {
            for i in 0..nx {
                let c = s * n + k * nx + i;
                alpha[c] = (0.15 + 0.03 * i as f64) / (s + 1) as f64;
                theta[c] = 1e-3 * (1.0 + i as f64 + k as f64);
                w[c] = if k > 0 { 0.01 * (i as f64 - 2.0) } else { 0.0 };
            }
        }
    }
    let e_west: Vec<f64> = (0..nz).map(|k| 1e5 * (k as f64 - 3.0)).collect();
    let sizes = [nx as u64, nz as u64, np as u64];
    let imp = import("tribocharge_field");
    let mut inst = imp
        .instantiate_cs("tf", false, false, false, false, &[])
        .unwrap();
    let mut native = Instance::<TribochargeFieldUnit>::new();
    inst.set_uint64(&[tf::NX, tf::NZ, tf::N_PHASES], &sizes)
        .unwrap();
    native
        .set_uint64(&[tf::NX, tf::NZ, tf::N_PHASES], &sizes)
        .unwrap();
    inst.set_boolean(&[tf::WALL_CHARGE_FEEDBACK], &[true])
        .unwrap();
    native
        .set_boolean(&[tf::WALL_CHARGE_FEEDBACK], &[true])
        .unwrap();
    inst.set_float64(&[tf::DIAMETER], &[267e-6, 150e-6])
        .unwrap();
    native
        .set_float64(&[tf::DIAMETER], &[267e-6, 150e-6])
        .unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    native.enter_initialization_mode(0.0).unwrap();
    for (r, v) in [
        (tf::ALPHA_S, &alpha),
        (tf::THETA, &theta),
        (tf::W_FACE, &w),
        (tf::E_WALL_WEST, &e_west),
    ] {
        inst.set_float64(&[r], v).unwrap();
        native.set_float64(&[r], v).unwrap();
    }
    inst.exit_initialization_mode().unwrap();
    native.exit_initialization_mode().unwrap();
    let outputs = |get: &mut dyn FnMut(u32, &mut [f64])| {
        let mut all = Vec::new();
        for (r, len) in [
            (tf::CHI, n * np),
            (tf::Q_S, n * np),
            (tf::SIGMA_WALL_WEST, nz),
            (tf::J_WALL_EAST, nz),
            (tf::Q_TOTAL, 1),
            (tf::Q_WALL_SURFACE, 1),
            (tf::TRAP_RATIO_MAX, np),
            (tf::C_TRAP_IMPLIED, np),
        ] {
            let mut v = vec![0.0; len];
            get(r, &mut v);
            all.extend(v);
        }
        all
    };
    let dt = 5.0;
    for m in 0..8 {
        let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
        inst.do_step(m as f64 * dt, dt, true, &mut a, &mut b, &mut e, &mut l)
            .unwrap();
        native.do_step(m as f64 * dt, dt).unwrap();
    }
    let got = outputs(&mut |r, v| {
        inst.get_float64(&[r], v).unwrap();
    });
    let want = outputs(&mut |r, v| native.get_float64(&[r], v).unwrap());
    assert!(same_bits(&got, &want));
    assert!(got[0] < 0.0, "charged negative: {}", got[0]);
}

/// The reference FMU through the `fmi` crate: the exact relaxation.
#[test]
fn decay_fmu_through_the_fmi_crate() {
    use fmu_glue::reference::vr as d;
    let imp = import("decay");
    let mut inst = imp
        .instantiate_cs("decay", false, false, false, false, &[])
        .unwrap();
    inst.set_uint64(&[d::N], &[4]).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.set_float64(&[d::U], &[0.0, 1.0, 2.0, 3.0]).unwrap();
    inst.exit_initialization_mode().unwrap();
    for m in 0..10 {
        let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
        inst.do_step(m as f64 * 0.1, 0.1, true, &mut a, &mut b, &mut e, &mut l)
            .unwrap();
    }
    let mut x = [0.0; 4];
    inst.get_float64(&[d::X], &mut x).unwrap();
    for (j, xj) in x.iter().enumerate() {
        let u = j as f64;
        let exact = u + (1.0 - u) * (-2.0f64 * 1.0).exp();
        assert!((xj - exact).abs() < 1e-14);
    }
}

fn instantiate_raw(b: &c::Fmi3Binding, token: &str) -> c::fmi3Instance {
    let token = std::ffi::CString::new(token).unwrap();
    unsafe {
        b.fmi3InstantiateCoSimulation(
            c"raw".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    }
}

const ERR: c::fmi3Status = c::fmi3Status_fmi3Error;
const OK: c::fmi3Status = c::fmi3Status_fmi3OK;

/// Misuse through the C API of the real shared library: each case returns
/// fmi3Error (or is harmless), nothing crashes, and the instance still works.
#[test]
fn electrostatics_c_api_misuse_is_refused() {
    let imp = import("electrostatics");
    let b = raw(&imp, "electrostatics");
    let token = imp.model_description().instantiation_token.clone();
    unsafe {
        assert!(
            instantiate_raw(&b, "{not-the-token}").is_null(),
            "wrong token"
        );
        let i = instantiate_raw(&b, &token);
        assert!(!i.is_null());
        let (mut f1, mut f2, mut f3, mut last) = (false, false, false, 0.0);
        let mut step =
            |t: f64, dt: f64| b.fmi3DoStep(i, t, dt, true, &mut f1, &mut f2, &mut f3, &mut last);
        assert_eq!(step(0.0, 1e-3), ERR, "doStep before initialization");
        assert_eq!(b.fmi3ExitInitializationMode(i), ERR, "exit before enter");
        let nan = [f64::NAN];
        assert_eq!(
            b.fmi3SetFloat64(i, [es::LX].as_ptr(), 1, nan.as_ptr(), 1),
            ERR,
            "NaN lx"
        );
        let neg = [-0.1];
        assert_eq!(
            b.fmi3SetFloat64(i, [es::LX].as_ptr(), 1, neg.as_ptr(), 1),
            ERR,
            "negative lx"
        );
        let zero = [0u64];
        assert_eq!(
            b.fmi3SetUInt64(i, [es::NX].as_ptr(), 1, zero.as_ptr(), 1),
            ERR,
            "nx = 0"
        );
        let one = [1.0];
        assert_eq!(
            b.fmi3SetFloat64(i, [4242].as_ptr(), 1, one.as_ptr(), 1),
            ERR,
            "unknown vr"
        );
        assert_eq!(
            b.fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0),
            OK
        );
        let short = vec![0.1; 255];
        assert_eq!(
            b.fmi3SetFloat64(i, [es::ALPHA_S].as_ptr(), 1, short.as_ptr(), short.len()),
            ERR,
            "255 values for 256 cells"
        );
        let bad_alpha = vec![1.5; 256];
        assert_eq!(
            b.fmi3SetFloat64(i, [es::ALPHA_S].as_ptr(), 1, bad_alpha.as_ptr(), 256),
            ERR,
            "alpha_s > 1"
        );
        assert_eq!(step(0.0, 1e-3), ERR, "doStep in initialization mode");
        assert_eq!(b.fmi3ExitInitializationMode(i), OK);
        assert_eq!(step(0.0, -1.0), ERR, "negative step");
        let mut phi = vec![0.0; 256];
        assert_eq!(
            b.fmi3GetFloat64(i, [es::PHI].as_ptr(), 1, phi.as_mut_ptr(), 100),
            ERR
        );
        assert_eq!(
            b.fmi3GetInt32(i, [es::PHI].as_ptr(), 1, null_mut(), 1),
            ERR,
            "Int32"
        );
        assert_eq!(b.fmi3EnterEventMode(i), ERR, "no event mode");
        // Still usable after all of that.
        assert_eq!(step(0.0, 1e-3), OK);
        assert_eq!(
            b.fmi3GetFloat64(i, [es::PHI].as_ptr(), 1, phi.as_mut_ptr(), 256),
            OK
        );
        assert_eq!(b.fmi3Terminate(i), OK);
        assert_eq!(step(1e-3, 1e-3), ERR, "doStep after terminate");
        b.fmi3FreeInstance(i);
        b.fmi3FreeInstance(i); // twice: ignored
        b.fmi3FreeInstance(null_mut()); // NULL: ignored
        assert_eq!(step(0.0, 1e-3), ERR, "call on a freed instance");
    }
}

/// Get/set and serialize/deserialize FMU state on the real library:
/// stepping from a restored state reproduces the original run bit for bit.
#[test]
fn electrostatics_fmu_state_round_trip_is_bit_exact() {
    let imp = import("electrostatics");
    let b = raw(&imp, "electrostatics");
    let token = imp.model_description().instantiation_token.clone();
    let n = 256;
    unsafe {
        let i = instantiate_raw(&b, &token);
        assert_eq!(
            b.fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0),
            OK
        );
        let (a, q) = es_inputs(16, 16, 1);
        let set_inputs = |scale: f64| {
            let qs: Vec<f64> = q.iter().map(|v| v * scale).collect();
            assert_eq!(
                b.fmi3SetFloat64(i, [es::ALPHA_S].as_ptr(), 1, a.as_ptr(), n),
                OK
            );
            assert_eq!(
                b.fmi3SetFloat64(i, [es::Q_S].as_ptr(), 1, qs.as_ptr(), n),
                OK
            );
        };
        set_inputs(1.0);
        assert_eq!(b.fmi3ExitInitializationMode(i), OK);
        let run = |from: usize, to: usize| -> Vec<u64> {
            let mut out = Vec::new();
            for m in from..to {
                set_inputs(1.0 + 0.1 * m as f64);
                let (mut f1, mut f2, mut f3, mut last) = (false, false, false, 0.0);
                assert_eq!(
                    b.fmi3DoStep(
                        i,
                        m as f64 * 1e-3,
                        1e-3,
                        true,
                        &mut f1,
                        &mut f2,
                        &mut f3,
                        &mut last
                    ),
                    OK
                );
                let mut phi = vec![0.0; n];
                assert_eq!(
                    b.fmi3GetFloat64(i, [es::PHI].as_ptr(), 1, phi.as_mut_ptr(), n),
                    OK
                );
                out.extend(phi.iter().map(|x| x.to_bits()));
            }
            out
        };
        run(0, 2);
        let mut s: c::fmi3FMUState = null_mut();
        assert_eq!(b.fmi3GetFMUState(i, &mut s), OK);
        let original = run(2, 6);
        assert_eq!(b.fmi3SetFMUState(i, s), OK);
        assert_eq!(run(2, 6), original, "replay from the restored state");
        // Through bytes.
        let mut size = 0;
        assert_eq!(b.fmi3SerializedFMUStateSize(i, s, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(b.fmi3SerializeFMUState(i, s, bytes.as_mut_ptr(), size), OK);
        let mut s2: c::fmi3FMUState = null_mut();
        assert_eq!(
            b.fmi3DeserializeFMUState(i, bytes.as_ptr(), size, &mut s2),
            OK
        );
        assert_eq!(b.fmi3SetFMUState(i, s2), OK);
        assert_eq!(run(2, 6), original, "replay from the deserialized state");
        assert_eq!(b.fmi3FreeFMUState(i, &mut s), OK);
        assert_eq!(b.fmi3FreeFMUState(i, &mut s2), OK);
        assert!(s.is_null() && s2.is_null());
        b.fmi3FreeInstance(i);
    }
}

/// The XML in the .fmu is exactly what the unit's variable table generates,
/// and the fmi crate parses it (arrays bound to structural parameters).
#[test]
fn packaged_model_descriptions_come_from_the_variable_tables() {
    for (name, info) in [
        ("electrostatics", ElectrostaticsUnit::default().info()),
        ("tribocharging", TribochargingUnit::default().info()),
        ("tribocharge_field", TribochargeFieldUnit::default().info()),
    ] {
        let imp = import(name);
        let xml = std::fs::read_to_string(imp.archive_path().join("modelDescription.xml")).unwrap();
        let want = fmu_glue::model_description_xml(&info, name).unwrap();
        assert_eq!(
            xml.trim_end(),
            want,
            "{name}: stale .fmu? run `cargo xtask fmus`"
        );
        let md = imp.model_description();
        assert_eq!(md.model_variables.len(), info.variables.len());
        assert_eq!(md.co_simulation.as_ref().unwrap().model_identifier, name);
    }
}

macro_rules! all_resolved {
    ($b:expr, $($f:ident),* $(,)?) => {{
        let mut missing = Vec::new();
        $( if $b.$f.is_err() { missing.push(stringify!($f)); } )*
        missing
    }};
}

/// Every one of the 75 fmi3 functions is exported by every FMU's library
/// (fmpy resolves them all at load time and refuses an FMU that lacks one).
#[test]
fn every_fmu_exports_all_75_fmi3_functions() {
    assert_eq!(fmu_glue::export::FMI3_FUNCTIONS.len(), 75);
    for name in [
        "decay",
        "electrostatics",
        "tribocharging",
        "tribocharge_field",
    ] {
        let imp = import(name);
        let b = raw(&imp, name);
        let missing = all_resolved!(
            b,
            fmi3ActivateModelPartition,
            fmi3CompletedIntegratorStep,
            fmi3DeserializeFMUState,
            fmi3DoStep,
            fmi3EnterConfigurationMode,
            fmi3EnterContinuousTimeMode,
            fmi3EnterEventMode,
            fmi3EnterInitializationMode,
            fmi3EnterStepMode,
            fmi3EvaluateDiscreteStates,
            fmi3ExitConfigurationMode,
            fmi3ExitInitializationMode,
            fmi3FreeFMUState,
            fmi3FreeInstance,
            fmi3GetAdjointDerivative,
            fmi3GetBinary,
            fmi3GetBoolean,
            fmi3GetClock,
            fmi3GetContinuousStateDerivatives,
            fmi3GetContinuousStates,
            fmi3GetDirectionalDerivative,
            fmi3GetEventIndicators,
            fmi3GetFMUState,
            fmi3GetFloat32,
            fmi3GetFloat64,
            fmi3GetInt16,
            fmi3GetInt32,
            fmi3GetInt64,
            fmi3GetInt8,
            fmi3GetIntervalDecimal,
            fmi3GetIntervalFraction,
            fmi3GetNominalsOfContinuousStates,
            fmi3GetNumberOfContinuousStates,
            fmi3GetNumberOfEventIndicators,
            fmi3GetNumberOfVariableDependencies,
            fmi3GetOutputDerivatives,
            fmi3GetShiftDecimal,
            fmi3GetShiftFraction,
            fmi3GetString,
            fmi3GetUInt16,
            fmi3GetUInt32,
            fmi3GetUInt64,
            fmi3GetUInt8,
            fmi3GetVariableDependencies,
            fmi3GetVersion,
            fmi3InstantiateCoSimulation,
            fmi3InstantiateModelExchange,
            fmi3InstantiateScheduledExecution,
            fmi3Reset,
            fmi3SerializeFMUState,
            fmi3SerializedFMUStateSize,
            fmi3SetBinary,
            fmi3SetBoolean,
            fmi3SetClock,
            fmi3SetContinuousStates,
            fmi3SetDebugLogging,
            fmi3SetFMUState,
            fmi3SetFloat32,
            fmi3SetFloat64,
            fmi3SetInt16,
            fmi3SetInt32,
            fmi3SetInt64,
            fmi3SetInt8,
            fmi3SetIntervalDecimal,
            fmi3SetIntervalFraction,
            fmi3SetShiftDecimal,
            fmi3SetShiftFraction,
            fmi3SetString,
            fmi3SetTime,
            fmi3SetUInt16,
            fmi3SetUInt32,
            fmi3SetUInt64,
            fmi3SetUInt8,
            fmi3Terminate,
            fmi3UpdateDiscreteStates,
        );
        assert!(missing.is_empty(), "{name} lacks {missing:?}");
    }
}

/// The basic misuse cases on every FMU's real library.
#[test]
fn every_fmu_refuses_basic_misuse() {
    for (name, float_parameter) in [
        ("decay", fmu_glue::reference::vr::K),
        ("electrostatics", es::EPS_PARTICLE),
        ("tribocharging", tc::RATE_DROPPED),
        ("tribocharge_field", tf::BREAKDOWN_FIELD),
    ] {
        let imp = import(name);
        let b = raw(&imp, name);
        let token = imp.model_description().instantiation_token.clone();
        unsafe {
            let i = instantiate_raw(&b, &token);
            assert!(!i.is_null(), "{name}");
            let (mut f1, mut f2, mut f3, mut last) = (false, false, false, 0.0);
            assert_eq!(
                b.fmi3DoStep(i, 0.0, 1.0, true, &mut f1, &mut f2, &mut f3, &mut last),
                ERR,
                "{name}: doStep before initialization"
            );
            let nan = [f64::NAN];
            assert_eq!(
                b.fmi3SetFloat64(i, [float_parameter].as_ptr(), 1, nan.as_ptr(), 1),
                ERR,
                "{name}: NaN parameter"
            );
            let two = [1.0, 2.0];
            assert_eq!(
                b.fmi3SetFloat64(i, [float_parameter].as_ptr(), 1, two.as_ptr(), 2),
                ERR,
                "{name}: two values for a scalar"
            );
            assert_eq!(
                b.fmi3SetFloat64(i, [77_777].as_ptr(), 1, two.as_ptr(), 1),
                ERR,
                "{name}: unknown value reference"
            );
            assert_eq!(
                b.fmi3ExitInitializationMode(i),
                ERR,
                "{name}: exit before enter"
            );
            assert_eq!(
                b.fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0),
                OK
            );
            assert_eq!(
                b.fmi3EnterInitializationMode(i, false, 0.0, 0.0, false, 0.0),
                ERR
            );
            assert_eq!(
                b.fmi3ExitInitializationMode(i),
                OK,
                "{name}: usable after refusals"
            );
            assert_eq!(
                b.fmi3DoStep(i, 0.0, 1e-3, true, &mut f1, &mut f2, &mut f3, &mut last),
                OK,
                "{name}"
            );
            b.fmi3FreeInstance(i);
            b.fmi3FreeInstance(i);
            b.fmi3FreeInstance(null_mut());
            assert!(
                b.fmi3InstantiateModelExchange(
                    c"me".as_ptr(),
                    null(),
                    null(),
                    false,
                    false,
                    null_mut(),
                    None
                )
                .is_null(),
                "{name}: Model Exchange is not provided"
            );
        }
    }
}
