//! Shared helpers of the FMU integration tests.
//!
//! - [`fmu`]: builds every `.fmu` of the workspace once per test binary (`cargo run --release
//!   -p packaging`); `fmu::workspace_fmu(id)` gives one by model identifier, unpacked into a
//!   per-binary temporary directory, loaded and its model description parsed;
//!   `fmu::WORKSPACE_FMUS` lists them; [`load`] gives the importer's (`fmi2_importer`)
//!   `FmuLibrary` of the quarter car.
//! - [`model`]: the variables, read from `lunar_rover::model_description`'s XML with the schema
//!   types `model_description::schema` (value references are never numbered by hand).
//! - [`validate`]: the FMI 2.0 rules a model description must satisfy, on the schema types.
//! - [`logcap`]: a logger of our own for raw `fmi2Instantiate` calls (NULL names, wrong GUIDs).
//! - [`run`]: lifecycle helpers (instantiate, initialise, step, traces of named outputs).
//! - [`reference`]: the physics core driven with the same communication steps.
//! - [`me`]: the Model Exchange layout (from `<Derivatives>`) and `MeSim`, the importer's ME
//!   master (`fmi2_importer::me_master`) over the quarter car.
//! - [`states`]: the tests' one table of the FMI 2.0 state machine (which function in which
//!   instance state), written from the standard.
//! - `misuse/` (not a module here: the two misuse catalogues include it with `#[path]`): the
//!   machinery of the misuse catalogue and its model-independent case builders.

#![allow(dead_code)]

pub mod fmu;
pub mod logcap;
pub mod me;
pub mod model;
pub mod reference;
pub mod run;
pub mod states;
pub mod validate;

#[allow(unused_imports)]
pub use fmu::{fmu_dir, fmu_path, load, resource_uri, so_path};
