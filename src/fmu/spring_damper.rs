//! [`SpringDamper`]: the test model behind its FMU's FMI functions (Co-Simulation only), over
//! [`crate::spring_damper::Oscillator`]. It holds the parameters and inputs as set and, after
//! initialisation, the run.

use crate::codec::{ByteReader, ByteWriter};
use crate::error::ParamError;
use crate::finite::FiniteValues;
use crate::model_description::spring_damper::{self as md, Inputs, Outputs, Params};
use crate::spring_damper::{Motion, Oscillator};
use crate::table_params;
use fmi2::export::{Experiment, Interface, Model, ModelInfo};
use model_description::table::Causality;

impl Params {
    /// Checks every parameter: the declared ranges, then the oscillator's own rules.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_declared_ranges()?;
        self.oscillator().map(|_| ())
    }

    /// The oscillator of these parameters.
    pub fn oscillator(&self) -> Result<Oscillator, ParamError> {
        Oscillator::new(self.m, self.k, self.c)
    }
}

/// The run: its time and the motion then.
#[derive(Clone, Copy, Debug)]
struct Run {
    oscillator: Oscillator,
    /// Time, s.
    t: f64,
    motion: Motion,
}

/// The outputs of `motion`, if they are finite.
fn outputs(motion: Motion) -> Result<Outputs, String> {
    let o = Outputs {
        x: motion.x,
        v: motion.v,
    };
    o.check_finite(|| "in the motion".into())
        .map_err(|e| e.to_string())?;
    Ok(o)
}

/// The spring-damper behind the FMI functions.
#[derive(Clone, Debug)]
pub struct SpringDamper {
    params: Params,
    inputs: Inputs,
    run: Option<Run>,
}

impl SpringDamper {
    /// The motion now (before the run: the start, at rest at `x0`).
    fn motion(&self) -> Motion {
        match &self.run {
            Some(run) => run.motion,
            None => Motion {
                x: self.params.x0,
                v: 0.0,
            },
        }
    }
}

impl Model for SpringDamper {
    const INFO: &'static ModelInfo = &md::MODEL_INFO;

    fn new() -> Self {
        SpringDamper {
            params: Params::default(),
            inputs: Inputs::default(),
            run: None,
        }
    }

    fn initialize(&mut self, start: f64, _interface: Interface) -> Result<String, String> {
        self.params.validate().map_err(|e| e.to_string())?;
        let oscillator = self.params.oscillator().map_err(|e| e.to_string())?;
        let motion = self.motion();
        outputs(motion)?;
        self.run = Some(Run {
            oscillator,
            t: start,
            motion,
        });
        Ok(format!(
            "initialised: m = {} kg, k = {} N/m, c = {} N*s/m, x0 = {} m",
            self.params.m, self.params.k, self.params.c, self.params.x0
        ))
    }

    fn is_running(&self) -> bool {
        self.run.is_some()
    }

    fn time(&self) -> Option<f64> {
        self.run.map(|r| r.t)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let force = self.inputs.f;
        let run = self.run.as_mut().ok_or("no run (internal error)")?;
        let motion = run.oscillator.advance(run.motion, force, h)?;
        outputs(motion)?;
        run.t = t + h;
        run.motion = motion;
        Ok(())
    }

    fn get_real(&mut self, index: usize) -> Result<f64, String> {
        let var = &md::TABLE.variables[index];
        match var.causality {
            Causality::Parameter => self.params.real(index),
            Causality::Input => self.inputs.real(index),
            _ => outputs(self.motion())?.real(index),
        }
        .ok_or_else(|| format!("'{}' is not bound (internal error)", var.name))
    }

    fn set_real(&mut self, index: usize, value: f64) -> Result<(), String> {
        let Some(inputs) = table_params::set_real(&mut self.params, &self.inputs, index, value)?
        else {
            return Ok(());
        };
        self.inputs = inputs;
        Ok(())
    }

    fn save(&self, w: &mut ByteWriter) {
        table_params::save(&self.params, w);
        w.f64(self.inputs.f);
        match &self.run {
            Some(run) => {
                w.u32(1);
                w.f64(run.t);
                w.f64(run.motion.x);
                w.f64(run.motion.v);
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
        let inputs = Inputs { f: r.f64()? };
        inputs.check_declared_ranges().map_err(|e| e.to_string())?;
        let mut model = SpringDamper {
            params,
            inputs,
            run: None,
        };
        match r.u32()? {
            0 => {}
            1 => {
                let (t, x, v) = (r.f64()?, r.f64()?, r.f64()?);
                experiment.elapsed_at(t)?;
                let motion = Motion { x, v };
                outputs(motion).map_err(|e| format!("it is no state of this model: {e}"))?;
                model.initialize(experiment.start, Interface::CoSimulation)?;
                let run = model.run.as_mut().ok_or("no run (internal error)")?;
                run.t = t;
                run.motion = motion;
            }
            f => return Err(format!("bad run flag {f}")),
        }
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_saved_run_continues_bit_for_bit_and_a_forged_one_is_refused() {
        let exp = Experiment {
            start: 0.0,
            stop: None,
        };
        let mut a = SpringDamper::new();
        a.initialize(0.0, Interface::CoSimulation).unwrap();
        for k in 0..37 {
            a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        let mut w = ByteWriter::new();
        a.save(&mut w);
        let mut b = SpringDamper::load(&mut ByteReader::new(&w.buf), exp, true).expect("loads");
        for k in 37..80 {
            a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            b.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            assert_eq!(a.motion(), b.motion());
        }
        let mut forged = w.buf.clone();
        let n = forged.len();
        forged[n - 8..].copy_from_slice(&f64::NAN.to_le_bytes());
        let e = SpringDamper::load(&mut ByteReader::new(&forged), exp, true).unwrap_err();
        assert!(e.contains("v = NaN"), "{e}");
    }

    #[test]
    fn the_mass_starts_at_rest_at_x0_and_swings_under_its_spring() {
        let mut m = SpringDamper::new();
        m.initialize(0.0, Interface::CoSimulation).unwrap();
        assert_eq!(m.motion(), Motion { x: 0.1, v: 0.0 });
        m.do_step(0.0, 0.05).unwrap();
        let z = m.motion();
        assert!(z.x < 0.1 && z.v < 0.0, "the spring pulls it back: {z:?}");
    }
}
