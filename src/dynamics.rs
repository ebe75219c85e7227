//! The quarter car as an explicit ODE: the state vector layout, the right-hand side and the
//! contact event indicator with its prediction (the stepping scheme is `crate::scheme`).
//!
//! ```text
//! m1 * y1'' = -k*d - c*d' + F_ext                       (sprung mass)
//! m2 * y2'' =  k*d + c*d' - (m1 + m2)*g + Fz            (wheel)
//! ```
//! with `d = y1 - y2` (the static suspension length is taken as zero, so `y1 = y2` at rest and
//! the static preload `m1*g` is built into the wheel equation). The state also carries the ISO
//! 2631-1 Wk filter and the time integrals of the ride metrics, so that they are integrated with
//! the same accuracy as the vehicle and do not depend on how a master slices time. The model is
//! kept as state + right-hand side + event indicator so that Model Exchange can be added later.

use crate::contact::{Contact, ContactForce, WheelState};
use crate::metrics::WkFilter;
use crate::params::Inputs;
use crate::terrain::{Terrain, TimeGrid};

/// Sprung-mass position y1, m.
pub const Y1: usize = 0;
/// Sprung-mass velocity, m/s.
pub const V1: usize = 1;
/// Wheel-centre position y2, m.
pub const Y2: usize = 2;
/// Wheel-centre velocity, m/s.
pub const V2: usize = 3;
/// Distance travelled X, m.
pub const X: usize = 4;
/// First of the 8 Wk filter states.
pub const WK: usize = 5;
/// Integral of a_w^2, m^2/s^3.
pub const I_AW2: usize = WK + WkFilter::ORDER;
/// Integral of a_w^4, m^4/s^7.
pub const I_AW4: usize = I_AW2 + 1;
/// Integral of the unweighted y1''^2, m^2/s^3.
pub const I_A2: usize = I_AW2 + 2;
/// Integral of Fz, N*s.
pub const I_FZ: usize = I_AW2 + 3;
/// Integral of Fz^2, N^2*s.
pub const I_FZ2: usize = I_AW2 + 4;
/// Integral of d^2, m^2*s.
pub const I_D2: usize = I_AW2 + 5;
/// Integral of the positive sinkage squared, m^2*s.
pub const I_Z2: usize = I_AW2 + 6;
/// Time spent airborne, s.
pub const I_AIR: usize = I_AW2 + 7;
/// Length of the state vector.
pub const NS: usize = I_AW2 + 8;

/// The state vector.
pub type State = [f64; NS];

/// Names of the states, in the order of [`State`] (for messages).
pub const STATE_NAMES: [&str; NS] = [
    "y1",
    "v1",
    "y2",
    "v2",
    "X",
    "Wk filter state 1",
    "Wk filter state 2",
    "Wk filter state 3",
    "Wk filter state 4",
    "Wk filter state 5",
    "Wk filter state 6",
    "Wk filter state 7",
    "Wk filter state 8",
    "integral of a_w^2",
    "integral of a_w^4",
    "integral of a1^2",
    "integral of Fz",
    "integral of Fz^2",
    "integral of d^2",
    "integral of z^2",
    "time airborne",
];

/// Names of the derivatives of the states, in the order of [`State`] (for messages).
pub const DERIVATIVE_NAMES: [&str; NS] = [
    "der(y1)",
    "der(v1)",
    "der(y2)",
    "der(v2)",
    "der(X)",
    "der(wk1)",
    "der(wk2)",
    "der(wk3)",
    "der(wk4)",
    "der(wk5)",
    "der(wk6)",
    "der(wk7)",
    "der(wk8)",
    "der(int_aw2)",
    "der(int_aw4)",
    "der(int_a2)",
    "der(int_Fz)",
    "der(int_Fz2)",
    "der(int_d2)",
    "der(int_z2)",
    "der(t_air)",
];

/// Number of metric integrals (states `I_AW2..NS`): driven by the other states and never read
/// back by the right-hand side.
pub const N_INT: usize = NS - I_AW2;

/// Integrands of the metric integrals (the derivatives of the last `N_INT` states of [`State`]).
pub type Integrands = [f64; N_INT];

/// Constant coefficients of the right-hand side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Sprung mass, kg.
    pub m1: f64,
    /// Unsprung mass, kg.
    pub m2: f64,
    /// Suspension stiffness, N/m.
    pub k: f64,
    /// Suspension damping, N*s/m.
    pub c: f64,
    /// Weight (m1 + m2)*g, N.
    pub weight: f64,
    /// Wheel radius, m.
    pub r: f64,
    /// `1/m1`, 1/kg.
    pub inv_m1: f64,
    /// `1/m2`, 1/kg.
    pub inv_m2: f64,
}

