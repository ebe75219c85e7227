//! The Wong-Reece stress integral of a rigid wheel (MODEL.md section 2.1): normal stress eq. 6
//! with the ranges of sigma1 and sigma2 as corrected in MODEL.md section 9, Janosi-Hanamoto shear
//! eq. 2, 4, 7, and the vertical load, drawbar pull and torque of eq. 8.

use super::dual::Dual;
use super::quadrature::{UNIT_NODES, UNIT_WEIGHTS};
use crate::math;

/// Forces of the Wong-Reece stress integral on the wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WongReeceForces {
    /// Vertical load carried by the soil (up on the wheel), N
    pub vertical_load: f64,
    /// Drawbar pull, net horizontal soil force in the direction of travel, N
    pub drawbar_pull: f64,
    /// Driving torque the soil shear resists (positive when driving), N*m
    pub torque: f64,
}

impl WongReeceForces {
    /// All forces zero (wheel out of contact).
    pub const ZERO: WongReeceForces = WongReeceForces {
        vertical_load: 0.0,
        drawbar_pull: 0.0,
        torque: 0.0,
    };
}

/// Wheel and soil constants of the stress integral (exit angle theta2 = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressParams {
    /// Wheel radius r, m
    pub r: f64,
    /// Wheel width b, m
    pub b: f64,
    /// Sinkage exponent n, dimensionless
    pub n: f64,
    /// ks * r^n, Pa (ks = kc/b + kphi in N/m^(n+2))
    pub ks_rn: f64,
    /// Cohesion c, Pa
    pub cohesion: f64,
    /// tan(phi) of the internal friction angle, dimensionless
    pub tan_phi: f64,
    /// Janosi shear deformation modulus K, m
    pub shear_modulus: f64,
    /// Coefficient c1 of thetaM = (c1 + c2*|s|)*theta1, dimensionless
    pub c1: f64,
    /// Coefficient c2 of thetaM = (c1 + c2*|s|)*theta1, dimensionless
    pub c2: f64,
}

/// Entry angle `theta1 = acos(1 - z/r)`, rad, for sinkage z in [0, 2r], computed as
/// `2*asin(sqrt(z/(2r)))` (no cancellation for small z); z is clamped to [0, 2r].
pub fn entry_angle(z: f64, r: f64) -> f64 {
    2.0 * math::asin((z / (2.0 * r)).clamp(0.0, 1.0).sqrt())
}

/// Janosi-Hanamoto shear stress, Pa, for shear strength `strength` (Pa), shear displacement j (m)
/// and modulus K (m): `sign(j) * strength * (1 - exp(-|j|/K))`. For j >= 0 this is eq. 7 exactly;
/// for j < 0 (braking) the stress is reversed and bounded by the strength, where the literal
/// `1 - exp(-j/K)` would grow without bound (and overflow).
fn janosi_shear(strength: f64, j: f64, k: f64) -> f64 {
    let mobilised = -math::exp_m1(-j.abs() / k);
    strength * mobilised.copysign(j)
}

