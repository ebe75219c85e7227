//! The DefaultExperiment through the Model Exchange interface of the packaged binary, for the
//! documentation: the importer's Model Exchange master (`fmi2_importer::me_master`: classical
//! RK4 on a fixed grid of `STEP`, a step that changes the sign of an event indicator cut back
//! by bisection to its first change, the event iteration there, then the rest of the step),
//! recording y1 at every communication point for the comparison with the Co-Simulation run of
//! the same binary.

use fmi2_importer::me_master::{
    EventKind, Experiment, Grid, MeMaster, Method, Stepping, result_ok, status_ok,
};
use fmi2_importer::{FmuLibrary, Instance};

/// The master's fixed step, s (the largest that divides the communication step into whole
/// steps, when the communication step is longer).
pub const STEP: f64 = 1e-4;
/// Width to which a sign change of an event indicator is located, s.
const EVENT_WIDTH: f64 = 1e-10;

/// The Model Exchange run: y1 at `start + k*step` s, k = 0 .. (stop - start)/step, and the
/// number of located events.
pub struct MeRun {
    /// y1 at each communication point, m.
    pub y1: Vec<f64>,
    /// Events located (sign changes of an indicator).
    pub events: usize,
}

/// Runs the binary's Model Exchange interface at its default parameters from `start` to `stop`
/// s, sampling y1 every `step` s; `nx`, `ni`, `y1` are the number of states and indicators and
/// the value reference of y1 (from the model description).
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    lib: &FmuLibrary,
    guid: &str,
    resource_uri: &str,
    (start, stop, step): (f64, f64, f64),
    nx: usize,
    ni: usize,
    y1: u32,
) -> Result<MeRun, String> {
    let inst =
        Instance::instantiate_model_exchange(lib, "packaging_me", guid, resource_uri, false, false)
            .map_err(|e| e.to_string())?;
    let per = (step / STEP).round().max(1.0) as usize;
    let stepping = Stepping {
        h: step / per as f64,
        method: Method::Rk4,
        event_tolerance: EVENT_WIDTH,
        grid: Grid::FixedFinishCutSteps,
    };
    let mut me = MeMaster::new(inst, nx, ni, stepping);
    me.initialize(&Experiment {
        tolerance: None,
        start,
        stop: Some(stop),
    })?;
    let read = |me: &MeMaster<'_>| result_ok(&me.inst, me.inst.get_real(&[y1]), "fmi2GetReal");
    let mut y = vec![read(&me)?[0]];
    let n = ((stop - start) / step).round() as usize;
    for k in 1..=n {
        me.advance_to(start + k as f64 * step)?;
        y.push(read(&me)?[0]);
    }
    let s = me.inst.terminate();
    status_ok(&me.inst, s, "fmi2Terminate")?;
    let events = me
        .events
        .iter()
        .filter(|e| e.kind == EventKind::State)
        .count();
    Ok(MeRun { y1: y, events })
}
