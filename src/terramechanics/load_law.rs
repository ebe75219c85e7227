//! Load laws of the lumped soil model and their load factors `F` (MODEL.md section 2):
//! `Fz = F * sqrt(2r) * b * ks * z^(n + 1/2)`.

use super::quadrature::{UNIT_NODES, UNIT_WEIGHTS};
use crate::math;

/// The load law of the point soil contact, `Fz = F*sqrt(2r)*b*ks*z^(n+1/2)` (generated from the
/// FMU's enumeration type `LoadLaw`, whose item descriptions give each `F`).
pub use crate::model_description::enums::LoadLaw;

/// Mean of `(1-u^2)^n` over [c, 1], i.e. `[integral_c^1 (1-u^2)^n du] / (1-c)`, dimensionless.
///
/// The substitution `1 - u = (1-c) v^4` turns the endpoint singularity of `(1-u)^n` (for n < 1)
/// into the smooth factor `v^(4n+3)`, integrated by the 16-point Gauss-Legendre rule. Returns 0
/// for `c >= 1` (the limit) and uses the closed form `(1-c)(2+c)/3` for `n == 1`.
fn mean_power(n: f64, c: f64) -> f64 {
    if c >= 1.0 {
        return 0.0;
    }
    if n == 1.0 {
        return (1.0 - c) * (2.0 + c) / 3.0;
    }
    let a = 1.0 - c;
    let mut sum = 0.0;
    for (&v, &w) in UNIT_NODES.iter().zip(UNIT_WEIGHTS.iter()) {
        let v2 = v * v;
        let v4 = v2 * v2;
        let one_minus_u = a * v4;
        let base = one_minus_u * (2.0 - one_minus_u);
        sum += w * math::powf(base, n) * 4.0 * v2 * v;
    }
    sum
}

/// Bekker load factor `F = integral_0^1 (1-u^2)^n du` for sinkage exponent n, dimensionless
/// (2/3 for n = 1, pi/4 for n = 1/2).
pub fn bekker_load_factor(n: f64) -> f64 {
    mean_power(n, 0.0)
}

/// Wong-Reece closed-form load factor `F = [integral_c^1 (1-u^2)^n du] / (1-c)` for sinkage
/// exponent n and `c = c1 + c2*|s|` (0 <= c < 1), dimensionless; `(1-c)(2+c)/3` for n = 1.
pub fn wong_reece_load_factor(n: f64, c: f64) -> f64 {
    mean_power(n, c)
}

