//! The time grid and the step control: where each internal step of an `advance` ends.
//!
//! Internal steps are fixed on a grid `t_k = t0 + k*h_max` that belongs to the model, not to
//! the master: `advance(t, h)` takes grid steps and, where `t + h` is not a grid point, a final
//! partial step that lands exactly on `t + h`; the next call first completes the grid interval.
//! Communication points that lie on the grid (1 ms and 20 ms slices of the default 1 ms grid)
//! therefore give identical grid states, and off-grid points differ only by the local error of
//! one partial step. A step also ends early, deterministically from the state alone:
//!
//! - where the wheel crosses a slope break of the piecewise-linear road (a node of the AR(1)
//!   road or of the rigid envelope), so that the scheme keeps its order on a C0 road; not where
//!   the contact force cannot feel the break (a wheel flying over it, or the hysteretic soil
//!   without soil damping, whose force comes from its own node grid): `kink_matters`;
//! - at a touchdown or lift-off predicted from the contact indicator's second-order Taylor
//!   polynomial (`dynamics::predict_crossing`): the force's singular second derivative there
//!   (`Fz ~ z^1.5` on soil, a kink on the rigid road) then falls on a step boundary;
//! - in contact, after `CONTACT_SCALE_FRACTION` of the contact's time scale `z/|z'|` (down to
//!   `h_max/16`): the steps shrink geometrically towards a lift-off and grow away from a
//!   touchdown, where the derivatives of `z^1.5` blow up; and after `h_max/2` while the rim
//!   enters or leaves the soil faster than `FAST_CONTACT_RATE` (hard impacts): `event_end`.
//!
//! A whole grid step of a flying wheel is taken by the exact flight propagator where it applies
//! (`super::flight_step`), every other step by the four ETDRK4 stages (`super::etdrk4_step`).
//!
//! The distance travelled is `X_a + v*(t - t_a)` from the start of each `advance` (the speed is
//! held over it), not a sum over internal steps: that sum's rounding would drift by up to
//! 1e-5 m over 1000 s (1e7 steps) by an amount that depends on the step, and the error would
//! not converge.
//!
//! Accuracy: the benchmark measures the RMS error of a1 on the default scenario against a run at
//! `h_max/16` (`cargo run --release --bin bench -- --only Soil/paper --reference-duration
//! 1000`); its figures, for other road seeds and speeds too, are in `packaging/README.md`
//! (Benchmark). Where the ride is chaotic (from 12 km/h on class E, over 100-1000 s) only the
//! metrics such as `a_w_rms` can be compared between step sizes.
//!
//! Over long runs that error is set by episodes of repeated long flights and hard impacts in
//! which a perturbation of the centre-of-mass velocity grows by orders of magnitude in a1
//! before it decays again: any error made shortly before is amplified. The rules
//! above keep the local errors made there small: the graded approach to lift-off, because a
//! step of length `s` ending at the singular point leaves ~`0.0024*C*s^2.5` in the wheel's
//! velocity (the error would fall only as h^2.5), and the shorter steps in hard impacts,
//! because the damper mode, excited at every road node the wheel crosses, carries their
//! fourth-order error into those episodes. The hysteretic soil's error is second order (its
//! force has a kink at every node entering or leaving contact).
//!
//! Why not an embedded adaptive scheme: the contact force is not smooth (touchdown and lift-off
//! many times a second, the damped penalty of the rigid road, the plastic memory of the
//! hysteretic soil), so an error-controlled method would reject steps at every event and its
//! step sequence, hence its result, would depend on where the master cuts time. The fastest
//! eigenvalues left to RK4 (the 100 Hz Wk low-pass, the 54 Hz wheel hop on the rigid road)
//! keep `|lambda*h| < 0.65` at 1 ms, well inside RK4's stability region (checked at the start,
//! `super::start`), and the benchmark (`src/bin/bench.rs`) measures the error against a
//! converged reference run.

use super::QuarterCarRun;
use super::flight_step::FLIGHT_MARGIN;
use crate::contact::Contact;
use crate::dynamics::{self, Instant};
use crate::error::SimError;
use crate::metrics::WkFilter;
use crate::terrain::{Terrain, TimeGrid};

