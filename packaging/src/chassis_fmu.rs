//! `LunarRoverChassis.fmu`: the rover's body as an FMU of its own for the system
//! co-simulation with four corner FMUs ([`crate::component_fmu`] builds it). Its documentation
//! run is the DefaultExperiment with a step force under the front left corner.

use crate::component_fmu::Component;
use crate::doc;
use crate::vars::{SetValue, Setting};
use lunar_rover::model_description::Causality;
use lunar_rover::model_description::rover_chassis as md;

/// The step force of the documentation run under the front left corner, N (from t = 0).
pub const DOC_FORCE: f64 = 10.0;

/// The chassis as a component FMU.
pub fn component() -> Component {
    Component {
        table: &md::TABLE,
        guid: md::GUID,
        xml: md::MODEL_DESCRIPTION_XML,
        doc: doc::DocModel::rover_chassis(),
        settings: vec![Setting {
            name: "F_FL".to_string(),
            vr: md::vr::F_FL,
            causality: Causality::Input,
            value: SetValue::Real(DOC_FORCE),
        }],
        recorded: &[
            ("z_FL", md::vr::z_FL),
            ("z_FR", md::vr::z_FR),
            ("z_RL", md::vr::z_RL),
            ("z_RR", md::vr::z_RR),
            ("pitch", md::vr::pitch),
            ("roll", md::vr::roll),
            ("a_seat_L", md::vr::a_seat_L),
            ("a_seat_R", md::vr::a_seat_R),
            ("a_w_L", md::vr::a_w_L),
            ("a_w_R", md::vr::a_w_R),
        ],
        panels: &[
            (
                "attachment height, mm",
                &[
                    ("z_FL", "z_FL front left", 1e3),
                    ("z_FR", "z_FR front right", 1e3),
                    ("z_RL", "z_RL rear left", 1e3),
                    ("z_RR", "z_RR rear right", 1e3),
                ],
            ),
            (
                "angle, deg",
                &[
                    ("pitch", "pitch (nose down +)", DEG_PER_RAD),
                    ("roll", "roll (left up +)", DEG_PER_RAD),
                ],
            ),
            (
                "seat acceleration, m/s²",
                &[
                    ("a_seat_L", "a_seat_L left", 1.0),
                    ("a_seat_R", "a_seat_R right", 1.0),
                    ("a_w_L", "a_w_L weighted", 1.0),
                    ("a_w_R", "a_w_R weighted", 1.0),
                ],
            ),
        ],
        summary: &[
            ("a_w_rms_L", md::vr::a_w_rms_L, "m/s2"),
            ("a_w_rms_R", md::vr::a_w_rms_R, "m/s2"),
            ("vdv_L", md::vr::vdv_L, "m/s1.75"),
            ("mtvv_L", md::vr::mtvv_L, "m/s2"),
            ("pitch_peak", md::vr::pitch_peak, "rad"),
            ("roll_peak", md::vr::roll_peak, "rad"),
        ],
        run_title: "DefaultExperiment, F_FL = 10 N from t = 0",
    }
}

/// 180 / pi.
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
