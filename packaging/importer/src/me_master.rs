//! The workspace's Model Exchange master: a fixed-step explicit integrator (classical RK4 or
//! explicit Euler) over an [`Instance`] instantiated as Model Exchange, state events located by
//! bisection on sign changes of the event indicators, the event iteration with
//! `fmi2NewDiscreteStates`, `fmi2CompletedIntegratorStep` after every accepted step, step
//! events (`enterEventMode`) and time events (`nextEventTime`).
//!
//! Used by packaging's documentation run (the DefaultExperiment through Model Exchange against
//! Co-Simulation, `packaging/src/me_sim.rs`) and by the Model Exchange integration tests
//! (`tests/common/me.rs`). The two use different step grids and event tolerances ([`Grid`],
//! [`Stepping::event_tolerance`]); everything else is the same code.
//!
//! Time is in seconds throughout; states, derivatives and indicators are in the FMU's own units
//! (the master only adds, scales and compares their signs). A sign change is `(a > 0) != (b >
//! 0)`: an indicator at exactly 0 counts as "not positive".
//!
//! Use: instantiate the FMU as Model Exchange and set its parameters, [`MeMaster::new`], (set
//! [`MeMaster::watch`] or the names used in messages), [`MeMaster::initialize`], then
//! [`MeMaster::advance_to`] each communication point and read what is needed from
//! [`MeMaster::inst`].

use crate::{EventInfo, Instance, Status};

/// `Err` naming `what`, the status and the instance's log unless `s` is fmi2OK.
pub fn status_ok(inst: &Instance<'_>, s: Status, what: &str) -> Result<(), String> {
    if s == Status::Ok {
        Ok(())
    } else {
        Err(format!("{what} returned {s}; log: {:?}", inst.logs()))
    }
}

/// `Err` naming `what`, the status and the instance's log unless `r` is `Ok` (fmi2OK or
/// fmi2Warning).
pub fn result_ok<T>(inst: &Instance<'_>, r: Result<T, Status>, what: &str) -> Result<T, String> {
    r.map_err(|s| format!("{what} returned {s}; log: {:?}", inst.logs()))
}

/// `a` and `b` lie on different sides of zero (0 counts as "not positive").
pub fn sign_change(a: f64, b: f64) -> bool {
    (a > 0.0) != (b > 0.0)
}

/// Indices of the indicators that changed sign from `a` to `b`.
pub fn crossings(a: &[f64], b: &[f64]) -> Vec<usize> {
    (0..a.len().min(b.len()))
        .filter(|&i| sign_change(a[i], b[i]))
        .collect()
}

/// The integration formula.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Explicit Euler.
    Euler,
    /// The classical fourth-order Runge-Kutta method.
    Rk4,
}

/// How the steps are laid out in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grid {
    /// Steps of `h` from the start or the last event: after a state event the next step is a
    /// full `h` from the event time; the last step before the target of
    /// [`MeMaster::advance_to`] is shortened (or lengthened by at most 1e-9 `h`) to land on it
    /// exactly; time events are steps' ends. Every step is searched for a sign change. (The
    /// integration tests' master.)
    RestartAtEvents,
    /// A fixed grid: the interval to the target of [`MeMaster::advance_to`] is
    /// `round(interval/h)` steps of exactly `h` (their ends summed from the interval's start;
    /// the time is then set to the target). A step cut short by a state event is finished from
    /// the event to its planned end as one more step, and that rest is not searched for a
    /// further sign change: the indicators at its end become the new reference, so a second
    /// sign change within it is not located. No time events (a `nextEventTime` inside an
    /// interval is an error). (Packaging's documentation run.)
    FixedFinishCutSteps,
}

/// The step control.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stepping {
    /// The step, s.
    pub h: f64,
    /// The formula.
    pub method: Method,
    /// The bisection of a state event stops when its bracket is at most this wide, s.
    pub event_tolerance: f64,
    /// The step grid.
    pub grid: Grid,
}

/// `fmi2SetupExperiment`'s arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    /// `tolerance`, if defined.
    pub tolerance: Option<f64>,
    /// `startTime`, s.
    pub start: f64,
    /// `stopTime`, s, if defined.
    pub stop: Option<f64>,
}

