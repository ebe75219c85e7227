//! The simulation: initial static equilibrium, time stepping and outputs.
//!
//! # Time stepping
//! Classical fourth-order Runge-Kutta on a fixed grid `t_k = t0 + k*h_max` that belongs to the
//! model, not to the master: `advance(t, h)` takes grid steps and, where `t + h` is not a grid
//! point, a final partial step that lands exactly on `t + h`; the next call first completes the
//! grid interval. Communication points that lie on the grid (1 ms and 20 ms slices of the
//! default 0.5 ms grid) therefore give identical grid states, and off-grid points differ only by
//! the local error of one partial step.
//!
//! Why not an embedded adaptive scheme: the contact force is not smooth (touchdown and lift-off
//! many times a second, `Fz ~ z^1.5` on soil, a damped penalty on the rigid road, the plastic
//! memory of the hysteretic soil), so an error-controlled method would reject steps at every
//! event and its step sequence, hence its result, would depend on where the master cuts time.
//! The fastest eigenvalues (about -420 rad/s on soil, the 100 Hz Wk low-pass, the 54 Hz wheel
//! hop on the rigid road) keep `|lambda*h| < 0.35` at 0.5 ms, well inside RK4's stability region,
//! and the benchmark (`cargo bench`) measures the error against a converged reference run.

use crate::codec::{ByteReader, ByteWriter};
use crate::contact::{Contact, ContactForce};
use crate::dynamics::{self, Coefficients, Environment, Instant, NS, State};
use crate::error::SimError;
use crate::metrics::{RunningRms, WkFilter};
use crate::modal::{self, Mode};
use crate::outputs::{N_OUTPUTS, Outputs};
use crate::params::{ContactModel, Inputs, Params};
use crate::terrain::{Terrain, TimeGrid};
use crate::terramechanics::LoadLaw;

/// Results of the static analysis at initialisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Statics {
    /// Static sinkage (rigid road: static penetration W/kt), m.
    pub z0: f64,
    /// Linearised contact stiffness at the static equilibrium, N/m.
    pub k_soil: f64,
    /// Linearised contact damping, N*s/m.
    pub c_soil: f64,
    /// Eigenvalues of the linearised quarter car, 1/s, as (re, im).
    pub eigenvalues: [(f64, f64); 4],
    /// The two modes, sorted by frequency.
    pub modes: [Mode; 2],
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Peaks {
    a_w: f64,
    d: f64,
    z: f64,
}

/// A running simulation of the quarter car.
#[derive(Clone, Debug)]
pub struct Simulation {
    params: Params,
    coef: Coefficients,
    inputs: Inputs,
    contact: Contact,
    terrain: Terrain,
    grid: TimeGrid,
    wk: WkFilter,
    x: State,
    t: f64,
    running: RunningRms,
    running_now: f64,
    peaks: Peaks,
    now: Instant,
    /// Derivatives at the current state (the next step's first RK4 stage when reusable).
    now_rate: State,
    /// Time at which `now` and `now_rate` were evaluated, s (NaN: not valid).
    now_time: f64,
    statics: Statics,
}

/// The static analysis: modes of the quarter car linearised with contact stiffness `k_soil` N/m
/// and damping `c_soil` N*s/m at static sinkage `z0` m.
fn linearise(params: &Params, z0: f64, k_soil: f64, c_soil: f64) -> Result<Statics, SimError> {
    let a = modal::quarter_car_matrix(params.m1, params.m2, params.k, params.c, k_soil, c_soil);
    let eigs = modal::eigenvalues(&a).ok_or_else(|| {
        SimError::Equilibrium("the linearised system has no finite eigenvalues".into())
    })?;
    Ok(Statics {
        z0,
        k_soil,
        c_soil,
        eigenvalues: eigs.map(|e| (e.re, e.im)),
        modes: modal::modes(&eigs),
    })
}

