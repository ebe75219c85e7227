//! A run of one corner on its own (the physics of the corner FMU, free of FMI): the wheel of
//! a [`Corner`] under an attachment point whose height and velocity are given and held over
//! each step (zero-order hold, the FMI 2.0 semantics of an input without derivatives),
//! integrated by the classical RK4 at sub-steps of at most `h_max`, with the wheel's ride
//! metrics integrated along.

use super::corner::{Corner, WheelEvaluation};
use crate::error::SimError;
use crate::suspension::Suspension;
use crate::terrain::TerrainUndo;

/// Wheel-centre height, m.
const Y2: usize = 0;
/// Wheel vertical velocity, m/s.
const V2: usize = 1;
/// Distance of the vehicle's reference point along the road, m.
const X: usize = 2;
/// Integral of Fz, N*s.
const I_FZ: usize = 3;
/// Integral of Fz^2, N^2*s.
const I_FZ2: usize = 4;
/// Integral of the deflection squared, m^2*s.
const I_D2: usize = 5;
/// Integral of the positive sinkage squared, m^2*s.
const I_Z2: usize = 6;
/// Time airborne, s.
const I_AIR: usize = 7;
/// Length of the state.
pub const STATES: usize = 8;
/// Most RK4 sub-steps one communication step may take (a step of minutes at `h_max` = 1 us
/// would otherwise hold the master for hours).
pub const MAX_SUBSTEPS: f64 = 1e7;

/// The run's state: `[y2, v2, X, int Fz, int Fz^2, int d^2, int max(z,0)^2, t_air]`.
pub type CornerState = [f64; STATES];

/// What the chassis and the driver give the corner, held over a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerInputs {
    /// Attachment point height, deviation from static, m.
    pub z_a: f64,
    /// Attachment point vertical velocity, m/s.
    pub v_a: f64,
    /// Forward speed, m/s.
    pub v: f64,
    /// External road height (road method external), m.
    pub q_ext: f64,
    /// Wheel slip.
    pub s: f64,
}

/// The corner's quantities at an instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CornerInstant {
    /// Force of the suspension on the chassis, up, deviation from static, N.
    pub force: f64,
    /// The wheel's evaluation.
    pub wheel: WheelEvaluation,
    /// Suspension deflection from static, m.
    pub deflection: f64,
}

/// The ride metrics of the wheel since the start.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CornerMetrics {
    /// Dynamic load coefficient std(Fz) / ((m1 + m2)*g).
    pub dlc: f64,
    /// RMS suspension deflection, m.
    pub d_rms: f64,
    /// Peak |deflection|, m.
    pub d_peak: f64,
    /// Fraction of the time airborne.
    pub airborne_fraction: f64,
    /// RMS of the positive sinkage, m.
    pub z_rms: f64,
    /// Peak sinkage, m (0 if never in contact).
    pub z_peak: f64,
}

/// What [`CornerRun::undo`] returns a run to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerUndo {
    /// Time, s.
    t: f64,
    x: CornerState,
    /// Peak |deflection| and sinkage, m.
    peaks: (f64, f64),
    terrain: TerrainUndo,
}

/// A corner's run.
#[derive(Clone, Debug)]
pub struct CornerRun {
    corner: Corner,
    /// Start time, s.
    start: f64,
    /// Time, s.
    t: f64,
    x: CornerState,
    /// Peak |deflection| at the sub-step ends, m.
    d_peak: f64,
    /// Peak sinkage at the sub-step ends, m.
    z_peak: f64,
}

impl CornerRun {
    /// The corner at rest at its static equilibrium at time `start`, the vehicle's reference
    /// point at the spec's `x0`. Refuses an `h_max` too long for the explicit
    /// integration of the wheel on its suspension and contact.
    pub fn start(corner: Corner, start: f64) -> Result<CornerRun, SimError> {
        check_step(&corner)?;
        let mut x = [0.0; STATES];
        x[Y2] = corner.static_height();
        x[X] = corner.spec().x0;
        Ok(CornerRun {
            corner,
            start,
            t: start,
            x,
            d_peak: 0.0,
            z_peak: 0.0,
        })
    }

