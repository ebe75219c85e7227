//! `LunarRoverCorner`: one corner of the rover ([`crate::rover::corner::Corner`], run by
//! [`crate::rover::corner_run::CornerRun`]) behind the generic FMI 2.0 layer, for the rover as a
//! system of FMUs: inputs the chassis attachment point's height `z_a` and velocity `v_a`
//! (deviations from static, held over each communication step), output the suspension's
//! force `F` on the chassis (deviation from static), plus the wheel's own outputs and metrics.

use crate::codec::{ByteReader, ByteWriter};
use crate::contact::{ContactSpec, PointSoil, RigidTyre, Wheel};
use crate::error::{ParamError, SimError};
use crate::finite::FiniteValues;
use crate::model_description::enums::{ContactModel, CornerContactModel, CornerRoadMethod};
use crate::model_description::rover_corner::{self as md, Calculated, Inputs, Outputs, Params};
use crate::params::RoadMethod;
use crate::road::{RoadSpec, RoadSpectrum};
use crate::rover::corner::{Corner, CornerSpec, Track};
use crate::rover::corner_run::{CornerInputs, CornerInstant, CornerRun, STATES};
use crate::suspension::Suspension;
use crate::table_params;
use crate::terramechanics::Soil;
use fmi2::export::instance::within_declared_bounds;
use fmi2::export::{Experiment, Interface, Model, ModelInfo};
use model_description::table::Causality;

impl Params {
    /// What this corner is made of: its wheel, suspension, contact and road.
    pub fn spec(&self) -> CornerSpec {
        let wheel = Wheel {
            r: self.r,
            b: self.b,
            m2: self.m2,
        };
        CornerSpec {
            m1: self.m1,
            g: self.g,
            suspension: Suspension {
                k: self.k,
                c: self.c,
            },
            contact: ContactSpec {
                model: match self.contact_model {
                    CornerContactModel::Rigid => ContactModel::Rigid,
                    CornerContactModel::Soil => ContactModel::Soil,
                },
                wheel,
                tyre: RigidTyre {
                    kt: self.kt,
                    zeta_t: self.zeta_t,
                },
                soil: PointSoil {
                    soil: self.soil_preset.resolve(Soil {
                        kc: self.kc,
                        kphi: self.kphi,
                        n: self.n,
                        cohesion: self.cohesion,
                        phi: self.phi,
                        shear_modulus: self.shear_k,
                    }),
                    c1: self.c1,
                    c2: self.c2,
                    load_law: self.load_law,
                    c_s: self.c_s,
                },
                nodes: None,
            },
            road: RoadSpec {
                method: match self.road_method {
                    CornerRoadMethod::Ar1 => RoadMethod::Ar1,
                    CornerRoadMethod::Harmonic => RoadMethod::Harmonic,
                    CornerRoadMethod::External => RoadMethod::External,
                },
                spectrum: RoadSpectrum::of_class(self.road_class, self.gd_n0, self.w, self.n00),
                seed: self.seed,
                dx_road: self.dx_road,
            },
            x0: self.x0,
            h_max: self.h_max,
        }
    }

    /// The track the wheel rolls on.
    pub fn wheel_track(&self) -> Result<Track, ParamError> {
        match self.track {
            0 => Ok(Track::Left),
            1 => Ok(Track::Right),
            t => Err(ParamError::new(
                "track",
                f64::from(t),
                "track = 0 (left) or 1 (right)",
            )),
        }
    }

    /// Checks every parameter: the declared ranges, the track, and the rules of the
    /// corner's contact and road.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_declared_ranges()?;
        self.wheel_track()?;
        self.spec().validate()
    }

    /// The corner of these parameters, set up at its static equilibrium under the start
    /// inputs (`q_ext` m, the external road height; the slip).
    pub fn corner(&self, start_inputs: (f64, f64)) -> Result<Corner, SimError> {
        self.validate()?;
        let track = self.wheel_track()?;
        Corner::new(&self.spec(), self.x_offset, track, start_inputs)
    }
}

