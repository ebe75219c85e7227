//! The FMI 2.0 model-description schema (`fmi2ModelDescription.xsd` and the files it includes)
//! as Rust types deriving serde's `Serialize` and `Deserialize`, for quick-xml's serde support:
//! attributes are the fields renamed `@name`, child elements the fields named as the element,
//! the choice of a variable's type element an enum under `$value`. Fields follow the element
//! order of the XSD, which serialisation keeps. Optional attributes are `Option`s and are not
//! written when `None`; attributes this crate never writes but other tools do (e.g. `copyright`,
//! `quantity`) are read and kept.
//!
//! [`FmiModelDescription::to_xml`] writes a document (declaration, two-space indentation);
//! [`FmiModelDescription::from_xml`] reads one.
//!
//! The types are grouped by the part of the document they describe, one private submodule each
//! (`interfaces`, `units`, `types`, `variables`, `structure`), all re-exported here; the root
//! element, `<LogCategories>`, `<DefaultExperiment>` and the reading and writing are in this file.

use serde::{Deserialize, Serialize};

mod interfaces;
mod structure;
mod types;
mod units;
mod variables;

pub use interfaces::{CoSimulation, ModelExchange};
pub use structure::{ModelStructure, Unknown, Unknowns};
pub use types::{
    EnumerationType, IntegerType, Item, RealType, SimpleType, SimpleTypeKind, TypeDefinitions,
};
pub use units::{BaseUnit, DisplayUnit, Unit, UnitDefinitions};
pub use variables::{
    BooleanVariable, Causality, EnumerationVariable, Initial, IntegerVariable, ModelVariables,
    RealVariable, ScalarVariable, StringVariable, Variability, VariableType,
};

/// `<fmiModelDescription>`: the root element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct FmiModelDescription {
    /// `fmiVersion`: "2.0".
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// `modelName`.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// `guid`.
    #[serde(rename = "@guid")]
    pub guid: String,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// `author`.
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    /// `version`.
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// `copyright`.
    #[serde(
        rename = "@copyright",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub copyright: Option<String>,
    /// `license`.
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    /// `generationTool`.
    #[serde(
        rename = "@generationTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_tool: Option<String>,
    /// `generationDateAndTime`, `YYYY-MM-DDThh:mm:ssZ`.
    #[serde(
        rename = "@generationDateAndTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_date_and_time: Option<String>,
    /// `variableNamingConvention`: `flat` or `structured`.
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<String>,
    /// `numberOfEventIndicators`.
    #[serde(
        rename = "@numberOfEventIndicators",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub number_of_event_indicators: Option<u32>,
    /// `<ModelExchange>`.
    #[serde(
        rename = "ModelExchange",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub model_exchange: Option<ModelExchange>,
    /// `<CoSimulation>`.
    #[serde(
        rename = "CoSimulation",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub co_simulation: Option<CoSimulation>,
    /// `<UnitDefinitions>`.
    #[serde(
        rename = "UnitDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unit_definitions: Option<UnitDefinitions>,
    /// `<TypeDefinitions>`.
    #[serde(
        rename = "TypeDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub type_definitions: Option<TypeDefinitions>,
    /// `<LogCategories>`.
    #[serde(
        rename = "LogCategories",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub log_categories: Option<LogCategories>,
    /// `<DefaultExperiment>`.
    #[serde(
        rename = "DefaultExperiment",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`.
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    /// `<ModelStructure>`.
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// `<LogCategories>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LogCategories {
    /// The `<Category>`s.
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// `<Category>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Category {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    /// `startTime`, s.
    #[serde(
        rename = "@startTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub start_time: Option<f64>,
    /// `stopTime`, s.
    #[serde(rename = "@stopTime", default, skip_serializing_if = "Option::is_none")]
    pub stop_time: Option<f64>,
    /// `tolerance`.
    #[serde(
        rename = "@tolerance",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub tolerance: Option<f64>,
    /// `stepSize`, s.
    #[serde(rename = "@stepSize", default, skip_serializing_if = "Option::is_none")]
    pub step_size: Option<f64>,
}

/// The XML declaration written before the root element.
pub const XML_DECLARATION: &str = r#"<?xml version="1.0" encoding="UTF-8"?>"#;

impl FmiModelDescription {
    /// The document: the XML declaration and the root element, indented by two spaces.
    pub fn to_xml(&self) -> Result<String, String> {
        let mut body = String::new();
        let mut ser = quick_xml::se::Serializer::new(&mut body);
        ser.indent(' ', 2);
        self.serialize(ser)
            .map_err(|e| format!("cannot write the model description: {e}"))?;
        Ok(format!("{XML_DECLARATION}\n{body}\n"))
    }

    /// Reads a document.
    pub fn from_xml(xml: &str) -> Result<FmiModelDescription, String> {
        quick_xml::de::from_str(xml).map_err(|e| format!("not an FMI 2.0 model description: {e}"))
    }

    /// The variable named `name`, with its 1-based index.
    pub fn variable(&self, name: &str) -> Option<(u32, &ScalarVariable)> {
        self.model_variables
            .variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
            .map(|(i, v)| (i as u32 + 1, v))
    }

    /// The variable at the 1-based `index` of `<ModelVariables>` (the numbering of
    /// `<ModelStructure>`).
    pub fn variable_by_index(&self, index: u32) -> Option<&ScalarVariable> {
        let i = usize::try_from(index.checked_sub(1)?).ok()?;
        self.model_variables.variables.get(i)
    }

    /// The `<Category>`s of `<LogCategories>` (none if the element is absent).
    pub fn categories(&self) -> &[Category] {
        self.log_categories
            .as_ref()
            .map_or(&[], |l| l.categories.as_slice())
    }

    /// The `<SimpleType>` named `name`.
    pub fn simple_type(&self, name: &str) -> Option<&SimpleType> {
        self.type_definitions
            .as_ref()?
            .simple_types
            .iter()
            .find(|t| t.name == name)
    }
}
