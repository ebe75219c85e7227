//! ISO 2631-1 running RMS (integration time tau, 1 s for MTVV) computed from the cumulative
//! integral `I(t) = int_0^t a_w^2 dt` sampled at a fixed period:
//! `a_w(t) = sqrt((I(t) - I(t - tau)) / tau)`, with `I = 0` before the first sample.

/// Largest ring buffer accepted by [`RunningRms::new`], samples (window / period).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Number of header values before the ring buffer in [`RunningRms::to_vec`].
const HEADER: usize = 6;

/// Running RMS over a sliding window with its maximum (MTVV). Ring buffer of the last
/// `window / period` cumulative integrals (and a shadow of it for rollbacks); no allocation
/// after construction.
#[derive(Clone, Debug)]
pub struct RunningRms {
    /// Sample period, s
    period: f64,
    /// Effective window `len * period`, s
    tau: f64,
    /// Last `len` cumulative integrals, m^2/s^3; `buf[head]` is the oldest once full
    buf: Vec<f64>,
    /// Index of the slot written by the next push
    head: usize,
    /// Number of samples pushed, saturating at `buf.len()`
    count: usize,
    /// Largest running RMS so far (MTVV), m/s^2
    max: f64,
    /// What [`RunningRms::rollback`] returns to.
    mark: Mark,
}

/// The ring at the last [`RunningRms::checkpoint`]: its indices and maximum then, and in
/// `shadow`, slot by slot, the values the pushes since have overwritten. Only the first `len`
/// pushes overwrite values of the checkpoint; later ones overwrite values pushed since, which a
/// rollback drops.
#[derive(Clone, Debug, Default)]
struct Mark {
    head: usize,
    count: usize,
    max: f64,
    /// Pushes since the checkpoint, saturating at the buffer's length.
    pushes: usize,
    /// Checkpoint values of the slots overwritten since (same length as the buffer).
    shadow: Vec<f64>,
}

impl Mark {
    /// The mark of a new ring of `len` slots.
    fn new(len: usize) -> Mark {
        Mark {
            shadow: vec![0.0; len],
            ..Mark::default()
        }
    }
}

/// Two rings are equal when their samples, indices and maximum are (the undo record is not
/// part of the value).
impl PartialEq for RunningRms {
    fn eq(&self, other: &Self) -> bool {
        self.period == other.period
            && self.tau == other.tau
            && self.buf == other.buf
            && self.head == other.head
            && self.count == other.count
            && self.max == other.max
    }
}

impl RunningRms {
    /// Running RMS with window `window` (s) fed at sample period `period` (s). The buffer holds
    /// `round(window / period)` samples (at least 1) and the effective window is that count times
    /// `period`. Errors if either is non-finite or not positive, or the buffer would exceed
    /// [`MAX_SAMPLES`].
    pub fn new(window: f64, period: f64) -> Result<Self, String> {
        if !(window.is_finite() && window > 0.0) {
            return Err(format!(
                "running RMS window = {window} s is invalid: must be finite and > 0"
            ));
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(format!(
                "running RMS sample period = {period} s is invalid: must be finite and > 0"
            ));
        }
        let ratio = (window / period).round().max(1.0);
        if ratio > MAX_SAMPLES as f64 {
            return Err(format!(
                "running RMS window / period = {window} s / {period} s = {ratio} samples is \
                 invalid: must be at most {MAX_SAMPLES}"
            ));
        }
        let len = ratio as usize;
        Ok(Self {
            period,
            tau: len as f64 * period,
            buf: vec![0.0; len],
            head: 0,
            count: 0,
            max: 0.0,
            mark: Mark::new(len),
        })
    }

    /// Marks the current ring as the one [`RunningRms::rollback`] returns to.
    pub fn checkpoint(&mut self) {
        self.mark.head = self.head;
        self.mark.count = self.count;
        self.mark.max = self.max;
        self.mark.pushes = 0;
    }