/// The corner behind `LunarRoverCorner`'s FMI functions.
#[derive(Clone, Debug)]
pub struct LunarRoverCorner {
    params: Params,
    inputs: Inputs,
    run: Option<Running>,
    /// Before the run, the outputs of the current parameters and inputs once asked (a master
    /// reads the outputs in initialisation mode, and each would set up a corner); cleared by
    /// every setter.
    before_run: Option<Outputs>,
}

/// The run, its current instant under the current inputs and the outputs of that instant,
/// kept only while every one is finite: a getter hands them out without evaluating the wheel
/// again.
#[derive(Clone, Debug)]
struct Running {
    run: CornerRun,
    now: CornerInstant,
    outputs: Outputs,
}

impl Running {
    /// The run with its outputs under `inputs`, if every one is finite.
    fn new(mut run: CornerRun, inputs: &Inputs) -> Result<Running, String> {
        let now = run.instant(&run_inputs(inputs));
        let outputs = outputs_at(&run, &now)?;
        Ok(Running { run, now, outputs })
    }

    /// Takes the inputs `inputs` (the instance's until now: `before`), if every output is
    /// finite under them; else it stays as it was. A new attachment point alone (the
    /// chassis' motion, set at every step) moves the suspension only: the contact of the
    /// instant stays.
    fn take_inputs(&mut self, before: &Inputs, inputs: &Inputs) -> Result<(), String> {
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let attachment_only = same(before.v, inputs.v)
            && same(before.q_ext, inputs.q_ext)
            && same(before.s, inputs.s);
        if attachment_only {
            let now = self.run.moved_attachment(&self.now, &run_inputs(inputs));
            let mut o = self.outputs;
            (o.f, o.a2, o.d) = attachment_outputs(&now);
            // The other outputs do not depend on the attachment point: they are finite.
            let bad = [("F", o.f), ("a2", o.a2), ("d", o.d)]
                .into_iter()
                .find(|(_, v)| !v.is_finite());
            crate::finite::check(bad, || format!("at t = {} s", self.run.time()))
                .map_err(|e| e.to_string())?;
            (self.now, self.outputs) = (now, o);
            return Ok(());
        }
        // Every full evaluation sets the road input first: evaluating the run in place
        // leaves nothing of a refused value.
        let now = self.run.instant(&run_inputs(inputs));
        self.outputs = outputs_at(&self.run, &now)?;
        self.now = now;
        Ok(())
    }
}

/// The inputs of a run.
fn run_inputs(i: &Inputs) -> CornerInputs {
    CornerInputs {
        z_a: i.z_a,
        v_a: i.v_a,
        v: i.v,
        q_ext: i.q_ext,
        s: i.s,
    }
}

/// The outputs of `run` under `inputs`, if every one is finite.
fn outputs_of(run: &mut CornerRun, inputs: &Inputs) -> Result<Outputs, String> {
    let now = run.instant(&run_inputs(inputs));
    outputs_at(run, &now)
}

/// The outputs of the instant `now` that depend on the attachment point: the force on the
/// chassis `F`, the wheel's acceleration `a2` and the deflection `d`.
fn attachment_outputs(now: &CornerInstant) -> (f64, f64, f64) {
    (now.force, now.wheel.acceleration, now.deflection)
}

/// The outputs of `run` whose instant now is `now`, if every one is finite.
fn outputs_at(run: &CornerRun, now: &CornerInstant) -> Result<Outputs, String> {
    let m = run.metrics();
    let x = run.state();
    let (f, a2, d) = attachment_outputs(now);
    let o = Outputs {
        f,
        y2: x[0],
        v2: x[1],
        a2,
        d,
        x: run.corner().wheel_position(x[2]),
        q: now.wheel.contact.ground,
        z: now.wheel.contact.sinkage,
        fz: now.wheel.contact.fz,
        rc: now.wheel.contact.resistance,
        in_contact: now.wheel.contact.in_contact(),
        dlc: m.dlc,
        d_rms: m.d_rms,
        d_peak: m.d_peak,
        airborne_fraction: m.airborne_fraction,
        z_rms: m.z_rms,
        z_peak: m.z_peak,
    };
    o.check_finite(|| format!("at t = {} s", run.time()))
        .map_err(|e| e.to_string())?;
    Ok(o)
}

