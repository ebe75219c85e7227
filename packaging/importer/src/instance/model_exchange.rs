//! The Model Exchange functions of an [`Instance`] and what they return ([`EventInfo`],
//! [`StepCompletion`]).
//!
//! Each wrapper returns `Status::Error` (or `Err(Status::Error)`) without any call when the
//! binary does not export the function (see `FmuLibrary::has_model_exchange`). The `_raw`
//! variants pass the pointers and counts unchanged, for tests of NULL arrays and wrong sizes.

use fmi2::{FMI2_FALSE, fmi2Boolean, fmi2EventInfo};

use super::{Instance, fb};
use crate::status::Status;

/// `fmi2EventInfo` as Rust values (what `fmi2NewDiscreteStates` returned).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventInfo {
    /// `newDiscreteStatesNeeded`: call `fmi2NewDiscreteStates` again.
    pub new_discrete_states_needed: bool,
    /// `terminateSimulation`.
    pub terminate_simulation: bool,
    /// `nominalsOfContinuousStatesChanged`.
    pub nominals_of_continuous_states_changed: bool,
    /// `valuesOfContinuousStatesChanged`.
    pub values_of_continuous_states_changed: bool,
    /// `nextEventTime`, s, when `nextEventTimeDefined`.
    pub next_event_time: Option<f64>,
}

impl From<fmi2EventInfo> for EventInfo {
    fn from(e: fmi2EventInfo) -> EventInfo {
        EventInfo {
            new_discrete_states_needed: e.new_discrete_states_needed != 0,
            terminate_simulation: e.terminate_simulation != 0,
            nominals_of_continuous_states_changed: e.nominals_of_continuous_states_changed != 0,
            values_of_continuous_states_changed: e.values_of_continuous_states_changed != 0,
            next_event_time: (e.next_event_time_defined != 0).then_some(e.next_event_time),
        }
    }
}

/// What `fmi2CompletedIntegratorStep` returned besides its status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepCompletion {
    /// `enterEventMode`: the FMU asks for an event at the current time.
    pub enter_event_mode: bool,
    /// `terminateSimulation`.
    pub terminate_simulation: bool,
}

