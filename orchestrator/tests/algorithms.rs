//! Rokkam and Jacobi against hand-written coupled loops of the same units,
//! against the closed-form solution of the discrete scheme, and converging to
//! the exact solution of dx/dt = -k x.

mod common;
use common::*;
use fmu_glue::CoSimUnit;
use orchestrator::algorithm::RunOptions;
use orchestrator::unit::mock::gain::{vr as gain_vr, Gain};
use orchestrator::unit::mock::integrator::{vr as integrator_vr, Integrator};

fn decay_scene(kind: &str, step: f64, k: f64) -> String {
    format!(
        r#"
{}{}
{OUTPUT_HEAD}
[[output.csv]]
file = "x.csv"
variables = ["integrator.x", "gain.rate"]
"#,
        scene_head("decay", "1.0", kind, step),
        feedback_units("{ x0 = 1.0 }", &format!("{{ k = {k} }}"))
    )
}

fn get(u: &dyn CoSimUnit, vr: u32) -> f64 {
    let mut v = [0.0];
    u.get_float64(vr, &mut v).unwrap();
    v[0]
}

/// The hand-written loop: returns (x, rate) after each of `n` steps.
fn hand_loop(jacobi: bool, n: usize, dt: f64, k: f64) -> Vec<(f64, f64)> {
    let mut integ = Integrator::default();
    let mut gain = Gain::default();
    integ.set_float64(integrator_vr::X0, &[1.0]).unwrap();
    gain.set_float64(gain_vr::K, &[k]).unwrap();
    integ.enter_initialization(0.0).unwrap();
    gain.enter_initialization(0.0).unwrap();
    // Initialization in order: integrator sees rate 0 (no value yet), the gain sees x0.
    integ.set_float64(integrator_vr::RATE, &[0.0]).unwrap();
    integ.exit_initialization().unwrap();
    let mut x = get(&integ, integrator_vr::X);
    gain.set_float64(gain_vr::X, &[x]).unwrap();
    gain.exit_initialization().unwrap();
    let mut rate = get(&gain, gain_vr::RATE);
    let mut out = Vec::new();
    for i in 0..n {
        let t = i as f64 * dt;
        if jacobi {
            integ.set_float64(integrator_vr::RATE, &[rate]).unwrap();
            gain.set_float64(gain_vr::X, &[x]).unwrap();
            integ.do_step(t, dt).unwrap();
            gain.do_step(t, dt).unwrap();
        } else {
            integ.set_float64(integrator_vr::RATE, &[rate]).unwrap();
            integ.do_step(t, dt).unwrap();
            gain.set_float64(gain_vr::X, &[get(&integ, integrator_vr::X)])
                .unwrap();
            gain.do_step(t, dt).unwrap();
        }
        x = get(&integ, integrator_vr::X);
        rate = get(&gain, gain_vr::RATE);
        out.push((x, rate));
    }
    out
}

fn orchestrated(kind: &str, step: f64, k: f64, tag: &str) -> Vec<Vec<f64>> {
    let dir = temp_dir(tag);
    let out = dir.join("out");
    let scene = write_scene(&dir, "decay.toml", &decay_scene(kind, step, k), &out);
    let summary = run(&scene, RunOptions::default()).unwrap();
    assert_eq!(summary.macro_steps, (1.0 / step).round() as u64);
    let (header, rows) = read_csv(&out.join("x.csv"));
    assert_eq!(header, ["time", "integrator.x", "gain.rate"]);
    std::fs::remove_dir_all(&dir).unwrap();
    rows
}

/// Rows after the first hold the hand loop's (x, rate), bit for bit.
fn assert_rows_are(rows: &[Vec<f64>], hand: &[(f64, f64)]) {
    for (i, (x, rate)) in hand.iter().enumerate() {
        assert_eq!(rows[i + 1][1].to_bits(), x.to_bits(), "x at step {}", i + 1);
        assert_eq!(
            rows[i + 1][2].to_bits(),
            rate.to_bits(),
            "rate at step {}",
            i + 1
        );
    }
}

#[test]
fn rokkam_equals_the_hand_written_gauss_seidel_loop_bit_for_bit() {
    let (dt, k) = (0.01, 2.0);
    let rows = orchestrated("rokkam", dt, k, "gs");
    let hand = hand_loop(false, 100, dt, k);
    assert_eq!(rows.len(), 101);
    assert_eq!(rows[0][1], 1.0);
    assert_rows_are(&rows, &hand);
    // Gauss-Seidel here is explicit Euler: x_n = (1 - k dt)^n exactly (to rounding).
    for (n, row) in rows.iter().enumerate() {
        let exact = (1.0 - k * dt).powi(n as i32);
        assert!(
            (row[1] - exact).abs() <= 1e-13,
            "n = {n}: {} vs {exact}",
            row[1]
        );
        // The time column comes from integer ticks (10 ms = 1e7 ns per step).
        assert_eq!(
            row[0],
            orchestrator::time::ticks_to_seconds(n as u64 * 10_000_000)
        );
    }
}

#[test]
fn jacobi_equals_the_hand_written_jacobi_loop_bit_for_bit() {
    let (dt, k) = (0.01, 2.0);
    let rows = orchestrated("jacobi", dt, k, "jac");
    let hand = hand_loop(true, 100, dt, k);
    assert_rows_are(&rows, &hand);
    // Jacobi lags the rate by one more step than Gauss-Seidel: the results differ.
    let gs = hand_loop(false, 100, dt, k);
    assert_ne!(gs[99].0, hand[99].0);
}

#[test]
fn both_algorithms_converge_to_exp_minus_k_t_at_first_order() {
    let k = 2.0;
    for kind in ["rokkam", "jacobi"] {
        let err = |dt: f64, tag: &str| {
            let rows = orchestrated(kind, dt, k, tag);
            (rows.last().unwrap()[1] - (-k).exp()).abs()
        };
        let (e1, e2) = (
            err(0.02, &format!("{kind}-c1")),
            err(0.01, &format!("{kind}-c2")),
        );
        let order = (e1 / e2).log2();
        assert!(
            (order - 1.0).abs() < 0.1,
            "{kind}: observed order {order} ({e1} -> {e2})"
        );
    }
}
