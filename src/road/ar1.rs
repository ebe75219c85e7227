//! Exact Ornstein-Uhlenbeck (AR(1)) road on a distance grid (MODEL.md section 4, `ar1`).
//!
//! Nodes `x_i = i*dx_road` for any integer `i`:
//!
//! - `q[0] = sigma*g(seed, INIT, 0)`;
//! - forward, `i >= 0`: `q[i+1] = phi*q[i] + sigma*sqrt(1 - phi^2)*g(seed, FWD, i)`;
//! - backward, `i <= 0`: `q[i-1] = phi*q[i] + sigma*sqrt(1 - phi^2)*g(seed, BWD, -i)`;
//!
//! with `phi = exp(-2*pi*n00*dx_road)`, `sigma` = [`RoadSpectrum::ou_sigma`] and `g` the
//! counter-based [`gaussian`]. Both chains are the same stationary OU process seen from node 0,
//! so the road is stationary on the whole line. Linear interpolation between nodes.
//!
//! Storage: one checkpoint per block of 1024 nodes on each side of 0 (the value at the block's
//! first node, filled in order from 0 by the same arithmetic as the blocks themselves, so a node
//! has the same bits whatever the access order), and an LRU cache of 4 blocks of node values.
//! Sequential access costs one block fill (1024 Gaussians) per 1024 nodes (a fill of the
//! last checkpointed block appends the next checkpoint); the hot path (same block as the last
//! call) is a floor, a compare and an interpolation. Checkpoints cost 8 bytes
//! per 1024 nodes (5 km at 1 cm: 4 kB) and 4096 per side are reserved up front, so a run of up to
//! 42 km at 1 cm never allocates after construction.

use super::block_cache::{BLOCK, BLOCK_BITS, BlockCache};
use super::rng::gaussian;
use super::{Profile, RoadSpectrum};
use crate::math;

/// Largest `|i|` of a node that is generated (2^27: 1342 km at 1 cm); farther distances give
/// `f64::NAN`. The first visit to node `i` costs `|i|` Gaussians (~25 ns each: ~3.5 s for the
/// farthest node) and `|i|/128` bytes of checkpoints; later visits are O(1024).
pub const MAX_NODE: i64 = 1 << 27;

/// Stream of the initial value `q[0]`.
const STREAM_INIT: u64 = 0x0A51_0001;
/// Stream of the forward innovations.
const STREAM_FWD: u64 = 0x0A51_0002;
/// Stream of the backward innovations.
const STREAM_BWD: u64 = 0x0A51_0003;
/// Checkpoints reserved per side at construction.
const RESERVED_CHECKPOINTS: usize = 4096;
/// Distance below a node, in units of the road grid, within which
/// [`Ar1Road::height_and_slope_ahead`] counts a point as on the node.
pub const AHEAD_TOLERANCE: f64 = 1e-9;

/// Values per cached block: 1024 nodes and the first node of the next block.
const WIDTH: usize = BLOCK + 1;

/// Exact AR(1)/Ornstein-Uhlenbeck road profile along distance, computable at any `x`.
#[derive(Clone, Debug)]
pub struct Ar1Road {
    spectrum: RoadSpectrum,
    dx: f64,
    inv_dx: f64,
    seed: u64,
    phi: f64,
    innov: f64,
    /// `fwd[b]` = `q[b*1024]`, `b >= 0`.
    fwd: Vec<f64>,
    /// `bwd[b]` = `q[-b*1024]`, `b >= 0`.
    bwd: Vec<f64>,
    /// Forward block `b` has key `b`; backward block `b` (nodes `-b*1024 ..= -b*1024-1024`, in
    /// that order) has key `-b-1`.
    cache: BlockCache,
    /// The segment found last: its left node index as `f64` (NaN: none) and node heights, m.
    /// Consecutive lookups mostly fall in the same 1 cm segment; this answers them with two
    /// compares and gives the same bits as the full lookup.
    last: (f64, f64, f64),
}

