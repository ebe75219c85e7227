//! The chassis FMU's physics (`LunarRoverChassis`): the rover's body of
//! [`super::body`] as a rigid body in heave, pitch and roll under the four suspension forces of
//! its corners, with the crew's ISO 2631-1 ride at both seats, integrated over a communication
//! step without any FMI. The FMI side is [`crate::fmu::rover_chassis::LunarRoverChassis`]; the saved run is [`saved`].
//!
//! **Numbers.** The defaults are the Apollo LRV-class body of [`super::body`]: a loaded mass of
//! 650-700 kg (Apollo LRV data, NASA / NASM: 210 kg empty, two crew, tools and samples) less
//! four wheels, so a sprung mass of 600 kg; wheelbase 7.5 ft = 2.29 m and track 6 ft = 1.83 m
//! (the same sources). The moments of inertia and the seat positions are estimates, for no
//! value is published: the chassis as a 3.0 m x 1.1 m plate of 150 kg, two crew of about
//! 175 kg near the middle and 100 kg of payload at the ends give I_pitch = 300 kg m^2 and
//! I_roll = 85 kg m^2; the seats side by side 0.15 m aft of the centre of gravity, 0.33 m to
//! either side.
//!
//! **State.** `[z, z', theta, theta', phi, phi']` (the body's [`BodyState`], deviations from
//! static equilibrium, ISO 8855 signs: pitch positive nose down, roll positive left side up),
//! the eight Wk filter states of each seat (left, right), and the integrals of a_w^2 and a_w^4
//! of each seat and of pitch^2 and roll^2 since the start: the ride metrics are states of the
//! same ODE. The run starts at rest (every state zero).
//!
//! **A step from t to t + h.** The classical RK4 at n = ceil(h / h_max) equal sub-steps (a
//! step within [`SUBSTEP_SNAP`] of a whole number of `h_max` takes that number). Over the step
//! the force of corner i is the held input corrected by the chassis' own motion since the
//! step's start, a linear-implicit prediction of what the corner's suspension will push:
//!
//! ```text
//! F_i(tau) = F_i + k_coupling*(z_i(t) - z_i(tau)) + c_coupling*(v_i(t) - v_i(tau))
//! ```
//!
//! with `z_i`, `v_i` the height and velocity of corner i's attachment point. The corner last
//! saw the chassis at `z_i(t)`; as the body moves away its suspension force changes by the
//! suspension's stiffness and damping, which keeps the explicit force/displacement coupling
//! stable with a light body (as an interface Jacobian would). With `k_coupling = c_coupling =
//! 0` the input forces are held exactly. Peaks are sampled at sub-step ends; the running RMS
//! of each seat (for the MTVV) is fed on the fixed grid `t0 + k*h_max` of the run, the integral
//! of a_w^2 interpolated linearly between sub-step ends (so a step that is a whole number of
//! `h_max`, the usual case, feeds it exactly the sub-step ends).
//!
//! **Outputs.** The attachment points' heights and velocities, the body's motion and the
//! weighted seat accelerations are functions of the state alone (the Wk filter has no direct
//! feedthrough); the body and seat accelerations follow from the current input forces, held
//! (no correction: at a communication point the chassis is where the corners last saw it).
//!
//! **Guarantees.** Parameters are checked with messages naming the parameter, its value and
//! the allowed range (beyond the declared ranges: the seats on the body's plan, the running-RMS
//! buffer's size, and at the start of the run RK4's stability at `h_max`). A step whose state
//! or outputs would not be finite is refused with the first offending quantity and leaves the
//! run as it was.

pub mod saved;
#[cfg(test)]
mod tests;

use super::body::{Body, BodyState, HEAVE, HEAVE_RATE, PITCH, PITCH_RATE, ROLL, ROLL_RATE};
use crate::error::ParamError;
use crate::finite::FiniteValues;
use crate::metrics::running_rms::MAX_SAMPLES;
use crate::metrics::{RunningRms, WkFilter};
use crate::model_description::rover_chassis::{Inputs, Outputs, Params};
use crate::simulation::RK4_STABILITY_LIMIT;
use crate::terrain::TimeGrid;