/// Exact derivative `dF/dc` of [`wong_reece_load_factor`] with respect to `c`, dimensionless:
/// the derivative of the implemented quadrature (`-(1 + 2c)/3` for n = 1), 0 for `c >= 1`
/// where the factor is held at its limit 0.
pub fn wong_reece_load_factor_dc(n: f64, c: f64) -> f64 {
    if c >= 1.0 {
        return 0.0;
    }
    if n == 1.0 {
        return -(1.0 + 2.0 * c) / 3.0;
    }
    let a = 1.0 - c;
    let mut sum = 0.0;
    for (&v, &w) in UNIT_NODES.iter().zip(UNIT_WEIGHTS.iter()) {
        let v2 = v * v;
        let v4 = v2 * v2;
        let one_minus_u = a * v4;
        let base = one_minus_u * (2.0 - one_minus_u);
        // d base / d a = 2 v^4 (1 - a v^4), d a / d c = -1.
        let dbase = 2.0 * v4 * (1.0 - one_minus_u);
        sum -= w * n * math::powf(base, n - 1.0) * dbase * 4.0 * v2 * v;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent reference: u = sin(t) turns the integral into integral cos^(2n+1)(t) dt over
    /// [asin c, pi/2]; composite Simpson with many panels.
    fn reference(n: f64, c: f64) -> f64 {
        let a = math::asin(c);
        let b = std::f64::consts::FRAC_PI_2;
        let m = 200_000;
        let h = (b - a) / m as f64;
        let f = |t: f64| math::powf(math::cos(t).max(0.0), 2.0 * n + 1.0);
        let mut s = f(a) + f(b);
        for i in 1..m {
            let t = a + h * i as f64;
            s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(t);
        }
        s * h / 3.0 / (1.0 - c)
    }

    #[test]
    fn n_one_closed_forms() {
        assert!((bekker_load_factor(1.0) - 2.0 / 3.0).abs() < 1e-15);
        let c = 0.43;
        let f = wong_reece_load_factor(1.0, c);
        assert!((f - 0.57 * 2.43 / 3.0).abs() < 1e-15, "{f}");
        // The quadrature path (n slightly off 1) agrees with the closed form.
        let near = wong_reece_load_factor(1.0 + 1e-12, c);
        assert!((near - f).abs() < 1e-10, "{near} vs {f}");
        let near_b = bekker_load_factor(1.0 - 1e-12);
        assert!((near_b - 2.0 / 3.0).abs() < 1e-10, "{near_b}");
        assert!((reference(1.0, c) - f).abs() < 1e-10);
    }

    #[test]
    fn general_n_matches_high_resolution_reference() {
        // Exact for n = 1/2: integral_c^1 sqrt(1-u^2) du = pi/4 - (c sqrt(1-c^2) + asin c)/2.
        for c in [0.0f64, 0.43, 0.75] {
            let exact = (std::f64::consts::FRAC_PI_4
                - 0.5 * (c * (1.0 - c * c).sqrt() + math::asin(c)))
                / (1.0 - c);
            let f = wong_reece_load_factor(0.5, c);
            assert!((f - exact).abs() < 1e-12, "n=0.5 c={c}: {f} vs {exact}");
        }
        for n in [0.5, 0.7, 0.79, 1.1, 1.6, 2.0] {
            for c in [0.0, 0.43, 0.75, 0.95] {
                let f = wong_reece_load_factor(n, c);
                let r = reference(n, c);
                assert!((f / r - 1.0).abs() < 1e-9, "n={n} c={c}: {f} vs {r}");
            }
        }
        assert!((bekker_load_factor(0.5) - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }

    #[test]
    fn factor_limits_and_monotonicity() {
        assert_eq!(wong_reece_load_factor(0.79, 1.0), 0.0);
        // Softer exponent, larger factor; larger c (front-shifted maximum stress), smaller factor.
        assert!(bekker_load_factor(0.5) > bekker_load_factor(1.0));
        assert!(bekker_load_factor(1.0) > bekker_load_factor(1.6));
        let mut last = f64::INFINITY;
        for i in 0..20 {
            let f = wong_reece_load_factor(1.6, i as f64 * 0.05);
            assert!(f < last && f > 0.0);
            last = f;
        }
    }

    #[test]
    fn factor_derivative_matches_a_difference() {
        for n in [0.5, 0.79, 1.0, 1.6] {
            for c in [0.0, 0.3, 0.43, 0.75, 0.9] {
                let h = 1e-6;
                let fd = (wong_reece_load_factor(n, c + h) - wong_reece_load_factor(n, c - h))
                    / (2.0 * h);
                let d = wong_reece_load_factor_dc(n, c);
                assert!(
                    (d - fd).abs() < 1e-8 * (1.0 + fd.abs()),
                    "n={n} c={c}: {d} vs {fd}"
                );
            }
        }
        assert_eq!(wong_reece_load_factor_dc(1.6, 1.0), 0.0);
    }

    #[test]
    fn names_round_trip() {
        for law in LoadLaw::ALL {
            assert_eq!(LoadLaw::from_name(law.name()), Some(law));
        }
        assert_eq!(LoadLaw::from_name("wong_reece"), Some(LoadLaw::WongReece));
        assert_eq!(LoadLaw::from_name("Paper"), None);
    }
}