impl Coefficients {
    /// The coefficients for masses `m1`, `m2` kg, suspension `k` N/m and `c` N*s/m, weight
    /// `weight` N and wheel radius `r` m.
    pub fn new(m1: f64, m2: f64, k: f64, c: f64, weight: f64, r: f64) -> Coefficients {
        Coefficients {
            m1,
            m2,
            k,
            c,
            weight,
            r,
            inv_m1: 1.0 / m1,
            inv_m2: 1.0 / m2,
        }
    }
}

/// Everything the right-hand side reads besides the state.
pub struct Environment<'a> {
    /// Constant coefficients.
    pub coef: &'a Coefficients,
    /// Inputs held over the step.
    pub inputs: &'a Inputs,
    /// The contact law (memory read-only).
    pub contact: &'a Contact,
    /// The terrain (its caches may be filled).
    pub terrain: &'a mut Terrain,
    /// The integrator's time grid.
    pub grid: &'a TimeGrid,
    /// The Wk filter.
    pub wk: &'a WkFilter,
}

/// Quantities computed along with the derivatives at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Instant {
    /// The contact evaluation.
    pub contact: ContactForce,
    /// Sprung-mass acceleration y1'', m/s^2.
    pub a1: f64,
    /// Wheel acceleration y2'', m/s^2.
    pub a2: f64,
    /// Wk-weighted sprung acceleration, m/s^2.
    pub a_w: f64,
    /// Suspension deflection from static, m.
    pub d: f64,
}

/// The wheel's state as the contact sees it.
#[inline]
pub fn wheel_state(t: f64, x: &State, inputs: &Inputs) -> WheelState {
    WheelState {
        x: x[X],
        y2: x[Y2],
        v2: x[V2],
        v: inputs.v,
        s: inputs.s,
        t,
    }
}

/// Right-hand side: writes dx/dt into `dx` and returns the instantaneous quantities (every
/// field of the contact evaluation, motion resistance included).
#[inline]
pub fn derivatives(t: f64, x: &State, env: &mut Environment<'_>, dx: &mut State) -> Instant {
    let mut wk = [0.0; WkFilter::ORDER];
    wk.copy_from_slice(&x[WK..I_AW2]);
    let s = stage::<true>(t, &[x[Y1], x[V1], x[Y2], x[V2]], x[X], &wk, env);
    dx[Y1] = x[V1];
    dx[V1] = s.instant.a1;
    dx[Y2] = x[V2];
    dx[V2] = s.instant.a2;
    dx[X] = env.inputs.v;
    dx[WK..I_AW2].copy_from_slice(&s.wk_rate);
    dx[I_AW2..].copy_from_slice(&s.integrand);
    s.instant
}

/// One evaluation of the right-hand side as the integrator uses it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stage {
    /// The instantaneous quantities (accelerations y1'' = dv1/dt and y2'' = dv2/dt among them).
    pub instant: Instant,
    /// Derivatives of the Wk filter states, m/s^3.
    pub wk_rate: [f64; WkFilter::ORDER],
    /// Integrands of the metric integrals (derivatives of the states `I_AW2..NS`).
    pub integrand: Integrands,
}

/// Right-hand side at time `t` for the mechanical state `mech = [y1, v1, y2, v2]` (m, m/s),
/// distance `x` m and Wk filter states `wk`; the other derivatives are the velocities (`dy/dt =
/// v`, `dX/dt = inputs.v`) and the metric integrals are never read back, so they are not
/// arguments. `FULL` evaluates every output of the contact (the motion resistance); without it
/// the resistance is 0 and the rest is bit for bit the same.
#[inline(always)]
pub fn stage<const FULL: bool>(
    t: f64,
    mech: &[f64; 4],
    x: f64,
    wk: &[f64; WkFilter::ORDER],
    env: &mut Environment<'_>,
) -> Stage {
    let coef = env.coef;
    let [y1, v1, y2, v2] = *mech;
    let w = WheelState {
        x,
        y2,
        v2,
        v: env.inputs.v,
        s: env.inputs.s,
        t,
    };
    let contact = if FULL {
        env.contact.force(coef.r, &w, env.terrain, env.grid)
    } else {
        env.contact.load(coef.r, &w, env.terrain, env.grid)
    };
    let d = y1 - y2;
    let dd = v1 - v2;
    let spring = crate::suspension::force(coef.k, coef.c, d, dd);
    let a1 = (env.inputs.f_ext - spring) * coef.inv_m1;
    let a2 = (spring - coef.weight + contact.fz) * coef.inv_m2;
    let mut wk_rate = [0.0; WkFilter::ORDER];
    let a_w = env.wk.derivatives_and_output(wk, a1, &mut wk_rate);
    let aw2 = a_w * a_w;
    // max(sinkage, 0) as a compare-select (NaN gives 0, as f64::max does).
    let zp = if contact.sinkage > 0.0 {
        contact.sinkage
    } else {
        0.0
    };
    Stage {
        instant: Instant {
            contact,
            a1,
            a2,
            a_w,
            d,
        },
        wk_rate,
        integrand: [
            aw2,
            aw2 * aw2,
            a1 * a1,
            contact.fz,
            contact.fz * contact.fz,
            d * d,
            zp * zp,
            if contact.in_contact() { 0.0 } else { 1.0 },
        ],
    }
}

