//! End-to-end tests of `tribobed fit-kinetics` and `tribobed umf`: the real lab data,
//! malformed CSVs (errors naming file, line and column) and too-small groups (skip
//! messages naming the group).

mod common;

use common::TempDir;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tribobed(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tribobed"))
        .args(args)
        .output()
        .unwrap()
}

fn run(sub: &str, csv: &Path, out: &Path, extra: &[&str]) -> (bool, String, String) {
    let mut a: Vec<&std::ffi::OsStr> = vec![
        sub.as_ref(),
        csv.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ];
    a.extend(extra.iter().map(|s| std::ffi::OsStr::new(*s)));
    let o = tribobed(&a);
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn lab(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/lab")
        .join(name)
}

const KINETICS_HEADER: &str =
    "material,category,rh_percent,u_over_umf,fluidization_time_min,charge_nC,sample_mass_g,series";

/// The records of a CSV the CLI wrote (header first), read with the `csv` crate.
fn records(path: &Path) -> Vec<Vec<String>> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(path)
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(str::to_string).collect())
        .collect()
}

fn no_temporaries(dir: &Path) {
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains(".tmp-"), "temporary file left: {name}");
    }
}

fn is_png(p: &Path) -> bool {
    std::fs::read(p)
        .map(|b| b.starts_with(b"\x89PNG\r\n\x1a\n"))
        .unwrap_or(false)
}

#[test]
fn fit_kinetics_on_the_lab_data_writes_table_csv_and_plots() {
    let d = TempDir::new("fk-lab");
    let (ok, stdout, stderr) = run(
        "fit-kinetics",
        &lab("charge_kinetics.csv"),
        &d.0,
        &["--plot"],
    );
    assert!(ok, "{stderr}");
    // 32 groups, all fitted; the MGB RH 20 % series were merged without double counting.
    // Every record as long as the header (the csv reader refuses others).
    let rows = records(&d.0.join("fit_kinetics.csv"));
    assert_eq!(rows.len(), 33, "{rows:?}");
    assert_eq!((rows[0][9].as_str(), rows[0].len()), ("status", 25));
    assert!(rows[1..].iter().all(|r| r[9] == "ok"), "{rows:?}");
    let mgb20 = rows
        .iter()
        .find(|r| r[..4] == ["MGB", "dropped", "20", "2.2"])
        .unwrap();
    assert_eq!(mgb20[5..8], ["24", "9", "15"], "{mgb20:?}");
    assert!(stdout.contains("merged series rh_sweep+velocity_sweep (9 copies dropped)"));
    assert_eq!(
        records(&d.0.join("fit_kinetics_points.csv")).len(),
        1 + 272 - 26
    );
    let pngs = std::fs::read_dir(&d.0)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert_eq!(pngs, 32);
    assert!(is_png(&d.0.join("kinetics_MGB_dropped_rh5_u2.2.png")));
    no_temporaries(&d.0);

    let (ok, stdout, stderr) = run(
        "fit-kinetics",
        &lab("charge_kinetics.csv"),
        &d.0,
        &["--weighted"],
    );
    assert!(ok, "{stderr}");
    assert!(stdout.contains("weighted by 1/h^2"));
}

#[test]
fn fit_kinetics_reports_missing_column_with_file_and_line() {
    let d = TempDir::new("fk-missing");
    let p = d.write(
        "k.csv",
        "material,category,rh_percent,u_over_umf,fluidization_time_min,charge_nC,series\nMGB,wall,5,2.2,2,-18,rh_sweep\n",
    );
    let (ok, _, stderr) = run("fit-kinetics", &p, &d.0, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("k.csv") && stderr.contains("line 1"),
        "{stderr}"
    );
    assert!(
        stderr.contains("missing column `sample_mass_g`"),
        "{stderr}"
    );
}

#[test]
fn fit_kinetics_reports_non_numeric_value_with_line_and_column() {
    let d = TempDir::new("fk-nan");
    let p = d.write(
        "k.csv",
        &format!("{KINETICS_HEADER}\nMGB,wall,5,2.2,2,-18,1.1,rh_sweep\nMGB,wall,5,2.2,5,-69,1.0,rh_sweep\nMGB,wall,5,2.2,13,-1O5,1.4,rh_sweep\n"),
    );
    let (ok, _, stderr) = run("fit-kinetics", &p, &d.0, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("k.csv: line 4, column 6 (`charge_nC`)"),
        "{stderr}"
    );
    assert!(stderr.contains("`-1O5` is not a finite number"), "{stderr}");
    assert!(!d.0.join("fit_kinetics.csv").exists());
}