    /// The corner.
    pub fn corner(&self) -> &Corner {
        &self.corner
    }

    /// Time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The state.
    pub fn state(&self) -> &CornerState {
        &self.x
    }

    /// The peaks (|deflection|, sinkage) sampled so far, m.
    pub fn peaks(&self) -> (f64, f64) {
        (self.d_peak, self.z_peak)
    }

    /// A run restored from its parts (an FMU state): the time, the state and the peaks.
    /// Checks what a run can be in: `h_max` within the RK4 bound, every value finite, the
    /// time not before the start, the integrals of squares and the time airborne not negative
    /// and the latter not beyond the elapsed time, the wheel within 10 m of its static height
    /// and moving at under 1000 m/s, and one sub-step from it finite.
    pub fn restore(
        corner: Corner,
        start: f64,
        t: f64,
        x: CornerState,
        (d_peak, z_peak): (f64, f64),
    ) -> Result<CornerRun, String> {
        check_step(&corner).map_err(|e| e.to_string())?;
        if !(t.is_finite() && t >= start) {
            return Err(format!("time {t} s (allowed: finite, at least {start} s)"));
        }
        if let Some(j) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!("state {j} = {} is not finite", x[j]));
        }
        if let Some(j) = [I_FZ, I_FZ2, I_D2, I_Z2, I_AIR]
            .into_iter()
            .find(|&j| x[j] < 0.0)
        {
            return Err(format!("integral {j} = {} (allowed: >= 0)", x[j]));
        }
        if !(d_peak.is_finite() && d_peak >= 0.0 && z_peak.is_finite() && z_peak >= 0.0) {
            return Err(format!(
                "peaks {d_peak} m and {z_peak} m (allowed: finite, >= 0)"
            ));
        }
        let elapsed = t - start;
        if x[I_AIR] > elapsed * (1.0 + 1e-9) + 1e-12 {
            return Err(format!(
                "time airborne {} s after {elapsed} s (allowed: at most the elapsed time)",
                x[I_AIR]
            ));
        }
        let rise = x[Y2] - corner.static_height();
        if !(rise.abs() <= 10.0 && x[V2].abs() <= 1000.0) {
            return Err(format!(
                "the wheel {rise} m from its static height at {} m/s (allowed: within 10 m, under 1000 m/s)",
                x[V2]
            ));
        }
        let run = CornerRun {
            corner,
            start,
            t,
            x,
            d_peak,
            z_peak,
        };
        let mut trial = run.clone();
        let u = CornerInputs {
            z_a: 0.0,
            v_a: 0.0,
            v: 0.0,
            q_ext: trial.corner.start_inputs().0,
            s: 0.0,
        };
        trial
            .advance(run.corner.spec().h_max, &u)
            .map_err(|e| format!("a sub-step from it fails: {e}"))?;
        Ok(run)
    }

    /// The right-hand side at `t`, `x` under `u`: writes dx/dt, returns the evaluation.
    fn derivatives(
        &mut self,
        t: f64,
        x: &CornerState,
        u: &CornerInputs,
        dx: &mut CornerState,
    ) -> CornerInstant {
        let wheel = self
            .corner
            .wheel(t, (u.z_a, u.v_a), (x[Y2], x[V2]), x[X], u.v, u.s);
        let now = self.instant_of(wheel, u.z_a, x[Y2]);
        let d = now.deflection;
        let fz = wheel.contact.fz;
        let zp = wheel.contact.sinkage.max(0.0);
        dx[Y2] = x[V2];
        dx[V2] = wheel.acceleration;
        dx[X] = u.v;
        dx[I_FZ] = fz;
        dx[I_FZ2] = fz * fz;
        dx[I_D2] = d * d;
        dx[I_Z2] = zp * zp;
        dx[I_AIR] = if wheel.contact.in_contact() { 0.0 } else { 1.0 };
        now
    }

    /// The instant of the evaluation `wheel` with the attachment point at `z_a` m and the
    /// wheel at `y2` m.
    #[inline(always)]
    fn instant_of(&self, wheel: WheelEvaluation, z_a: f64, y2: f64) -> CornerInstant {
        CornerInstant {
            force: -wheel.suspension,
            wheel,
            deflection: self.corner.deflection(z_a, y2),
        }
    }

    /// The instant `now` of this run's time and state under other inputs `u` that differ
    /// from those of `now` in the attachment point only: the contact is that of `now` (it
    /// does not depend on the attachment point), the suspension is evaluated again. The same
    /// bits as [`CornerRun::instant`] under `u`.
    pub fn moved_attachment(&self, now: &CornerInstant, u: &CornerInputs) -> CornerInstant {
        let wheel = self
            .corner
            .loaded(now.wheel.contact, (u.z_a, u.v_a), (self.x[Y2], self.x[V2]));
        self.instant_of(wheel, u.z_a, self.x[Y2])
    }

    /// The corner's quantities now under the inputs `u`.
    pub fn instant(&mut self, u: &CornerInputs) -> CornerInstant {
        self.corner.set_road_input(u.q_ext);
        let x = self.x;
        let mut dx = [0.0; STATES];
        self.derivatives(self.t, &x, u, &mut dx)
    }

    /// What a step changes (the time, the state, the peaks and the terrain's discrete state),
    /// to return to with [`CornerRun::undo`].
    #[inline]
    pub fn undo_point(&self) -> CornerUndo {
        CornerUndo {
            t: self.t,
            x: self.x,
            peaks: (self.d_peak, self.z_peak),
            terrain: self.corner.undo_point(),
        }
    }

    /// Returns to a [`CornerRun::undo_point`] of this run, bit for bit: what the run computes
    /// from there is what it computed then (the road caches it keeps are memoisation of pure
    /// functions).
    #[inline]
    pub fn undo(&mut self, point: CornerUndo) {
        self.t = point.t;
        self.x = point.x;
        (self.d_peak, self.z_peak) = point.peaks;
        self.corner.undo(point.terrain);
    }

    /// Advances in place by `h` s under the inputs `u` held, in `ceil(h / h_max)` equal RK4
    /// sub-steps (a step within a millionth of a whole number of `h_max` takes that number,
    /// as the chassis does), and returns the instant at the step's end; an error for a value
    /// that is not finite or a step of more than [`MAX_SUBSTEPS`]. On error the run is as it
    /// was (see [`CornerRun::undo`]): the step is undone rather than taken on a copy, for a
    /// copy of the corner (its road caches) costs more than the step.
    pub fn advance(&mut self, h: f64, u: &CornerInputs) -> Result<CornerInstant, SimError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(SimError::Step(format!("step {h} s (allowed: finite, > 0)")));
        }
        let h_max = self.corner.spec().h_max;
        if h / h_max > MAX_SUBSTEPS {
            return Err(SimError::Step(format!(
                "step {h} s needs {:.3e} sub-steps of at most h_max = {h_max} s (allowed: at most {MAX_SUBSTEPS:e})",
                h / h_max
            )));
        }
        let before = self.undo_point();
        let result = self.integrate(h, super::chassis::substeps(h, h_max), u);
        if result.is_err() {
            self.undo(before);
        }
        result
    }

    /// The body of [`CornerRun::advance`] in `n` sub-steps, which undoes it on error.
    fn integrate(&mut self, h: f64, n: u64, u: &CornerInputs) -> Result<CornerInstant, SimError> {
        let (t, sub) = (self.t, h / n as f64);
        self.corner.set_road_input(u.q_ext);
        // Peaks at the sub-step ends: the first evaluation of each RK4 step is the instant at
        // the previous sub-step's end, so only the last end needs an evaluation of its own.
        for j in 0..n {
            let t0 = t + j as f64 * sub;
            let start = self.rk4(t0, sub, u);
            if j > 0 {
                self.sample_peaks(&start);
            }
        }
        self.t = t + h;
        let end = self.instant(u);
        self.sample_peaks(&end);
        if let Some(j) = self.x.iter().position(|v| !v.is_finite()) {
            return Err(SimError::Step(format!(
                "the corner's state {j} became {} in the step from t = {t} s",
                self.x[j]
            )));
        }
        Ok(end)
    }

    /// One classical RK4 step of `h` from `t`; returns the instant at its start (its first
    /// evaluation).
    fn rk4(&mut self, t: f64, h: f64, u: &CornerInputs) -> CornerInstant {
        let x = self.x;
        let mut start = None;
        self.x = super::rk4::step(t, &x, h, |t, x| {
            let mut dx = [0.0; STATES];
            let now = self.derivatives(t, x, u, &mut dx);
            start.get_or_insert(now);
            dx
        });
        start.unwrap_or_default()
    }

    /// Takes the instant `now` into the peaks of |deflection| and sinkage.
    fn sample_peaks(&mut self, now: &CornerInstant) {
        self.d_peak = self.d_peak.max(now.deflection.abs());
        self.z_peak = self.z_peak.max(now.wheel.contact.sinkage);
    }

    /// The metrics since the start (zero before any time has passed).
    pub fn metrics(&self) -> CornerMetrics {
        let elapsed = self.t - self.start;
        let mean = |j: usize| {
            if elapsed > 0.0 {
                // Rounding of an integral of a square near zero counts as zero.
                (self.x[j] / elapsed).max(0.0)
            } else {
                0.0
            }
        };
        let fz_mean = mean(I_FZ);
        let fz_var = (mean(I_FZ2) - fz_mean * fz_mean).max(0.0);
        CornerMetrics {
            dlc: fz_var.sqrt() / self.corner.static_load(),
            d_rms: mean(I_D2).sqrt(),
            d_peak: self.d_peak,
            airborne_fraction: mean(I_AIR).min(1.0),
            z_rms: mean(I_Z2).sqrt(),
            z_peak: self.z_peak,
        }
    }
}