/// Wong-Reece forces for sinkage z (m, 0 < z <= 2r meaningful; see `WheelSoil` for z > r) and slip
/// s (clamped to [-1, 1]). `shear = false` drops the shear stress (the paper's eq. 9, corrected).
///
/// Each region is integrated by 16-point Gauss-Legendre after the substitution
/// `t = theta1 - (theta1 - thetaM) v^2` (front) and `t = thetaM v^2` (rear), which removes the
/// `(theta1 - t)^n` and `t^n` endpoint behaviour of the stresses for n < 1. With that mapping
/// sigma1 at front node v equals sigma2 at rear node v, so it is computed once.
/// No allocation. Returns zero forces for z <= 0.
pub fn stress_integral(p: &StressParams, z: f64, slip: f64, shear: bool) -> WongReeceForces {
    if z <= 0.0 {
        return WongReeceForces::ZERO;
    }
    let s = slip.clamp(-1.0, 1.0);
    let theta1 = entry_angle(z, p.r);
    let theta_m = (p.c1 + p.c2 * s.abs()) * theta1;
    let front = theta1 - theta_m;
    let one_minus_s = 1.0 - s;
    let n_is_one = p.n == 1.0;
    let (mut fz, mut dp, mut tq) = (0.0, 0.0, 0.0);
    // Integrand contributions at angle t with weight wj (quadrature weight times Jacobian).
    // `theta1 - t` and `sin(theta1) - sin(t)` are passed in cancellation-free form.
    let mut add = |t: f64, wj: f64, sigma: f64, gap: f64, sin_gap: f64| {
        let (sin_t, cos_t) = math::sin_cos(t);
        let tau = if shear {
            let j = p.r * (gap - one_minus_s * sin_gap);
            janosi_shear(p.cohesion + sigma * p.tan_phi, j, p.shear_modulus)
        } else {
            0.0
        };
        fz += wj * (sigma * cos_t + tau * sin_t);
        dp += wj * (tau * cos_t - sigma * sin_t);
        tq += wj * tau;
    };
    for (&v, &w) in UNIT_NODES.iter().zip(UNIT_WEIGHTS.iter()) {
        let v2 = v * v;
        // Front node: theta1 - t = d. cos t - cos theta1 = 2 sin(theta1 - d/2) sin(d/2) and
        // sin theta1 - sin t = 2 cos(theta1 - d/2) sin(d/2).
        let d = front * v2;
        let (sh, ch) = math::sin_cos(theta1 - 0.5 * d);
        let sd = math::sin(0.5 * d);
        let arg = (2.0 * sh * sd).max(0.0);
        let sigma = p.ks_rn * if n_is_one { arg } else { math::powf(arg, p.n) };
        add(theta1 - d, w * 2.0 * front * v, sigma, d, 2.0 * ch * sd);
        // Rear node t = thetaM v^2: sigma2(t) = sigma1 at the front node of the same v.
        if theta_m > 0.0 {
            let t = theta_m * v2;
            let e = theta1 - t;
            let sin_gap = 2.0 * math::cos(theta1 - 0.5 * e) * math::sin(0.5 * e);
            add(t, w * 2.0 * theta_m * v, sigma, e, sin_gap);
        }
    }
    let br = p.b * p.r;
    WongReeceForces {
        vertical_load: br * fz,
        drawbar_pull: br * dp,
        torque: br * p.r * tq,
    }
}

/// [`WongReeceForces`] with the exact partial derivatives of each force with respect to
/// sinkage z (N/m, N*m/m) and slip s (N, N*m), as [`Dual`] numbers (direction 0: z, 1: s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WongReeceDuals {
    /// Vertical load, N, with its partials.
    pub vertical_load: Dual,
    /// Drawbar pull, N, with its partials.
    pub drawbar_pull: Dual,
    /// Driving torque, N*m, with its partials.
    pub torque: Dual,
}

/// [`janosi_shear`] in forward mode: `sign(j) * (1 - exp(-|j|/K))` is smooth through `j = 0`
/// (slope `exp(-|j|/K)/K`), so its derivative needs no choice of side.
fn janosi_shear_dual(strength: Dual, j: Dual, k: f64) -> Dual {
    let e = -j.v.abs() / k;
    let mobilised = -math::exp_m1(e);
    let signed = Dual {
        v: mobilised.copysign(j.v),
        d: j.d.map(|x| math::exp(e) / k * x),
    };
    strength * signed
}

