//! Harmonic (sum of cosines) road, tabulated lazily (MODEL.md section 4, `harmonic`).
//!
//! `q(x) = sum_i A_i*cos(2*pi*n_i*x + phi_i)`, `A_i = sqrt(2*Gd(n_i)*dn_i)`, over
//! `HARMONIC_N_MIN..HARMONIC_N_MAX` = 0.011..10 cycle/m.
//!
//! **Band spacing: logarithmic.** Band `i` spans `[e_i, e_(i+1)]` with
//! `e_i = n_min*(n_max/n_min)^(i/N)`. Over three decades a `n^-2` spectrum puts most of the
//! variance in the lowest octaves: linear spacing with 1000 bands gives `dn = 0.01` cycle/m, so the
//! first band (0.011..0.021) alone spans a factor 3.6 of `Gd` and the 0.05..0.2 decade (where the
//! PSD is verified and much of the ride excitation lies) gets only 15 bands, while ~900 bands are
//! spent above 1 cycle/m where there is little power. Log spacing gives a constant relative width
//! (0.68 % with 1000 bands, `Gd` varies by 1.4 % across a band) and the same resolution per decade,
//! and its lines are incommensurate, so the road does not repeat (linear spacing repeats every
//! `1/dn` = 100 m up to the jitter).
//!
//! Centres `n_i` are uniform within their band and phases uniform in `[0, 2*pi)`, both from the
//! seed through [`uniform`].
//!
//! **Tabulation.** The sum is evaluated on the `dx_cache` grid in blocks of 1024 nodes (value and
//! analytic slope, each band by an exact complex rotation from the block start, not one `cos`
//! per node) and interpolated by cubic Hermite with the analytic slopes. The interpolation error
//! of one cosine of frequency `n` is at most `(2*pi*n*h)^4/384` of its amplitude: with
//! `h = dx_cache` = 1 cm, 4.1e-4 at 10 cycle/m (linear interpolation would be
//! `(pi*n*h)^2/2` = 4.9 %), 6.6e-7 at 2 cycle/m.

use super::block_cache::{BLOCK, BLOCK_BITS, BlockCache};
use super::rng::uniform;
use super::{Profile, RoadSpectrum};
use crate::math;
use std::f64::consts::TAU;

/// Lowest band edge of the harmonic road, cycle/m.
pub const HARMONIC_N_MIN: f64 = 0.011;
/// Highest band edge of the harmonic road, cycle/m.
pub const HARMONIC_N_MAX: f64 = 10.0;

/// Largest `|x|/dx_cache` that is tabulated; farther distances give `f64::NAN`.
const MAX_NODE: f64 = (1u64 << 30) as f64;
/// Stream of the band-centre jitter.
const STREAM_JITTER: u64 = 0x4A52_0001;
/// Stream of the phases.
const STREAM_PHASE: u64 = 0x4A52_0002;
/// Nodes per block plus the first of the next block.
const NODES: usize = BLOCK + 1;

/// Sum-of-cosines road with log-spaced jittered bands, lazily tabulated on a fine grid.
#[derive(Clone, Debug)]
pub struct HarmonicRoad {
    spectrum: RoadSpectrum,
    /// Band centre frequencies, cycle/m.
    freq: Vec<f64>,
    /// Amplitudes, m.
    amp: Vec<f64>,
    /// Phases, rad.
    phase: Vec<f64>,
    dx: f64,
    inv_dx: f64,
    /// Block `b` (nodes `b*1024 ..= b*1024+1024`): values then slopes * dx.
    cache: BlockCache,
}

