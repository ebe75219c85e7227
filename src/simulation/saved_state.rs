//! The dynamic state of a run apart from its derived caches: what [`QuarterCarRun::save`]
//! writes, what [`QuarterCarRun::restore`] reads back and checks, and the restart point that an
//! `advance` which fails returns to.
//!
//! Saved: the grid's start time, the time, the state vector, the inputs, the tunable
//! suspension `k` and `c`, the running-RMS output and ring, the peaks, the time-filter road's
//! generator (draws and height), interval and interval end heights (or the external road
//! height) and the hysteretic soil's nodes (first index, surfaces, deepest sinkages). Not saved, derived again on restore: the
//! schemes' coefficients and the flight propagators (from the suspension), the soil's cached
//! pressures and block bounds, the grid position and the current instant.

use super::{ContinuousTime, Peaks, QuarterCarRun};
use crate::codec::{ByteReader, ByteWriter};
use crate::contact::Contact;
use crate::dynamics::{self, NS};
use crate::error::Number;
use crate::params::Inputs;
use crate::terrain::{Terrain, TimeFilterMark};

/// The fixed-size part of the dynamic state at the start of an `advance`, what it returns to if
/// it fails (the state vector is kept in its own buffer, the running RMS ring and the soil
/// memory keep undo records of their own; `anchor` is set again by every advance and
/// `grid_position` is a cache keyed by the time).
#[derive(Clone, Copy, Debug)]
pub(super) struct Restart {
    /// Index in `xs` of the state at the start.
    pub(super) base: usize,
    /// Time at the start, s.
    t: f64,
    /// Running-RMS output at the start, m/s^2.
    running_now: f64,
    /// Peaks at the start.
    peaks: Peaks,
    /// Position of the time-filter road at the start (None for the other roads).
    terrain: Option<TimeFilterMark>,
}

impl Restart {
    /// The restart point of a run that starts at `t0` s (state buffer 0, no peaks yet).
    pub(super) fn start(t0: f64) -> Restart {
        Restart {
            base: 0,
            t: t0,
            running_now: 0.0,
            peaks: Peaks::default(),
            terrain: None,
        }
    }
}

impl QuarterCarRun {
    /// Marks the current dynamic state as the one [`QuarterCarRun::return_to_restart`] comes back
    /// to (written in place: this runs at every advance).
    #[inline(always)]
    pub(super) fn restart_point(&mut self) {
        self.running.checkpoint();
        self.contact.checkpoint();
        let r = &mut self.restart;
        r.base = self.cur;
        r.t = self.t;
        r.running_now = self.running_now;
        r.peaks = self.peaks;
        r.terrain = self.terrain.mark();
    }

    /// Returns to the state of the last [`QuarterCarRun::restart_point`], bit for bit (the
    /// instant is evaluated again from it: a pure function of the state, time, inputs and soil
    /// memory).
    pub(super) fn return_to_restart(&mut self) {
        self.running.rollback();
        self.contact.rollback();
        let r = self.restart;
        self.terrain.rollback(r.terrain);
        self.cur = r.base;
        self.t = r.t;
        self.running_now = r.running_now;
        self.peaks = r.peaks;
        self.refresh_now();
    }

    /// Writes the dynamic state (everything not derived from the parameters) to `w`.
    pub fn save(&self, w: &mut ByteWriter) {
        w.f64(self.grid.t0);
        w.f64(self.t);
        w.f64s(self.state());
        self.inputs.save(w);
        w.f64(self.coef.k);
        w.f64(self.coef.c);
        w.f64(self.running_now);
        w.f64s(&self.running.to_vec());
        for v in [self.peaks.a_w, self.peaks.d, self.peaks.z] {
            w.f64(v);
        }
        match &self.terrain {
            Terrain::TimeFilter(tf) => {
                w.u64(tf.road.counter());
                w.f64(tf.road.height());
                w.i64(tf.interval);
                w.f64(tf.q_start);
                w.f64(tf.q_end);
            }
            Terrain::External(e) => w.f64(e.q),
            Terrain::Profile { .. } => {}
        }
        if let Contact::Hysteretic { soil, .. } = &self.contact {
            let (first, surfaces, memory) = soil.snapshot();
            w.i64(first);
            w.f64s(&surfaces);
            w.f64s(&memory);
        }
        match &self.continuous {
            None => w.u32(0),
            Some(ct) => {
                w.u32(1);
                w.f64(ct.next_breakpoint);
                w.i64(ct.sampled);
                w.f64(ct.last_t);
                w.f64(ct.last_aw2);
            }
        }
    }

