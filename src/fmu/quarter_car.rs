//! [`LunarRoverQuarterCar`]: the quarter car behind its FMU's FMI functions (Co-Simulation and
//! Model Exchange), and its part of a serialised FMU state ([`state`]).

pub mod state;

use crate::checked::CheckedQuarterCarRun;
use crate::dynamics::NS;
use crate::error::SimError;
use crate::input_derivatives::InputDerivatives;
use crate::jacobian::{Known, Output, Unknown, input_index};
use crate::model_description::quarter_car::{RealInput, RealOutput};
use crate::model_description::{self as md, Causality};
use crate::outputs::Readout;
use crate::params::{Inputs, Params};
use crate::simulation::{N_EVENT_INDICATORS, NOMINALS, QuarterCarRun};
use fmi2::export::codec::{ByteReader, ByteWriter};
use fmi2::export::{EventUpdate, Experiment, Interface, Model, ModelInfo};

// The state vector of the physics is the one the model description declares.
const _: () = assert!(NS == md::NUMBER_OF_CONTINUOUS_STATES);
const _: () = assert!(N_EVENT_INDICATORS == md::NUMBER_OF_EVENT_INDICATORS);

/// The quarter car behind the FMI layer. It holds the parameters as the table has them (the
/// simulation has them as the physics' [`crate::vehicle::QuarterCarSpec`]; a tuned suspension
/// is set in both); the inputs have one owner at a time: before the run the model holds them,
/// during the run the simulation does.
#[derive(Clone, Debug)]
pub struct LunarRoverQuarterCar {
    /// The parameters (`k` and `c` as last tuned).
    params: Params,
    phase: Phase,
    /// Time derivatives of the inputs for the next step (fmi2SetRealInputDerivatives; all zero:
    /// held inputs). Cleared by every step, and an input's by a new value of it.
    input_derivatives: InputDerivatives,
}

// One per instance and never moved in the hot path: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Phase {
    /// Before initialisation: the values as set, the experiment's start time, and a simulation
    /// built from them on demand to answer getters of outputs in initialisation mode.
    Setup {
        inputs: Inputs,
        start: f64,
        preview: Option<Box<CheckedQuarterCarRun>>,
    },
    /// The run (after fmi2ExitInitializationMode).
    Running(CheckedQuarterCarRun),
}

impl LunarRoverQuarterCar {
    /// The running simulation, if the run has started.
    pub fn run(&self) -> Option<&CheckedQuarterCarRun> {
        match &self.phase {
            Phase::Running(sim) => Some(sim),
            Phase::Setup { .. } => None,
        }
    }

    /// The parameters in effect.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The inputs in effect.
    pub fn inputs(&self) -> &Inputs {
        match &self.phase {
            Phase::Setup { inputs, .. } => inputs,
            Phase::Running(sim) => sim.sim().inputs(),
        }
    }

    /// The outputs now: the run's, or those of a simulation built from the current values.
    #[inline]
    fn outputs(&mut self) -> Result<&Readout, String> {
        match &mut self.phase {
            Phase::Running(sim) => {
                // Under Model Exchange the time or states may have been set since.
                sim.refresh_continuous().map_err(|e| e.to_string())?;
                Ok(sim.outputs())
            }
            Phase::Setup {
                inputs,
                start,
                preview,
            } => Self::preview_outputs(&self.params, *inputs, *start, preview),
        }
    }

