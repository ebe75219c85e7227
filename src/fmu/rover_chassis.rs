//! [`LunarRoverChassis`]: the chassis behind `LunarRoverChassis`'s FMI functions (the generic layer
//! of the `fmi2` crate, exported by `packaging/fmus/rover_chassis`). Co-Simulation only. The
//! model holds the parameters and inputs as set and, after initialisation, the run with the
//! outputs of its current instant, kept only while every one is finite.

use crate::model_description::rover_chassis::{self as md, Inputs, Outputs, Params};
use crate::rover::chassis::ChassisRun;
use crate::table_params;
use fmi2::export::codec::{ByteReader, ByteWriter};
use fmi2::export::{Experiment, Interface, Model, ModelInfo};
use model_description::table::Causality;
use std::cell::Cell;

/// The run and the outputs of its current instant under the current inputs.
#[derive(Clone, Debug)]
struct Run {
    chassis: ChassisRun,
    /// The outputs at the run's time, all finite.
    outputs: Outputs,
}

/// The chassis behind the FMI functions.
#[derive(Clone, Debug)]
pub struct LunarRoverChassis {
    params: Params,
    inputs: Inputs,
    run: Option<Run>,
    /// Before the run, the outputs of the current parameters and inputs once asked (a master
    /// reads every output in initialisation mode, and each would set up a chassis); cleared
    /// by every setter.
    before_run: Cell<Option<Outputs>>,
}

impl LunarRoverChassis {
    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The run, after initialisation.
    pub fn run(&self) -> Option<&ChassisRun> {
        self.run.as_ref().map(|r| &r.chassis)
    }

    /// The outputs now (before the run: those of the chassis at rest under the current inputs).
    pub fn outputs(&self) -> Result<Outputs, String> {
        match (&self.run, self.before_run.get()) {
            (Some(run), _) => Ok(run.outputs),
            (None, Some(o)) => Ok(o),
            (None, None) => {
                let o = ChassisRun::start(&self.params, 0.0)
                    .map_err(|e| {
                        format!("outputs are not available with the current parameters: {e}")
                    })?
                    .checked_outputs(&self.inputs.forces())?;
                self.before_run.set(Some(o));
                Ok(o)
            }
        }
    }
}

impl Model for LunarRoverChassis {
    const INFO: &'static ModelInfo = &md::MODEL_INFO;

    fn new() -> Self {
        LunarRoverChassis {
            params: Params::default(),
            inputs: Inputs::default(),
            run: None,
            before_run: Cell::new(None),
        }
    }

    fn initialize(&mut self, start: f64, _interface: Interface) -> Result<String, String> {
        let chassis = ChassisRun::start(&self.params, start)?;
        let outputs = chassis.checked_outputs(&self.inputs.forces())?;
        let c = *chassis.chassis();
        let p = &self.params;
        self.run = Some(Run { chassis, outputs });
        Ok(format!(
            "initialised at rest: M = {} kg, I_pitch = {} kg.m2, I_roll = {} kg.m2, wheelbase {} m, track {} m, seats at x = {} m, y = +-{} m; force prediction k_coupling = {} N/m, c_coupling = {} N.s/m; RK4 at h_max = {} s (fastest mode {:.4e} 1/s)",
            p.m,
            p.i_pitch,
            p.i_roll,
            p.wheelbase,
            p.track,
            p.x_seat,
            p.y_seat,
            p.k_coupling,
            p.c_coupling,
            p.h_max,
            c.fastest_rate()
        ))
    }

    fn is_running(&self) -> bool {
        self.run.is_some()
    }

    fn time(&self) -> Option<f64> {
        self.run.as_ref().map(|r| r.chassis.time())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let forces = self.inputs.forces();
        let run = self.run.as_mut().ok_or("no run (internal error)")?;
        run.outputs = run.chassis.step(t, h, &forces)?;
        Ok(())
    }

    fn get_real(&mut self, index: usize) -> Result<f64, String> {
        let var = &md::TABLE.variables[index];
        match var.causality {
            Causality::Parameter => self.params.real(index),
            Causality::Input => self.inputs.real(index),
            _ => match &self.run {
                Some(run) => run.outputs.real(index),
                None => self.outputs()?.real(index),
            },
        }
        .ok_or_else(|| format!("'{}' is not bound (internal error)", var.name))
    }

    fn set_real(&mut self, index: usize, value: f64) -> Result<(), String> {
        self.before_run.set(None);
        let Some(inputs) = table_params::set_real(&mut self.params, &self.inputs, index, value)?
        else {
            return Ok(());
        };
        if let Some(run) = &mut self.run {
            run.outputs = run
                .chassis
                .checked_outputs_from(&run.outputs, &inputs.forces())?;
        }
        self.inputs = inputs;
        Ok(())
    }

    fn save(&self, w: &mut ByteWriter) {
        table_params::save(&self.params, w);
        for f in self.inputs.forces() {
            w.f64(f);
        }
        match &self.run {
            Some(run) => {
                w.u32(1);
                run.chassis.save(w);
            }
            None => w.u32(0),
        }
    }

    fn load(
        r: &mut ByteReader<'_>,
        experiment: Experiment,
        _running: bool,
    ) -> Result<Self, String> {
        let params: Params = table_params::load(r)?;
        let inputs = Inputs {
            f_fl: r.f64()?,
            f_fr: r.f64()?,
            f_rl: r.f64()?,
            f_rr: r.f64()?,
        };
        inputs.check_declared_ranges().map_err(|e| e.to_string())?;
        let run = match r.u32()? {
            0 => None,
            1 => {
                let mut chassis = ChassisRun::start(&params, experiment.start)?;
                chassis
                    .restore(r, experiment)
                    .map_err(|e| format!("it is no state of this model: {e}"))?;
                let outputs = chassis
                    .checked_outputs(&inputs.forces())
                    .map_err(|e| format!("it is no state of this model: {e}"))?;
                Some(Run { chassis, outputs })
            }
            f => return Err(format!("bad run flag {f}")),
        };
        Ok(LunarRoverChassis {
            params,
            inputs,
            run,
            before_run: Cell::new(None),
        })
    }
}
