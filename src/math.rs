//! The elementary functions of the physics and the road, the same bits on every platform.
//!
//! `f64::exp`, `f64::sin`, `f64::powf`, ... call the platform's C library (glibc on Linux,
//! mingw's msvcrt and libmingwex on Windows), whose last bits differ between platforms; a ride
//! with flights amplifies such a difference until the runs part. These call the `libm` crate (a
//! pure-Rust port of musl's libm) instead, so that a seed means the same road and a run the same
//! numbers on Linux and Windows. `sqrt`, `abs`, `powi` and the arithmetic are exact or computed
//! by the compiler's own code on both, and stay as they are. The physics uses only these; a
//! clippy rule (`clippy.toml`, `disallowed-methods`) refuses the platform's functions in it.

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// e^x - 1, accurate near x = 0.
#[inline]
pub fn exp_m1(x: f64) -> f64 {
    libm::expm1(x)
}

/// The natural logarithm of x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// x^y.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// The sine of x (radians).
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// The cosine of x (radians).
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// The sine and the cosine of x (radians).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// The tangent of x (radians).
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// The arcsine of x, radians in [-π/2, π/2].
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// The arccosine of x, radians in [0, π].
#[inline]
pub fn acos(x: f64) -> f64 {
    libm::acos(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// glibc's functions are the accuracy reference (mingw's are not: its pow is 3 ulps off
    /// at 10.04^1.37, which is why this module exists).
    #[test]
    #[cfg_attr(windows, ignore = "mingw's libm is no accuracy reference")]
    fn agree_with_the_platform_to_an_ulp_or_two() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        for i in 1..2000 {
            let x = i as f64 * 0.00731 - 3.0;
            let p = x.abs() + 0.1;
            #[allow(clippy::disallowed_methods)]
            let pairs = [
                (exp(x), x.exp()),
                (exp_m1(x), x.exp_m1()),
                (ln(p), p.ln()),
                (powf(p, 1.37), p.powf(1.37)),
                (sin(x), x.sin()),
                (cos(x), x.cos()),
                (sin_cos(x).0, x.sin()),
                (sin_cos(x).1, x.cos()),
                (tan(x * 0.4), (x * 0.4).tan()),
                (asin(x / 12.0), (x / 12.0).asin()),
                (acos(x / 12.0), (x / 12.0).acos()),
            ];
            for (k, (a, b)) in pairs.into_iter().enumerate() {
                assert!(ulps(a, b) <= 2, "function {k} at {x}: {a} vs {b}");
            }
        }
    }
}