/// Index of the first Wk filter state of each seat (left, right) in a [`ChassisState`].
pub const WK: [usize; 2] = [6, 6 + WkFilter::ORDER];
/// Index of the integral of a_w^2 of each seat, m^2/s^3.
pub const INT_AW2: [usize; 2] = [6 + 2 * WkFilter::ORDER, 7 + 2 * WkFilter::ORDER];
/// Index of the integral of a_w^4 of each seat, m^4/s^7.
pub const INT_AW4: [usize; 2] = [8 + 2 * WkFilter::ORDER, 9 + 2 * WkFilter::ORDER];
/// Index of the integral of pitch^2, rad^2*s.
pub const INT_PITCH2: usize = 10 + 2 * WkFilter::ORDER;
/// Index of the integral of roll^2, rad^2*s.
pub const INT_ROLL2: usize = 11 + 2 * WkFilter::ORDER;
/// Length of a [`ChassisState`].
pub const N: usize = 12 + 2 * WkFilter::ORDER;

/// The chassis' state: the body (`[z, z', theta, theta', phi, phi']`, m, m/s, rad, rad/s), the
/// Wk filter states of the left and right seat (m/s^2), and the metric integrals ([`INT_AW2`],
/// [`INT_AW4`], [`INT_PITCH2`], [`INT_ROLL2`]).
pub type ChassisState = [f64; N];

/// Names of the state's components, for messages.
pub const STATE_NAMES: [&str; N] = [
    "heave",
    "heave_rate",
    "pitch",
    "pitch_rate",
    "roll",
    "roll_rate",
    "Wk state 1 (left seat)",
    "Wk state 2 (left seat)",
    "Wk state 3 (left seat)",
    "Wk state 4 (left seat)",
    "Wk state 5 (left seat)",
    "Wk state 6 (left seat)",
    "Wk state 7 (left seat)",
    "Wk state 8 (left seat)",
    "Wk state 1 (right seat)",
    "Wk state 2 (right seat)",
    "Wk state 3 (right seat)",
    "Wk state 4 (right seat)",
    "Wk state 5 (right seat)",
    "Wk state 6 (right seat)",
    "Wk state 7 (right seat)",
    "Wk state 8 (right seat)",
    "integral of a_w_L^2",
    "integral of a_w_R^2",
    "integral of a_w_L^4",
    "integral of a_w_R^4",
    "integral of pitch^2",
    "integral of roll^2",
];

/// Relative tolerance (of `h_max`) within which a step counts as a whole number of `h_max`
/// (masters accumulate `t += h`: 1e-3 s may arrive as 1.0000000000000009e-3).
pub const SUBSTEP_SNAP: f64 = 1e-6;

impl Params {
    /// The rigid body of these parameters, kg, kg*m^2, m.
    pub fn body(&self) -> Body {
        Body {
            mass: self.m,
            pitch_inertia: self.i_pitch,
            roll_inertia: self.i_roll,
            wheelbase: self.wheelbase,
            track: self.track,
        }
    }

    /// The crew seats (left, right) as (x, y) from the centre of gravity, m.
    pub fn seats(&self) -> [(f64, f64); 2] {
        [(self.x_seat, self.y_seat), (self.x_seat, -self.y_seat)]
    }

