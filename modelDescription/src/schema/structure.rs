//! `<ModelStructure>`: the outputs, derivatives and initial unknowns, each an `<Unknown>` by
//! index with its dependencies.

use serde::{Deserialize, Serialize};

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    /// `<Outputs>`: exactly the outputs.
    #[serde(rename = "Outputs", default, skip_serializing_if = "Option::is_none")]
    pub outputs: Option<Unknowns>,
    /// `<Derivatives>`: the state derivatives (Model Exchange).
    #[serde(
        rename = "Derivatives",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivatives: Option<Unknowns>,
    /// `<InitialUnknowns>`.
    #[serde(
        rename = "InitialUnknowns",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub initial_unknowns: Option<Unknowns>,
}

impl ModelStructure {
    /// The `<Unknown>`s of `<Outputs>` (none if the element is absent).
    pub fn outputs(&self) -> &[Unknown] {
        Unknowns::listed(&self.outputs)
    }

    /// The `<Unknown>`s of `<Derivatives>` (none if the element is absent).
    pub fn derivatives(&self) -> &[Unknown] {
        Unknowns::listed(&self.derivatives)
    }

    /// The `<Unknown>`s of `<InitialUnknowns>` (none if the element is absent).
    pub fn initial_unknowns(&self) -> &[Unknown] {
        Unknowns::listed(&self.initial_unknowns)
    }
}

/// A list of `<Unknown>`s.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknowns {
    /// The `<Unknown>`s.
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

impl Unknowns {
    /// The `<Unknown>`s of an optional list (none if it is absent).
    fn listed(list: &Option<Unknowns>) -> &[Unknown] {
        list.as_ref().map_or(&[], |l| l.unknowns.as_slice())
    }
}

/// `<Unknown>`: a variable of `<ModelVariables>` by 1-based index, with the 1-based indices
/// of the knowns it depends on (absent: on all of them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    /// `index`.
    #[serde(rename = "@index")]
    pub index: u32,
    /// `dependencies`: space-separated 1-based indices.
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies: Option<String>,
    /// `dependenciesKind`: space-separated kinds, one per dependency.
    #[serde(
        rename = "@dependenciesKind",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies_kind: Option<String>,
}

impl Unknown {
    /// The dependencies as indices (`None`: depends on every known); an entry that is not a
    /// number is an error naming it.
    pub fn dependency_indices(&self) -> Option<Result<Vec<u32>, String>> {
        let d = self.dependencies.as_ref()?;
        Some(
            d.split_whitespace()
                .map(|x| {
                    x.parse()
                        .map_err(|e| format!("dependency {x:?} of unknown {}: {e}", self.index))
                })
                .collect(),
        )
    }
}
