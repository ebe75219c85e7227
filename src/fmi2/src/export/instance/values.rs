//! Variable values of an [`Instance`]: the FMI 2.0 rules of which variable may be set when and
//! within which bounds, and `fmi2Get`/`fmi2Set` of Real, Integer, Boolean and String values.

use super::{Instance, Outcome};
use crate::export::model::Model;
use crate::export::state_machine::ModelState;
use crate::types::Status;
use model_description::table::{BaseKind, Causality, Variability, Variable};

/// Checks `value` against the `min`/`max` the model description declares for `var`.
pub fn within_declared_bounds(var: &Variable, value: f64) -> Result<(), String> {
    let below = var.min.is_some_and(|m| value < m);
    let above = var.max.is_some_and(|m| value > m);
    if below || above {
        let bound =
            |b: Option<f64>, none: &str| b.map_or_else(|| none.to_string(), |m| format!("{m}"));
        return Err(format!(
            "{} = {} is outside its declared range [{}, {}]",
            var.name,
            number(value),
            bound(var.min, "-inf"),
            bound(var.max, "inf")
        ));
    }
    Ok(())
}

/// A number for a message: plain for ordinary magnitudes, scientific for very large or very
/// small ones (so 1e300 does not print as 301 digits).
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Whether `var` may be set in `state` (FMI 2.0): before initialisation, parameters and
/// inputs; in initialisation mode, the same; during the simulation, inputs and tunable
/// parameters only, and in Model Exchange's continuous-time mode inputs only (a tunable
/// parameter changes at an event).
pub fn settable(var: &Variable, state: ModelState) -> Result<(), String> {
    let initialized = !matches!(
        state,
        ModelState::Instantiated | ModelState::InitializationMode
    );
    match var.causality {
        Causality::Input
            if state == ModelState::ContinuousTimeMode
                && var.variability != Variability::Continuous =>
        {
            Err(format!(
                "discrete input '{}' can be changed in event mode, not in continuous-time mode",
                var.name
            ))
        }
        Causality::Input => Ok(()),
        Causality::Parameter if !initialized => Ok(()),
        Causality::Parameter
            if var.variability == Variability::Tunable
                && state == ModelState::ContinuousTimeMode =>
        {
            Err(format!(
                "tunable parameter '{}' can be changed in event mode, not in continuous-time mode",
                var.name
            ))
        }
        Causality::Parameter if var.variability == Variability::Tunable => Ok(()),
        Causality::Parameter => Err(format!(
            "parameter '{}' is fixed: it can only be set before fmi2ExitInitializationMode",
            var.name
        )),
        Causality::Output => Err(format!("'{}' is an output and cannot be set", var.name)),
        Causality::CalculatedParameter => Err(format!(
            "'{}' is a calculated parameter and cannot be set",
            var.name
        )),
        Causality::Independent => Err(format!("'{}' is the independent variable", var.name)),
        Causality::Local => Err(format!(
            "'{}' is a local variable (a continuous state or a state derivative) and cannot be set",
            var.name
        )),
    }
}

impl<M: Model> Instance<M> {
    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Outcome {
        const F: &str = "fmi2GetReal";
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let (index, var) = match self.variable(F, BaseKind::Real, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let value = if var.causality == Causality::Independent {
                Ok(self.last_successful_time())
            } else {
                self.model.get_real(index)
            };
            match value {
                Ok(x) if x.is_finite() => *out = x,
                // The model promises finite values; a broken promise is never handed out.
                Ok(x) => {
                    return self.fail(
                        F,
                        &format!("{} = {x} is not finite (internal error)", var.name),
                    );
                }
                Err(e) => return self.fail(F, &e),
            }
        }
        Status::Ok
    }

    /// fmi2GetInteger (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Outcome {
        const F: &str = "fmi2GetInteger";
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let (index, _) = match self.variable(F, BaseKind::Integer, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            match self.model.get_integer(index) {
                Ok(x) => *out = x,
                Err(e) => return self.fail(F, &e),
            }
        }
        Status::Ok
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Outcome {
        const F: &str = "fmi2GetBoolean";
        for (vr, out) in vrs.iter().zip(values.iter_mut()) {
            let (index, _) = match self.variable(F, BaseKind::Boolean, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            match self.model.get_boolean(index) {
                Ok(b) => *out = i32::from(b),
                Err(e) => return self.fail(F, &e),
            }
        }
        Status::Ok
    }

    /// fmi2GetString / fmi2SetString: the models have no String variable, so any value
    /// reference is unknown.
    pub fn no_string(&mut self, function: &str, vrs: &[u32]) -> Outcome {
        match vrs.first() {
            Some(vr) => self.fail(
                function,
                &format!("unknown String value reference {vr} (the model has no String variable)"),
            ),
            None => Status::Ok,
        }
    }

    /// Checks that `var` may be set now.
    fn check_settable(&self, function: &str, var: &Variable) -> Result<(), Outcome> {
        settable(var, self.fmi.state).map_err(|m| self.fail(function, &m))
    }

    /// Logs a tunable parameter set during the run.
    fn tuned(&self, var: &Variable, value: &dyn std::fmt::Display) {
        if var.causality == Causality::Parameter && self.initialized() {
            let t = self.last_successful_time();
            self.event(&format!("{} = {value} tuned at t = {t} s", var.name));
        }
    }

    /// fmi2SetReal. Values are applied in order; on the first invalid one the call stops with
    /// fmi2Error and that value is not applied.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        const F: &str = "fmi2SetReal";
        for (vr, value) in vrs.iter().zip(values.iter()) {
            let (index, var) = match self.variable(F, BaseKind::Real, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.check_settable(F, var) {
                return s;
            }
            if !value.is_finite() {
                return self.fail(F, &format!("{} = {value} is not a finite number", var.name));
            }
            if let Err(m) = within_declared_bounds(var, *value) {
                return self.fail(F, &m);
            }
            if let Err(e) = self.model.set_real(index, *value) {
                return self.fail(F, &e);
            }
            self.tuned(var, value);
        }
        Status::Ok
    }

    /// fmi2SetInteger (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        const F: &str = "fmi2SetInteger";
        for (vr, value) in vrs.iter().zip(values.iter()) {
            let (index, var) = match self.variable(F, BaseKind::Integer, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.check_settable(F, var) {
                return s;
            }
            if let Err(m) = within_declared_bounds(var, f64::from(*value)) {
                return self.fail(F, &m);
            }
            if let Err(e) = self.model.set_integer(index, *value) {
                return self.fail(F, &e);
            }
            self.tuned(var, value);
        }
        Status::Ok
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Outcome {
        const F: &str = "fmi2SetBoolean";
        for (vr, value) in vrs.iter().zip(values.iter()) {
            let (index, var) = match self.variable(F, BaseKind::Boolean, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(s) = self.check_settable(F, var) {
                return s;
            }
            if let Err(e) = self.model.set_boolean(index, *value != 0) {
                return self.fail(F, &e);
            }
        }
        Status::Ok
    }
}