    /// Checks every parameter as it is set: the declared ranges, the body
    /// ([`Body::validate`]), the seats on the body's plan (`|x_seat| <= wheelbase/2`,
    /// `y_seat <= track/2`) and the running-RMS buffer (`rms_window / h_max` samples at most
    /// [`MAX_SAMPLES`]). The error names the parameter, its value and the allowed range. The
    /// run also needs [`Params::check_stability`] (checked at its start, as the quarter car
    /// does, so that every declared value of `h_max` can be set).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_declared_ranges()?;
        self.body().validate()?;
        let half_wheelbase = self.wheelbase / 2.0;
        if self.x_seat.abs() > half_wheelbase {
            return Err(ParamError::new(
                "x_seat",
                self.x_seat,
                format!("|x_seat| <= wheelbase/2 = {half_wheelbase} m: the seats on the body"),
            ));
        }
        let half_track = self.track / 2.0;
        if self.y_seat > half_track {
            return Err(ParamError::new(
                "y_seat",
                self.y_seat,
                format!("0 <= y_seat <= track/2 = {half_track} m: the seats on the body"),
            ));
        }
        let samples = (self.rms_window / self.h_max).round();
        if samples > MAX_SAMPLES as f64 {
            return Err(ParamError::new(
                "rms_window",
                self.rms_window,
                format!(
                    "rms_window <= {MAX_SAMPLES} * h_max = {} s (the running RMS keeps one sample per h_max)",
                    MAX_SAMPLES as f64 * self.h_max
                ),
            ));
        }
        Ok(())
    }

    /// Checks that RK4 is stable at `h_max` for these parameters (their fastest mode,
    /// [`fastest_rate`], times `h_max` at most [`RK4_STABILITY_LIMIT`]); the error names
    /// `h_max` and the largest step that works.
    pub fn check_stability(&self) -> Result<(), ParamError> {
        let fastest = fastest_rate(&self.body(), self.k_coupling, self.c_coupling);
        if fastest.is_nan() || fastest * self.h_max > RK4_STABILITY_LIMIT {
            return Err(ParamError::new(
                "h_max",
                self.h_max,
                format!(
                    "h_max <= {:.3e} s for these parameters (fastest mode {fastest:.4e} 1/s, of the body on k_coupling and c_coupling or the Wk filter's 100 Hz pole; RK4 needs |lambda|*h_max <= {RK4_STABILITY_LIMIT}); reduce h_max or c_coupling, or raise the inertias",
                    RK4_STABILITY_LIMIT / fastest
                ),
            ));
        }
        Ok(())
    }
}

impl Inputs {
    /// The four suspension forces on the body, FL, FR, RL, RR, N, up, deviations from static.
    pub fn forces(&self) -> [f64; 4] {
        [self.f_fl, self.f_fr, self.f_rl, self.f_rr]
    }
}

/// The fastest rate |lambda| (1/s) of the body on the four corners' springs `k` N/m and dampers
/// `c` N*s/m (what the force prediction adds over a step). The corners lie symmetric about the
/// centre of gravity, so the springs' matrix is diagonal in heave, pitch and roll, and each
/// mode solves `lambda^2 + c*s*lambda + k*s = 0` with `s = 4/M`, `wheelbase^2/I_pitch`,
/// `track^2/I_roll`.
pub fn coupling_rate(body: &Body, k: f64, c: f64) -> f64 {
    let s = [
        4.0 / body.mass,
        body.wheelbase * body.wheelbase / body.pitch_inertia,
        body.track * body.track / body.roll_inertia,
    ];
    s.iter()
        .map(|&s| {
            let (b, q) = (c * s, k * s);
            let disc = b * b - 4.0 * q;
            if disc >= 0.0 {
                // Real roots: the faster one.
                0.5 * (b + disc.sqrt())
            } else {
                // Complex pair: |lambda|^2 = k*s.
                q.sqrt()
            }
        })
        .fold(0.0, f64::max)
}

/// The fastest rate of the explicit stages, 1/s: the body on the prediction's springs `k`
/// N/m and dampers `c` N*s/m ([`coupling_rate`]) or the Wk filter
/// ([`WkFilter::FASTEST_POLE`]).
pub fn fastest_rate(body: &Body, k: f64, c: f64) -> f64 {
    coupling_rate(body, k, c).max(WkFilter::FASTEST_POLE)
}

/// The chassis of a run: its body, seats, force prediction and integration step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chassis {
    /// The rigid body.
    pub body: Body,
    /// The seats (left, right), (x, y) m from the centre of gravity.
    pub seats: [(f64, f64); 2],
    /// Stiffness of the force prediction, N/m.
    pub k_coupling: f64,
    /// Damping of the force prediction, N*s/m.
    pub c_coupling: f64,
    /// Largest internal step, s.
    pub h_max: f64,
    /// The Wk weighting filter.
    wk: WkFilter,
}

impl Chassis {
    /// The chassis of `params` (validated, RK4 stable at their `h_max`).
    pub fn new(params: &Params) -> Result<Chassis, ParamError> {
        params.validate()?;
        params.check_stability()?;
        Ok(Chassis {
            body: params.body(),
            seats: params.seats(),
            k_coupling: params.k_coupling,
            c_coupling: params.c_coupling,
            h_max: params.h_max,
            wk: WkFilter::new(),
        })
    }