#[test]
fn fit_kinetics_reports_wrong_field_count() {
    let d = TempDir::new("fk-fields");
    let p = d.write(
        "k.csv",
        &format!("{KINETICS_HEADER}\nMGB,wall,5,2.2,2,-18,1.1\n"),
    );
    let (ok, _, stderr) = run("fit-kinetics", &p, &d.0, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("k.csv: line 2: expected 8 comma-separated fields"),
        "{stderr}"
    );
}

#[test]
fn fit_kinetics_skips_small_group_by_name_and_fits_the_rest() {
    let d = TempDir::new("fk-small");
    let mut text = format!("{KINETICS_HEADER}\n");
    // A group of two points (skipped) and a full group (fitted).
    text += "CB,wall,5,1.7,1.0,-67.0,1.9,rh_sweep\nCB,wall,5,1.7,2.0,-122.0,2.3,rh_sweep\n";
    for (t, q, m) in [
        (1.0, -284.0, 2478.0),
        (2.0, -533.0, 2470.0),
        (3.0, -646.0, 2473.0),
        (5.0, -721.0, 2476.0),
        (30.0, -730.0, 2468.0),
    ] {
        text += &format!("CB,dropped,5,1.7,{t},{q},{m},rh_sweep\n");
    }
    // A group with three points at one time only (cannot separate Q_eq and tau).
    text += "CB,dropped,60,1.7,5.0,-631.0,2468.0,rh_sweep\nCB,dropped,60,1.7,5.0,-640.0,2468.0,rh_sweep\nCB,dropped,60,1.7,5.0,-620.0,2468.0,rh_sweep\n";
    // A group that never charges: tau is undetermined, the fit must be refused.
    text += "CB,wall,60,1.7,1.0,0,1.4,rh_sweep\nCB,wall,60,1.7,2.0,0,1.5,rh_sweep\nCB,wall,60,1.7,3.0,0,1.8,rh_sweep\n";
    let p = d.write("k.csv", &text);
    let (ok, stdout, stderr) = run("fit-kinetics", &p, &d.0, &[]);
    assert!(
        stderr.contains("group CB wall RH 60 % u/Umf 1.7: not converged: J^T W J singular"),
        "{stderr}"
    );
    assert!(
        stdout.contains("NOT CONVERGED: J^T W J singular"),
        "{stdout}"
    );
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains("group CB wall RH 5 % u/Umf 1.7: skipped: 2 point(s)"),
        "{stderr}"
    );
    assert!(
        stderr
            .contains("group CB dropped RH 60 % u/Umf 1.7: skipped: 1 distinct fluidization time"),
        "{stderr}"
    );
    assert!(stdout.contains("SKIPPED"), "{stdout}");
    let csv = std::fs::read_to_string(d.0.join("fit_kinetics.csv")).unwrap();
    assert!(
        csv.lines()
            .any(|l| l.starts_with("CB,dropped,5,1.7,") && l.contains(",ok,")),
        "{csv}"
    );
    assert!(
        csv.lines()
            .any(|l| l.starts_with("CB,wall,5,1.7,") && l.contains(",skipped,")),
        "{csv}"
    );
}

/// Every group skipped (or not converged): the files say why per group, and
/// the exit status is a failure, not a success with no answer.
#[test]
fn fit_kinetics_fails_when_no_group_could_be_fitted() {
    let d = TempDir::new("fk-none");
    let mut text = format!("{KINETICS_HEADER}\n");
    text += "CB,wall,5,1.7,1.0,-67.0,1.9,rh_sweep\nCB,wall,5,1.7,2.0,-122.0,2.3,rh_sweep\n";
    text += "CB,dropped,60,1.7,5.0,-631.0,2468.0,rh_sweep\nCB,dropped,60,1.7,5.0,-640.0,2468.0,rh_sweep\nCB,dropped,60,1.7,5.0,-620.0,2468.0,rh_sweep\n";
    let p = d.write("k.csv", &text);
    let (ok, _, stderr) = run("fit-kinetics", &p, &d.0, &[]);
    assert!(!ok, "{stderr}");
    assert!(
        stderr.contains("no group of")
            && stderr.contains("could be fitted (2 groups: 2 skipped, 0 not converged"),
        "{stderr}"
    );
    let csv = std::fs::read_to_string(d.0.join("fit_kinetics.csv")).unwrap();
    assert_eq!(
        csv.lines()
            .skip(1)
            .filter(|l| l.contains(",skipped,"))
            .count(),
        2,
        "{csv}"
    );
    no_temporaries(&d.0);
}

