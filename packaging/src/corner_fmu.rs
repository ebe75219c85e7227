//! `LunarRoverCorner.fmu`: one corner of the rover for system co-simulation
//! ([`crate::component_fmu`] builds it).

use crate::component_fmu::Component;
use crate::doc;
use lunar_rover::model_description::rover_corner as md;

/// The corner as a component FMU: its documentation run is the DefaultExperiment with the
/// default parameters and the attachment point held at its static height (the corner of a
/// chassis that does not move), on the class C road at 10 km/h.
pub fn component() -> Component {
    Component {
        table: &md::TABLE,
        guid: md::GUID,
        xml: md::MODEL_DESCRIPTION_XML,
        doc: doc::DocModel::rover_corner(),
        settings: Vec::new(),
        recorded: &[
            ("F", md::vr::F),
            ("Fz", md::vr::Fz),
            ("y2", md::vr::y2),
            ("q", md::vr::q),
            ("d", md::vr::d),
        ],
        panels: &[
            (
                "height, mm",
                &[("y2", "y2 wheel centre", 1e3), ("q", "q road", 1e3)],
            ),
            (
                "force, N",
                &[("F", "F on the chassis", 1.0), ("Fz", "Fz contact", 1.0)],
            ),
        ],
        summary: &[
            ("dlc", md::vr::dlc, "1"),
            ("d_rms", md::vr::d_rms, "m"),
            ("z_peak", md::vr::z_peak, "m"),
            ("airborne_fraction", md::vr::airborne_fraction, "1"),
        ],
        run_title: "DefaultExperiment, attachment point held at static",
    }
}
