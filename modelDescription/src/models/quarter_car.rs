//! The variable table of `LunarRoverQuarterCar`: every variable declared once. From this table
//! `build.rs` of the `lunar_rover` crate writes `modelDescription.xml`, its GUID, the value
//! references and the Rust bindings (`Params`, `Inputs`, `Outputs`, `Calculated` and the
//! enumerations, their defaults, declared-range checks and FMI accessors). Value references are
//! never written here: each base type is numbered in table order (Enumeration shares the
//! Integer space), so `time` is Real 0.

use super::shared::{ROAD_CLASS, ROAD_METHOD};
use super::wheel::{self, CONTACT_MODEL, LOAD_LAW, SOIL_PRESET};
use crate::table::*;

/// The table.
pub const TABLE: ModelTable = ModelTable {
    model_identifier: "LunarRoverQuarterCar",
    model_name: "LunarRoverQuarterCar",
    description: "Quarter-car model of a lunar rover wheel on deformable soil (Bekker / \
        Wong-Reece terramechanics) driven over an ISO 8608 road",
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
        &CONTACT_MODEL,
        &LOAD_LAW,
        &ROAD_METHOD,
        &ROAD_CLASS,
        &SOIL_PRESET,
    ],
    variables: VARIABLES,
    state_magic: b"LRQCSTAT",
    co_simulation: CoSimulationCapabilities {
        variable_step_size: true,
        interpolate_inputs: true,
        max_output_derivative_order: 1,
        get_and_set_state: true,
        serialize_state: true,
        directional_derivative: true,
    },
    model_exchange: Some(ModelExchangeCapabilities {
        event_indicators: 3,
        completed_integrator_step_not_needed: false,
        get_and_set_state: true,
        serialize_state: true,
        directional_derivative: true,
    }),
};

/// `<LogCategories>`, in declaration order.
pub const LOG_CATEGORIES: &[LogCategory] = &super::shared::log_categories(
    "Events: initialisation results (static sinkage, modes), tuning of k and c, resets",
);

use super::shared::{DEG_PER_RAD, display, si, unit};

/// `<UnitDefinitions>`: every unit used by `VARIABLES`, with its SI decomposition
/// (exponents of kg, m, s, rad) and display units.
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
    unit("Pa/m",      si(1, -2, -2, 0), &[]),
    unit("m3",        si(0, 3, 0, 0),   &[]),
    unit("1/m",       si(0, -1, 0, 0),  &[]),
    unit("m/s",       si(0, 1, -1, 0),  &[display("km/h", 3.6)]),
    unit("N",         si(1, 1, -2, 0),  &[]),
    unit("N.m",       si(1, 2, -2, 0),  &[]),
    unit("m/s1.75",   None,             &[]),
    unit("Hz",        si(0, 0, -1, 0),  &[]),
    unit("1/s",       si(0, 0, -1, 0),  &[]),
    unit("m2",        si(0, 2, 0, 0),   &[]),
    unit("m2/s3",     si(0, 2, -3, 0),  &[]),
    unit("m2/s4",     si(0, 2, -4, 0),  &[]),
    unit("m4/s7",     si(0, 4, -7, 0),  &[]),
    unit("m4/s8",     si(0, 4, -8, 0),  &[]),
    unit("N.s",       si(1, 1, -1, 0),  &[]),
    unit("N2",        si(2, 2, -4, 0),  &[]),
    unit("N2.s",      si(2, 2, -3, 0),  &[]),
    unit("m2.s",      si(0, 2, 1, 0),   &[]),
];

