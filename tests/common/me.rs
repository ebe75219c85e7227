//! Model Exchange helpers: the continuous-state layout read from the model description, and
//! [`MeSim`], the importer's Model Exchange master (`fmi2_importer::me_master`: fixed-step
//! explicit RK4 or Euler, state events located by bisection on sign changes of the event
//! indicators, event iteration with `fmi2NewDiscreteStates`, `fmi2CompletedIntegratorStep`
//! after every accepted step) over the quarter car, started and read by variable name.
//!
//! The layout comes from `<ModelStructure><Derivatives>` (the state order is the order of that
//! list, FMI 2.0 section 3.2.2) and the `derivative` attribute of each derivative variable (the
//! 1-based `<ModelVariables>` index of its state), parsed with `model_description::schema`:
//! nothing here numbers a state or a value reference by hand.

use std::ops::{Deref, DerefMut};
use std::sync::OnceLock;

use super::fmu::{load, resource_uri};
use super::model::{Base, model};
use super::run::{Inst, Value, guid, read, set};
use fmi2_importer::Instance;
/// The master's types and status checks the tests use.
#[allow(unused_imports)]
pub use fmi2_importer::me_master::{EventKind, Method, result_ok as okv, status_ok as ok};
use fmi2_importer::me_master::{Experiment, Grid, MeMaster, Stepping, Watched};
use model_description::schema::VariableType;

/// The continuous states and derivatives of the model description, in state order.
#[derive(Debug, Clone)]
pub struct MeLayout {
    /// Number of continuous states (`<Derivatives>` entries).
    pub nx: usize,
    /// `numberOfEventIndicators`.
    pub ni: usize,
    /// (name, value reference) of each state, in state order.
    pub states: Vec<(String, u32)>,
    /// (name, value reference) of each state derivative, in state order.
    pub derivatives: Vec<(String, u32)>,
}

impl MeLayout {
    /// Value references of the states, in state order.
    pub fn state_vrs(&self) -> Vec<u32> {
        self.states.iter().map(|s| s.1).collect()
    }

    /// Value references of the derivatives, in state order.
    pub fn derivative_vrs(&self) -> Vec<u32> {
        self.derivatives.iter().map(|s| s.1).collect()
    }

    /// Position of the state `name` in the state vector (panics with the name if absent).
    pub fn state_index(&self, name: &str) -> usize {
        self.states
            .iter()
            .position(|s| s.0 == name)
            .unwrap_or_else(|| panic!("{name} is not a continuous state: {:?}", self.states))
    }
}

static LAYOUT: OnceLock<Result<MeLayout, String>> = OnceLock::new();

/// The ME layout of the model description, or why it has none (no `<ModelExchange>`, no
/// `<Derivatives>`, a derivative without `derivative` attribute, ...).
pub fn try_layout() -> Result<&'static MeLayout, String> {
    LAYOUT
        .get_or_init(read_layout)
        .as_ref()
        .map_err(Clone::clone)
}

/// The ME layout (panics with the reason if the model description has none).
pub fn layout() -> &'static MeLayout {
    try_layout().unwrap_or_else(|e| panic!("modelDescription.xml: {e}"))
}

fn read_layout() -> Result<MeLayout, String> {
    let md = &model().md;
    if md.model_exchange.is_none() {
        return Err("no <ModelExchange> element".into());
    }
    let vars = &md.model_variables.variables;
    let ders = md.model_structure.derivatives();
    if ders.is_empty() {
        return Err("no <ModelStructure><Derivatives>".into());
    }
    let mut states = Vec::new();
    let mut derivatives = Vec::new();
    for u in ders {
        let dv = vars
            .get((u.index as usize).wrapping_sub(1))
            .ok_or_else(|| format!("<Derivatives> index {} out of range", u.index))?;
        let VariableType::Real(r) = &dv.value else {
            return Err(format!("derivative {} is not Real", dv.name));
        };
        let k = r
            .derivative
            .ok_or_else(|| format!("{} in <Derivatives> has no derivative attribute", dv.name))?;
        let sv = vars
            .get((k as usize).wrapping_sub(1))
            .ok_or_else(|| format!("{}: derivative=\"{k}\" out of range", dv.name))?;
        if !matches!(sv.value, VariableType::Real(_)) {
            return Err(format!("state {} of {} is not Real", sv.name, dv.name));
        }
        states.push((sv.name.clone(), sv.value_reference));
        derivatives.push((dv.name.clone(), dv.value_reference));
    }
    let ni = md
        .number_of_event_indicators
        .ok_or("no numberOfEventIndicators")? as usize;
    Ok(MeLayout {
        nx: states.len(),
        ni,
        states,
        derivatives,
    })
}

