//! modelDescription.xml generation: the XML read back with fmi-schema (the
//! parser the `fmi` crate uses, strict about unknown attributes) carries every
//! variable of the table with the right attributes, and tables that break FMI
//! 3.0 rules are refused with a message naming the variable.

use fmi_schema::fmi3::{self as s, ArrayableVariableTrait};
use fmu_glue::reference::Decay;
use fmu_glue::{
    model_description_xml, validate_info, Causality, CoSimUnit, Dimension, Initial, Start,
    UnitInfo, VarType, Variability, Variable,
};

fn parse(xml: &str) -> s::Fmi3ModelDescription {
    fmi_schema::deserialize(xml).expect("fmi-schema parses the generated XML")
}

#[test]
fn decay_xml_round_trips_through_fmi_schema() {
    let info = Decay::default().info();
    let xml = model_description_xml(&info, "decay").unwrap();
    let md = parse(&xml);
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.model_name, "decay");
    assert_eq!(md.instantiation_token, info.instantiation_token);
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "decay");
    assert_eq!(cs.can_get_and_set_fmu_state, Some(true));
    assert_eq!(cs.can_serialize_fmu_state, Some(true));
    assert_eq!(md.model_variables.len(), info.variables.len());
    // Every variable: name, vr, causality, in table order.
    for (v, parsed) in info
        .variables
        .iter()
        .zip(md.model_variables.iter_abstract())
    {
        assert_eq!(parsed.name(), v.name);
        assert_eq!(parsed.value_reference(), v.vr);
    }
    // The array input/output are bound to the structural parameter n.
    let floats = md.model_variables.float64();
    let u = floats.iter().find(|f| f.name == "u").unwrap();
    assert_eq!(u.dimensions(), &[s::Dimension::Variable(1)]);
    // A one-value start is expanded to the default size (n = 3).
    assert_eq!(u.start.as_ref().unwrap().0, vec![0.0; 3]);
    let n = md.model_variables.uint64();
    assert_eq!(n[0].causality, Some(s::Causality::StructuralParameter));
    assert_eq!(n[0].start.as_ref().unwrap().0, vec![3]);
    // Units through declared types.
    let k = floats.iter().find(|f| f.name == "k").unwrap();
    assert_eq!(k.declared_type.as_deref(), Some("SI_1_per_s"));
    let units = &md.unit_definitions.as_ref().unwrap().units;
    assert!(units
        .iter()
        .any(|u| u.name == "1/s" && u.base_unit.as_ref().unwrap().s == Some(-1)));
    // Every output is an Output, and the calculated ones InitialUnknowns.
    let outputs: Vec<u32> = md
        .model_structure
        .outputs()
        .map(|o| o.value_reference)
        .collect();
    let initial: Vec<u32> = md
        .model_structure
        .initial_unknowns()
        .map(|o| o.value_reference)
        .collect();
    let want: Vec<u32> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect();
    assert_eq!(outputs, want);
    assert_eq!(initial, want, "all outputs are initial=calculated");
    // The time variable is the independent one.
    let time = floats.iter().find(|f| f.name == "time").unwrap();
    assert_eq!(time.causality, Some(s::Causality::Independent));
    assert!(time.start.is_none());
}

fn base() -> UnitInfo {
    let mut info = Decay::default().info();
    info.variables.truncate(6); // time, n, k, x0, u, x
    info
}

fn rejected(info: &UnitInfo, needle: &str) {
    let err = validate_info(info)
        .expect_err("must be refused")
        .to_string();
    assert!(err.contains(needle), "'{err}' should mention '{needle}'");
    assert!(matches!(
        model_description_xml(info, "decay"),
        Err(e) if e.to_string().contains(needle)
    ));
}

#[test]
fn tables_that_break_fmi_rules_are_refused() {
    validate_info(&base()).unwrap();

    let mut t = base();
    t.variables[2].name = "n".into();
    rejected(&t, "duplicate name");

    let mut t = base();
    t.variables[3].vr = t.variables[2].vr;
    rejected(&t, "duplicate value reference");

    let mut t = base();
    t.variables.remove(0);
    rejected(&t, "independent");

    let mut t = base();
    t.variables[4].dimensions = vec![Dimension::Structural(2)]; // k is not structural
    rejected(&t, "not a structural parameter");

    let mut t = base();
    t.variables[4].start = Start::Float64(vec![0.0, 1.0]); // n = 3
    rejected(&t, "start has 2 values");

    let mut t = base();
    t.variables[5].start = Start::Float64(vec![1.0]); // calculated output
    rejected(&t, "must not have a start");

    let mut t = base();
    t.variables[2].start = Start::None; // parameter
    rejected(&t, "needs a start");

    let mut t = base();
    t.variables[2].start = Start::Float64(vec![f64::NAN]);
    rejected(&t, "finite");

    let mut t = base();
    t.variables[2].unit = Some("furlong".into());
    rejected(&t, "furlong");

    let mut t = base();
    t.variables[1].variability = Variability::Continuous; // UInt64 continuous
    rejected(&t, "continuous");

    let mut t = base();
    t.variables[1].start = Start::UInt64(0);
    rejected(&t, "start > 0");

    let mut t = base();
    t.variables[2].initial = Some(Initial::Calculated);
    rejected(&t, "initial=exact");

    let mut t = base();
    t.variables.push(Variable {
        name: "flag_array".into(),
        vr: 99,
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: Some(Initial::Calculated),
        ty: VarType::Boolean,
        unit: None,
        description: String::new(),
        start: Start::None,
        dimensions: vec![Dimension::Fixed(2)],
    });
    rejected(&t, "only Float64 arrays");

    let mut t = base();
    t.default_step = 0.0;
    rejected(&t, "default step");

    assert!(
        matches!(
            model_description_xml(&base(), "9lives"),
            Err(e) if e.to_string().contains("model identifier '9lives' is not a C identifier")
        ),
        "not a C identifier"
    );
}

#[test]
fn units_with_ampere_are_declared_by_name_only() {
    // fmi-schema 0.8 would write the ampere exponent as "a" (the schema says
    // "A"): such units carry no BaseUnit, so both fmpy and fmi accept them.
    let mut t = base();
    t.variables[2].unit = Some("C/m3".into());
    let md = parse(&model_description_xml(&t, "decay").unwrap());
    let units = md.unit_definitions.unwrap().units;
    let c = units.iter().find(|u| u.name == "C/m3").unwrap();
    assert!(c.base_unit.is_none());
    let s = units.iter().find(|u| u.name == "s").unwrap();
    assert_eq!(s.base_unit.as_ref().unwrap().s, Some(1));
}
