//! The variable table of `RoadProfile`: the quarter car's distance-domain road (AR(1) or
//! harmonic, ISO 8608) as an FMU of its own, for system co-simulation: its height at the
//! distance travelled feeds the `q_ext` input of quarter cars (one per axle, each at its own
//! `x_offset`), so that every wheel of a vehicle rolls over the same road.

use super::shared::{PROFILE_METHOD, ROAD_CLASS, display, si, unit};
use crate::table::*;

/// The table.
pub const TABLE: ModelTable = ModelTable {
    model_identifier: "RoadProfile",
    model_name: "RoadProfile",
    description: "ISO 8608 random road profile in distance (the road of LunarRoverQuarterCar) \
        at the position of a wheel moving at the input speed",
    author: "lunar_rover project",
    version: "0.1.0",
    generation_tool: "lunar_rover build.rs (model_description, quick-xml serde)",
    generation_date_fallback: "2025-01-01T00:00:00Z",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 1e-3,
        tolerance: 1e-4,
    },
    log_categories: LOG_CATEGORIES,
    units: UNITS,
    enum_types: &[&PROFILE_METHOD, &ROAD_CLASS],
    variables: VARIABLES,
    state_magic: b"ROADSTAT",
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
    unit("s",   si(0, 0, 1, 0),  &[display("ms", 1000.0)]),
    unit("m",   si(0, 1, 0, 0),  &[display("mm", 1000.0)]),
    unit("m3",  si(0, 3, 0, 0),  &[]),
    unit("1",   si(0, 0, 0, 0),  &[]),
    unit("1/m", si(0, -1, 0, 0), &[]),
    unit("m/s", si(0, 1, -1, 0), &[display("km/h", 3.6)]),
];

/// `<ModelVariables>` in order; the 1-based position is the ModelStructure index.
#[rustfmt::skip]
pub const VARIABLES: &[Variable] = &[
    Variable::independent("time", "s", "Simulation time"),
    Variable::par_enum("road_method", "ProfileMethod", 1, "Road generator: ar1 or harmonic (the quarter car's road_method items in distance)"),
    Variable::par_enum("road_class", "RoadClass", 5, "ISO 8608 road class (default E)"),
    Variable::par_int("seed", 1, "Road random seed (the same seed gives the quarter car's road)"),
    Variable::par_real("Gd_n0", "m3", 4.096e-3, "Gd(n0) for road_class = custom").min(1e-9).max(1.0).field("gd_n0"),
    Variable::par_real("w", "1", 2.0, "PSD exponent for road_class = custom (2 unless road_method = harmonic)").min(0.5).max(4.0),
    Variable::par_real("dx_road", "m", 0.01, "Road grid spacing").display("mm").min(1e-3).max(1.0),
    Variable::par_real("n00", "1/m", 0.011, "Road lower cut-off spatial frequency, cycle/m (at most half the ISO 8608 reference 0.1)").min(1e-4).max(0.05),
    Variable::par_real("x_offset", "m", 0.0, "Position of the wheel on the road ahead of the reference point (negative behind it, e.g. minus the wheelbase for a rear wheel)").min(-1e4).max(1e4),
    Variable::input_real("v", "m/s", 2.7777777777777777, "Forward speed").display("km/h").min(0.0).max(30.0),
    Variable::output_real("X", "m", "Distance travelled by the reference point").depends_on(&[]).field("x"),
    Variable::output_real("q", "m", "Road height at the wheel, at X + x_offset").display("mm").depends_on(&[]),
    Variable::output_real("q_rate", "m/s", "Rate of change of q seen by the moving wheel, dq/dX * v").depends_on(&["v"]),
];
