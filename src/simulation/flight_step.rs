//! The flight step: a whole grid step of a flying wheel (point soil and rigid road) by the
//! exact propagator of the linear flight dynamics and the Wk filter (`crate::flight`), taken
//! only where the wheel is shown to stay clear of the ground over the step.

use super::QuarterCarRun;
use crate::contact::Contact;
use crate::dynamics::{self, N_INT};
use crate::flight::{FlightPropagator, N_LIN};
use crate::scheme::SIXTH;
use crate::terrain::TimeGrid;

/// Clearance m below which a wheel in flight counts as possibly touching down within a step
/// (covers the error of the quadratic clearance prediction, about jerk*h^3/6 ~ 1e-7 m).
pub(super) const FLIGHT_MARGIN: f64 = 1e-5;

impl QuarterCarRun {
    /// The flight propagators for the current suspension, where the contact model uses them.
    pub(super) fn flight_propagator(&self) -> Option<FlightPropagator> {
        match self.contact {
            Contact::Soil { .. } | Contact::Rigid { .. } => {
                FlightPropagator::new(&self.coef, &self.wk, self.grid.h)
            }
            Contact::Hysteretic { .. } => None,
        }
    }

    /// A whole grid step from the current state (first stage in `now`) to `end` by the exact
    /// flight propagator (`flight`), taken only when the wheel is clear of the ground by more
    /// than `FLIGHT_MARGIN` at the start, at the middle, at the end and over every slope break
    /// of the road in between, and the quadratic prediction of the clearance stays below
    /// -`FLIGHT_MARGIN`; the metric integrals by Simpson's rule on the start, middle and end.
    /// Returns false, having changed nothing, where the general step is needed.
    pub(super) fn flight_step(&mut self, end: f64, on_grid: bool) -> bool {
        let Some(fp) = &self.flight else {
            return false;
        };
        let t = self.t;
        let hg = self.grid.h;
        let now = self.now.instant;
        let c = now.contact;
        if !on_grid
            || ((end - t) - fp.h).abs() > TimeGrid::SNAP * hg
            || !(c.fz == 0.0 && c.sinkage < -FLIGHT_MARGIN)
            || dynamics::predict_crossing(c.sinkage + FLIGHT_MARGIN, c.rate, -now.a2, 0.0, hg)
                .is_some()
        {
            return false;
        }
        let x = &self.xs[self.cur & 1];
        let mut x0 = [0.0; N_LIN];
        x0[..4].copy_from_slice(&x[dynamics::Y1..=dynamics::V2]);
        x0[4..].copy_from_slice(&x[dynamics::WK..dynamics::I_AW2]);
        let f_ext = self.inputs.f_ext;
        let mid = fp.mid_point(&x0, f_ext);
        let x1 = fp.full.apply(&x0, f_ext);
        let v = self.inputs.v;
        let (t_a, x_a) = self.anchor;
        let travel = |tau: f64| x_a + v * (tau - t_a);
        let r = self.coef.r;
        // The wheel's height over the step: the parabola through the three exact points (its
        // error, ~jerk*h^3/72, is far below the margin), as y0 + p1*u + p2*u^2, u in [0, 1].
        let (y0, ym, y1) = (x0[2], mid.y2, x1[2]);
        let (p1, p2) = (-3.0 * y0 + 4.0 * ym - y1, 2.0 * (y0 - 2.0 * ym + y1));
        // The clearance is the ground (linear in time between slope breaks) minus the rim:
        // a quadratic in u on each piece between breaks; its largest value on every piece
        // must stay below -FLIGHT_MARGIN.
        let (x_start, x_end) = (travel(t), travel(end));
        // The end state and its instant (the next step's first stage and the outputs at the
        // communication point, which `advance` then does not evaluate again).
        // On failure `now` is evaluated again at the start (rare: ~1 in 3000 flight steps).
        let i0 = self.now.integrand;
        self.now = Self::full_stage_at(&mut environment!(self), end, &x1, x_end);
        self.now_time = end;
        self.now_full = true;
        let at_end = self.now.instant.contact;
        let mut clear = at_end.fz == 0.0;
        let mut ua = 0.0;
        let mut za = c.sinkage;
        let mut xb = x_start;
        while clear {
            let (ub, zb) = match self.terrain.next_breakpoint(xb) {
                Some(b) if b < x_end => {
                    let tb = t + (b - x_start) / v;
                    let ub = (tb - t) / (end - t);
                    let Some(g) =
                        self.contact
                            .ground_height(b, v, tb, &mut self.terrain, &self.grid)
                    else {
                        clear = false;
                        break;
                    };
                    xb = b;
                    (ub, g - (y0 + (p1 + p2 * ub) * ub - r))
                }
                _ => (1.0, at_end.sinkage),
            };
            // z(u) = za + s*(u - ua) - p2*(u - ua)*(u - ub) on [ua, ub].
            let s = (zb - za) / (ub - ua).max(f64::MIN_POSITIVE);
            let mut top = za.max(zb);
            if p2 > 0.0 {
                let u = 0.5 * (ua + ub) + s / (2.0 * p2);
                if u > ua && u < ub {
                    top = top.max(za + s * (u - ua) - p2 * (u - ua) * (u - ub));
                }
            }
            // (NaN counts as touching.)
            if top.is_nan() || top >= -FLIGHT_MARGIN {
                clear = false;
            }
            if ub >= 1.0 {
                break;
            }
            (ua, za) = (ub, zb);
        }
        let h = end - t;
        let im = Self::airborne_integrand(mid.a_w, mid.a1, mid.d);
        let i1 = &self.now.integrand;
        let h6 = h * SIXTH;
        let mut integrals = [0.0; N_INT];
        for j in 0..N_INT {
            integrals[j] =
                self.xs[self.cur & 1][dynamics::I_AW2 + j] + h6 * (i0[j] + 4.0 * im[j] + i1[j]);
        }
        let sum = x1.iter().sum::<f64>() + x_end + integrals.iter().sum::<f64>();
        if !(clear && sum.is_finite()) {
            self.refresh_now();
            return false;
        }
        // Every state is written (the buffer may hold the advance's start).
        let next = self.next_state();
        next[dynamics::Y1..=dynamics::V2].copy_from_slice(&x1[..4]);
        next[dynamics::X] = x_end;
        next[dynamics::WK..dynamics::I_AW2].copy_from_slice(&x1[4..]);
        next[dynamics::I_AW2..].copy_from_slice(&integrals);
        self.t = end;
        self.accept_step(&now, on_grid);
        true
    }

    /// Integrands of the metric integrals for a flying wheel with weighted and unweighted
    /// sprung accelerations `a_w`, `a1` m/s^2 and suspension deflection `d` m.
    fn airborne_integrand(a_w: f64, a1: f64, d: f64) -> dynamics::Integrands {
        let aw2 = a_w * a_w;
        [aw2, aw2 * aw2, a1 * a1, 0.0, 0.0, d * d, 0.0, 1.0]
    }
}
