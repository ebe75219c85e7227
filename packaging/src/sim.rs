//! Running an experiment through the importer, as any FMI 2.0 CS master would.

use crate::vars::{SetValue, Setting};
use fmi2_importer::{FmuLibrary, Instance, LogRecord, Status};
use lunar_rover::model_description::Causality;

/// Start, stop, step and tolerance of a run.
#[derive(Debug, Clone, Copy)]
pub struct Experiment {
    /// Start time, s.
    pub start: f64,
    /// Stop time, s.
    pub stop: f64,
    /// Communication step, s.
    pub step: f64,
    /// Relative tolerance passed to fmi2SetupExperiment (`None`: not defined).
    pub tolerance: Option<f64>,
}

impl Experiment {
    /// Checks `stop > start` and `0 < step <= stop - start`, all finite.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.start.is_finite() && self.stop.is_finite() && self.stop > self.start) {
            return Err(format!(
                "stop time {} must be finite and > start time {}",
                self.stop, self.start
            ));
        }
        if !(self.step.is_finite() && self.step > 0.0 && self.step <= self.stop - self.start) {
            return Err(format!(
                "step {} must be in (0, {}] s",
                self.step,
                self.stop - self.start
            ));
        }
        Ok(())
    }
}

/// What to record each communication point.
#[derive(Debug, Clone)]
pub enum Channel {
    /// A Real variable (name, value reference).
    Real(String, u32),
    /// A Boolean variable, recorded as 0/1.
    Boolean(String, u32),
}

impl Channel {
    /// The variable name.
    pub fn name(&self) -> &str {
        match self {
            Channel::Real(n, _) | Channel::Boolean(n, _) => n,
        }
    }
}

/// Recorded time series: one column per channel.
#[derive(Debug, Clone)]
pub struct Trajectory {
    /// Channel names.
    pub names: Vec<String>,
    /// Communication points, s.
    pub time: Vec<f64>,
    /// `columns[j][i]`: channel j at `time[i]`.
    pub columns: Vec<Vec<f64>>,
}

impl Trajectory {
    /// The column of channel `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|j| self.columns[j].as_slice())
    }
}

/// Result of a run: the trajectory, the Real values read at the end, and the FMU's log.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Recorded channels.
    pub trajectory: Trajectory,
    /// (name, value) of every requested summary variable, read after the last step.
    pub summary: Vec<(String, f64)>,
    /// Log records the FMU emitted.
    pub logs: Vec<LogRecord>,
}

/// Error text for a failed call, with the FMU's last log lines.
fn fail(inst: &Instance<'_>, what: &str, status: Status) -> String {
    let mut msg = format!("{what} returned {status}");
    for r in inst.logs().iter().rev().take(5).rev() {
        msg.push_str(&format!(
            "\n  FMU [{}] {}: {}",
            r.status, r.category, r.message
        ));
    }
    msg
}

/// Applies settings of one causality class.
fn apply(inst: &mut Instance<'_>, settings: &[Setting], inputs: bool) -> Result<(), String> {
    for s in settings
        .iter()
        .filter(|s| (s.causality == Causality::Input) == inputs)
    {
        let st = match s.value {
            SetValue::Real(x) => inst.set_real(&[s.vr], &[x]),
            SetValue::Integer(x) => inst.set_integer(&[s.vr], &[x]),
        };
        st.check()
            .map_err(|e| fail(inst, &format!("setting {} = {}", s.name, s.value), e))?;
    }
    Ok(())
}

/// Reads one communication point into `traj`.
fn record(
    inst: &Instance<'_>,
    channels: &[Channel],
    t: f64,
    traj: &mut Trajectory,
) -> Result<(), String> {
    traj.time.push(t);
    for (j, c) in channels.iter().enumerate() {
        let v = match c {
            Channel::Real(n, vr) => inst
                .get_real(&[*vr])
                .map_err(|e| fail(inst, &format!("fmi2GetReal({n})"), e))?[0],
            Channel::Boolean(n, vr) => {
                if inst
                    .get_boolean(&[*vr])
                    .map_err(|e| fail(inst, &format!("fmi2GetBoolean({n})"), e))?[0]
                {
                    1.0
                } else {
                    0.0
                }
            }
        };
        traj.columns[j].push(v);
    }
    Ok(())
}