    /// The fastest rate of its explicit stages, 1/s ([`fastest_rate`]).
    pub fn fastest_rate(&self) -> f64 {
        fastest_rate(&self.body, self.k_coupling, self.c_coupling)
    }

    /// Body and seat accelerations under the forces `forces` N on the four attachment points:
    /// ([heave m/s^2, pitch rad/s^2, roll rad/s^2], [left, right seat m/s^2]).
    pub fn accelerations(&self, forces: &[f64; 4]) -> ([f64; 3], [f64; 2]) {
        let acc = self.body.accelerations(forces, 0.0);
        let seat = self.seats.map(|at| Body::point_acceleration(at, &acc));
        (acc, seat)
    }

    /// The forces of the prediction in state `x`: the held `forces` corrected by the motion of
    /// each attachment point from `anchor` (its height m and velocity m/s at the step's start).
    pub fn predicted_forces(
        &self,
        x: &ChassisState,
        forces: &[f64; 4],
        anchor: &[(f64, f64); 4],
    ) -> [f64; 4] {
        let at = self.body.attachments(&body_state(x));
        std::array::from_fn(|i| {
            forces[i]
                + self.k_coupling * (anchor[i].0 - at[i].0)
                + self.c_coupling * (anchor[i].1 - at[i].1)
        })
    }

    /// The state derivative in state `x` under the prediction from `forces` and `anchor`.
    pub fn derivative(
        &self,
        x: &ChassisState,
        forces: &[f64; 4],
        anchor: &[(f64, f64); 4],
    ) -> ChassisState {
        let s = body_state(x);
        let (acc, seat) = self.accelerations(&self.predicted_forces(x, forces, anchor));
        let mut dx = [0.0; N];
        dx[..6].copy_from_slice(&Body::derivative(&s, &acc));
        for (j, a) in seat.iter().enumerate() {
            let mut dw = [0.0; WkFilter::ORDER];
            let a_w = self.wk.derivatives_and_output(&wk_state(x, j), *a, &mut dw);
            dx[WK[j]..WK[j] + WkFilter::ORDER].copy_from_slice(&dw);
            let a_w2 = a_w * a_w;
            dx[INT_AW2[j]] = a_w2;
            dx[INT_AW4[j]] = a_w2 * a_w2;
        }
        dx[INT_PITCH2] = s[PITCH] * s[PITCH];
        dx[INT_ROLL2] = s[ROLL] * s[ROLL];
        dx
    }

    /// One classical RK4 step of `dt` s from `x` under the prediction from `forces` and
    /// `anchor`.
    pub fn rk4(
        &self,
        x: &ChassisState,
        dt: f64,
        forces: &[f64; 4],
        anchor: &[(f64, f64); 4],
    ) -> ChassisState {
        // The body's motion is autonomous over a step: the time is not needed.
        super::rk4::step(0.0, x, dt, |_, x| self.derivative(x, forces, anchor))
    }
}

/// The body's part of a chassis state.
pub fn body_state(x: &ChassisState) -> BodyState {
    std::array::from_fn(|i| x[i])
}

/// The Wk filter states of seat `j` (0 left, 1 right).
fn wk_state(x: &ChassisState, j: usize) -> [f64; WkFilter::ORDER] {
    std::array::from_fn(|i| x[WK[j] + i])
}

/// Number of equal sub-steps of at most `h_max` (to [`SUBSTEP_SNAP`]) in a step of `h` s.
pub fn substeps(h: f64, h_max: f64) -> u64 {
    let ratio = h / h_max;
    let n = (ratio - SUBSTEP_SNAP).ceil();
    if n >= 1.0 { n as u64 } else { 1 }
}

/// `sqrt(integral / elapsed)`, the RMS of a quantity whose square's integral over `elapsed` s
/// is `integral` (0 before any time has passed).
fn rms(integral: f64, elapsed: f64) -> f64 {
    if elapsed > 0.0 {
        (integral / elapsed).sqrt()
    } else {
        0.0
    }
}

