//! A [`ChassisRun`] in a serialised FMU state: written field by field, and read back only if it
//! is a run these parameters can be in (every number finite, the time within the experiment,
//! the metric integrals non-negative, the peaks at least the angles they track, the start
//! state at the start time, and the running-RMS rings of this `rms_window` and `h_max` fed at
//! exactly the grid points passed, with a history consistent with the integrals).

use super::{ChassisRun, INT_AW2, INT_AW4, INT_PITCH2, INT_ROLL2, N, STATE_NAMES};
use crate::rover::body::{PITCH, ROLL};
use fmi2::export::Experiment;
use fmi2::export::codec::{ByteReader, ByteWriter};
use fmi2::export::instance::TIME_TOLERANCE;

impl ChassisRun {
    /// Writes the run's time, state, sampled grid points, peaks and running-RMS rings.
    pub fn save(&self, w: &mut ByteWriter) {
        w.f64(self.t);
        w.f64s(&self.x);
        w.i64(self.sampled);
        w.f64(self.peaks[0]);
        w.f64(self.peaks[1]);
        for ring in &self.running {
            w.f64s(&ring.to_vec());
        }
    }

    /// Reads a run written by [`ChassisRun::save`] into `self`, a run of the same parameters at
    /// its start (`ChassisRun::start` at the experiment's start time) in `experiment`; the error
    /// says which rule the saved run breaks, and leaves `self` as it was.
    pub fn restore(
        &mut self,
        r: &mut ByteReader<'_>,
        experiment: Experiment,
    ) -> Result<(), String> {
        let mut next = self.clone();
        next.t = r.f64()?;
        let x = r.f64s()?;
        if x.len() != N {
            return Err(format!("state of {} numbers, expected {N}", x.len()));
        }
        next.x.copy_from_slice(&x);
        next.sampled = r.i64()?;
        next.peaks = [r.f64()?, r.f64()?];
        for ring in &mut next.running {
            let (period, window) = (ring.period(), ring.window());
            if !ring.restore(&r.f64s()?) || ring.period() != period || ring.window() != window {
                return Err(format!(
                    "a running-RMS ring that is not one of rms_window/h_max = {window} s / {period} s"
                ));
            }
        }
        next.check(experiment)?;
        *self = next;
        Ok(())
    }

    /// The rules a restored run must keep (see the module documentation).
    fn check(&self, experiment: Experiment) -> Result<(), String> {
        let (t, start) = (self.t, self.grid.t0);
        if !(t.is_finite() && t >= start) {
            return Err(format!(
                "time {t} s (allowed: finite and at least the start time {start} s)"
            ));
        }
        if let Some(stop) = experiment.stop
            && t > stop + TIME_TOLERANCE * stop.abs().max(1.0)
        {
            return Err(format!("time {t} s is past the stop time {stop} s"));
        }
        if let Some(i) = self.x.iter().position(|v| !v.is_finite()) {
            return Err(format!("{} = {} is not finite", STATE_NAMES[i], self.x[i]));
        }
        // Finite (checked above), so a comparison decides.
        let integrals = [
            INT_AW2[0], INT_AW2[1], INT_AW4[0], INT_AW4[1], INT_PITCH2, INT_ROLL2,
        ];
        if let Some(&i) = integrals.iter().find(|&&i| self.x[i] < 0.0) {
            return Err(format!(
                "{} = {} (allowed: >= 0, the integral of a square)",
                STATE_NAMES[i], self.x[i]
            ));
        }
        for (name, peak, angle) in [
            ("pitch_peak", self.peaks[0], self.x[PITCH]),
            ("roll_peak", self.peaks[1], self.x[ROLL]),
        ] {
            if !(peak.is_finite() && peak >= angle.abs()) {
                return Err(format!(
                    "{name} = {peak} rad (allowed: finite and at least the angle it tracks, |{angle}|)"
                ));
            }
        }
        if t == start && (self.x != [0.0; N] || self.peaks != [0.0; 2]) {
            return Err(format!(
                "a state away from rest at the start time {start} s (the run starts at rest)"
            ));
        }
        let passed = self.grid.interval_of(t).max(0);
        if self.sampled != passed {
            return Err(format!(
                "{} running-RMS samples at t = {t} s (allowed: {passed}, one per h_max grid point passed)",
                self.sampled
            ));
        }
        for (j, ring) in self.running.iter().enumerate() {
            ring.check_history(passed as u64, self.x[INT_AW2[j]], 0.0)
                .map_err(|e| format!("{} seat: {e}", ["left", "right"][j]))?;
        }
        Ok(())
    }
}