/// Shortest step after a touchdown, as a fraction of `h_max`: there `Fz ~ (t - t_c)^1.5`,
/// whose derivatives blow up at `t_c`, so the steps are graded: none longer than the time
/// since touchdown (estimated as `z/z'`), down to this length (1/16, 1/16, 1/8, ... 1).
const EVENT_GRADING: f64 = 1.0 / 16.0;

/// In contact a step is at most this fraction of the contact's time scale `z/|z'|` (m, m/s
/// at the step's start), down to `EVENT_GRADING*h_max`. `Fz ~ z^1.5` has derivatives of order
/// k ~ `Fz*(z'/z)^k`, and `z/|z'|` is the time left to a lift-off just before it and the time
/// since a touchdown just after it: the steps shrink geometrically (by 0.8) towards a lift-off
/// and grow (by 1.2) away from a touchdown. A step of length `s` ending at the singular point
/// leaves ~`0.0024*C*s^2.5` in the wheel's velocity (Simpson's rule on `tau^1.5`), one that
/// ends `d` before it ~`2e-4*C*s^5/d^2.5`: without this rule the lift-offs would make the
/// largest local errors and the error would fall only as h^2.5. The same fraction grades the
/// steps after a touchdown, where a faster growth would cost accuracy on most road seeds.
const CONTACT_SCALE_FRACTION: f64 = 0.2;

/// In contact, while the rim enters or leaves the soil faster than this (|z'|, m/s), steps
/// are at most `FAST_CONTACT_STEP*h_max`. The hard impacts (|z'| up to 2.7 m/s on the
/// default road, z up to 7 cm) excite the damper mode at every road node the wheel crosses,
/// and their fourth-order error is the one that episodes of repeated long flights amplify;
/// this rate keeps the a1 error over 1000 s below 1e-5 on road seeds 1-8 at the default
/// `h_max` (README, Benchmark).
const FAST_CONTACT_RATE: f64 = 1.1;

/// Longest step in a hard impact (see `FAST_CONTACT_RATE`), as a fraction of `h_max`; a fixed
/// length of the ETDRK4 coefficient cache (`crate::scheme::EtdCache`).
pub(super) const FAST_CONTACT_STEP: f64 = 0.5;

/// Predicted contact changes closer than this fraction of `h_max` to a step's start or end do
/// not split it (the singularity then lies at the step boundary already, to that fraction).
const EVENT_MIN_STEP: f64 = 1e-3;

impl QuarterCarRun {
    /// Advances from the current time to exactly `t + h` s (`t` is the master's communication
    /// point; it must be the current time up to rounding, checked by the caller). On error
    /// (an internal step whose state would not be finite, named in the error) nothing changes:
    /// the simulation is left exactly as it was at the call.
    pub fn advance(&mut self, t: f64, h: f64) -> Result<(), SimError> {
        self.advance_checked(t, h, |_| Ok(()))
    }

    /// [`QuarterCarRun::advance`], kept only if `accept` approves the simulation it reaches (e.g.
    /// its outputs); otherwise, as on any error of the advance, the simulation returns to
    /// exactly where it was at the call, and the error is returned.
    pub fn advance_checked(
        &mut self,
        t: f64,
        h: f64,
        accept: impl FnOnce(&QuarterCarRun) -> Result<(), SimError>,
    ) -> Result<(), SimError> {
        self.restart_point();
        let result = self.advance_in_place(t, h).and_then(|()| accept(self));
        if result.is_err() {
            self.return_to_restart();
        }
        result
    }

    /// The body of [`QuarterCarRun::advance`]: on error the state is undefined (its caller
    /// returns to the start).
    #[inline(always)]
    fn advance_in_place(&mut self, t: f64, h: f64) -> Result<(), SimError> {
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
        self.anchor = (self.t, self.state()[dynamics::X]);
        // The grid interval [t_k, t_k+1) of the current time, followed from step to step: a
        // step ends at its limit or farther than `snap` before it (nodes, events and the
        // contact rules keep that distance), so only a completed grid step moves to the next.
        let mut k = match self.grid_position {
            (grid, time, k) if time == self.t && grid == self.grid => k,
            _ => self.grid.interval_of(self.t),
        };
        while target - self.t > snap {
            let next = self.grid.time(k + 1);
            let (end, on_grid) = if next > target + snap {
                (target, false)
            } else if (next - target).abs() <= snap {
                (target, true)
            } else {
                (next, true)
            };
            self.step(end, on_grid)?;
            if on_grid && self.t == end {
                k += 1;
            }
            debug_assert_eq!(k, self.grid.interval_of(self.t));
        }
        // The last step ended at `target` itself (the debug check above) unless none was due.
        if self.t != target {
            k = self.grid.interval_of(target);
        }
        self.t = target;
        self.grid_position = (self.grid, target, k);
        self.refresh_and_record();
        Ok(())
    }