/// Refuses an `h_max` longer than `1/lambda`, with `lambda` the fastest rate of the wheel on
/// its suspension and its contact at static load: the damping rates `(c + c_contact)/m2` plus
/// the undamped frequency `sqrt((k + k_contact)/m2)`. The classical RK4 is stable to
/// `|lambda*h|` of about 2.8; the margin covers the soil's stiffness growing with the load.
fn check_step(corner: &Corner) -> Result<(), SimError> {
    let p = corner.spec();
    let contact = &p.contact;
    let (k_contact, c_contact) = match contact.model {
        crate::params::ContactModel::Rigid => (contact.tyre.kt, contact.ct()),
        _ => {
            let wheel = crate::contact::wheel_soil(contact);
            let z0 = corner.static_sinkage();
            (
                wheel
                    .vertical_load_and_stiffness(z0, corner.start_inputs().1)
                    .1,
                contact.soil.c_s,
            )
        }
    };
    let (Suspension { k, c }, m2) = (p.suspension, contact.wheel.m2);
    let lambda = (c + c_contact) / m2 + ((k + k_contact) / m2).sqrt();
    let limit = 1.0 / lambda;
    if p.h_max > limit {
        return Err(SimError::Param(crate::error::ParamError::new(
            "h_max",
            p.h_max,
            format!(
                "h_max <= {limit:.3e} s (1 / the wheel's fastest rate {lambda:.1} 1/s: (c + contact damping)/m2 + sqrt((k + contact stiffness {k_contact:.4e} N/m)/m2), for the explicit RK4)"
            ),
        )));
    }
    Ok(())
}