impl Instance<'_> {
    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Status {
        let Some(f) = self.f().fmi2EnterEventMode else {
            return Status::Error;
        };
        // SAFETY: valid component.
        Status::from_raw(unsafe { f(self.component) })
    }

    /// `fmi2NewDiscreteStates`: the event info on `fmi2OK`/`fmi2Warning`.
    pub fn new_discrete_states(&mut self) -> Result<EventInfo, Status> {
        let mut info = fmi2EventInfo::default();
        // SAFETY: `info` is a valid out pointer.
        let s = unsafe { self.new_discrete_states_raw(&mut info) };
        s.check().map(|_| EventInfo::from(info))
    }

    /// `fmi2NewDiscreteStates(c, info)` with `info` passed unchanged.
    ///
    /// # Safety
    /// `info` is NULL or points to a writable `fmi2EventInfo`.
    pub unsafe fn new_discrete_states_raw(&mut self, info: *mut fmi2EventInfo) -> Status {
        let Some(f) = self.f().fmi2NewDiscreteStates else {
            return Status::Error;
        };
        // SAFETY: guaranteed by the caller.
        Status::from_raw(unsafe { f(self.component, info) })
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        let Some(f) = self.f().fmi2EnterContinuousTimeMode else {
            return Status::Error;
        };
        // SAFETY: valid component.
        Status::from_raw(unsafe { f(self.component) })
    }

    /// `fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint)`.
    pub fn completed_integrator_step(
        &mut self,
        no_set_prior: bool,
    ) -> Result<StepCompletion, Status> {
        let (mut enter, mut term): (fmi2Boolean, fmi2Boolean) = (FMI2_FALSE, FMI2_FALSE);
        // SAFETY: valid out pointers.
        let s =
            unsafe { self.completed_integrator_step_raw(fb(no_set_prior), &mut enter, &mut term) };
        s.check().map(|_| StepCompletion {
            enter_event_mode: enter != 0,
            terminate_simulation: term != 0,
        })
    }

    /// `fmi2CompletedIntegratorStep` with the pointers passed unchanged.
    ///
    /// # Safety
    /// `enter_event_mode` and `terminate_simulation` are NULL or writable.
    pub unsafe fn completed_integrator_step_raw(
        &mut self,
        no_set_prior: fmi2Boolean,
        enter_event_mode: *mut fmi2Boolean,
        terminate_simulation: *mut fmi2Boolean,
    ) -> Status {
        let Some(f) = self.f().fmi2CompletedIntegratorStep else {
            return Status::Error;
        };
        // SAFETY: guaranteed by the caller.
        Status::from_raw(unsafe {
            f(
                self.component,
                no_set_prior,
                enter_event_mode,
                terminate_simulation,
            )
        })
    }

    /// `fmi2SetTime(t)`, s.
    pub fn set_time(&mut self, t: f64) -> Status {
        let Some(f) = self.f().fmi2SetTime else {
            return Status::Error;
        };
        // SAFETY: plain value.
        Status::from_raw(unsafe { f(self.component, t) })
    }

    /// `fmi2SetContinuousStates(x, x.len())`.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        // SAFETY: x has x.len() elements.
        unsafe { self.set_continuous_states_raw(x.as_ptr(), x.len()) }
    }

    /// `fmi2SetContinuousStates(x, nx)` with the pointer and count passed unchanged.
    ///
    /// # Safety
    /// `x` is NULL or valid for reading `nx` values.
    pub unsafe fn set_continuous_states_raw(&mut self, x: *const f64, nx: usize) -> Status {
        let Some(f) = self.f().fmi2SetContinuousStates else {
            return Status::Error;
        };
        // SAFETY: guaranteed by the caller.
        Status::from_raw(unsafe { f(self.component, x, nx) })
    }

    /// Calls one of the `fmi2Get*(c, array, n)` functions of Model Exchange into a new vector.
    fn get_array(
        &self,
        f: Option<fmi2::function_types::fmi2GetRealArrayTYPE>,
        n: usize,
    ) -> Result<Vec<f64>, Status> {
        let Some(f) = f else {
            return Err(Status::Error);
        };
        let mut v = vec![0.0; n];
        // SAFETY: v has n elements.
        let s = unsafe { f(self.component, v.as_mut_ptr(), n) };
        Status::from_raw(s).check().map(|_| v)
    }

    /// Calls one of the `fmi2Get*(c, array, n)` functions with the pointer and count unchanged.
    ///
    /// # Safety
    /// `p` is NULL or valid for writing `n` values.
    unsafe fn get_array_raw(
        &self,
        f: Option<fmi2::function_types::fmi2GetRealArrayTYPE>,
        p: *mut f64,
        n: usize,
    ) -> Status {
        let Some(f) = f else {
            return Status::Error;
        };
        // SAFETY: guaranteed by the caller.
        Status::from_raw(unsafe { f(self.component, p, n) })
    }

    /// `fmi2GetDerivatives` of `nx` states.
    pub fn get_derivatives(&self, nx: usize) -> Result<Vec<f64>, Status> {
        self.get_array(self.f().fmi2GetDerivatives, nx)
    }

    /// `fmi2GetDerivatives(p, nx)`, arguments unchanged.
    ///
    /// # Safety
    /// `p` is NULL or valid for writing `nx` values.
    pub unsafe fn get_derivatives_raw(&self, p: *mut f64, nx: usize) -> Status {
        // SAFETY: guaranteed by the caller.
        unsafe { self.get_array_raw(self.f().fmi2GetDerivatives, p, nx) }
    }

    /// `fmi2GetEventIndicators` of `ni` indicators.
    pub fn get_event_indicators(&self, ni: usize) -> Result<Vec<f64>, Status> {
        self.get_array(self.f().fmi2GetEventIndicators, ni)
    }

    /// `fmi2GetEventIndicators(p, ni)`, arguments unchanged.
    ///
    /// # Safety
    /// `p` is NULL or valid for writing `ni` values.
    pub unsafe fn get_event_indicators_raw(&self, p: *mut f64, ni: usize) -> Status {
        // SAFETY: guaranteed by the caller.
        unsafe { self.get_array_raw(self.f().fmi2GetEventIndicators, p, ni) }
    }

    /// `fmi2GetContinuousStates` of `nx` states.
    pub fn get_continuous_states(&self, nx: usize) -> Result<Vec<f64>, Status> {
        self.get_array(self.f().fmi2GetContinuousStates, nx)
    }

    /// `fmi2GetContinuousStates(p, nx)`, arguments unchanged.
    ///
    /// # Safety
    /// `p` is NULL or valid for writing `nx` values.
    pub unsafe fn get_continuous_states_raw(&self, p: *mut f64, nx: usize) -> Status {
        // SAFETY: guaranteed by the caller.
        unsafe { self.get_array_raw(self.f().fmi2GetContinuousStates, p, nx) }
    }

    /// `fmi2GetNominalsOfContinuousStates` of `nx` states.
    pub fn get_nominals_of_continuous_states(&self, nx: usize) -> Result<Vec<f64>, Status> {
        self.get_array(self.f().fmi2GetNominalsOfContinuousStates, nx)
    }

    /// `fmi2GetNominalsOfContinuousStates(p, nx)`, arguments unchanged.
    ///
    /// # Safety
    /// `p` is NULL or valid for writing `nx` values.
    pub unsafe fn get_nominals_of_continuous_states_raw(&self, p: *mut f64, nx: usize) -> Status {
        // SAFETY: guaranteed by the caller.
        unsafe { self.get_array_raw(self.f().fmi2GetNominalsOfContinuousStates, p, nx) }
    }
}
