//! The functions `phi_k(x)` of exponential integrators, `phi_0 = e^x` and
//! `phi_{k+1}(x) = (phi_k(x) - 1/k!)/x`, for k up to 4, without cancellation near 0.

use super::SIXTH;
use crate::math;

/// Powers kept in the Taylor series of `phi4` for `|x| <= 1/2` and for `|x| <= 1` (relative
/// truncation error below 1e-16 in both ranges).
const PHI4_TERMS: [usize; 2] = [13, 17];

/// `1/(m+4)!` for m = 0 ..= 17: the Taylor coefficients of
/// `phi4(x) = (e^x - 1 - x - x^2/2 - x^3/6)/x^4`.
const PHI4_SERIES: [f64; 18] = {
    let mut c = [0.0; 18];
    let mut f = 24.0;
    let mut m = 0;
    while m < c.len() {
        c[m] = 1.0 / f;
        f *= (m + 5) as f64;
        m += 1;
    }
    c
};

/// `phi4(x)` for `|x| <= 1/2` from its series to `x^13` by Estrin's scheme: the powers and
/// the pairs of terms are independent, so the chain of dependent operations is 5 long
/// instead of Horner's 14 (the coefficients are computed for every partial step that misses
/// the cache, with this chain on the step's critical path).
#[inline(always)]
fn phi4_short(x: f64) -> f64 {
    const _: () = assert!(PHI4_TERMS[0] == 13);
    let c = &PHI4_SERIES;
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let pair = |k: usize| c[k] + c[k + 1] * x;
    let q0 = pair(0) + pair(2) * x2;
    let q1 = pair(4) + pair(6) * x2;
    let q2 = pair(8) + pair(10) * x2;
    let q3 = pair(12);
    (q0 + q1 * x4) + (q2 + q3 * x4) * x8
}

/// `[e^x, phi1(x), phi2(x), phi3(x), phi4(x)]`: for `|x| <= 1` with `phi_k(x) = 1/k! +
/// x*phi_{k+1}(x)` from the series of `phi4` (no cancellation, no libm call); beyond, from
/// `expm1` and the recurrence `phi_{k+1} = (phi_k - 1/k!)/x`, which loses at most a few bits for
/// `|x| >= 1`.
#[inline(always)]
pub(super) fn phi_functions(x: f64) -> [f64; 5] {
    if x.abs() <= 1.0 {
        let p4 = if x.abs() <= 0.5 {
            phi4_short(x)
        } else {
            let mut p4 = 0.0;
            for c in PHI4_SERIES[..=PHI4_TERMS[1]].iter().rev() {
                p4 = p4 * x + c;
            }
            p4
        };
        let p3 = 1.0 / 6.0 + x * p4;
        let p2 = 0.5 + x * p3;
        let p1 = 1.0 + x * p2;
        [1.0 + x * p1, p1, p2, p3, p4]
    } else {
        let p1 = math::exp_m1(x) / x;
        let p2 = (p1 - 1.0) / x;
        let p3 = (p2 - 0.5) / x;
        let p4 = (p3 - 1.0 / 6.0) / x;
        [math::exp(x), p1, p2, p3, p4]
    }
}

/// `[e^(2x), phi1(2x) .. phi4(2x)]` from `[e^x, phi1(x) .. phi4(x)]`:
/// `phi_k(2x) = 2^-k (e^x phi_k(x) + sum_{j=1..k} phi_j(x)/(k-j)!)`, every term positive for
/// real x (no cancellation).
#[inline(always)]
pub(super) fn phi_doubled([e, p1, p2, p3, p4]: [f64; 5]) -> [f64; 5] {
    [
        e * e,
        0.5 * (e * p1 + p1),
        0.25 * (e * p2 + p1 + p2),
        0.125 * (e * p3 + 0.5 * p1 + p2 + p3),
        0.0625 * (e * p4 + p1 * SIXTH + 0.5 * p2 + p3 + p4),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estrin_phi4_matches_the_long_horner_series() {
        for i in -50..=50 {
            let x = f64::from(i) / 100.0;
            let mut horner = 0.0;
            for c in PHI4_SERIES.iter().rev() {
                horner = horner * x + c;
            }
            let e = phi4_short(x);
            assert!((e / horner - 1.0).abs() < 6e-16, "{x}: {e} vs {horner}");
        }
    }

    #[test]
    fn doubled_phi_functions_match_the_series() {
        for x in [-0.5, -0.21, -1e-3, 0.0, 1e-4, 0.3, 0.5] {
            let d = phi_doubled(phi_functions(x));
            let s = phi_functions(2.0 * x);
            for (a, b) in d.iter().zip(&s) {
                assert!((a / b - 1.0).abs() < 4e-16, "{x}: {d:?} vs {s:?}");
            }
        }
    }
}