impl HarmonicRoad {
    /// Road of `n_bands` log-spaced bands over 0.011..10 cycle/m, keyed by `seed`, tabulated on
    /// a grid of `dx_cache` m. `n_bands = 0` gives a flat road; a non-finite or non-positive
    /// `dx_cache` gives `f64::NAN` everywhere.
    pub fn new(spectrum: RoadSpectrum, seed: u64, n_bands: usize, dx_cache: f64) -> Self {
        let ratio = HARMONIC_N_MAX / HARMONIC_N_MIN;
        let edge = |i: usize| HARMONIC_N_MIN * math::powf(ratio, i as f64 / n_bands as f64);
        let mut freq = Vec::with_capacity(n_bands);
        let mut amp = Vec::with_capacity(n_bands);
        let mut phase = Vec::with_capacity(n_bands);
        for i in 0..n_bands {
            let (lo, hi) = (edge(i), edge(i + 1));
            let n = lo + (hi - lo) * uniform(seed, STREAM_JITTER, i as i64);
            freq.push(n);
            amp.push((2.0 * spectrum.psd(n) * (hi - lo)).sqrt());
            phase.push(TAU * uniform(seed, STREAM_PHASE, i as i64));
        }
        let valid = dx_cache.is_finite() && dx_cache > 0.0;
        HarmonicRoad {
            spectrum,
            freq,
            amp,
            phase,
            dx: dx_cache,
            inv_dx: if valid { 1.0 / dx_cache } else { f64::NAN },
            cache: BlockCache::new(2 * NODES),
        }
    }

    /// Spectrum of the road.
    pub fn spectrum(&self) -> RoadSpectrum {
        self.spectrum
    }

    /// Number of bands.
    pub fn n_bands(&self) -> usize {
        self.freq.len()
    }

    /// Standard deviation of the road, m: `sqrt(sum A_i^2/2)`.
    pub fn sigma(&self) -> f64 {
        (self.amp.iter().map(|a| a * a).sum::<f64>() / 2.0).sqrt()
    }

    /// Exact sum of the cosines at `x` m (slow: one `cos` per band), m.
    pub fn height_exact(&self, x: f64) -> f64 {
        let mut q = 0.0;
        for ((&n, &a), &p) in self.freq.iter().zip(&self.amp).zip(&self.phase) {
            q += a * math::cos(TAU * (n * x).rem_euclid(1.0) + p);
        }
        q
    }

    #[inline(always)]
    fn block(&mut self, key: i64) -> usize {
        match self.cache.hot(key) {
            Some(base) => base,
            None => self.block_slow(key),
        }
    }

    #[cold]
    #[inline(never)]
    fn block_slow(&mut self, key: i64) -> usize {
        let (base, miss) = self.cache.find_or_claim(key);
        if miss {
            let x0 = (key * BLOCK as i64) as f64 * self.dx;
            let (val, slope) = self.cache.data[base..base + 2 * NODES].split_at_mut(NODES);
            val.fill(0.0);
            slope.fill(0.0);
            for ((&n, &a), &p) in self.freq.iter().zip(&self.amp).zip(&self.phase) {
                let (mut s, mut c) = math::sin_cos(TAU * (n * x0).rem_euclid(1.0) + p);
                let (sd, cd) = math::sin_cos(TAU * n * self.dx);
                // Slope per grid step: d q/d x * dx = -2*pi*n*dx*A*sin.
                let ds = -TAU * n * self.dx * a;
                for m in 0..NODES {
                    val[m] += a * c;
                    slope[m] += ds * s;
                    let c2 = c * cd - s * sd;
                    s = s * cd + c * sd;
                    c = c2;
                }
            }
        }
        base
    }
}

impl HarmonicRoad {
    /// Height m (as [`Profile::height`], bit for bit) and its exact derivative dq/dx
    /// (dimensionless) at `x` m: the derivative of the cubic-Hermite interpolant (continuous,
    /// the tabulated analytic slope at the nodes); `f64::NAN` where the height is.
    pub fn height_and_slope(&mut self, x: f64) -> (f64, f64) {
        let s = x * self.inv_dx;
        if s.is_nan() || s.abs() >= MAX_NODE {
            return (f64::NAN, f64::NAN);
        }
        let fl = s.floor();
        let t = s - fl;
        let i = fl as i64;
        let base = self.block(i >> BLOCK_BITS);
        let k = base + (i & (BLOCK as i64 - 1)) as usize;
        let d = &self.cache.data;
        let (p0, p1) = (d[k], d[k + 1]);
        let (m0, m1) = (d[k + NODES], d[k + 1 + NODES]);
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        let height = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
        // d/dt of the basis; dt/dx = 1/dx.
        let g00 = 6.0 * t2 - 6.0 * t;
        let g10 = 3.0 * t2 - 4.0 * t + 1.0;
        let g11 = 3.0 * t2 - 2.0 * t;
        let slope = (g00 * (p0 - p1) + g10 * m0 + g11 * m1) * self.inv_dx;
        (height, slope)
    }
}

