//! The 16-point Gauss-Legendre rule (exact for polynomials of degree <= 31), allocation-free.

/// Positive nodes of the 16-point Gauss-Legendre rule on [-1, 1]; the other 8 are their negatives.
const HALF_NODES: [f64; 8] = [
    0.095_012_509_837_637_44,
    0.281_603_550_779_258_9,
    0.458_016_777_657_227_37,
    0.617_876_244_402_643_8,
    0.755_404_408_355_003,
    0.865_631_202_387_831_8,
    0.944_575_023_073_232_6,
    0.989_400_934_991_649_9,
];

/// Weights belonging to [`HALF_NODES`].
const HALF_WEIGHTS: [f64; 8] = [
    0.189_450_610_455_068_47,
    0.182_603_415_044_923_6,
    0.169_156_519_395_002_56,
    0.149_595_988_816_576_82,
    0.124_628_971_255_533_95,
    0.095_158_511_682_492_9,
    0.062_253_523_938_647_776,
    0.027_152_459_411_754_058,
];

/// Number of points of the rule.
pub const POINTS: usize = 16;

const fn unit_rule() -> ([f64; POINTS], [f64; POINTS]) {
    let mut x = [0.0; POINTS];
    let mut w = [0.0; POINTS];
    let mut i = 0;
    while i < 8 {
        // Ascending order on [0, 1]: negative nodes first.
        x[7 - i] = 0.5 * (1.0 - HALF_NODES[i]);
        w[7 - i] = 0.5 * HALF_WEIGHTS[i];
        x[8 + i] = 0.5 * (1.0 + HALF_NODES[i]);
        w[8 + i] = 0.5 * HALF_WEIGHTS[i];
        i += 1;
    }
    (x, w)
}

/// Nodes of the 16-point Gauss-Legendre rule mapped to [0, 1], ascending, dimensionless.
pub const UNIT_NODES: [f64; POINTS] = unit_rule().0;

/// Weights of the rule on [0, 1] (they sum to 1), dimensionless.
pub const UNIT_WEIGHTS: [f64; POINTS] = unit_rule().1;

/// Integral of `f` over [a, b] by the 16-point Gauss-Legendre rule (units of f times units of x).
pub fn integrate<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64) -> f64 {
    let h = b - a;
    let mut sum = 0.0;
    for (x, w) in UNIT_NODES.iter().zip(UNIT_WEIGHTS.iter()) {
        sum += w * f(a + h * x);
    }
    sum * h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Legendre polynomial P_n(x) and its derivative, by the three-term recurrence.
    fn legendre(n: usize, x: f64) -> (f64, f64) {
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let kf = k as f64;
            let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
            p0 = p1;
            p1 = p2;
        }
        let dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
        (p1, dp)
    }

    #[test]
    fn table_matches_newton_roots_of_p16() {
        for (i, (&x_tab, &w_tab)) in HALF_NODES.iter().zip(HALF_WEIGHTS.iter()).enumerate() {
            // Root number 8 - i counted from +1 downwards.
            let k = 8 - i;
            let mut x = crate::math::cos(std::f64::consts::PI * (k as f64 - 0.25) / 16.5);
            for _ in 0..50 {
                let (p, dp) = legendre(16, x);
                x -= p / dp;
            }
            let (_, dp) = legendre(16, x);
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            assert!((x - x_tab).abs() < 1e-15, "node {i}: {x} vs {x_tab}");
            assert!((w - w_tab).abs() < 1e-14, "weight {i}: {w} vs {w_tab}");
        }
    }

    #[test]
    fn exact_for_degree_31_not_32() {
        for deg in 0..=31 {
            let q = integrate(|x| x.powi(deg), 0.0, 2.0);
            let exact = 2f64.powi(deg + 1) / (deg + 1) as f64;
            assert!(
                (q / exact - 1.0).abs() < 1e-13,
                "degree {deg}: {q} vs {exact}"
            );
        }
        // Degree 32: P16 vanishes at the nodes, so P16^2 (exact integral 2/33) gives 0.
        let q = integrate(|x| legendre(16, x).0.powi(2), -1.0, 1.0);
        assert!(q.abs() < 1e-20, "P16^2 gave {q}");
        let s = integrate(f64::sin, 0.0, std::f64::consts::PI);
        assert!((s - 2.0).abs() < 1e-14, "{s}");
        assert!((UNIT_WEIGHTS.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(UNIT_NODES.windows(2).all(|w| w[0] < w[1]));
    }
}