/// Why the master entered event mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// The end of initialisation.
    Initial,
    /// An event indicator changed sign (located by bisection).
    State,
    /// `fmi2CompletedIntegratorStep` asked for it.
    Step,
    /// `nextEventTime` was reached.
    Time,
}

/// One event handled by the master.
#[derive(Debug, Clone)]
pub struct Event {
    /// Why.
    pub kind: EventKind,
    /// Event time, s (the first bracket point past the crossing for a state event).
    pub t: f64,
    /// Width of the final bisection bracket, s (0 for other events).
    pub bracket: f64,
    /// Indicators at the last accepted point before the event.
    pub z_before: Vec<f64>,
    /// Indicators at the event time, before event mode.
    pub z_at: Vec<f64>,
    /// Indicators after the event iteration (back in continuous-time mode).
    pub z_after: Vec<f64>,
    /// Indices of the indicators whose sign changed between `z_before` and `z_at`.
    pub crossed: Vec<usize>,
    /// The watched variables at the last accepted point before the event (empty for the
    /// initial event).
    pub watch_before: Vec<f64>,
    /// The watched variables after the event iteration.
    pub watch_after: Vec<f64>,
    /// Number of fmi2NewDiscreteStates calls.
    pub iterations: usize,
}

/// Counters of a run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Stats {
    /// Accepted steps (fmi2CompletedIntegratorStep calls).
    pub steps: usize,
    /// fmi2GetDerivatives calls.
    pub derivative_calls: usize,
    /// fmi2GetEventIndicators calls.
    pub indicator_calls: usize,
}

/// A variable the master reads after every accepted step and event, by base type and value
/// reference (read as f64: Integer converted, Boolean as 0 or 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Watched {
    /// A Real variable.
    Real(u32),
    /// An Integer or Enumeration variable.
    Integer(u32),
    /// A Boolean variable.
    Boolean(u32),
}

/// A step without an event across which a watched variable changed sign (Booleans: 1 to 0 and
/// back).
#[derive(Debug, Clone, PartialEq)]
pub struct Unlocated {
    /// The step's start, s.
    pub t_start: f64,
    /// The step's end, s.
    pub t_end: f64,
    /// The watched variables at its start.
    pub before: Vec<f64>,
    /// The watched variables at its end.
    pub after: Vec<f64>,
}

/// Where a step ended.
struct Accepted {
    /// Offset of the accepted point from the step's start, s (`None`: the full step).
    cut_at: Option<f64>,
}

/// A Model Exchange run driven by the master.
pub struct MeMaster<'a> {
    /// The instance.
    pub inst: Instance<'a>,
    /// Number of continuous states.
    pub nx: usize,
    /// Number of event indicators.
    pub ni: usize,
    /// The step control.
    pub stepping: Stepping,
    /// Current time, s.
    pub t: f64,
    /// Current continuous states.
    pub x: Vec<f64>,
    /// Event indicators at (t, x).
    pub z: Vec<f64>,
    /// Every event handled so far.
    pub events: Vec<Event>,
    /// Counters.
    pub stats: Stats,
    /// Variables read after every accepted step and event: events record them before and
    /// after, and a sign change across a step without an event is recorded in `unlocated`.
    pub watch: Vec<Watched>,
    /// The watched variables at the last accepted point.
    pub last_watch: Vec<f64>,
    /// Every step without an event across which a watched variable changed sign.
    pub unlocated: Vec<Unlocated>,
    /// `nextEventTime` of the last event iteration, if defined, s.
    pub next_event_time: Option<f64>,
    /// The FMU asked to terminate.
    pub terminated: bool,
    /// Names of the states, in state order, for messages (`x[i]` where absent).
    pub state_names: Vec<String>,
    /// Names of the derivatives, in state order, for messages (`der(x[i])` where absent).
    pub derivative_names: Vec<String>,
}