    /// Restores the dynamic state written by `save` into a simulation built from the same
    /// parameters. On error `self` is unchanged.
    pub fn restore(&mut self, r: &mut ByteReader<'_>) -> Result<(), String> {
        let mut next = self.clone();
        next.grid.t0 = r.f64()?;
        next.t = r.f64()?;
        let x = r.f64s()?;
        if x.len() != NS {
            return Err(format!(
                "state vector of {} numbers, expected {NS}",
                x.len()
            ));
        }
        next.xs[next.cur & 1].copy_from_slice(&x);
        let inputs = Inputs::load(r)?;
        next.inputs = inputs;
        let (k, c) = (r.f64()?, r.f64()?);
        next.set_suspension(k, c).map_err(|e| e.to_string())?;
        next.running_now = r.f64()?;
        if !next.running.restore(&r.f64s()?) {
            return Err("running-RMS buffer does not fit this model's rms_window/h_max".into());
        }
        next.peaks = Peaks {
            a_w: r.f64()?,
            d: r.f64()?,
            z: r.f64()?,
        };
        match &mut next.terrain {
            Terrain::TimeFilter(tf) => {
                let counter = r.u64()?;
                let q = r.f64()?;
                tf.road.restore(q, counter);
                tf.interval = r.i64()?;
                tf.q_start = r.f64()?;
                tf.q_end = r.f64()?;
            }
            Terrain::External(e) => *e = crate::terrain::ExternalRoad::held(r.f64()?),
            Terrain::Profile { .. } => {}
        }
        if let Contact::Hysteretic { soil, .. } = &mut next.contact {
            let first = r.i64()?;
            let surfaces = r.f64s()?;
            let memory = r.f64s()?;
            soil.restore(first, surfaces, memory)?;
        }
        next.continuous = match r.u32()? {
            0 => None,
            1 => Some(ContinuousTime {
                next_breakpoint: r.f64()?,
                sampled: r.i64()?,
                last_t: r.f64()?,
                last_aw2: r.f64()?,
            }),
            f => return Err(format!("bad continuous-time flag {f}")),
        };
        let mut numbers: Vec<f64> = vec![
            next.t,
            next.grid.t0,
            next.running_now,
            next.peaks.a_w,
            next.peaks.d,
            next.peaks.z,
        ];
        numbers.extend_from_slice(next.state());
        numbers.extend(next.running.to_vec());
        match &next.terrain {
            Terrain::TimeFilter(tf) => {
                numbers.extend([tf.road.height(), tf.q_start, tf.q_end]);
            }
            Terrain::External(e) => numbers.push(e.q),
            Terrain::Profile { .. } => {}
        }
        if let Contact::Hysteretic { soil, .. } = &next.contact {
            let (_, surfaces, memory) = soil.snapshot();
            numbers.extend(surfaces);
            numbers.extend(memory);
        }
        if let Some(ct) = &next.continuous {
            numbers.extend([ct.last_t, ct.last_aw2]);
        }
        if let Some(i) = numbers.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "non-finite number (item {i} of the restored state)"
            ));
        }
        next.check_restored(self.grid.t0)?;
        *self = next;
        Ok(())
    }

    /// The checks of a restored dynamic state beyond finiteness: that it is a state this run
    /// (started at `t0` s) can be in. The rules hold on every trajectory by construction, so
    /// a state that breaks one was edited, fabricated or corrupted: times on this run's grid,
    /// the distance within what the speed limit allows, the metric integrals of squares and of
    /// the force non-negative and the airborne time within the elapsed time, the peaks at
    /// least the current values they track, the running-RMS history consistent with the grid
    /// steps taken, and the terrain's derived values (the time-filter road's interval, the
    /// external height, the hysteretic soil's surfaces) equal to what they derive from.
    /// Evaluates the current instant from the state (nothing of it is read from the buffer).
    fn check_restored(&mut self, t0: f64) -> Result<(), String> {
        if self.grid.t0.to_bits() != t0.to_bits() {
            return Err(format!(
                "its time grid starts at {} s, its experiment at {t0} s",
                self.grid.t0
            ));
        }
        let elapsed = self.t - t0;
        // (Every number is finite here: checked before.)
        if elapsed < 0.0 {
            return Err(format!("time {} is before the start time {t0}", self.t));
        }
        if self.continuous.is_some() {
            return self.check_restored_continuous();
        }
        let x = &self.xs[self.cur & 1];
        let distance = x[dynamics::X];
        let x0 = self.spec.corner.x0;
        crate::reach::check_travelled("X - X0", distance - x0, elapsed)
            .map_err(|e| format!("{e}, with X = {distance} m and X0 = {x0} m"))?;
        for (i, v) in x.iter().enumerate().skip(dynamics::I_AW2) {
            if *v < 0.0 {
                return Err(format!(
                    "{} = {v} (allowed: >= 0)",
                    dynamics::STATE_NAMES[i]
                ));
            }
        }
        if x[dynamics::I_AIR] > crate::reach::with_slack(elapsed) {
            return Err(format!(
                "time airborne {} s after {elapsed} s (allowed: at most the elapsed time)",
                x[dynamics::I_AIR]
            ));
        }
        let pushed = (self.grid.interval_of(self.t)).max(0) as u64;
        self.running
            .check_history(pushed, x[dynamics::I_AW2], self.running_now)?;
        self.check_restored_terrain()?;
        if let Contact::Hysteretic { soil, .. } = &self.contact {
            let terrain = &mut self.terrain;
            soil.check_window(
                distance,
                crate::contact::RUT_MEMORY_BEHIND,
                crate::contact::RUT_MEMORY_AHEAD,
                &mut |xi| terrain.surface(xi),
            )?;
        }
        self.refresh_now();
        let now = self.now.instant;
        let peaks = self.peaks;
        let tracked = [
            ("peak |a_w|", peaks.a_w, now.a_w.abs()),
            ("peak |d|", peaks.d, now.d.abs()),
            ("peak sinkage", peaks.z, 0.0),
        ];
        for (name, peak, value) in tracked {
            if peak < value {
                return Err(format!(
                    "{name} {} (allowed: >= {}, its current value)",
                    Number(peak),
                    Number(value)
                ));
            }
        }
        Ok(())
    }
    /// The terrain's derived values of a restored state: the time-filter road's interval and
    /// draws, the external height.
    fn check_restored_terrain(&mut self) -> Result<(), String> {
        let k = self.grid.interval_of(self.t);
        let inputs = self.inputs;
        match &mut self.terrain {
            Terrain::TimeFilter(tf) => {
                if !(tf.interval == k || tf.interval == k - 1) {
                    return Err(format!(
                        "time-filter road prepared for grid interval {} at t = {} s (allowed: {} or {k})",
                        tf.interval,
                        self.t,
                        k - 1
                    ));
                }
                if tf.road.counter() != (tf.interval + 1) as u64 {
                    return Err(format!(
                        "time-filter road drew {} numbers for grid interval {} (allowed: {})",
                        tf.road.counter(),
                        tf.interval,
                        tf.interval + 1
                    ));
                }
                if tf.q_end.to_bits() != tf.road.height().to_bits() {
                    return Err(format!(
                        "time-filter road height {} m at the end of its interval differs from its state {} m",
                        tf.q_end,
                        tf.road.height()
                    ));
                }
            }
            Terrain::External(e) => {
                let q = e.q;
                if q.to_bits() != inputs.q_ext.to_bits() {
                    return Err(format!(
                        "external road height {q} m differs from the input q_ext = {} m",
                        inputs.q_ext
                    ));
                }
            }
            Terrain::Profile { .. } => {}
        }
        Ok(())
    }

    /// [`QuarterCarRun::check_restored`] of a run under an external solver, whose state vector
    /// the solver sets (any finite one is valid, trial states included): its time not before
    /// the start, the running-RMS samples taken at the grid points up to its last accepted
    /// point, the road node ahead one of the road's nodes next to X, the terrain's derived
    /// values; the peaks only non-negative (they are sampled at accepted points, not at the
    /// trial state).
    fn check_restored_continuous(&mut self) -> Result<(), String> {
        let Some(ct) = self.continuous else {
            return Ok(());
        };
        let t0 = self.grid.t0;
        if !(ct.last_t >= t0 && ct.last_aw2 >= 0.0) {
            return Err(format!(
                "last accepted point at t = {} s with integral of a_w^2 {} (allowed: t >= {t0} s, integral >= 0)",
                ct.last_t, ct.last_aw2
            ));
        }
        let reached = self.grid.interval_of(ct.last_t).max(0);
        if ct.sampled != reached {
            return Err(format!(
                "{} running-RMS samples after the last accepted point at t = {} s (allowed: {reached})",
                ct.sampled, ct.last_t
            ));
        }
        // The node the run waits on is one of the road's nodes within the distances the run
        // can reach. It is not tied to X: a solver's trial state, or a master that handles no
        // state event, may hold X anywhere relative to it.
        let x = self.xs[self.cur & 1][dynamics::X];
        let (low, high) = self.reachable_distance();
        let dx = self.spec.corner.road.dx_road;
        let on_grid = match self.terrain.next_breakpoint(x) {
            None => ct.next_breakpoint == f64::INFINITY,
            Some(_) => {
                let k = ct.next_breakpoint / dx;
                ct.next_breakpoint.is_finite()
                    && (k - k.round()).abs() < 1e-6
                    && (low - dx..=high + dx).contains(&ct.next_breakpoint)
            }
        };
        if !on_grid {
            return Err(format!(
                "next road node {} m at X = {x} m (allowed: a node of the road between {} m and {} m)",
                ct.next_breakpoint,
                low - dx,
                high + dx
            ));
        }
        let aw2 = self.xs[self.cur & 1][dynamics::I_AW2].max(ct.last_aw2);
        self.running
            .check_history(ct.sampled as u64, aw2, self.running_now)?;
        self.check_restored_terrain()?;
        self.refresh_now();
        let peaks = self.peaks;
        for (name, peak) in [
            ("peak |a_w|", peaks.a_w),
            ("peak |d|", peaks.d),
            ("peak sinkage", peaks.z),
        ] {
            if peak < 0.0 {
                return Err(format!("{name} {} (allowed: >= 0)", Number(peak)));
            }
        }
        Ok(())
    }
}
