//! A simulation together with the outputs of its current instant, every one of them finite.
//!
//! This is the form in which the FMI layer holds a run, so that no value it hands out can be a
//! NaN or an infinity: the outputs are evaluated once after every change of the simulation
//! (start, step, new inputs, new suspension, restored state) and the change is kept only if
//! they are all finite; otherwise the simulation is left as it was and the error names the
//! first offending output. Getters then read the outputs kept here.

use crate::error::SimError;
use crate::finite::FiniteValues;
use crate::input_derivatives::InputDerivatives;
use crate::outputs::Readout;
use crate::params::Inputs;
use crate::simulation::QuarterCarRun;
use crate::vehicle::QuarterCarSpec;

/// A [`QuarterCarRun`] whose current outputs are all finite.
///
/// Under an external solver (Model Exchange) the time and states are set from outside many
/// times per solver step: the outputs are then evaluated lazily, when next read
/// ([`CheckedQuarterCarRun::refresh_continuous`]), and reading them fails (naming the first non-finite
/// one) for as long as they are not all finite.
#[derive(Clone, Debug)]
pub struct CheckedQuarterCarRun {
    sim: QuarterCarRun,
    outputs: Readout,
    /// The time or state was set since the outputs were evaluated (Model Exchange).
    stale: bool,
}

/// The first output of `o` that is not finite, as an error "at `context`".
pub fn finite_outputs(o: &Readout, context: impl FnOnce() -> String) -> Result<(), SimError> {
    o.check_finite(context)
}

/// "at t = `t` s", the context of an output check.
fn at(t: f64) -> impl FnOnce() -> String {
    move || format!("at t = {t} s")
}

impl CheckedQuarterCarRun {
    /// Wraps `sim` if its outputs are all finite.
    pub fn new(sim: QuarterCarRun) -> Result<CheckedQuarterCarRun, SimError> {
        let outputs = sim.outputs();
        finite_outputs(&outputs, at(sim.time()))?;
        Ok(CheckedQuarterCarRun {
            sim,
            outputs,
            stale: false,
        })
    }

    /// Wraps `sim`, a run under an external solver (Model Exchange) restored from an FMU
    /// state: any finite state vector is one the solver may have set, so its outputs are not
    /// required to be finite now; they are evaluated (and refused while not finite) when next
    /// read, as after fmi2SetContinuousStates.
    pub fn new_continuous(sim: QuarterCarRun) -> CheckedQuarterCarRun {
        let outputs = sim.outputs();
        CheckedQuarterCarRun {
            sim,
            outputs,
            stale: true,
        }
    }

    /// [`QuarterCarRun::start`], checked.
    pub fn start(
        spec: &QuarterCarSpec,
        inputs: Inputs,
        t0: f64,
    ) -> Result<CheckedQuarterCarRun, SimError> {
        CheckedQuarterCarRun::new(QuarterCarRun::start(spec, inputs, t0)?)
    }

    /// The simulation.
    pub fn sim(&self) -> &QuarterCarRun {
        &self.sim
    }

    /// The outputs at the current time, all finite.
    pub fn outputs(&self) -> &Readout {
        &self.outputs
    }

    /// [`QuarterCarRun::advance`] to `t + h` s, kept only if the outputs reached are all finite;
    /// on error nothing changes. (Only the outputs that change with the state are evaluated:
    /// the calculated parameters are those checked when the suspension last changed.)
    pub fn advance(&mut self, t: f64, h: f64) -> Result<(), SimError> {
        let outputs = &mut self.outputs;
        let result = self.sim.advance_checked(t, h, |s| {
            outputs.dynamic = s.dynamic_outputs();
            outputs.dynamic.check_finite(at(s.time()))
        });
        if result.is_err() {
            // The simulation is back where it was: so are its outputs, bit for bit.
            self.outputs.dynamic = self.sim.dynamic_outputs();
        }
        result
    }

    /// [`CheckedQuarterCarRun::advance`] with inputs that follow the Taylor polynomials of
    /// `derivatives` from their values at `t` (instead of held), ending with the inputs at their
    /// values at `t + h`, held. The external road height is a ramp through each part of the
    /// step, exact for a linear `q_ext`, so the contact sees its rate; the speed, force and
    /// slip are held at their values at the midpoint of parts of at most `h_max` (the midpoint
    /// rule: exact for a linear input's integral, e.g. X for a linear speed). An input that
    /// would leave its allowed range within the step is an error; on any error nothing
    /// changes.
    pub fn advance_with_input_derivatives(
        &mut self,
        t: f64,
        h: f64,
        derivatives: &InputDerivatives,
    ) -> Result<(), SimError> {
        let backup = self.clone();
        let result = self.advance_ramped(t, h, derivatives);
        if result.is_err() {
            *self = backup;
        }
        result
    }