#[test]
fn umf_on_the_lab_data_writes_table_csv_and_plots() {
    let d = TempDir::new("umf-lab");
    let (ok, stdout, stderr) = run("umf", &lab("umf_pressure_drop.csv"), &d.0, &["--plot"]);
    assert!(ok, "{stderr}");
    for m in ["SGB", "MGB", "CGB", "CB"] {
        assert!(stdout.contains(&format!("  {m:<6} U_mf ")), "{stdout}");
    }
    let rows = records(&d.0.join("umf.csv"));
    assert_eq!(rows.len(), 12);
    assert!(rows.iter().all(|r| r.len() == 18), "{rows:?}");
    assert!(rows[1..].iter().all(|r| r[17] == "ok"), "{rows:?}");
    assert!(is_png(&d.0.join("umf_MGB_rh20.png")));
    no_temporaries(&d.0);
    // The correlations with d50 instead of the Sauter diameter (physics.md 1.8 by hand:
    // MGB d50 267 um gives Wen-Yu U_mf 0.05735 m/s).
    let (ok, stdout, stderr) = run(
        "umf",
        &lab("umf_pressure_drop.csv"),
        &d.0,
        &["--diameter", "d50"],
    );
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("Wen-Yu 0.05735 m/s") && stdout.contains("d50 267 um"),
        "{stdout}"
    );
}

#[test]
fn umf_reports_bad_input_with_file_line_and_column() {
    let d = TempDir::new("umf-bad");
    let header = "material,rh_percent,flow_nm3_per_h,flow_m3_per_s,u_superficial_m_per_s,dp_mbar";
    let p = d.write(
        "u.csv",
        &format!("{header}\nMGB,5,0.37,9.60E-05,1.22E-02,3.78\nMGB,5,0.67,1.74E-04,fast,7.14\n"),
    );
    let (ok, _, stderr) = run("umf", &p, &d.0, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("u.csv: line 3, column 5 (`u_superficial_m_per_s`)"),
        "{stderr}"
    );
    let p = d.write(
        "v.csv",
        "material,rh_percent,u_superficial_m_per_s,dp_mbar\nMGB,5,0.01,3\n",
    );
    let (ok, _, stderr) = run("umf", &p, &d.0, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("v.csv: line 1: missing column `flow_nm3_per_h`"),
        "{stderr}"
    );
    // Too few points on a curve: a skip message naming it.
    let p = d.write(
        "w.csv",
        &format!(
            "{header}\nMGB,5,0.37,9.60E-05,1.22E-02,3.78\nMGB,5,0.67,1.74E-04,2.21E-02,7.14\n"
        ),
    );
    let (ok, _, stderr) = run("umf", &p, &d.0, &[]);
    assert!(ok, "{stderr}");
    assert!(
        stderr.contains("curve MGB RH 5 %: cannot fit: 2 points"),
        "{stderr}"
    );
}

#[test]
fn a_label_with_a_comma_is_quoted_in_and_out_not_rewritten() {
    // RFC 4180 quoting through the csv crate, both ways: the material
    // "X,Y" is read as one field and written back quoted, not as "X;Y".
    let d = TempDir::new("fk-quoted");
    let mut text = format!("{KINETICS_HEADER}\n");
    for (t, q) in [
        (1.0, -67.0),
        (2.0, -122.0),
        (5.0, -200.0),
        (13.0, -230.0),
        (30.0, -240.0),
    ] {
        text += &format!("\"X,Y\",wall,5,1.7,{t},{q},1.9,rh_sweep\n");
    }
    let input = d.write("k.csv", &text);
    let out = d.0.join("out");
    let (_, _, stderr) = run("fit-kinetics", &input, &out, &[]);
    let fits = std::fs::read_to_string(out.join("fit_kinetics.csv"))
        .unwrap_or_else(|e| panic!("{e}: {stderr}"));
    assert!(
        fits.lines()
            .nth(1)
            .unwrap()
            .starts_with("\"X,Y\",wall,5,1.7,"),
        "{fits}"
    );
    let rows = records(&out.join("fit_kinetics.csv"));
    assert_eq!((rows.len(), rows[1][0].as_str()), (2, "X,Y"));
    let points = records(&out.join("fit_kinetics_points.csv"));
    assert_eq!(points.len(), 6);
    assert!(points[1..].iter().all(|r| r[0] == "X,Y" && r.len() == 11));
}
