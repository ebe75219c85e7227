//! The FMU's variables as the tests see them: parsed from
//! `lunar_rover::model_description::MODEL_DESCRIPTION_XML` with the schema types
//! `model_description::schema` (the ones `build.rs` writes it with), value references looked up
//! through `lunar_rover::model_description::by_name` (never numbered by hand).

use std::sync::OnceLock;

use lunar_rover::model_description as md;
use model_description::schema::{
    Causality, FmiModelDescription, Initial, ScalarVariable, Variability, VariableType,
};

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

/// A `start` attribute, typed like its variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// Real.
    Real(f64),
    /// Integer or Enumeration (the item value).
    Integer(i32),
    /// Boolean.
    Boolean(bool),
    /// String.
    String(String),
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
    /// Causality (`local` if absent).
    pub causality: Causality,
    /// Variability (`continuous` if absent).
    pub variability: Variability,
    /// `initial`: the attribute, or the standard's default for the causality and variability
    /// (`None` for inputs and `time`; [`ScalarVariable::initial`]).
    pub initial: Option<Initial>,
    /// `start`, if present.
    pub start: Option<Start>,
    /// `min`, if present.
    pub min: Option<f64>,
    /// `max`, if present.
    pub max: Option<f64>,
}

impl Var {
    /// Start value as f64 (Real, Integer, Enumeration; Boolean as 0/1).
    pub fn start_f64(&self) -> Option<f64> {
        match self.start.as_ref()? {
            Start::Real(x) => Some(*x),
            Start::Integer(i) => Some(f64::from(*i)),
            Start::Boolean(b) => Some(f64::from(u8::from(*b))),
            Start::String(_) => None,
        }
    }

    /// Start value as i32 (Integer, Enumeration, Boolean).
    pub fn start_i32(&self) -> Option<i32> {
        match self.start.as_ref()? {
            Start::Integer(i) => Some(*i),
            Start::Boolean(b) => Some(i32::from(*b)),
            Start::Real(_) | Start::String(_) => None,
        }
    }

    /// A parameter or input (something a master may set).
    pub fn is_settable_kind(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

/// The parsed model description and its variables in `<ModelVariables>` order.
pub struct Model {
    /// The schema's parse of `MODEL_DESCRIPTION_XML`.
    pub md: FmiModelDescription,
    /// Every variable.
    pub vars: Vec<Var>,
}

static MODEL: OnceLock<Model> = OnceLock::new();

/// The model description of the crate (parsed once).
pub fn model() -> &'static Model {
    MODEL.get_or_init(|| {
        Model::from_xml(md::MODEL_DESCRIPTION_XML)
            .unwrap_or_else(|e| panic!("MODEL_DESCRIPTION_XML: {e}"))
    })
}

fn convert(v: &ScalarVariable) -> Var {
    let (base, enum_type, start, min, max) = match &v.value {
        VariableType::Real(r) => (Base::Real, None, r.start.map(Start::Real), r.min, r.max),
        VariableType::Integer(i) => (
            Base::Integer,
            None,
            i.start.map(Start::Integer),
            i.min.map(f64::from),
            i.max.map(f64::from),
        ),
        VariableType::Enumeration(e) => (
            Base::Integer,
            Some(e.declared_type.clone()),
            e.start.map(Start::Integer),
            e.min.map(f64::from),
            e.max.map(f64::from),
        ),
        VariableType::Boolean(b) => (Base::Boolean, None, b.start.map(Start::Boolean), None, None),
        VariableType::String(t) => (
            Base::String,
            None,
            t.start.clone().map(Start::String),
            None,
            None,
        ),
    };
    Var {
        name: v.name.clone(),
        vr: v.value_reference,
        base,
        enum_type,
        causality: v.causality(),
        variability: v.variability(),
        initial: v.initial(),
        start,
        min,
        max,
    }
}

impl Model {
    /// Parses a `modelDescription.xml` (any FMU's) with the schema types.
    pub fn from_xml(xml: &str) -> Result<Model, String> {
        let md = FmiModelDescription::from_xml(xml)?;
        let vars = md.model_variables.variables.iter().map(convert).collect();
        Ok(Model { md, vars })
    }

    /// The value reference of the variable called `name`, from the XML (panics if absent).
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name).vr
    }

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
            .default_experiment
            .as_ref()
            .expect("no <DefaultExperiment>");
        let get = |x: Option<f64>, what: &str| -> f64 {
            x.unwrap_or_else(|| panic!("<DefaultExperiment> has no {what}"))
        };
        (
            get(de.start_time, "startTime"),
            get(de.stop_time, "stopTime"),
            get(de.step_size, "stepSize"),
            get(de.tolerance, "tolerance"),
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
