//! The outputs of the current instant: the dynamic ones from the state, the instant `now` and
//! the peaks, the calculated parameters from the static analysis.

use super::QuarterCarRun;
use crate::contact::{Contact, ContactForce};
use crate::dynamics;
use crate::jacobian::{self, Jacobian, NU, NotProvided, OutputDerivatives};
use crate::outputs::{Calculated, Outputs, Readout};
use crate::terramechanics::LoadLaw;

impl QuarterCarRun {
    /// The contact evaluation at the current time.
    pub fn contact_now(&self) -> &ContactForce {
        &self.now.instant.contact
    }

    /// Every output and calculated parameter at the current time.
    pub fn outputs(&self) -> Readout {
        Readout {
            dynamic: self.dynamic_outputs(),
            calculated: self.calculated_outputs(),
        }
    }

    /// The outputs that change with the state.
    pub fn dynamic_outputs(&self) -> Outputs {
        let x = &self.xs[self.cur & 1];
        let now = &self.now.instant;
        let elapsed = self.t - self.grid.t0;
        // The integrals are of non-negative integrands; an external solver's state may hold
        // one a rounding error below zero (e.g. -1e-137), whose mean counts as 0.
        let mean = |i: usize| {
            if elapsed > 0.0 {
                (x[i] / elapsed).max(0.0)
            } else {
                0.0
            }
        };
        let a_w_rms = mean(dynamics::I_AW2).sqrt();
        let fz_mean = mean(dynamics::I_FZ);
        let fz_var = (mean(dynamics::I_FZ2) - fz_mean * fz_mean).max(0.0);
        let (drawbar_pull, torque) = self.wong_reece_traction();
        Outputs {
            y1: x[dynamics::Y1],
            y2: x[dynamics::Y2],
            v1: x[dynamics::V1],
            v2: x[dynamics::V2],
            a1: now.a1,
            a2: now.a2,
            d: now.d,
            x: x[dynamics::X],
            q: now.contact.ground,
            z: now.contact.sinkage,
            fz: now.contact.fz,
            rc: now.contact.resistance,
            dp: drawbar_pull,
            torque,
            in_contact: now.contact.in_contact(),
            a_w: now.a_w,
            a_w_rms,
            a_w_running_rms: self.running_now,
            mtvv: self.running.max(),
            // The fourth root as two square roots: exact-rounded steps, as the chassis does.
            vdv: x[dynamics::I_AW4].max(0.0).sqrt().sqrt(),
            crest_factor: if a_w_rms > 0.0 {
                self.peaks.a_w / a_w_rms
            } else {
                0.0
            },
            a_rms: mean(dynamics::I_A2).sqrt(),
            dlc: fz_var.sqrt() / self.coef.weight,
            d_rms: mean(dynamics::I_D2).sqrt(),
            d_peak: self.peaks.d,
            airborne_fraction: mean(dynamics::I_AIR).min(1.0),
            z_rms: mean(dynamics::I_Z2).sqrt(),
            z_peak: self.peaks.z.max(0.0),
        }
    }

    /// The calculated parameters, which change only with the parameters and the suspension.
    pub fn calculated_outputs(&self) -> Calculated {
        let st = &self.statics;
        let e = &st.eigenvalues;
        Calculated {
            ks: self.spec.corner.contact.ks(),
            ct: self.spec.corner.contact.ct(),
            z0: st.z0,
            k_soil: st.k_soil,
            f_mode1: st.modes[0].frequency,
            f_mode2: st.modes[1].frequency,
            zeta_mode1: st.modes[0].damping_ratio,
            zeta_mode2: st.modes[1].damping_ratio,
            eig1_re: e[0].0,
            eig2_re: e[1].0,
            eig3_re: e[2].0,
            eig4_re: e[3].0,
            eig1_im: e[0].1,
            eig2_im: e[1].1,
            eig3_im: e[2].1,
            eig4_im: e[3].1,
        }
    }

    /// The exact Jacobian of the right-hand side and the outputs at the current time, state
    /// and inputs (`crate::jacobian`), evaluated as the current instant is (the road ahead of
    /// a node the wheel stands on).
    pub fn jacobian_now(&mut self) -> Result<Jacobian, NotProvided> {
        let x = self.xs[self.cur & 1];
        let (t, peak) = (self.t, self.peaks.a_w);
        let mut env = environment!(self);
        env.terrain.set_ahead(true);
        let j = jacobian::jacobian(t, &x, &mut env, peak);
        env.terrain.set_ahead(false);
        j
    }

    /// The time derivatives of the positions, velocities and contact force now, with the
    /// inputs changing at `input_rates` (v, q_ext, F_ext, s per second; None: held).
    pub fn output_derivatives_now(
        &mut self,
        input_rates: Option<&[f64; NU]>,
    ) -> Result<OutputDerivatives, NotProvided> {
        let x = self.xs[self.cur & 1];
        let t = self.t;
        let mut env = environment!(self);
        env.terrain.set_ahead(true);
        let d = jacobian::time_derivatives(t, &x, &mut env, input_rates);
        env.terrain.set_ahead(false);
        d
    }

    /// Drawbar pull N and driving torque N*m of the full Wong-Reece integral, where that is the
    /// load law in use on the point soil contact; zero otherwise.
    fn wong_reece_traction(&self) -> (f64, f64) {
        match (&self.contact, self.spec.corner.contact.soil.load_law) {
            (Contact::Soil { wheel, .. }, LoadLaw::WongReeceQuadrature)
                if self.now.instant.contact.sinkage > 0.0 =>
            {
                let f = wheel.wong_reece_forces(self.now.instant.contact.sinkage, self.inputs.s);
                (f.drawbar_pull, f.torque)
            }
            _ => (0.0, 0.0),
        }
    }
}