impl<'a> MeMaster<'a> {
    /// A master over `inst` (instantiated as Model Exchange, in the instantiated state) with
    /// `nx` states and `ni` indicators; calls nothing. Then [`MeMaster::initialize`].
    pub fn new(inst: Instance<'a>, nx: usize, ni: usize, stepping: Stepping) -> MeMaster<'a> {
        MeMaster {
            inst,
            nx,
            ni,
            stepping,
            t: 0.0,
            x: Vec::new(),
            z: Vec::new(),
            events: Vec::new(),
            stats: Stats::default(),
            watch: Vec::new(),
            last_watch: Vec::new(),
            unlocated: Vec::new(),
            next_event_time: None,
            terminated: false,
            state_names: Vec::new(),
            derivative_names: Vec::new(),
        }
    }

    /// fmi2SetupExperiment(`e`), Enter/ExitInitializationMode, the initial event iteration
    /// and fmi2EnterContinuousTimeMode. `Err` describes the first call that failed.
    pub fn initialize(&mut self, e: &Experiment) -> Result<(), String> {
        let s = self.inst.setup_experiment(e.tolerance, e.start, e.stop);
        status_ok(&self.inst, s, "fmi2SetupExperiment")?;
        let s = self.inst.enter_initialization_mode();
        status_ok(&self.inst, s, "fmi2EnterInitializationMode")?;
        let s = self.inst.exit_initialization_mode();
        status_ok(&self.inst, s, "fmi2ExitInitializationMode")?;
        self.t = e.start;
        self.x = result_ok(
            &self.inst,
            self.inst.get_continuous_states(self.nx),
            "fmi2GetContinuousStates",
        )?;
        let z = self.indicators_now()?;
        self.z = z.clone();
        self.event_iteration(EventKind::Initial, 0.0, z.clone(), z, Vec::new())
    }

    fn state_name(&self, i: usize) -> String {
        self.state_names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("x[{i}]"))
    }