    /// The outputs before the run, from a simulation built once from the current values.
    /// Apart from [`LunarRoverQuarterCar::outputs`] (whose every getter call would otherwise reserve and
    /// probe this path's large stack frame).
    #[cold]
    #[inline(never)]
    fn preview_outputs<'a>(
        params: &Params,
        inputs: Inputs,
        start: f64,
        preview: &'a mut Option<Box<CheckedQuarterCarRun>>,
    ) -> Result<&'a Readout, String> {
        Ok(Self::preview(params, inputs, start, preview)?.outputs())
    }

    /// The simulation built once from the current values before the run (for getters in
    /// initialisation mode).
    fn preview<'a>(
        params: &Params,
        inputs: Inputs,
        start: f64,
        preview: &'a mut Option<Box<CheckedQuarterCarRun>>,
    ) -> Result<&'a mut CheckedQuarterCarRun, String> {
        if preview.is_none() {
            let sim = params
                .quarter_car()
                .map_err(SimError::from)
                .and_then(|spec| CheckedQuarterCarRun::start(&spec, inputs, start))
                .map_err(|e| {
                    format!("outputs are not available with the current parameters: {e}")
                })?;
            *preview = Some(Box::new(sim));
        }
        Ok(preview.as_mut().expect("built above"))
    }

    /// The run, or before it the preview simulation (Model Exchange getters in
    /// initialisation mode).
    fn run_or_preview(&mut self) -> Result<&mut CheckedQuarterCarRun, String> {
        match &mut self.phase {
            Phase::Running(sim) => Ok(sim),
            Phase::Setup {
                inputs,
                start,
                preview,
            } => Self::preview(&self.params, *inputs, *start, preview),
        }
    }

    /// A local variable: a continuous state (Wk filter, metric integrals) or a state's
    /// derivative, of the run (or the preview before it).
    fn local_real(&mut self, index: usize) -> Result<f64, String> {
        let name = md::VARIABLES[index].name;
        let sim = self.run_or_preview()?;
        if let Some(k) = md::quarter_car::state_position(index) {
            sim.refresh_continuous().map_err(|e| e.to_string())?;
            return Ok(sim.sim().state()[k]);
        }
        if let Some(k) = md::quarter_car::derivative_position(index) {
            let dx = sim.derivatives_now().map_err(|e| e.to_string())?;
            return Ok(dx[k]);
        }
        Err(format!("'{name}' is not bound (internal error)"))
    }

    /// The run (Model Exchange functions that the layer allows only after initialisation).
    fn running(&mut self) -> Result<&mut CheckedQuarterCarRun, String> {
        match &mut self.phase {
            Phase::Running(sim) => Ok(sim),
            Phase::Setup { .. } => Err("no simulation (internal error)".into()),
        }
    }

    /// Refuses `candidate` if its first error concerns the variable `name` itself (a range of
    /// one parameter); errors that involve other parameters too (e.g. c1 + c2) are reported by
    /// fmi2ExitInitializationMode, once all values are in.
    fn check_param(name: &str, candidate: &Params) -> Result<(), String> {
        match candidate.validate() {
            Err(e) if e.name == name => Err(e.to_string()),
            _ => Ok(()),
        }
    }

    fn set_inputs(&mut self, inputs: Inputs) -> Result<(), String> {
        inputs.validate().map_err(|e| e.to_string())?;
        match &mut self.phase {
            Phase::Running(sim) => sim.set_inputs(inputs).map_err(|e| e.to_string()),
            Phase::Setup {
                inputs: current,
                preview,
                ..
            } => {
                *current = inputs;
                *preview = None;
                Ok(())
            }
        }
    }
}

impl Model for LunarRoverQuarterCar {
    const INFO: &'static ModelInfo = &md::quarter_car::MODEL_INFO;

    fn new() -> Self {
        LunarRoverQuarterCar {
            params: Params::default(),
            phase: Phase::Setup {
                inputs: Inputs::default(),
                start: 0.0,
                preview: None,
            },
            input_derivatives: InputDerivatives::default(),
        }
    }

    fn setup_experiment(&mut self, experiment: Experiment) {
        if let Phase::Setup { start, preview, .. } = &mut self.phase {
            *start = experiment.start;
            *preview = None;
        }
    }

