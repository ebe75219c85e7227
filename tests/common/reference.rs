//! The physics core driven directly, with the same communication steps as an FMU run, to
//! compare against.

use lunar_rover::{ContactModel, Inputs, Params, QuarterCarRun};

use super::run::Trace;

/// The FMU enumeration item name and the core's contact model, for every contact model.
pub const CONTACT_MODELS: [(&str, ContactModel); 3] = [
    ("rigid", ContactModel::Rigid),
    ("soil", ContactModel::Soil),
    ("soil_hysteretic", ContactModel::SoilHysteretic),
];

/// Default parameters with the contact model `contact`.
pub fn params_with(contact: ContactModel) -> Params {
    Params {
        contact_model: contact,
        ..Params::default()
    }
}

/// Runs the core from `steps[0].0` (or 0) over `steps` (communication point, step size), s,
/// recording `names` at the start and after every step.
pub fn core_trace(params: &Params, inputs: Inputs, steps: &[(f64, f64)], names: &[&str]) -> Trace {
    let t0 = steps.first().map_or(0.0, |s| s.0);
    let mut sim =
        QuarterCarRun::start(&params.quarter_car().expect("valid parameters"), inputs, t0)
            .unwrap_or_else(|e| panic!("QuarterCarRun::start: {e:?}"));
    let mut trace = Trace::new(names);
    trace.push(t0, record(&sim, names));
    for &(t, h) in steps {
        sim.advance(t, h)
            .unwrap_or_else(|e| panic!("QuarterCarRun::advance({t}, {h}): {e:?}"));
        trace.push(t + h, record(&sim, names));
    }
    trace
}

fn record(sim: &QuarterCarRun, names: &[&str]) -> Vec<f64> {
    let out = sim.outputs();
    names
        .iter()
        .map(|n| {
            out.get(n)
                .unwrap_or_else(|| panic!("the core has no output {n:?}"))
        })
        .collect()
}
