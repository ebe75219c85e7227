//! The quarter car under an external solver (FMI Model Exchange): the solver sets the time and
//! the state vector, and reads back its derivatives and the event indicators; the simulation's
//! own stepping is not used.
//!
//! The right-hand side is the one the Co-Simulation stepper integrates (`dynamics::stage`),
//! with every output. It switches where the contact starts or stops carrying load and where the
//! slope of a piecewise-linear road jumps, so there are three event indicators (continuous,
//! their sign changing exactly at those switches):
//!
//! 0. the penetration of the rim into the ground (sinkage; the rigid road's `delta`):
//!    touchdown and lift-off;
//! 1. with contact damping (rigid road: `ct`; soil: `c_s > 0`), the contact force before its
//!    clamp at zero, `P(max(z, 0)) + D*rate`: where the damper pulls the force to zero while
//!    the rim still penetrates; else the constant 1;
//! 2. on piecewise-linear roads (AR(1), and the rigid wheel's envelope), the next road node
//!    ahead minus X: the discrete state [`ContinuousTime::next_breakpoint`] moves to the
//!    following node at the event; else the constant 1.
//!
//! What the Co-Simulation stepper tracks along its own steps (the peaks, the running RMS fed
//! at every grid point) is sampled here at the points the solver accepts
//! ([`QuarterCarRun::completed_integrator_step`]); the metric integrals are states, integrated
//! by the solver with the vehicle.
//!
//! Not every contact model and road can run so ([`QuarterCarRun::check_continuous_time`]): the
//! hysteretic soil's node memory is path-dependent (it would have to be committed at points
//! the solver may still reject, and its force has a kink at every node that enters or leaves
//! the rim), and the time-filter road is driven by white noise drawn per grid step.

use super::QuarterCarRun;
use crate::contact::Contact;
use crate::dynamics::{self, NS, State};
use crate::error::SimError;
use crate::params::{ContactModel, RoadMethod};
use crate::vehicle::QuarterCarSpec;

/// Number of event indicators.
pub const N_EVENT_INDICATORS: usize = 3;

/// Relative distance to a road node, in node spacings, within which the wheel is on it (the
/// root finders of solvers locate an indicator's zero to far better than this).
const ON_NODE: f64 = 1e-6;

/// Margin of [`QuarterCarRun::reachable_distance`], m (3.3 s at the speed limit).
pub const REACH_MARGIN: f64 = 100.0;

/// The discrete state and the sampling bookkeeping of a run under an external solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContinuousTime {
    /// The next node of a piecewise-linear road ahead of the wheel, m (infinite on smooth and
    /// time-domain roads): event indicator 2 is its distance from X.
    pub next_breakpoint: f64,
    /// Grid points (`t0 + k*h_max`, k >= 1) whose running-RMS sample has been taken.
    pub sampled: i64,
    /// Time of the last accepted point, s.
    pub last_t: f64,
    /// The integral of a_w^2 there, m^2/s^3.
    pub last_aw2: f64,
}

/// Nominal value of every state: 1 (the states are of order 0.01 .. 10 in SI units, and a
/// solver's absolute tolerance scaled by 1 is right for all of them).
pub const NOMINALS: State = [1.0; NS];

impl QuarterCarRun {
    /// Whether the quarter car `spec` can run under an external solver; the error says why not.
    pub fn check_continuous_time(spec: &QuarterCarSpec) -> Result<(), SimError> {
        if spec.corner.contact.model == ContactModel::SoilHysteretic {
            return Err(SimError::Unsupported(
                "contact_model = soil_hysteretic cannot run in Model Exchange: its node memory is path-dependent (committed at accepted steps, which an external solver may still reject) and its force kinks at every node entering or leaving the rim; use Co-Simulation".into(),
            ));
        }
        if spec.corner.road.method == RoadMethod::TimeFilter {
            return Err(SimError::Unsupported(
                "road_method = time_filter cannot run in Model Exchange: it is driven by white noise drawn per internal grid step, so it has no right-hand side an external solver can evaluate; use ar1, harmonic or external, or Co-Simulation".into(),
            ));
        }
        Ok(())
    }

    /// Starts the continuous-time bookkeeping at the current time and state (after
    /// [`QuarterCarRun::start`]; refuses what [`QuarterCarRun::check_continuous_time`] refuses).
    pub fn enter_continuous_time(&mut self) -> Result<(), SimError> {
        QuarterCarRun::check_continuous_time(&self.spec)?;
        let x = self.state()[dynamics::X];
        self.continuous = Some(ContinuousTime {
            next_breakpoint: self.breakpoint_after(x),
            sampled: self.grid.interval_of(self.t).max(0),
            last_t: self.t,
            last_aw2: self.state()[dynamics::I_AW2],
        });
        Ok(())
    }

    /// The continuous-time bookkeeping, if the run is under an external solver.
    pub fn continuous_time(&self) -> Option<&ContinuousTime> {
        self.continuous.as_ref()
    }

    /// The first road node strictly ahead of `x` m (infinite if the road has none).
    pub(super) fn breakpoint_after(&self, x: f64) -> f64 {
        self.terrain.next_breakpoint(x).unwrap_or(f64::INFINITY)
    }

    /// Sets the time, s (finite and not before the start: checked by the caller). The instant
    /// is evaluated again when next read.
    pub fn set_time_continuous(&mut self, t: f64) {
        self.t = t;
        self.now_time = f64::NAN;
    }