    /// The body of [`CheckedQuarterCarRun::advance_with_input_derivatives`] (on error the caller
    /// restores the start).
    fn advance_ramped(&mut self, t: f64, h: f64, d: &InputDerivatives) -> Result<(), SimError> {
        let base = *self.sim.inputs();
        let parts = if d.only_linear_road() {
            1
        } else {
            (h / self.sim.spec().corner.h_max).ceil().clamp(1.0, 1e9) as u64
        };
        let time = |k: u64| {
            if k == parts {
                t + h
            } else {
                t + h * (k as f64 / parts as f64)
            }
        };
        for k in 0..parts {
            let (ta, tb) = (time(k), time(k + 1));
            let mut u = d.extrapolate(&base, 0.5 * (ta + tb) - t);
            let q_start = d.extrapolate(&base, ta - t).q_ext;
            let q_end = d.extrapolate(&base, tb - t).q_ext;
            u.q_ext = q_start;
            self.set_inputs(u)
                .map_err(|e| SimError::Step(format!("inputs at t = {ta} s: {e}")))?;
            let rate = (q_end - q_start) / (tb - ta);
            if rate != 0.0 {
                self.sim.set_external_rate(rate)?;
            }
            self.advance(ta, tb - ta)?;
        }
        let end = d.extrapolate(&base, h);
        self.set_inputs(end).map_err(|e| {
            SimError::Step(format!(
                "inputs at the end of the step, t = {} s: {e}",
                t + h
            ))
        })
    }