impl Profile for HarmonicRoad {
    /// Cubic-Hermite interpolated height at `x` m, m; `f64::NAN` for non-finite `x` or
    /// `|x| >= 2^30*dx_cache`.
    #[inline]
    fn height(&mut self, x: f64) -> f64 {
        let s = x * self.inv_dx;
        if s.is_nan() || s.abs() >= MAX_NODE {
            return f64::NAN;
        }
        let fl = s.floor();
        let t = s - fl;
        let i = fl as i64;
        let base = self.block(i >> BLOCK_BITS);
        let k = base + (i & (BLOCK as i64 - 1)) as usize;
        let d = &self.cache.data;
        let (p0, p1) = (d[k], d[k + 1]);
        let (m0, m1) = (d[k + NODES], d[k + 1 + NODES]);
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1
    }
}

#[cfg(test)]
mod tests {
    use super::super::{N00_DEFAULT, RoadClass, welch_psd};
    use super::*;

    fn spec() -> RoadSpectrum {
        RoadSpectrum::iso(RoadClass::E, N00_DEFAULT).expect("iso class")
    }

    #[test]
    fn slope_is_the_interpolant_derivative() {
        let mut r = HarmonicRoad::new(spec(), 4, 1000, 0.01);
        for k in 0..400 {
            let x = -3.0 + k as f64 * 0.01737;
            let (h, g) = r.height_and_slope(x);
            assert_eq!(h.to_bits(), r.height(x).to_bits());
            let e = 1e-7;
            let fd = (r.height(x + e) - r.height(x - e)) / (2.0 * e);
            assert!(
                (g - fd).abs() < 1e-6 * fd.abs() + 1e-8,
                "x {x}: {g} vs {fd}"
            );
        }
        // At a node: the tabulated analytic slope.
        let (_, g) = r.height_and_slope(0.5);
        let exact: f64 = (0..r.n_bands())
            .map(|i| {
                -TAU * r.freq[i]
                    * r.amp[i]
                    * math::sin(TAU * (r.freq[i] * 0.5).rem_euclid(1.0) + r.phase[i])
            })
            .sum();
        assert!((g - exact).abs() < 1e-9, "{g} vs {exact}");
    }

    #[test]
    fn bands_amplitudes_and_sigma() {
        let s = spec();
        let r = HarmonicRoad::new(s, 4, 1000, 0.01);
        assert_eq!(r.n_bands(), 1000);
        assert!(r.freq.windows(2).all(|w| w[0] < w[1]));
        assert!(r.freq[0] >= HARMONIC_N_MIN && r.freq[999] <= HARMONIC_N_MAX);
        // Variance = integral of Gd over 0.011..10 = gd_n0*N0^2*(1/0.011 - 1/10).
        let var = s.gd_n0 * 0.01 * (1.0 / HARMONIC_N_MIN - 1.0 / HARMONIC_N_MAX);
        assert!(
            (r.sigma() / var.sqrt() - 1.0).abs() < 0.02,
            "sigma {}",
            r.sigma()
        );
        assert!(r.phase.iter().all(|p| (0.0..TAU).contains(p)));
        // Empirical sigma over 20 km equals the analytic one.
        let mut r = r;
        let (mut s1, mut s2) = (0.0, 0.0);
        let n = 400_000;
        for k in 0..n {
            let q = r.height(k as f64 * 0.05);
            s1 += q;
            s2 += q * q;
        }
        let nf = n as f64;
        let sig = (s2 / nf - (s1 / nf).powi(2)).sqrt();
        assert!(
            (sig / r.sigma() - 1.0).abs() < 0.05,
            "empirical {sig} vs {}",
            r.sigma()
        );
        let flat = HarmonicRoad::new(s, 4, 0, 0.01);
        assert_eq!(flat.sigma(), 0.0);
        assert_eq!(HarmonicRoad::new(s, 4, 0, 0.01).height(3.0), 0.0);
    }