    fn initialize(&mut self, t0: f64, interface: Interface) -> Result<String, String> {
        let Phase::Setup { inputs, .. } = &self.phase else {
            return Err("the run has started already (internal error)".into());
        };
        let spec = self.params.quarter_car().map_err(|e| e.to_string())?;
        if interface == Interface::ModelExchange {
            QuarterCarRun::check_continuous_time(&spec).map_err(|e| e.to_string())?;
        }
        let mut sim = CheckedQuarterCarRun::start(&spec, *inputs, t0).map_err(|e| e.to_string())?;
        if interface == Interface::ModelExchange {
            sim.enter_continuous_time().map_err(|e| e.to_string())?;
        }
        let st = sim.sim().statics();
        let event = format!(
            "initialised: static sinkage z0 = {:.6} m, modes {:.4} Hz (zeta {:.3}) and {:.4} Hz (zeta {:.3})",
            st.z0,
            st.modes[0].frequency,
            st.modes[0].damping_ratio,
            st.modes[1].frequency,
            st.modes[1].damping_ratio
        );
        self.phase = Phase::Running(sim);
        Ok(event)
    }

    fn is_running(&self) -> bool {
        matches!(self.phase, Phase::Running(_))
    }

    fn time(&self) -> Option<f64> {
        self.run().map(|s| s.sim().time())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let Phase::Running(sim) = &mut self.phase else {
            return Err("no simulation (internal error)".into());
        };
        if self.input_derivatives.is_zero() {
            return sim.advance(t, h).map_err(|e: SimError| e.to_string());
        }
        sim.advance_with_input_derivatives(t, h, &self.input_derivatives)
            .map_err(|e| e.to_string())?;
        // Valid for one step: the inputs are now held at their values at t + h.
        self.input_derivatives = InputDerivatives::default();
        Ok(())
    }

    fn directional_derivative(
        &mut self,
        unknowns: &[usize],
        knowns: &[usize],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        // The outputs that change only at accepted points (peaks, running RMS) have no
        // partial derivatives: zero rows.
        let mut rows: Vec<Option<Unknown>> = Vec::with_capacity(unknowns.len());
        for &i in unknowns {
            rows.push(match md::quarter_car::derivative_position(i) {
                Some(k) => Some(Unknown::Derivative(k)),
                None => RealOutput::from_index(i)
                    .and_then(Output::of)
                    .map(Unknown::Output),
            });
        }
        let mut columns = Vec::with_capacity(knowns.len());
        for &i in knowns {
            columns.push(match md::quarter_car::state_position(i) {
                Some(k) => Known::State(k),
                None => match RealInput::from_index(i) {
                    Some(u) => Known::Input(input_index(u)),
                    None => {
                        let name = md::VARIABLES[i].name;
                        return Err(format!("'{name}' is not a known of this model"));
                    }
                },
            });
        }
        let sim = self.run_or_preview()?;
        sim.refresh_continuous().map_err(|e| e.to_string())?;
        let jac = sim.jacobian_now().map_err(|e| e.to_string())?;
        let present: Vec<Unknown> = rows.iter().flatten().copied().collect();
        let mut values = vec![0.0; present.len()];
        jac.directional(&present, &columns, seed, &mut values)
            .map_err(|e| e.to_string())?;
        let mut next = values.into_iter();
        for (slot, row) in out.iter_mut().zip(&rows) {
            *slot = match row {
                Some(_) => next.next().unwrap_or(0.0),
                None => 0.0,
            };
        }
        Ok(())
    }

    fn get_real_output_derivative(&mut self, index: usize, order: i32) -> Result<f64, String> {
        let name = md::VARIABLES[index].name;
        if order != 1 {
            return Err(format!(
                "order {order} of '{name}' (maxOutputDerivativeOrder = 1)"
            ));
        }
        let d = self.input_derivatives;
        let rates = [d.v[0], d.q_ext[0], d.f_ext[0], d.s[0]];
        let sim = self.running()?;
        let od = sim
            .output_derivatives_now(Some(&rates))
            .map_err(|e| e.to_string())?;
        let output = RealOutput::from_index(index)
            .ok_or_else(|| format!("'{name}' is not a Real output"))?;
        od.first_derivative(output).ok_or_else(|| {
            format!(
                "'{name}': output derivatives are provided for {}",
                crate::jacobian::OutputDerivatives::PROVIDED
            )
        })
    }

