//! `<TypeDefinitions>`: the named simple types (`<SimpleType>`) and the enumerations' items.

use serde::{Deserialize, Serialize};

/// `<TypeDefinitions>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TypeDefinitions {
    /// The `<SimpleType>`s (at least one).
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// `<SimpleType>`: a named type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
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
    /// The type element.
    #[serde(rename = "$value")]
    pub kind: SimpleTypeKind,
}

/// The type element of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SimpleTypeKind {
    /// `<Real>`.
    Real(RealType),
    /// `<Integer>`.
    Integer(IntegerType),
    /// `<Boolean/>`.
    Boolean,
    /// `<String/>`.
    String,
    /// `<Enumeration>`.
    Enumeration(EnumerationType),
}

/// `<Real>` of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealType {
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
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

/// `<Integer>` of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IntegerType {
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// `min`.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// `max`.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
}

/// `<Enumeration>` of a `<SimpleType>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnumerationType {
    /// `quantity`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// The `<Item>`s.
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

/// `<Item>` of an enumeration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Item {
    /// `name`.
    #[serde(rename = "@name")]
    pub name: String,
    /// `value`.
    #[serde(rename = "@value")]
    pub value: i32,
    /// `description`.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}
