//! A run of the quarter car: its static start, its time stepping on the model's own grid, its
//! outputs and its saved state.
//!
//! One job per file:
//!
//! | module | what |
//! |---|---|
//! | this one | the [`QuarterCarRun`] record, its accessors, the inputs and the tunable suspension, the evaluation of the current instant |
//! | `start` | the static equilibrium, its linearisation ([`Statics`]) and the stability check at `h_max` |
//! | `stepping` | the time grid and the step control: where each internal step ends, and why |
//! | `etdrk4_step` | the general step: the four ETDRK4 stages of the right-hand side and their combination (`crate::scheme`) |
//! | `flight_step` | a whole grid step of a flying wheel by the exact propagator (`crate::flight`) |
//! | `saved_state` | the dynamic state apart from the derived caches: save, restore and its checks, the restart point of a failed `advance` |
//! | `outputs` | the outputs and calculated parameters of the current instant |
//! | `continuous` | the run under an external solver (Model Exchange): time and states set from outside, derivatives, event indicators, event updates, accepted points |

// Defined before the submodules, which use it.
/// The right-hand side's view of a [`QuarterCarRun`] `$s`, borrowing its fields one by one (so
/// that a stage can be written straight into another field, e.g. `now`).
macro_rules! environment {
    ($s:ident) => {
        $crate::dynamics::Environment {
            coef: &$s.coef,
            inputs: &$s.inputs,
            contact: &$s.contact,
            terrain: &mut $s.terrain,
            grid: &$s.grid,
            wk: &$s.wk,
        }
    };
}

mod continuous;
#[cfg(test)]
mod continuous_tests;
mod etdrk4_step;
mod flight_step;
mod outputs;
mod saved_state;
mod start;
mod stepping;
#[cfg(test)]
mod system_tests;
#[cfg(test)]
mod tests;

pub use continuous::{ContinuousTime, N_EVENT_INDICATORS, NOMINALS};
pub use start::{RK4_STABILITY_LIMIT, Statics};

use crate::contact::Contact;
use crate::dynamics::{self, Coefficients, Environment, Instant, Stage, State};
use crate::error::SimError;
use crate::flight::{FlightPropagator, N_LIN};
use crate::metrics::{RunningRms, WkFilter};
use crate::params::Inputs;
use crate::scheme::{EtdCache, SuspensionModes};
use crate::terrain::{Terrain, TimeGrid};
use crate::vehicle::QuarterCarSpec;
use saved_state::Restart;
use start::linearise;
use stepping::FAST_CONTACT_STEP;

/// Peaks of the run so far (what `crest_factor`, `d_peak` and `z_peak` report).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Peaks {
    /// Largest |a_w|, m/s^2.
    a_w: f64,
    /// Largest |d|, m.
    d: f64,
    /// Largest sinkage, m.
    z: f64,
}

