//! A mass on a linear spring and damper driven by a force: the physics of `SpringDamper`, the
//! workspace's test model of the generic FMU suites (no part of the product). Integrated with
//! the trapezoidal rule (A-stable, second order, exact for the energy of the undamped
//! oscillator) on substeps of at most [`H_MAX`].

use crate::error::ParamError;

/// Longest substep, s.
pub const H_MAX: f64 = 1e-3;
/// Longest communication step, s (at most 1e7 substeps per step).
pub const STEP_MAX: f64 = 1e4;

/// The oscillator: mass, stiffness and damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillator {
    /// Mass, kg (positive).
    pub m: f64,
    /// Spring stiffness, N/m (at least 0).
    pub k: f64,
    /// Damping coefficient, N*s/m (at least 0).
    pub c: f64,
}

/// Position (m) and velocity (m/s) of the mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Position, m.
    pub x: f64,
    /// Velocity, m/s.
    pub v: f64,
}

impl Oscillator {
    /// The oscillator, if its values are physical: `m` finite and positive, `k` and `c`
    /// finite and at least 0 (the error names the first that is not).
    pub fn new(m: f64, k: f64, c: f64) -> Result<Oscillator, ParamError> {
        if !(m.is_finite() && m > 0.0) {
            return Err(ParamError::new("m", m, "finite, m > 0"));
        }
        for (name, value) in [("k", k), ("c", c)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ParamError::new(name, value, format!("finite, {name} >= 0")));
            }
        }
        Ok(Oscillator { m, k, c })
    }

    /// The motion `h` s (finite, 0 <= h <= [`STEP_MAX`]) after `from` under the constant force
    /// `f` N; an error for a step outside that range or a motion that is no longer finite.
    pub fn advance(&self, from: Motion, f: f64, h: f64) -> Result<Motion, String> {
        if !(h.is_finite() && (0.0..=STEP_MAX).contains(&h)) {
            return Err(format!("step h = {h} s (allowed: 0 <= h <= {STEP_MAX} s)"));
        }
        let n = (h / H_MAX).ceil().max(1.0) as u64;
        let dt = h / n as f64;
        let mut z = from;
        for _ in 0..n {
            z = self.trapezoid(z, f, dt);
        }
        if z.x.is_finite() && z.v.is_finite() {
            Ok(z)
        } else {
            Err(format!(
                "the motion x = {} m, v = {} m/s is not finite after the step of {h} s",
                z.x, z.v
            ))
        }
    }

    /// One trapezoidal step of `dt` s: `(I - dt/2 A) z1 = (I + dt/2 A) z0 + dt b` for
    /// `z' = A z + b`, `A = [[0, 1], [-k/m, -c/m]]`, `b = [0, f/m]`, solved in closed form.
    fn trapezoid(&self, z: Motion, f: f64, dt: f64) -> Motion {
        let (km, cm) = (self.k / self.m, self.c / self.m);
        let half = 0.5 * dt;
        let r1 = z.x + half * z.v;
        let r2 = z.v - half * (km * z.x + cm * z.v) + dt * f / self.m;
        let det = 1.0 + half * cm + half * half * km;
        Motion {
            x: ((1.0 + half * cm) * r1 + half * r2) / det,
            v: (r2 - half * km * r1) / det,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_undamped_oscillator_keeps_its_period_and_amplitude() {
        let o = Oscillator::new(1.0, 4.0 * std::f64::consts::PI.powi(2), 0.0).unwrap();
        let z = o.advance(Motion { x: 0.1, v: 0.0 }, 0.0, 1.0).unwrap();
        assert!((z.x - 0.1).abs() < 1e-5, "{z:?}");
        assert!(z.v.abs() < 1e-3, "{z:?}");
    }

    #[test]
    fn a_constant_force_settles_at_its_static_deflection() {
        let o = Oscillator::new(2.0, 100.0, 40.0).unwrap();
        let z = o.advance(Motion { x: 0.0, v: 0.0 }, 5.0, 10.0).unwrap();
        assert!((z.x - 0.05).abs() < 1e-9 && z.v.abs() < 1e-9, "{z:?}");
    }

    #[test]
    fn unphysical_values_and_steps_are_refused_by_name() {
        assert_eq!(Oscillator::new(0.0, 1.0, 1.0).unwrap_err().name, "m");
        assert_eq!(Oscillator::new(1.0, -1.0, 1.0).unwrap_err().name, "k");
        assert_eq!(Oscillator::new(1.0, 1.0, f64::NAN).unwrap_err().name, "c");
        let o = Oscillator::new(1.0, 1.0, 1.0).unwrap();
        let z = Motion { x: 0.0, v: 0.0 };
        assert!(o.advance(z, 0.0, -1.0).is_err());
        assert!(o.advance(z, 0.0, 2.0 * STEP_MAX).is_err());
        assert_eq!(o.advance(z, 0.0, 0.0), Ok(z));
    }
}