    /// [`QuarterCarRun::set_inputs`], kept only if the outputs stay finite; on error nothing
    /// changes.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), SimError> {
        let old = *self.sim.inputs();
        self.sim.set_inputs(inputs)?;
        self.keep_or(|sim| sim.set_inputs(old))
    }

    /// [`QuarterCarRun::set_suspension`], kept only if the outputs stay finite; on error nothing
    /// changes.
    pub fn set_suspension(&mut self, k: f64, c: f64) -> Result<(), SimError> {
        let crate::suspension::Suspension { k: k0, c: c0 } = self.sim.spec().corner.suspension;
        self.sim.set_suspension(k, c)?;
        self.keep_or(|sim| sim.set_suspension(k0, c0))
    }

    /// Puts the run under an external solver (Model Exchange) from its current time and state;
    /// refuses a configuration that cannot run so, saying why.
    pub fn enter_continuous_time(&mut self) -> Result<(), SimError> {
        self.sim.enter_continuous_time()
    }

    /// Under an external solver: sets the time, s (finite, not before the start).
    pub fn set_time_continuous(&mut self, t: f64) {
        self.sim.set_time_continuous(t);
        self.stale = true;
    }

    /// Under an external solver: sets the state vector (finite values); on error nothing changes.
    pub fn set_state_continuous(&mut self, x: &[f64]) -> Result<(), SimError> {
        self.sim.set_state_continuous(x)?;
        self.stale = true;
        Ok(())
    }

    /// Under an external solver: evaluates the instant and the outputs at the time and state set, if
    /// they changed; an error names the first output that is not finite (the outputs kept are
    /// then those last found finite, and every read fails until a new time or state is set).
    #[inline]
    pub fn refresh_continuous(&mut self) -> Result<(), SimError> {
        if self.stale {
            return self.refresh_stale();
        }
        Ok(())
    }

    /// [`CheckedQuarterCarRun::refresh_continuous`] when the time or state was set (apart, so that the
    /// getters of a Co-Simulation run pay only the flag's test).
    #[cold]
    #[inline(never)]
    fn refresh_stale(&mut self) -> Result<(), SimError> {
        {
            self.sim.refresh_continuous();
            let dynamic = self.sim.dynamic_outputs();
            dynamic.check_finite(at(self.sim.time()))?;
            self.outputs.dynamic = dynamic;
            self.stale = false;
        }
        Ok(())
    }

    /// The exact Jacobian at the current point (`crate::jacobian`).
    pub fn jacobian_now(&mut self) -> Result<crate::jacobian::Jacobian, SimError> {
        self.sim
            .jacobian_now()
            .map_err(|e| SimError::Unsupported(e.to_string()))
    }

    /// The time derivatives of the positions, velocities and contact force now.
    pub fn output_derivatives_now(
        &mut self,
        input_rates: Option<&[f64; crate::jacobian::NU]>,
    ) -> Result<crate::jacobian::OutputDerivatives, SimError> {
        self.sim
            .output_derivatives_now(input_rates)
            .map_err(|e| SimError::Unsupported(e.to_string()))
    }

    /// Under an external solver: the derivatives of the state vector now, every one finite (else the
    /// error names the first that is not).
    pub fn derivatives_now(&mut self) -> Result<crate::dynamics::State, SimError> {
        self.refresh_continuous()?;
        let dx = self.sim.derivatives_now();
        self.all_finite(dx, &crate::dynamics::DERIVATIVE_NAMES)
    }

    /// Under an external solver: the event indicators now, every one finite.
    pub fn event_indicators_now(
        &mut self,
    ) -> Result<[f64; crate::simulation::N_EVENT_INDICATORS], SimError> {
        const NAMES: [&str; crate::simulation::N_EVENT_INDICATORS] = [
            "event indicator 0 (penetration)",
            "event indicator 1 (unclamped contact force)",
            "event indicator 2 (road node ahead)",
        ];
        self.refresh_continuous()?;
        let z = self.sim.event_indicators_now();
        self.all_finite(z, &NAMES)
    }

    /// `values` if every one is finite, else an error naming the first that is not (by
    /// `names`, at the current time).
    fn all_finite<const N: usize>(
        &self,
        values: [f64; N],
        names: &[&'static str; N],
    ) -> Result<[f64; N], SimError> {
        match values.iter().position(|v| !v.is_finite()) {
            None => Ok(values),
            Some(i) => Err(SimError::NonFinite {
                name: names[i],
                value: values[i],
                context: format!("at t = {} s", self.sim.time()),
            }),
        }
    }

    /// Under an external solver: the event update at the current time and state. It moves only the
    /// road-node discrete state (event indicator 2, evaluated on demand): the instant and the
    /// outputs stay as they are.
    pub fn event_update(&mut self) -> Result<(), SimError> {
        self.refresh_continuous()?;
        self.sim.event_update();
        Ok(())
    }

    /// Under an external solver: the solver accepted the current time and state.
    pub fn completed_integrator_step(&mut self) -> Result<(), SimError> {
        self.refresh_continuous()?;
        self.sim.completed_integrator_step();
        self.stale = true;
        self.refresh_continuous()
    }

    /// Keeps the change just made if the outputs are finite, else undoes it with `undo` (which
    /// restores a valid earlier setting, so it cannot fail) and returns the error.
    fn keep_or(
        &mut self,
        undo: impl FnOnce(&mut QuarterCarRun) -> Result<(), SimError>,
    ) -> Result<(), SimError> {
        let o = self.sim.outputs();
        match finite_outputs(&o, at(self.sim.time())) {
            Ok(()) => {
                self.outputs = o;
                Ok(())
            }
            Err(e) => {
                let undone = undo(&mut self.sim);
                debug_assert!(undone.is_ok(), "undo failed: {undone:?}");
                Err(e)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn the_first_non_finite_output_is_named() {
        let sim = QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
            .expect("start");
        let mut o = sim.outputs();
        assert!(finite_outputs(&o, || "here".into()).is_ok());
        o.dynamic.a2 = f64::INFINITY;
        o.dynamic.vdv = f64::NAN;
        let e = finite_outputs(&o, || "here".into()).unwrap_err();
        assert_eq!(e.to_string(), "a2 = inf is not a finite number here");
        // Large finite values whose sum overflows are no error.
        let mut big = sim.outputs();
        big.dynamic.y1 = f64::MAX;
        big.dynamic.y2 = f64::MAX;
        assert!(finite_outputs(&big, || "here".into()).is_ok());
    }

    #[test]
    fn a_change_that_makes_an_output_non_finite_is_undone() {
        let bits = |o: &Readout| o.bits();
        let mut sim =
            QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
                .expect("start");
        sim.advance(0.0, 0.05).expect("step");
        // A suspension stretched by 1e301 m (injected: no valid setting gets there) has finite
        // outputs with the default stiffness, an infinite spring force with the stiffest.
        sim.inject_state(crate::dynamics::Y1, 1e301);
        let mut run = CheckedQuarterCarRun::new(sim).expect("finite outputs");
        let before = *run.outputs();
        let e = run.set_suspension(1e8, 5753.0).unwrap_err();
        assert!(e.to_string().starts_with("a1 = -inf is not"), "{e}");
        assert_eq!(bits(run.outputs()), bits(&before));
        assert_eq!(bits(&run.sim().outputs()), bits(&before));
        assert_eq!(run.sim().spec().corner.suspension.k, 6260.0);
        // A step from there overflows: refused, and the run is where it was.
        let t = run.sim().time();
        let e = run.advance(t, 0.01).unwrap_err();
        assert!(e.to_string().contains("not a finite number"), "{e}");
        assert_eq!(run.sim().time(), t);
        assert_eq!(bits(run.outputs()), bits(&before));
        assert_eq!(bits(&run.sim().outputs()), bits(&before));
        // A simulation with a non-finite output is not accepted at all.
        let mut bad =
            QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
                .expect("start");
        bad.inject_state(crate::dynamics::Y1, f64::MAX);
        assert!(CheckedQuarterCarRun::new(bad).is_err());
    }
}
