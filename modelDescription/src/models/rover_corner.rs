//! The variable table of `LunarRoverCorner`: one corner of the rover as a part of a system of
//! FMUs, the quarter car's wheel, suspension and contact with the terrain under a chassis
//! attachment point whose motion is an input (force/displacement coupling: the chassis gives
//! the attachment point's height and velocity, the corner returns the suspension's force on
//! the chassis). The wheel, soil and road rows are the quarter car's ([`super::wheel`]).

use super::shared::{CORNER_ROAD_METHOD, ROAD_CLASS, display, si, unit};
use super::wheel::{CORNER_CONTACT_MODEL, LOAD_LAW, SOIL_PRESET, row};
use crate::table::*;

/// The table.
pub const TABLE: ModelTable = ModelTable {
    model_identifier: "LunarRoverCorner",
    model_name: "LunarRoverCorner",
    description: "One corner of a lunar rover for system co-simulation: the wheel on its \
        suspension and its contact with deformable soil (Bekker / Wong-Reece) over an ISO 8608 \
        road, under a chassis attachment point whose height and velocity are inputs; output \
        the suspension force on the chassis",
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
    enum_types: &[
        &CORNER_CONTACT_MODEL,
        &LOAD_LAW,
        &SOIL_PRESET,
        &CORNER_ROAD_METHOD,
        &ROAD_CLASS,
    ],
    variables: VARIABLES,
    state_magic: b"CORNERST",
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
    &super::shared::log_categories("Events: initialisation (static height and sinkage), resets");

use super::shared::DEG_PER_RAD;

/// `<UnitDefinitions>`.
#[rustfmt::skip]
pub const UNITS: &[Unit] = &[
    unit("s",         si(0, 0, 1, 0),   &[display("ms", 1000.0)]),
    unit("m",         si(0, 1, 0, 0),   &[display("mm", 1000.0)]),
    unit("kg",        si(1, 0, 0, 0),   &[]),
    unit("N/m",       si(1, 0, -2, 0),  &[]),
    unit("N.s/m",     si(1, 0, -1, 0),  &[]),
    unit("m/s2",      si(0, 1, -2, 0),  &[]),
    unit("N/m^(n+1)", None,             &[]),
    unit("N/m^(n+2)", None,             &[]),
    unit("1",         si(0, 0, 0, 0),   &[]),
    unit("Pa",        si(1, -1, -2, 0), &[display("kPa", 1e-3)]),
    unit("rad",       si(0, 0, 0, 1),   &[display("deg", DEG_PER_RAD)]),
    unit("m3",        si(0, 3, 0, 0),   &[]),
    unit("1/m",       si(0, -1, 0, 0),  &[]),
    unit("m/s",       si(0, 1, -1, 0),  &[display("km/h", 3.6)]),
    unit("N",         si(1, 1, -2, 0),  &[]),
];

/// `<ModelVariables>` in order; the 1-based position is the ModelStructure index.
#[rustfmt::skip]
pub const VARIABLES: &[Variable] = &[
    Variable::independent("time", "s", "Simulation time"),
    // The wheel and its suspension.
    row::R,
    row::B,
    Variable::par_real("m1", "kg", 150.0, "Static share of the sprung mass this corner carries (the chassis' M/4 with the centre of gravity at the middle)").min(0.01).max(1e6),
    row::M2,
    Variable::par_real("k", "N/m", 6260.0, "Suspension stiffness").min(1.0).max(1e8),
    Variable::par_real("c", "N.s/m", 5753.0, "Suspension damping").min(0.0).max(1e7),
    row::G,
    // The contact and the soil.
    Variable::par_enum("contact_model", "CornerContactModel", 2, "Contact model: rigid or soil (default soil)"),
    row::LOAD_LAW,
    row::SOIL_PRESET,
    row::KC,
    row::KPHI,
    row::N,
    row::COHESION,
    row::PHI,
    row::SHEAR_K,
    row::C1,
    row::C2,
    row::C_S,
    row::KT,
    row::ZETA_T,
    // The road and where the wheel is on it.
    Variable::par_enum("road_method", "CornerRoadMethod", 1, "Road: ar1 or harmonic in distance (the quarter car's road for the same seed), or external (the input q_ext)"),
    Variable::par_enum("road_class", "RoadClass", 3, "ISO 8608 road class (default C)"),
    row::SEED,
    Variable::par_int("track", 0, "Track the wheel rolls on: 0 left (the road of seed), 1 right (the road of seed + 1000003, independent of the left)"),
    Variable::par_real("X0", "m", 0.0, "Start position of the vehicle's reference point (the front axle) along the road").min(-1e4).max(1e4).field("x0"),
    Variable::par_real("x_offset", "m", 0.0, "Position of this wheel from the vehicle's reference point, forward positive (0 front, minus the wheelbase rear)").min(-100.0).max(100.0),
    row::GD_N0,
    row::W,
    row::DX_ROAD,
    row::N00,
    Variable::par_real("h_max", "s", 1e-4, "Maximum internal integration step (classical RK4)").display("ms").min(1e-6).max(0.01),
    // The coupling and the drive.
    Variable::input_real("z_a", "m", 0.0, "Height of the suspension's attachment point on the chassis, deviation from static (the chassis' z_xx)").display("mm").min(-10.0).max(10.0),
    Variable::input_real("v_a", "m/s", 0.0, "Vertical velocity of the attachment point (the chassis' v_xx)").min(-100.0).max(100.0),
    row::V,
    row::Q_EXT,
    row::S,
    Variable::output_real("F", "N", "Force of the suspension on the chassis at the attachment point, up, deviation from static (the chassis' F_xx)").depends_on(&["z_a", "v_a"]).field("f"),
    Variable::output_real("y2", "m", "Wheel-centre height").display("mm").depends_on(&[]),
    Variable::output_real("v2", "m/s", "Wheel vertical velocity").depends_on(&[]),
    Variable::output_real("a2", "m/s2", "Wheel vertical acceleration").depends_on(&["z_a", "v_a", "v", "q_ext", "s"]),
    Variable::output_real("d", "m", "Suspension deflection from static (attachment point minus wheel)").display("mm").depends_on(&["z_a"]),
    Variable::output_real("X", "m", "Position of the wheel along its track: X0 + x_offset + distance travelled").depends_on(&[]).field("x"),
    Variable::output_real("q", "m", "Road height under the wheel centre").display("mm").depends_on(&["q_ext"]),
    Variable::output_real("z", "m", "Sinkage (contact penetration; negative when airborne)").display("mm").depends_on(&["q_ext"]),
    Variable::output_real("Fz", "N", "Vertical contact force").min(0.0).depends_on(&["v", "q_ext", "s"]).field("fz"),
    Variable::output_real("Rc", "N", "Compaction / motion resistance").depends_on(&["q_ext"]).field("rc"),
    Variable::output_bool("in_contact", "Wheel in contact").depends_on(&["v", "q_ext", "s"]),
    Variable::output_real("dlc", "1", "Dynamic load coefficient std(Fz)/((m1+m2) g) since the start").min(0.0).depends_on(&[]),
    Variable::output_real("d_rms", "m", "RMS suspension deflection since the start").display("mm").min(0.0).depends_on(&[]),
    Variable::output_real("d_peak", "m", "Peak |d| since the start").display("mm").min(0.0).depends_on(&[]),
    Variable::output_real("airborne_fraction", "1", "Fraction of time airborne since the start").min(0.0).max(1.0).depends_on(&[]),
    Variable::output_real("z_rms", "m", "RMS sinkage (positive part) since the start").display("mm").min(0.0).depends_on(&[]),
    Variable::output_real("z_peak", "m", "Peak sinkage since the start").display("mm").depends_on(&[]),
    Variable::calc_real("F_static", "N", "Static force of the suspension on the chassis, m1*g (F is the deviation from it)").field("f_static"),
    Variable::calc_real("z0", "m", "Static sinkage").display("mm"),
    Variable::calc_real("y2_static", "m", "Static wheel-centre height").display("mm"),
];
