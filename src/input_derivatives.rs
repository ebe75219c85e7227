//! Time derivatives of the inputs over one communication step (what a Co-Simulation master
//! passes with `fmi2SetRealInputDerivatives`): over the step from `tc`, an input is the Taylor
//! polynomial `u(tc + tau) = u + u'*tau + u''*tau^2/2` instead of the value held.

use crate::error::Number;
use crate::model_description::quarter_car::RealInput;
use crate::params::Inputs;

/// Highest derivative order accepted.
pub const MAX_ORDER: i32 = 2;

/// The first and second time derivatives of each continuous input (all zero: held inputs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InputDerivatives {
    /// Of the speed `v`: m/s^2, m/s^3.
    pub v: [f64; 2],
    /// Of the external road height `q_ext`: m/s, m/s^2.
    pub q_ext: [f64; 2],
    /// Of the external force `F_ext`: N/s, N/s^2.
    pub f_ext: [f64; 2],
    /// Of the slip `s`: 1/s, 1/s^2.
    pub s: [f64; 2],
}

impl InputDerivatives {
    /// The derivatives of `input` (every Real input of the table has them).
    fn slot(&mut self, input: RealInput) -> &mut [f64; 2] {
        match input {
            RealInput::v => &mut self.v,
            RealInput::q_ext => &mut self.q_ext,
            RealInput::F_ext => &mut self.f_ext,
            RealInput::s => &mut self.s,
        }
    }

    /// Sets the derivative of order `order` (1 or 2) of `input` to `value` (finite).
    pub fn set(&mut self, input: RealInput, order: i32, value: f64) -> Result<(), String> {
        let name = input.name();
        if !(1..=MAX_ORDER).contains(&order) {
            return Err(format!(
                "order {order} for '{name}' (allowed: 1 ..= {MAX_ORDER}; order 0 is the value, set with fmi2SetReal)"
            ));
        }
        if !value.is_finite() {
            return Err(format!(
                "derivative of order {order} of '{name}' = {value} is not a finite number"
            ));
        }
        self.slot(input)[(order - 1) as usize] = value;
        Ok(())
    }

    /// Forgets the derivatives of `input` (a new value was set for it).
    pub fn clear(&mut self, input: RealInput) {
        *self.slot(input) = [0.0; 2];
    }

    /// True if every derivative is zero (the inputs are held).
    pub fn is_zero(&self) -> bool {
        self.all().iter().all(|d| *d == 0.0)
    }

    /// True if only `q_ext` moves, at a constant rate: the road ramp is then exact over the
    /// whole step.
    pub fn only_linear_road(&self) -> bool {
        self.v == [0.0; 2] && self.f_ext == [0.0; 2] && self.s == [0.0; 2] && self.q_ext[1] == 0.0
    }

    /// The eight values, in the order v, q_ext, F_ext, s (first, second derivative each).
    pub fn all(&self) -> [f64; 8] {
        [
            self.v[0],
            self.v[1],
            self.q_ext[0],
            self.q_ext[1],
            self.f_ext[0],
            self.f_ext[1],
            self.s[0],
            self.s[1],
        ]
    }

