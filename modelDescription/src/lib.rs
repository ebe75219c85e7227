//! The FMI 2.0 model descriptions of the workspace's FMUs.
//!
//! - [`table`]: the declaration of a model's variables, one [`table::Variable`] per FMI
//!   variable, and the rest of a model's table ([`table::ModelTable`]).
//! - [`models`]: the tables of the FMUs (`quarter_car`, ...).
//! - [`schema`]: the FMI 2.0 model-description schema as Rust types deriving serde's
//!   `Serialize` and `Deserialize`, written and read with quick-xml's serde support.
//! - [`describe`]: a table checked against the FMI 2.0 rules, its value references and its
//!   `modelDescription.xml` (a [`schema::FmiModelDescription`]) with its GUID.
//! - [`codegen`]: the Rust bindings of a table (parameter, input, output and calculated-
//!   parameter structs with their defaults, declared-range checks and FMI accessors, the
//!   enumerations and the value references), written by a model crate's `build.rs`.
//! - [`system`]: a system of FMUs (components, parameter values, connections) checked against
//!   their model descriptions and written as an SSP 1.0 `SystemStructure.ssd`.
//! - [`guid`], [`date`]: the deterministic GUID and the generation date.

pub mod codegen;
pub mod date;
pub mod describe;
pub mod guid;
pub mod models;
pub mod schema;
pub mod system;
pub mod table;
