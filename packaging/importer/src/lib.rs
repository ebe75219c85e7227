//! A general FMI 2.0 importer: loads an FMU's shared library and wraps its C API.
//!
//! Used by the `packaging` binary (the default run, `packaging run`) and by every FMU integration
//! test of the workspace. Every C type and function type comes from the workspace's `fmi2` crate
//! (re-exported as [`fmi2`]), the one definition the FMU's exporter uses too.
//!
//! - [`FmuLibrary::load`] opens the library with `libloading` and resolves every FMI 2.0 common
//!   and Co-Simulation function into [`Fmi2Functions`] (mandatory: the error names every missing
//!   symbol), and the Model Exchange functions where the binary has them (`Option` fields).
//! - [`master`] runs a system of FMUs (`model_description::system`) with the fixed-step
//!   Jacobi master of ecos and fmpy.
//! - [`me_master`] integrates one Model Exchange instance ([`me_master::MeMaster`]: RK4 or
//!   Euler at a fixed step, state events located by bisection, the event iteration): the
//!   master of packaging's documentation run and of the Model Exchange tests.
//! - [`archive`] unpacks an FMU (ZIP, zip-slip safe) and reads its entries; [`workspace`] says
//!   where this workspace's build puts its FMUs (the cargo target directory).
//! - [`Instance`] owns one FMU instance, its callbacks and its [`LogSink`], and wraps each
//!   function in a safe method returning [`Status`] (functions without results) or
//!   `Result<T, Status>` (functions with results: `Ok` for `fmi2OK` and `fmi2Warning`,
//!   `Err(status)` otherwise).
//! - Model Exchange: [`Instance::instantiate_model_exchange`] and a wrapper per ME function
//!   ([`Instance::new_discrete_states`] gives an [`EventInfo`],
//!   [`Instance::completed_integrator_step`] a [`StepCompletion`]); the `*_raw` variants pass
//!   pointers and counts unchanged (NULL arrays, wrong sizes) for misuse tests. A binary without
//!   the ME functions still loads; their wrappers then return `fmi2Error` without a call.
//!
//! # The logger
//!
//! `fmi2CallbackLogger` is a C variadic function (`logger(env, instanceName, status, category,
//! message, ...)`, printf-style), which stable Rust can call and take the address of but cannot
//! define. The logger handed to the FMU is therefore a few lines of C (`src/logger.c`, compiled
//! by `build.rs` with the `cc` crate): it reads the arguments with `va_list` and `vsnprintf`, as
//! any C master does, so every format the FMU uses (`%s`, `%d`, `%g`, `%%`, ...) is rendered, on
//! every platform and calling convention, and passes the finished text to a non-variadic Rust
//! function that records it in the instance's [`LogSink`]. (The importer this crate replaces
//! declared the logger as a six-argument Rust function and relied on the x86-64 System V
//! convention placing the first variadic pointer where a sixth argument goes: it understood only
//! `"%s"` and could not be built elsewhere.) See [`callbacks_with_environment`] for
//! `componentEnvironment` and what a NULL one does.

pub use fmi2;

pub mod archive;
mod instance;
mod library;
mod logger;
pub mod master;
pub mod me_master;
mod status;
mod uri;
pub mod workspace;

pub use instance::{EventInfo, FmuState, Instance, InstantiateError, StepCompletion};
pub use library::{Fmi2Functions, FmuLibrary};
pub use logger::{LogRecord, LogSink, callbacks_with_environment, logger, null_environment_sink};
pub use status::{Status, StatusKind};
pub use uri::file_uri;
