//! A model table checked against the FMI 2.0 rules, numbered (value references and
//! `ModelStructure` indices) and described: the [`FmiModelDescription`] of its
//! `modelDescription.xml`, the XML text and its GUID.
//!
//! The rules live in the submodule `rules` ([`validate`]), the numbering in `numbering`
//! ([`number`], [`Numbering`]), both re-exported here; this file writes the description.

use crate::guid;
use crate::schema::{self, FmiModelDescription};
use crate::table::*;

mod numbering;
mod rules;

pub use numbering::{Numbering, number};
pub use rules::validate;

/// The model description of `t` with `guid` and generation date `date`.
pub fn describe(t: &ModelTable, n: &Numbering, guid: &str, date: &str) -> FmiModelDescription {
    let cs = t.co_simulation;
    let me = t.model_exchange;
    let index_of = |name: &str| t.variables.iter().position(|v| v.name == name);
    FmiModelDescription {
        fmi_version: "2.0".into(),
        model_name: t.model_name.into(),
        guid: guid.into(),
        description: Some(t.description.into()),
        author: Some(t.author.into()),
        version: Some(t.version.into()),
        copyright: None,
        license: None,
        generation_tool: Some(t.generation_tool.into()),
        generation_date_and_time: Some(date.into()),
        variable_naming_convention: Some("flat".into()),
        number_of_event_indicators: Some(me.map_or(0, |m| m.event_indicators)),
        model_exchange: me.map(|m| schema::ModelExchange {
            model_identifier: t.model_identifier.into(),
            needs_execution_tool: Some(false),
            completed_integrator_step_not_needed: Some(m.completed_integrator_step_not_needed),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(m.get_and_set_state),
            can_serialize_fmu_state: Some(m.serialize_state),
            provides_directional_derivative: Some(m.directional_derivative),
        }),
        co_simulation: Some(schema::CoSimulation {
            model_identifier: t.model_identifier.into(),
            needs_execution_tool: Some(false),
            can_handle_variable_communication_step_size: Some(cs.variable_step_size),
            can_interpolate_inputs: Some(cs.interpolate_inputs),
            max_output_derivative_order: (cs.max_output_derivative_order > 0)
                .then_some(cs.max_output_derivative_order),
            can_run_asynchronuously: Some(false),
            can_be_instantiated_only_once_per_process: Some(false),
            can_not_use_memory_management_functions: Some(true),
            can_get_and_set_fmu_state: Some(cs.get_and_set_state),
            can_serialize_fmu_state: Some(cs.serialize_state),
            provides_directional_derivative: Some(cs.directional_derivative),
        }),
        unit_definitions: (!t.units.is_empty()).then(|| schema::UnitDefinitions {
            units: t.units.iter().map(unit).collect(),
        }),
        type_definitions: (!t.enum_types.is_empty()).then(|| schema::TypeDefinitions {
            simple_types: t.enum_types.iter().map(|e| simple_type(e)).collect(),
        }),
        log_categories: (!t.log_categories.is_empty()).then(|| schema::LogCategories {
            categories: t
                .log_categories
                .iter()
                .map(|c| schema::Category {
                    name: c.name.into(),
                    description: Some(c.description.into()),
                })
                .collect(),
        }),
        default_experiment: Some(schema::DefaultExperiment {
            start_time: Some(t.default_experiment.start_time),
            stop_time: Some(t.default_experiment.stop_time),
            tolerance: Some(t.default_experiment.tolerance),
            step_size: Some(t.default_experiment.step_size),
        }),
        model_variables: schema::ModelVariables {
            variables: t
                .variables
                .iter()
                .zip(&n.vrs)
                .map(|(v, vr)| {
                    let state = v.derivative_of.and_then(index_of);
                    scalar_variable(v, *vr, state.map(|i| i as u32 + 1))
                })
                .collect(),
        },
        model_structure: model_structure(t, n),
    }
}

fn unit(u: &Unit) -> schema::Unit {
    schema::Unit {
        name: u.name.into(),
        base_unit: u.base.map(|b| {
            let e = |x: i32| (x != 0).then_some(x);
            schema::BaseUnit {
                kg: e(b.kg),
                m: e(b.m),
                s: e(b.s),
                rad: e(b.rad),
                factor: (b.factor != 1.0).then_some(b.factor),
                offset: (b.offset != 0.0).then_some(b.offset),
                ..schema::BaseUnit::default()
            }
        }),
        display_units: u
            .display_units
            .iter()
            .map(|d| schema::DisplayUnit {
                name: d.name.into(),
                factor: Some(d.factor),
                offset: (d.offset != 0.0).then_some(d.offset),
            })
            .collect(),
    }
}

fn simple_type(e: &EnumType) -> schema::SimpleType {
    schema::SimpleType {
        name: e.name.into(),
        description: Some(e.description.into()),
        kind: schema::SimpleTypeKind::Enumeration(schema::EnumerationType {
            quantity: None,
            items: e
                .items
                .iter()
                .map(|i| schema::Item {
                    name: i.name.into(),
                    value: i.value,
                    description: Some(i.description.into()),
                })
                .collect(),
        }),
    }
}