/// A run of the chassis from rest.
#[derive(Clone, Debug)]
pub struct ChassisRun {
    chassis: Chassis,
    /// The run's grid `t0 + k*h_max` (t0: its start), on which the running RMS is fed.
    grid: TimeGrid,
    /// Time, s.
    t: f64,
    /// State at `t`.
    x: ChassisState,
    /// Grid points (k >= 1) whose running-RMS sample has been taken.
    sampled: i64,
    /// Running RMS of a_w at each seat (left, right) over `rms_window`.
    running: [RunningRms; 2],
    /// Peak |pitch| and |roll| at sub-step ends, rad.
    peaks: [f64; 2],
}

impl ChassisRun {
    /// The chassis of `params` at rest at time `t0` s.
    pub fn start(params: &Params, t0: f64) -> Result<ChassisRun, String> {
        let chassis = Chassis::new(params).map_err(|e| e.to_string())?;
        if !t0.is_finite() {
            return Err(format!("start time {t0} s is not finite"));
        }
        let ring = RunningRms::new(params.rms_window, params.h_max)?;
        Ok(ChassisRun {
            chassis,
            grid: TimeGrid {
                t0,
                h: params.h_max,
            },
            t: t0,
            x: [0.0; N],
            sampled: 0,
            running: [ring.clone(), ring],
            peaks: [0.0; 2],
        })
    }

    /// The chassis.
    pub fn chassis(&self) -> &Chassis {
        &self.chassis
    }

    /// Time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The state now.
    pub fn state(&self) -> &ChassisState {
        &self.x
    }

    /// Peak |pitch| and |roll| so far, rad.
    pub fn peaks(&self) -> [f64; 2] {
        self.peaks
    }

    /// The outputs now under the input forces `forces` N (held: no prediction at a
    /// communication point).
    pub fn outputs(&self, forces: &[f64; 4]) -> Outputs {
        let x = &self.x;
        let [fl, fr, rl, rr] = self.chassis.body.attachments(&body_state(x));
        let elapsed = self.t - self.grid.t0;
        let mut o = Outputs {
            z_fl: fl.0,
            v_fl: fl.1,
            z_fr: fr.0,
            v_fr: fr.1,
            z_rl: rl.0,
            v_rl: rl.1,
            z_rr: rr.0,
            v_rr: rr.1,
            heave: x[HEAVE],
            pitch: x[PITCH],
            roll: x[ROLL],
            heave_rate: x[HEAVE_RATE],
            pitch_rate: x[PITCH_RATE],
            roll_rate: x[ROLL_RATE],
            // Set by `force_outputs`.
            a_heave: 0.0,
            a_pitch: 0.0,
            a_roll: 0.0,
            a_seat_l: 0.0,
            a_seat_r: 0.0,
            a_w_l: 0.0,
            a_w_r: 0.0,
            a_w_rms_l: rms(x[INT_AW2[0]], elapsed),
            a_w_rms_r: rms(x[INT_AW2[1]], elapsed),
            vdv_l: x[INT_AW4[0]].sqrt().sqrt(),
            vdv_r: x[INT_AW4[1]].sqrt().sqrt(),
            mtvv_l: self.running[0].max(),
            mtvv_r: self.running[1].max(),
            pitch_rms: rms(x[INT_PITCH2], elapsed),
            roll_rms: rms(x[INT_ROLL2], elapsed),
            pitch_peak: self.peaks[0],
            roll_peak: self.peaks[1],
        };
        self.force_outputs(&mut o, forces);
        o
    }

    /// Sets the outputs of `o` that depend on the input forces `forces` N (the body's and the
    /// seats' accelerations and the weighted ones; the others are functions of the state).
    fn force_outputs(&self, o: &mut Outputs, forces: &[f64; 4]) {
        let (acc, seat) = self.chassis.accelerations(forces);
        let a_w: [f64; 2] =
            std::array::from_fn(|j| self.chassis.wk.output(&wk_state(&self.x, j), seat[j]));
        [o.a_heave, o.a_pitch, o.a_roll] = acc;
        [o.a_seat_l, o.a_seat_r] = seat;
        [o.a_w_l, o.a_w_r] = a_w;
    }

