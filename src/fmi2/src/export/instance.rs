//! One FMU instance of a [`Model`]: the FMI 2.0 semantics (Co-Simulation and Model Exchange) in
//! safe Rust. The
//! functions of [`super::functions`] check the pointers, catch panics and check the state
//! (one prologue per function), then call these methods, which may assume a legal call.
//!
//! This file holds the instance, its checks and its life cycle (experiment, initialisation,
//! steps, termination, reset); the submodules `values` (variables and their setting rules),
//! `derivatives` (input, output and directional derivatives) and `snapshot` (FMU states) the
//! rest, re-exported here.

use super::envelope::FmiState;
use super::logger::{LOG_CALLS, LOG_DISCARD, LOG_EVENTS, LOG_WARNING, Logger};
use super::model::{Experiment, Interface, Model};
use super::state_machine::{self as sm, ModelState};
use crate::types::Status;
use model_description::table::{BaseKind, Variable};
use std::collections::HashSet;
use std::path::PathBuf;

mod derivatives;
mod snapshot;
mod values;

pub use snapshot::Snapshot;
pub use values::{number, settable, within_declared_bounds};

/// Marks a live instance (checked on every call to catch stale or foreign pointers).
pub const INSTANCE_MAGIC: u64 = 0x464d_4932_5f49_4e53; // "FMI2_INS"
/// Marks a live FMU state snapshot.
pub const STATE_MAGIC: u64 = 0x464d_4932_5f53_5441; // "FMI2_STA"

/// Relative tolerance on the communication point (masters accumulate t += h).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// An FMU instance.
#[derive(Debug)]
pub struct Instance<M: Model> {
    /// `INSTANCE_MAGIC` while alive.
    pub magic: u64,
    /// The logger.
    pub logger: Logger,
    /// Resource folder from fmi2Instantiate, if given.
    pub resources: Option<PathBuf>,
    /// The layer's state: FMI state, experiment, fmi2Terminated.
    pub fmi: FmiState,
    /// The model.
    pub model: M,
    /// The interface of fmi2Instantiate.
    pub interface: Interface,
    /// FMU states handed out and not yet freed.
    pub states: HashSet<usize>,
}

/// Result of an operation: the status to return (errors already logged).
pub type Outcome = Status;

impl<M: Model> Instance<M> {
    /// A new instance of `interface` (fmi2Instantiate has checked its arguments).
    pub fn new(logger: Logger, resources: Option<PathBuf>, interface: Interface) -> Instance<M> {
        Instance {
            magic: INSTANCE_MAGIC,
            logger,
            resources,
            fmi: FmiState::new(),
            model: M::new(),
            interface,
            states: HashSet::new(),
        }
    }

    /// Checks that `function`, a function of `interface` only, is called on an instance of it.
    pub fn interface_is(&self, function: &str, interface: Interface) -> Result<(), Outcome> {
        if self.interface == interface {
            return Ok(());
        }
        Err(self.fail(
            function,
            &format!(
                "a {} function, called on a {} instance",
                interface.name(),
                self.interface.name()
            ),
        ))
    }

    /// Logs an error attributed to `function` and returns fmi2Error.
    pub fn fail(&self, function: &str, message: &str) -> Outcome {
        self.logger.error(&format!("{function}: {message}"));
        Status::Error
    }

    /// Checks that `function` may be called in the current state (and traces the call).
    pub fn allowed(&self, function: &str, mask: u32) -> Result<(), Outcome> {
        if !self.fmi.state.is_in(mask) {
            return Err(self.fail(function, "Illegal call sequence."));
        }
        if self.logger.is_enabled(LOG_CALLS) {
            self.logger.log(
                Status::Ok,
                LOG_CALLS,
                &format!("{function} (state {})", self.fmi.state.name()),
            );
        }
        Ok(())
    }

    fn event(&self, message: &str) {
        self.logger.log(Status::Ok, LOG_EVENTS, message);
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome {
        const F: &str = "fmi2SetupExperiment";
        if !start.is_finite() {
            return self.fail(F, &format!("startTime = {start} must be finite"));
        }
        // The models integrate on grids of their own: an invalid tolerance is ignored with a
        // warning rather than refused.
        let bad_tolerance = tolerance.filter(|tol| !(tol.is_finite() && *tol > 0.0));
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return self.fail(
                F,
                &format!("stopTime = {stop} must be finite and >= startTime = {start}"),
            );
        }
        self.fmi.experiment = Experiment { start, stop };
        self.model.setup_experiment(self.fmi.experiment);
        if let Some(tol) = bad_tolerance {
            self.logger.log(
                Status::Warning,
                LOG_WARNING,
                &format!(
                    "{F}: tolerance = {tol} is not a finite number > 0; ignored (the FMU integrates on a fixed grid, see h_max)"
                ),
            );
            return Status::Warning;
        }
        Status::Ok
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.fmi.state = ModelState::InitializationMode;
        Status::Ok
    }

