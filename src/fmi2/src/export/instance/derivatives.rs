//! Derivatives of an [`Instance`]: input derivatives in, output derivatives and directional
//! derivatives out.

use super::{Instance, Outcome};
use crate::export::model::{Interface, Model};
use crate::types::Status;
use model_description::table::{BaseKind, Causality, Variability};

impl<M: Model> Instance<M> {
    /// fmi2SetRealInputDerivatives: applied in order; the first invalid entry stops the call
    /// with fmi2Error (it and the entries after it are not applied).
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Outcome {
        const F: &str = "fmi2SetRealInputDerivatives";
        for ((vr, order), value) in vrs.iter().zip(orders).zip(values) {
            let (index, var) = match self.variable(F, BaseKind::Real, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if var.causality != Causality::Input || var.variability != Variability::Continuous {
                return self.fail(F, &format!("'{}' is not a continuous Real input", var.name));
            }
            if *order < 1 {
                return self.fail(
                    F,
                    &format!(
                        "order {order} for '{}' (allowed: >= 1; order 0 is the value, set with fmi2SetReal)",
                        var.name
                    ),
                );
            }
            if !value.is_finite() {
                return self.fail(
                    F,
                    &format!(
                        "derivative of order {order} of '{}' = {value} is not a finite number",
                        var.name
                    ),
                );
            }
            if let Err(e) = self.model.set_real_input_derivative(index, *order, *value) {
                return self.fail(F, &e);
            }
        }
        Status::Ok
    }

    /// fmi2GetRealOutputDerivatives: every value finite, else fmi2Error naming it.
    pub fn get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Outcome {
        const F: &str = "fmi2GetRealOutputDerivatives";
        for ((vr, order), out) in vrs.iter().zip(orders).zip(values.iter_mut()) {
            let (index, var) = match self.variable(F, BaseKind::Real, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if var.causality != Causality::Output {
                return self.fail(F, &format!("'{}' is not an output", var.name));
            }
            if *order < 1 {
                return self.fail(
                    F,
                    &format!(
                        "order {order} for '{}' (allowed: >= 1; order 0 is the value, read with fmi2GetReal)",
                        var.name
                    ),
                );
            }
            match self.model.get_real_output_derivative(index, *order) {
                Ok(x) if x.is_finite() => *out = x,
                Ok(x) => {
                    return self.fail(
                        F,
                        &format!(
                            "derivative of order {order} of '{}' = {x} is not finite (internal error)",
                            var.name
                        ),
                    );
                }
                Err(e) => return self.fail(F, &e),
            }
        }
        Status::Ok
    }

    /// fmi2GetDirectionalDerivative: the unknowns are Real outputs (or, in Model Exchange,
    /// derivatives of states), the knowns Real inputs (or, in Model Exchange, states), the
    /// seed finite; the result is handed out only if every value is finite.
    pub fn directional_derivative(
        &mut self,
        unknown_vrs: &[u32],
        known_vrs: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Outcome {
        const F: &str = "fmi2GetDirectionalDerivative";
        let me = self.interface == Interface::ModelExchange;
        let mut unknowns = Vec::with_capacity(unknown_vrs.len());
        for vr in unknown_vrs {
            let (index, var) = match self.variable(F, BaseKind::Real, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let derivative = var.derivative_of.is_some();
            if !(var.causality == Causality::Output || (me && derivative)) {
                let allowed = if me {
                    "an output or a state derivative"
                } else {
                    "an output (in Co-Simulation)"
                };
                return self.fail(F, &format!("unknown '{}' is not {allowed}", var.name));
            }
            unknowns.push(index);
        }
        let mut knowns = Vec::with_capacity(known_vrs.len());
        for vr in known_vrs {
            let (index, var) = match self.variable(F, BaseKind::Real, *vr) {
                Ok(v) => v,
                Err(s) => return s,
            };
            let state = M::INFO
                .variables
                .iter()
                .any(|v| v.derivative_of == Some(var.name));
            if !(var.causality == Causality::Input || (me && state)) {
                let allowed = if me {
                    "an input or a continuous state"
                } else {
                    "an input (in Co-Simulation)"
                };
                return self.fail(F, &format!("known '{}' is not {allowed}", var.name));
            }
            knowns.push(index);
        }
        if let Some(i) = seed.iter().position(|v| !v.is_finite()) {
            return self.fail(
                F,
                &format!("dvKnown[{i}] = {} is not a finite number", seed[i]),
            );
        }
        if let Err(e) = self
            .model
            .directional_derivative(&unknowns, &knowns, seed, out)
        {
            return self.fail(F, &e);
        }
        if let Some(i) = out.iter().position(|v| !v.is_finite()) {
            return self.fail(
                F,
                &format!("dvUnknown[{i}] = {} is not finite (internal error)", out[i]),
            );
        }
        Status::Ok
    }
}