/// Instantiates the FMU as Model Exchange with the XML's GUID.
pub fn instantiate_me(name: &str) -> Result<Inst, String> {
    Instance::instantiate_model_exchange(load(), name, guid(), &resource_uri(), false, false)
        .map_err(|e| format!("fmi2Instantiate(fmi2ModelExchange) failed: {e}"))
}

/// Bisection stops when the bracket is this short, s.
pub const EVENT_TOLERANCE: f64 = 1e-12;

/// A Model Exchange run of the quarter car driven by the importer's master, on the grid that
/// restarts at events ([`Grid::RestartAtEvents`]) with [`EVENT_TOLERANCE`]; the master's fields
/// and methods are reached through `Deref`.
pub struct MeSim {
    /// The master.
    pub master: MeMaster<'static>,
    /// The layout.
    pub lay: &'static MeLayout,
}

impl Deref for MeSim {
    type Target = MeMaster<'static>;
    fn deref(&self) -> &MeMaster<'static> {
        &self.master
    }
}

impl DerefMut for MeSim {
    fn deref_mut(&mut self) -> &mut MeMaster<'static> {
        &mut self.master
    }
}

impl MeSim {
    /// Instantiates as ME, applies `settings`, then SetupExperiment(the default experiment's
    /// tolerance, start, stop), Enter/ExitInitializationMode, the initial event iteration and
    /// fmi2EnterContinuousTimeMode, with steps of `h` s. `Err` describes the first call that
    /// failed.
    pub fn start(
        name: &str,
        settings: &[(&str, Value)],
        start: f64,
        stop: Option<f64>,
        h: f64,
        method: Method,
    ) -> Result<MeSim, String> {
        let lay = try_layout()?;
        let mut inst = instantiate_me(name)?;
        for (n, v) in settings {
            let s = set(&mut inst, n, *v);
            ok(&inst, s, &format!("set {n} = {v:?}"))?;
        }
        let stepping = Stepping {
            h,
            method,
            event_tolerance: EVENT_TOLERANCE,
            grid: Grid::RestartAtEvents,
        };
        let mut master = MeMaster::new(inst, lay.nx, lay.ni, stepping);
        master.state_names = lay.states.iter().map(|s| s.0.clone()).collect();
        master.derivative_names = lay.derivatives.iter().map(|s| s.0.clone()).collect();
        let tolerance = Some(model().default_experiment().3);
        master.initialize(&Experiment {
            tolerance,
            start,
            stop,
        })?;
        Ok(MeSim { master, lay })
    }

    /// Watches the variables `names` (see `MeMaster::watch`).
    pub fn watch_names(&mut self, names: &[&str]) {
        self.master.watch = names
            .iter()
            .map(|n| {
                let v = model().var(n);
                match v.base {
                    Base::Real => Watched::Real(v.vr),
                    Base::Integer => Watched::Integer(v.vr),
                    Base::Boolean => Watched::Boolean(v.vr),
                    Base::String => panic!("{n} is a String"),
                }
            })
            .collect();
    }

    /// Reads `names` now (see `run::read`).
    pub fn read(&self, names: &[&str]) -> Vec<f64> {
        read(&self.inst, names)
    }
}