    fn set_real_input_derivative(
        &mut self,
        index: usize,
        order: i32,
        value: f64,
    ) -> Result<(), String> {
        let input = RealInput::from_index(index).ok_or_else(|| {
            format!(
                "'{}' is not a continuous Real input",
                md::VARIABLES[index].name
            )
        })?;
        let mut d = self.input_derivatives;
        d.set(input, order, value)?;
        self.input_derivatives = d;
        Ok(())
    }

    fn get_real(&mut self, index: usize) -> Result<f64, String> {
        // The common case first: an output of the run (what a master reads every step).
        if let Phase::Running(sim) = &mut self.phase {
            sim.refresh_continuous().map_err(|e| e.to_string())?;
            if let Some(x) = sim.outputs().real(index) {
                return Ok(x);
            }
        }
        let var = &md::VARIABLES[index];
        match var.causality {
            Causality::Parameter => self.params().real(index),
            Causality::Input => self.inputs().real(index),
            Causality::Output | Causality::CalculatedParameter => self.outputs()?.real(index),
            Causality::Independent => self.time(),
            // The continuous states that are not outputs, and the derivatives of all.
            Causality::Local => return self.local_real(index),
        }
        .ok_or_else(|| format!("'{}' is not bound (internal error)", var.name))
    }

    fn get_integer(&mut self, index: usize) -> Result<i32, String> {
        self.params().integer(index).ok_or_else(|| {
            format!(
                "'{}' is not an Integer parameter (internal error)",
                md::VARIABLES[index].name
            )
        })
    }

    fn get_boolean(&mut self, index: usize) -> Result<bool, String> {
        let name = md::VARIABLES[index].name;
        self.outputs()?
            .boolean(index)
            .ok_or_else(|| format!("'{name}' is not a Boolean output (internal error)"))
    }

    fn set_real(&mut self, index: usize, value: f64) -> Result<(), String> {
        let var = &md::VARIABLES[index];
        match var.causality {
            Causality::Input => {
                let mut inputs = *self.inputs();
                inputs.set_real(index, value);
                self.set_inputs(inputs)?;
                // A new value starts a new polynomial: its derivatives are set again if any.
                if let Some(input) = RealInput::from_index(index) {
                    self.input_derivatives.clear(input);
                }
                Ok(())
            }
            Causality::Parameter => match &mut self.phase {
                // Tunable during the run (the layer allows no other): the suspension.
                Phase::Running(sim) => {
                    let mut p = self.params.clone();
                    p.set_real(index, value);
                    p.validate().map_err(|e| e.to_string())?;
                    sim.set_suspension(p.k, p.c).map_err(|e| e.to_string())?;
                    self.params = p;
                    Ok(())
                }
                Phase::Setup { preview, .. } => {
                    let mut p = self.params.clone();
                    p.set_real(index, value);
                    Self::check_param(var.name, &p)?;
                    self.params = p;
                    *preview = None;
                    Ok(())
                }
            },
            _ => Err(format!("'{}' cannot be set", var.name)),
        }
    }

    fn set_integer(&mut self, index: usize, value: i32) -> Result<(), String> {
        let var = &md::VARIABLES[index];
        let Phase::Setup { preview, .. } = &mut self.phase else {
            return Err(format!("'{}' cannot be set during the run", var.name));
        };
        let mut p = self.params.clone();
        if !p.set_integer(index, value)? {
            return Err(format!("'{}' cannot be set", var.name));
        }
        Self::check_param(var.name, &p)?;
        self.params = p;
        *preview = None;
        Ok(())
    }

    fn set_boolean(&mut self, index: usize, _value: bool) -> Result<(), String> {
        Err(format!("'{}' cannot be set", md::VARIABLES[index].name))
    }

