//! `cargo xtask run`: the first run, a short charged scene A on a coarse grid
//! (scenes/short/bubbling_demo.toml: 20 x 84 cells, 3 s, 3x off-centre jet
//! plus 1 % seeded noise, charge on at 1 s) through `tribobed run`; outputs
//! in out/bubbling_demo: bed.csv/bed.png, alpha.png (the solids volume
//! fraction at the end) and alpha.gif (its animation). It then says whether
//! the bed bubbled, and with which trigger. Scene B (the Poisson check) is
//! `tribobed run scenes/poisson.toml`; the electrostatics demo `tribobed demo`.

use crate::util::{cargo, root, run_cmd};
use anyhow::{Context, Result};

/// The scene `cargo xtask run` runs.
pub const DEFAULT_SCENE: &str = "scenes/short/bubbling_demo.toml";
/// Its output folder (the scene's `output.dir`).
const OUT_DIR: &str = "out/bubbling_demo";
/// The trigger the scene uses (its header documents it).
const TRIGGER: &str = "a steady 3x inlet jet over 10 % of the distributor (x/lx in [0.25, 0.35)) plus +-1 % seeded noise on the initial a_s (seed 1)";

/// Runs the default scene; extra arguments go to `tribobed run`.
pub fn run(args: &[String]) -> Result<()> {
    let mut cmd = cargo();
    cmd.args([
        "run",
        "--release",
        "--quiet",
        "--bin",
        "tribobed",
        "--",
        "run",
        DEFAULT_SCENE,
    ]);
    cmd.args(args);
    run_cmd(&mut cmd)?;
    let custom_out = args.iter().any(|a| a == "--out");
    if !custom_out {
        let csv = root().join(OUT_DIR).join("bed.csv");
        let text =
            std::fs::read_to_string(&csv).with_context(|| format!("reading {}", csv.display()))?;
        println!("{}", regime_report(&text));
    }
    Ok(())
}

/// "Did it bubble, and why" from bed.csv (columns by name).
pub fn regime_report(csv: &str) -> String {
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map(|h| h.iter().map(str::to_string).collect())
        .unwrap_or_default();
    let col = |name: &str| header.iter().position(|h| h == name);
    let (Some(b), Some(v), Some(dt)) = (
        col("cfd.bubble_count"),
        col("cfd.alpha_variance"),
        col("cfd.dt"),
    ) else {
        return "regime: bed.csv lacks cfd.bubble_count / cfd.alpha_variance / cfd.dt".into();
    };
    // Rows of another length than the header's are errors here: skipped.
    let rows: Vec<Vec<f64>> = reader
        .records()
        .filter_map(Result::ok)
        .map(|r| r.iter().filter_map(|x| x.parse().ok()).collect())
        .filter(|r: &Vec<f64>| r.len() == header.len())
        .collect();
    let bubbly = rows.iter().filter(|r| r[b] > 0.0).count();
    let max_b = rows.iter().map(|r| r[b]).fold(0.0, f64::max);
    let var_max = rows.iter().map(|r| r[v]).fold(0.0, f64::max);
    let dts: Vec<f64> = rows.iter().map(|r| r[dt]).filter(|x| *x > 0.0).collect();
    let dt_mean = dts.iter().sum::<f64>() / dts.len().max(1) as f64;
    if bubbly > 0 {
        format!(
            "regime: the bed bubbled (up to {max_b} bubbles, in {bubbly} of {} samples; a_s variance up to {var_max:.2e}; mean CFD step {dt_mean:.2e} s) with the trigger: {TRIGGER}",
            rows.len()
        )
    } else {
        format!(
            "regime: no bubbles (a_g > 0.8 regions) in any sample (a_s variance up to {var_max:.2e}; mean CFD step {dt_mean:.2e} s), even with the trigger: {TRIGGER}"
        )
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_regime_report_says_whether_it_bubbled() {
        let csv = "time,cfd.bubble_count,cfd.alpha_variance,cfd.dt\n0,0,1e-6,0\n0.1,2,3e-3,4e-3\n";
        let r = super::regime_report(csv);
        assert!(
            r.contains("the bed bubbled (up to 2 bubbles, in 1 of 2 samples"),
            "{r}"
        );
        let csv = "time,cfd.bubble_count,cfd.alpha_variance,cfd.dt\n0,0,1e-6,0\n";
        assert!(super::regime_report(csv).contains("no bubbles"));
    }
}