    #[test]
    fn tabulation_matches_exact_sum() {
        let s = spec();
        let mut r = HarmonicRoad::new(s, 9, 1000, 0.01);
        let mut worst: f64 = 0.0;
        for k in 0..3000 {
            let x = -700.0 + k as f64 * 0.7913;
            worst = worst.max((r.height(x) - r.height_exact(x)).abs());
        }
        // The bound (2*pi*n*h)^4/384 * A summed over the bands is ~1e-6 m here.
        assert!(worst < 2e-6, "worst interpolation error {worst} m");
        // At grid nodes the table is the exact sum (rotation error only).
        for k in 0..200 {
            let x = (k * 37 - 3000) as f64 * 0.01;
            assert!((r.height(x) - r.height_exact(x)).abs() < 1e-10);
        }
    }

    #[test]
    fn tabulation_accuracy_single_band_at_10_per_m() {
        // One cosine at the top frequency: the error obeys the documented bound.
        let s = spec();
        let mut r = HarmonicRoad::new(s, 1, 1, 0.01);
        r.freq[0] = 10.0;
        r.amp[0] = 1.0;
        r.cache.clear();
        let mut worst: f64 = 0.0;
        for k in 0..10_000 {
            let x = k as f64 * 0.000_731;
            worst = worst.max((r.height(x) - r.height_exact(x)).abs());
        }
        let bound = (TAU * 10.0 * 0.01f64).powi(4) / 384.0;
        assert!(
            worst <= bound && worst > 0.1 * bound,
            "error {worst}, bound {bound}"
        );
    }

    #[test]
    fn same_bits_whatever_order_and_seeds_differ() {
        let s = spec();
        let mut a = HarmonicRoad::new(s, 2, 500, 0.01);
        let xs: Vec<f64> = (0..2000).map(|k| -20.0 + k as f64 * 0.0517).collect();
        let v: Vec<u64> = xs.iter().map(|&x| a.height(x).to_bits()).collect();
        let mut b = HarmonicRoad::new(s, 2, 500, 0.01);
        b.height(5000.0);
        for k in (0..xs.len()).rev() {
            assert_eq!(b.height(xs[k]).to_bits(), v[k]);
            if k % 50 == 0 {
                b.height(-900.0 - k as f64);
            }
        }
        let mut c = HarmonicRoad::new(s, 3, 500, 0.01);
        let diff: f64 = xs.iter().map(|&x| (c.height(x) - a.height(x)).abs()).sum();
        assert!(diff / xs.len() as f64 > 0.01);
        assert!(a.height(f64::NAN).is_nan() && a.height(f64::INFINITY).is_nan());
        assert!(HarmonicRoad::new(s, 2, 10, 0.0).height(1.0).is_nan());
    }

    #[test]
    fn welch_spectrum_matches_iso() {
        let s = spec();
        let mut r = HarmonicRoad::new(s, 1, 1000, 0.01);
        let q: Vec<f64> = (0..600_000).map(|i| r.height(i as f64 * 0.01)).collect();
        let (n, g) = welch_psd(&q, 0.01, 8192);
        let (ratio, slope) = super::super::welch::ratio_and_slope(&n, &g, &s);
        assert!((ratio - 1.0).abs() < 0.1, "mean ratio {ratio}");
        assert!((slope + 2.0).abs() < 0.1, "slope {slope}");
    }
}
