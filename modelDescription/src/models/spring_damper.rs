//! The variable table of `SpringDamper`: a mass on a linear spring and damper driven by an
//! input force. It is no part of the product: the registry marks it test-only, packaging
//! builds it only for the test suites, and it exists to prove that an FMU registered with its
//! table, its physics, its adapter and its library crate goes through every generic suite.

use super::shared::{display, si, unit};
use crate::table::*;

/// The table.
pub const TABLE: ModelTable = ModelTable {
    model_identifier: "SpringDamper",
    model_name: "SpringDamper",
    description: "A mass on a linear spring and damper driven by an input force (the \
        workspace's test model of the generic FMU suites)",
    author: "lunar_rover project",
    version: "0.1.0",
    generation_tool: "lunar_rover build.rs (model_description, quick-xml serde)",
    generation_date_fallback: "2025-01-01T00:00:00Z",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 2.0,
        step_size: 1e-3,
        tolerance: 1e-4,
    },
    log_categories: LOG_CATEGORIES,
    units: UNITS,
    enum_types: &[],
    variables: VARIABLES,
    state_magic: b"SPRDAMPR",
    co_simulation: CoSimulationCapabilities {
        variable_step_size: true,
        interpolate_inputs: false,
        max_output_derivative_order: 0,
        get_and_set_state: true,
        serialize_state: true,
        directional_derivative: false,
    },
    model_exchange: None,
};

/// `<LogCategories>`, in declaration order.
pub const LOG_CATEGORIES: &[LogCategory] =
    &super::shared::log_categories("Events: initialisation, resets");

/// `<UnitDefinitions>`.
#[rustfmt::skip]
pub const UNITS: &[Unit] = &[
    unit("s",     si(0, 0, 1, 0),  &[display("ms", 1000.0)]),
    unit("m",     si(0, 1, 0, 0),  &[display("mm", 1000.0)]),
    unit("kg",    si(1, 0, 0, 0),  &[]),
    unit("N",     si(1, 1, -2, 0), &[]),
    unit("N/m",   si(1, 0, -2, 0), &[]),
    unit("N.s/m", si(1, 0, -1, 0), &[]),
    unit("m/s",   si(0, 1, -1, 0), &[]),
];

/// `<ModelVariables>` in order; the 1-based position is the ModelStructure index.
#[rustfmt::skip]
pub const VARIABLES: &[Variable] = &[
    Variable::independent("time", "s", "Simulation time"),
    Variable::par_real("m", "kg", 1.0, "Mass").min(1e-2).max(1e4),
    Variable::par_real("k", "N/m", 100.0, "Spring stiffness").min(0.0).max(1e6),
    Variable::par_real("c", "N.s/m", 2.0, "Damping coefficient").min(0.0).max(1e6),
    Variable::par_real("x0", "m", 0.1, "Initial position (the spring's rest position is 0)").display("mm").min(-1e3).max(1e3),
    Variable::input_real("F", "N", 0.0, "Force on the mass, up").min(-1e6).max(1e6).field("f"),
    Variable::output_real("x", "m", "Position of the mass").display("mm").depends_on(&[]),
    Variable::output_real("v", "m/s", "Velocity of the mass").depends_on(&[]),
];
