//! Exact propagation of the quarter car while the wheel flies.
//!
//! With the contact force zero, the sprung mass, the wheel and the ISO 2631-1 Wk filter driven
//! by the sprung acceleration form a linear time-invariant system with constant forcing:
//!
//! ```text
//! x' = A x + b_F*F_ext + b_W,   x = [y1, v1, y2, v2, wk_1 .. wk_8]
//! ```
//!
//! so over a step `h` the state is `x(h) = E x(0) + G [F_ext, 1]` with `E = e^(A h)` and `G` the
//! forcing's integral, both read off the exponential of the augmented matrix
//! `[[A, b_F, b_W], [0, 0, 0]]*h` (nalgebra's Pade scaling and squaring). The simulation keeps
//! them for the full grid step and its half, which gives the state at the middle of the step for
//! the metric integrals (Simpson's rule, as RK4 does to them). A flight step then costs two
//! matrix-vector products instead of four evaluations of the right-hand side, and it is exact.

use crate::dynamics::Coefficients;
use crate::metrics::WkFilter;
use nalgebra::SMatrix;

/// Number of states propagated: the four mechanical ones and the Wk filter's.
pub const N_LIN: usize = 4 + WkFilter::ORDER;

/// Size of the augmented matrix: the states and the two forcing inputs (F_ext and 1).
const N_AUG: usize = N_LIN + 2;

/// Number of Wk filter states.
const NW: usize = WkFilter::ORDER;

/// `x(h) = E x(0) + G [F_ext, 1]` for one step length.
#[derive(Clone, Debug, PartialEq)]
pub struct Propagator {
    /// Mechanical block of `e^(A h)` by columns (`mech[j][i]`: row i, column j), -. The filter
    /// does not act on the car, so the mechanical rows have zeros in the filter's columns.
    pub mech: [[f64; 4]; 4],
    /// Filter rows of `e^(A h)` by columns over all 12 states (`wk[j][i]`: row 4 + i), -.
    pub wk: [[f64; NW]; N_LIN],
    /// Response to unit forcing: `g[0]` per N of F_ext, `g[1]` for gravity (the constant).
    pub g: [[f64; N_LIN]; 2],
}

impl Propagator {
    /// The state after the step from `x0` with external force `f_ext` N.
    #[inline]
    pub fn apply(&self, x0: &[f64; N_LIN], f_ext: f64) -> [f64; N_LIN] {
        let mut m = [0.0; 4];
        let mut w = [0.0; NW];
        for (i, mi) in m.iter_mut().enumerate() {
            *mi = self.g[0][i] * f_ext + self.g[1][i];
        }
        for (i, wi) in w.iter_mut().enumerate() {
            *wi = self.g[0][4 + i] * f_ext + self.g[1][4 + i];
        }
        // Column by column, fixed lengths (vectorises).
        for (col, s) in self.mech.iter().zip(x0) {
            for (mi, e) in m.iter_mut().zip(col) {
                *mi += e * s;
            }
        }
        for (col, s) in self.wk.iter().zip(x0) {
            for (wi, e) in w.iter_mut().zip(col) {
                *wi += e * s;
            }
        }
        let mut x = [0.0; N_LIN];
        x[..4].copy_from_slice(&m);
        x[4..].copy_from_slice(&w);
        x
    }
}

/// The flight propagators of the full step `h` s and of its half.
#[derive(Clone, Debug, PartialEq)]
pub struct FlightPropagator {
    /// Step the propagators are for, s.
    pub h: f64,
    /// Over `h/2`.
    pub half: Propagator,
    /// Over `h`.
    pub full: Propagator,
    /// What the metric integrals and the clearance check need at `h/2`, each as a row over
    /// `[x(0), F_ext, 1]`: the wheel height y2 (m), the suspension deflection d (m), the sprung
    /// acceleration a1 and the Wk-weighted acceleration a_w (m/s^2). Four dot products
    /// instead of the whole state.
    pub mid: [[f64; N_LIN + 2]; 4],
}