/// [`stress_integral`] in forward-mode automatic differentiation: the same quadrature, operation
/// for operation (the values are those of [`stress_integral`] bit for bit), carrying the exact
/// derivatives with respect to the sinkage `z` m (direction 0) and the slip (direction 1).
/// Derivatives are those of the implemented quadrature (differentiation under the integral
/// sign with the nodes mapped by the moving limits). Choices at kinks: `|s|` has derivative 0 at
/// `s = 0` (the mean of both sides, what a central difference sees); on the slip clamp bounds
/// `s = +-1` the inside derivative is kept; a normal-stress argument clipped at 0 contributes
/// no derivative. Zero forces and derivatives for `z <= 0`.
pub fn stress_integral_dual(p: &StressParams, z: f64, slip: f64, shear: bool) -> WongReeceDuals {
    let zero = Dual::constant(0.0);
    if z <= 0.0 {
        return WongReeceDuals {
            vertical_load: zero,
            drawbar_pull: zero,
            torque: zero,
        };
    }
    let zd = Dual::variable(z, 0);
    let s = Dual::variable(slip, 1).clamp_const(-1.0, 1.0);
    // entry_angle(z, r) = 2*asin(sqrt(clamp(z/(2r), 0, 1)))
    let theta1 = 2.0 * zd.div_const(2.0 * p.r).clamp_const(0.0, 1.0).sqrt().asin();
    let theta_m = (p.c1 + p.c2 * s.abs()) * theta1;
    let front = theta1 - theta_m;
    let one_minus_s = 1.0 - s;
    let n_is_one = p.n == 1.0;
    let (mut fz, mut dp, mut tq) = (zero, zero, zero);
    let mut add = |t: Dual, wj: Dual, sigma: Dual, gap: Dual, sin_gap: Dual| {
        let (sin_t, cos_t) = t.sin_cos();
        let tau = if shear {
            let j = p.r * (gap - one_minus_s * sin_gap);
            janosi_shear_dual(p.cohesion + sigma * p.tan_phi, j, p.shear_modulus)
        } else {
            zero
        };
        fz = fz + wj * (sigma * cos_t + tau * sin_t);
        dp = dp + wj * (tau * cos_t - sigma * sin_t);
        tq = tq + wj * tau;
    };
    for (&v, &w) in UNIT_NODES.iter().zip(UNIT_WEIGHTS.iter()) {
        let v2 = v * v;
        let d = front * v2;
        let (sh, ch) = (theta1 - 0.5 * d).sin_cos();
        let sd = (0.5 * d).sin();
        let arg = (2.0 * sh * sd).max_const(0.0);
        let sigma = p.ks_rn * if n_is_one { arg } else { arg.powf(p.n) };
        add(theta1 - d, w * 2.0 * front * v, sigma, d, 2.0 * ch * sd);
        if theta_m.v > 0.0 {
            let t = theta_m * v2;
            let e = theta1 - t;
            let sin_gap = 2.0 * (theta1 - 0.5 * e).cos() * (0.5 * e).sin();
            add(t, w * 2.0 * theta_m * v, sigma, e, sin_gap);
        }
    }
    let br = p.b * p.r;
    WongReeceDuals {
        vertical_load: br * fz,
        drawbar_pull: br * dp,
        torque: br * p.r * tq,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(n: f64) -> StressParams {
        let (r, b) = (0.41, 0.23);
        let ks = 1400.0 / b + 8.2e5;
        StressParams {
            r,
            b,
            n,
            ks_rn: ks * math::powf(r, n),
            cohesion: 170.0,
            tan_phi: math::tan(35f64.to_radians()),
            shear_modulus: 0.0178,
            c1: 0.43,
            c2: 0.32,
        }
    }

    /// The formulas of MODEL.md 2.1 taken literally (acos, sigma1/sigma2 as written, literal
    /// Janosi for j >= 0), composite Simpson with many panels per region.
    fn literal(p: &StressParams, z: f64, s: f64) -> WongReeceForces {
        let theta1 = math::acos(1.0 - z / p.r);
        let theta2 = 0.0;
        let theta_m = (p.c1 + p.c2 * s.abs()) * theta1;
        let sigma1 =
            |t: f64| p.ks_rn * math::powf((math::cos(t) - math::cos(theta1)).max(0.0), p.n);
        let sigma2 = |t: f64| {
            let a = theta1 - (t - theta2) / (theta_m - theta2) * (theta1 - theta_m);
            p.ks_rn * math::powf((math::cos(a) - math::cos(theta1)).max(0.0), p.n)
        };
        let tau = |t: f64, sg: f64| {
            let j = p.r * ((theta1 - t) - (1.0 - s) * (math::sin(theta1) - math::sin(t)));
            let strength = p.cohesion + sg * p.tan_phi;
            if j >= 0.0 {
                strength * (1.0 - math::exp(-j / p.shear_modulus))
            } else {
                -strength * (1.0 - math::exp(j / p.shear_modulus))
            }
        };
        let simpson = |f: &dyn Fn(f64) -> [f64; 3], a: f64, b: f64| {
            let m = 40_000;
            let h = (b - a) / m as f64;
            let mut acc = [0.0; 3];
            for i in 0..=m {
                let wgt = if i == 0 || i == m {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                let v = f(a + h * i as f64);
                for k in 0..3 {
                    acc[k] += wgt * v[k];
                }
            }
            acc.map(|x| x * h / 3.0)
        };
        let f1 = |t: f64| {
            let sg = sigma1(t);
            let ta = tau(t, sg);
            [
                sg * math::cos(t) + ta * math::sin(t),
                ta * math::cos(t) - sg * math::sin(t),
                ta,
            ]
        };
        let f2 = |t: f64| {
            let sg = sigma2(t);
            let ta = tau(t, sg);
            [
                sg * math::cos(t) + ta * math::sin(t),
                ta * math::cos(t) - sg * math::sin(t),
                ta,
            ]
        };
        let a = simpson(&f1, theta_m, theta1);
        let bb = simpson(&f2, theta2, theta_m);
        WongReeceForces {
            vertical_load: p.b * p.r * (a[0] + bb[0]),
            drawbar_pull: p.b * p.r * (a[1] + bb[1]),
            torque: p.b * p.r * p.r * (a[2] + bb[2]),
        }
    }

    #[test]
    fn matches_literal_formulas() {
        for n in [1.0, 0.5, 0.79, 1.6] {
            let p = params(n);
            for z in [0.002, 0.015, 0.05, 0.2] {
                for s in [-0.5, 0.0, 0.3, 1.0] {
                    let q = stress_integral(&p, z, s, true);
                    let l = literal(&p, z, s);
                    let scale = l.vertical_load.abs();
                    let tol = 2e-5 * scale;
                    assert!(
                        (q.vertical_load - l.vertical_load).abs() < tol
                            && (q.drawbar_pull - l.drawbar_pull).abs() < tol
                            && (q.torque - l.torque).abs() < tol * p.r,
                        "n={n} z={z} s={s}: {q:?} vs {l:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn zero_and_shear_free() {
        let p = params(1.0);
        assert_eq!(stress_integral(&p, 0.0, 0.2, true), WongReeceForces::ZERO);
        assert_eq!(stress_integral(&p, -0.01, 0.2, true), WongReeceForces::ZERO);
        let f = stress_integral(&p, 0.01, 0.3, false);
        assert_eq!(f.torque, 0.0);
        assert!(f.drawbar_pull < 0.0 && f.vertical_load > 0.0);
        // c1 = c2 = 0 (thetaM = theta2): the rear region vanishes; still finite.
        let p0 = StressParams {
            c1: 0.0,
            c2: 0.0,
            ..p
        };
        let g = stress_integral(&p0, 0.01, 0.0, true);
        assert!(g.vertical_load.is_finite() && g.vertical_load > 0.0);
    }

    #[test]
    fn braking_shear_is_bounded_by_strength() {
        // Full lock (s = -1) at 3 cm: torque bounded by the full-strength shear over the arc.
        let p = params(1.0);
        let z = 0.03;
        let f = stress_integral(&p, z, -1.0, true);
        let theta1 = entry_angle(z, p.r);
        let sigma_max = p.ks_rn * (1.0 - math::cos(theta1));
        let bound = p.b * p.r * p.r * theta1 * (p.cohesion + sigma_max * p.tan_phi);
        assert!(f.torque < 0.0 && f.torque > -bound, "{f:?}, bound {bound}");
        assert!(f.vertical_load > 0.0 && f.drawbar_pull.is_finite());
        assert!((entry_angle(0.41, 0.41) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((entry_angle(1e-3, 0.41) - math::acos(1.0 - 1e-3 / 0.41f64)).abs() < 1e-12);
    }
}
