//! The FMI 2.0 Co-Simulation adapter: a thin, strict C ABI over `simulation::Simulation`.
//!
//! - `types`: the C types of the standard;
//! - `state_machine`: the states and the per-function masks of allowed states;
//! - `logger`: the master's logger callback and the log categories;
//! - `bindings`: which physics-core quantity each variable of the generated table is;
//! - `instance`: the semantics of every call in safe Rust;
//! - `exports`: the `extern "C"` entry points (NULL checks, panics caught).

pub mod bindings;
pub mod exports;
pub mod instance;
pub mod logger;
pub mod state_machine;
pub mod types;
pub mod uri;