    /// Sets the state vector (layout in `dynamics`); every value must be finite. The instant
    /// is evaluated again when next read. On error nothing changes.
    pub fn set_state_continuous(&mut self, x: &[f64]) -> Result<(), SimError> {
        if x.len() != NS {
            return Err(SimError::Step(format!(
                "{} continuous states given, the model has {NS}",
                x.len()
            )));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Step(format!(
                "state {} = {} is not finite",
                dynamics::STATE_NAMES[i],
                x[i]
            )));
        }
        // The road is generated in distance from X0 on: a position far beyond what the speed
        // limit reaches would make the FMU generate road up to it (a hang for X = 1e12 m).
        let (low, high) = self.reachable_distance();
        let distance = x[dynamics::X];
        if !(low..=high).contains(&distance) {
            return Err(SimError::Step(format!(
                "state X = {} m is not a position this run can reach by t = {} s (allowed: {low} m <= X <= {high} m: X0 - {REACH_MARGIN} m to X0 + {} m/s * elapsed + {REACH_MARGIN} m)",
                crate::error::Number(distance),
                self.t,
                crate::params::V_LIMIT
            )));
        }
        self.xs[self.cur & 1].copy_from_slice(x);
        self.now_time = f64::NAN;
        Ok(())
    }

    /// The positions X, m, that a state of this run may hold at the current time: from X0
    /// back by `REACH_MARGIN` to what the speed limit reaches, plus the margin (a solver's
    /// trial states and a time set after the states stay far inside).
    pub fn reachable_distance(&self) -> (f64, f64) {
        let x0 = self.spec.corner.x0;
        let elapsed = (self.t - self.grid.t0).max(0.0);
        (
            x0 - REACH_MARGIN,
            x0 + crate::params::V_LIMIT * elapsed + REACH_MARGIN,
        )
    }

    /// Whether the instant is that of the current time and state.
    pub fn is_current(&self) -> bool {
        self.now_full && self.now_time == self.t
    }

    /// Evaluates the instant at the current time and state, if it is not current.
    pub fn refresh_continuous(&mut self) {
        if !self.is_current() {
            self.refresh_now();
        }
    }

    /// The derivatives of the state vector at the evaluated instant
    /// ([`QuarterCarRun::refresh_continuous`] first).
    pub fn derivatives_now(&self) -> State {
        let x = self.state();
        let s = &self.now;
        let mut dx = [0.0; NS];
        dx[dynamics::Y1] = x[dynamics::V1];
        dx[dynamics::V1] = s.instant.a1;
        dx[dynamics::Y2] = x[dynamics::V2];
        dx[dynamics::V2] = s.instant.a2;
        dx[dynamics::X] = self.inputs.v;
        dx[dynamics::WK..dynamics::I_AW2].copy_from_slice(&s.wk_rate);
        dx[dynamics::I_AW2..].copy_from_slice(&s.integrand);
        dx
    }

    /// The event indicators at the evaluated instant ([`QuarterCarRun::refresh_continuous`]
    /// first); see the module documentation.
    pub fn event_indicators_now(&self) -> [f64; N_EVENT_INDICATORS] {
        let c = &self.now.instant.contact;
        let unclamped = |damping: f64, load: f64| {
            if c.fz > 0.0 {
                c.fz
            } else {
                load + damping * c.rate
            }
        };
        let force = match &self.contact {
            Contact::Rigid { kt, ct } if *ct > 0.0 => unclamped(*ct, kt * c.sinkage.max(0.0)),
            Contact::Soil { wheel, c_s } if *c_s > 0.0 => {
                unclamped(*c_s, wheel.vertical_load(c.sinkage.max(0.0), self.inputs.s))
            }
            _ => 1.0,
        };
        let x = self.state()[dynamics::X];
        let next = match &self.continuous {
            Some(ct) => ct.next_breakpoint,
            None => self.breakpoint_after(x),
        };
        let road = if next.is_finite() { next - x } else { 1.0 };
        [c.sinkage, force, road]
    }

    /// The event update at the current time and state: the road node the wheel reached (or
    /// passed) is left behind, the next one ahead becomes the discrete state. Changes no
    /// continuous state, and neither the right-hand side nor the outputs (only event indicator
    /// 2, which is evaluated on demand).
    pub fn event_update(&mut self) {
        let x = self.state()[dynamics::X];
        let dx = self.spec.corner.road.dx_road;
        let next = match &self.continuous {
            Some(ct) if ct.next_breakpoint.is_finite() => ct.next_breakpoint,
            _ => return,
        };
        if next - x <= ON_NODE * dx {
            // On the node or past it: the next node beyond both.
            let after = self.breakpoint_after(x.max(next));
            if let Some(ct) = &mut self.continuous {
                ct.next_breakpoint = after;
            }
        }
    }

    /// The solver accepted the current time and state as a point of the trajectory: counts
    /// the instant in the peaks and takes the running-RMS samples of the grid points passed
    /// since the last accepted point (the integral of a_w^2 interpolated linearly in time
    /// between the two points).
    pub fn completed_integrator_step(&mut self) {
        self.refresh_continuous();
        let now = self.now.instant;
        self.record_peaks(&now);
        let Some(mut ct) = self.continuous else {
            return;
        };
        // The samples never decrease (the integral's integrand is a square), even where a
        // solver's state has it fall by a rounding error.
        let aw2 = self.state()[dynamics::I_AW2].max(ct.last_aw2);
        let reached = self.grid.interval_of(self.t).max(0);
        let span = self.t - ct.last_t;
        while ct.sampled < reached {
            ct.sampled += 1;
            let tk = self.grid.time(ct.sampled);
            let frac = if span > 0.0 {
                ((tk - ct.last_t) / span).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let sample = ct.last_aw2 + (aw2 - ct.last_aw2) * frac;
            self.running_now = self.running.push(sample);
        }
        ct.last_t = self.t;
        ct.last_aw2 = aw2;
        self.continuous = Some(ct);
    }
}
