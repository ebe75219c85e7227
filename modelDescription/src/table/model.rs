//! [`ModelTable`]: a model's whole table (its variables, units, enumeration types, log
//! categories, default experiment and capabilities), with [`LogCategory`],
//! [`DefaultExperiment`], [`CoSimulationCapabilities`] and [`ModelExchangeCapabilities`].

use super::{EnumType, Unit, Variable};

/// A `<Category>` of `<LogCategories>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogCategory {
    /// Category name passed to `fmi2SetDebugLogging` and the logger.
    pub name: &'static str,
    /// Human-readable description.
    pub description: &'static str,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: f64,
    /// Stop time, s.
    pub stop_time: f64,
    /// Communication step size, s.
    pub step_size: f64,
    /// Relative tolerance of the internal integrator, 1.
    pub tolerance: f64,
}

/// The capability flags of `<CoSimulation>` that differ between models (the others: no
/// execution tool, no asynchronous steps, any number of instances per process, no memory
/// management callbacks needed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CoSimulationCapabilities {
    /// `canHandleVariableCommunicationStepSize`.
    pub variable_step_size: bool,
    /// `canInterpolateInputs`.
    pub interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canGetAndSetFMUstate`.
    pub get_and_set_state: bool,
    /// `canSerializeFMUstate`.
    pub serialize_state: bool,
    /// `providesDirectionalDerivative`.
    pub directional_derivative: bool,
}

/// The capability flags of `<ModelExchange>` and the size of the event-indicator vector (the
/// others: no execution tool, any number of instances per process, no memory management
/// callbacks needed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelExchangeCapabilities {
    /// `numberOfEventIndicators` of the root element.
    pub event_indicators: u32,
    /// `completedIntegratorStepNotNeeded`.
    pub completed_integrator_step_not_needed: bool,
    /// `canGetAndSetFMUstate`.
    pub get_and_set_state: bool,
    /// `canSerializeFMUstate`.
    pub serialize_state: bool,
    /// `providesDirectionalDerivative`.
    pub directional_derivative: bool,
}

/// Everything a model's `modelDescription.xml` and its Rust bindings are generated from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelTable {
    /// `modelIdentifier` of `<CoSimulation>` (and of `<ModelExchange>`): also the shared
    /// library's file stem.
    pub model_identifier: &'static str,
    /// `modelName`.
    pub model_name: &'static str,
    /// `description` of `<fmiModelDescription>`.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// `generationTool`.
    pub generation_tool: &'static str,
    /// `generationDateAndTime` used when `SOURCE_DATE_EPOCH` is not set (reproducible builds).
    pub generation_date_fallback: &'static str,
    /// `<DefaultExperiment>`.
    pub default_experiment: DefaultExperiment,
    /// `<LogCategories>`, in declaration order.
    pub log_categories: &'static [LogCategory],
    /// `<UnitDefinitions>`: every unit and display unit the variables use, no other.
    pub units: &'static [Unit],
    /// `<TypeDefinitions>`: the enumeration types the variables use.
    pub enum_types: &'static [&'static EnumType],
    /// `<ModelVariables>`, in order: the 1-based position is the `ModelStructure` index.
    pub variables: &'static [Variable],
    /// The magic bytes that open a serialised FMU state of the model (distinct per model, so
    /// that one model's state is refused by another).
    pub state_magic: &'static [u8; 8],
    /// The `<CoSimulation>` capabilities.
    pub co_simulation: CoSimulationCapabilities,
    /// The `<ModelExchange>` capabilities and event indicators; `None`: Co-Simulation only
    /// (`numberOfEventIndicators="0"`).
    pub model_exchange: Option<ModelExchangeCapabilities>,
}

impl ModelTable {
    /// The enumeration type named `name`, if the table declares it.
    pub fn enum_type(&self, name: &str) -> Option<&'static EnumType> {
        self.enum_types.iter().copied().find(|t| t.name == name)
    }

    /// The unit named `name`, if the table declares it.
    pub fn unit(&self, name: &str) -> Option<&'static Unit> {
        self.units.iter().find(|u| u.name == name)
    }

    /// The derivatives, in the order of the continuous-state vector: (table index of the
    /// derivative, table index of its state), `None` for a state name the table lacks.
    pub fn derivatives(&self) -> impl Iterator<Item = (usize, Option<usize>)> + '_ {
        self.variables
            .iter()
            .enumerate()
            .filter_map(|(i, v)| v.derivative_of.map(|s| (i, self.variable(s).map(|x| x.0))))
    }

    /// Whether the variable named `name` is a continuous state (some derivative names it).
    pub fn is_state(&self, name: &str) -> bool {
        self.variables.iter().any(|v| v.derivative_of == Some(name))
    }

    /// The variable named `name` with its position in `variables`, if declared.
    pub fn variable(&self, name: &str) -> Option<(usize, &'static Variable)> {
        self.variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
    }
}
