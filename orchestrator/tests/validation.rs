//! Every validation error, with a bad scene and the expected message naming
//! the file, line, column and key; and random mutations of a valid scene
//! never panic.

#[path = "validation/fuzz.rs"]
mod fuzz;

mod common;
use common::{feedback_units, source_relay_units};

use orchestrator::scene::{check_str, SceneError};
use std::path::Path;
use std::sync::LazyLock;

/// The valid scene every test mutates: a field source and relay beside the
/// feedback loop, a CSV output.
static VALID: LazyLock<String> = LazyLock::new(|| {
    format!(
        r#"[scene]
name = "valid"
stop_time = 0.1

[algorithm]
kind = "rokkam"
step = 0.01
{}{}
[output]
dir = "out/valid"
progress = false

[[output.csv]]
file = "s.csv"
variables = ["relay.output[3]", "integrator.x", "source.value:max"]
"#,
        source_relay_units(
            "parameters = { nx = 4, nz = 2 }",
            "parameters = { nx = 4, nz = 2, gain = 2.0 }"
        ),
        feedback_units("", "")
    )
});

/// 1-based line and column of the first occurrence of `needle` at or after
/// the first occurrence of `after`.
fn position(text: &str, after: &str, needle: &str) -> (usize, usize) {
    let base = text
        .find(after)
        .unwrap_or_else(|| panic!("'{after}' not in scene"));
    let off = base
        + text[base..]
            .find(needle)
            .unwrap_or_else(|| panic!("'{needle}' not in scene"));
    let line = text[..off].matches('\n').count() + 1;
    let col = off - text[..off].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// Checks that the scene fails with an error at `needle` (searched after
/// `after`), naming `key`, whose message contains `fragment`.
fn expect_error(text: &str, after: &str, needle: &str, key: &str, fragment: &str) {
    let errs = match check_str(Path::new("scenes/bad.toml"), text) {
        Ok(_) => panic!("scene accepted, expected an error about `{key}`"),
        Err(e) => e.0,
    };
    let (line, column) = position(text, after, needle);
    let found = errs.iter().any(|e: &SceneError| {
        e.line == line && e.column == column && e.key == key && e.message.contains(fragment)
    });
    let listing: Vec<String> = errs.iter().map(|e| e.to_string()).collect();
    assert!(
        found,
        "expected bad.toml:{line}:{column}: `{key}`: ...{fragment}...\ngot:\n{}",
        listing.join("\n")
    );
    let e = errs
        .iter()
        .find(|e| e.key == key && e.message.contains(fragment))
        .unwrap();
    assert!(
        e.to_string()
            .starts_with(&format!("scenes/bad.toml:{line}:{column}: `{key}`: ")),
        "{e}"
    );
}

#[test]
fn the_valid_scene_is_accepted_and_resolved() {
    let plan = check_str(Path::new("valid.toml"), &VALID).unwrap();
    assert_eq!(plan.units.len(), 4);
    assert_eq!(plan.connections.len(), 3);
    assert_eq!(plan.step, 10_000_000);
    // Topological order of the non-lagged connections.
    let names: Vec<&str> = plan
        .order
        .iter()
        .map(|&u| plan.units[u].name.as_str())
        .collect();
    assert_eq!(names, ["source", "relay", "integrator", "gain"]);
    assert_eq!(plan.connections[0].from.shape, vec![2, 4]);
}

#[test]
fn syntax_error() {
    let bad = VALID.replace("step = 0.01", "step = = 0.01");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert_eq!(errs.len(), 1);
    let (line, _) = position(&bad, "[algorithm]", "step = =");
    assert_eq!(errs[0].line, line, "{}", errs[0]);
    assert_eq!(errs[0].key, "step");
}

#[test]
fn unknown_key() {
    let bad = VALID.replace("kind = \"rokkam\"", "kind = \"rokkam\"\nstepsize = 0.1");
    expect_error(
        &bad,
        "[algorithm]",
        "stepsize",
        "stepsize",
        "unknown field `stepsize`",
    );
    let bad = VALID.replace("[output]", "[outputs]");
    expect_error(&bad, "", "outputs", "outputs", "unknown field `outputs`");
    let bad = VALID.replace("lagged = true", "laged = true");
    expect_error(&bad, "", "laged", "laged", "unknown field `laged`");
}

#[test]
fn missing_key() {
    let bad = VALID.replace("stop_time = 0.1\n", "");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert!(
        errs[0].message.contains("missing field `stop_time`"),
        "{}",
        errs[0]
    );
    assert_eq!(errs[0].key, "stop_time");
}

#[test]
fn unknown_unit() {
    let bad = VALID.replace("from = \"source.value\"", "from = \"sorce.value\"");
    expect_error(
        &bad,
        "",
        "\"sorce.value\"",
        "connection[0].from",
        "unknown unit 'sorce' (units: source, relay, integrator, gain)",
    );
}

#[test]
fn unknown_variable() {
    let bad = VALID.replace("to = \"relay.input\"", "to = \"relay.inputs\"");
    expect_error(
        &bad,
        "",
        "\"relay.inputs\"",
        "connection[0].to",
        "unknown variable 'inputs' of unit 'relay' (an inputs: input)",
    );
    let bad = VALID.replace("\"integrator.x\", \"source", "\"integrator.y\", \"source");
    expect_error(
        &bad,
        "[[output.csv]]",
        "\"integrator.y\"",
        "output.csv[0].variables[1]",
        "unknown variable 'y'",
    );
}

#[test]
fn unknown_native_unit_and_a_planned_unit() {
    let bad = VALID.replace("native = \"mock_gain\"", "native = \"mock_gian\"");
    expect_error(
        &bad,
        "",
        "\"mock_gian\"",
        "unit.gain.native",
        "unknown native unit 'mock_gian' (available: ",
    );
    // A unit the registry declares as planned is refused with its message.
    let mut registry = orchestrator::unit::registry::Registry::builtin();
    registry.plan("future", "the future unit is not available yet");
    let bad = VALID.replace("native = \"mock_gain\"", "native = \"future\"");
    let source = orchestrator::scene::SourceText::new(Path::new("scenes/bad.toml"), bad);
    let err = orchestrator::scene::validate::validate(&source, &registry).unwrap_err();
    assert!(
        err.to_string()
            .contains("the future unit is not available yet"),
        "{err}"
    );
}

#[test]
fn vtk_images_need_their_extension_and_a_free_name() {
    let with = |extra: &str| {
        format!(
            "{}\n[[output.vtk]]\nname = \"f\"\nvariables = [\"source.value\"]\nspacing = [0.1, 0.1]\n{extra}\n",
            *VALID
        )
    };
    check_str(
        Path::new("scenes/ok.toml"),
        &with("png = \"a.png\"\ngif = \"a.gif\""),
    )
    .unwrap();
    expect_error(
        &with("gif = \"a.png\""),
        "[[output.vtk]]",
        "\"a.png\"",
        "output.vtk[0].gif",
        "the file name must end in .gif",
    );
    expect_error(
        &with("png = \"s.csv\""),
        "[[output.vtk]]",
        "\"s.csv\"",
        "output.vtk[0].png",
        "the file name must end in .png",
    );
}

#[test]
fn a_units_start_lies_in_the_run() {
    let at = |t: &str| {
        VALID.replace(
            "name = \"relay\"\nnative = \"mock_relay\"",
            &format!("name = \"relay\"\nnative = \"mock_relay\"\nstart = {t}"),
        )
    };
    let plan = check_str(Path::new("scenes/ok.toml"), &at("0.05")).unwrap();
    let relay = plan.units.iter().find(|u| u.name == "relay").unwrap();
    assert_eq!(relay.start, Some(50_000_000));
    for t in ["0.1", "0.2", "-0.01"] {
        expect_error(
            &at(t),
            "name = \"relay\"",
            t,
            "unit.relay.start",
            if t.starts_with('-') {
                ""
            } else {
                "a unit's start must lie in [start_time, stop_time)"
            },
        );
    }
    expect_error(
        &at("1e-10"),
        "name = \"relay\"",
        "1e-10",
        "unit.relay.start",
        "",
    );
}

#[test]
fn unknown_parameter() {
    let bad = VALID.replace("gain = 2.0 }", "gian = 2.0 }");
    expect_error(
        &bad,
        "",
        "gian",
        "unit.relay.parameters.gian",
        "unknown parameter 'gian' of unit 'relay'",
    );
}

#[test]
fn causality_violations() {
    // An input used as a source.
    let bad = VALID.replace("from = \"source.value\"", "from = \"relay.input\"");
    expect_error(
        &bad,
        "",
        "\"relay.input\"",
        "connection[0].from",
        "causality: 'relay.input' is an input, here it must be an output",
    );
    // An output used as a destination.
    let bad = VALID.replace("to = \"gain.x\"", "to = \"gain.rate\"");
    expect_error(
        &bad,
        "",
        "\"gain.rate\"",
        "connection[1].to",
        "causality: 'gain.rate' is an output, here it must be an input",
    );
    // An input given as a parameter.
    let bad = VALID.replace(
        "native = \"mock_gain\"",
        "native = \"mock_gain\"\nparameters = { x = 1.0 }",
    );
    expect_error(
        &bad,
        "mock_gain",
        "x = 1.0",
        "unit.gain.parameters.x",
        "'x' is an input: give its value under [unit.inputs]",
    );
}

#[test]
fn unconnected_input_without_default() {
    let bad = VALID.replace(
        "[[connection]]\nfrom = \"source.value\"\nto = \"relay.input\"\n",
        "",
    );
    expect_error(
        &bad,
        "",
        "\"relay\"",
        "unit.relay.inputs.input",
        "input 'relay.input' is not connected and has no default",
    );
    // A default fixes it.
    let fixed = bad.replace("gain = 2.0 }", "gain = 2.0 }\ninputs = { input = 1.5 }");
    let plan = check_str(Path::new("ok.toml"), &fixed).unwrap();
    let relay = plan.units.iter().find(|u| u.name == "relay").unwrap();
    assert_eq!(relay.input_defaults[0].1, vec![1.5; 8]);
}

#[test]
fn type_mismatch() {
    let bad = VALID.replace("gain = 2.0 }", "gain = \"high\" }");
    expect_error(
        &bad,
        "",
        "\"high\"",
        "unit.relay.parameters.gain",
        "type mismatch: 'gain' is Float64, got string",
    );
    let bad = VALID.replace(
        "parameters = { nx = 4, nz = 2 }",
        "parameters = { nx = 4.5, nz = 2 }",
    );
    expect_error(
        &bad,
        "",
        "4.5",
        "unit.source.parameters.nx",
        "structural parameter 'nx' is a non-negative integer",
    );
    let bad = VALID.replace("lagged = true", "lagged = 1");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert!(errs[0].message.contains("invalid type"), "{}", errs[0]);
}

#[test]
fn array_shape_mismatch() {
    let bad = VALID.replace(
        "parameters = { nx = 4, nz = 2, gain",
        "parameters = { nx = 5, nz = 2, gain",
    );
    expect_error(
        &bad,
        "",
        "\"relay.input\"",
        "connection[0].to",
        "array shape mismatch: 'source.value' is an array [2, 4] but 'relay.input' is an array [2, 5]",
    );
    let bad = VALID.replace(
        "native = \"mock_gain\"",
        "native = \"mock_gain\"\ninputs = { x = [1.0, 2.0] }",
    );
    let bad = bad.replace(
        "[[connection]]\nfrom = \"integrator.x\"\nto = \"gain.x\"\n",
        "",
    );
    expect_error(
        &bad,
        "mock_gain",
        "[1.0, 2.0]",
        "unit.gain.inputs.x",
        "array shape mismatch: 'x' has 1 values, the scene gives 2",
    );
    let bad = VALID.replace("\"relay.output[3]\"", "\"relay.output[8]\"");
    expect_error(
        &bad,
        "",
        "\"relay.output[8]\"",
        "output.csv[0].variables[0]",
        "index 8 is out of range: 'relay.output' has 8 values",
    );
    let bad = VALID.replace("\"relay.output[3]\"", "\"relay.output\"");
    expect_error(
        &bad,
        "[[output.csv]]",
        "\"relay.output\"",
        "output.csv[0].variables[0]",
        "pick an element",
    );
}

#[test]
fn too_large_arrays_are_refused() {
    let bad = VALID.replace(
        "parameters = { nx = 4, nz = 2 }",
        "parameters = { nx = 4000000000000, nz = 2 }",
    );
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert!(
        errs.iter().any(|e| e.message.contains("more than the")),
        "{errs:?}"
    );
}

#[test]
fn cycles_the_algorithm_cannot_order() {
    let bad = VALID.replace("lagged = true\n", "");
    expect_error(
        &bad,
        "[[connection]]\nfrom = \"integrator.x\"",
        "[[connection]]",
        "connection[1]",
        "cycle the rokkam algorithm cannot order: integrator -> gain -> integrator",
    );
    // Jacobi needs no order.
    check_str(
        Path::new("ok.toml"),
        &bad.replace("kind = \"rokkam\"", "kind = \"jacobi\""),
    )
    .unwrap();
    // An explicit order with a backward connection that is not lagged.
    let bad = VALID.replace(
        "step = 0.01",
        "step = 0.01\norder = [\"source\", \"relay\", \"gain\", \"integrator\"]",
    );
    expect_error(
        &bad,
        "from = \"source.value\"",
        "[[connection]]",
        "connection[1]",
        "goes against algorithm.order",
    );
    let bad = VALID.replace(
        "step = 0.01",
        "step = 0.01\norder = [\"source\", \"relay\", \"gain\"]",
    );
    expect_error(
        &bad,
        "",
        "[\"source\", \"relay\", \"gain\"]",
        "algorithm.order",
        "unit 'integrator' is missing from the order",
    );
}

#[test]
fn times_and_steps() {
    let bad = VALID.replace("step = 0.01", "step = 1e-10");
    expect_error(
        &bad,
        "[algorithm]",
        "1e-10",
        "algorithm.step",
        "not a whole number of nanoseconds",
    );
    let bad = VALID.replace("stop_time = 0.1", "stop_time = -1.0");
    expect_error(&bad, "", "-1.0", "scene.stop_time", "negative");
    let bad = VALID.replace(
        "native = \"mock_gain\"",
        "native = \"mock_gain\"\nstep = 0.015",
    );
    expect_error(
        &bad,
        "mock_gain",
        "0.015",
        "unit.gain.step",
        "is not an integer multiple of algorithm.step (0.01 s)",
    );
    let bad = VALID.replace("kind = \"rokkam\"", "kind = \"gauss\"");
    expect_error(
        &bad,
        "",
        "\"gauss\"",
        "algorithm.kind",
        "unknown algorithm 'gauss'",
    );
}

#[test]
fn duplicates() {
    let bad = VALID.replace("name = \"gain\"", "name = \"relay\"");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert!(
        errs.iter().any(|e| e
            .message
            .contains("duplicate unit name (first defined at line 15")),
        "{errs:?}"
    );
    let bad = VALID.replace(
        "from = \"integrator.x\"\nto = \"gain.x\"",
        "from = \"source.value\"\nto = \"relay.input\"",
    );
    // The second feed is the error: the last occurrence of the input's name.
    let off = bad.rfind("\"relay.input\"").unwrap();
    let line = bad[..off].matches('\n').count() + 1;
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    let e = errs
        .iter()
        .find(|e| e.message.contains("already fed by connection[0]"))
        .expect("duplicate feed reported");
    assert_eq!(
        (e.line, e.column, e.key.as_str()),
        (line, 6, "connection[1].to"),
        "{e}"
    );
}

#[test]
fn every_error_is_reported_not_just_the_first() {
    let bad = VALID
        .replace("from = \"source.value\"", "from = \"sorce.value\"")
        .replace("gain = 2.0 }", "gian = 2.0 }");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert!(errs.len() >= 2, "{errs:?}");
}

#[test]
fn every_type_error_is_reported_not_just_the_first() {
    // serde stops at the first wrong type; every one is reported, in file
    // order, each at its value, with a wrong key and a missing one beside.
    let bad = VALID
        .replace("stop_time = 0.1", "stop_time = \"long\"\nstopp = 1")
        .replace("step = 0.01", "step = [0.01]")
        .replace("native = \"mock_gain\"", "native = 7")
        .replace("lagged = true", "lagged = \"yes\"")
        .replace("dir = \"out/valid\"\n", "dir = false\n")
        .replace("file = \"s.csv\"\n", "");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    let listing: Vec<String> = errs.iter().map(|e| e.to_string()).collect();
    let listing = listing.join("\n");
    for (after, needle, key, fragment) in [
        (
            "[scene]",
            "\"long\"",
            "stop_time",
            "invalid type: string \"long\", expected f64",
        ),
        ("[scene]", "stopp", "stopp", "unknown field `stopp`"),
        (
            "[algorithm]",
            "[0.01]",
            "step",
            "invalid type: sequence, expected f64",
        ),
        (
            "name = \"gain\"",
            "7",
            "native",
            "invalid type: integer `7`, expected a string",
        ),
        (
            "lagged",
            "\"yes\"",
            "lagged",
            "invalid type: string \"yes\", expected a boolean",
        ),
        (
            "[output]",
            "false",
            "dir",
            "invalid type: boolean `false`, expected a string",
        ),
        (
            "[[output.csv]]",
            "[[output.csv]]",
            "file",
            "missing field `file`",
        ),
    ] {
        expect_error(&bad, after, needle, key, fragment);
    }
    assert_eq!(errs.len(), 7, "{listing}");
    let mut sorted = errs.clone();
    sorted.sort_by_key(|e| (e.line, e.column));
    assert_eq!(sorted, errs, "in file order");
}

#[test]
fn a_wrong_table_is_one_error_not_also_its_missing_keys() {
    let bad = VALID.replace("[[output.csv]]\nfile = \"s.csv\"\nvariables = [\"relay.output[3]\", \"integrator.x\", \"source.value:max\"]\n", "csv = 5\n");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert_eq!(errs.len(), 1, "{errs:?}");
    expect_error(&bad, "[output]", "5", "csv", "invalid type: integer `5`");
    // A struct given as a number: its placeholder's missing keys are not
    // reported.
    let bad = VALID.replace(
        "[scene]\nname = \"valid\"\nstop_time = 0.1\n",
        "scene = 5\n",
    );
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert_eq!(errs.len(), 1, "{errs:?}");
    expect_error(&bad, "", "5", "scene", "invalid type: integer `5`");
}

#[test]
fn schema_errors_stop_at_the_limit() {
    let mut bad = VALID.to_string();
    for _ in 0..80 {
        bad.push_str("\n[[connection]]\nfrom = 1\nto = \"gain.x\"\n");
    }
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert_eq!(
        errs.len(),
        orchestrator::scene::load::MAX_SCHEMA_ERRORS,
        "{errs:?}"
    );
    assert!(errs
        .iter()
        .all(|e| e.key == "from" && e.message.contains("expected a string")));
}

#[test]
fn a_self_connection_is_one_clear_error() {
    let bad = VALID.replace(
        "from = \"source.value\"\nto = \"relay.input\"",
        "from = \"relay.output\"\nto = \"relay.input\"",
    );
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert_eq!(errs.len(), 1, "{errs:?}");
    expect_error(
        &bad,
        "[[connection]]",
        "\"relay.input\"",
        "connection[0].to",
        "connection from 'relay.output' to 'relay.input' links unit 'relay' to itself",
    );
    // A refused connection does not also leave its input "not connected".
    let bad = VALID.replace(
        "from = \"source.value\"\nto = \"relay.input\"",
        "from = \"source.valu\"\nto = \"relay.input\"",
    );
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert!(errs[0].message.contains("unknown variable"), "{}", errs[0]);
}

#[test]
fn huge_and_tiny_numbers_are_printed_compactly() {
    let cases = [
        (
            "stop_time = 0.1",
            "stop_time = 1e300",
            "1e300 s is too long",
        ),
        (
            "step = 0.01",
            "step = 2.5e-10",
            "2.5e-10 s is not a whole number",
        ),
    ];
    for (from, to, fragment) in cases {
        let bad = VALID.replace(from, to);
        let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
        let listing: Vec<String> = errs.iter().map(|e| e.to_string()).collect();
        let listing = listing.join("\n");
        assert!(listing.contains(fragment), "{listing}");
        assert!(!listing.contains("0000000000"), "{listing}");
        assert!(!listing.contains("0.0000"), "{listing}");
    }
}

#[test]
fn random_mutations_never_panic() {
    fuzz::run(&VALID, 3000, 20261214).assert_sound();
}

/// `cargo xtask fuzz [--mutations N] [--seed S]`: many more mutations
/// (TRIBOBED_FUZZ_MUTATIONS, default 10000; TRIBOBED_FUZZ_SEED, default 1).
#[test]
#[ignore = "long: run by cargo xtask fuzz"]
fn many_random_mutations() {
    let env = |name: &str, default: u64| {
        std::env::var(name).map_or(default, |v| {
            v.parse()
                .unwrap_or_else(|_| panic!("{name} = '{v}' is not a whole number"))
        })
    };
    let n = env("TRIBOBED_FUZZ_MUTATIONS", 10_000);
    let seed = env("TRIBOBED_FUZZ_SEED", 1);
    let counts = fuzz::run(&VALID, n, seed);
    println!("seed {seed}: {counts}");
    counts.assert_sound();
}

#[test]
fn a_line_that_names_no_key_is_reported_as_syntax() {
    let bad = VALID.replace("progress = false", "= false");
    let errs = check_str(Path::new("scenes/bad.toml"), &bad).unwrap_err().0;
    let e = &errs[0];
    assert_eq!(e.key, "<syntax>", "{e}");
    assert!(e.message.contains("keys cannot be empty"), "{e}");
    assert_eq!(
        (e.line, e.column),
        position(&bad, "[output]", "= false"),
        "{e}"
    );
}