impl Simulation {
    /// A simulation of `params` with the default inputs, starting at t = 0 s.
    pub fn new(params: &Params) -> Result<Simulation, SimError> {
        Simulation::start(params, Inputs::default(), 0.0)
    }

    /// A simulation of `params` with `inputs`, starting at static equilibrium at time `t0` s.
    pub fn start(params: &Params, inputs: Inputs, t0: f64) -> Result<Simulation, SimError> {
        params.validate()?;
        inputs.validate()?;
        if !t0.is_finite() {
            return Err(SimError::Step(format!("start time {t0} is not finite")));
        }
        let coef = Coefficients {
            m1: params.m1,
            m2: params.m2,
            k: params.k,
            c: params.c,
            weight: params.weight(),
            r: params.r,
        };
        let grid = TimeGrid {
            t0,
            h: params.h_max,
        };
        let mut terrain = Terrain::new(
            params,
            inputs.q_ext,
            params.contact_model == ContactModel::Rigid,
        );
        terrain.prepare(t0, inputs.v, &grid);
        let mut contact = Contact::new(params);
        let running = RunningRms::new(params.rms_window, params.h_max)
            .map_err(|m| SimError::Step(format!("rms_window: {m}")))?;

        // Static equilibrium with the external force: k*d = F_ext, wheel load W - F_ext.
        let d_static = inputs.f_ext / params.k;
        let load = coef.weight - inputs.f_ext;
        if load <= 0.0 {
            return Err(SimError::Equilibrium(format!(
                "F_ext = {} N lifts the vehicle (weight {} N): no static contact",
                inputs.f_ext, coef.weight
            )));
        }
        let x_start = 0.0;
        let (y2, z0, k_soil, c_soil) = match &mut contact {
            Contact::Rigid { kt, ct } => {
                let g = terrain.rigid_surface(x_start, inputs.v, t0, &grid);
                let z0 = load / *kt;
                (g.height + params.r - z0, z0, *kt, *ct)
            }
            Contact::Soil { wheel, c_s } => {
                let g = terrain.ground(x_start, inputs.v, t0, &grid);
                let z0 = wheel
                    .static_sinkage(load, inputs.s)
                    .map_err(SimError::Equilibrium)?;
                let (_, stiffness) = wheel.vertical_load_and_stiffness(z0, inputs.s);
                (g.height + params.r - z0, z0, stiffness, *c_s)
            }
            Contact::Hysteretic { soil, c_s } => {
                let offset = terrain.offset(t0, &grid);
                let (y2, z0) = soil
                    .settle(x_start, params.r, load, offset, &mut |xi| {
                        terrain.surface(xi)
                    })
                    .map_err(SimError::Equilibrium)?;
                // Linearised stiffness: a small further (virgin) sinkage of the settled state.
                let dz = (z0 * 1e-4).max(1e-9);
                let f0 = soil.forces(x_start, y2, params.r, offset).vertical_load;
                let f1 = soil
                    .forces(x_start, y2 - dz, params.r, offset)
                    .vertical_load;
                (y2, z0, (f1 - f0) / dz, *c_s)
            }
        };
        let statics = linearise(params, z0, k_soil, c_soil)?;
        let mut x = [0.0; NS];
        x[dynamics::Y2] = y2;
        x[dynamics::Y1] = y2 + d_static;
        x[dynamics::X] = x_start;
        let mut sim = Simulation {
            params: params.clone(),
            coef,
            inputs,
            contact,
            terrain,
            grid,
            wk: WkFilter::new(),
            x,
            t: t0,
            running,
            running_now: 0.0,
            peaks: Peaks::default(),
            now: Instant::default(),
            now_rate: [0.0; NS],
            now_time: f64::NAN,
            statics,
        };
        sim.refresh_now();
        Ok(sim)
    }

    /// The parameters of this run.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The inputs in effect.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The state vector (layout in `dynamics`).
    pub fn state(&self) -> &State {
        &self.x
    }

    /// Results of the static analysis.
    pub fn statics(&self) -> &Statics {
        &self.statics
    }

