//! The general step: the four stages of the right-hand side and their ETDRK4 combination
//! (`crate::scheme`) on the two position-velocity pairs of the mechanical state; RK4's weights
//! for the Wk filter and Simpson's rule on the stage integrands for the metric integrals,
//! which is what RK4 does to states nothing depends on.

use super::QuarterCarRun;
use crate::contact::Contact;
use crate::dynamics::{self, N_INT, State};
use crate::error::SimError;
use crate::metrics::WkFilter;
use crate::scheme::{EtdCoefficients, SIXTH};

/// The error naming the first state of `x` that is not finite after the internal step from `t`
/// to `end` s, if one is not (out of line: the step's hot path only sums the states).
#[cold]
#[inline(never)]
fn non_finite_state(x: &State, t: f64, end: f64) -> Option<SimError> {
    let i = x.iter().position(|v| !v.is_finite())?;
    Some(SimError::NonFinite {
        name: dynamics::STATE_NAMES[i],
        value: x[i],
        context: format!("after the internal step from t = {t} s to {end} s"),
    })
}

impl QuarterCarRun {
    /// The general step from the current state (its first stage in `now`) to `end` s, a grid
    /// point when `on_grid`. The step crosses no slope break of the road before `end`;
    /// `next_node` is the next one from the current position (m), up to which the point soil's
    /// stages hold the road segment.
    #[inline(always)]
    pub(super) fn etdrk4_step(
        &mut self,
        end: f64,
        on_grid: bool,
        next_node: Option<f64>,
    ) -> Result<(), SimError> {
        let t = self.t;
        let v = self.inputs.v;
        let x = &self.xs[self.cur & 1];
        let m0 = [
            x[dynamics::Y1],
            x[dynamics::V1],
            x[dynamics::Y2],
            x[dynamics::V2],
        ];
        let x0 = x[dynamics::X];
        // Distance travelled at time `tau` within the step (see `anchor`).
        let (t_a, x_a) = self.anchor;
        let travel = |tau: f64| x_a + v * (tau - t_a);
        let mut wk0 = [0.0; WkFilter::ORDER];
        wk0.copy_from_slice(&x[dynamics::WK..dynamics::I_AW2]);
        let mut i0 = [0.0; N_INT];
        i0.copy_from_slice(&x[dynamics::I_AW2..]);
        let h = end - t;
        let hh = 0.5 * h;
        let modes = self.modes;
        let etd = self.etd.get(h);
        // The step crosses no road node (it may end on one): on the point soil its stages
        // evaluate the segment as a line through the first stage's ground sample.
        if let Contact::Soil { .. } = self.contact {
            let g = &self.now.instant.contact;
            let slope = if v > 0.0 { (g.rate + m0[3]) / v } else { 0.0 };
            self.terrain
                .hold_segment(x0, next_node, g.ground, slope, travel(end));
        }
        let mut env = environment!(self);
        let s1 = &self.now;
        let free = EtdCoefficients::free(h);
        // The stages: each pair's half step, then the last stage from the second half step.
        let half = |u: &[f64; 4], f: [f64; 2]| -> [f64; 4] {
            let (yc, vc) = free.half(u[0], u[1], f[0]);
            let (d, w) = etd.half(u[2], u[3], f[1]);
            [yc, vc, d, w]
        };
        let u0 = modes.modal(m0);
        let f1 = modes.forcing(&m0, s1.instant.a1, s1.instant.a2);
        // Stage 2.
        let u2 = half(&u0, f1);
        let mut wk = [0.0; WkFilter::ORDER];
        for i in 0..WkFilter::ORDER {
            wk[i] = wk0[i] + hh * s1.wk_rate[i];
        }
        let m2 = modes.physical(u2);
        let s2 = dynamics::stage::<false>(t + hh, &m2, travel(t + hh), &wk, &mut env);
        let f2 = modes.forcing(&m2, s2.instant.a1, s2.instant.a2);
        // Stage 3.
        let u3 = half(&u0, f2);
        for i in 0..WkFilter::ORDER {
            wk[i] = wk0[i] + hh * s2.wk_rate[i];
        }
        let m3 = modes.physical(u3);
        let s3 = dynamics::stage::<false>(t + hh, &m3, travel(t + hh), &wk, &mut env);
        let f3 = modes.forcing(&m3, s3.instant.a1, s3.instant.a2);
        // Stage 4.
        let u4 = half(&u2, [2.0 * f3[0] - f1[0], 2.0 * f3[1] - f1[1]]);
        for i in 0..WkFilter::ORDER {
            wk[i] = wk0[i] + h * s3.wk_rate[i];
        }
        let m4 = modes.physical(u4);
        let s4 = dynamics::stage::<false>(end, &m4, travel(end), &wk, &mut env);
        let f4 = modes.forcing(&m4, s4.instant.a1, s4.instant.a2);
        self.terrain.release_segment();
        // Combination.
        let h6 = h * SIXTH;
        let (yc, vc) = free.full(u0[0], u0[1], [f1[0], f2[0], f3[0], f4[0]]);
        let (d, w) = etd.full(u0[2], u0[3], [f1[1], f2[1], f3[1], f4[1]]);
        let u1 = [yc, vc, d, w];
        // Written straight into the buffer that becomes the current state (the start of the
        // step is in locals): if it is the current one already and the step fails, the
        // state is garbage until the advance returns to its start, which it then does.
        let dst = self.restart.base ^ 1;
        let x1 = &mut self.xs[dst & 1];
        let m1 = modes.physical(u1);
        x1[dynamics::Y1] = m1[0];
        x1[dynamics::V1] = m1[1];
        x1[dynamics::Y2] = m1[2];
        x1[dynamics::V2] = m1[3];
        // X' = v exactly, from the anchor of this communication step.
        x1[dynamics::X] = travel(end);
        for i in 0..WkFilter::ORDER {
            x1[dynamics::WK + i] = wk0[i]
                + h6 * (s1.wk_rate[i] + 2.0 * (s2.wk_rate[i] + s3.wk_rate[i]) + s4.wk_rate[i]);
        }
        for j in 0..N_INT {
            x1[dynamics::I_AW2 + j] = i0[j]
                + h6 * (s1.integrand[j]
                    + 2.0 * (s2.integrand[j] + s3.integrand[j])
                    + s4.integrand[j]);
        }
        // A sum is finite when every term is (short of overflow, which the index search below
        // does not report); the index only on failure. The step's end instant (the next
        // step's first stage, the outputs) is checked where it is evaluated.
        if !x1.iter().sum::<f64>().is_finite()
            && let Some(e) = non_finite_state(x1, t, end)
        {
            return Err(e);
        }
        let first = s1.instant;
        self.cur = dst;
        self.t = end;
        self.accept_step(&first, on_grid);
        Ok(())
    }
}
