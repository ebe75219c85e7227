//! Welch estimate of a one-sided power spectral density (verification tool, not hot path).

use crate::math;
use std::f64::consts::TAU;

/// Welch PSD estimate (one-sided, Hann window, 50 % overlap, own radix-2 FFT): returns
/// (`n` cycle/m, `G` m^3) for samples of a profile spaced `dx` m (any unit `u` of the samples
/// gives `G` in `u^2*m`).
///
/// The segment length is `segment_len` rounded down to a power of two, at least 2 and at most
/// the number of samples (rounded down to a power of two). Each segment has its mean removed,
/// is multiplied by the periodic Hann window and transformed; the estimate is
/// `G_k = c_k*dx*mean(|X_k|^2)/sum(w^2)` with `c_k = 2` except at DC and Nyquist (`c_k = 1`),
/// so that `sum(G_k)*df` is the variance. Frequencies `n_k = k/(N*dx)`, `k = 0..=N/2`.
/// Fewer than 2 samples or a non-finite or non-positive `dx` give empty vectors.
pub fn welch_psd(samples: &[f64], dx: f64, segment_len: usize) -> (Vec<f64>, Vec<f64>) {
    if samples.len() < 2 || !(dx > 0.0 && dx.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let n = floor_pow2(segment_len.max(2).min(samples.len()));
    let hop = n / 2;
    let window: Vec<f64> = (0..n)
        .map(|k| 0.5 - 0.5 * math::cos(TAU * k as f64 / n as f64))
        .collect();
    let sum_w2: f64 = window.iter().map(|w| w * w).sum();
    let fft = Fft::new(n);
    let mut re = vec![0.0; n];
    let mut im = vec![0.0; n];
    let mut acc = vec![0.0; n / 2 + 1];
    let mut segments = 0usize;
    let mut start = 0;
    while start + n <= samples.len() {
        let seg = &samples[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for k in 0..n {
            re[k] = (seg[k] - mean) * window[k];
            im[k] = 0.0;
        }
        fft.transform(&mut re, &mut im);
        for (k, a) in acc.iter_mut().enumerate() {
            *a += re[k] * re[k] + im[k] * im[k];
        }
        segments += 1;
        start += hop;
    }
    let scale = dx / (sum_w2 * segments as f64);
    let freq = (0..=n / 2).map(|k| k as f64 / (n as f64 * dx)).collect();
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let c = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
            c * scale * a
        })
        .collect();
    (freq, psd)
}

/// Largest power of two `<= m` (`m >= 1`).
fn floor_pow2(m: usize) -> usize {
    1 << (usize::BITS - 1 - m.leading_zeros())
}

/// Iterative radix-2 decimation-in-time FFT of a fixed power-of-two size.
struct Fft {
    n: usize,
    /// `exp(-2*pi*i*k/n)`, `k < n/2`: real parts.
    cos: Vec<f64>,
    /// Imaginary parts.
    sin: Vec<f64>,
}

impl Fft {
    fn new(n: usize) -> Self {
        let (sin, cos) = (0..n / 2)
            .map(|k| math::sin_cos(-TAU * k as f64 / n as f64))
            .unzip();
        Fft { n, cos, sin }
    }

    /// In-place forward transform `X_k = sum_j x_j*exp(-2*pi*i*j*k/n)`.
    fn transform(&self, re: &mut [f64], im: &mut [f64]) {
        let n = self.n;
        let bits = n.trailing_zeros();
        if bits == 0 {
            return;
        }
        for i in 0..n {
            let j = i.reverse_bits() >> (usize::BITS - bits);
            if j > i {
                re.swap(i, j);
                im.swap(i, j);
            }
        }
        let mut len = 2;
        while len <= n {
            let half = len / 2;
            let stride = n / len;
            for start in (0..n).step_by(len) {
                for k in 0..half {
                    let (wr, wi) = (self.cos[k * stride], self.sin[k * stride]);
                    let (a, b) = (start + k, start + k + half);
                    let tr = re[b] * wr - im[b] * wi;
                    let ti = re[b] * wi + im[b] * wr;
                    re[b] = re[a] - tr;
                    im[b] = im[a] - ti;
                    re[a] += tr;
                    im[a] += ti;
                }
            }
            len *= 2;
        }
    }
}