impl Ar1Road {
    /// Road of the given spectrum on a grid of `dx_road` m, keyed by `seed`.
    ///
    /// Expects finite positive `dx_road` and a spectrum with finite positive `gd_n0`, `n00`;
    /// otherwise every height is `f64::NAN` (no panic).
    pub fn new(spectrum: RoadSpectrum, dx_road: f64, seed: u64) -> Self {
        let sigma = spectrum.ou_sigma();
        let valid = dx_road.is_finite() && dx_road > 0.0 && sigma.is_finite();
        let a = 2.0 * std::f64::consts::PI * spectrum.n00 * dx_road;
        let phi = math::exp(-a);
        // sigma*sqrt(1 - phi^2), with 1 - phi^2 = -expm1(-2a) accurate for small a.
        let innov = sigma * (-math::exp_m1(-2.0 * a)).sqrt();
        let q0 = if valid {
            sigma * gaussian(seed, STREAM_INIT, 0)
        } else {
            f64::NAN
        };
        let mut fwd = Vec::with_capacity(RESERVED_CHECKPOINTS);
        let mut bwd = Vec::with_capacity(RESERVED_CHECKPOINTS);
        fwd.push(q0);
        bwd.push(q0);
        Ar1Road {
            spectrum,
            dx: dx_road,
            inv_dx: if valid { 1.0 / dx_road } else { f64::NAN },
            seed,
            phi,
            innov,
            fwd,
            bwd,
            cache: BlockCache::new(WIDTH),
            last: (f64::NAN, 0.0, 0.0),
        }
    }

    /// Spectrum of the road.
    pub fn spectrum(&self) -> RoadSpectrum {
        self.spectrum
    }

    /// Grid spacing, m.
    pub fn dx_road(&self) -> f64 {
        self.dx
    }

    /// Seed of the road.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Height of grid node `i` (`x = i*dx_road`), m; `f64::NAN` for `|i| > MAX_NODE`.
    pub fn node(&mut self, i: i64) -> f64 {
        if !(-MAX_NODE..=MAX_NODE).contains(&i) || self.inv_dx.is_nan() {
            return f64::NAN;
        }
        let (key, off) = if i >= 0 {
            (i >> BLOCK_BITS, (i & (BLOCK as i64 - 1)) as usize)
        } else {
            let j = -i;
            (-(j >> BLOCK_BITS) - 1, (j & (BLOCK as i64 - 1)) as usize)
        };
        let base = self.block(key);
        self.cache.data[base + off]
    }

    /// Offset in the cache of block `key`, filling it on a miss.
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
            let (b, stream) = if key >= 0 {
                (key as usize, STREAM_FWD)
            } else {
                ((-key - 1) as usize, STREAM_BWD)
            };
            let cps = if key >= 0 {
                &mut self.fwd
            } else {
                &mut self.bwd
            };
            extend_checkpoints(cps, b, self.phi, self.innov, self.seed, stream);
            let q0 = cps[b];
            let out = &mut self.cache.data[base..base + WIDTH];
            fill_block(out, q0, b, self.phi, self.innov, self.seed, stream);
            // The block's last value is the next checkpoint (same arithmetic, same bits): a
            // walk in order then draws each Gaussian once, not once here and once in
            // `extend_checkpoints`.
            if cps.len() == b + 1 {
                cps.push(out[BLOCK]);
            }
        }
        base
    }
}

/// Innovation index of the step leaving block-local node `m` of block `b`: `|i|` of the node left
/// behind (`i` forward, `-i` backward), so each side has its own keys.
#[inline(always)]
fn innovation_index(b: usize, m: usize) -> i64 {
    (b * BLOCK + m) as i64
}

