//! The quarter car's part of a serialised FMU state (after the FMI layer's header): the Real
//! parameters, the Integer and Enumeration parameters, the inputs, and the run if it has started
//! (its initial inputs and the simulation's dynamic state). Reading checks every field; a run
//! is rebuilt from its parameters and initial inputs, its dynamic state restored and checked
//! as a state this run can be in, and its outputs derived from it (never read).

use crate::checked::CheckedQuarterCarRun;
use crate::model_description::{self as md, BaseKind, BaseType, Causality};
use crate::params::{Inputs, Params};
use crate::simulation::QuarterCarRun;
use fmi2::export::codec::{ByteReader, ByteWriter};
use fmi2::export::instance::within_declared_bounds;

/// The table indices of the Real parameters, in table order.
fn real_params() -> impl Iterator<Item = usize> {
    md::VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter && v.base == BaseType::Real)
        .map(|(i, _)| i)
}

/// The table indices of the Integer and Enumeration parameters, in table order.
fn int_params() -> impl Iterator<Item = usize> {
    md::VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Parameter && v.kind() == BaseKind::Integer)
        .map(|(i, _)| i)
}

/// Writes the parameters, the inputs and the run (if any).
pub fn save(params: &Params, inputs: &Inputs, run: Option<&QuarterCarRun>, p: &mut ByteWriter) {
    p.u32(real_params().count() as u32);
    for i in real_params() {
        p.f64(params.real(i).unwrap_or(0.0));
    }
    p.u32(int_params().count() as u32);
    for i in int_params() {
        p.i64(i64::from(params.integer(i).unwrap_or(0)));
    }
    inputs.save(p);
    match run {
        Some(sim) => {
            p.u32(1);
            sim.initial_inputs().save(p);
            sim.save(p);
        }
        None => p.u32(0),
    }
}

/// Reads what [`save`] wrote, for an experiment starting at `start` s.
pub fn load(
    r: &mut ByteReader<'_>,
    start: f64,
) -> Result<(Params, Inputs, Option<CheckedQuarterCarRun>), String> {
    let mut params = Params::default();
    let nreal = r.u32()? as usize;
    if nreal != real_params().count() {
        return Err(format!(
            "{nreal} Real parameters, expected {}",
            real_params().count()
        ));
    }
    for i in real_params() {
        let v = r.f64()?;
        let var = &md::VARIABLES[i];
        if !v.is_finite() {
            return Err(format!("parameter {} = {v} is not finite", var.name));
        }
        within_declared_bounds(var, v)?;
        params.set_real(i, v);
    }
    let nint = r.u32()? as usize;
    let indices: Vec<usize> = int_params().collect();
    if nint != indices.len() {
        return Err(format!(
            "{nint} integer parameters, expected {}",
            indices.len()
        ));
    }
    for i in indices {
        let v = r.i64()?;
        let v = i32::try_from(v).map_err(|_| format!("integer parameter {v} out of range"))?;
        params.set_integer(i, v)?;
    }
    let inputs = Inputs::load(r)?;
    let sim = match r.u32()? {
        0 => None,
        1 => {
            // The run is rebuilt from its initial inputs (they set the static equilibrium
            // and the modes), then its dynamic state, current inputs included, is restored.
            let initial = Inputs::load(r)?;
            let spec = params.quarter_car().map_err(|e| e.to_string())?;
            let mut sim = QuarterCarRun::start(&spec, initial, start).map_err(|e| e.to_string())?;
            sim.restore(r)?;
            if sim.inputs() != &inputs {
                return Err(
                    "the inputs of its simulation differ from the inputs of its model".into(),
                );
            }
            // Its outputs are derived from the restored state, never read from the buffer
            // (under Model Exchange when next read: any finite state vector may have been set
            // by the solver).
            let sim = if sim.continuous_time().is_some() {
                CheckedQuarterCarRun::new_continuous(sim)
            } else {
                CheckedQuarterCarRun::new(sim)
                    .map_err(|e| format!("it is no state of this model: {e}"))?
            };
            Some(sim)
        }
        f => return Err(format!("bad simulation flag {f}")),
    };
    Ok((params, inputs, sim))
}
