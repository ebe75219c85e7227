//! `RoadProfile`: the quarter car's road in distance as an FMU of its own, for system
//! co-simulation. A reference point travels at the input speed `v` (held over each
//! communication step, so the distance is exact); the outputs are the distance `X`, the road
//! height `q` at the wheel (at `X + x_offset`) and its rate `q_rate = dq/dX * v`. The road is
//! the one `LunarRoverQuarterCar` builds for the same method, spectrum, grid and seed, bit for
//! bit ([`ProfileRoad::new`]).

use crate::codec::{ByteReader, ByteWriter};
use crate::error::ParamError;
use crate::finite::FiniteValues;
use crate::model_description::enums::ProfileMethod;
use crate::model_description::road_profile::{self as md, Inputs, Outputs, Params};
use crate::params::RoadMethod;
use crate::road::{RoadSpec, RoadSpectrum};
use crate::table_params;
use crate::terrain::ProfileRoad;
use fmi2::export::{Experiment, Interface, Model, ModelInfo};
use model_description::table::Causality;

impl Params {
    /// The road.
    pub fn road(&self) -> RoadSpec {
        RoadSpec {
            method: self.road_method.into(),
            spectrum: RoadSpectrum::of_class(self.road_class, self.gd_n0, self.w, self.n00),
            seed: self.seed,
            dx_road: self.dx_road,
        }
    }

    /// Checks every parameter: the declared ranges, then the road's rule between its method
    /// and its spectrum.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_declared_ranges()?;
        self.road().validate()
    }
}

impl From<ProfileMethod> for RoadMethod {
    /// The quarter car's road method of the same name (and value).
    fn from(m: ProfileMethod) -> RoadMethod {
        match m {
            ProfileMethod::Ar1 => RoadMethod::Ar1,
            ProfileMethod::Harmonic => RoadMethod::Harmonic,
        }
    }
}

/// The road and the travelled distance of a run.
#[derive(Clone, Debug)]
struct Run {
    road: ProfileRoad,
    /// Time, s.
    t: f64,
    /// Distance travelled by the reference point, m.
    x: f64,
    /// The outputs at `t`, all finite.
    outputs: Outputs,
}

impl Run {
    /// The outputs at distance `x` m and speed `v` m/s for `params`, if all are finite.
    fn outputs(road: &mut ProfileRoad, params: &Params, x: f64, v: f64) -> Result<Outputs, String> {
        let (q, slope) = road.height_and_slope(x + params.x_offset, params.dx_road);
        let o = Outputs {
            x,
            q,
            q_rate: slope * v,
        };
        o.check_finite(|| format!("at X = {x} m"))
            .map_err(|e| e.to_string())?;
        Ok(o)
    }
}

/// The road profile behind `RoadProfile`'s FMI functions.
#[derive(Clone, Debug)]
pub struct RoadProfile {
    params: Params,
    inputs: Inputs,
    run: Option<Run>,
}

impl RoadProfile {
    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The outputs now (before the run: at its start).
    fn outputs(&self) -> Result<Outputs, String> {
        match &self.run {
            Some(run) => Ok(run.outputs),
            None => {
                self.params.validate().map_err(|e| {
                    format!("outputs are not available with the current parameters: {e}")
                })?;
                let mut road = ProfileRoad::new(&self.params.road())
                    .ok_or("no profile road (internal error)")?;
                Run::outputs(&mut road, &self.params, 0.0, self.inputs.v)
            }
        }
    }
}

impl Model for RoadProfile {
    const INFO: &'static ModelInfo = &md::MODEL_INFO;

    fn new() -> Self {
        RoadProfile {
            params: Params::default(),
            inputs: Inputs::default(),
            run: None,
        }
    }

    fn initialize(&mut self, start: f64, _interface: Interface) -> Result<String, String> {
        self.params.validate().map_err(|e| e.to_string())?;
        let mut road =
            ProfileRoad::new(&self.params.road()).ok_or("no profile road (internal error)")?;
        let outputs = Run::outputs(&mut road, &self.params, 0.0, self.inputs.v)?;
        self.run = Some(Run {
            road,
            t: start,
            x: 0.0,
            outputs,
        });
        Ok(format!(
            "initialised: {} road of class {}, seed {}, the wheel at x_offset = {} m",
            self.params.road_method.name(),
            self.params.road_class.name(),
            self.params.seed,
            self.params.x_offset
        ))
    }

    fn is_running(&self) -> bool {
        self.run.is_some()
    }

    fn time(&self) -> Option<f64> {
        self.run.as_ref().map(|r| r.t)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let v = self.inputs.v;
        let params = &self.params;
        let run = self.run.as_mut().ok_or("no run (internal error)")?;
        let x = run.x + v * h;
        let outputs = Run::outputs(&mut run.road, params, x, v)?;
        run.t = t + h;
        run.x = x;
        run.outputs = outputs;
        Ok(())
    }

    fn get_real(&mut self, index: usize) -> Result<f64, String> {
        let var = &md::TABLE.variables[index];
        match var.causality {
            Causality::Parameter => self.params.real(index),
            Causality::Input => self.inputs.real(index),
            _ => self.outputs()?.real(index),
        }
        .ok_or_else(|| format!("'{}' is not bound (internal error)", var.name))
    }