/// The values of `FlightPropagator::mid` at the middle of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MidPoint {
    /// Wheel-centre height, m.
    pub y2: f64,
    /// Suspension deflection y1 - y2, m.
    pub d: f64,
    /// Sprung-mass acceleration, m/s^2.
    pub a1: f64,
    /// Wk-weighted sprung acceleration, m/s^2.
    pub a_w: f64,
}

/// The system matrix `A` and the forcing columns `b_F` (per N), `b_W` of the flying quarter car
/// with suspension `coef` and Wk filter `wk`.
fn system(coef: &Coefficients, wk: &WkFilter) -> SMatrix<f64, N_AUG, N_AUG> {
    let mut m = SMatrix::<f64, N_AUG, N_AUG>::zeros();
    let (k, c) = (coef.k, coef.c);
    // a1 = (F_ext - k*(y1 - y2) - c*(v1 - v2))/m1 as a row over [y1, v1, y2, v2, wk, F, 1].
    let mut a1 = [0.0; N_AUG];
    a1[0] = -k * coef.inv_m1;
    a1[1] = -c * coef.inv_m1;
    a1[2] = k * coef.inv_m1;
    a1[3] = c * coef.inv_m1;
    a1[N_LIN] = coef.inv_m1;
    m[(0, 1)] = 1.0;
    m[(2, 3)] = 1.0;
    for (j, v) in a1.iter().enumerate() {
        m[(1, j)] = *v;
    }
    m[(3, 0)] = k * coef.inv_m2;
    m[(3, 1)] = c * coef.inv_m2;
    m[(3, 2)] = -k * coef.inv_m2;
    m[(3, 3)] = -c * coef.inv_m2;
    m[(3, N_LIN + 1)] = -coef.weight * coef.inv_m2;
    // The Wk filter is linear in (state, input): its columns by probing with unit vectors.
    let n = WkFilter::ORDER;
    let mut rate = [0.0; WkFilter::ORDER];
    let mut input = [0.0; WkFilter::ORDER];
    wk.derivatives(&[0.0; WkFilter::ORDER], 1.0, &mut input);
    for j in 0..n {
        let mut e = [0.0; WkFilter::ORDER];
        e[j] = 1.0;
        wk.derivatives(&e, 0.0, &mut rate);
        for i in 0..n {
            m[(4 + i, 4 + j)] = rate[i];
        }
    }
    for i in 0..n {
        for (j, v) in a1.iter().enumerate() {
            m[(4 + i, j)] += input[i] * v;
        }
    }
    m
}

fn propagator(a: &SMatrix<f64, N_AUG, N_AUG>, h: f64) -> Option<Propagator> {
    let x = (a * h).exp();
    let mut p = Propagator {
        mech: [[0.0; 4]; 4],
        wk: [[0.0; NW]; N_LIN],
        g: [[0.0; N_LIN]; 2],
    };
    for j in 0..N_LIN {
        for i in 0..N_LIN {
            if i < 4 && j < 4 {
                p.mech[j][i] = x[(i, j)];
            } else if i >= 4 {
                p.wk[j][i - 4] = x[(i, j)];
            }
        }
    }
    for i in 0..N_LIN {
        p.g[0][i] = x[(i, N_LIN)];
        p.g[1][i] = x[(i, N_LIN + 1)];
    }
    let finite = p
        .mech
        .iter()
        .flatten()
        .chain(p.wk.iter().flatten())
        .chain(p.g.iter().flatten());
    finite.clone().all(|v| v.is_finite()).then_some(p)
}

impl FlightPropagator {
    /// The propagators for suspension `coef` and filter `wk` over `h` s and `h/2`; None if they
    /// are not finite (the caller then integrates flights like contact).
    pub fn new(coef: &Coefficients, wk: &WkFilter, h: f64) -> Option<FlightPropagator> {
        let a = system(coef, wk);
        let half = propagator(&a, 0.5 * h)?;
        let mid = mid_rows(&half, coef, wk);
        Some(FlightPropagator {
            h,
            half,
            full: propagator(&a, h)?,
            mid,
        })
    }

