//! modelDescription.xml generated from a unit's variable table
//! ([`UnitInfo`]), never written by hand.
//!
//! The XML is built from fmi-schema's typed FMI 3.0 structs and serialized
//! with its `hard_xml` writer, so the `fmi` crate (which parses with the same
//! structs, strictly) reads back exactly what was written. fmi-schema 0.8 has
//! no `unit` attribute on `<Float64>` variables, so each SI unit becomes a
//! `<Float64Type name="SI_..." unit="...">` type definition that the variable
//! references with `declaredType`; that is standard FMI 3.0 and tools (fmpy)
//! resolve the unit through it.

use crate::si_unit::parse_si_unit;
use crate::unit::UnitInfo;
use crate::variable::{Causality, Dimension, Initial, Start, ValueRef, VarType, Variability};
use fmi_schema::fmi3 as s;
use fmi_schema::utils::AttrList;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use thiserror::Error;

/// The variable table breaks an FMI 3.0 rule.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DescriptionError {
    #[error("variable '{name}': {reason}")]
    Variable { name: String, reason: String },
    #[error("{0}")]
    Table(String),
    #[error("XML serialization failed: {0}")]
    Xml(String),
}

fn var_err(name: &str, reason: impl Into<String>) -> DescriptionError {
    DescriptionError::Variable {
        name: name.to_string(),
        reason: reason.into(),
    }
}

/// The index of each variable in the table, by value reference.
fn index_by_vr(info: &UnitInfo) -> HashMap<ValueRef, usize> {
    info.variables
        .iter()
        .enumerate()
        .map(|(i, v)| (v.vr, i))
        .collect()
}

