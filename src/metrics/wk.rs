//! ISO 2631-1 frequency weighting Wk (vertical whole-body vibration) as a continuous-time
//! state-space filter, so that its states can be integrated together with the vehicle.
//!
//! `Wk(s) = Hh(s) * Hl(s) * Ht(s) * Hs(s)` (MODEL.md section 5). Each second-order section
//! `H(s) = (b2 s^2 + b1 s + b0) / (s^2 + (w/Q) s + w^2)` is realised in controllable canonical
//! form with its two states scaled by `w^2` and `w`, which makes them O(input) and the state
//! matrix of every section `w * [[0, 1], [-1, -1/Q]]`:
//!
//! ```text
//! z1' = w z2
//! z2' = w (-z1 - z2/Q + u)
//! y   = (b0/w^2 - b2) z1 + (b1/w - b2/Q) z2 + b2 u
//! ```
//!
//! The sections are cascaded: the output of one is the input of the next. The fastest pole pair
//! (the 100 Hz band limit Hl) has `|lambda| = 628 rad/s`, so an explicit RK4 step must stay below
//! about 4.4 ms for stability (`|lambda| dt < 2.78`) and well below that for accuracy.

use nalgebra::Complex;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// One second-order section, `(b2 s^2 + b1 s + b0) / (s^2 + (w/Q) s + w^2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Section {
    /// Numerator coefficient of s^2, -
    b2: f64,
    /// Numerator coefficient of s, rad/s
    b1: f64,
    /// Numerator constant, (rad/s)^2
    b0: f64,
    /// Pole natural frequency, rad/s
    w: f64,
    /// Reciprocal of the pole quality factor, -
    inv_q: f64,
    /// Output weight of the scaled state z1, -
    c1: f64,
    /// Output weight of the scaled state z2, -
    c2: f64,
    /// `b0/w^2`: output weight of z1 in the form `b2*e + g0*z1 + g1*z2`, -
    g0: f64,
    /// `b1/w`: output weight of z2 in that form, -
    g1: f64,
}

impl Section {
    /// Section from numerator coefficients and pole frequency `w` (rad/s) and quality factor `q`.
    fn new(b2: f64, b1: f64, b0: f64, w: f64, q: f64) -> Self {
        let inv_q = 1.0 / q;
        Self {
            b2,
            b1,
            b0,
            w,
            inv_q,
            c1: b0 / (w * w) - b2,
            c2: b1 / w - b2 * inv_q,
            g0: b0 / (w * w),
            g1: b1 / w,
        }
    }

    /// Transfer function at the complex frequency `s`, rad/s.
    fn response(&self, s: Complex<f64>) -> Complex<f64> {
        let num = s * s * self.b2 + s * self.b1 + self.b0;
        let den = s * s + s * (self.w * self.inv_q) + self.w * self.w;
        num / den
    }

    /// Section output for scaled states `(z1, z2)` and input `u`.
    #[inline]
    fn output(&self, z1: f64, z2: f64, u: f64) -> f64 {
        self.c1 * z1 + self.c2 * z2 + self.b2 * u
    }
}

/// ISO 2631-1 Wk weighting filter: eight states, four cascaded second-order sections
/// (high-pass Hh, low-pass Hl, acceleration-velocity transition Ht, upward step Hs).
/// Holds only coefficients; the state vector lives in the caller's ODE state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WkFilter {
    /// Sections in cascade order Hh, Hl, Ht, Hs.
    sections: [Section; 4],
}

impl Default for WkFilter {
    fn default() -> Self {
        Self::new()
    }
}

impl WkFilter {
    /// Number of filter states (two per section), -
    pub const ORDER: usize = 8;

    /// Magnitude of the fastest pole pair (the 100 Hz band limit Hl), rad/s: what bounds an
    /// explicit integrator's step for the filter states.
    pub const FASTEST_POLE: f64 = 2.0 * PI * 100.0;

    /// The ISO 2631-1 Wk filter: f1 = 0.4 Hz, f2 = 100 Hz (both Q = 1/sqrt 2),
    /// f3 = f4 = 12.5 Hz with Q4 = 0.63, f5 = 2.37 Hz, f6 = 3.35 Hz with Q5 = Q6 = 0.91.
    pub fn new() -> Self {
        let w = |f: f64| 2.0 * PI * f;
        let (w1, q1) = (w(0.4), FRAC_1_SQRT_2);
        let (w2, q2) = (w(100.0), FRAC_1_SQRT_2);
        let (w3, w4, q4) = (w(12.5), w(12.5), 0.63);
        let (w5, q5, w6, q6) = (w(2.37), 0.91, w(3.35), 0.91);
        // Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2) = (w4^2/w3 s + w4^2) / (s^2 + w4/Q4 s + w4^2)
        Self {
            sections: [
                Section::new(1.0, 0.0, 0.0, w1, q1),
                Section::new(0.0, 0.0, w2 * w2, w2, q2),
                Section::new(0.0, w4 * w4 / w3, w4 * w4, w4, q4),
                Section::new(1.0, w5 / q5, w5 * w5, w6, q6),
            ],
        }
    }