    /// Returns to the ring of the last [`RunningRms::checkpoint`] (the new ring before any),
    /// bit for bit: the pushes since are undone.
    pub fn rollback(&mut self) {
        let len = self.buf.len();
        let mut slot = self.mark.head;
        for _ in 0..self.mark.pushes {
            self.buf[slot] = self.mark.shadow[slot];
            slot = if slot + 1 == len { 0 } else { slot + 1 };
        }
        self.head = self.mark.head;
        self.count = self.mark.count;
        self.max = self.mark.max;
        self.mark.pushes = 0;
    }

    /// Push the cumulative integral `I(t) = int_0^t a_w^2 dt` (m^2/s^3) at the next sample time
    /// and return the running RMS `sqrt((I(t) - I(t - tau)) / tau)`, m/s^2 (negative differences
    /// from round-off give 0). Before a full window has been pushed `I(t - tau)` is 0.
    pub fn push(&mut self, cumulative: f64) -> f64 {
        let len = self.buf.len();
        let slot = self.buf[self.head];
        if self.mark.pushes < len {
            self.mark.shadow[self.head] = slot;
            self.mark.pushes += 1;
        }
        let old = if self.count == len { slot } else { 0.0 };
        self.buf[self.head] = cumulative;
        self.head = if self.head + 1 == len {
            0
        } else {
            self.head + 1
        };
        self.count = (self.count + 1).min(len);
        let rms = ((cumulative - old) / self.tau).max(0.0).sqrt();
        if rms > self.max {
            self.max = rms;
        }
        rms
    }

    /// Maximum running RMS so far (MTVV), m/s^2.
    pub fn max(&self) -> f64 {
        self.max
    }

    /// Effective window `round(window / period) * period`, s.
    pub fn window(&self) -> f64 {
        self.tau
    }

    /// Sample period, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Forget all samples and the maximum (same window and period).
    pub fn reset(&mut self) {
        self.buf.fill(0.0);
        self.head = 0;
        self.count = 0;
        self.max = 0.0;
        self.mark = Mark::new(self.buf.len());
    }

    /// Plain-data snapshot for FMU state saving:
    /// `[period, tau, len, head, count, max, buf[0], .., buf[len-1]]`.
    pub fn to_vec(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(HEADER + self.buf.len());
        v.extend_from_slice(&[
            self.period,
            self.tau,
            self.buf.len() as f64,
            self.head as f64,
            self.count as f64,
            self.max,
        ]);
        v.extend_from_slice(&self.buf);
        v
    }

    /// Rebuild from a [`RunningRms::to_vec`] snapshot; `None` if it is malformed (wrong length,
    /// non-finite values, indices out of range).
    pub fn from_slice(data: &[f64]) -> Option<Self> {
        let h = Header::parse(data)?;
        Some(Self {
            period: h.period,
            tau: h.tau,
            buf: data[HEADER..].to_vec(),
            head: h.head,
            count: h.count,
            max: h.max,
            mark: Mark::new(data.len() - HEADER),
        })
    }