    /// From the eight values of [`InputDerivatives::all`]; an error names a non-finite one.
    pub fn from_all(values: [f64; 8]) -> Result<InputDerivatives, String> {
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "input derivative {i} = {} is not finite",
                Number(values[i])
            ));
        }
        let [a, b, c, d, e, f, g, h] = values;
        Ok(InputDerivatives {
            v: [a, b],
            q_ext: [c, d],
            f_ext: [e, f],
            s: [g, h],
        })
    }

    /// The inputs `tau` s after the communication point where they were `base`.
    pub fn extrapolate(&self, base: &Inputs, tau: f64) -> Inputs {
        let p = |u: f64, d: [f64; 2]| u + d[0] * tau + 0.5 * d[1] * tau * tau;
        Inputs {
            v: p(base.v, self.v),
            q_ext: p(base.q_ext, self.q_ext),
            f_ext: p(base.f_ext, self.f_ext),
            s: p(base.s, self.s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_names_and_values_are_checked() {
        let mut d = InputDerivatives::default();
        assert!(d.is_zero());
        d.set(RealInput::q_ext, 1, 0.2).expect("order 1");
        assert!(d.only_linear_road() && !d.is_zero());
        d.set(RealInput::F_ext, 2, -3.0).expect("order 2");
        assert!(!d.only_linear_road());
        assert!(
            d.set(RealInput::v, 0, 1.0)
                .unwrap_err()
                .contains("order 0 for 'v'")
        );
        assert!(d.set(RealInput::v, 3, 1.0).unwrap_err().contains("1 ..= 2"));
        assert!(
            d.set(RealInput::s, 1, f64::NAN)
                .unwrap_err()
                .contains("not a finite")
        );
        d.clear(RealInput::F_ext);
        assert!(d.only_linear_road());
        assert_eq!(InputDerivatives::from_all(d.all()), Ok(d));
        assert!(
            InputDerivatives::from_all([0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0]).is_err()
        );
    }

    #[test]
    fn the_inputs_follow_their_taylor_polynomial() {
        let base = Inputs {
            v: 2.0,
            q_ext: 0.01,
            f_ext: 10.0,
            s: 0.1,
        };
        let d = InputDerivatives {
            v: [1.0, 0.0],
            q_ext: [0.5, 2.0],
            f_ext: [0.0, 0.0],
            s: [-0.1, 0.0],
        };
        let u = d.extrapolate(&base, 0.1);
        assert!((u.v - 2.1).abs() < 1e-15);
        assert!((u.q_ext - (0.01 + 0.05 + 0.01)).abs() < 1e-15);
        assert_eq!(u.f_ext, 10.0);
        assert!((u.s - 0.09).abs() < 1e-15);
        assert_eq!(d.extrapolate(&base, 0.0), base);
    }
}

#[cfg(test)]
mod bump_tests {
    use super::*;
    use crate::checked::CheckedQuarterCarRun;
    use crate::params::{Params, RoadMethod};

    /// A 50 mm high, 0.5 m long half-sine bump starting 0.5 m down the road: height m, its
    /// slope and its curvature at distance `x` m.
    fn bump(x: f64) -> (f64, f64, f64) {
        let (x0, len, height) = (0.5, 0.5, 0.05);
        if !(x0..x0 + len).contains(&x) {
            return (0.0, 0.0, 0.0);
        }
        let w = std::f64::consts::PI / len;
        (
            height * crate::math::sin(w * (x - x0)),
            height * w * crate::math::cos(w * (x - x0)),
            -height * w * w * crate::math::sin(w * (x - x0)),
        )
    }

    /// What a master passes as the first derivative of q_ext at a communication point.
    #[derive(Clone, Copy, PartialEq)]
    enum Slope {
        /// None: the input is held.
        Held,
        /// The tangent at the point (and, with `true`, the curvature as the second
        /// derivative).
        Tangent(bool),
        /// The slope of the interval to the next point: what a master that interpolates a
        /// sampled input linearly passes (fmpy's `set_input_derivatives`).
        Secant,
    }

    /// y1 every 1 ms over 1 s at 10 km/h over the bump fed through q_ext at communication steps
    /// of `h` s.
    fn run(h: f64, slope: Slope) -> Vec<f64> {
        // Internal steps of at most 0.1 ms, so that what is measured is the input's error
        // over the communication step, not the scheme's at the default h_max = 1 ms.
        let p = Params {
            road_method: RoadMethod::External,
            h_max: 1e-4,
            ..Params::default()
        };
        let mut sim = CheckedQuarterCarRun::start(
            &p.quarter_car().expect("valid parameters"),
            Inputs::default(),
            0.0,
        )
        .expect("start");
        let v = sim.sim().inputs().v;
        let n = (1.0 / h).round() as usize;
        let every = (1e-3 / h).round() as usize;
        let mut out = vec![sim.sim().state()[crate::dynamics::Y1]];
        for i in 0..n {
            let t = i as f64 * h;
            let (q, dq, ddq) = bump(v * t);
            let mut u = *sim.sim().inputs();
            u.q_ext = q;
            sim.set_inputs(u).expect("inputs");
            let q_ext = match slope {
                Slope::Held => None,
                Slope::Tangent(second) => Some([dq * v, if second { ddq * v * v } else { 0.0 }]),
                Slope::Secant => Some([(bump(v * (t + h)).0 - q) / h, 0.0]),
            };
            match q_ext {
                None => sim.advance(t, h).expect("step"),
                Some(q_ext) => {
                    let d = InputDerivatives {
                        q_ext,
                        ..InputDerivatives::default()
                    };
                    sim.advance_with_input_derivatives(t, h, &d).expect("step");
                }
            }
            if (i + 1) % every == 0 {
                out.push(sim.sim().state()[crate::dynamics::Y1]);
            }
        }
        out
    }

    #[test]
    fn road_derivatives_cut_the_held_input_error_on_a_bump_tenfold() {
        let reference = run(1e-6, Slope::Held);
        let p2p = reference.iter().cloned().fold(f64::MIN, f64::max)
            - reference.iter().cloned().fold(f64::MAX, f64::min);
        let error = |r: &[f64]| {
            r.iter()
                .zip(&reference)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / p2p
        };
        let held = error(&run(1e-3, Slope::Held));
        let secant = error(&run(1e-3, Slope::Secant));
        let tangent = error(&run(1e-3, Slope::Tangent(false)));
        let second = error(&run(1e-3, Slope::Tangent(true)));
        eprintln!(
            "half-sine bump at 1 ms steps, max |y1 error| / peak-to-peak: held {held:.2e}, \
             interval slope {secant:.2e}, tangent {tangent:.2e}, tangent and curvature {second:.2e}"
        );
        assert!(
            held > 1e-3,
            "the held error {held:e} is too small to measure a gain"
        );
        assert!(
            secant * 10.0 <= held,
            "held {held:e}, interval slope {secant:e}"
        );
        assert!(
            second * 10.0 <= held,
            "held {held:e}, second order {second:e}"
        );
        // The tangent leaves the bump by q''*h^2/2 at the step's end (and overshoots its
        // kinks), so that the input jumps back at every point: a smaller gain.
        assert!(tangent * 5.0 <= held, "held {held:e}, tangent {tangent:e}");
    }

    #[test]
    fn a_linear_speed_ramp_moves_the_wheel_by_its_integral() {
        let p = Params::default();
        let mut sim = CheckedQuarterCarRun::start(
            &p.quarter_car().expect("valid parameters"),
            Inputs::default(),
            0.0,
        )
        .expect("start");
        let d = InputDerivatives {
            v: [2.0, 0.0],
            f_ext: [100.0, 0.0],
            ..InputDerivatives::default()
        };
        let v0 = sim.sim().inputs().v;
        sim.advance_with_input_derivatives(0.0, 0.0105, &d)
            .expect("step");
        let x = sim.sim().state()[crate::dynamics::X];
        let exact = v0 * 0.0105 + 0.5 * 2.0 * 0.0105 * 0.0105;
        assert!((x - exact).abs() < 1e-15, "{x} vs {exact}");
        let u = sim.sim().inputs();
        assert!((u.v - (v0 + 2.0 * 0.0105)).abs() < 1e-15);
        assert!((u.f_ext - 1.05).abs() < 1e-12);
        assert_eq!(sim.sim().time(), 0.0105);
    }

    #[test]
    fn an_input_leaving_its_range_in_the_step_changes_nothing() {
        let p = Params::default();
        let mut sim = CheckedQuarterCarRun::start(
            &p.quarter_car().expect("valid parameters"),
            Inputs::default(),
            0.0,
        )
        .expect("start");
        sim.advance(0.0, 0.01).expect("step");
        let before = sim.sim().outputs().bits();
        // v = 2.78 m/s falling at 1000 m/s^2 is below 0 after 2.8 ms.
        let d = InputDerivatives {
            v: [-1000.0, 0.0],
            ..InputDerivatives::default()
        };
        let e = sim
            .advance_with_input_derivatives(0.01, 0.01, &d)
            .unwrap_err()
            .to_string();
        assert!(e.contains("v ="), "{e}");
        assert_eq!(sim.sim().time(), 0.01);
        assert_eq!(sim.sim().outputs().bits(), before);
    }
}