/// Instantiates the FMU, applies `settings` (parameters before SetupExperiment, inputs in
/// Initialization Mode), initialises, steps from start to stop (the last step shortened to land
/// on stop exactly, communication points computed as start + k*step, not accumulated), records
/// `channels` at every point, reads `summary` (Real name, vr) at the end, and terminates.
pub fn simulate(
    lib: &FmuLibrary,
    guid: &str,
    resource_uri: &str,
    exp: &Experiment,
    settings: &[Setting],
    channels: &[Channel],
    summary: &[(String, u32)],
) -> Result<RunOutput, String> {
    exp.validate()?;
    let mut inst = Instance::instantiate(lib, "packaging", guid, resource_uri, false, false)
        .map_err(|e| e.to_string())?;
    apply(&mut inst, settings, false)?;
    let st = inst.setup_experiment(exp.tolerance, exp.start, Some(exp.stop));
    st.check()
        .map_err(|e| fail(&inst, "fmi2SetupExperiment", e))?;
    let st = inst.enter_initialization_mode();
    st.check()
        .map_err(|e| fail(&inst, "fmi2EnterInitializationMode", e))?;
    apply(&mut inst, settings, true)?;
    let st = inst.exit_initialization_mode();
    st.check()
        .map_err(|e| fail(&inst, "fmi2ExitInitializationMode", e))?;

    let span = exp.stop - exp.start;
    let n_full = (span / exp.step * (1.0 + 1e-12)).floor() as usize;
    let mut traj = Trajectory {
        names: channels.iter().map(|c| c.name().to_string()).collect(),
        time: Vec::with_capacity(n_full + 2),
        columns: vec![Vec::with_capacity(n_full + 2); channels.len()],
    };
    record(&inst, channels, exp.start, &mut traj)?;
    let mut t = exp.start;
    let mut k = 0usize;
    while exp.stop - t > 1e-9 * exp.step {
        k += 1;
        let mut next = exp.start + k as f64 * exp.step;
        if next > exp.stop || exp.stop - next < 1e-9 * exp.step {
            next = exp.stop;
        }
        let st = inst.do_step(t, next - t, true);
        st.check()
            .map_err(|e| fail(&inst, &format!("fmi2DoStep(t = {t}, h = {})", next - t), e))?;
        t = next;
        record(&inst, channels, t, &mut traj)?;
    }
    let mut values = Vec::with_capacity(summary.len());
    for (name, vr) in summary {
        let v = inst
            .get_real(&[*vr])
            .map_err(|e| fail(&inst, &format!("fmi2GetReal({name})"), e))?[0];
        values.push((name.clone(), v));
    }
    let st = inst.terminate();
    st.check().map_err(|e| fail(&inst, "fmi2Terminate", e))?;
    let logs = inst.take_logs();
    Ok(RunOutput {
        trajectory: traj,
        summary: values,
        logs,
    })
}

pub use fmi2_importer::file_uri;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn experiment_validation() {
        let ok = Experiment {
            start: 0.0,
            stop: 10.0,
            step: 1e-3,
            tolerance: None,
        };
        assert!(ok.validate().is_ok());
        assert!(Experiment { step: 0.0, ..ok }.validate().is_err());
        assert!(Experiment { stop: 0.0, ..ok }.validate().is_err());
        assert!(Experiment { step: 11.0, ..ok }.validate().is_err());
        assert!(
            Experiment {
                stop: f64::NAN,
                ..ok
            }
            .validate()
            .is_err()
        );
    }
}
