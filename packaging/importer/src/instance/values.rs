//! Getting and setting variable values, input and output derivatives and directional
//! derivatives of an [`Instance`].

use std::ffi::CString;

use fmi2::{fmi2Boolean, fmi2String};

use super::{Instance, c_string, fb};
use crate::logger::cstr_to_string;
use crate::status::Status;

impl Instance<'_> {
    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, Status> {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetReal)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetReal` into `out` (no allocation, for a master's every step);
    /// `Status::Error` when the lengths differ.
    pub fn get_real_into(&self, vrs: &[u32], out: &mut [f64]) -> Status {
        if vrs.len() != out.len() {
            return Status::Error;
        }
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2GetReal)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })
    }

    /// `fmi2GetInteger` (also Enumerations).
    pub fn get_integer(&self, vrs: &[u32]) -> Result<Vec<i32>, Status> {
        let mut v = vec![0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetInteger)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetBoolean`; any non-zero `fmi2Boolean` is `true`.
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, Status> {
        let mut v: Vec<fmi2Boolean> = vec![0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetBoolean)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s)
            .check()
            .map(|_| v.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2GetString` (copied before returning).
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, Status> {
        let mut v: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetString)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s).check()?;
        // SAFETY: the FMU returned NULL or valid strings, valid until its next call.
        Ok(v.into_iter()
            .map(|p| unsafe { cstr_to_string(p) })
            .collect())
    }

    /// `fmi2SetReal`; `Status::Error` without calling the FMU when the lengths differ.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetReal)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetInteger` (also Enumerations); `Status::Error` when the lengths differ.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetInteger)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetBoolean`; `Status::Error` when the lengths differ.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        let raw: Vec<fmi2Boolean> = values.iter().map(|&b| fb(b)).collect();
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetBoolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        })
    }

    /// `fmi2SetString`; `Status::Error` when the lengths differ or a value contains NUL.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        let owned: Result<Vec<CString>, String> =
            values.iter().map(|v| c_string("string value", v)).collect();
        let Ok(owned) = owned else {
            return Status::Error;
        };
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays have vrs.len() elements, strings alive for the call.
        Status::from_raw(unsafe {
            (self.f().fmi2SetString)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        })
    }

    /// `fmi2SetRealInputDerivatives`; `Status::Error` when the lengths differ.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        if vrs.len() != values.len() || vrs.len() != orders.len() {
            return Status::Error;
        }
        // SAFETY: all arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetRealInputDerivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        })
    }

    /// `fmi2GetRealOutputDerivatives`; `Err(Status::Error)` when the lengths differ.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
    ) -> Result<Vec<f64>, Status> {
        if vrs.len() != orders.len() {
            return Err(Status::Error);
        }
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: all arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetRealOutputDerivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                v.as_mut_ptr(),
            )
        };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetDirectionalDerivative`; `Err(Status::Error)` when the known lengths differ.
    pub fn get_directional_derivative(
        &self,
        unknown: &[u32],
        known: &[u32],
        dv_known: &[f64],
    ) -> Result<Vec<f64>, Status> {
        if known.len() != dv_known.len() {
            return Err(Status::Error);
        }
        let mut v = vec![0.0; unknown.len()];
        // SAFETY: array lengths match the counts passed.
        let s = unsafe {
            (self.f().fmi2GetDirectionalDerivative)(
                self.component,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                dv_known.as_ptr(),
                v.as_mut_ptr(),
            )
        };
        Status::from_raw(s).check().map(|_| v)
    }
}
