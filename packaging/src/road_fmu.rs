//! `RoadProfile.fmu`, the workspace's second FMU: the quarter car's road as a source for
//! system co-simulation ([`crate::component_fmu`] builds it).

use crate::component_fmu::Component;
use crate::doc;
use lunar_rover::model_description::road_profile as md;

/// The road profile as a component FMU: its documentation run is the DefaultExperiment with
/// the default parameters.
pub fn component() -> Component {
    Component {
        table: &md::TABLE,
        guid: md::GUID,
        xml: md::MODEL_DESCRIPTION_XML,
        doc: doc::DocModel::road_profile(),
        settings: Vec::new(),
        recorded: &[
            ("X", md::vr::X),
            ("q", md::vr::q),
            ("q_rate", md::vr::q_rate),
        ],
        panels: &[
            ("road height, mm", &[("q", "q at the wheel", 1e3)]),
            ("rate, m/s", &[("q_rate", "q_rate = dq/dX v", 1.0)]),
        ],
        summary: &[("X", md::vr::X, "m")],
        run_title: "DefaultExperiment with default parameters",
    }
}
