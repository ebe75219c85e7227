//! `<ModelVariables>`: the scalar variables, their causality, variability and initial
//! attributes (with the FMI 2.0 defaults) and their type elements.

use serde::{Deserialize, Serialize};

/// `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariables {
    /// The `<ScalarVariable>`s in order (1-based position = `ModelStructure` index).
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// The `causality` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `local` (the default).
    Local,
    /// `independent`.
    Independent,
}

/// The `variability` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    /// `constant`.
    Constant,
    /// `fixed`.
    Fixed,
    /// `tunable`.
    Tunable,
    /// `discrete`.
    Discrete,
    /// `continuous` (the default).
    Continuous,
}

/// The `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    /// `exact`.
    Exact,
    /// `approx`.
    Approx,
    /// `calculated`.
    Calculated,
}

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalarVariable {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `valueReference`.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `causality` (`local` if absent).
    #[serde(
        rename = "@causality",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub causality: Option<Causality>,
    /// `variability` (`continuous` if absent).
    #[serde(
        rename = "@variability",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variability: Option<Variability>,
    /// `initial`.
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    /// `canHandleMultipleSetPerTimeInstant`.
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// The type element.
    #[serde(rename = "$value")]
    pub value: VariableType,
}

impl ScalarVariable {
    /// The causality, with the XSD's default.
    pub fn causality(&self) -> Causality {
        self.causality.unwrap_or(Causality::Local)
    }

    /// The variability, with the XSD's default.
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or(Variability::Continuous)
    }

    /// The initial: the attribute, or where it is absent the default the FMI 2.0 standard gives
    /// for the causality and variability (section 2.2.7); `None` where it gives none: inputs,
    /// the independent variable and the combinations it does not allow.
    pub fn initial(&self) -> Option<Initial> {
        use Causality as C;
        use Variability as V;
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality(), self.variability()) {
            (C::Output | C::Local, V::Constant) | (C::Parameter, V::Fixed | V::Tunable) => {
                Some(Initial::Exact)
            }
            (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable)
            | (C::Output | C::Local, V::Discrete | V::Continuous) => Some(Initial::Calculated),
            _ => None,
        }
    }
}

/// The type element of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum VariableType {
    /// `<Real>`.
    Real(RealVariable),
    /// `<Integer>`.
    Integer(IntegerVariable),
    /// `<Boolean>`.
    Boolean(BooleanVariable),
    /// `<String>`.
    String(StringVariable),
    /// `<Enumeration>`.
    Enumeration(EnumerationVariable),
}

impl VariableType {
    /// The element name: `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub fn element(&self) -> &'static str {
        match self {
            VariableType::Real(_) => "Real",
            VariableType::Integer(_) => "Integer",
            VariableType::Boolean(_) => "Boolean",
            VariableType::String(_) => "String",
            VariableType::Enumeration(_) => "Enumeration",
        }
    }

    /// Whether the `start` attribute is given.
    pub fn has_start(&self) -> bool {
        match self {
            VariableType::Real(r) => r.start.is_some(),
            VariableType::Integer(i) => i.start.is_some(),
            VariableType::Boolean(b) => b.start.is_some(),
            VariableType::String(t) => t.start.is_some(),
            VariableType::Enumeration(e) => e.start.is_some(),
        }
    }
}

/// `<Real>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `unit`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// `displayUnit`.
    #[serde(
        rename = "@displayUnit",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub display_unit: Option<String>,
    /// `relativeQuantity`.
    #[serde(
        rename = "@relativeQuantity",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub relative_quantity: Option<bool>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
    /// `nominal`.
    #[serde(rename = "@nominal", default, skip_serializing_if = "Option::is_none")]
    pub nominal: Option<f64>,
    /// `unbounded`.
    #[serde(
        rename = "@unbounded",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unbounded: Option<bool>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// `derivative`: 1-based index of the state this is the derivative of.
    #[serde(
        rename = "@derivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivative: Option<u32>,
    /// `reinit`.
    #[serde(rename = "@reinit", default, skip_serializing_if = "Option::is_none")]
    pub reinit: Option<bool>,
}

/// `<Integer>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IntegerVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<Boolean>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BooleanVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// `<String>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StringVariable {
    /// `declaredType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// `start`.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// `<Enumeration>` of a `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationVariable {
    /// `declaredType`: the `<SimpleType>` of the items.
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// `start`: an item value.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}