/// Whether `c + b*tau + a*tau^2` (finite, `c != 0`) keeps the sign of `c` on `[0, t_max]`,
/// shown without a square root or a division (the common case in `predict_crossing`, whose
/// roots lie on the critical path of every step) and with a relative margin of `SIGN_MARGIN`
/// far beyond rounding, so that it never hides a root the exact computation would find.
#[inline(always)]
fn keeps_sign(c: f64, b: f64, a: f64, t_max: f64) -> bool {
    // In the sign of c: q(tau) = |c| + bb*tau + aa*tau^2 starts positive.
    let (bb, aa) = if c > 0.0 { (b, a) } else { (-b, -a) };
    let zc = c.abs();
    let t = t_max.max(0.0);
    let scale = zc + b.abs() * t + a.abs() * t * t;
    let q_end = zc + bb * t + aa * t * t;
    if q_end <= SIGN_MARGIN * scale {
        return false;
    }
    // Concave, or rising at 0, or still falling at t_max: the minimum is at an end.
    if aa <= 0.0 || bb >= 0.0 || -bb >= 2.0 * aa * t {
        return true;
    }
    // Convex with its vertex inside: the minimum |c| - bb^2/(4 aa) > 0.
    let (p, n) = (4.0 * aa * zc, bb * bb);
    p - n > SIGN_MARGIN * (p + n)
}

/// Relative margin of [`keeps_sign`].
const SIGN_MARGIN: f64 = 1e-9;

/// Event indicator of the contact (for a later Model Exchange interface): the penetration of the
/// rim into the ground, m; its sign changes at touchdown and lift-off.
pub fn contact_indicator(instant: &Instant) -> f64 {
    instant.contact.sinkage
}

/// Earliest time `tau` s in `(tau_min, tau_max)` at which the contact indicator, predicted by
/// its second-order Taylor polynomial `z + rate*tau + accel*tau^2/2` (m, m/s, m/s^2), crosses
/// zero; `None` if the prediction keeps its sign there, if `z` is 0 or anything is not finite.
/// The integrator ends a step there so that touchdown and lift-off, where the contact force has
/// a singular second derivative (`Fz ~ z^1.5`), fall on a step boundary instead of inside one.
#[inline(always)]
pub fn predict_crossing(z: f64, rate: f64, accel: f64, tau_min: f64, tau_max: f64) -> Option<f64> {
    if !(z != 0.0 && z.is_finite() && rate.is_finite() && accel.is_finite()) {
        return None;
    }
    let (a, b, c) = (0.5 * accel, rate, z);
    if keeps_sign(c, b, a, tau_max) {
        return None;
    }
    earliest_root(c, b, a, tau_min, tau_max)
}

/// Earliest root of `c + b*tau + a*tau^2` in `(tau_min, tau_max)` (finite coefficients).
fn earliest_root(c: f64, b: f64, a: f64, tau_min: f64, tau_max: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    let mut consider = |tau: f64| {
        if tau > tau_min && tau < tau_max && best.is_none_or(|t| tau < t) {
            best = Some(tau);
        }
    };
    if a == 0.0 {
        if b != 0.0 {
            consider(-c / b);
        }
        return best;
    }
    let disc = b * b - 4.0 * a * c;
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    // Roots q/a and c/q without cancellation.
    let q = -0.5 * (b + disc.sqrt().copysign(b));
    if q != 0.0 {
        consider(q / a);
        consider(c / q);
    }
    best
}