/// A run of the quarter car: its simulation from the static start (the rover's corner and
/// chassis have theirs, `CornerRun` and `ChassisRun`).
///
/// Its dynamic state (what an FMU state saves, `saved_state`) is the time, the state vector,
/// the inputs, the tunable suspension, the running-RMS history, the peaks, the time-filter
/// road's position and the hysteretic soil's nodes; everything else is derived from the
/// parameters and that state: the instant `now`, the schemes' coefficients, the grid position
/// and the anchor of the current `advance`.
#[derive(Clone, Debug)]
pub struct QuarterCarRun {
    /// What the quarter car is made of (its suspension as last tuned).
    spec: QuarterCarSpec,
    /// The right-hand side's coefficients (the suspension as last tuned).
    coef: Coefficients,
    /// The inputs in effect.
    inputs: Inputs,
    /// The contact law, with the hysteretic soil's memory.
    contact: Contact,
    /// The ground under the wheel.
    terrain: Terrain,
    /// The model's time grid `t0 + k*h_max`.
    grid: TimeGrid,
    /// The ISO 2631-1 Wk filter's coefficients.
    wk: WkFilter,
    /// The state now, `xs[cur]`, and the state at the start of the current `advance`,
    /// `xs[restart.base]`: steps write into the other buffer, so that an advance that fails can
    /// return to its start without having copied it.
    xs: [State; 2],
    /// Index of the current state in `xs`.
    cur: usize,
    /// Current time, s.
    t: f64,
    /// The running RMS of a_w over `rms_window`, pushed at every grid point.
    running: RunningRms,
    /// Its value at the last grid point, m/s^2.
    running_now: f64,
    /// Peaks of the run so far.
    peaks: Peaks,
    /// The right-hand side at the current state and time (the next step's first stage when
    /// reusable).
    now: Stage,
    /// Time at which `now` was evaluated, s (NaN: not valid).
    now_time: f64,
    /// `now` was evaluated by `refresh_now` (every output, the motion resistance included).
    now_full: bool,
    /// The inputs at the start (they define the static equilibrium and the modes).
    initial_inputs: Inputs,
    /// ETDRK4 coefficients of the damper mode for the grid step, its half and recent partial
    /// steps (derived from the parameters by `refresh_schemes`).
    etd: EtdCache,
    /// The modal coordinates of the suspension (derived from the parameters by
    /// `refresh_schemes`).
    modes: SuspensionModes,
    /// Time s and distance travelled m at the start of the current `advance`: within it the
    /// speed is constant and `X(t) = X_a + v*(t - t_a)` exactly, so that X carries one
    /// rounding per communication step, not one per internal step (which would shift the
    /// road under the wheel by up to 1e-5 m over 1000 s of 1e7 internal steps, a drift that
    /// depends on the step size).
    anchor: (f64, f64),
    /// Internal steps taken (`internal_steps`).
    steps: u64,
    /// The grid, the time s at the end of the last `advance` and the index of its grid
    /// interval (`TimeGrid::interval_of`), so that the next one need not divide to find it.
    grid_position: (TimeGrid, f64, i64),
    /// Exact propagators of a flight over one grid step (point soil and rigid road; None for
    /// the hysteretic soil, whose force comes from its node grid, or if they are not finite).
    flight: Option<FlightPropagator>,
    /// The static analysis at the start (its modes follow the tuned suspension).
    statics: Statics,
    /// Where the current `advance` started (see `restart_point`).
    restart: Restart,
    /// The discrete state and sampling of a run under an external solver (None: the run steps
    /// itself).
    continuous: Option<ContinuousTime>,
}

impl QuarterCarRun {
    /// The inputs the run started with (they define the static equilibrium and the modes; an
    /// FMU state is restored into a simulation started with them).
    pub fn initial_inputs(&self) -> &Inputs {
        &self.initial_inputs
    }

    /// What the quarter car of this run is made of (its suspension as last tuned).
    pub fn spec(&self) -> &QuarterCarSpec {
        &self.spec
    }

    /// The inputs in effect.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Internal steps this simulation has taken since it started, those of advances it
    /// returned from included (a diagnostic of the step control; not part of the saved state).
    pub fn internal_steps(&self) -> u64 {
        self.steps
    }

    /// The state vector (layout in `dynamics`).
    pub fn state(&self) -> &State {
        &self.xs[self.cur & 1]
    }

    /// The buffer an accepted step of the current advance writes its end state into (the one
    /// not holding the advance's start; it becomes the current state).
    #[inline(always)]
    fn next_state(&mut self) -> &mut State {
        self.cur = self.restart.base ^ 1;
        &mut self.xs[self.cur & 1]
    }

    /// Overwrites state `i` (layout in `dynamics`) and evaluates the instant again: a fault
    /// injection for the tests of the guards against non-finite values.
    #[cfg(test)]
    pub(crate) fn inject_state(&mut self, i: usize, value: f64) {
        self.xs[self.cur & 1][i] = value;
        self.refresh_now();
    }

    /// Results of the static analysis.
    pub fn statics(&self) -> &Statics {
        &self.statics
    }

