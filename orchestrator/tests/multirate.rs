//! Multirate with integer ticks: a unit with a 10x longer step is called
//! exactly 1/10 as often, and time does not drift over 1e6 steps.

mod common;
use common::*;
use orchestrator::algorithm::RunOptions;

fn scene(step: f64, stop: f64, slow: &str, every_csv: f64) -> String {
    format!(
        r#"
{}
[[unit]]
name = "fast"
native = "mock_counter"

[[unit]]
name = "slow"
native = "mock_counter"
{slow}

{OUTPUT_HEAD}
[[output.csv]]
file = "clocks.csv"
every = {every_csv}
variables = ["fast.calls", "fast.time", "fast.gaps", "slow.calls", "slow.time", "slow.gaps"]
"#,
        scene_head("clocks", stop, "rokkam", step)
    )
}

#[test]
fn a_unit_with_a_ten_times_longer_step_is_called_one_tenth_as_often() {
    for (slow, tag) in [("step = 0.01", "mr-step"), ("every = 10", "mr-every")] {
        let dir = temp_dir(tag);
        let out = dir.join("out");
        let path = write_scene(&dir, "s.toml", &scene(1e-3, 1.0, slow, 0.1), &out);
        let summary = run(&path, RunOptions::default()).unwrap();
        assert_eq!(summary.macro_steps, 1000);
        let (_, rows) = read_csv(&out.join("clocks.csv"));
        assert_eq!(rows.len(), 11);
        for row in &rows {
            let (t, fast_calls, slow_calls) = (row[0], row[1], row[4]);
            let k = (t * 1000.0).round();
            assert_eq!(fast_calls, k);
            // The slow unit has stepped once per 10 fast steps, exactly.
            assert_eq!(slow_calls, (k / 10.0).floor());
            assert_eq!(row[3], 0.0, "fast unit saw a gap in time");
            assert_eq!(row[6], 0.0, "slow unit saw a gap in time");
            // t + dt as the unit adds it: within one rounding of the master's time.
            assert!(
                (row[5] - t).abs() <= f64::EPSILON * t.max(1e-300),
                "slow unit at {} vs {t}",
                row[5]
            );
        }
        let units = &summary.skip.units;
        assert_eq!(units[0].steps, 10 * units[1].steps);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn time_does_not_drift_over_a_million_steps() {
    // 1e6 steps of 1 us: summing 1e-6 in floating point a million times misses
    // 1.0 by ~1e-11; integer ticks land on it exactly.
    let mut naive = 0.0f64;
    for _ in 0..1_000_000 {
        naive += 1e-6;
    }
    assert!((naive - 1.0).abs() > 1e-12, "the naive sum drifts");

    let dir = temp_dir("drift");
    let out = dir.join("out");
    let path = write_scene(&dir, "s.toml", &scene(1e-6, 1.0, "every = 10", 0.25), &out);
    let summary = run(&path, RunOptions::default()).unwrap();
    assert_eq!(summary.macro_steps, 1_000_000);
    assert_eq!(summary.t_end, 1.0);
    let (_, rows) = read_csv(&out.join("clocks.csv"));
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 0.25, 0.5, 0.75, 1.0]);
    let last = rows.last().unwrap();
    assert_eq!(last[1], 1e6);
    assert_eq!(last[4], 1e5);
    // The units' own end times are t + dt from ticks: within one rounding of 1.
    assert!(
        (last[2] - 1.0).abs() <= f64::EPSILON,
        "fast unit at {}",
        last[2]
    );
    assert!(
        (last[5] - 1.0).abs() <= f64::EPSILON,
        "slow unit at {}",
        last[5]
    );
    assert_eq!(last[3], 0.0);
    assert_eq!(last[6], 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A unit with a later `start` is not stepped before it: the macro step is
/// cut to land on the start, its outputs stay at their start values (zero)
/// until its first step, which runs from the start time; the summary says so.
#[test]
fn a_unit_with_a_later_start_is_not_stepped_before_it() {
    let dir = temp_dir("unit-start");
    let text = format!(
        r#"
{}
[[unit]]
name = "early"
native = "mock_counter"

[[unit]]
name = "late"
native = "mock_counter"
start = 0.05

{OUTPUT_HEAD}
[[output.csv]]
file = "c.csv"
variables = ["early.calls", "late.calls", "late.time", "late.gaps"]
"#,
        scene_head("late", "0.1", "rokkam", "0.03")
    );
    let out = dir.join("out");
    let path = write_scene(&dir, "late.toml", &text, &out);
    let summary = run(&path, RunOptions::default()).unwrap();
    assert_eq!(summary.starts, vec![("late".to_string(), 0.05)]);
    assert!(summary
        .to_string()
        .contains("unit late: not stepped before t = 0.05 s"));
    let (_, rows) = read_csv(&out.join("c.csv"));
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    // 0.03, cut at the start 0.05, then back on the 0.03 grid: 0.06, 0.09, 0.1.
    let expected = [0.0, 0.03, 0.05, 0.06, 0.09, 0.1];
    assert_eq!(times.len(), expected.len(), "{times:?}");
    for (t, e) in times.iter().zip(expected) {
        assert!((t - e).abs() < 1e-12, "{times:?}");
    }
    let late: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    assert_eq!(late, vec![0.0, 0.0, 0.0, 1.0, 2.0, 3.0]);
    let early: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    assert_eq!(early, vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    // Its first step starts at 0.05 (one jump from its initialization at 0).
    let last = rows.last().unwrap();
    assert!((last[3] - 0.1).abs() < 1e-12);
    assert_eq!(last[4], 1.0);
    let _ = std::fs::remove_dir_all(&dir);
}
