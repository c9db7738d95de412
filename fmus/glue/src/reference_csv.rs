//! Unit regression references, as the Modelica Reference-FMUs keep them:
//! beside each FMU crate (`tests/data/`), the fixed scenario's inputs
//! (`<id>_in.csv`: `time`, the parameters, the inputs, one row per
//! communication point) and the result (`<id>_ref.csv`: `time` and every
//! output), committed. The native test of each crate and the fmpy check
//! (tests/fmpy/check_fmu.py) compare a fresh run with the committed result,
//! so a change in the physics between commits is seen; `cargo xtask
//! references` rewrites the files. A change that moves a result updates its
//! reference in the same commit and says why.
//!
//! Columns: a scalar is `name`, an array element `name[i]` (flat row-major
//! index from 0). Values are written in Rust's shortest round-trip form
//! (read back bit for bit); Booleans as 0 or 1.
//!
//! Comparison: a value passes when `|run - reference| <= tolerance * scale`,
//! where `scale` is the largest magnitude of its variable (all elements, all
//! rows) in the reference, so a charge of 1e-9 C is held to the same
//! relative accuracy as a potential of 1e3 V; a variable that is zero
//! throughout must stay exactly zero.

use crate::scenario::{run, Scenario, ScenarioRun};
use crate::unit::CoSimUnit;
use std::path::{Path, PathBuf};

/// The committed inputs of FMU `id` in `dir`.
pub fn inputs_path(dir: &Path, id: &str) -> PathBuf {
    dir.join(format!("{id}_in.csv"))
}

/// The committed result of FMU `id` in `dir`.
pub fn reference_path(dir: &Path, id: &str) -> PathBuf {
    dir.join(format!("{id}_ref.csv"))
}

/// A numeric CSV table: header and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// The column names of a variable with `len` values.
fn column_names(name: &str, len: usize) -> Vec<String> {
    if len == 1 {
        vec![name.to_string()]
    } else {
        (0..len).map(|i| format!("{name}[{i}]")).collect()
    }
}

/// The variable a column belongs to (`phi[3]` -> `phi`).
pub fn variable_of(column: &str) -> &str {
    column.split_once('[').map_or(column, |(v, _)| v)
}

/// The scenario's inputs as a table: `time`, the parameters, then the
/// inputs, the same values at every communication point.
pub fn inputs_table(s: &Scenario) -> Table {
    let mut header = vec!["time".to_string()];
    let mut values = Vec::new();
    for (name, v) in &s.parameters {
        header.push(name.clone());
        values.push(*v);
    }
    for (name, v) in &s.inputs {
        header.extend(column_names(name, v.len()));
        values.extend_from_slice(v);
    }
    let rows = (0..=s.steps)
        .map(|m| {
            let mut row = vec![0.0 + m as f64 * s.step];
            row.extend_from_slice(&values);
            row
        })
        .collect();
    Table { header, rows }
}

/// A run's outputs as a table: `time`, then every output.
pub fn outputs_table(r: &ScenarioRun) -> Table {
    let mut header = vec!["time".to_string()];
    for (name, rows) in &r.outputs {
        header.extend(column_names(name, rows.first().map_or(0, Vec::len)));
    }
    let rows = r
        .times
        .iter()
        .enumerate()
        .map(|(m, &t)| {
            let mut row = vec![t];
            for (_, rows) in &r.outputs {
                row.extend_from_slice(&rows[m]);
            }
            row
        })
        .collect();
    Table { header, rows }
}

/// Writes a table (shortest round-trip numbers), atomically: a failed write
/// leaves the previous reference in place.
pub fn write_table(path: &Path, t: &Table) -> Result<(), String> {
    use atomic_write::csv_file;
    let fail = |e: &dyn std::fmt::Display| format!("writing {}: {e}", path.display());
    let mut w = csv_file::create(path).map_err(|e| fail(&e))?;
    csv_file::record(&mut w, &t.header).map_err(|e| fail(&e))?;
    for row in &t.rows {
        csv_file::record(&mut w, row.iter().map(|x| format!("{x:?}"))).map_err(|e| fail(&e))?;
    }
    csv_file::commit(w).map_err(|e| fail(&e))
}

/// Reads a table; an error names the file, line and column.
pub fn read_table(path: &Path) -> Result<Table, String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| {
        format!(
            "{}: {e} (write it with `cargo xtask references`)",
            path.display()
        )
    })?;
    let header: Vec<String> = r
        .headers()
        .map_err(|e| format!("{}: {e}", path.display()))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for record in r.records() {
        let record = record.map_err(|e| format!("{}: {e}", path.display()))?;
        let line = record.position().map_or(0, |p| p.line());
        let row = record
            .iter()
            .enumerate()
            .map(|(c, text)| {
                text.trim().parse::<f64>().map_err(|_| {
                    format!(
                        "{}:{line}: column {} ('{}'): '{text}' is not a number",
                        path.display(),
                        c + 1,
                        header.get(c).map_or("?", String::as_str)
                    )
                })
            })
            .collect::<Result<Vec<f64>, String>>()?;
        rows.push(row);
    }
    Ok(Table { header, rows })
}

/// What a comparison found.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Values compared.
    pub values: usize,
    /// Largest `|run - reference| / scale` (0 where both are 0).
    pub max_relative: f64,
    /// The values outside the tolerance, described (at most 10; `failed` counts all).
    pub failures: Vec<String>,
    pub failed: usize,
}