    /// Sets the inputs (validated; on error nothing changes). They are held until the next call.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), SimError> {
        inputs.validate()?;
        self.inputs = inputs;
        self.terrain.set_external(inputs.q_ext);
        self.refresh_now();
        Ok(())
    }

    /// Makes the external road (road method `external`) rise at `rate` m/s from its height at
    /// the current time, until the inputs are set again (0: held). The contact sees the rate
    /// too (its damping). No effect on the other roads.
    pub fn set_external_rate(&mut self, rate: f64) -> Result<(), SimError> {
        if !rate.is_finite() {
            return Err(SimError::Step(format!(
                "rate of q_ext = {rate} m/s is not finite"
            )));
        }
        self.terrain.set_external_rate(rate, self.t);
        self.refresh_now();
        Ok(())
    }

    /// Changes the suspension stiffness k N/m and damping c N*s/m during a run (the tunable
    /// parameters); validated, nothing changes on error.
    pub fn set_suspension(&mut self, k: f64, c: f64) -> Result<(), SimError> {
        let mut p = self.spec;
        p.corner.suspension = crate::suspension::Suspension { k, c };
        p.validate()?;
        let st = self.statics;
        self.statics = linearise(&p, st.z0, st.k_soil, st.c_soil)?;
        self.spec = p;
        self.coef.k = k;
        self.coef.c = c;
        self.refresh_schemes();
        self.refresh_now();
        Ok(())
    }

    /// Derives the stepping schemes from the current suspension: the modal coordinates, the
    /// grid steps' ETDRK4 coefficients and the flight propagators.
    fn refresh_schemes(&mut self) {
        let lambda = dynamics::damper_rate(&self.coef);
        self.modes = SuspensionModes::new(&self.coef, lambda);
        self.etd = EtdCache::new(lambda, [1.0, FAST_CONTACT_STEP].map(|f| f * self.grid.h));
        self.flight = self.flight_propagator();
    }

    /// Counts the instant `i` in the peaks.
    fn record_peaks(&mut self, i: &Instant) {
        self.peaks.a_w = self.peaks.a_w.max(i.a_w.abs());
        self.peaks.d = self.peaks.d.max(i.d.abs());
        self.peaks.z = self.peaks.z.max(i.contact.sinkage);
    }

    /// Re-evaluates the instantaneous quantities at the current state and time.
    fn refresh_now(&mut self) {
        self.now = Self::full_stage(&mut environment!(self), self.t, &self.xs[self.cur & 1]);
        self.now_time = self.t;
        self.now_full = true;
    }

    /// The right-hand side in `env` with every output at time `t` s and state `x`, as the
    /// first stage of a step from there (the road ahead of a node the wheel stands on).
    #[inline(always)]
    fn full_stage(env: &mut Environment<'_>, t: f64, x: &State) -> Stage {
        let mut lin = [0.0; N_LIN];
        lin[..4].copy_from_slice(&x[dynamics::Y1..=dynamics::V2]);
        lin[4..].copy_from_slice(&x[dynamics::WK..dynamics::I_AW2]);
        Self::full_stage_at(env, t, &lin, x[dynamics::X])
    }

    /// [`QuarterCarRun::full_stage`] for the state given as `[y1, v1, y2, v2, Wk states]`
    /// (`flight::N_LIN` values) and distance travelled `x` m.
    #[inline(always)]
    fn full_stage_at(env: &mut Environment<'_>, t: f64, lin: &[f64; N_LIN], x: f64) -> Stage {
        let mut wk = [0.0; WkFilter::ORDER];
        wk.copy_from_slice(&lin[4..]);
        env.terrain.set_ahead(true);
        let s = dynamics::stage::<true>(t, &[lin[0], lin[1], lin[2], lin[3]], x, &wk, env);
        env.terrain.set_ahead(false);
        s
    }

    /// Re-evaluates the current instant after a step and counts it in the peaks. Setting an
    /// input re-evaluates the instant too (`refresh_now`) but is no part of the trajectory, so
    /// it does not touch the peaks.
    fn refresh_and_record(&mut self) {
        // A flight step evaluated its end already (same state, time and inputs).
        if !(self.now_full && self.now_time == self.t) {
            self.refresh_now();
        }
        let now = self.now.instant;
        self.record_peaks(&now);
    }
}