    /// One step from the current time towards `limit` (a grid point when `limit_on_grid`):
    /// the first stage at the current state (kept in `now`), then a flight step where one
    /// applies, else the general ETDRK4 step, ended earlier at the road's next slope break if
    /// the contact feels it (`kink_matters`) and where the contact rules say so (`event_end`).
    fn step(&mut self, limit: f64, limit_on_grid: bool) -> Result<(), SimError> {
        let t = self.t;
        let v = self.inputs.v;
        self.terrain.prepare(t, v, &self.grid);
        self.contact.prepare(
            self.coef.r,
            self.xs[self.cur & 1][dynamics::X],
            v * (limit - t),
            &mut self.terrain,
        );
        let x = &self.xs[self.cur & 1];
        let m0 = [
            x[dynamics::Y1],
            x[dynamics::V1],
            x[dynamics::Y2],
            x[dynamics::V2],
        ];
        let x0 = x[dynamics::X];
        let mut wk0 = [0.0; WkFilter::ORDER];
        wk0.copy_from_slice(&x[dynamics::WK..dynamics::I_AW2]);
        // `now` was evaluated at this very state, time and inputs; it serves as the first stage
        // unless the time-filter road just entered a new interval (its slope changed).
        let reuse = self.now_time == t && !matches!(self.terrain, Terrain::TimeFilter(_));
        if !reuse {
            self.terrain.set_ahead(true);
            let mut env = environment!(self);
            let s = dynamics::stage::<false>(t, &m0, x0, &wk0, &mut env);
            self.terrain.set_ahead(false);
            self.now = s;
            // Valid for the current state only while it is not advanced.
            self.now_time = t;
            self.now_full = false;
        }
        if self.flight_step(limit, limit_on_grid) {
            return Ok(());
        }
        let (mut end, mut on_grid) = (limit, limit_on_grid);
        // End the step where the wheel crosses a slope break of the road, if the contact feels it.
        let snap = TimeGrid::SNAP * self.grid.h;
        let next_node = self.terrain.next_breakpoint(x0);
        if v > 0.0
            && let Some(xb) = next_node
        {
            let tb = t + (xb - x0) / v;
            if tb < end - snap && self.kink_matters(xb, tb - t, end - t) {
                end = tb;
                on_grid = false;
            }
        }
        // End it at a predicted touchdown or lift-off, on a graded mesh after a touchdown and
        // before a lift-off (see `EVENT_GRADING`, `CONTACT_SCALE_FRACTION`, `FAST_CONTACT_RATE`).
        if let Some(tau) = self.event_end(end - t) {
            end = t + tau;
            on_grid = false;
        }
        self.etdrk4_step(end, on_grid, next_node)
    }

    /// Bookkeeping of an accepted step that ended at the current time and state: the peaks
    /// of its first instant `first`, the soil memory, the step count and, at a grid point
    /// (`on_grid`), the running RMS.
    #[inline(always)]
    pub(super) fn accept_step(&mut self, first: &Instant, on_grid: bool) {
        self.record_peaks(first);
        let x = &self.xs[self.cur & 1];
        let w = dynamics::wheel_state(self.t, x, &self.inputs);
        self.contact
            .commit(self.coef.r, &w, &self.terrain, &self.grid);
        self.steps += 1;
        if on_grid {
            self.running_now = self.running.push(self.xs[self.cur & 1][dynamics::I_AW2]);
        }
    }

