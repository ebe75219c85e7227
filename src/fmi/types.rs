//! The C types of the FMI 2.0 API (fmi2TypesPlatform.h, fmi2FunctionTypes.h).

#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_void};

/// fmi2Component: the instance handle.
pub type fmi2Component = *mut c_void;
/// fmi2ComponentEnvironment: the master's opaque pointer, passed back to the logger.
pub type fmi2ComponentEnvironment = *mut c_void;
/// fmi2FMUstate: an opaque saved state.
pub type fmi2FMUstate = *mut c_void;
/// fmi2ValueReference.
pub type fmi2ValueReference = u32;
/// fmi2Real.
pub type fmi2Real = f64;
/// fmi2Integer.
pub type fmi2Integer = i32;
/// fmi2Boolean: an int, never a Rust bool.
pub type fmi2Boolean = i32;
/// fmi2Char.
pub type fmi2Char = c_char;
/// fmi2String.
pub type fmi2String = *const c_char;
/// fmi2Byte.
pub type fmi2Byte = c_char;
/// fmi2True.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// fmi2False.
pub const FMI2_FALSE: fmi2Boolean = 0;

/// fmi2Status.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK
    Ok = 0,
    /// fmi2Warning
    Warning = 1,
    /// fmi2Discard
    Discard = 2,
    /// fmi2Error
    Error = 3,
    /// fmi2Fatal
    Fatal = 4,
    /// fmi2Pending
    Pending = 5,
}

/// fmi2Type: fmi2ModelExchange = 0, fmi2CoSimulation = 1.
pub type fmi2Type = i32;
/// fmi2CoSimulation.
pub const FMI2_COSIMULATION: fmi2Type = 1;

/// fmi2StatusKind.
pub type fmi2StatusKind = i32;
/// fmi2DoStepStatus.
pub const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
/// fmi2PendingStatus.
pub const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
/// fmi2LastSuccessfulTime.
pub const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
/// fmi2Terminated.
pub const FMI2_TERMINATED: fmi2StatusKind = 3;

/// The logger callback (printf-style, variadic).
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, i32, fmi2String, fmi2String, ...),
>;
/// calloc-like allocator callback.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// free-like callback.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// Asynchronous step-finished callback.
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, i32)>;

/// fmi2CallbackFunctions, copied by fmi2Instantiate.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    /// Logger.
    pub logger: fmi2CallbackLogger,
    /// Allocator (not used: canNotUseMemoryManagementFunctions).
    pub allocate_memory: fmi2CallbackAllocateMemory,
    /// Deallocator (not used).
    pub free_memory: fmi2CallbackFreeMemory,
    /// Step-finished callback (not used: no asynchronous steps).
    pub step_finished: fmi2StepFinished,
    /// The master's environment pointer, passed back unchanged to the logger.
    pub component_environment: fmi2ComponentEnvironment,
}