    /// Gain `|Wk(j 2 pi f)|` at frequency `f_hz`, Hz (dimensionless).
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        self.sections
            .iter()
            .fold(Complex::new(1.0, 0.0), |h, sec| h * sec.response(s))
            .norm_sqr()
            .sqrt()
    }

    /// State derivatives `dx = A x + B u` for the input `u` (unweighted acceleration, m/s^2).
    /// States are ordered section by section (Hh, Hl, Ht, Hs), each as scaled (z1, z2),
    /// in m/s^2. No allocation.
    pub fn derivatives(&self, x: &[f64; 8], u: f64, dx: &mut [f64; 8]) {
        self.derivatives_and_output(x, u, dx);
    }

    /// State derivatives `dx = A x + B u` (as [`WkFilter::derivatives`]) and, from the same
    /// pass through the cascade, the weighted acceleration `a_w = C x + D u` (as
    /// [`WkFilter::output`]), m/s^2. No allocation.
    #[inline(always)]
    pub fn derivatives_and_output(&self, x: &[f64; 8], u: f64, dx: &mut [f64; 8]) -> f64 {
        // The four sections written out with the zero coefficients of the ISO structure left
        // out (Hh: b1 = b0 = 0; Hl: b2 = b1 = 0; Ht: b2 = 0); each output as
        // `b2*e + (b0/w^2)*z1 + (b1/w)*z2` with `e = u - z1 - z2/Q`, which `z2'` needs anyway.
        let [hh, hl, ht, hs] = &self.sections;
        let e = u - x[0] - hh.inv_q * x[1];
        dx[0] = hh.w * x[1];
        dx[1] = hh.w * e;
        let u = e;
        let e = u - x[2] - hl.inv_q * x[3];
        dx[2] = hl.w * x[3];
        dx[3] = hl.w * e;
        let u = hl.g0 * x[2];
        let e = u - x[4] - ht.inv_q * x[5];
        dx[4] = ht.w * x[5];
        dx[5] = ht.w * e;
        let u = ht.g0 * x[4] + ht.g1 * x[5];
        let e = u - x[6] - hs.inv_q * x[7];
        dx[6] = hs.w * x[7];
        dx[7] = hs.w * e;
        e + hs.g0 * x[6] + hs.g1 * x[7]
    }

    /// Weighted acceleration `a_w = C x + D u`, m/s^2, for states `x` and input `u`, m/s^2.
    pub fn output(&self, x: &[f64; 8], u: f64) -> f64 {
        self.sections.iter().enumerate().fold(u, |input, (i, sec)| {
            sec.output(x[2 * i], x[2 * i + 1], input)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    /// One classical RK4 step of the filter for an input given as a function of time.
    fn rk4_step(f: &WkFilter, x: &mut [f64; 8], t: f64, dt: f64, u: impl Fn(f64) -> f64) {
        let mut k = [[0.0; 8]; 4];
        let mut xs = *x;
        let stages = [(0.0, 0.0), (0.5, 0.5), (0.5, 0.5), (1.0, 1.0)];
        for s in 0..4 {
            if s > 0 {
                let (ct, cx) = stages[s];
                for j in 0..8 {
                    xs[j] = x[j] + cx * dt * k[s - 1][j];
                }
                f.derivatives(&xs, u(t + ct * dt), &mut k[s]);
            } else {
                f.derivatives(x, u(t), &mut k[0]);
            }
        }
        for j in 0..8 {
            x[j] += dt / 6.0 * (k[0][j] + 2.0 * k[1][j] + 2.0 * k[2][j] + k[3][j]);
        }
    }

    #[test]
    fn one_pass_matches_derivatives_and_output() {
        let f = WkFilter::new();
        for k in 0..50 {
            let x: [f64; 8] = std::array::from_fn(|i| crate::math::sin((k * 8 + i) as f64 * 0.37));
            let u = crate::math::cos(k as f64 * 1.3) * 3.0;
            let mut d1 = [0.0; 8];
            let mut d2 = [0.0; 8];
            let y = f.derivatives_and_output(&x, u, &mut d1);
            f.derivatives(&x, u, &mut d2);
            assert_eq!(d1, d2);
            let y_ref = f.output(&x, u);
            assert!(
                (y - y_ref).abs() <= 1e-12 * (1.0 + y_ref.abs()),
                "{y} vs {y_ref}"
            );
        }
    }

    #[test]
    fn magnitude_matches_iso_table() {
        let f = WkFilter::new();
        let table = [
            (0.5, 0.418),
            (1.0, 0.482),
            (2.0, 0.531),
            (4.0, 0.967),
            (6.3, 1.054),
            (10.0, 0.988),
            (20.0, 0.636),
        ];
        for (fr, expected) in table {
            let m = f.magnitude(fr);
            assert!(
                (m / expected - 1.0).abs() < 0.005,
                "|Wk({fr} Hz)| = {m}, expected {expected}"
            );
        }
    }

    #[test]
    fn state_space_matches_transfer_function() {
        let f = WkFilter::new();
        let dt = 0.5e-3;
        for fr in [1.0, 4.0, 10.0] {
            let w = 2.0 * PI * fr;
            let u = |t: f64| crate::math::sin(w * t);
            let mut x = [0.0; 8];
            // The slowest pole (0.4 Hz, zeta 0.707) decays as exp(-1.78 t): settle 20 s.
            let settle: f64 = 20.0;
            let measure = 10.0 / fr;
            let n_settle = (settle / dt).round() as usize;
            let n_total = n_settle + (measure / dt).round() as usize;
            let (mut sum_sq, mut count, mut peak) = (0.0, 0usize, 0.0f64);
            for i in 0..n_total {
                let t = i as f64 * dt;
                rk4_step(&f, &mut x, t, dt, u);
                if i >= n_settle {
                    let y = f.output(&x, u(t + dt));
                    sum_sq += y * y;
                    count += 1;
                    peak = peak.max(y.abs());
                }
            }
            // RMS over an integer number of periods: amplitude = sqrt(2) * RMS.
            let amp = (2.0 * sum_sq / count as f64).sqrt();
            let m = f.magnitude(fr);
            assert!(
                (amp / m - 1.0).abs() < 0.002,
                "{fr} Hz: simulated amplitude {amp}, |Wk| {m}"
            );
            assert!(
                (peak / m - 1.0).abs() < 0.002,
                "{fr} Hz: peak {peak}, |Wk| {m}"
            );
        }
    }

    /// State matrix A probed column by column through `derivatives` with zero input.
    fn state_matrix(f: &WkFilter) -> SMatrix<f64, 8, 8> {
        let mut a = SMatrix::<f64, 8, 8>::zeros();
        for j in 0..8 {
            let mut x = [0.0; 8];
            x[j] = 1.0;
            let mut dx = [0.0; 8];
            f.derivatives(&x, 0.0, &mut dx);
            for i in 0..8 {
                a[(i, j)] = dx[i];
            }
        }
        a
    }

    #[test]
    fn filter_is_stable() {
        let f = WkFilter::new();
        let eigs = state_matrix(&f).complex_eigenvalues();
        for l in eigs.iter() {
            assert!(l.re < -1.0, "eigenvalue {l} not in the left half-plane");
        }
        // Fastest pole pair is the 100 Hz band limit.
        let fastest = eigs.iter().map(|l| l.norm_sqr().sqrt()).fold(0.0, f64::max);
        assert!((fastest / WkFilter::FASTEST_POLE - 1.0).abs() < 1e-6);
    }

    #[test]
    fn input_and_feedthrough_structure() {
        let f = WkFilter::new();
        // Hh blocks DC.
        assert!(f.magnitude(1e-6) < 1e-9);
        // Hl has no direct feedthrough, so D = 0.
        assert_eq!(f.output(&[0.0; 8], 1.0), 0.0);
        // B: the input drives Hh's second state and, through Hh's unit feedthrough, Hl's
        // second state; Hl has no feedthrough, so nothing reaches Ht and Hs directly.
        let mut dx = [0.0; 8];
        f.derivatives(&[0.0; 8], 1.0, &mut dx);
        let (w1, w2) = (2.0 * PI * 0.4, 2.0 * PI * 100.0);
        assert!(
            (dx[1] - w1).abs() < 1e-12 && (dx[3] - w2).abs() < 1e-9,
            "{dx:?}"
        );
        assert!(
            dx.iter()
                .enumerate()
                .all(|(i, d)| i == 1 || i == 3 || *d == 0.0),
            "{dx:?}"
        );
    }
}
