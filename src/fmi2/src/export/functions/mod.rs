//! The functions of FMI 2.0 (common, Co-Simulation and Model Exchange), written once for every [`Model`]. Each
//! opens with the same prologue: a NULL, misaligned or dead component gives fmi2Error, a panic
//! is caught so that none crosses the C boundary (the instance is then in the error state), the
//! pointers are checked, and the call is checked against the function's mask of allowed states
//! (and traced); the [`Instance`] method then assumes a legal call. [`crate::export_fmi2`]
//! exports them, for one model type, as the `extern "C"` symbols of a shared library.
//!
//! Safety of every function: the arguments are those of the FMI 2.0 C API, with the pointers
//! and array lengths it promises (NULL pointers are checked).
//!
//! The prologue and the pointer helpers are here; the functions are in `common` (version,
//! instances, set-up, variables), `states` (FMU states and their serialisation),
//! `cosim` (Co-Simulation: derivatives of inputs and outputs, steps, status) and `me`
//! (Model Exchange: events, time, continuous states, derivatives, event indicators).

#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

mod common;
mod cosim;
mod me;
mod states;

pub use common::*;
pub use cosim::*;
pub use me::*;
pub use states::*;

use super::instance::{INSTANCE_MAGIC, Instance, STATE_MAGIC, Snapshot};
use super::logger::{Logger, c_string_lossy};
use super::model::Model;
use super::state_machine::{self as sm, ModelState};
use super::uri;
use crate::types::*;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

static TYPES_PLATFORM: &CStr = c"default";
static VERSION: &CStr = c"2.0";

/// The instance behind a component pointer, if it is one of ours and alive.
unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() || !(c as usize).is_multiple_of(std::mem::align_of::<Instance<M>>()) {
        return None;
    }
    // SAFETY: non-null and aligned; the magic check catches freed or foreign instances where the
    // memory is still readable (all that can be detected without a global registry).
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

/// The prologue: runs `body` on the instance with panics caught; a NULL or dead component gives
/// fmi2Error.
fn with_instance<M: Model>(
    c: fmi2Component,
    function: &str,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> i32 {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance(c) }) else {
        return Status::Error as i32;
    };
    let ptr: *mut Instance<M> = inst;
    match catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut *ptr }))) {
        Ok(s) => s as i32,
        Err(_) => {
            // SAFETY: the instance outlives the call; the panic left it in an unknown state.
            let inst = unsafe { &mut *ptr };
            inst.fmi.state = ModelState::Error;
            inst.logger
                .error(&format!("{function}: internal error (a panic was caught); the instance is now in the error state"));
            Status::Error as i32
        }
    }
}

/// A slice from a C array, or an error message for a NULL array with n > 0.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        Ok(&[])
    } else if p.is_null() {
        Err(format!("argument '{what}' is NULL with n = {n}"))
    } else {
        // SAFETY: the caller promises n valid elements.
        Ok(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        Ok(&mut [])
    } else if p.is_null() {
        Err(format!("argument '{what}' is NULL with n = {n}"))
    } else {
        // SAFETY: the caller promises n valid elements.
        Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

unsafe fn c_str<'a>(p: fmi2String) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: a NUL-terminated string from the master.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}
