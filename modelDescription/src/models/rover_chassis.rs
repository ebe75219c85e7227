//! The variable table of `LunarRoverChassis`: the rover's body as a rigid body in heave, pitch
//! and roll, an FMU of its own for the system co-simulation of one chassis and four corner FMUs.
//! Its inputs are the four suspension forces on the body, its outputs the heights and
//! velocities of the four attachment points (states: no input reaches them directly, so the
//! corners' direct feedthrough closes no algebraic loop), the body's motion and the crew's ride
//! (ISO 2631-1). Every quantity is a deviation from static equilibrium; signs are ISO 8855's
//! (pitch positive nose down, roll positive left side up).
//!
//! The defaults are the Apollo LRV-class body of `lunar_rover::rover::body` (`Body::default()`,
//! `LRV_SEATS`): the table is `const`, so they are written here as numbers, and a unit test of
//! the chassis model checks that they are the same.

use super::shared::{DEG_PER_RAD, display, si, unit};
use crate::table::*;

/// The table.
pub const TABLE: ModelTable = ModelTable {
    model_identifier: "LunarRoverChassis",
    model_name: "LunarRoverChassis",
    description: "Chassis of a lunar rover (Apollo LRV class) as a rigid body in heave, pitch and \
        roll under the four suspension forces of its corners, with the crew's ISO 2631-1 ride",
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
    state_magic: b"CHASSTAT",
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
    unit("s",       si(0, 0, 1, 0),  &[display("ms", 1000.0)]),
    unit("m",       si(0, 1, 0, 0),  &[display("mm", 1000.0)]),
    unit("kg",      si(1, 0, 0, 0),  &[]),
    unit("kg.m2",   si(1, 2, 0, 0),  &[]),
    unit("N",       si(1, 1, -2, 0), &[]),
    unit("N/m",     si(1, 0, -2, 0), &[]),
    unit("N.s/m",   si(1, 0, -1, 0), &[]),
    unit("m/s",     si(0, 1, -1, 0), &[]),
    unit("m/s2",    si(0, 1, -2, 0), &[]),
    unit("m/s1.75", None,            &[]),
    unit("rad",     si(0, 0, 0, 1),  &[display("deg", DEG_PER_RAD)]),
    unit("rad/s",   si(0, 0, -1, 1), &[display("deg/s", DEG_PER_RAD)]),
    unit("rad/s2",  si(0, 0, -2, 1), &[]),
];

/// The four suspension forces: what every acceleration of the body depends on directly.
const FORCES: &[&str] = &["F_FL", "F_FR", "F_RL", "F_RR"];

