//! The status queries of an [`Instance`] (`fmi2Get*Status`).

use fmi2::{fmi2Boolean, fmi2Status, fmi2String};

use super::Instance;
use crate::logger::cstr_to_string;
use crate::status::{Status, StatusKind};

impl Instance<'_> {
    /// `fmi2GetStatus`.
    pub fn get_status(&self, kind: StatusKind) -> Result<Status, Status> {
        let mut v: fmi2Status = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| Status::from_raw(v))
    }

    /// `fmi2GetRealStatus` (e.g. `LastSuccessfulTime`, s).
    pub fn get_real_status(&self, kind: StatusKind) -> Result<f64, Status> {
        let mut v = 0.0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetRealStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetIntegerStatus`.
    pub fn get_integer_status(&self, kind: StatusKind) -> Result<i32, Status> {
        let mut v = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetIntegerStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetBooleanStatus` (e.g. `Terminated`).
    pub fn get_boolean_status(&self, kind: StatusKind) -> Result<bool, Status> {
        let mut v: fmi2Boolean = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetBooleanStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| v != 0)
    }

    /// `fmi2GetStringStatus` (copied).
    pub fn get_string_status(&self, kind: StatusKind) -> Result<String, Status> {
        let mut v: fmi2String = std::ptr::null();
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetStringStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check()?;
        // SAFETY: NULL or a valid string.
        Ok(unsafe { cstr_to_string(v) })
    }
}