    fn get_integer(&mut self, index: usize) -> Result<i32, String> {
        self.params.integer(index).ok_or_else(|| {
            format!(
                "'{}' is not an Integer parameter",
                md::TABLE.variables[index].name
            )
        })
    }

    fn set_real(&mut self, index: usize, value: f64) -> Result<(), String> {
        let Some(inputs) = table_params::set_real(&mut self.params, &self.inputs, index, value)?
        else {
            return Ok(());
        };
        if let Some(run) = &mut self.run {
            run.outputs = Run::outputs(&mut run.road, &self.params, run.x, inputs.v)?;
        }
        self.inputs = inputs;
        Ok(())
    }

    fn set_integer(&mut self, index: usize, value: i32) -> Result<(), String> {
        self.params = table_params::with_integer(&self.params, index, value)?;
        Ok(())
    }

    fn save(&self, w: &mut ByteWriter) {
        table_params::save(&self.params, w);
        w.f64(self.inputs.v);
        match &self.run {
            Some(run) => {
                w.u32(1);
                w.f64(run.t);
                w.f64(run.x);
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
        let inputs = Inputs { v: r.f64()? };
        inputs.check_declared_ranges().map_err(|e| e.to_string())?;
        let mut source = RoadProfile {
            params,
            inputs,
            run: None,
        };
        match r.u32()? {
            0 => {}
            1 => {
                let (t, x) = (r.f64()?, r.f64()?);
                let elapsed = experiment.elapsed_at(t)?;
                crate::reach::check_travelled("distance X", x, elapsed)?;
                source.initialize(experiment.start, Interface::CoSimulation)?;
                let run = source.run.as_mut().ok_or("no run (internal error)")?;
                run.outputs = Run::outputs(&mut run.road, &source.params, x, inputs.v)
                    .map_err(|e| format!("it is no state of this model: {e}"))?;
                run.t = t;
                run.x = x;
            }
            f => return Err(format!("bad run flag {f}")),
        }
        Ok(source)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::road::{Profile, RoadClass};

    #[test]
    fn the_profile_is_the_quarter_cars_road_bit_for_bit() {
        for method in [ProfileMethod::Ar1, ProfileMethod::Harmonic] {
            let qc = crate::params::Params {
                road_method: method.into(),
                seed: 7,
                ..crate::params::Params::default()
            };
            let mut theirs = match crate::terrain::Terrain::new(&qc.road(), qc.r, 0.0, false) {
                crate::terrain::Terrain::Profile { road, .. } => road,
                _ => panic!("a profile"),
            };
            let mut src = RoadProfile::new();
            src.params.road_method = method;
            src.params.seed = 7;
            src.params.x_offset = -2.5;
            src.initialize(0.0, Interface::CoSimulation)
                .expect("starts");
            for k in 0..500 {
                let t = k as f64 * 1e-2;
                src.do_step(t, 1e-2).expect("step");
                let o = src.outputs().expect("outputs");
                let x = (k + 1) as f64 * 1e-2 * Inputs::default().v;
                assert_eq!(o.x.to_bits(), (src.run.as_ref().unwrap().x).to_bits());
                assert!((o.x - x).abs() < 1e-12);
                assert_eq!(
                    o.q.to_bits(),
                    theirs.height(o.x - 2.5).to_bits(),
                    "{method:?} at {k}"
                );
            }
        }
    }

    #[test]
    fn a_custom_exponent_on_ar1_is_refused() {
        // Roads in time cannot even be named: the method's type has only the roads in distance.
        let index = md::NAME_INDEX
            .iter()
            .find(|(n, _)| *n == "road_method")
            .map(|(_, i)| *i)
            .expect("declared");
        let mut p = Params::default();
        for v in [0, 3, 4] {
            let e = p.set_integer(index, v).unwrap_err();
            assert!(e.contains("road_method"), "{e}");
        }
        assert_eq!(p.set_integer(index, 2), Ok(true));
        assert_eq!(p.road_method, ProfileMethod::Harmonic);
        let p = Params {
            road_class: RoadClass::Custom,
            w: 3.0,
            ..Params::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("w = 2 with road_method ar1")
        );
        let p = Params {
            road_method: ProfileMethod::Harmonic,
            ..p
        };
        p.validate().expect("any exponent on the harmonic road");
    }

    #[test]
    fn a_saved_run_continues_bit_for_bit_and_a_forged_one_is_refused() {
        let exp = Experiment {
            start: 0.0,
            stop: None,
        };
        let mut a = RoadProfile::new();
        a.initialize(0.0, Interface::CoSimulation).unwrap();
        for k in 0..37 {
            a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        let mut w = ByteWriter::new();
        a.save(&mut w);
        let mut b = RoadProfile::load(&mut ByteReader::new(&w.buf), exp, true).expect("loads");
        for k in 37..80 {
            a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            b.do_step(k as f64 * 1e-3, 1e-3).unwrap();
            assert_eq!(a.outputs().unwrap(), b.outputs().unwrap());
        }
        // A distance beyond what the speed limit allows.
        let mut forged = w.buf.clone();
        let n = forged.len();
        forged[n - 8..].copy_from_slice(&1e6f64.to_le_bytes());
        let e = RoadProfile::load(&mut ByteReader::new(&forged), exp, true).unwrap_err();
        assert!(e.contains("distance X = 1000000 m after"), "{e}");
    }
}