/// Checks the FMI 3.0 rules the glue and the XML rely on: unique names and
/// value references, exactly one independent `time`, dimensions bound to
/// UInt64 structural parameters, start values present exactly where FMI
/// requires them and of the right type and length, valid
/// causality/variability/initial combinations, parseable SI units.
pub fn validate_info(info: &UnitInfo) -> Result<(), DescriptionError> {
    let mut names = BTreeSet::new();
    let mut vrs = BTreeSet::new();
    let by_vr = index_by_vr(info);
    let mut n_independent = 0;
    if info.model_name.is_empty() || info.instantiation_token.is_empty() {
        return Err(DescriptionError::Table(
            "model name and instantiation token must not be empty".into(),
        ));
    }
    if !(info.default_step.is_finite() && info.default_step > 0.0) {
        return Err(DescriptionError::Table(format!(
            "default step {} must be finite and > 0",
            info.default_step
        )));
    }
    for v in &info.variables {
        if !names.insert(v.name.as_str()) {
            return Err(var_err(&v.name, "duplicate name"));
        }
        if !vrs.insert(v.vr) {
            return Err(var_err(
                &v.name,
                format!("duplicate value reference {}", v.vr),
            ));
        }
        if let Some(u) = &v.unit {
            parse_si_unit(u).map_err(|e| var_err(&v.name, e.to_string()))?;
            if v.ty != VarType::Float64 {
                return Err(var_err(&v.name, "only Float64 variables carry a unit"));
            }
        }
        // Type / variability: only Float64 may be continuous (FMI 3.0 2.4.7.4).
        if v.variability == Variability::Continuous && v.ty != VarType::Float64 {
            return Err(var_err(&v.name, "only Float64 variables can be continuous"));
        }
        match v.causality {
            Causality::Independent => {
                n_independent += 1;
                if v.ty != VarType::Float64
                    || v.variability != Variability::Continuous
                    || v.initial.is_some()
                    || v.start != Start::None
                    || v.is_array()
                {
                    return Err(var_err(
                        &v.name,
                        "the independent variable is a scalar continuous Float64 without start/initial",
                    ));
                }
            }
            Causality::StructuralParameter => {
                if v.ty != VarType::UInt64 || v.is_array() {
                    return Err(var_err(&v.name, "structural parameters are scalar UInt64"));
                }
                if !matches!(v.variability, Variability::Fixed | Variability::Tunable) {
                    return Err(var_err(
                        &v.name,
                        "structural parameters are fixed or tunable",
                    ));
                }
                if v.initial != Some(Initial::Exact) {
                    return Err(var_err(&v.name, "structural parameters have initial=exact"));
                }
                if !matches!(v.start, Start::UInt64(n) if n > 0) {
                    return Err(var_err(&v.name, "structural parameters need a start > 0"));
                }
            }
            Causality::Parameter => {
                if !matches!(v.variability, Variability::Fixed | Variability::Tunable) {
                    return Err(var_err(&v.name, "parameters are fixed or tunable"));
                }
                if v.initial != Some(Initial::Exact) {
                    return Err(var_err(&v.name, "parameters have initial=exact"));
                }
            }
            Causality::Input => {
                if v.initial.is_some_and(|i| i != Initial::Exact) {
                    return Err(var_err(&v.name, "inputs have no initial or initial=exact"));
                }
            }
            Causality::Output | Causality::Local => {
                if v.variability == Variability::Constant {
                    if v.initial.is_some_and(|i| i != Initial::Exact) {
                        return Err(var_err(&v.name, "constants have initial=exact"));
                    }
                } else if v.variability == Variability::Fixed
                    || v.variability == Variability::Tunable
                {
                    return Err(var_err(
                        &v.name,
                        "outputs and locals are constant, discrete or continuous",
                    ));
                }
            }
        }
        // Start values: required for initial exact/approx and for inputs and
        // constants, forbidden for calculated and independent variables.
        let needs_start = matches!(v.initial, Some(Initial::Exact | Initial::Approx))
            || v.causality == Causality::Input
            || v.variability == Variability::Constant;
        let has_start = v.start != Start::None;
        if needs_start != has_start {
            return Err(var_err(
                &v.name,
                if needs_start {
                    "needs a start value"
                } else {
                    "must not have a start value (initial calculated or independent)"
                },
            ));
        }
        let type_ok = matches!(
            (&v.start, v.ty),
            (Start::None, _)
                | (Start::Float64(_), VarType::Float64)
                | (Start::UInt64(_), VarType::UInt64)
                | (Start::Boolean(_), VarType::Boolean)
        );
        if !type_ok {
            return Err(var_err(&v.name, "start value of the wrong type"));
        }
        if let Start::Float64(values) = &v.start {
            if values.iter().any(|x| !x.is_finite()) {
                return Err(var_err(&v.name, "start values must be finite"));
            }
            let len = default_len(info, &by_vr, v)?;
            if values.len() != 1 && values.len() != len {
                return Err(var_err(
                    &v.name,
                    format!(
                        "start has {} values, the variable {len} at the default sizes",
                        values.len()
                    ),
                ));
            }
        } else {
            default_len(info, &by_vr, v)?;
        }
        if v.is_array() && !matches!(v.ty, VarType::Float64) {
            return Err(var_err(&v.name, "only Float64 arrays are supported"));
        }
    }
    if n_independent != 1 {
        return Err(DescriptionError::Table(format!(
            "exactly one independent variable (time) is required, found {n_independent}"
        )));
    }
    Ok(())
}

/// Length of a variable at the structural parameters' start values.
fn default_len(
    info: &UnitInfo,
    by_vr: &HashMap<ValueRef, usize>,
    v: &crate::variable::Variable,
) -> Result<usize, DescriptionError> {
    let mut bad = None;
    let len = v.len_with(|vr| {
        let target = by_vr.get(&vr).map(|&i| &info.variables[i]);
        match target {
            Some(t) if t.causality == Causality::StructuralParameter => match t.start {
                Start::UInt64(n) => Some(n),
                _ => None,
            },
            _ => {
                bad = Some(vr);
                None
            }
        }
    });
    if let Some(vr) = bad {
        return Err(var_err(
            &v.name,
            format!("dimension refers to vr {vr}, which is not a structural parameter"),
        ));
    }
    len.ok_or_else(|| var_err(&v.name, "array size overflows"))
}

/// The `declaredType` name used for an SI unit: "SI_" + the unit with '/'
/// spelled "_per_" and '.' spelled "_".
pub fn type_name_for_unit(unit: &str) -> String {
    format!("SI_{}", unit.replace('/', "_per_").replace('.', "_"))
}