    /// The outputs now under new input forces `forces` N, from `now`, the outputs now under
    /// others, all finite (only the outputs the forces change are evaluated), if every one is
    /// finite.
    pub fn checked_outputs_from(
        &self,
        now: &Outputs,
        forces: &[f64; 4],
    ) -> Result<Outputs, String> {
        let mut o = *now;
        self.force_outputs(&mut o, forces);
        // The others are those of `now`, finite: only these can have become infinite (named
        // in the table's order, as the check of every output would).
        let bad = [
            ("a_heave", o.a_heave),
            ("a_pitch", o.a_pitch),
            ("a_roll", o.a_roll),
            ("a_seat_L", o.a_seat_l),
            ("a_seat_R", o.a_seat_r),
            ("a_w_L", o.a_w_l),
            ("a_w_R", o.a_w_r),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite());
        crate::finite::check(bad, || format!("at t = {} s", self.t)).map_err(|e| e.to_string())?;
        Ok(o)
    }

    /// The outputs now under `forces`, if every one is finite (else the error names the first
    /// that is not).
    pub fn checked_outputs(&self, forces: &[f64; 4]) -> Result<Outputs, String> {
        let o = self.outputs(forces);
        o.check_finite(|| format!("at t = {} s", self.t))
            .map_err(|e| e.to_string())?;
        Ok(o)
    }

    /// The step from `t` s (the run's time, to the master's rounding) to `t + h` under the held
    /// input forces `forces` N with the prediction of the module documentation; returns the
    /// outputs at `t + h`. On error (a state or an output that would not be finite, named) the
    /// run is exactly as it was.
    pub fn step(&mut self, t: f64, h: f64, forces: &[f64; 4]) -> Result<Outputs, String> {
        if !(h.is_finite() && h > 0.0 && t.is_finite()) {
            return Err(format!(
                "step of {h} s from t = {t} s (allowed: h finite and > 0)"
            ));
        }
        let before = (self.t, self.x, self.sampled, self.peaks);
        for ring in &mut self.running {
            ring.checkpoint();
        }
        let result = self.advance(t, h, forces);
        if result.is_err() {
            (self.t, self.x, self.sampled, self.peaks) = before;
            for ring in &mut self.running {
                ring.rollback();
            }
        }
        result
    }

    /// The body of [`ChassisRun::step`], which undoes it on error.
    fn advance(&mut self, t: f64, h: f64, forces: &[f64; 4]) -> Result<Outputs, String> {
        let chassis = self.chassis;
        let anchor = chassis.body.attachments(&body_state(&self.x));
        let n = substeps(h, chassis.h_max);
        let dt = h / n as f64;
        let (mut x, mut t_prev) = (self.x, t);
        for j in 1..=n {
            let next = chassis.rk4(&x, dt, forces, &anchor);
            let t_next = if j == n { t + h } else { t + j as f64 * dt };
            self.peaks[0] = self.peaks[0].max(next[PITCH].abs());
            self.peaks[1] = self.peaks[1].max(next[ROLL].abs());
            self.sample_running(t_prev, &x, t_next, &next);
            (x, t_prev) = (next, t_next);
        }
        let end = t + h;
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "{} = {} is not a finite number at t = {end} s",
                STATE_NAMES[i], x[i]
            ));
        }
        self.t = end;
        self.x = x;
        self.checked_outputs(forces)
    }

    /// Feeds the running RMS of both seats with the grid points in (`t0`, `t1`], the integral of
    /// a_w^2 interpolated linearly between the states `x0` at `t0` and `x1` at `t1`.
    fn sample_running(&mut self, t0: f64, x0: &ChassisState, t1: f64, x1: &ChassisState) {
        let reached = self.grid.interval_of(t1).max(0);
        let span = t1 - t0;
        while self.sampled < reached {
            self.sampled += 1;
            let tk = self.grid.time(self.sampled);
            let frac = if span > 0.0 {
                ((tk - t0) / span).clamp(0.0, 1.0)
            } else {
                1.0
            };
            for (j, ring) in self.running.iter_mut().enumerate() {
                let (i0, i1) = (x0[INT_AW2[j]], x1[INT_AW2[j]]);
                ring.push(i0 + (i1 - i0) * frac);
            }
        }
    }
}