/// The calculated parameters of `corner`.
fn calculated_of(corner: &Corner) -> Calculated {
    let p = corner.spec();
    Calculated {
        f_static: p.m1 * p.g,
        z0: corner.static_sinkage(),
        y2_static: corner.static_height(),
    }
}

impl LunarRoverCorner {
    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// A run at the start with the current parameters (for the values asked before the run).
    fn trial_run(&self) -> Result<CornerRun, String> {
        let corner = self
            .params
            .corner((self.inputs.q_ext, self.inputs.s))
            .map_err(|e| format!("values are not available with the current parameters: {e}"))?;
        CornerRun::start(corner, 0.0).map_err(|e| e.to_string())
    }

    /// The outputs now (before the run: at its start).
    fn outputs(&mut self) -> Result<Outputs, String> {
        match (&self.run, self.before_run) {
            (Some(r), _) => Ok(r.outputs),
            (None, Some(o)) => Ok(o),
            (None, None) => {
                let o = outputs_of(&mut self.trial_run()?, &self.inputs)?;
                self.before_run = Some(o);
                Ok(o)
            }
        }
    }

    /// The calculated parameters (before the run: of the current parameters).
    fn calculated(&self) -> Result<Calculated, String> {
        let c = match &self.run {
            Some(r) => calculated_of(r.run.corner()),
            None => calculated_of(self.trial_run()?.corner()),
        };
        c.check_finite(|| "among the calculated parameters".into())
            .map_err(|e| e.to_string())?;
        Ok(c)
    }
}

impl Model for LunarRoverCorner {
    const INFO: &'static ModelInfo = &md::MODEL_INFO;

    fn new() -> Self {
        LunarRoverCorner {
            params: Params::default(),
            inputs: Inputs::default(),
            run: None,
            before_run: None,
        }
    }

    fn initialize(&mut self, start: f64, _interface: Interface) -> Result<String, String> {
        let corner = self
            .params
            .corner((self.inputs.q_ext, self.inputs.s))
            .map_err(|e| e.to_string())?;
        let running = Running::new(
            CornerRun::start(corner, start).map_err(|e| e.to_string())?,
            &self.inputs,
        )?;
        let run = &running.run;
        let c = calculated_of(run.corner());
        let message = format!(
            "initialised: wheel at X = {} m on the {} track (seed {}), static height y2 = {} m, sinkage z0 = {} m, F_static = {} N",
            run.corner().wheel_position(run.state()[2]),
            if self.params.track == 0 {
                "left"
            } else {
                "right"
            },
            run.corner().spec().road.seed,
            c.y2_static,
            c.z0,
            c.f_static
        );
        self.run = Some(running);
        Ok(message)
    }

    fn is_running(&self) -> bool {
        self.run.is_some()
    }

    fn time(&self) -> Option<f64> {
        self.run.as_ref().map(|r| r.run.time())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        let inputs = self.inputs;
        let Running { run, now, outputs } = self.run.as_mut().ok_or("no run (internal error)")?;
        // In place, undone on error: the instance stays at its communication point.
        let before = run.undo_point();
        let end = run
            .advance(h, &run_inputs(&inputs))
            .map_err(|e| e.to_string())?;
        match outputs_at(run, &end) {
            Ok(o) => {
                (*now, *outputs) = (end, o);
                Ok(())
            }
            Err(e) => {
                run.undo(before);
                Err(e)
            }
        }
    }

