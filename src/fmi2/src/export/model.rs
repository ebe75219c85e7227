//! What a model provides to the generic FMI 2.0 layer: its static description ([`ModelInfo`])
//! and its behaviour ([`Model`]).

use super::codec::{ByteReader, ByteWriter};
use model_description::table::{BaseKind, LogCategory, Variable};

/// The static description of a model: what its generated model description numbers and
/// declares.
#[derive(Debug)]
pub struct ModelInfo {
    /// `modelIdentifier`.
    pub identifier: &'static str,
    /// The GUID of its `modelDescription.xml`, checked by `fmi2Instantiate`.
    pub guid: &'static str,
    /// Its variables, in `<ModelVariables>` order (the table index of a variable is its
    /// position here).
    pub variables: &'static [Variable],
    /// Value reference of each variable.
    pub vrs: &'static [u32],
    /// Table index of each Real value reference.
    pub real_index: &'static [usize],
    /// Table index of each Integer (and Enumeration) value reference.
    pub integer_index: &'static [usize],
    /// Table index of each Boolean value reference.
    pub boolean_index: &'static [usize],
    /// `<LogCategories>`, in order.
    pub log_categories: &'static [LogCategory],
    /// Magic bytes that open a serialised FMU state of this model.
    pub state_magic: &'static [u8; 8],
    /// The sizes of the Model Exchange interface, if the model provides one.
    pub model_exchange: Option<ModelExchangeSizes>,
}

/// What `<ModelExchange>` declares of a model: its numbers of continuous states and event
/// indicators (the `nx` and `ni` every Model Exchange array argument must have).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelExchangeSizes {
    /// Number of continuous states.
    pub states: usize,
    /// `numberOfEventIndicators`.
    pub event_indicators: usize,
}

/// The interface an instance was created for (`fmuType` of fmi2Instantiate).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    /// fmi2ModelExchange: the master integrates the continuous states.
    ModelExchange,
    /// fmi2CoSimulation: the FMU integrates over each communication step.
    CoSimulation,
}

impl Interface {
    /// The interface's name, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Interface::ModelExchange => "Model Exchange",
            Interface::CoSimulation => "Co-Simulation",
        }
    }
}

/// What fmi2NewDiscreteStates reports of an event update.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EventUpdate {
    /// The update changed the continuous states (the master must read them again).
    pub values_of_continuous_states_changed: bool,
    /// Another update is needed at the same instant.
    pub new_discrete_states_needed: bool,
}

impl ModelInfo {
    /// The name of the variable at table index `index` (`?` for an index beyond the table).
    pub fn variable_name(&self, index: usize) -> &'static str {
        self.variables.get(index).map_or("?", |v| v.name)
    }

    /// The variable with value reference `vr` in the space `kind`, as (table index, variable).
    pub fn find(&self, kind: BaseKind, vr: u32) -> Option<(usize, &'static Variable)> {
        let space = match kind {
            BaseKind::Real => self.real_index,
            BaseKind::Integer => self.integer_index,
            BaseKind::Boolean => self.boolean_index,
            BaseKind::String => &[],
        };
        let index = *space.get(usize::try_from(vr).ok()?)?;
        self.variables.get(index).map(|v| (index, v))
    }
}

/// The refusal of the `me_*` methods of a model without Model Exchange.
pub const NO_MODEL_EXCHANGE: &str = "this model provides no Model Exchange interface";

/// The experiment of `fmi2SetupExperiment`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// `startTime`, s.
    pub start: f64,
    /// `stopTime`, s, if defined.
    pub stop: Option<f64>,
}

impl Experiment {
    /// The time elapsed since the start at `t` s, if a run of this experiment can be at `t`
    /// (finite and at least the start time: what a restored state must say); else the error.
    pub fn elapsed_at(&self, t: f64) -> Result<f64, String> {
        if t.is_finite() && t >= self.start {
            Ok(t - self.start)
        } else {
            Err(format!(
                "time {t} s (allowed: finite and at least the start time {} s)",
                self.start
            ))
        }
    }
}

