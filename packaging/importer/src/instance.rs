//! One FMU instance and safe wrappers of its functions.
//!
//! This file holds the instance itself (instantiation, the log, the life cycle and freeing);
//! the wrappers of the other functions are in the submodules `values` (variables and
//! derivatives), `fmu_state`, `status_queries` and `model_exchange`.

use std::ffi::{CString, c_void};
use std::fmt;

use fmi2::{
    FMI2_COSIMULATION, FMI2_FALSE, FMI2_MODEL_EXCHANGE, FMI2_TRUE, fmi2Boolean,
    fmi2CallbackFunctions, fmi2Component, fmi2String, fmi2Type,
};

use crate::library::{Fmi2Functions, FmuLibrary};
use crate::logger::{LogRecord, LogSink};
use crate::status::Status;

mod fmu_state;
mod model_exchange;
mod status_queries;
mod values;

pub use fmu_state::FmuState;
pub use model_exchange::{EventInfo, StepCompletion};

/// Why `fmi2Instantiate` failed, with the log records it produced.
#[derive(Debug, Clone)]
pub struct InstantiateError {
    /// What went wrong.
    pub reason: String,
    /// Log records emitted during the failed call.
    pub logs: Vec<LogRecord>,
}

impl fmt::Display for InstantiateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.reason)?;
        for r in &self.logs {
            write!(f, "\n  [{}] {}: {}", r.status, r.category, r.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for InstantiateError {}

/// One FMU instance: owns the component, its callbacks and its [`LogSink`].
pub struct Instance<'a> {
    lib: &'a FmuLibrary,
    component: fmi2Component,
    freed: bool,
    // Kept alive (boxed: stable address) until after fmi2FreeInstance: the FMU may keep pointers.
    _callbacks: Box<fmi2CallbackFunctions>,
    sink: Box<LogSink>,
}

// SAFETY: an FMI instance may be used from any thread as long as one thread at a time calls it;
// `Instance` is !Sync and every call takes `&self`/`&mut self` on the owning thread.
unsafe impl Send for Instance<'_> {}

/// Converts `&str` to `CString` with an error naming the argument.
fn c_string(what: &str, s: &str) -> Result<CString, String> {
    CString::new(s).map_err(|_| format!("{what} {s:?} contains a NUL byte"))
}

/// Rust `bool` to `fmi2Boolean`.
fn fb(b: bool) -> fmi2Boolean {
    if b { FMI2_TRUE } else { FMI2_FALSE }
}

impl<'a> Instance<'a> {
    /// `fmi2Instantiate` as Co-Simulation.
    pub fn instantiate(
        lib: &'a FmuLibrary,
        name: &str,
        guid: &str,
        resource_uri: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance<'a>, InstantiateError> {
        Self::instantiate_type(
            lib,
            name,
            FMI2_COSIMULATION,
            guid,
            resource_uri,
            visible,
            logging_on,
        )
    }

    /// `fmi2Instantiate` as Model Exchange (the binary need not export the Model Exchange
    /// functions for this call: an FMU without Model Exchange refuses it by returning NULL).
    pub fn instantiate_model_exchange(
        lib: &'a FmuLibrary,
        name: &str,
        guid: &str,
        resource_uri: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance<'a>, InstantiateError> {
        Self::instantiate_type(
            lib,
            name,
            FMI2_MODEL_EXCHANGE,
            guid,
            resource_uri,
            visible,
            logging_on,
        )
    }

    /// `fmi2Instantiate` with an explicit `fmi2Type`.
    pub fn instantiate_type(
        lib: &'a FmuLibrary,
        name: &str,
        fmu_type: fmi2Type,
        guid: &str,
        resource_uri: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance<'a>, InstantiateError> {
        let err = |reason: String| InstantiateError {
            reason,
            logs: Vec::new(),
        };
        let cname = c_string("instance name", name).map_err(err)?;
        let cguid = c_string("GUID", guid).map_err(err)?;
        let curi = c_string("resource URI", resource_uri).map_err(err)?;
        let sink = Box::new(LogSink::new());
        let callbacks = Box::new(sink.callbacks());
        // SAFETY: all strings are valid for the call; callbacks points to a live struct.
        let component = unsafe {
            (lib.functions().fmi2Instantiate)(
                cname.as_ptr(),
                fmu_type,
                cguid.as_ptr(),
                curi.as_ptr(),
                &*callbacks,
                fb(visible),
                fb(logging_on),
            )
        };
        if component.is_null() {
            return Err(InstantiateError {
                reason: format!(
                    "fmi2Instantiate({name:?}, guid {guid:?}, {resource_uri:?}) returned NULL"
                ),
                logs: sink.take(),
            });
        }
        Ok(Instance {
            lib,
            component,
            freed: false,
            _callbacks: callbacks,
            sink,
        })
    }

    /// The raw component pointer (for tests that call [`FmuLibrary::functions`] directly).
    pub fn raw(&self) -> *mut c_void {
        self.component
    }

    /// The library this instance came from.
    pub fn library(&self) -> &'a FmuLibrary {
        self.lib
    }

    /// The log sink (e.g. to enable echo to stderr).
    pub fn log_sink(&self) -> &LogSink {
        &self.sink
    }

    /// A snapshot of the log records received so far.
    pub fn logs(&self) -> Vec<LogRecord> {
        self.sink.records()
    }

    /// Removes and returns the log records received so far.
    pub fn take_logs(&self) -> Vec<LogRecord> {
        self.sink.take()
    }

    fn f(&self) -> &Fmi2Functions {
        self.lib.functions()
    }

    /// `fmi2SetDebugLogging(on, categories)`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let owned: Result<Vec<CString>, String> =
            categories.iter().map(|c| c_string("category", c)).collect();
        let Ok(owned) = owned else {
            return Status::Error;
        };
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: ptrs holds owned.len() valid strings alive for the call.
        Status::from_raw(unsafe {
            (self.f().fmi2SetDebugLogging)(self.component, fb(on), ptrs.len(), ptrs.as_ptr())
        })
    }

    /// `fmi2SetupExperiment`; `None` means "not defined".
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        // SAFETY: plain values.
        Status::from_raw(unsafe {
            (self.f().fmi2SetupExperiment)(
                self.component,
                fb(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                fb(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2EnterInitializationMode)(self.component) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2ExitInitializationMode)(self.component) })
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint)`; t and h in s.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Status {
        // SAFETY: plain values.
        Status::from_raw(unsafe { (self.f().fmi2DoStep)(self.component, t, h, fb(no_set_prior)) })
    }

    /// `fmi2CancelStep`.
    pub fn cancel_step(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2CancelStep)(self.component) })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2Terminate)(self.component) })
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2Reset)(self.component) })
    }

    /// `fmi2FreeInstance` now, returning the log records emitted up to and during the call
    /// (consumes the instance, so it cannot be used after being freed).
    pub fn free_instance(mut self) -> Vec<LogRecord> {
        self.free_component();
        self.sink.take()
    }

    /// Frees the component once.
    fn free_component(&mut self) {
        if !self.freed {
            self.freed = true;
            // SAFETY: valid component, freed exactly once.
            unsafe { (self.f().fmi2FreeInstance)(self.component) };
        }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        self.free_component();
        // `_callbacks` and `sink` drop after this, once the FMU no longer references them.
    }
}
