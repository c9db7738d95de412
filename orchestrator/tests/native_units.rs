//! Rokkam and Jacobi with the real electrostatics unit (native) coupled to the
//! CFD stand-in, against a hand-written coupled loop of the same two units:
//! bit-for-bit equal time series.

mod common;
use common::*;
use fmu_electrostatics::{vr as es, ElectrostaticsUnit};
use fmu_glue::CoSimUnit;
use orchestrator::algorithm::RunOptions;
use orchestrator::unit::mock::cfd::{vr as cfd_vr, MockCfd};

const NX: u64 = 8;
const NZ: u64 = 10;
const NPH: u64 = 2;
const N: usize = (NX * NZ * NPH) as usize;
const STEPS: usize = 6;
const DT: f64 = 0.01;

fn scene(kind: &str) -> String {
    format!(
        r#"
{}order = ["cfd", "electrostatics"]

[[unit]]
name = "cfd"
native = "mock_cfd"
parameters = {{ nx = {NX}, nz = {NZ}, n_phases = {NPH} }}

[[unit]]
name = "electrostatics"
native = "electrostatics"
parameters = {{ nx = {NX}, nz = {NZ}, n_phases = {NPH}, lx = 0.1, lz = 0.125, column = false }}

{CFD_ELECTROSTATICS_CONNECTIONS}
{OUTPUT_HEAD}
[[output.csv]]
file = "pair.csv"
variables = ["cfd.impulse", "electrostatics.phi:min", "electrostatics.phi[17]", "electrostatics.f_es_z[33]"]
"#,
        scene_head("native_pair", DT * STEPS as f64, kind, DT)
    )
}

fn get(u: &dyn CoSimUnit, vr: u32, n: usize) -> Vec<f64> {
    let mut v = vec![0.0; n];
    u.get_float64(vr, &mut v).unwrap();
    v
}

/// The hand-written loop; returns per step (impulse, phi min, phi[17], f_es_z[33]).
fn hand_loop(jacobi: bool) -> Vec<[f64; 4]> {
    let mut cfd = MockCfd::default();
    for (vr, v) in [(cfd_vr::NX, NX), (cfd_vr::NZ, NZ), (cfd_vr::NPH, NPH)] {
        cfd.set_uint64(vr, v).unwrap();
    }
    let mut e = ElectrostaticsUnit::default();
    for (vr, v) in [(es::NX, NX), (es::NZ, NZ), (es::N_PHASES, NPH)] {
        e.set_uint64(vr, v).unwrap();
    }
    e.set_boolean(es::COLUMN, false).unwrap();
    e.set_float64(es::LX, &[0.1]).unwrap();
    e.set_float64(es::LZ, &[0.125]).unwrap();
    cfd.enter_initialization(0.0).unwrap();
    e.enter_initialization(0.0).unwrap();
    // Initialization in order: the CFD unit sees the force start values (0).
    cfd.set_float64(cfd_vr::FX, &vec![0.0; N]).unwrap();
    cfd.set_float64(cfd_vr::FZ, &vec![0.0; N]).unwrap();
    cfd.exit_initialization().unwrap();
    let (mut alpha, mut q) = (get(&cfd, cfd_vr::ALPHA, N), get(&cfd, cfd_vr::QS, N));
    e.set_float64(es::ALPHA_S, &alpha).unwrap();
    e.set_float64(es::Q_S, &q).unwrap();
    e.exit_initialization().unwrap();
    let (mut fx, mut fz) = (get(&e, es::F_ES_X, N), get(&e, es::F_ES_Z, N));
    let mut out = Vec::new();
    for i in 0..STEPS {
        let t = i as f64 * DT;
        if jacobi {
            cfd.set_float64(cfd_vr::FX, &fx).unwrap();
            cfd.set_float64(cfd_vr::FZ, &fz).unwrap();
            e.set_float64(es::ALPHA_S, &alpha).unwrap();
            e.set_float64(es::Q_S, &q).unwrap();
            cfd.do_step(t, DT).unwrap();
            e.do_step(t, DT).unwrap();
        } else {
            cfd.set_float64(cfd_vr::FX, &fx).unwrap();
            cfd.set_float64(cfd_vr::FZ, &fz).unwrap();
            cfd.do_step(t, DT).unwrap();
            e.set_float64(es::ALPHA_S, &get(&cfd, cfd_vr::ALPHA, N))
                .unwrap();
            e.set_float64(es::Q_S, &get(&cfd, cfd_vr::QS, N)).unwrap();
            e.do_step(t, DT).unwrap();
        }
        alpha = get(&cfd, cfd_vr::ALPHA, N);
        q = get(&cfd, cfd_vr::QS, N);
        fx = get(&e, es::F_ES_X, N);
        fz = get(&e, es::F_ES_Z, N);
        let phi = get(&e, es::PHI, (NX * NZ) as usize);
        let impulse = get(&cfd, cfd_vr::IMPULSE, 1)[0];
        out.push([
            impulse,
            phi.iter().copied().fold(f64::INFINITY, f64::min),
            phi[17],
            fz[33],
        ]);
    }
    out
}

fn check(kind: &str, jacobi: bool) {
    let dir = temp_dir(&format!("native-{kind}"));
    let out = dir.join("out");
    let path = write_scene(&dir, "s.toml", &scene(kind), &out);
    run(&path, RunOptions::default()).unwrap();
    let (_, rows) = read_csv(&out.join("pair.csv"));
    let hand = hand_loop(jacobi);
    assert_eq!(rows.len(), STEPS + 1);
    for (i, h) in hand.iter().enumerate() {
        for c in 0..4 {
            assert_eq!(
                rows[i + 1][c + 1].to_bits(),
                h[c].to_bits(),
                "{kind}: step {} column {}",
                i + 1,
                c + 1
            );
        }
    }
    // The coupling is live: the force moved the impulse and phi is negative.
    assert!(hand[STEPS - 1][0] > 0.0 && hand[STEPS - 1][1] < 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn rokkam_with_the_native_electrostatics_unit_equals_the_hand_loop() {
    check("rokkam", false);
    // The two algorithms differ here (Jacobi's Poisson sees the older alpha_s),
    // so matching each hand loop is a real check of the ordering.
    assert_ne!(hand_loop(false)[2][2], hand_loop(true)[2][2]);
}

#[test]
fn jacobi_with_the_native_electrostatics_unit_equals_the_hand_loop() {
    check("jacobi", true);
}