fn causality(c: Causality) -> s::Causality {
    match c {
        Causality::Parameter => s::Causality::Parameter,
        Causality::StructuralParameter => s::Causality::StructuralParameter,
        Causality::Input => s::Causality::Input,
        Causality::Output => s::Causality::Output,
        Causality::Local => s::Causality::Local,
        Causality::Independent => s::Causality::Independent,
    }
}

fn variability(v: Variability) -> s::Variability {
    match v {
        Variability::Constant => s::Variability::Constant,
        Variability::Fixed => s::Variability::Fixed,
        Variability::Tunable => s::Variability::Tunable,
        Variability::Discrete => s::Variability::Discrete,
        Variability::Continuous => s::Variability::Continuous,
    }
}

fn initial(i: Initial) -> s::Initial {
    match i {
        Initial::Exact => s::Initial::Exact,
        Initial::Approx => s::Initial::Approx,
        Initial::Calculated => s::Initial::Calculated,
    }
}

fn dimension(d: &Dimension) -> s::Dimension {
    match *d {
        Dimension::Fixed(n) => s::Dimension::Fixed(n),
        Dimension::Structural(vr) => s::Dimension::Variable(vr),
    }
}

/// Builds the typed FMI 3.0 model description of `info` for an FMU whose
/// shared library is `binaries/<platform>/<model_identifier>.so`.
pub fn model_description(
    info: &UnitInfo,
    model_identifier: &str,
) -> Result<s::Fmi3ModelDescription, DescriptionError> {
    validate_info(info)?;
    if model_identifier.is_empty()
        || !model_identifier
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
        || model_identifier.starts_with(|c: char| c.is_ascii_digit())
    {
        return Err(DescriptionError::Table(format!(
            "model identifier '{model_identifier}' is not a C identifier"
        )));
    }
    let by_vr = index_by_vr(info);

    // Units used, in a stable order.
    let units: BTreeMap<String, ()> = info
        .variables
        .iter()
        .filter_map(|v| v.unit.clone())
        .map(|u| (u, ()))
        .collect();
    let unit_definitions = units
        .keys()
        .map(|u| {
            let e = parse_si_unit(u).map_err(|e| DescriptionError::Table(e.to_string()))?;
            let nz = |x: i32| (x != 0).then_some(x);
            // fmi-schema 0.8 spells the ampere and kelvin exponents "a" and
            // "k" (the FMI 3.0 schema: "A" and "K"), and parses strictly, so
            // neither spelling works for both fmpy and the `fmi` crate: such
            // units are declared by name only (allowed by the schema).
            if e.a != 0 || e.k != 0 {
                return Ok(s::Fmi3Unit {
                    name: u.clone(),
                    ..Default::default()
                });
            }
            Ok(s::Fmi3Unit {
                name: u.clone(),
                base_unit: Some(s::BaseUnit {
                    kg: nz(e.kg),
                    m: nz(e.m),
                    s: nz(e.s),
                    a: nz(e.a),
                    k: nz(e.k),
                    mol: nz(e.mol),
                    cd: nz(e.cd),
                    rad: nz(e.rad),
                    factor: None,
                    offset: None,
                }),
                ..Default::default()
            })
        })
        .collect::<Result<Vec<_>, DescriptionError>>()?;
    let type_definitions = units
        .keys()
        .map(|u| {
            s::TypeDefinition::Float64(s::Float64Type {
                name: type_name_for_unit(u),
                unit: Some(u.clone()),
                ..Default::default()
            })
        })
        .collect::<Vec<_>>();

    let mut variables = Vec::with_capacity(info.variables.len());
    let mut unknowns = Vec::new();
    let mut initial_unknowns = Vec::new();
    for v in &info.variables {
        let description = (!v.description.is_empty()).then(|| v.description.clone());
        let dims: Vec<s::Dimension> = v.dimensions.iter().map(dimension).collect();
        let init = v.initial.map(initial);
        // The fields every typed variable of fmi-schema has; `$ty` the
        // struct, with its own start and extra fields.
        macro_rules! typed {
            ($ty:ident { $($field:ident: $value:expr),* }) => {
                s::$ty {
                    name: v.name.clone(),
                    value_reference: v.vr,
                    description,
                    causality: Some(causality(v.causality)),
                    variability: Some(variability(v.variability)),
                    dimensions: dims,
                    initial: init,
                    $($field: $value,)*
                    ..Default::default()
                }
            };
        }
        let var = match v.ty {
            VarType::Float64 => {
                let start = match &v.start {
                    Start::Float64(values) => {
                        let len = default_len(info, &by_vr, v)?;
                        // One value per element at the default sizes.
                        let full = if values.len() == 1 && len != 1 {
                            vec![values[0]; len]
                        } else {
                            values.clone()
                        };
                        Some(AttrList(full))
                    }
                    _ => None,
                };
                s::Variable::Float64(typed!(FmiFloat64 {
                    declared_type: v.unit.as_deref().map(type_name_for_unit),
                    start: start
                }))
            }
            VarType::UInt64 => s::Variable::UInt64(typed!(FmiUInt64 {
                start: match v.start {
                    Start::UInt64(n) => Some(AttrList(vec![n])),
                    _ => None,
                }
            })),
            VarType::Boolean => s::Variable::Boolean(typed!(FmiBoolean {
                start: match v.start {
                    Start::Boolean(b) => Some(AttrList(vec![b])),
                    _ => None,
                }
            })),
        };
        variables.push(var);
        if v.causality == Causality::Output {
            unknowns.push(s::VariableDependency::Output(s::Fmi3Unknown {
                value_reference: v.vr,
                ..Default::default()
            }));
            if v.initial == Some(Initial::Calculated) {
                initial_unknowns.push(s::VariableDependency::InitialUnknown(s::Fmi3Unknown {
                    value_reference: v.vr,
                    ..Default::default()
                }));
            }
        }
    }
    unknowns.extend(initial_unknowns);

    Ok(s::Fmi3ModelDescription {
        fmi_version: "3.0".into(),
        model_name: info.model_name.clone(),
        instantiation_token: info.instantiation_token.clone(),
        description: (!info.description.is_empty()).then(|| info.description.clone()),
        version: Some(env!("CARGO_PKG_VERSION").into()),
        generation_tool: Some(concat!("tribobed fmu-glue ", env!("CARGO_PKG_VERSION")).into()),
        variable_naming_convention: Some("flat".into()),
        co_simulation: Some(s::Fmi3CoSimulation {
            model_identifier: model_identifier.into(),
            needs_execution_tool: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_get_and_set_fmu_state: Some(true),
            can_serialize_fmu_state: Some(true),
            provides_directional_derivatives: Some(false),
            provides_adjoint_derivatives: Some(false),
            can_handle_variable_communication_step_size: Some(true),
            has_event_mode: Some(false),
            ..Default::default()
        }),
        unit_definitions: (!unit_definitions.is_empty()).then_some(s::UnitDefinitions {
            units: unit_definitions,
        }),
        type_definitions: (!type_definitions.is_empty())
            .then_some(s::TypeDefinitions { type_definitions }),
        log_categories: Some(s::LogCategories {
            categories: crate::logger::CATEGORIES
                .iter()
                .map(|(name, description)| s::Category {
                    name: (*name).into(),
                    description: Some((*description).into()),
                    ..Default::default()
                })
                .collect(),
        }),
        default_experiment: Some(s::DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0 * info.default_step),
            step_size: Some(info.default_step),
            ..Default::default()
        }),
        model_variables: s::ModelVariables { variables },
        model_structure: s::ModelStructure { unknowns },
        ..Default::default()
    })
}

/// modelDescription.xml text for `info` (see [`model_description`]).
pub fn model_description_xml(
    info: &UnitInfo,
    model_identifier: &str,
) -> Result<String, DescriptionError> {
    let md = model_description(info, model_identifier)?;
    fmi_schema::serialize(&md, false).map_err(|e| DescriptionError::Xml(e.to_string()))
}
