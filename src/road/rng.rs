//! Counter-based random numbers: a pure hash of `(seed, stream, index)`, no state.
//!
//! The key is mixed by three chained SplitMix64 finalisers (a bijective 64-bit mixer with full
//! avalanche), which is enough for simulation-grade uniforms; two 53-bit uniforms feed a
//! Box-Muller transform. Bit-for-bit reproducible on one platform; across platforms the result
//! depends on the libm `ln`/`cos` of the target (they are not required to be correctly rounded).

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;
const STREAM_MUL: u64 = 0xD6E8_FEB8_6659_FD93;
const SECOND: u64 = 0xA076_1D64_78BD_642F;
/// 2^-53, the spacing of 53-bit uniforms.
const TWO_M53: f64 = 1.0 / 9_007_199_254_740_992.0;

/// SplitMix64 finaliser of `z + golden ratio`.
#[inline]
fn splitmix(z: u64) -> u64 {
    let mut z = z.wrapping_add(GOLDEN);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// 64-bit hash of the key `(seed, stream, index)`.
#[inline]
fn key_hash(seed: u64, stream: u64, index: i64) -> u64 {
    let h = splitmix(seed);
    let h = splitmix(h ^ stream.wrapping_mul(STREAM_MUL));
    splitmix(h ^ index as u64)
}

/// Uniform number in `[0, 1)` keyed by `(seed, stream, index)`, pure (53-bit resolution).
pub fn uniform(seed: u64, stream: u64, index: i64) -> f64 {
    (key_hash(seed, stream, index) >> 11) as f64 * TWO_M53
}

/// Counter-based Gaussian generator: standard normal number keyed by `(seed, stream, index)`,
/// pure (SplitMix64 hash + Box-Muller, cosine branch). Always finite, `|value| < 8.6`.
#[inline]
pub fn gaussian(seed: u64, stream: u64, index: i64) -> f64 {
    let h1 = key_hash(seed, stream, index);
    let h2 = splitmix(h1 ^ SECOND);
    // u1 in (0, 1] so that ln(u1) is finite; u2 in [0, 1).
    let u1 = ((h1 >> 11) + 1) as f64 * TWO_M53;
    let u2 = (h2 >> 11) as f64 * TWO_M53;
    (-2.0 * crate::math::ln(u1)).sqrt() * crate::math::cos(std::f64::consts::TAU * u2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_moments() {
        let n = 400_000;
        let (mut s1, mut s2, mut s4) = (0.0, 0.0, 0.0);
        let mut tail = 0usize;
        for i in 0..n {
            let g = gaussian(7, 3, i - n / 2);
            assert!(g.is_finite());
            s1 += g;
            s2 += g * g;
            s4 += g * g * g * g;
            if g.abs() > 1.959_964 {
                tail += 1;
            }
        }
        let nf = n as f64;
        assert!((s1 / nf).abs() < 0.01, "mean {}", s1 / nf);
        assert!((s2 / nf - 1.0).abs() < 0.01, "var {}", s2 / nf);
        assert!((s4 / nf - 3.0).abs() < 0.06, "kurtosis {}", s4 / nf);
        assert!(
            (tail as f64 / nf - 0.05).abs() < 0.002,
            "tail {}",
            tail as f64 / nf
        );
    }

    #[test]
    fn pure_and_key_sensitive() {
        assert_eq!(gaussian(1, 2, 3).to_bits(), gaussian(1, 2, 3).to_bits());
        let base = gaussian(1, 2, 3);
        assert_ne!(base, gaussian(2, 2, 3));
        assert_ne!(base, gaussian(1, 3, 3));
        assert_ne!(base, gaussian(1, 2, 4));
        assert_ne!(gaussian(1, 2, -3), base);
        // Neighbouring indices are uncorrelated.
        let n = 200_000;
        let mut c = 0.0;
        for i in 0..n {
            c += gaussian(5, 1, i) * gaussian(5, 1, i + 1);
        }
        assert!((c / n as f64).abs() < 0.01);
        // Different seeds are uncorrelated at the same index.
        let mut c = 0.0;
        for i in 0..n {
            c += gaussian(5, 1, i) * gaussian(6, 1, i);
        }
        assert!((c / n as f64).abs() < 0.01);
    }

    #[test]
    fn uniform_range_and_mean() {
        let n = 200_000;
        let mut s = 0.0;
        for i in 0..n {
            let u = uniform(9, 4, i);
            assert!((0.0..1.0).contains(&u));
            s += u;
        }
        assert!((s / n as f64 - 0.5).abs() < 0.005);
    }
}