    fn me_set_time(&mut self, t: f64) -> Result<(), String> {
        self.running()?.set_time_continuous(t);
        Ok(())
    }

    fn me_set_states(&mut self, x: &[f64]) -> Result<(), String> {
        self.running()?
            .set_state_continuous(x)
            .map_err(|e| e.to_string())
    }

    fn me_states(&mut self, x: &mut [f64]) -> Result<(), String> {
        let sim = self.run_or_preview()?;
        x.copy_from_slice(sim.sim().state());
        Ok(())
    }

    fn me_nominals(&self, x: &mut [f64]) -> Result<(), String> {
        x.copy_from_slice(&NOMINALS);
        Ok(())
    }

    fn me_derivatives(&mut self, dx: &mut [f64]) -> Result<(), String> {
        let d = self
            .run_or_preview()?
            .derivatives_now()
            .map_err(|e| e.to_string())?;
        dx.copy_from_slice(&d);
        Ok(())
    }

    fn me_event_indicators(&mut self, z: &mut [f64]) -> Result<(), String> {
        let e = self
            .run_or_preview()?
            .event_indicators_now()
            .map_err(|e| e.to_string())?;
        z.copy_from_slice(&e);
        Ok(())
    }

    fn me_event_update(&mut self) -> Result<EventUpdate, String> {
        self.running()?.event_update().map_err(|e| e.to_string())?;
        Ok(EventUpdate::default())
    }

    fn me_completed_integrator_step(&mut self) -> Result<(), String> {
        self.running()?
            .completed_integrator_step()
            .map_err(|e| e.to_string())
    }

    fn save(&self, w: &mut ByteWriter) {
        state::save(self.params(), self.inputs(), self.run().map(|s| s.sim()), w);
        for d in self.input_derivatives.all() {
            w.f64(d);
        }
    }

    fn load(
        r: &mut ByteReader<'_>,
        experiment: Experiment,
        _running: bool,
    ) -> Result<Self, String> {
        let (params, inputs, sim) = state::load(r, experiment.start)?;
        let phase = match sim {
            None => Phase::Setup {
                inputs,
                start: experiment.start,
                preview: None,
            },
            Some(sim) => Phase::Running(sim),
        };
        let mut d = [0.0; 8];
        for v in &mut d {
            *v = r.f64()?;
        }
        let input_derivatives = InputDerivatives::from_all(d)?;
        Ok(LunarRoverQuarterCar {
            params,
            phase,
            input_derivatives,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::DERIVATIVE_NAMES;

    #[test]
    fn the_declared_states_are_the_physics_state_vector_in_order() {
        for (k, name) in DERIVATIVE_NAMES.iter().enumerate() {
            let state = md::quarter_car::STATE_INDICES[k];
            let der = md::quarter_car::DERIVATIVE_INDICES[k];
            assert_eq!(md::VARIABLES[der].name, *name);
            assert_eq!(format!("der({})", md::VARIABLES[state].name), *name);
        }
    }

    #[test]
    fn states_and_derivatives_read_by_table_index_are_the_simulation_s() {
        let mut m = LunarRoverQuarterCar::new();
        m.initialize(0.0, Interface::ModelExchange).expect("starts");
        let mut x = [0.0; NS];
        m.me_states(&mut x).expect("states");
        let mut dx = [0.0; NS];
        m.me_derivatives(&mut dx).expect("derivatives");
        for k in 0..NS {
            let s = m
                .get_real(md::quarter_car::STATE_INDICES[k])
                .expect("state");
            let d = m
                .get_real(md::quarter_car::DERIVATIVE_INDICES[k])
                .expect("derivative");
            assert_eq!(s.to_bits(), x[k].to_bits(), "{}", DERIVATIVE_NAMES[k]);
            assert_eq!(d.to_bits(), dx[k].to_bits(), "{}", DERIVATIVE_NAMES[k]);
        }
    }
}