/// Compares `run` with `reference` (same columns and rows) under `tolerance`
/// (see the module docs).
pub fn compare(reference: &Table, run: &Table, tolerance: f64) -> Result<Comparison, String> {
    if reference.header != run.header {
        let missing: Vec<&String> = reference
            .header
            .iter()
            .filter(|h| !run.header.contains(h))
            .collect();
        let extra: Vec<&String> = run
            .header
            .iter()
            .filter(|h| !reference.header.contains(h))
            .collect();
        return Err(format!(
            "the columns differ from the reference (the run lacks {missing:?}, has new {extra:?})"
        ));
    }
    if reference.rows.len() != run.rows.len() {
        return Err(format!(
            "the run has {} rows, the reference {}",
            run.rows.len(),
            reference.rows.len()
        ));
    }
    // The scale of each column: the largest magnitude of its variable.
    let mut scale = vec![0.0f64; reference.header.len()];
    for (c, h) in reference.header.iter().enumerate() {
        let var = variable_of(h);
        scale[c] = reference
            .header
            .iter()
            .enumerate()
            .filter(|(_, o)| variable_of(o) == var)
            .flat_map(|(j, _)| reference.rows.iter().map(move |r| r[j].abs()))
            .fold(0.0, f64::max);
    }
    let mut out = Comparison {
        values: 0,
        max_relative: 0.0,
        failures: vec![],
        failed: 0,
    };
    for (m, (want, got)) in reference.rows.iter().zip(&run.rows).enumerate() {
        if want.len() != got.len() {
            return Err(format!(
                "row {m}: {} values, the reference {}",
                got.len(),
                want.len()
            ));
        }
        for (c, (&w, &g)) in want.iter().zip(got).enumerate() {
            out.values += 1;
            let diff = (g - w).abs();
            let rel = if diff == 0.0 { 0.0 } else { diff / scale[c] };
            out.max_relative = out.max_relative.max(rel);
            if diff.is_nan() || diff > tolerance * scale[c] {
                out.failed += 1;
                if out.failures.len() < 10 {
                    out.failures.push(format!(
                        "{} at t = {} (row {m}): {g:?}, reference {w:?} (difference {diff:.3e}, {rel:.3e} of the variable's largest magnitude {:.3e})",
                        reference.header[c], want[0], scale[c]
                    ));
                }
            }
        }
    }
    Ok(out)
}

/// Runs `scenario` natively and writes `<id>_in.csv` and `<id>_ref.csv` in `dir`.
pub fn write<U: CoSimUnit + Default>(
    dir: &Path,
    id: &str,
    scenario: &Scenario,
) -> Result<Vec<PathBuf>, String> {
    let result = outputs_table(&run::<U>(scenario)?);
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let (inputs, reference) = (inputs_path(dir, id), reference_path(dir, id));
    write_table(&inputs, &inputs_table(scenario))?;
    write_table(&reference, &result)?;
    Ok(vec![inputs, reference])
}

/// Runs `scenario` natively and compares it with the committed files of FMU
/// `id` in `dir`: the inputs must be the scenario's exactly (a changed
/// scenario needs new references), the outputs within its tolerance. The
/// error says what differs and how to regenerate.
pub fn check<U: CoSimUnit + Default>(
    dir: &Path,
    id: &str,
    scenario: &Scenario,
) -> Result<Comparison, String> {
    let regenerate =
        "if the change is meant, run `cargo xtask references` and say why in the commit";
    let in_path = inputs_path(dir, id);
    let committed = read_table(&in_path)?;
    let inputs = compare(&committed, &inputs_table(scenario), 0.0)
        .map_err(|e| format!("{}: {e}", in_path.display()))?;
    if inputs.failed > 0 {
        return Err(format!(
            "{}: the scenario's inputs are not those committed ({}); {regenerate}",
            in_path.display(),
            inputs.failures.join("; ")
        ));
    }
    let ref_path = reference_path(dir, id);
    let reference = read_table(&ref_path)?;
    let got = outputs_table(&run::<U>(scenario)?);
    let c = compare(&reference, &got, scenario.tolerance)
        .map_err(|e| format!("{}: {e}; {regenerate}", ref_path.display()))?;
    if c.failed > 0 {
        return Err(format!(
            "{}: {} of {} values differ by more than {:e} of their variable's largest magnitude:\n  {}\n{regenerate}",
            ref_path.display(),
            c.failed,
            c.values,
            scenario.tolerance,
            c.failures.join("\n  ")
        ));
    }
    Ok(c)
}

/// The native regression test of an FMU crate: [`check`] against the files
/// in `<manifest_dir>/tests/data`; panics with the differences. Returns the
/// comparison (for the test to print).
pub fn assert_reproduced<U: CoSimUnit + Default>(
    manifest_dir: &str,
    id: &str,
    scenario: &Scenario,
) -> Comparison {
    let dir = Path::new(manifest_dir).join("tests/data");
    match check::<U>(&dir, id, scenario) {
        Ok(c) => {
            println!(
                "{id}: {} values within {:e} (largest relative difference {:.3e})",
                c.values, scenario.tolerance, c.max_relative
            );
            c
        }
        Err(e) => panic!("{e}"),
    }
}

/// The native regression test of an FMU crate, in its `tests/reference.rs`:
/// `fmu_glue::reference_test!(fmu_cfd::CfdUnit, "cfd", fmu_cfd::reference_scenario);`
/// defines `the_committed_reference_result_is_reproduced`, which runs
/// [`assert_reproduced`] on the crate's `tests/data`.
#[macro_export]
macro_rules! reference_test {
    ($unit:ty, $id:literal, $scenario:path) => {
        #[test]
        fn the_committed_reference_result_is_reproduced() {
            $crate::reference_csv::assert_reproduced::<$unit>(
                env!("CARGO_MANIFEST_DIR"),
                $id,
                &$scenario(),
            );
        }
    };
}