    fn derivative_name(&self, i: usize) -> String {
        self.derivative_names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("der(x[{i}])"))
    }

    /// Runs the event iteration (the instance is in event mode), then enters continuous-time
    /// mode and refreshes `x` and `z`; records the event.
    fn event_iteration(
        &mut self,
        kind: EventKind,
        bracket: f64,
        z_before: Vec<f64>,
        z_at: Vec<f64>,
        watch_before: Vec<f64>,
    ) -> Result<(), String> {
        let mut iterations = 0;
        let mut values_changed = false;
        let mut next;
        loop {
            iterations += 1;
            if iterations > 100 {
                return Err(format!(
                    "t = {}: the event iteration did not converge in 100 fmi2NewDiscreteStates",
                    self.t
                ));
            }
            let r = self.inst.new_discrete_states();
            let info: EventInfo = result_ok(&self.inst, r, "fmi2NewDiscreteStates")?;
            values_changed |= info.values_of_continuous_states_changed;
            next = info.next_event_time;
            if info.terminate_simulation {
                self.terminated = true;
                break;
            }
            if !info.new_discrete_states_needed {
                break;
            }
        }
        self.next_event_time = next;
        if self.terminated {
            return Ok(());
        }
        let s = self.inst.enter_continuous_time_mode();
        status_ok(&self.inst, s, "fmi2EnterContinuousTimeMode")?;
        let x = result_ok(
            &self.inst,
            self.inst.get_continuous_states(self.nx),
            "fmi2GetContinuousStates",
        )?;
        if !values_changed && kind != EventKind::Initial {
            let changed = (0..x.len()).find(|&i| x[i].to_bits() != self.x[i].to_bits());
            if let Some(i) = changed {
                return Err(format!(
                    "t = {}: the event changed state {} ({:e} -> {:e}) without \
                     valuesOfContinuousStatesChanged",
                    self.t,
                    self.state_name(i),
                    self.x[i],
                    x[i]
                ));
            }
        }
        self.x = x;
        self.z = self.indicators_now()?;
        let watch_after = self.read_watch()?;
        self.last_watch = watch_after.clone();
        let crossed = crossings(&z_before, &z_at);
        self.events.push(Event {
            kind,
            t: self.t,
            bracket,
            z_before,
            z_at,
            z_after: self.z.clone(),
            crossed,
            watch_before,
            watch_after,
            iterations,
        });
        Ok(())
    }

    /// The watched variables now.
    pub fn read_watch(&self) -> Result<Vec<f64>, String> {
        self.watch
            .iter()
            .map(|w| {
                let r = match *w {
                    Watched::Real(vr) => self.inst.get_real(&[vr]).map(|v| v[0]),
                    Watched::Integer(vr) => self.inst.get_integer(&[vr]).map(|v| f64::from(v[0])),
                    Watched::Boolean(vr) => self
                        .inst
                        .get_boolean(&[vr])
                        .map(|v| if v[0] { 1.0 } else { 0.0 }),
                };
                result_ok(&self.inst, r, &format!("reading watched {w:?}"))
            })
            .collect()
    }

    /// Event indicators at the FMU's current time and states.
    fn indicators_now(&mut self) -> Result<Vec<f64>, String> {
        self.stats.indicator_calls += 1;
        result_ok(
            &self.inst,
            self.inst.get_event_indicators(self.ni),
            "fmi2GetEventIndicators",
        )
    }

    /// Sets (t, x) in the FMU.
    fn set_point(&mut self, t: f64, x: &[f64]) -> Result<(), String> {
        let s = self.inst.set_time(t);
        status_ok(&self.inst, s, &format!("fmi2SetTime({t})"))?;
        let s = self.inst.set_continuous_states(x);
        status_ok(
            &self.inst,
            s,
            &format!("fmi2SetContinuousStates at t = {t}"),
        )
    }

    /// The derivatives at (t, x); `Err` if one is not finite.
    pub fn derivatives(&mut self, t: f64, x: &[f64]) -> Result<Vec<f64>, String> {
        self.set_point(t, x)?;
        self.stats.derivative_calls += 1;
        let d = result_ok(
            &self.inst,
            self.inst.get_derivatives(self.nx),
            &format!("fmi2GetDerivatives at t = {t}"),
        )?;
        if let Some(i) = d.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "fmi2GetDerivatives at t = {t} returned fmi2OK with {} = {}",
                self.derivative_name(i),
                d[i]
            ));
        }
        Ok(d)
    }

    /// The indicators at (t, x); `Err` if one is not finite.
    pub fn indicators(&mut self, t: f64, x: &[f64]) -> Result<Vec<f64>, String> {
        self.set_point(t, x)?;
        let z = self.indicators_now()?;
        if let Some(i) = z.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "fmi2GetEventIndicators at t = {t} returned fmi2OK with indicator {i} = {}",
                z[i]
            ));
        }
        Ok(z)
    }

    /// The formula's step of length `h` from (t, x) whose first stage is `k1` = f(t, x).
    fn formula(&mut self, t: f64, x: &[f64], k1: &[f64], h: f64) -> Result<Vec<f64>, String> {
        let axpy = |a: &[f64], s: f64, b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).map(|(p, q)| p + s * q).collect()
        };
        match self.stepping.method {
            Method::Euler => Ok(axpy(x, h, k1)),
            Method::Rk4 => {
                let k2 = self.derivatives(t + 0.5 * h, &axpy(x, 0.5 * h, k1))?;
                let k3 = self.derivatives(t + 0.5 * h, &axpy(x, 0.5 * h, &k2))?;
                let k4 = self.derivatives(t + h, &axpy(x, h, &k3))?;
                Ok((0..x.len())
                    .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
                    .collect())
            }
        }
    }

    /// Integrates to `t_end` s on the grid of [`Stepping::grid`], handling every event on the
    /// way; the master (and the FMU) are then at `t_end` exactly unless the FMU asked to
    /// terminate.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), String> {
        match self.stepping.grid {
            Grid::RestartAtEvents => self.advance_restarting_at_events(t_end),
            Grid::FixedFinishCutSteps => self.advance_on_fixed_grid(t_end),
        }
    }

    fn advance_restarting_at_events(&mut self, t_end: f64) -> Result<(), String> {
        while self.t < t_end && !self.terminated {
            let mut target = t_end;
            let mut time_event = false;
            if let Some(te) = self.next_event_time.filter(|&te| te <= target) {
                target = te;
                time_event = true;
            }
            let remaining = target - self.t;
            // The last step lands exactly on `target` (no sliver steps from rounding).
            let last = remaining <= self.stepping.h * (1.0 + 1e-9);
            let h = if last { remaining } else { self.stepping.h };
            let t_new = if last { target } else { self.t + h };
            self.step(h, t_new, true, time_event && last)?;
        }
        Ok(())
    }

    fn advance_on_fixed_grid(&mut self, t_end: f64) -> Result<(), String> {
        if self.terminated || t_end <= self.t {
            return Ok(());
        }
        if let Some(te) = self.next_event_time.filter(|&te| te <= t_end) {
            return Err(format!(
                "t = {}: a time event at {te} s, which the fixed grid does not handle",
                self.t
            ));
        }
        let h = self.stepping.h;
        let n = ((t_end - self.t) / h).round().max(1.0) as usize;
        for _ in 0..n {
            let t0 = self.t;
            let planned = t0 + h;
            let accepted = self.step(h, planned, true, false)?;
            if self.terminated {
                return Ok(());
            }
            if let Some(hi) = accepted.cut_at {
                // The rest of the cut step, to its planned end, not searched.
                self.step(h - hi, planned, false, false)?;
                if self.terminated {
                    return Ok(());
                }
            }
        }
        self.t = t_end;
        let x = self.x.clone();
        self.set_point(t_end, &x)
    }

    /// One step of length `h` from (t, x) to `t_new` (`t + h`, or the target it lands on),
    /// with the earliest sign change of an indicator located by bisection when `locate` (the
    /// step then ends there), fmi2CompletedIntegratorStep, and the event, if any (a time event
    /// when `time_event`, i.e. `t_new` is `nextEventTime`).
    fn step(
        &mut self,
        h: f64,
        t_new: f64,
        locate: bool,
        time_event: bool,
    ) -> Result<Accepted, String> {
        if self.last_watch.len() != self.watch.len() {
            self.last_watch = self.read_watch()?;
        }
        let (t0, x0, z0) = (self.t, self.x.clone(), self.z.clone());
        let k1 = self.derivatives(t0, &x0)?;
        let mut x_new = self.formula(t0, &x0, &k1, h)?;
        let mut z_new = self.indicators(t_new, &x_new)?;
        let mut t_acc = t_new;
        let mut bracket = 0.0;
        let mut cut_at = None;
        let crossed = locate && !crossings(&z0, &z_new).is_empty();
        if crossed {
            // Bisection for the earliest crossing: [lo, hi] with no crossing at lo (relative
            // to z0) and one at hi.
            let (mut lo, mut hi) = (0.0, h);
            while hi - lo > self.stepping.event_tolerance {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let xm = self.formula(t0, &x0, &k1, mid)?;
                let zm = self.indicators(t0 + mid, &xm)?;
                if crossings(&z0, &zm).is_empty() {
                    lo = mid;
                } else {
                    hi = mid;
                    x_new = xm;
                    z_new = zm;
                }
            }
            bracket = hi - lo;
            if hi != h {
                t_acc = t0 + hi;
                cut_at = Some(hi);
            }
            // The FMU may hold a trial point: set the accepted one again.
            self.set_point(t_acc, &x_new)?;
        }
        let r = self.inst.completed_integrator_step(true);
        let done = result_ok(
            &self.inst,
            r,
            &format!("fmi2CompletedIntegratorStep at t = {t_acc}"),
        )?;
        self.stats.steps += 1;
        self.t = t_acc;
        self.x = x_new;
        if done.terminate_simulation {
            self.terminated = true;
            return Ok(Accepted { cut_at });
        }
        let kind = if crossed {
            Some(EventKind::State)
        } else if done.enter_event_mode {
            Some(EventKind::Step)
        } else if time_event {
            Some(EventKind::Time)
        } else {
            None
        };
        match kind {
            Some(kind) => {
                let watch_before = self.last_watch.clone();
                let s = self.inst.enter_event_mode();
                status_ok(&self.inst, s, &format!("fmi2EnterEventMode at t = {t_acc}"))?;
                self.event_iteration(kind, bracket, z0, z_new, watch_before)?;
            }
            None => {
                self.z = z_new;
                if !self.watch.is_empty() {
                    let w = self.read_watch()?;
                    if !crossings(&self.last_watch, &w).is_empty() {
                        let before = std::mem::replace(&mut self.last_watch, w.clone());
                        self.unlocated.push(Unlocated {
                            t_start: t0,
                            t_end: t_acc,
                            before,
                            after: w,
                        });
                    } else {
                        self.last_watch = w;
                    }
                }
            }
        }
        Ok(Accepted { cut_at })
    }
}