/// `<ModelVariables>` in order; the 1-based position is the ModelStructure index.
#[rustfmt::skip]
pub const VARIABLES: &[Variable] = &[
    // independent
    Variable::independent("time", "s", "Simulation time"),
    // parameters
    wheel::row::R,
    wheel::row::B,
    Variable::par_real("m1", "kg", 150.0, "Sprung mass (one corner)").min(0.01).max(1e6),
    wheel::row::M2,
    Variable::par_real("k", "N/m", 6260.0, "Suspension stiffness").min(1.0).max(1e8).tunable(),
    Variable::par_real("c", "N.s/m", 5753.0, "Suspension damping").min(0.0).max(1e7).tunable(),
    wheel::row::G,
    wheel::row::CONTACT_MODEL,
    wheel::row::LOAD_LAW,
    wheel::row::SOIL_PRESET,
    wheel::row::KC,
    wheel::row::KPHI,
    wheel::row::N,
    wheel::row::COHESION,
    wheel::row::PHI,
    wheel::row::SHEAR_K,
    wheel::row::C1,
    wheel::row::C2,
    Variable::par_real("K_e", "Pa/m", 2e8, "Elastic unloading stiffness of the hysteretic soil").min(1e3).max(1e12).field("k_e"),
    wheel::row::C_S,
    wheel::row::KT,
    wheel::row::ZETA_T,
    Variable::par_enum("road_method", "RoadMethod", 1, "Road generator (default ar1)"),
    wheel::row::ROAD_CLASS,
    wheel::row::SEED,
    wheel::row::X_START,
    wheel::row::GD_N0,
    wheel::row::W,
    wheel::row::DX_ROAD,
    wheel::row::N00,
    Variable::par_real("dx_soil", "m", 0.005, "Hysteretic soil node spacing, at most r/4").display("mm").min(1e-4).max(1.25),
    Variable::par_real("h_max", "s", 1e-3, "Maximum internal integration step").display("ms").min(1e-6).max(0.01),
    Variable::par_real("rms_window", "s", 1.0, "Running-RMS window (MTVV)").min(0.01).max(100.0),
    // inputs
    wheel::row::V,
    wheel::row::Q_EXT,
    Variable::input_real("F_ext", "N", 0.0, "External vertical force on the sprung mass (positive up)").min(-1e9).max(1e9).field("f_ext"),
    wheel::row::S,
    // outputs (dependencies: the continuous states and inputs each depends on directly)
    Variable::output_real("y1", "m", "Sprung-mass position (absolute, up)").display("mm").depends_on(&["y1"]),
    Variable::output_real("y2", "m", "Wheel-centre position").display("mm").depends_on(&["y2"]),
    Variable::output_real("v1", "m/s", "Sprung-mass velocity").depends_on(&["v1"]),
    Variable::output_real("v2", "m/s", "Wheel velocity").depends_on(&["v2"]),
    Variable::output_real("a1", "m/s2", "Sprung-mass acceleration").depends_on(A1),
    Variable::output_real("a2", "m/s2", "Wheel acceleration").depends_on(A2),
    Variable::output_real("d", "m", "Suspension deflection from static").display("mm").depends_on(&["y1", "y2"]),
    Variable::output_real("X", "m", "Position along the road: X0 plus the distance travelled").depends_on(&["X"]).field("x"),
    Variable::output_real("q", "m", "Road height under the wheel centre").display("mm").depends_on(&["X", "q_ext"]),
    Variable::output_real("z", "m", "Sinkage (contact penetration; negative when airborne)").display("mm").depends_on(ROAD_GAP),
    Variable::output_real("Fz", "N", "Vertical contact force").min(0.0).depends_on(CONTACT).field("fz"),
    Variable::output_real("Rc", "N", "Compaction / motion resistance").depends_on(ROAD_GAP).field("rc"),
    Variable::output_real("DP", "N", "Drawbar pull (wong_reece_quadrature; 0 otherwise)").depends_on(&["y2", "X", "q_ext", "s"]).field("dp"),
    Variable::output_real("T", "N.m", "Driving torque (wong_reece_quadrature; 0 otherwise)").depends_on(&["y2", "X", "q_ext", "s"]).field("torque"),
    Variable::output_bool("in_contact", "Wheel in contact").depends_on(CONTACT),
    Variable::output_real("a_w", "m/s2", "Wk-weighted sprung acceleration").depends_on(WK_OUT),
    Variable::output_real("a_w_rms", "m/s2", "Weighted RMS since start").min(0.0).depends_on(&["int_aw2"]),
    Variable::output_real("a_w_running_rms", "m/s2", "Running RMS over rms_window").min(0.0).depends_on(&[]),
    Variable::output_real("mtvv", "m/s2", "Maximum transient vibration value").min(0.0).depends_on(&[]),
    Variable::output_real("vdv", "m/s1.75", "Vibration dose value").min(0.0).depends_on(&["int_aw4"]),
    Variable::output_real("crest_factor", "1", "Peak |a_w| / a_w_rms").min(0.0).depends_on(&["int_aw2"]),
    Variable::output_real("a_rms", "m/s2", "Unweighted RMS of a1").min(0.0).depends_on(&["int_a2"]),
    Variable::output_real("dlc", "1", "Dynamic load coefficient std(Fz)/((m1+m2) g)").min(0.0).depends_on(&["int_Fz", "int_Fz2"]),
    Variable::output_real("d_rms", "m", "RMS suspension deflection").display("mm").min(0.0).depends_on(&["int_d2"]),
    Variable::output_real("d_peak", "m", "Peak |d|").display("mm").min(0.0).depends_on(&[]),
    Variable::output_real("airborne_fraction", "1", "Fraction of time airborne").min(0.0).max(1.0).depends_on(&["t_air"]),
    Variable::output_real("z_rms", "m", "RMS sinkage (positive part)").display("mm").min(0.0).depends_on(&["int_z2"]),
    Variable::output_real("z_peak", "m", "Peak sinkage").display("mm").depends_on(&[]),
    // calculated parameters
    Variable::calc_real("ks", "N/m^(n+2)", "Equivalent sinkage modulus kc/b + kphi"),
    Variable::calc_real("ct", "N.s/m", "Rigid-road contact damping").min(0.0),
    Variable::calc_real("z0", "m", "Static sinkage").display("mm"),
    Variable::calc_real("k_soil", "N/m", "Linearised contact stiffness at static equilibrium"),
    Variable::calc_real("f_mode1", "Hz", "Natural frequency of the lower linearised mode").min(0.0)
        .tunable(),
    Variable::calc_real("f_mode2", "Hz", "Natural frequency of the upper linearised mode").min(0.0)
        .tunable(),
    Variable::calc_real("zeta_mode1", "1", "Damping ratio of the lower linearised mode")
        .tunable(),
    Variable::calc_real("zeta_mode2", "1", "Damping ratio of the upper linearised mode")
        .tunable(),
    Variable::calc_real("eig1_re", "1/s", "Real part of eigenvalue 1 of the linearised system")
        .tunable(),
    Variable::calc_real("eig2_re", "1/s", "Real part of eigenvalue 2 of the linearised system")
        .tunable(),
    Variable::calc_real("eig3_re", "1/s", "Real part of eigenvalue 3 of the linearised system")
        .tunable(),
    Variable::calc_real("eig4_re", "1/s", "Real part of eigenvalue 4 of the linearised system")
        .tunable(),
    Variable::calc_real("eig1_im", "1/s", "Imaginary part of eigenvalue 1 of the linearised system")
        .tunable(),
    Variable::calc_real("eig2_im", "1/s", "Imaginary part of eigenvalue 2 of the linearised system")
        .tunable(),
    Variable::calc_real("eig3_im", "1/s", "Imaginary part of eigenvalue 3 of the linearised system")
        .tunable(),
    Variable::calc_real("eig4_im", "1/s", "Imaginary part of eigenvalue 4 of the linearised system")
        .tunable(),
    // Model Exchange: the continuous states that are no outputs (y1, v1, y2, v2 and X are), in
    // the order of the state vector of src/dynamics.rs after X
    Variable::state("wk1", None, "Wk filter state 1 (ISO 2631-1 weighting of a1)"),
    Variable::state("wk2", None, "Wk filter state 2"),
    Variable::state("wk3", None, "Wk filter state 3"),
    Variable::state("wk4", None, "Wk filter state 4"),
    Variable::state("wk5", None, "Wk filter state 5"),
    Variable::state("wk6", None, "Wk filter state 6"),
    Variable::state("wk7", None, "Wk filter state 7"),
    Variable::state("wk8", None, "Wk filter state 8"),
    Variable::state("int_aw2", Some("m2/s3"), "Integral of a_w^2 since the start"),
    Variable::state("int_aw4", Some("m4/s7"), "Integral of a_w^4 since the start"),
    Variable::state("int_a2", Some("m2/s3"), "Integral of a1^2 since the start"),
    Variable::state("int_Fz", Some("N.s"), "Integral of Fz since the start"),
    Variable::state("int_Fz2", Some("N2.s"), "Integral of Fz^2 since the start"),
    Variable::state("int_d2", Some("m2.s"), "Integral of d^2 since the start"),
    Variable::state("int_z2", Some("m2.s"), "Integral of the positive sinkage squared since the start"),
    Variable::state("t_air", Some("s"), "Time spent airborne since the start"),
    // Model Exchange: the state derivatives, in state order (the order of the state vector)
    Variable::derivative("der(y1)", "y1", Some("m/s"), "Time derivative of y1").depends_on(&["v1"]),
    Variable::derivative("der(v1)", "v1", Some("m/s2"), "Time derivative of v1").depends_on(A1),
    Variable::derivative("der(y2)", "y2", Some("m/s"), "Time derivative of y2").depends_on(&["v2"]),
    Variable::derivative("der(v2)", "v2", Some("m/s2"), "Time derivative of v2").depends_on(A2),
    Variable::derivative("der(X)", "X", Some("m/s"), "Time derivative of X").depends_on(&["v"]),
    Variable::derivative("der(wk1)", "wk1", None, "Time derivative of wk1").depends_on(&["wk2"]),
    Variable::derivative("der(wk2)", "wk2", None, "Time derivative of wk2").depends_on(&["y1", "v1", "y2", "v2", "F_ext", "wk1", "wk2"]),
    Variable::derivative("der(wk3)", "wk3", None, "Time derivative of wk3").depends_on(&["wk4"]),
    Variable::derivative("der(wk4)", "wk4", None, "Time derivative of wk4").depends_on(&["y1", "v1", "y2", "v2", "F_ext", "wk1", "wk2", "wk3", "wk4"]),
    Variable::derivative("der(wk5)", "wk5", None, "Time derivative of wk5").depends_on(&["wk6"]),
    Variable::derivative("der(wk6)", "wk6", None, "Time derivative of wk6").depends_on(&["wk3", "wk5", "wk6"]),
    Variable::derivative("der(wk7)", "wk7", None, "Time derivative of wk7").depends_on(&["wk8"]),
    Variable::derivative("der(wk8)", "wk8", None, "Time derivative of wk8").depends_on(WK_OUT),
    Variable::derivative("der(int_aw2)", "int_aw2", Some("m2/s4"), "Time derivative of int_aw2: a_w^2").depends_on(WK_OUT),
    Variable::derivative("der(int_aw4)", "int_aw4", Some("m4/s8"), "Time derivative of int_aw4: a_w^4").depends_on(WK_OUT),
    Variable::derivative("der(int_a2)", "int_a2", Some("m2/s4"), "Time derivative of int_a2: a1^2").depends_on(A1),
    Variable::derivative("der(int_Fz)", "int_Fz", Some("N"), "Time derivative of int_Fz: Fz").depends_on(CONTACT),
    Variable::derivative("der(int_Fz2)", "int_Fz2", Some("N2"), "Time derivative of int_Fz2: Fz^2").depends_on(CONTACT),
    Variable::derivative("der(int_d2)", "int_d2", Some("m2"), "Time derivative of int_d2: d^2").depends_on(&["y1", "y2"]),
    Variable::derivative("der(int_z2)", "int_z2", Some("m2"), "Time derivative of int_z2: max(z, 0)^2").depends_on(ROAD_GAP),
    Variable::derivative("der(t_air)", "t_air", Some("1"), "Time derivative of t_air: 1 airborne, else 0 (piecewise constant)").depends_on(&[]),
];

/// Dependencies of a1 (and of der(v1), der(int_a2)): the suspension states and the external
/// force.
const A1: &[&str] = &["y1", "v1", "y2", "v2", "F_ext"];
/// Dependencies of a2 (and of der(v2)): the suspension states, the road position and every
/// input of the contact.
const A2: &[&str] = &["y1", "v1", "y2", "v2", "X", "v", "q_ext", "s"];
/// Dependencies of the contact force (Fz, in_contact, der(int_Fz), der(int_Fz2)).
const CONTACT: &[&str] = &["y2", "v2", "X", "v", "q_ext", "s"];
/// Dependencies of the gap between wheel and road (z, Rc, der(int_z2)).
const ROAD_GAP: &[&str] = &["y2", "X", "q_ext"];
/// Dependencies of the Wk filter's output a_w: its last four states.
const WK_OUT: &[&str] = &["wk5", "wk6", "wk7", "wk8"];