    /// Restore from a snapshot into `self` without allocating; the snapshot must have the same
    /// buffer length. Returns false (and leaves `self` unchanged) if it is malformed or of
    /// another size.
    pub fn restore(&mut self, data: &[f64]) -> bool {
        match Header::parse(data) {
            Some(h) if data.len() == HEADER + self.buf.len() => {
                self.period = h.period;
                self.tau = h.tau;
                self.buf.copy_from_slice(&data[HEADER..]);
                self.head = h.head;
                self.count = h.count;
                self.max = h.max;
                self.checkpoint();
                true
            }
            _ => false,
        }
    }
    /// Checks that this ring (restored from a snapshot) can belong to a run that has pushed
    /// `pushed` samples, whose cumulative integral is now `integral` m^2/s^3 and whose last
    /// running RMS was `last` m/s^2: as many samples as pushed (up to the buffer's length), all
    /// non-negative, non-decreasing in push order and at most `integral` (a cumulative
    /// integral of a square only grows), and a maximum at least `last`, itself >= 0. The error
    /// says which rule fails.
    pub fn check_history(&self, pushed: u64, integral: f64, last: f64) -> Result<(), String> {
        let len = self.buf.len();
        let expected = pushed.min(len as u64) as usize;
        if self.count != expected {
            return Err(format!(
                "running RMS: {} samples, but {pushed} grid steps were taken (allowed: {expected})",
                self.count
            ));
        }
        if !(last >= 0.0 && last <= self.max) {
            return Err(format!(
                "running RMS {last} m/s^2 (allowed: 0 <= it <= its maximum, the MTVV {})",
                self.max
            ));
        }
        // The samples in push order: the oldest is at `head` once the ring is full.
        let start = if self.count == len { self.head } else { 0 };
        let mut previous = 0.0;
        for i in 0..self.count {
            let v = self.buf[(start + i) % len];
            if !(v >= previous && v <= integral) {
                return Err(format!(
                    "running RMS sample {i} = {v} m^2/s^3 (allowed: between the previous sample {previous} and the integral {integral})"
                ));
            }
            previous = v;
        }
        Ok(())
    }
}

/// Validated scalar part of a snapshot.
struct Header {
    /// Sample period, s
    period: f64,
    /// Effective window, s
    tau: f64,
    /// Next write index
    head: usize,
    /// Samples pushed (saturated)
    count: usize,
    /// Maximum running RMS, m/s^2
    max: f64,
}