/// Append checkpoints in order until `cps[b]` exists.
fn extend_checkpoints(cps: &mut Vec<f64>, b: usize, phi: f64, innov: f64, seed: u64, stream: u64) {
    while cps.len() <= b {
        let last = cps.len() - 1;
        let mut q = cps[last];
        for m in 0..BLOCK {
            q = phi * q + innov * gaussian(seed, stream, innovation_index(last, m));
        }
        cps.push(q);
    }
}

/// Fill `out` (1025 values) with the nodes of block `b` starting from its checkpoint `q0`, by the
/// same arithmetic as [`extend_checkpoints`] so `out[1024]` equals the next checkpoint bit for bit.
fn fill_block(out: &mut [f64], q0: f64, b: usize, phi: f64, innov: f64, seed: u64, stream: u64) {
    let mut q = q0;
    out[0] = q;
    for m in 0..BLOCK {
        q = phi * q + innov * gaussian(seed, stream, innovation_index(b, m));
        out[m + 1] = q;
    }
}

impl Ar1Road {
    /// The grid segment containing `x`: (height of its left node m, of its right node m,
    /// fraction of the way along it); None for non-finite `x` or `|x| >= MAX_NODE*dx_road`.
    #[inline(always)]
    fn segment(&mut self, x: f64) -> Option<(f64, f64, f64)> {
        let s = x * self.inv_dx;
        let (i0, lo, hi) = self.last;
        // False for a NaN `s` or an empty `last`.
        if s >= i0 && s < i0 + 1.0 {
            return Some((lo, hi, s - i0));
        }
        self.segment_slow(s)
    }

    /// [`Ar1Road::segment`] for `s = x/dx_road` outside the last segment; remembers the result.
    #[inline(never)]
    fn segment_slow(&mut self, s: f64) -> Option<(f64, f64, f64)> {
        if s.is_nan() || s.abs() >= MAX_NODE as f64 {
            return None;
        }
        // floor without a libm call (the x86_64 baseline has no SSE4.1 rounding instruction)
        let trunc = s as i64;
        let i = if (trunc as f64) > s { trunc - 1 } else { trunc };
        let t = s - i as f64;
        let (lo, hi) = if i >= 0 {
            let base = self.block(i >> BLOCK_BITS);
            let k = base + (i & (BLOCK as i64 - 1)) as usize;
            (self.cache.data[k], self.cache.data[k + 1])
        } else {
            // Nodes i+1 (block-local m) and i (m+1) of backward block of j = -(i+1).
            let j = -(i + 1);
            let base = self.block(-(j >> BLOCK_BITS) - 1);
            let k = base + (j & (BLOCK as i64 - 1)) as usize;
            (self.cache.data[k + 1], self.cache.data[k])
        };
        self.last = (i as f64, lo, hi);
        Some((lo, hi, t))
    }

    /// Like [`Ar1Road::height_and_slope`], but a point less than `AHEAD_TOLERANCE` grid
    /// spacings below a node belongs to the segment that starts at that node (the height is
    /// then that segment's, extrapolated by at most the tolerance). The slope is the right
    /// limit at a node: what a wheel moving forward from there feels, whatever the rounding
    /// of `x`.
    #[inline]
    pub fn height_and_slope_ahead(&mut self, x: f64) -> (f64, f64) {
        let s = x * self.inv_dx;
        let (i0, lo, hi) = self.last;
        let probe = s + AHEAD_TOLERANCE;
        let found = if probe >= i0 && probe < i0 + 1.0 {
            Some((lo, hi, s - i0))
        } else if self.segment_slow(probe).is_some() {
            let (i0, lo, hi) = self.last;
            Some((lo, hi, s - i0))
        } else {
            None
        };
        match found {
            Some((lo, hi, t)) => (lo + t * (hi - lo), (hi - lo) * self.inv_dx),
            None => (f64::NAN, f64::NAN),
        }
    }