/// A model behind the generic FMI 2.0 layer (Co-Simulation, and Model Exchange where
/// [`ModelInfo::model_exchange`] is set and the `me_*` methods are provided).
///
/// The layer owns the FMI semantics: the state machine, the experiment, which variables may be
/// set when, that a Real is finite and within its declared range, the communication point and
/// the stop time, fmi2Discard and its status, FMU states and their byte envelope, the log. The
/// model owns the physics and its values, and keeps one promise: every value it hands out is
/// finite (the layer checks it again), and a method that returns an error has changed nothing.
pub trait Model: Clone + std::fmt::Debug + 'static {
    /// The model's static description.
    const INFO: &'static ModelInfo;

    /// The model at its start values (fmi2Instantiate, fmi2Reset).
    fn new() -> Self;

    /// fmi2SetupExperiment was accepted with `experiment`.
    fn setup_experiment(&mut self, experiment: Experiment) {
        let _ = experiment;
    }

    /// fmi2ExitInitializationMode: starts the run at `start` s for `interface` (a model may
    /// refuse a configuration that the interface cannot run, saying why). `Ok` carries a
    /// message for the log category `logEvents`; on error the model stays as it was.
    fn initialize(&mut self, start: f64, interface: Interface) -> Result<String, String>;

    /// Whether the run has started (after a successful [`Model::initialize`]).
    fn is_running(&self) -> bool;

    /// The time of the run, s (`None` before it starts).
    fn time(&self) -> Option<f64>;

    /// fmi2DoStep from `t` s (the run's time to rounding) to `t + h`. On error (the layer
    /// discards the step) the model must be exactly as it was.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String>;

    /// The Real variable at table index `index` (not the independent one, which the layer
    /// answers). Called in the states where getters are allowed.
    fn get_real(&mut self, index: usize) -> Result<f64, String>;

    /// The Integer or Enumeration variable at table index `index`. The default is that of a
    /// model without any (the layer calls it only for a variable of that type).
    fn get_integer(&mut self, index: usize) -> Result<i32, String> {
        Err(format!(
            "'{}' is not an Integer",
            Self::INFO.variable_name(index)
        ))
    }

    /// The Boolean variable at table index `index`. The default is that of a model without any.
    fn get_boolean(&mut self, index: usize) -> Result<bool, String> {
        Err(format!(
            "'{}' is not a Boolean",
            Self::INFO.variable_name(index)
        ))
    }

    /// Sets the Real variable at table index `index`: the layer has checked that it may be
    /// set now and that `value` is finite and within its declared range; the model checks its
    /// own rules. On error nothing changes.
    fn set_real(&mut self, index: usize, value: f64) -> Result<(), String>;

    /// Sets the Integer or Enumeration variable at table index `index` (within its declared
    /// range, checked by the layer). On error nothing changes. The default is that of a model
    /// with no settable one.
    fn set_integer(&mut self, index: usize, value: i32) -> Result<(), String> {
        let _ = value;
        Err(format!(
            "'{}' cannot be set",
            Self::INFO.variable_name(index)
        ))
    }

    /// Sets the Boolean variable at table index `index`. On error nothing changes. The default
    /// is that of a model with no settable one.
    fn set_boolean(&mut self, index: usize, value: bool) -> Result<(), String> {
        let _ = value;
        Err(format!(
            "'{}' cannot be set",
            Self::INFO.variable_name(index)
        ))
    }

    /// Co-Simulation, fmi2SetRealInputDerivatives: the derivative of order `order` of the
    /// Real input at table index `index` is `value` (finite, checked by the layer) for the
    /// next step. On error nothing changes.
    fn set_real_input_derivative(
        &mut self,
        index: usize,
        order: i32,
        value: f64,
    ) -> Result<(), String> {
        let _ = (index, order, value);
        Err(
            "not supported (canInterpolateInputs = false): inputs are held constant over a step"
                .into(),
        )
    }

    /// Co-Simulation, fmi2GetRealOutputDerivatives: the time derivative of order `order`
    /// (>= 1, checked by the layer) of the Real output at table index `index` at the current
    /// communication point. The default provides none.
    fn get_real_output_derivative(&mut self, index: usize, order: i32) -> Result<f64, String> {
        let _ = (index, order);
        Err("not supported (maxOutputDerivativeOrder = 0)".into())
    }

    /// fmi2GetDirectionalDerivative: `out = J * seed` with J the partial derivatives of the
    /// variables at table indices `unknowns` (outputs, or derivatives of states in Model
    /// Exchange) with respect to those at `knowns` (inputs, or states in Model Exchange), at
    /// the current point; the layer has checked the kinds, the lengths and that the seed is
    /// finite. The default provides none.
    fn directional_derivative(
        &mut self,
        unknowns: &[usize],
        knowns: &[usize],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let _ = (unknowns, knowns, seed, out);
        Err("not supported (providesDirectionalDerivative = false)".into())
    }

    /// Model Exchange, fmi2SetTime: the time of the next evaluations, s (finite and not before
    /// the start, checked by the layer). On error nothing changes.
    fn me_set_time(&mut self, t: f64) -> Result<(), String> {
        let _ = t;
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Model Exchange, fmi2SetContinuousStates: `x` holds every continuous state, finite
    /// (checked by the layer). On error nothing changes.
    fn me_set_states(&mut self, x: &[f64]) -> Result<(), String> {
        let _ = x;
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Model Exchange, fmi2GetContinuousStates: writes every continuous state into `x`.
    fn me_states(&mut self, x: &mut [f64]) -> Result<(), String> {
        let _ = x;
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Model Exchange, fmi2GetNominalsOfContinuousStates: writes the nominal value of every
    /// continuous state (positive, finite) into `x`.
    fn me_nominals(&self, x: &mut [f64]) -> Result<(), String> {
        let _ = x;
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Model Exchange, fmi2GetDerivatives: writes the derivative of every continuous state at
    /// the current time and states into `dx`; an error names what is not finite.
    fn me_derivatives(&mut self, dx: &mut [f64]) -> Result<(), String> {
        let _ = dx;
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Model Exchange, fmi2GetEventIndicators: writes every event indicator into `z`.
    fn me_event_indicators(&mut self, z: &mut [f64]) -> Result<(), String> {
        let _ = z;
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Model Exchange, fmi2NewDiscreteStates: the event update at the current time and states.
    fn me_event_update(&mut self) -> Result<EventUpdate, String> {
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Model Exchange, fmi2CompletedIntegratorStep: the master accepted the current time and
    /// states as a point of the trajectory (the model samples what it tracks along it).
    fn me_completed_integrator_step(&mut self) -> Result<(), String> {
        Err(NO_MODEL_EXCHANGE.into())
    }

    /// Writes the model's part of a serialised FMU state.
    fn save(&self, w: &mut ByteWriter);

    /// Reads a model written by [`Model::save`] of a run in `experiment` (`running`: the FMU
    /// state was taken after initialisation). Every field is checked, and the model must be
    /// one this run can be in (the error says why not); nothing panics. The reader must be
    /// consumed exactly.
    fn load(r: &mut ByteReader<'_>, experiment: Experiment, running: bool) -> Result<Self, String>;
}
