//! What the co-simulations share: the order in which a master transfers values, the motion an
//! input describes over a step (held, or extrapolated from its rates), and a run's record.

use crate::vehicle::Sample;

/// The order in which a fixed-step master transfers values at a communication point, after
/// every subsystem has stepped. The motion side is the chassis (suspension cut) or the
/// vehicle (spindle cut); the force side the corners or the terrain nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Every output read, then every input set (ecos, fmpy): a force-side output with direct
    /// feedthrough is computed with the motion of the previous communication point.
    Jacobi,
    /// Gauss-Seidel, motion first: the motion side's outputs are given to the force side
    /// before its forces are read (the forces see the current motion).
    MotionFirst,
    /// Gauss-Seidel, forces first: the force side's outputs are given to the motion side
    /// before its motion is read.
    ForceFirst,
}

impl Order {
    /// Every order.
    pub const ALL: [Order; 3] = [Order::Jacobi, Order::MotionFirst, Order::ForceFirst];

    /// A short label.
    pub fn label(self) -> &'static str {
        match self {
            Order::Jacobi => "Jacobi",
            Order::MotionFirst => "GS motion first",
            Order::ForceFirst => "GS forces first",
        }
    }
}

/// A height and a velocity given at `t0` (m, m/s), with their rates (the height's, m/s: the
/// velocity given; the acceleration, m/s^2): held over the step, or each extrapolated
/// linearly with its rate, `z + dz tau` and `v + a tau` (`tau = t - t0`; FMI's first-order
/// input derivatives). Linear in both, so that a force linearised
/// along it (`F + dF/dt tau`) and the motion it was computed on agree to the same order: a
/// quadratic term in the height would not be in the force's rate and would leave, through a
/// stiff interface, a mismatch of `k a tau^2 / 2` between the two.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// When it was given, s.
    pub t0: f64,
    /// Height, m.
    pub z: f64,
    /// The height's rate, m/s (the velocity when given; used only when extrapolated).
    pub dz: f64,
    /// Velocity, m/s.
    pub v: f64,
    /// Acceleration, m/s^2 (used only when extrapolated).
    pub a: f64,
    /// Extrapolated (true) or held (false).
    pub extrapolated: bool,
    /// When extrapolated, the height follows the velocity's ramp, `z + dz tau + a tau^2/2`
    /// (its rate `dz + a tau`), instead of its own line.
    pub curved: bool,
}

impl Motion {
    /// Height (m) and velocity (m/s) at `t` s.
    pub fn at(&self, t: f64) -> (f64, f64) {
        if !self.extrapolated {
            return (self.z, self.v);
        }
        let tau = t - self.t0;
        let bend = if self.curved {
            0.5 * self.a * tau * tau
        } else {
            0.0
        };
        (self.z + self.dz * tau + bend, self.v + self.a * tau)
    }

    /// The time derivatives of the height (m/s) and of the velocity (m/s^2) at `t` s (zero
    /// when held).
    pub fn rates(&self, t: f64) -> (f64, f64) {
        if !self.extrapolated {
            return (0.0, 0.0);
        }
        let bend = if self.curved {
            self.a * (t - self.t0)
        } else {
            0.0
        };
        (self.dz + bend, self.a)
    }

    /// Its tangent at `t0`: the same values and rates, each extrapolated on its line. A force
    /// linearised along the motion, `F + dF/dt tau`, is to first order the force on this
    /// tangent, so a prediction corrects from the tangent (from the curved motion, a stiff
    /// interface would add `k a tau^2 / 2` that the force's rate does not have).
    pub fn tangent(&self) -> Motion {
        Motion {
            curved: false,
            ..*self
        }
    }

    /// The same motion given again at `t` s (its height and velocity there, the same rates):
    /// what a receiver that echoes its input reports.
    pub fn rebased(&self, t: f64) -> Motion {
        let (z, v) = self.at(t);
        let (dz, _) = self.rates(t);
        Motion {
            t0: t,
            z,
            dz: if self.extrapolated { dz } else { self.dz },
            v,
            ..*self
        }
    }
}

/// A run's record: a sample every [`SAMPLE_EVERY`] s, the wall-clock time, and where it
/// diverged.
#[derive(Clone, Debug, Default)]
pub struct Record {
    /// The samples at `k * SAMPLE_EVERY`, k = 0, 1, ...
    pub samples: Vec<Sample>,
    /// Wall-clock seconds of the run.
    pub wall: f64,
    /// The time (s) at which the motion exceeded [`DIVERGED`], if it did.
    pub diverged: Option<f64>,
}

/// Interval of the samples, s (a multiple of every communication step of the study).
pub const SAMPLE_EVERY: f64 = 0.01;
/// Heave (m), pitch or roll (rad) beyond which a run counts as diverged.
pub const DIVERGED: f64 = 1.0;

impl Record {
    /// Takes `s` at time `t` s; false (and the time noted) if the run diverged.
    pub fn push(&mut self, t: f64, s: Sample) -> bool {
        let bad = s.hpr.iter().any(|v| v.is_nan() || v.abs() > DIVERGED)
            || s.force.iter().chain(&s.fz).any(|v| !v.is_finite());
        if bad {
            self.diverged = Some(t);
            return false;
        }
        self.samples.push(s);
        true
    }
}

/// The number of communication steps of `h` s in each sample interval, and the number of
/// sample intervals to `stop` s.
pub fn schedule(h: f64, stop: f64) -> (usize, usize) {
    (
        (SAMPLE_EVERY / h).round() as usize,
        (stop / SAMPLE_EVERY).round() as usize,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_motion_is_held_and_an_extrapolated_one_is_linear_with_its_rates() {
        let m = Motion {
            t0: 1.0,
            z: 0.01,
            dz: 0.2,
            v: 0.2,
            a: -3.0,
            extrapolated: false,
            curved: false,
        };
        assert_eq!(m.at(1.5), (0.01, 0.2));
        assert_eq!(m.rates(1.5), (0.0, 0.0));
        assert_eq!(m.rebased(1.5), Motion { t0: 1.5, ..m });
        let e = Motion {
            extrapolated: true,
            ..m
        };
        assert_eq!(e.at(1.0), (0.01, 0.2));
        let (z, v) = e.at(1.004);
        assert!(
            (z - (0.01 + 0.2 * 0.004)).abs() < 1e-16 && (v - (0.2 - 3.0 * 0.004)).abs() < 1e-15
        );
        assert_eq!(e.rates(1.004), (0.2, -3.0));
        // Curved: the height's rate is the velocity's ramp, and its tangent is the line.
        let c = Motion { curved: true, ..e };
        let (zc, _) = c.at(1.004);
        assert!((zc - z - 0.5 * -3.0 * 0.004 * 0.004).abs() < 1e-16);
        assert!((c.rates(1.004).0 - v).abs() < 1e-15);
        assert_eq!(c.tangent(), e);
        // Echoed later, it is the same motion.
        let r = e.rebased(1.002);
        let (a, b) = (r.at(1.003), e.at(1.003));
        assert!((a.0 - b.0).abs() < 1e-16 && (a.1 - b.1).abs() < 1e-15);
    }
}