    /// Height m and slope dq/dx (dimensionless) at `x`, from one lookup; the slope is that of
    /// the linear segment containing `x` (NaN outside the road, like `height`).
    #[inline]
    pub fn height_and_slope(&mut self, x: f64) -> (f64, f64) {
        match self.segment(x) {
            Some((lo, hi, t)) => (lo + t * (hi - lo), (hi - lo) * self.inv_dx),
            None => (f64::NAN, f64::NAN),
        }
    }
}

impl Profile for Ar1Road {
    /// Linearly interpolated height at `x` m, m; `f64::NAN` for non-finite `x` or
    /// `|x| >= MAX_NODE*dx_road`.
    #[inline]
    fn height(&mut self, x: f64) -> f64 {
        match self.segment(x) {
            Some((lo, hi, t)) => lo + t * (hi - lo),
            None => f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{N00_DEFAULT, RoadClass, welch_psd};
    use super::*;

    fn spec(c: RoadClass) -> RoadSpectrum {
        RoadSpectrum::iso(c, N00_DEFAULT).expect("iso class")
    }

    /// The recurrence of MODEL.md written out naively, for comparison.
    fn reference(s: RoadSpectrum, dx: f64, seed: u64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let sigma = s.ou_sigma();
        let a = 2.0 * std::f64::consts::PI * s.n00 * dx;
        let phi = math::exp(-a);
        let innov = sigma * (-math::exp_m1(-2.0 * a)).sqrt();
        let q0 = sigma * gaussian(seed, STREAM_INIT, 0);
        let (mut f, mut b) = (vec![q0], vec![q0]);
        for i in 0..n {
            f.push(phi * f[i] + innov * gaussian(seed, STREAM_FWD, i as i64));
            b.push(phi * b[i] + innov * gaussian(seed, STREAM_BWD, i as i64));
        }
        (f, b)
    }

    #[test]
    fn matches_recurrence_both_sides() {
        let s = spec(RoadClass::E);
        let (f, b) = reference(s, 0.01, 3, 5000);
        let mut road = Ar1Road::new(s, 0.01, 3);
        for i in 0..5000 {
            assert_eq!(road.node(i as i64).to_bits(), f[i].to_bits(), "node {i}");
            assert_eq!(
                road.node(-(i as i64)).to_bits(),
                b[i].to_bits(),
                "node -{i}"
            );
        }
        // Interpolation between nodes, across block boundaries and across 0.
        for &i in &[0i64, 1, 1023, 1024, 2047, -1, -2, -1024, -1025, -3000] {
            let lo = road.node(i);
            let hi = road.node(i + 1);
            let h = road.height((i as f64 + 0.25) * 0.01);
            assert!(
                (h - (lo + 0.25 * (hi - lo))).abs() < 1e-12,
                "x between {i} and {}",
                i + 1
            );
        }
    }

    #[test]
    fn same_bits_whatever_access_order() {
        let s = spec(RoadClass::E);
        let dx = 0.01;
        let xs: Vec<f64> = (0..4000).map(|k| -3.0 + k as f64 * 0.0173).collect();
        // Forward with fine steps.
        let mut a = Ar1Road::new(s, dx, 11);
        let mut fine = Vec::new();
        let mut x = -3.0;
        while x < 80.0 {
            fine.push(a.height(x));
            x += 1e-4;
        }
        let ref_vals: Vec<u64> = xs.iter().map(|&x| a.height(x).to_bits()).collect();
        // Fresh road, coarse steps.
        let mut b = Ar1Road::new(s, dx, 11);
        let mut x = -3.0;
        while x < 80.0 {
            b.height(x);
            x += 7.3;
        }
        for (k, &x) in xs.iter().enumerate() {
            assert_eq!(b.height(x).to_bits(), ref_vals[k]);
        }
        // Fresh road, pseudo-random order with far jumps ahead and back.
        let mut c = Ar1Road::new(s, dx, 11);
        c.height(2000.0);
        c.height(-500.0);
        let n = xs.len();
        for k in 0..n {
            let j = (k * 2654435761usize) % n;
            assert_eq!(c.height(xs[j]).to_bits(), ref_vals[j], "x = {}", xs[j]);
            if k % 97 == 0 {
                c.height(3000.0 + k as f64);
            }
        }
        // Jump back on the first road.
        a.height(10_000.0);
        for (k, &x) in xs.iter().enumerate().rev() {
            assert_eq!(a.height(x).to_bits(), ref_vals[k]);
        }
        // The fine walk and a fresh road agree too.
        let mut d = Ar1Road::new(s, dx, 11);
        let mut x = -3.0;
        for &v in &fine {
            assert_eq!(d.height(x).to_bits(), v.to_bits());
            x += 1e-4;
        }
    }

    #[test]
    fn checkpoints_match_block_ends() {
        let mut r = Ar1Road::new(spec(RoadClass::C), 0.01, 5);
        for b in 1..20i64 {
            let end_of_prev = {
                let base = r.block(b - 1);
                r.cache.data[base + BLOCK]
            };
            assert_eq!(end_of_prev.to_bits(), r.node(b * BLOCK as i64).to_bits());
            let end_of_prev = {
                let base = r.block(-b);
                r.cache.data[base + BLOCK]
            };
            assert_eq!(end_of_prev.to_bits(), r.node(-b * BLOCK as i64).to_bits());
        }
    }

    #[test]
    fn block_fills_in_order_append_the_checkpoints() {
        let mut walked = Ar1Road::new(spec(RoadClass::E), 0.01, 9);
        for b in 0..6i64 {
            walked.node(b * BLOCK as i64 + 7);
            walked.node(-b * BLOCK as i64 - 7);
            // Filling block b appended checkpoint b + 1 (nothing left to extend).
            assert_eq!(walked.fwd.len(), b as usize + 2);
            assert_eq!(walked.bwd.len(), b as usize + 2);
        }
        // The same checkpoints, bit for bit, as those of a road that jumped there at once.
        let mut jumped = Ar1Road::new(spec(RoadClass::E), 0.01, 9);
        jumped.node(6 * BLOCK as i64 + 7);
        jumped.node(-6 * BLOCK as i64 - 7);
        for (a, b) in [(&walked.fwd, &jumped.fwd), (&walked.bwd, &jumped.bwd)] {
            for (x, y) in a.iter().zip(b.iter()) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
        }
    }

    #[test]
    fn last_segment_memory_is_transparent() {
        let s = spec(RoadClass::E);
        let mut a = Ar1Road::new(s, 0.01, 3);
        // Lookups that stay in one segment, step across nodes, jump far and come back, on both
        // sides of 0: every answer bit for bit that of a road that never saw another query.
        let xs = [
            0.0031,
            0.0032,
            0.0099,
            0.01,
            0.0100001,
            -0.0001,
            -0.01,
            -0.0099,
            123.456,
            0.0032,
            -77.7705,
            -77.77,
            5e-3,
            0.02,
            0.019_999_999_999,
        ];
        for &x in &xs {
            let mut fresh = Ar1Road::new(s, 0.01, 3);
            assert_eq!(a.height(x).to_bits(), fresh.height(x).to_bits(), "x = {x}");
            let (h, k) = a.height_and_slope(x);
            let (hf, kf) = Ar1Road::new(s, 0.01, 3).height_and_slope(x);
            assert_eq!(
                (h.to_bits(), k.to_bits()),
                (hf.to_bits(), kf.to_bits()),
                "x = {x}"
            );
        }
        assert!(a.height(f64::NAN).is_nan() && a.height(1e300).is_nan());
    }

    #[test]
    fn seeds_differ() {
        let s = spec(RoadClass::E);
        let mut a = Ar1Road::new(s, 0.01, 1);
        let mut b = Ar1Road::new(s, 0.01, 2);
        let mut diff = 0.0;
        for k in 0..1000 {
            let x = k as f64 * 0.37 - 50.0;
            diff += (a.height(x) - b.height(x)).abs();
        }
        assert!(diff / 1000.0 > 0.01, "mean |difference| {}", diff / 1000.0);
    }

    #[test]
    fn non_finite_and_invalid_inputs() {
        let s = spec(RoadClass::E);
        let mut r = Ar1Road::new(s, 0.01, 1);
        assert!(r.height(f64::NAN).is_nan());
        assert!(r.height(f64::INFINITY).is_nan());
        assert!(r.height(f64::NEG_INFINITY).is_nan());
        assert!(r.height(1e300).is_nan());
        assert!(r.node(i64::MIN).is_nan() && r.node(i64::MAX).is_nan());
        assert!(r.height(1.0).is_finite());
        let mut bad = Ar1Road::new(s, 0.0, 1);
        assert!(bad.height(1.0).is_nan() && bad.node(3).is_nan());
        let mut bad = Ar1Road::new(s, f64::NAN, 1);
        assert!(bad.height(1.0).is_nan());
    }

    /// Standard deviation of `n` nodes spaced `dx` m starting at node `start`.
    fn node_sigma(r: &mut Ar1Road, start: i64, n: i64) -> f64 {
        let (mut s1, mut s2) = (0.0, 0.0);
        for i in start..start + n {
            let q = r.node(i);
            s1 += q;
            s2 += q * q;
        }
        let nf = n as f64;
        (s2 / nf - (s1 / nf).powi(2)).sqrt()
    }

    #[test]
    fn sigma_of_classes() {
        // 240 km per class (the OU law is exact at any dx, so a 5 cm grid is used for speed);
        // sampling error of sigma ~0.6 %.
        for (c, target, seed) in [
            (RoadClass::A, 4.8e-3, 21),
            (RoadClass::C, 19.1e-3, 22),
            (RoadClass::E, 76.5e-3, 23),
        ] {
            let mut r = Ar1Road::new(spec(c), 0.05, seed);
            let sig = node_sigma(&mut r, -2_400_000, 4_800_000);
            assert!((sig / target - 1.0).abs() < 0.05, "{c:?}: sigma {sig}");
        }
        // The 1 cm grid of MODEL.md over 100 km, for class E.
        let mut r = Ar1Road::new(spec(RoadClass::E), 0.01, 24);
        let sig = node_sigma(&mut r, 0, 10_000_000);
        assert!((sig / 76.5e-3 - 1.0).abs() < 0.05, "E at 1 cm: sigma {sig}");
    }

    #[test]
    fn welch_spectrum_matches_iso() {
        let s = spec(RoadClass::E);
        // 6 km at 1 cm, 82 m segments.
        let mut r = Ar1Road::new(s, 0.01, 1);
        let q: Vec<f64> = (0..600_000).map(|i| r.node(i)).collect();
        let (n, g) = welch_psd(&q, 0.01, 8192);
        let (ratio, slope) = super::super::welch::ratio_and_slope(&n, &g, &s);
        assert!((ratio - 1.0).abs() < 0.1, "mean ratio {ratio}");
        assert!((slope + 2.0).abs() < 0.1, "slope {slope}");
        // Sampled through height() at off-grid points the spectrum is the same below 2 cycle/m.
        let q: Vec<f64> = (0..300_000)
            .map(|i| r.height(-1234.5 + i as f64 * 0.01 + 0.003))
            .collect();
        let (n, g) = welch_psd(&q, 0.01, 8192);
        let (ratio, slope) = super::super::welch::ratio_and_slope(&n, &g, &s);
        assert!((ratio - 1.0).abs() < 0.1, "mean ratio (interp.) {ratio}");
        assert!((slope + 2.0).abs() < 0.1, "slope (interp.) {slope}");
    }
}
