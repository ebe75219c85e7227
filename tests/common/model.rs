//! The FMU's variables as the tests see them: parsed from
//! `lunar_rover::model_description::MODEL_DESCRIPTION_XML` with fmi-rs, value references looked
//! up through `lunar_rover::model_description::by_name` (never numbered by hand).

use std::sync::OnceLock;

use fmi_rs::model_description::fmi2::{
    Causality, Initial, ModelDescription, Variability, VariableType,
};
use lunar_rover::model_description as md;

/// Value-reference space of a variable (Enumeration shares the Integer space).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Base {
    /// `fmi2GetReal`/`fmi2SetReal`.
    Real,
    /// `fmi2GetInteger`/`fmi2SetInteger` (Integer and Enumeration).
    Integer,
    /// `fmi2GetBoolean`/`fmi2SetBoolean`.
    Boolean,
    /// `fmi2GetString`/`fmi2SetString`.
    String,
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone)]
pub struct Var {
    /// FMI name.
    pub name: String,
    /// Value reference (from the XML).
    pub vr: u32,
    /// Value-reference space.
    pub base: Base,
    /// Declared enumeration type, for Enumeration variables.
    pub enum_type: Option<String>,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, if present.
    pub initial: Option<Initial>,
    /// `start`, if present, as written.
    pub start: Option<String>,
    /// `min`, if present.
    pub min: Option<f64>,
    /// `max`, if present.
    pub max: Option<f64>,
}

impl Var {
    /// Start value as f64 (Real, Integer, Enumeration; Boolean as 0/1).
    pub fn start_f64(&self) -> Option<f64> {
        let s = self.start.as_deref()?;
        match s {
            "true" => Some(1.0),
            "false" => Some(0.0),
            _ => s.parse().ok(),
        }
    }

    /// Start value as i32 (Integer, Enumeration, Boolean).
    pub fn start_i32(&self) -> Option<i32> {
        let s = self.start.as_deref()?;
        match s {
            "true" => Some(1),
            "false" => Some(0),
            _ => s.parse().ok(),
        }
    }

    /// A parameter or input (something a master may set).
    pub fn is_settable_kind(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

/// The parsed model description and its variables in `<ModelVariables>` order.
pub struct Model {
    /// fmi-rs' parse of `MODEL_DESCRIPTION_XML`.
    pub md: ModelDescription,
    /// Every variable.
    pub vars: Vec<Var>,
}

static MODEL: OnceLock<Model> = OnceLock::new();

/// The model description of the crate (parsed once).
pub fn model() -> &'static Model {
    MODEL.get_or_init(|| {
        let md = ModelDescription::from_string(md::MODEL_DESCRIPTION_XML)
            .unwrap_or_else(|e| panic!("fmi-rs cannot parse MODEL_DESCRIPTION_XML: {e}"));
        let vars = md.modelVariables.iter().map(convert).collect();
        Model { md, vars }
    })
}

fn num(s: &Option<String>) -> Option<f64> {
    s.as_deref().and_then(|t| t.parse().ok())
}

fn convert(v: &fmi_rs::model_description::fmi2::ScalarVariable) -> Var {
    let (base, enum_type, start, min, max) = match &v.variableType {
        VariableType::Real {
            start, min, max, ..
        } => (Base::Real, None, start.clone(), num(min), num(max)),
        VariableType::Integer {
            start, min, max, ..
        } => (Base::Integer, None, start.clone(), num(min), num(max)),
        VariableType::Enumeration {
            declaredType,
            start,
            min,
            max,
            ..
        } => (
            Base::Integer,
            Some(declaredType.clone()),
            start.clone(),
            num(min),
            num(max),
        ),
        VariableType::Boolean { start, .. } => (Base::Boolean, None, start.clone(), None, None),
        VariableType::String { start, .. } => (Base::String, None, start.clone(), None, None),
    };
    Var {
        name: v.name.clone(),
        vr: v.valueReference,
        base,
        enum_type,
        causality: v.causality,
        variability: v.variability,
        initial: v.initial,
        start,
        min,
        max,
    }
}

impl Model {
    /// The variable called `name` (panics with the name if absent).
    pub fn var(&self, name: &str) -> &Var {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name:?} in modelDescription.xml"))
    }

    /// Variables matching `pred`.
    pub fn filter(&self, pred: impl Fn(&Var) -> bool) -> Vec<&Var> {
        self.vars.iter().filter(|v| pred(v)).collect()
    }

    /// Real parameters (fixed and tunable).
    pub fn real_parameters(&self) -> Vec<&Var> {
        self.filter(|v| v.base == Base::Real && v.causality == Causality::Parameter)
    }

    /// Real inputs.
    pub fn real_inputs(&self) -> Vec<&Var> {
        self.filter(|v| v.base == Base::Real && v.causality == Causality::Input)
    }

    /// Real outputs.
    pub fn real_outputs(&self) -> Vec<&Var> {
        self.filter(|v| v.base == Base::Real && v.causality == Causality::Output)
    }

    /// Calculated parameters.
    pub fn calculated_parameters(&self) -> Vec<&Var> {
        self.filter(|v| v.causality == Causality::CalculatedParameter)
    }

    /// Largest value reference used in `base`, if any.
    pub fn max_vr(&self, base: Base) -> Option<u32> {
        self.vars
            .iter()
            .filter(|v| v.base == base)
            .map(|v| v.vr)
            .max()
    }

    /// A value reference that no variable of `base` uses.
    pub fn unused_vr(&self, base: Base) -> u32 {
        self.max_vr(base).map_or(0, |m| m + 1)
    }

    /// The `<DefaultExperiment>` as (start, stop, step, tolerance).
    pub fn default_experiment(&self) -> (f64, f64, f64, f64) {
        let de = self
            .md
            .defaultExperiment
            .as_ref()
            .expect("no <DefaultExperiment>");
        let get = |s: &Option<String>, what: &str| -> f64 {
            s.as_deref()
                .and_then(|t| t.parse().ok())
                .unwrap_or_else(|| panic!("<DefaultExperiment> has no numeric {what}"))
        };
        (
            get(&de.startTime, "startTime"),
            get(&de.stopTime, "stopTime"),
            get(&de.stepSize, "stepSize"),
            get(&de.tolerance, "tolerance"),
        )
    }
}

/// Value reference of `name` from `lunar_rover::model_description::by_name` (panics with the name
/// if the crate does not know it).
pub fn vr(name: &str) -> u32 {
    let (index, _) = md::by_name(name)
        .unwrap_or_else(|| panic!("lunar_rover::model_description has no {name:?}"));
    md::value_reference(index).unwrap_or_else(|| panic!("no value reference for {name:?}"))
}