    fn get_real(&mut self, index: usize) -> Result<f64, String> {
        let var = &md::TABLE.variables[index];
        match var.causality {
            Causality::Parameter => self.params.real(index),
            Causality::Input => self.inputs.real(index),
            Causality::CalculatedParameter => self.calculated()?.real(index),
            _ => match &self.run {
                Some(r) => r.outputs.real(index),
                None => self.outputs()?.real(index),
            },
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

    fn get_boolean(&mut self, index: usize) -> Result<bool, String> {
        let var = &md::TABLE.variables[index];
        self.outputs()?
            .boolean(index)
            .ok_or_else(|| format!("'{}' is not a Boolean", var.name))
    }

    fn set_real(&mut self, index: usize, value: f64) -> Result<(), String> {
        self.before_run = None;
        let Some(inputs) = table_params::set_real(&mut self.params, &self.inputs, index, value)?
        else {
            return Ok(());
        };
        if let Some(r) = &mut self.run {
            r.take_inputs(&self.inputs, &inputs)?;
        }
        self.inputs = inputs;
        Ok(())
    }

    fn set_integer(&mut self, index: usize, value: i32) -> Result<(), String> {
        self.before_run = None;
        self.params = table_params::with_integer(&self.params, index, value)?;
        Ok(())
    }

    fn save(&self, w: &mut ByteWriter) {
        table_params::save(&self.params, w);
        let i = &self.inputs;
        for v in [i.z_a, i.v_a, i.v, i.q_ext, i.s] {
            w.f64(v);
        }
        match self.run.as_ref().map(|r| &r.run) {
            Some(run) => {
                w.u32(1);
                let (q_ext, slip) = run.corner().start_inputs();
                w.f64(q_ext);
                w.f64(slip);
                w.f64(run.time());
                for v in run.state() {
                    w.f64(*v);
                }
                let (d_peak, z_peak) = run.peaks();
                w.f64(d_peak);
                w.f64(z_peak);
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
            z_a: r.f64()?,
            v_a: r.f64()?,
            v: r.f64()?,
            q_ext: r.f64()?,
            s: r.f64()?,
        };
        inputs.check_declared_ranges().map_err(|e| e.to_string())?;
        let mut model = LunarRoverCorner {
            params,
            inputs,
            run: None,
            before_run: None,
        };
        match r.u32()? {
            // Before the run: parameters the setters could have left (a rule on two of them,
            // such as c1 + c2 < 1, may still be broken: initialisation refuses it).
            0 => {
                model
                    .params
                    .wheel_track()
                    .map_err(|e| format!("it is no state of this model: {e}"))?;
            }
            1 => {
                let start_q_ext = r.f64()?;
                let start_slip = r.f64()?;
                let t = r.f64()?;
                let mut x = [0.0; STATES];
                for v in &mut x {
                    *v = r.f64()?;
                }
                let peaks = (r.f64()?, r.f64()?);
                let q_ext = md::TABLE
                    .variables
                    .iter()
                    .find(|v| v.name == "q_ext")
                    .ok_or("no input q_ext (internal error)")?;
                within_declared_bounds(q_ext, start_q_ext)
                    .map_err(|e| format!("the start's road height: {e}"))?;
                if start_slip.is_nan() || start_slip.abs() > 1.0 {
                    return Err(format!("the start's slip {start_slip} (allowed: |s| <= 1)"));
                }
                let corner = model
                    .params
                    .corner((start_q_ext, start_slip))
                    .map_err(|e| e.to_string())?;
                // The distance a run can have reached: a master cannot make the corner
                // generate road without bound.
                let elapsed = t - experiment.start;
                crate::reach::check_travelled(
                    "distance travelled",
                    x[2] - model.params.x0,
                    elapsed,
                )?;
                let run = CornerRun::restore(corner, experiment.start, t, x, peaks)?;
                model.run = Some(
                    Running::new(run, &model.inputs)
                        .map_err(|e| format!("it is no state of this model: {e}"))?,
                );
            }
            f => return Err(format!("bad run flag {f}")),
        }
        Ok(model)
    }
}