    /// Sets the inputs (validated; on error nothing changes). They are held until the next call.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), SimError> {
        inputs.validate()?;
        self.inputs = inputs;
        self.terrain.set_external(inputs.q_ext);
        self.refresh_now();
        Ok(())
    }

    /// Changes the suspension stiffness k N/m and damping c N*s/m during a run (the tunable
    /// parameters); validated, nothing changes on error.
    pub fn set_suspension(&mut self, k: f64, c: f64) -> Result<(), SimError> {
        let mut p = self.params.clone();
        p.k = k;
        p.c = c;
        p.validate()?;
        let st = self.statics;
        self.statics = linearise(&p, st.z0, st.k_soil, st.c_soil)?;
        self.params = p;
        self.coef.k = k;
        self.coef.c = c;
        self.refresh_now();
        Ok(())
    }

    /// Advances from the current time to exactly `t + h` s (`t` is the master's communication
    /// point; it must be the current time up to rounding, checked by the caller). On error the
    /// simulation stays at the last accepted internal step, whose time `time()` reports.
    pub fn advance(&mut self, t: f64, h: f64) -> Result<(), SimError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(SimError::Step(format!(
                "step size h = {h} must be finite and > 0"
            )));
        }
        if !t.is_finite() {
            return Err(SimError::Step(format!(
                "communication point t = {t} is not finite"
            )));
        }
        let target = t + h;
        let snap = TimeGrid::SNAP * self.grid.h;
        while target - self.t > snap {
            let k = self.grid.interval_of(self.t);
            let next = self.grid.time(k + 1);
            let (mut end, mut on_grid) = if next > target + snap {
                (target, false)
            } else if (next - target).abs() <= snap {
                (target, true)
            } else {
                (next, true)
            };
            // End the step where the wheel crosses a slope break of the road.
            let v = self.inputs.v;
            if v > 0.0
                && let Some(xb) = self.terrain.next_breakpoint(self.x[dynamics::X])
            {
                let tb = self.t + (xb - self.x[dynamics::X]) / v;
                if tb < end - snap {
                    end = tb;
                    on_grid = false;
                }
            }
            self.step(end, on_grid)?;
        }
        self.t = target;
        self.refresh_now();
        Ok(())
    }

    /// One RK4 step from the current time to `end`; `on_grid` when `end` is a grid point.
    fn step(&mut self, end: f64, on_grid: bool) -> Result<(), SimError> {
        let t = self.t;
        let h = end - t;
        let v = self.inputs.v;
        self.terrain.prepare(t, v, &self.grid);
        self.contact
            .prepare(self.coef.r, self.x[dynamics::X], v * h, &mut self.terrain);
        let mut env = Environment {
            coef: &self.coef,
            inputs: &self.inputs,
            contact: &self.contact,
            terrain: &mut self.terrain,
            grid: &self.grid,
            wk: &self.wk,
        };
        let x0 = self.x;
        // `now` was evaluated at this very state, time and inputs; it can serve as the first
        // stage unless the time-filter road just entered a new interval (its slope changed).
        let reuse = self.now_time == t && !matches!(env.terrain, Terrain::TimeFilter(_));
        let mut k1 = [0.0; NS];
        let mut k2 = [0.0; NS];
        let mut k3 = [0.0; NS];
        let mut k4 = [0.0; NS];
        let mut xs = [0.0; NS];
        let first = if reuse {
            k1 = self.now_rate;
            self.now
        } else {
            dynamics::derivatives(t, &x0, &mut env, &mut k1)
        };
        for i in 0..NS {
            xs[i] = x0[i] + 0.5 * h * k1[i];
        }
        dynamics::derivatives(t + 0.5 * h, &xs, &mut env, &mut k2);
        for i in 0..NS {
            xs[i] = x0[i] + 0.5 * h * k2[i];
        }
        dynamics::derivatives(t + 0.5 * h, &xs, &mut env, &mut k3);
        for i in 0..NS {
            xs[i] = x0[i] + h * k3[i];
        }
        dynamics::derivatives(end, &xs, &mut env, &mut k4);
        let mut x1 = [0.0; NS];
        for i in 0..NS {
            x1[i] = x0[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        if let Some(i) = x1.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Step(format!(
                "state {i} became non-finite in the internal step from t = {t} s to {end} s"
            )));
        }
        self.record_peaks(&first);
        self.x = x1;
        self.t = end;
        let w = dynamics::wheel_state(end, &self.x, &self.inputs);
        self.contact
            .commit(self.coef.r, &w, &self.terrain, &self.grid);
        if on_grid {
            self.running_now = self.running.push(self.x[dynamics::I_AW2]);
        }
        Ok(())
    }

    fn record_peaks(&mut self, i: &Instant) {
        self.peaks.a_w = self.peaks.a_w.max(i.a_w.abs());
        self.peaks.d = self.peaks.d.max(i.d.abs());
        self.peaks.z = self.peaks.z.max(i.contact.sinkage);
    }

    /// Re-evaluates the instantaneous quantities at the current state and time.
    fn refresh_now(&mut self) {
        let mut env = Environment {
            coef: &self.coef,
            inputs: &self.inputs,
            contact: &self.contact,
            terrain: &mut self.terrain,
            grid: &self.grid,
            wk: &self.wk,
        };
        let mut dx = [0.0; NS];
        self.now = dynamics::derivatives(self.t, &self.x, &mut env, &mut dx);
        self.now_rate = dx;
        self.now_time = self.t;
        let now = self.now;
        self.record_peaks(&now);
    }

    /// The contact evaluation at the current time.
    pub fn contact_now(&self) -> &ContactForce {
        &self.now.contact
    }

    /// Every output and calculated parameter at the current time.
    pub fn outputs(&self) -> Outputs {
        let x = &self.x;
        let now = &self.now;
        let elapsed = self.t - self.grid.t0;
        let mean = |i: usize| if elapsed > 0.0 { x[i] / elapsed } else { 0.0 };
        let a_w_rms = mean(dynamics::I_AW2).sqrt();
        let fz_mean = mean(dynamics::I_FZ);
        let fz_var = (mean(dynamics::I_FZ2) - fz_mean * fz_mean).max(0.0);
        let (dp, torque) = self.wong_reece_traction();
        let st = &self.statics;
        let e = &st.eigenvalues;
        let values: [f64; N_OUTPUTS] = [
            x[dynamics::Y1],
            x[dynamics::Y2],
            x[dynamics::V1],
            x[dynamics::V2],
            now.a1,
            now.a2,
            now.d,
            x[dynamics::X],
            now.contact.ground,
            now.contact.sinkage,
            now.contact.fz,
            now.contact.resistance,
            dp,
            torque,
            if now.contact.in_contact() { 1.0 } else { 0.0 },
            now.a_w,
            a_w_rms,
            self.running_now,
            self.running.max(),
            x[dynamics::I_AW4].max(0.0).powf(0.25),
            if a_w_rms > 0.0 {
                self.peaks.a_w / a_w_rms
            } else {
                0.0
            },
            mean(dynamics::I_A2).sqrt(),
            fz_var.sqrt() / self.coef.weight,
            mean(dynamics::I_D2).sqrt(),
            self.peaks.d,
            mean(dynamics::I_AIR),
            mean(dynamics::I_Z2).sqrt(),
            self.peaks.z.max(0.0),
            self.params.ks(),
            self.params.ct(),
            st.z0,
            st.k_soil,
            st.modes[0].frequency,
            st.modes[1].frequency,
            st.modes[0].damping_ratio,
            st.modes[1].damping_ratio,
            e[0].0,
            e[1].0,
            e[2].0,
            e[3].0,
            e[0].1,
            e[1].1,
            e[2].1,
            e[3].1,
        ];
        Outputs { values }
    }

    /// Drawbar pull N and driving torque N*m of the full Wong-Reece integral, where that is the
    /// load law in use on the point soil contact; zero otherwise.
    fn wong_reece_traction(&self) -> (f64, f64) {
        match (&self.contact, self.params.load_law) {
            (Contact::Soil { wheel, .. }, LoadLaw::WongReeceQuadrature)
                if self.now.contact.sinkage > 0.0 =>
            {
                let f = wheel.wong_reece_forces(self.now.contact.sinkage, self.inputs.s);
                (f.drawbar_pull, f.torque)
            }
            _ => (0.0, 0.0),
        }
    }

    /// Writes the dynamic state (everything not derived from the parameters) to `w`.
    pub fn save(&self, w: &mut ByteWriter) {
        w.f64(self.grid.t0);
        w.f64(self.t);
        w.f64s(&self.x);
        for v in [
            self.inputs.v,
            self.inputs.q_ext,
            self.inputs.f_ext,
            self.inputs.s,
        ] {
            w.f64(v);
        }
        w.f64(self.coef.k);
        w.f64(self.coef.c);
        w.f64(self.running_now);
        w.f64s(&self.running.to_vec());
        for v in [self.peaks.a_w, self.peaks.d, self.peaks.z] {
            w.f64(v);
        }
        match &self.terrain {
            Terrain::TimeFilter(tf) => {
                w.u64(tf.road.counter());
                w.f64(tf.road.height());
                w.i64(tf.interval);
                w.f64(tf.q_start);
                w.f64(tf.q_end);
            }
            Terrain::External(q) => w.f64(*q),
            Terrain::Profile { .. } => {}
        }
        if let Contact::Hysteretic { soil, .. } = &self.contact {
            let (first, surfaces, memory) = soil.snapshot();
            w.i64(first);
            w.f64s(&surfaces);
            w.f64s(&memory);
        }
    }

    /// Restores the dynamic state written by `save` into a simulation built from the same
    /// parameters. On error `self` is unchanged.
    pub fn restore(&mut self, r: &mut ByteReader<'_>) -> Result<(), String> {
        let mut next = self.clone();
        next.grid.t0 = r.f64()?;
        next.t = r.f64()?;
        let x = r.f64s()?;
        if x.len() != NS {
            return Err(format!(
                "state vector of {} numbers, expected {NS}",
                x.len()
            ));
        }
        next.x.copy_from_slice(&x);
        let inputs = Inputs {
            v: r.f64()?,
            q_ext: r.f64()?,
            f_ext: r.f64()?,
            s: r.f64()?,
        };
        inputs.validate().map_err(|e| e.to_string())?;
        next.inputs = inputs;
        let (k, c) = (r.f64()?, r.f64()?);
        next.set_suspension(k, c).map_err(|e| e.to_string())?;
        next.running_now = r.f64()?;
        if !next.running.restore(&r.f64s()?) {
            return Err("running-RMS buffer does not fit this model's rms_window/h_max".into());
        }
        next.peaks = Peaks {
            a_w: r.f64()?,
            d: r.f64()?,
            z: r.f64()?,
        };
        match &mut next.terrain {
            Terrain::TimeFilter(tf) => {
                let counter = r.u64()?;
                let q = r.f64()?;
                tf.road.restore(q, counter);
                tf.interval = r.i64()?;
                tf.q_start = r.f64()?;
                tf.q_end = r.f64()?;
            }
            Terrain::External(q) => *q = r.f64()?,
            Terrain::Profile { .. } => {}
        }
        if let Contact::Hysteretic { soil, .. } = &mut next.contact {
            let first = r.i64()?;
            let surfaces = r.f64s()?;
            let memory = r.f64s()?;
            soil.restore(first, surfaces, memory)?;
        }
        if !(next.t.is_finite() && next.grid.t0.is_finite() && next.x.iter().all(|v| v.is_finite()))
        {
            return Err("non-finite time or state".into());
        }
        next.refresh_now();
        *self = next;
        Ok(())
    }
}