/// Rate of the suspension's relative-velocity mode, 1/s: the damper alone makes
/// `w = v1 - v2` decay as `w' = lambda*w + ...` with `lambda = -c*(1/m1 + 1/m2)` (about
/// -422 rad/s for the defaults, the fastest mode of the quarter car). 0 for c = 0.
pub fn damper_rate(coef: &Coefficients) -> f64 {
    -coef.c * (1.0 / coef.m1 + 1.0 / coef.m2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_of_linear_and_quadratic_predictions() {
        // Linear: z = -1e-3 + 2 tau crosses at 0.5 ms.
        let t = predict_crossing(-1e-3, 2.0, 0.0, 0.0, 1e-3).expect("crossing");
        assert!((t - 5e-4).abs() < 1e-18, "{t}");
        // Free fall onto the ground: z = -1e-4 + 0.05 tau + 0.5*1.62 tau^2.
        let (z, r, a) = (-1e-4, 0.05, 1.62);
        let t = predict_crossing(z, r, a, 0.0, 0.01).expect("touchdown");
        assert!((z + r * t + 0.5 * a * t * t).abs() < 1e-18, "{t}");
        let exact = (-r + (r * r - 2.0 * a * z).sqrt()) / a;
        assert!((t / exact - 1.0).abs() < 1e-12, "{t} vs {exact}");
        // Lift-off in contact: z = 2e-5 - 0.1 tau + 50 tau^2 first crosses at the smaller root.
        let t = predict_crossing(2e-5, -0.1, 100.0, 0.0, 1.0).expect("lift-off");
        let first = (0.1 - (0.01f64 - 4.0 * 50.0 * 2e-5).sqrt()) / 100.0;
        assert!((t / first - 1.0).abs() < 1e-12, "{t} vs {first}");
    }

    #[test]
    fn crossing_respects_bounds_and_degenerate_cases() {
        // Receding from the ground: no crossing.
        assert_eq!(predict_crossing(-1e-3, -1.0, 0.0, 0.0, 1.0), None);
        // The parabola turns before reaching zero.
        assert_eq!(predict_crossing(-1e-3, 0.01, -1.0, 0.0, 1.0), None);
        // Crossing at 0.5 ms lies outside (0, 0.4 ms) and inside (0.6 ms, 1 ms) it is too late.
        assert_eq!(predict_crossing(-1e-3, 2.0, 0.0, 0.0, 4e-4), None);
        assert_eq!(predict_crossing(-1e-3, 2.0, 0.0, 6e-4, 1e-3), None);
        // On the indicator's zero, or with non-finite data: nothing to predict.
        assert_eq!(predict_crossing(0.0, 2.0, 0.0, 0.0, 1.0), None);
        assert_eq!(predict_crossing(-1e-3, f64::NAN, 0.0, 0.0, 1.0), None);
        assert_eq!(predict_crossing(f64::INFINITY, -1.0, 0.0, 0.0, 1.0), None);
    }

    #[test]
    fn sign_test_never_hides_a_root() {
        // Pseudo-random quadratics of the sizes a contact indicator has (m, m/s, m/s^2 over a
        // millisecond), tangents and near-tangents included.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut kept, mut rootless) = (0, 0);
        for i in 0..200_000 {
            let c = uniform() * 1e-3;
            let b = uniform() * 3.0;
            let t = 1e-3 * (0.5 + 0.5 * uniform().abs());
            let a = if i % 4 == 0 {
                // Tangent at a point inside the step, perturbed by 1e-12 relative.
                b * b / (4.0 * c) * (1.0 + 1e-12 * uniform())
            } else {
                uniform() * 2e3
            };
            if c == 0.0 {
                continue;
            }
            let exact = earliest_root(c, b, a, 0.0, t);
            if keeps_sign(c, b, a, t) {
                kept += 1;
                assert_eq!(exact, None, "c {c} b {b} a {a} t {t}");
            }
            if exact.is_none() {
                rootless += 1;
            }
        }
        // And it answers most rootless cases itself.
        assert!(
            f64::from(kept) > 0.9 * f64::from(rootless),
            "{kept} of {rootless}"
        );
    }

    #[test]
    fn damper_rate_of_the_defaults() {
        let c = Coefficients::new(150.0, 15.0, 6260.0, 5753.0, 267.3, 0.41);
        assert!((damper_rate(&c) + 5753.0 * (1.0 / 150.0 + 1.0 / 15.0)).abs() < 1e-9);
        assert!((damper_rate(&c) + 421.9).abs() < 0.1);
        assert_eq!(c.inv_m1, 1.0 / 150.0);
    }
}