    /// Where a step of at most `h` s from the current state (first stage in `now`) must end
    /// early because of a contact change, as the time from its start: a touchdown or lift-off
    /// predicted by the quadratic of the contact indicator, the graded steps after a touchdown
    /// and the graded mesh before a lift-off.
    fn event_end(&self, h: f64) -> Option<f64> {
        let hg = self.grid.h;
        let tau_min = EVENT_MIN_STEP * hg;
        let c = &self.now.instant;
        let (z, rate, accel) = (c.contact.sinkage, c.contact.rate, -c.a2);
        let mut end = h;
        // The contact-scale and impact rules are for the point soil's power law (the rigid
        // road's penalty force has a kink at touchdown only; the hysteretic soil's force comes
        // from its node grid).
        let point_soil = matches!(self.contact, Contact::Soil { .. });
        if z > 0.0 && point_soil {
            // In contact: Fz ~ z^1.5 changes on the time scale z/|z'| (the time since the
            // touchdown just after it, the time left to the lift-off just before it).
            let mut cap = (EVENT_GRADING * hg).max(CONTACT_SCALE_FRACTION * z / rate.abs());
            if rate.abs() > FAST_CONTACT_RATE {
                cap = cap.min(FAST_CONTACT_STEP * hg);
            }
            if cap < end - TimeGrid::SNAP * hg {
                end = cap;
            }
        } else if rate > 0.0 && z > -rate * tau_min && z < rate * hg {
            // Just after a touchdown (or within `tau_min` before it, where the located
            // touchdown fell short by rounding): steps no longer than the time since it
            // (about `z/z'`), down to `EVENT_GRADING*h_max`.
            let cap = (EVENT_GRADING * hg).max(z / rate);
            if cap < end - TimeGrid::SNAP * hg {
                end = cap;
            }
        }
        if let Some(tc) = dynamics::predict_crossing(z, rate, accel, tau_min, end - tau_min) {
            end = tc;
        }
        (end < h).then_some(end)
    }

    /// Whether a step of `h` s from the current state (first stage in `now`) must end at
    /// the slope break of the road at `xb` m, reached after `tau_b` s. Only where the contact
    /// force feels the ground under the wheel centre: not on the hysteretic soil without soil
    /// damping (its force comes from the node grid, the centre's ground only enters
    /// multiplied by c_s), and not while the wheel flies over the break on the point soil.
    /// The flight test predicts the clearance on both sides of the break by the quadratic of
    /// the touchdown prediction and keeps the break unless both pieces stay below
    /// -`FLIGHT_MARGIN` (a touchdown in the step is then left to the event prediction).
    fn kink_matters(&mut self, xb: f64, tau_b: f64, h: f64) -> bool {
        let s1 = &self.now;
        let c = s1.instant.contact;
        match &self.contact {
            Contact::Hysteretic { c_s, .. } => *c_s != 0.0,
            Contact::Rigid { .. } => true,
            Contact::Soil { .. } => {
                // In contact, close to it, or NaN.
                if c.sinkage.is_nan() || c.sinkage >= -FLIGHT_MARGIN {
                    return true;
                }
                let v = self.inputs.v;
                let x = &self.xs[self.cur & 1];
                let (v2, a2) = (x[dynamics::V2], s1.instant.a2);
                let (x_now, y2_now) = (x[dynamics::X], x[dynamics::Y2]);
                let x_end = x_now + v * h;
                // A second break inside the step: keep the first.
                if self
                    .terrain
                    .next_breakpoint(xb)
                    .is_none_or(|x2| x2 <= x_end)
                {
                    return true;
                }
                let acc = -a2;
                let before = dynamics::predict_crossing(c.sinkage, c.rate, acc, 0.0, tau_b);
                let z_b = c.sinkage + c.rate * tau_b + 0.5 * acc * tau_b * tau_b;
                let g = self.terrain.ground(x_end, v, self.t + h, &self.grid);
                let y2_end = y2_now + v2 * h + 0.5 * a2 * h * h;
                let z_end = g.height - (y2_end - self.coef.r);
                let rate_b = g.rate - (v2 + a2 * tau_b);
                let after = dynamics::predict_crossing(z_b, rate_b, acc, 0.0, h - tau_b);
                before.is_some()
                    || after.is_some()
                    || !(z_b < -FLIGHT_MARGIN && z_end < -FLIGHT_MARGIN)
            }
        }
    }
}