    /// fmi2ExitInitializationMode: the model starts its run (Co-Simulation: ready for a step;
    /// Model Exchange: in event mode). On error the instance stays in initialisation mode, so
    /// a corrected parameter can be set and the call repeated.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        match self
            .model
            .initialize(self.fmi.experiment.start, self.interface)
        {
            Ok(event) => {
                self.event(&event);
                self.fmi.state = match self.interface {
                    Interface::CoSimulation => ModelState::StepComplete,
                    Interface::ModelExchange => ModelState::EventMode,
                };
                Status::Ok
            }
            Err(e) => self.fail("fmi2ExitInitializationMode", &e),
        }
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        const F: &str = "fmi2DoStep";
        let Some(now) = self.model.time() else {
            return self.fail(F, "no simulation (internal error)");
        };
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                F,
                &format!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if !t.is_finite() || (t - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return self.fail(
                F,
                &format!("currentCommunicationPoint = {t} does not match the FMU's time {now}"),
            );
        }
        if let Some(stop) = self.fmi.experiment.stop
            && t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0)
        {
            return self.fail(
                F,
                &format!(
                    "step to {} s goes past the stopTime {stop} s of fmi2SetupExperiment",
                    t + h
                ),
            );
        }
        match self.model.do_step(t, h) {
            Ok(()) => Status::Ok,
            Err(e) => {
                // The model is still at the communication point, every value finite: a master
                // that saved an FMU state can restore it and retry another step.
                self.fmi.terminated = true;
                self.fmi.state = ModelState::StepFailed;
                self.logger.log(
                    Status::Discard,
                    LOG_DISCARD,
                    &format!(
                        "{F}: step from t = {now} s by {h} s discarded: {e}; the instance keeps its state at t = {now} s (fmi2LastSuccessfulTime) and cannot continue; restore a saved FMU state to retry"
                    ),
                );
                Status::Discard
            }
        }
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> Outcome {
        self.fmi.state = ModelState::Terminated;
        Status::Ok
    }

    /// fmi2Reset: back to the state after fmi2Instantiate, every variable at its start value.
    pub fn reset(&mut self) -> Outcome {
        self.fmi = FmiState::new();
        self.model = M::new();
        self.event("fmi2Reset: every variable back to its start value");
        Status::Ok
    }

    fn initialized(&self) -> bool {
        !matches!(
            self.fmi.state,
            ModelState::Instantiated | ModelState::InitializationMode
        )
    }

    /// The variable with value reference `vr` of `kind`, as (table index, variable); an unknown
    /// one is an error naming the variable that has it in another type, if one does.
    #[inline]
    fn variable(
        &self,
        function: &str,
        kind: BaseKind,
        vr: u32,
    ) -> Result<(usize, &'static Variable), Outcome> {
        match M::INFO.find(kind, vr) {
            Some(found) => Ok(found),
            None => Err(self.unknown_vr(function, kind, vr)),
        }
    }

    /// The refusal of an unknown value reference, naming the variable of another base type
    /// that has it, if any.
    #[cold]
    #[inline(never)]
    fn unknown_vr(&self, function: &str, kind: BaseKind, vr: u32) -> Outcome {
        let other = [BaseKind::Real, BaseKind::Integer, BaseKind::Boolean]
            .into_iter()
            .filter(|k| *k != kind)
            .find_map(|k| M::INFO.find(k, vr).map(|(_, v)| (k, v)));
        let hint = match other {
            Some((k, v)) => format!(
                " ({k:?} value reference {vr} is '{}', wrong type for this function)",
                v.name
            ),
            None => String::new(),
        };
        self.fail(
            function,
            &format!("unknown {kind:?} value reference {vr}{hint}"),
        )
    }

    /// fmi2LastSuccessfulTime: the run's time (the start time before it starts).
    pub fn last_successful_time(&self) -> f64 {
        self.model.time().unwrap_or(self.fmi.experiment.start)
    }
}

/// The masks of the functions, for the prologue.
pub mod masks {
    pub use super::sm::*;
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::table::Variable;

    #[test]
    fn bounds_messages_name_the_variable_and_the_range() {
        let v = Variable::par_real("r", "m", 0.41, "d").min(0.01).max(5.0);
        assert!(within_declared_bounds(&v, 0.01).is_ok());
        assert!(within_declared_bounds(&v, 5.0).is_ok());
        let e = within_declared_bounds(&v, 6.0).unwrap_err();
        assert_eq!(e, "r = 6 is outside its declared range [0.01, 5]");
        let e = within_declared_bounds(&v, 1e300).unwrap_err();
        assert!(e.starts_with("r = 1e300 is outside"), "{e}");
        let open = Variable::par_real("x", "m", 1.0, "d").min(0.0);
        assert!(
            within_declared_bounds(&open, -1.0)
                .unwrap_err()
                .ends_with("[0, inf]")
        );
    }
}