/// Mean ratio to the target and least-squares log-log slope of a PSD estimate over the bins in
/// 0.05..2 cycle/m (the acceptance test of MODEL.md section 4).
#[cfg(test)]
pub(crate) fn ratio_and_slope(n: &[f64], g: &[f64], s: &super::RoadSpectrum) -> (f64, f64) {
    let (mut sr, mut cnt) = (0.0, 0.0);
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for (&f, &p) in n.iter().zip(g) {
        if (0.05..=2.0).contains(&f) {
            sr += p / s.psd(f);
            cnt += 1.0;
            let (lx, ly) = (math::ln(f), math::ln(p));
            sx += lx;
            sy += ly;
            sxx += lx * lx;
            sxy += lx * ly;
        }
    }
    let slope = (cnt * sxy - sx * sy) / (cnt * sxx - sx * sx);
    (sr / cnt, slope)
}

#[cfg(test)]
mod tests {
    use super::super::gaussian;
    use super::*;

    #[test]
    fn fft_matches_dft() {
        let n = 64;
        let x: Vec<f64> = (0..n).map(|i| gaussian(1, 1, i as i64)).collect();
        let (mut re, mut im) = (x.clone(), vec![0.0; n]);
        Fft::new(n).transform(&mut re, &mut im);
        for k in 0..n {
            let (mut sr, mut si) = (0.0, 0.0);
            for (j, &v) in x.iter().enumerate() {
                let (s, c) = math::sin_cos(-TAU * (j * k) as f64 / n as f64);
                sr += v * c;
                si += v * s;
            }
            assert!(
                (re[k] - sr).abs() < 1e-10 && (im[k] - si).abs() < 1e-10,
                "bin {k}"
            );
        }
    }

    #[test]
    fn sine_power_at_its_frequency() {
        let (dx, nseg, amp) = (0.01, 1024, 0.3);
        for bin in [50.0, 50.5, 200.25] {
            let f = bin / (nseg as f64 * dx);
            let x: Vec<f64> = (0..40_000)
                .map(|i| amp * math::sin(TAU * f * i as f64 * dx + 0.4) + 0.7)
                .collect();
            let (n, g) = welch_psd(&x, dx, nseg);
            assert_eq!(n.len(), nseg / 2 + 1);
            let df = n[1] - n[0];
            assert!((df - 1.0 / (nseg as f64 * dx)).abs() < 1e-12);
            let peak = (0..g.len()).fold(0, |b, k| if g[k] > g[b] { k } else { b });
            assert!(
                (n[peak] - f).abs() <= 0.5 * df + 1e-12,
                "peak at {} for {f}",
                n[peak]
            );
            // Power in the main lobe (+-3 bins) is the sine's variance amp^2/2.
            let lobe: f64 = g[peak - 3..=peak + 3].iter().sum::<f64>() * df;
            assert!(
                (lobe / (amp * amp / 2.0) - 1.0).abs() < 0.03,
                "lobe power {lobe}"
            );
            // Far from the peak there is (almost) nothing; the offset is removed.
            assert!(g[peak + 20] < 1e-6 * g[peak] && g[0] < 1e-2 * g[peak]);
        }
    }

    #[test]
    fn white_noise_level() {
        // White noise of variance s^2 sampled every dx has the one-sided PSD 2*s^2*dx.
        let (dx, s) = (0.02, 0.5);
        let x: Vec<f64> = (0..200_000).map(|i| s * gaussian(4, 2, i)).collect();
        let (_, g) = welch_psd(&x, dx, 512);
        let mean = g[1..g.len() - 1].iter().sum::<f64>() / (g.len() - 2) as f64;
        assert!(
            (mean / (2.0 * s * s * dx) - 1.0).abs() < 0.03,
            "level {mean}"
        );
    }

    #[test]
    fn degenerate_inputs() {
        assert_eq!(welch_psd(&[], 0.01, 64).0.len(), 0);
        assert_eq!(welch_psd(&[1.0], 0.01, 64).1.len(), 0);
        assert_eq!(welch_psd(&[1.0, 2.0, 3.0], 0.0, 64).0.len(), 0);
        assert_eq!(welch_psd(&[1.0, 2.0, 3.0], f64::NAN, 64).0.len(), 0);
        // Segment longer than the data, or not a power of two: rounded down.
        let x: Vec<f64> = (0..100).map(|i| gaussian(1, 9, i)).collect();
        let (n, g) = welch_psd(&x, 0.1, 1000);
        assert_eq!(n.len(), 64 / 2 + 1);
        assert!(g.iter().all(|v| v.is_finite() && *v >= 0.0));
        assert_eq!(welch_psd(&x, 0.1, 0).0.len(), 2);
        assert_eq!(welch_psd(&x, 0.1, 48).0.len(), 17);
    }
}
