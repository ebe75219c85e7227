//! Safeguarded Newton solver for the static sinkage `Fz(z0) = W` of a load law without a closed
//! form: Newton steps inside a shrinking bracket, bisection when a step leaves the bracket or the
//! slope is not positive.

/// Maximum number of iterations of [`solve_increasing`].
const MAX_ITER: usize = 200;

/// Solves `g(z) = target` for z in [lo, hi] (m), where `g(z)` returns the value and its slope
/// (e.g. N and N/m), `g(lo) < target <= g(hi)`, starting from `guess` (clamped into the bracket).
/// Converges to |dz| <= 1e-15 m + 1e-13*z. The error names the failure (non-finite value, no
/// convergence).
pub fn solve_increasing<G: FnMut(f64) -> (f64, f64)>(
    mut g: G,
    target: f64,
    lo: f64,
    hi: f64,
    guess: f64,
) -> Result<f64, String> {
    let (mut lo, mut hi) = (lo, hi);
    let mut z = if guess.is_finite() && guess > lo && guess < hi {
        guess
    } else {
        0.5 * (lo + hi)
    };
    for _ in 0..MAX_ITER {
        let (value, slope) = g(z);
        if !value.is_finite() {
            return Err(format!(
                "load law gave non-finite load {value} N at sinkage {z} m"
            ));
        }
        let residual = value - target;
        if residual == 0.0 {
            return Ok(z);
        }
        if residual < 0.0 {
            lo = z;
        } else {
            hi = z;
        }
        let newton = z - residual / slope;
        let next = if slope > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let tol = 1e-15 + 1e-13 * next.abs();
        if (next - z).abs() <= tol || hi - lo <= tol {
            return Ok(next);
        }
        z = next;
    }
    Err(format!(
        "static sinkage did not converge in {MAX_ITER} iterations (bracket [{lo}, {hi}] m)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_law_root() {
        let g = |z: f64| (1000.0 * crate::math::powf(z, 1.5), 1500.0 * z.sqrt());
        let z = solve_increasing(g, 10.0, 0.0, 1.0, 0.9).unwrap();
        assert!(
            (z - crate::math::powf(0.01f64, 1.0 / 1.5)).abs() < 1e-14,
            "{z}"
        );
    }

    #[test]
    fn bad_slope_falls_back_to_bisection() {
        // Slope reported with the wrong sign: pure bisection must still converge.
        let g = |z: f64| (z * z * z, -1.0);
        let z = solve_increasing(g, 0.125, 0.0, 2.0, 1.9).unwrap();
        assert!((z - 0.5).abs() < 1e-12, "{z}");
    }

    #[test]
    fn non_finite_is_an_error() {
        let g = |_z: f64| (f64::NAN, 1.0);
        let err = solve_increasing(g, 1.0, 0.0, 1.0, 0.5).unwrap_err();
        assert!(err.contains("non-finite"), "{err}");
    }
}