    /// The state's functionals of `mid` after `h/2` from `x0` with external force `f_ext` N.
    #[inline]
    pub fn mid_point(&self, x0: &[f64; N_LIN], f_ext: f64) -> MidPoint {
        let dot = |row: &[f64; N_LIN + 2]| {
            let mut s = row[N_LIN] * f_ext + row[N_LIN + 1];
            for (a, b) in row.iter().zip(x0) {
                s += a * b;
            }
            s
        };
        MidPoint {
            y2: dot(&self.mid[0]),
            d: dot(&self.mid[1]),
            a1: dot(&self.mid[2]),
            a_w: dot(&self.mid[3]),
        }
    }
}

/// Rows of y2, d, a1 and a_w over `[x(0), F_ext, 1]` after the step of `p`.
fn mid_rows(p: &Propagator, coef: &Coefficients, wk: &WkFilter) -> [[f64; N_LIN + 2]; 4] {
    // Row of state i of the propagated state.
    let row = |i: usize| {
        let mut r = [0.0; N_LIN + 2];
        for (j, rj) in r.iter_mut().take(N_LIN).enumerate() {
            *rj = if i < 4 {
                if j < 4 { p.mech[j][i] } else { 0.0 }
            } else {
                p.wk[j][i - 4]
            };
        }
        r[N_LIN] = p.g[0][i];
        r[N_LIN + 1] = p.g[1][i];
        r
    };
    let combine = |terms: &[(f64, [f64; N_LIN + 2])]| {
        let mut r = [0.0; N_LIN + 2];
        for (w, t) in terms {
            for (a, b) in r.iter_mut().zip(t) {
                *a += w * b;
            }
        }
        r
    };
    let (y1, v1, y2, v2) = (row(0), row(1), row(2), row(3));
    let d = combine(&[(1.0, y1), (-1.0, y2)]);
    let mut force = [0.0; N_LIN + 2];
    force[N_LIN] = coef.inv_m1;
    let a1 = combine(&[
        (1.0, force),
        (-coef.k * coef.inv_m1, d),
        (-coef.c * coef.inv_m1, v1),
        (coef.c * coef.inv_m1, v2),
    ]);
    // The filter's output is linear in (state, input): its coefficients by probing.
    let mut rate = [0.0; WkFilter::ORDER];
    let out_u = wk.derivatives_and_output(&[0.0; WkFilter::ORDER], 1.0, &mut rate);
    let mut terms = vec![(out_u, a1)];
    for i in 0..WkFilter::ORDER {
        let mut e = [0.0; WkFilter::ORDER];
        e[i] = 1.0;
        terms.push((wk.derivatives_and_output(&e, 0.0, &mut rate), row(4 + i)));
    }
    let a_w = combine(&terms);
    [y2, d, a1, a_w]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coef() -> Coefficients {
        Coefficients::new(150.0, 15.0, 6260.0, 5753.0, 165.0 * 1.62, 0.41)
    }

    /// Right-hand side of the flying system, written out independently of `system`.
    fn rhs(c: &Coefficients, wk: &WkFilter, x: &[f64; N_LIN], f_ext: f64) -> [f64; N_LIN] {
        let spring = c.k * (x[0] - x[2]) + c.c * (x[1] - x[3]);
        let a1 = (f_ext - spring) / c.m1;
        let a2 = (spring - c.weight) / c.m2;
        let mut w = [0.0; WkFilter::ORDER];
        w.copy_from_slice(&x[4..]);
        let mut dw = [0.0; WkFilter::ORDER];
        wk.derivatives(&w, a1, &mut dw);
        let mut d = [0.0; N_LIN];
        d[..4].copy_from_slice(&[x[1], a1, x[3], a2]);
        d[4..].copy_from_slice(&dw);
        d
    }

    /// Classical RK4 with `n` substeps over `h`.
    fn rk4(
        c: &Coefficients,
        wk: &WkFilter,
        x0: &[f64; N_LIN],
        f: f64,
        h: f64,
        n: usize,
    ) -> [f64; N_LIN] {
        let mut x = *x0;
        let dt = h / n as f64;
        let add = |x: &[f64; N_LIN], k: &[f64; N_LIN], s: f64| {
            let mut y = *x;
            for i in 0..N_LIN {
                y[i] += s * k[i];
            }
            y
        };
        for _ in 0..n {
            let k1 = rhs(c, wk, &x, f);
            let k2 = rhs(c, wk, &add(&x, &k1, 0.5 * dt), f);
            let k3 = rhs(c, wk, &add(&x, &k2, 0.5 * dt), f);
            let k4 = rhs(c, wk, &add(&x, &k3, dt), f);
            for i in 0..N_LIN {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
        }
        x
    }

    #[test]
    fn propagators_match_a_fine_integration() {
        let (c, wk) = (coef(), WkFilter::new());
        let p = FlightPropagator::new(&c, &wk, 1e-3).expect("finite");
        let mut x0 = [0.0; N_LIN];
        x0[..4].copy_from_slice(&[0.43, -0.8, 0.40, 1.9]);
        for (i, v) in x0[4..].iter_mut().enumerate() {
            *v = 0.01 * (i as f64 - 3.5);
        }
        for (prop, h) in [(&p.half, 5e-4), (&p.full, 1e-3)] {
            let exact = prop.apply(&x0, 37.0);
            let fine = rk4(&c, &wk, &x0, 37.0, h, 2000);
            for i in 0..N_LIN {
                let scale = 1.0 + fine[i].abs();
                assert!(
                    (exact[i] - fine[i]).abs() < 1e-12 * scale,
                    "state {i}: {exact:?} vs {fine:?}"
                );
            }
        }
    }

    #[test]
    fn mid_point_functionals_match_the_half_step_state() {
        let (c, wk) = (coef(), WkFilter::new());
        let p = FlightPropagator::new(&c, &wk, 1e-3).expect("finite");
        let mut x0 = [0.0; N_LIN];
        x0[..4].copy_from_slice(&[0.43, -0.8, 0.40, 1.9]);
        for (i, v) in x0[4..].iter_mut().enumerate() {
            *v = 0.3 * (i as f64 - 3.5);
        }
        let f = 25.0;
        let m = p.mid_point(&x0, f);
        let x = p.half.apply(&x0, f);
        let d = x[0] - x[2];
        let a1 = (f - c.k * d - c.c * (x[1] - x[3])) / c.m1;
        let mut w = [0.0; WkFilter::ORDER];
        w.copy_from_slice(&x[4..]);
        let a_w = wk.output(&w, a1);
        for (got, want) in [(m.y2, x[2]), (m.d, d), (m.a1, a1), (m.a_w, a_w)] {
            assert!(
                (got - want).abs() < 1e-12 * (1.0 + want.abs()),
                "{m:?} vs {x:?}"
            );
        }
    }

    #[test]
    fn half_steps_compose_to_the_full_step() {
        let (c, wk) = (coef(), WkFilter::new());
        let p = FlightPropagator::new(&c, &wk, 1e-3).expect("finite");
        let mut x0 = [0.0; N_LIN];
        x0[..4].copy_from_slice(&[0.1, 0.3, 0.05, -2.0]);
        let two = p.half.apply(&p.half.apply(&x0, -12.0), -12.0);
        let one = p.full.apply(&x0, -12.0);
        for i in 0..N_LIN {
            assert!(
                (two[i] - one[i]).abs() < 1e-13 * (1.0 + one[i].abs()),
                "{two:?} vs {one:?}"
            );
        }
    }

    #[test]
    fn free_fall_of_the_centre_of_mass() {
        // Internal forces cancel: the centre of mass falls at g - F_ext/M exactly.
        let (c, wk) = (coef(), WkFilter::new());
        let h = 1e-3;
        let p = FlightPropagator::new(&c, &wk, h).expect("finite");
        let x0 = {
            let mut x = [0.0; N_LIN];
            x[..4].copy_from_slice(&[0.5, 0.2, 0.45, -0.3]);
            x
        };
        let f = 20.0;
        let x1 = p.full.apply(&x0, f);
        let m = c.m1 + c.m2;
        let vc = |x: &[f64; N_LIN]| (c.m1 * x[1] + c.m2 * x[3]) / m;
        let want = vc(&x0) + (f - c.weight) / m * h;
        assert!((vc(&x1) - want).abs() < 1e-14, "{} vs {want}", vc(&x1));
    }
}