impl Header {
    /// Check a whole snapshot (header and buffer) and return its header.
    fn parse(data: &[f64]) -> Option<Self> {
        let header = data.get(..HEADER)?;
        let buf = &data[HEADER..];
        let [period, tau, len, head, count, max] = [
            header[0], header[1], header[2], header[3], header[4], header[5],
        ];
        let as_index = |v: f64| {
            (v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= MAX_SAMPLES as f64)
                .then_some(v as usize)
        };
        let (len, head, count) = (as_index(len)?, as_index(head)?, as_index(count)?);
        let ok = period.is_finite()
            && period > 0.0
            && tau.is_finite()
            && tau > 0.0
            && max.is_finite()
            && max >= 0.0
            && len >= 1
            && buf.len() == len
            && head < len
            && count <= len
            && buf.iter().all(|v| v.is_finite());
        ok.then_some(Self {
            period,
            tau,
            head,
            count,
            max,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Feed a signal a_w(t) sampled at `period`, integrating a_w^2 exactly for a piecewise
    /// constant signal; returns the running RMS after each push.
    fn feed(r: &mut RunningRms, aw: impl Fn(usize) -> f64, n: usize, period: f64) -> Vec<f64> {
        let mut cumulative = 0.0;
        (0..n)
            .map(|i| {
                let a = aw(i);
                cumulative += a * a * period;
                r.push(cumulative)
            })
            .collect()
    }

    #[test]
    fn constant_signal_ramps_then_settles() {
        let period = 0.01;
        let mut r = RunningRms::new(1.0, period).unwrap();
        assert_eq!(r.window(), 1.0);
        let a = 0.7;
        let out = feed(&mut r, |_| a, 250, period);
        for (i, rms) in out.iter().enumerate() {
            let t = (i + 1) as f64 * period;
            let expected = if t <= 1.0 + 1e-12 { a * t.sqrt() } else { a };
            assert!(
                (rms - expected).abs() < 1e-9,
                "sample {i}: rms {rms}, expected {expected}"
            );
        }
        assert!((r.max() - a).abs() < 1e-9);
    }

    #[test]
    fn max_tracks_burst_peak() {
        let period = 0.01;
        let mut r = RunningRms::new(1.0, period).unwrap();
        // 0.5 s burst of amplitude 2 between t = 2 s and 2.5 s, zero elsewhere.
        let out = feed(
            &mut r,
            |i| if (200..250).contains(&i) { 2.0 } else { 0.0 },
            600,
            period,
        );
        // The 1 s window containing the whole burst: sqrt(4 * 0.5 / 1) = sqrt(2).
        let peak = 2.0f64.sqrt();
        assert!((r.max() - peak).abs() < 1e-9, "max {}", r.max());
        let observed = out.iter().cloned().fold(0.0, f64::max);
        assert_eq!(observed, r.max());
        // Long after the burst the running RMS is back to zero but the max stays.
        assert!(out[599].abs() < 1e-6);
        assert!((r.max() - peak).abs() < 1e-9);
    }

    #[test]
    fn snapshot_round_trip_continues_identically() {
        let period = 0.02;
        let mut a = RunningRms::new(1.0, period).unwrap();
        let sig = |i: usize| crate::math::sin(i as f64 * 0.3) + 0.2;
        feed(&mut a, sig, 73, period);
        let snap = a.to_vec();
        let mut b = RunningRms::from_slice(&snap).unwrap();
        assert_eq!(a, b);
        let mut c = RunningRms::new(1.0, period).unwrap();
        assert!(c.restore(&snap));
        assert_eq!(a, c);
        let mut cumulative = snap[HEADER + (a.head + a.buf.len() - 1) % a.buf.len()];
        for i in 73..200 {
            let s = sig(i);
            cumulative += s * s * period;
            let (x, y) = (a.push(cumulative), b.push(cumulative));
            assert_eq!(x, y);
        }
        assert_eq!(a.max(), b.max());
    }

    #[test]
    fn malformed_snapshots_and_parameters_are_rejected() {
        let r = RunningRms::new(1.0, 0.1).unwrap();
        let snap = r.to_vec();
        assert!(RunningRms::from_slice(&snap[..snap.len() - 1]).is_none());
        let mut bad = snap.clone();
        bad[3] = 10.0; // head == len
        assert!(RunningRms::from_slice(&bad).is_none());
        let mut bad = snap.clone();
        bad[6] = f64::NAN;
        assert!(RunningRms::from_slice(&bad).is_none());
        let mut other = RunningRms::new(2.0, 0.1).unwrap();
        let before = other.clone();
        assert!(!other.restore(&snap));
        assert_eq!(other, before);

        for (w, p) in [
            (0.0, 0.1),
            (1.0, -0.1),
            (f64::NAN, 0.1),
            (1.0, f64::INFINITY),
        ] {
            assert!(RunningRms::new(w, p).is_err(), "window {w}, period {p}");
        }
        let e = RunningRms::new(1e3, 1e-6).unwrap_err();
        assert!(e.contains("at most"), "{e}");
    }

    #[test]
    fn rollback_undoes_the_pushes_since_the_checkpoint_bit_for_bit() {
        // Short (within the buffer) and long (several times around it) runs of pushes, from
        // an empty, a partly filled and a full ring.
        for (before, during) in [(0, 3), (3, 2), (7, 4), (12, 5), (12, 23), (4, 40)] {
            let mut r = RunningRms::new(1.0, 0.1).unwrap();
            let mut i = 0.0;
            for _ in 0..before {
                i += 0.37;
                r.push(i);
            }
            let saved = r.clone();
            r.checkpoint();
            for _ in 0..during {
                i += 5.0;
                r.push(i);
            }
            assert_ne!(r, saved);
            r.rollback();
            assert_eq!(r, saved, "{before} then {during} pushes");
            assert_eq!(r.to_vec(), saved.to_vec());
        }
    }

    #[test]
    fn reset_forgets_history() {
        let mut r = RunningRms::new(0.5, 0.1).unwrap();
        feed(&mut r, |_| 1.0, 10, 0.1);
        assert!(r.max() > 0.9);
        r.reset();
        assert_eq!(r.max(), 0.0);
        // After reset, a first push of I = 0.01 sees zero history: sqrt(0.01 / 0.5).
        assert!((r.push(0.01) - (0.02f64).sqrt()).abs() < 1e-12);
    }
}