/// The `<ScalarVariable>` of `v` with value reference `vr` and, for a derivative, the 1-based
/// index of its state.
fn scalar_variable(v: &Variable, vr: u32, derivative: Option<u32>) -> schema::ScalarVariable {
    let causality = match v.causality {
        Causality::Parameter => schema::Causality::Parameter,
        Causality::CalculatedParameter => schema::Causality::CalculatedParameter,
        Causality::Input => schema::Causality::Input,
        Causality::Output => schema::Causality::Output,
        Causality::Independent => schema::Causality::Independent,
        Causality::Local => schema::Causality::Local,
    };
    let variability = match v.variability {
        Variability::Fixed => schema::Variability::Fixed,
        Variability::Tunable => schema::Variability::Tunable,
        Variability::Discrete => schema::Variability::Discrete,
        Variability::Continuous => schema::Variability::Continuous,
    };
    let initial = v.initial.map(|i| match i {
        Initial::Exact => schema::Initial::Exact,
        Initial::Approx => schema::Initial::Approx,
        Initial::Calculated => schema::Initial::Calculated,
    });
    let int = |x: f64| x as i32;
    let value = match v.base {
        BaseType::Real => schema::VariableType::Real(schema::RealVariable {
            unit: v.unit.map(Into::into),
            display_unit: v.display_unit.map(Into::into),
            min: v.min,
            max: v.max,
            start: v.start_real(),
            derivative,
            ..schema::RealVariable::default()
        }),
        BaseType::Integer => schema::VariableType::Integer(schema::IntegerVariable {
            min: v.min.map(int),
            max: v.max.map(int),
            start: v.start_integer(),
            ..schema::IntegerVariable::default()
        }),
        BaseType::Boolean => schema::VariableType::Boolean(schema::BooleanVariable {
            declared_type: None,
            start: v.start_boolean(),
        }),
        BaseType::Enumeration(t) => {
            schema::VariableType::Enumeration(schema::EnumerationVariable {
                declared_type: t.into(),
                min: v.min.map(int),
                max: v.max.map(int),
                start: v.start_integer(),
                ..schema::EnumerationVariable::default()
            })
        }
    };
    schema::ScalarVariable {
        name: v.name.into(),
        value_reference: vr,
        description: Some(v.description.into()),
        causality: Some(causality),
        variability: Some(variability),
        initial,
        can_handle_multiple_set_per_time_instant: None,
        value,
    }
}

/// The `dependencies` attribute of `v`: the 1-based indices of its knowns, ascending (`None`:
/// the row declares none, i.e. depends on every known).
fn dependencies(t: &ModelTable, v: &Variable) -> Option<String> {
    let mut indices: Vec<usize> = v
        .dependencies?
        .iter()
        .filter_map(|name| t.variable(name))
        .map(|(k, _)| k + 1)
        .collect();
    indices.sort_unstable();
    indices.dedup();
    Some(
        indices
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(" "),
    )
}

fn model_structure(t: &ModelTable, n: &Numbering) -> schema::ModelStructure {
    let with_dependencies = |i: usize| schema::Unknown {
        index: i as u32,
        dependencies: dependencies(t, &t.variables[i - 1]),
        dependencies_kind: None,
    };
    let outputs: Vec<_> = n.outputs.iter().map(|i| with_dependencies(*i)).collect();
    let derivatives: Vec<_> = n
        .derivatives
        .iter()
        .map(|i| with_dependencies(i + 1))
        .collect();
    let unknown = |i: &usize| schema::Unknown {
        index: *i as u32,
        dependencies: None,
        dependencies_kind: None,
    };
    schema::ModelStructure {
        outputs: (!outputs.is_empty()).then_some(schema::Unknowns { unknowns: outputs }),
        derivatives: (!derivatives.is_empty()).then_some(schema::Unknowns {
            unknowns: derivatives,
        }),
        initial_unknowns: (!n.initial_unknowns.is_empty()).then(|| schema::Unknowns {
            unknowns: n.initial_unknowns.iter().map(unknown).collect(),
        }),
    }
}

/// The `modelDescription.xml` of a table, its GUID and its numbering.
#[derive(Debug, Clone, PartialEq)]
pub struct Described {
    /// The document.
    pub xml: String,
    /// Its GUID: the FNV-1a 128 hash of the document written with [`guid::GUID_PLACEHOLDER`].
    pub guid: String,
    /// The value references and structure indices.
    pub numbering: Numbering,
}

/// Validates `t`, numbers it and writes its model description with generation date `date`.
pub fn build(t: &ModelTable, date: &str) -> Result<Described, String> {
    validate(t)?;
    let numbering = number(t);
    let placeholder = describe(t, &numbering, guid::GUID_PLACEHOLDER, date).to_xml()?;
    let guid = guid::guid_of(&placeholder);
    let xml = describe(t, &numbering, &guid, date).to_xml()?;
    if xml != placeholder.replacen(guid::GUID_PLACEHOLDER, &guid, 1) {
        return Err("the guid placeholder occurs more than once in the model description".into());
    }
    Ok(Described {
        xml,
        guid,
        numbering,
    })
}

/// `generationDateAndTime`: `source_date_epoch` (seconds since 1970, UTC, as the environment
/// variable `SOURCE_DATE_EPOCH` gives it) if given, else the table's fallback.
pub fn generation_date(t: &ModelTable, source_date_epoch: Option<&str>) -> Result<String, String> {
    let Some(epoch) = source_date_epoch else {
        return Ok(t.generation_date_fallback.to_string());
    };
    let secs: i64 = epoch
        .trim()
        .parse()
        .map_err(|e| format!("SOURCE_DATE_EPOCH = {epoch:?} is not an integer: {e}"))?;
    crate::date::format_utc(secs).ok_or_else(|| {
        format!(
            "SOURCE_DATE_EPOCH = {secs} outside 0..={}",
            crate::date::MAX_EPOCH_SECONDS
        )
    })
}

#[cfg(test)]
#[path = "describe_tests.rs"]
mod tests;