/// `<ModelVariables>` in order; the 1-based position is the ModelStructure index.
#[rustfmt::skip]
pub const VARIABLES: &[Variable] = &[
    Variable::independent("time", "s", "Simulation time"),
    // parameters (the Apollo LRV-class body of lunar_rover::rover::body)
    Variable::par_real("M", "kg", 600.0, "Sprung (body) mass, kg: the loaded LRV (650-700 kg with two crew) less four 15 kg wheels").min(1.0).max(1e5).field("m"),
    Variable::par_real("I_pitch", "kg.m2", 300.0, "Pitch moment of inertia about the centre of gravity, kg.m2 (an estimate: no published value)").min(0.1).max(1e6).field("i_pitch"),
    Variable::par_real("I_roll", "kg.m2", 85.0, "Roll moment of inertia about the centre of gravity, kg.m2 (an estimate: no published value)").min(0.1).max(1e6).field("i_roll"),
    Variable::par_real("wheelbase", "m", 2.29, "Wheelbase, m (LRV: 7.5 ft); the axles at +-wheelbase/2 from the centre of gravity").min(0.1).max(20.0),
    Variable::par_real("track", "m", 1.83, "Track, wheel centre to wheel centre, m (LRV: 6 ft); the sides at +-track/2").min(0.1).max(20.0),
    Variable::par_real("x_seat", "m", -0.15, "Crew seat position from the centre of gravity, forward positive, m (an estimate; |x_seat| <= wheelbase/2)").min(-10.0).max(10.0),
    Variable::par_real("y_seat", "m", 0.33, "Crew seat half spacing, m: left seat at +y_seat, right seat at -y_seat (an estimate; y_seat <= track/2)").min(0.0).max(10.0),
    Variable::par_real("k_coupling", "N/m", 6260.0, "Stiffness of the force prediction over a step, N/m (the corners' suspension stiffness k; 0 holds the input forces)").min(0.0).max(1e8),
    Variable::par_real("c_coupling", "N.s/m", 5753.0, "Damping of the force prediction over a step, N.s/m (the corners' suspension damping c; 0 holds the input forces)").min(0.0).max(1e7),
    Variable::par_real("h_max", "s", 1e-4, "Maximum internal integration step (RK4), s").display("ms").min(1e-6).max(0.01),
    Variable::par_real("rms_window", "s", 1.0, "Running-RMS window of the MTVV, s").min(0.01).max(100.0),
    // inputs
    Variable::input_real("F_FL", "N", 0.0, "Suspension force of the front left corner on the body at its attachment point, N, up, deviation from static").min(-1e7).max(1e7).field("f_fl"),
    Variable::input_real("F_FR", "N", 0.0, "Suspension force of the front right corner on the body, N, up, deviation from static").min(-1e7).max(1e7).field("f_fr"),
    Variable::input_real("F_RL", "N", 0.0, "Suspension force of the rear left corner on the body, N, up, deviation from static").min(-1e7).max(1e7).field("f_rl"),
    Variable::input_real("F_RR", "N", 0.0, "Suspension force of the rear right corner on the body, N, up, deviation from static").min(-1e7).max(1e7).field("f_rr"),
    // outputs: the attachment points (states, no input dependency)
    Variable::output_real("z_FL", "m", "Height of the front left attachment point, deviation from static").display("mm").depends_on(&[]).field("z_fl"),
    Variable::output_real("v_FL", "m/s", "Vertical velocity of the front left attachment point").depends_on(&[]).field("v_fl"),
    Variable::output_real("z_FR", "m", "Height of the front right attachment point, deviation from static").display("mm").depends_on(&[]).field("z_fr"),
    Variable::output_real("v_FR", "m/s", "Vertical velocity of the front right attachment point").depends_on(&[]).field("v_fr"),
    Variable::output_real("z_RL", "m", "Height of the rear left attachment point, deviation from static").display("mm").depends_on(&[]).field("z_rl"),
    Variable::output_real("v_RL", "m/s", "Vertical velocity of the rear left attachment point").depends_on(&[]).field("v_rl"),
    Variable::output_real("z_RR", "m", "Height of the rear right attachment point, deviation from static").display("mm").depends_on(&[]).field("z_rr"),
    Variable::output_real("v_RR", "m/s", "Vertical velocity of the rear right attachment point").depends_on(&[]).field("v_rr"),
    // the body
    Variable::output_real("heave", "m", "Heave of the centre of gravity, up, deviation from static").display("mm").depends_on(&[]),
    Variable::output_real("pitch", "rad", "Pitch angle, positive nose down (ISO 8855)").display("deg").depends_on(&[]),
    Variable::output_real("roll", "rad", "Roll angle, positive left side up (ISO 8855)").display("deg").depends_on(&[]),
    Variable::output_real("heave_rate", "m/s", "Heave velocity").depends_on(&[]),
    Variable::output_real("pitch_rate", "rad/s", "Pitch rate").display("deg/s").depends_on(&[]),
    Variable::output_real("roll_rate", "rad/s", "Roll rate").display("deg/s").depends_on(&[]),
    Variable::output_real("a_heave", "m/s2", "Heave acceleration under the current input forces").depends_on(FORCES),
    Variable::output_real("a_pitch", "rad/s2", "Pitch acceleration under the current input forces").depends_on(FORCES),
    Variable::output_real("a_roll", "rad/s2", "Roll acceleration under the current input forces").depends_on(FORCES),
    // the crew's ride
    Variable::output_real("a_seat_L", "m/s2", "Vertical acceleration at the left seat (x_seat, +y_seat)").depends_on(FORCES).field("a_seat_l"),
    Variable::output_real("a_seat_R", "m/s2", "Vertical acceleration at the right seat (x_seat, -y_seat)").depends_on(FORCES).field("a_seat_r"),
    Variable::output_real("a_w_L", "m/s2", "ISO 2631-1 Wk-weighted acceleration at the left seat").depends_on(&[]).field("a_w_l"),
    Variable::output_real("a_w_R", "m/s2", "ISO 2631-1 Wk-weighted acceleration at the right seat").depends_on(&[]).field("a_w_r"),
    Variable::output_real("a_w_rms_L", "m/s2", "Weighted RMS at the left seat since the start").min(0.0).depends_on(&[]).field("a_w_rms_l"),
    Variable::output_real("a_w_rms_R", "m/s2", "Weighted RMS at the right seat since the start").min(0.0).depends_on(&[]).field("a_w_rms_r"),
    Variable::output_real("vdv_L", "m/s1.75", "Vibration dose value at the left seat").min(0.0).depends_on(&[]).field("vdv_l"),
    Variable::output_real("vdv_R", "m/s1.75", "Vibration dose value at the right seat").min(0.0).depends_on(&[]).field("vdv_r"),
    Variable::output_real("mtvv_L", "m/s2", "Maximum transient vibration value at the left seat (running RMS over rms_window)").min(0.0).depends_on(&[]).field("mtvv_l"),
    Variable::output_real("mtvv_R", "m/s2", "Maximum transient vibration value at the right seat (running RMS over rms_window)").min(0.0).depends_on(&[]).field("mtvv_r"),
    Variable::output_real("pitch_rms", "rad", "RMS pitch angle since the start").display("deg").min(0.0).depends_on(&[]),
    Variable::output_real("roll_rms", "rad", "RMS roll angle since the start").display("deg").min(0.0).depends_on(&[]),
    Variable::output_real("pitch_peak", "rad", "Peak |pitch| since the start").display("deg").min(0.0).depends_on(&[]),
    Variable::output_real("roll_peak", "rad", "Peak |roll| since the start").display("deg").min(0.0).depends_on(&[]),
];
