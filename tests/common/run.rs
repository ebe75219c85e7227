//! Lifecycle helpers over the importer's `Instance`: instantiate, set by name, initialise, step,
//! and record named outputs into a [`Trace`].

use super::fmu::workspace_fmu;
use super::model::{Base, Model, Var, model};
use fmi2_importer::{Instance, LogRecord, Status};
use lunar_rover::model_description::MODEL_IDENTIFIER;
use model_description::schema::SimpleTypeKind;

/// An instance of the loaded FMU.
pub type Inst = Instance<'static>;

/// The GUID of the model description.
pub fn guid() -> &'static str {
    &model().md.guid
}

/// A value to set, typed like the variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// Real value.
    Real(f64),
    /// Integer or Enumeration value.
    Int(i32),
    /// Boolean value.
    Bool(bool),
}

/// Instantiates the FMU as Co-Simulation with the XML's GUID (panics with the log on failure).
pub fn instantiate(name: &str) -> Inst {
    workspace_fmu(MODEL_IDENTIFIER).instantiate(name)
}

/// Sets the variable `name` with the function of its base type.
pub fn set(inst: &mut Inst, name: &str, value: Value) -> Status {
    set_var(inst, model().var(name), value)
}

/// The enumeration item value of `item` in the declared type of variable `var`, from the
/// `<SimpleType>` of the model description.
pub fn enum_value(var: &str, item: &str) -> i32 {
    enum_value_of(model(), var, item)
}

/// The value of item `item` of the enumeration type of variable `var` of model `m` (any
/// workspace FMU's).
pub fn enum_value_of(m: &Model, var: &str, item: &str) -> i32 {
    let ty = m
        .var(var)
        .enum_type
        .as_deref()
        .unwrap_or_else(|| panic!("{var} is not an Enumeration"));
    let Some(SimpleTypeKind::Enumeration(e)) = m.md.simple_type(ty).map(|t| &t.kind) else {
        panic!("no enumeration <SimpleType> {ty} in modelDescription.xml");
    };
    e.items
        .iter()
        .find(|i| i.name == item)
        .map(|i| i.value)
        .unwrap_or_else(|| panic!("type {ty} has no item {item}"))
}

/// Error and fatal records of `logs`.
pub fn errors(logs: &[LogRecord]) -> Vec<&LogRecord> {
    logs.iter()
        .filter(|r| matches!(r.status, Status::Error | Status::Fatal))
        .collect()
}

/// Panics unless `status` is fmi2OK, showing `what` and the instance's log.
pub fn expect_ok(inst: &Inst, status: Status, what: &str) {
    assert_eq!(
        status,
        Status::Ok,
        "{what} returned {status}; log: {:?}",
        inst.logs()
    );
}

/// Instantiates, applies `settings` in the instantiated state, then SetupExperiment (no
/// tolerance, start 0, no stop time), Enter- and ExitInitializationMode; every call must return
/// fmi2OK.
pub fn initialized(name: &str, settings: &[(&str, Value)]) -> Inst {
    let mut inst = instantiate(name);
    for (n, v) in settings {
        let s = set(&mut inst, n, *v);
        expect_ok(&inst, s, &format!("set {n} = {v:?}"));
    }
    initialize(&mut inst, None);
    inst
}

/// SetupExperiment (`tolerance`, start 0, no stop time), Enter- and ExitInitializationMode on
/// an instance of any FMU; every call must return fmi2OK.
pub fn initialize(inst: &mut Inst, tolerance: Option<f64>) {
    let s = inst.setup_experiment(tolerance, 0.0, None);
    expect_ok(inst, s, "fmi2SetupExperiment");
    let s = inst.enter_initialization_mode();
    expect_ok(inst, s, "fmi2EnterInitializationMode");
    let s = inst.exit_initialization_mode();
    expect_ok(inst, s, "fmi2ExitInitializationMode");
}

/// `n` steps of size `h` from `t0`, communication points `t0 + i*h`.
pub fn uniform_steps(t0: f64, h: f64, n: usize) -> Vec<(f64, f64)> {
    (0..n).map(|i| (t0 + i as f64 * h, h)).collect()
}

/// Reads `names` now (Real with fmi2GetReal, Boolean as 0/1, Integer as f64).
pub fn read(inst: &Inst, names: &[&str]) -> Vec<f64> {
    let m = model();
    names
        .iter()
        .map(|n| {
            read_var(inst, m.var(n))
                .unwrap_or_else(|s| panic!("get {n} returned {s}; log: {:?}", inst.logs()))
        })
        .collect()
}

/// Reads variable `var` of any FMU now, with the getter of its base type (Boolean as 0/1,
/// Integer as f64).
pub fn read_var(inst: &Inst, var: &Var) -> Result<f64, Status> {
    let r = var.vr;
    match var.base {
        Base::Real => inst.get_real(&[r]).map(|v| v[0]),
        Base::Integer => inst.get_integer(&[r]).map(|v| f64::from(v[0])),
        Base::Boolean => inst.get_boolean(&[r]).map(|v| if v[0] { 1.0 } else { 0.0 }),
        Base::String => panic!("{} is a String", var.name),
    }
}

/// Sets variable `var` of any FMU with the function of `value`'s type.
pub fn set_var(inst: &mut Inst, var: &Var, value: Value) -> Status {
    let r = var.vr;
    match value {
        Value::Real(x) => inst.set_real(&[r], &[x]),
        Value::Int(i) => inst.set_integer(&[r], &[i]),
        Value::Bool(b) => inst.set_boolean(&[r], &[b]),
    }
}

/// Records `names` now and after every DoStep of `steps` (each must return fmi2OK).
pub fn fmu_trace(inst: &mut Inst, steps: &[(f64, f64)], names: &[&str]) -> Trace {
    let mut trace = Trace::new(names);
    trace.push(steps.first().map_or(0.0, |s| s.0), read(inst, names));
    for &(t, h) in steps {
        let s = inst.do_step(t, h, true);
        assert_eq!(
            s,
            Status::Ok,
            "fmi2DoStep({t}, {h}) returned {s}; log: {:?}",
            inst.logs()
        );
        trace.push(t + h, read(inst, names));
    }
    trace
}

/// The `<DefaultExperiment>` communication steps (start..stop by stepSize).
pub fn default_steps() -> Vec<(f64, f64)> {
    let (start, stop, step, _) = model().default_experiment();
    let n = ((stop - start) / step).round() as usize;
    uniform_steps(start, step, n)
}

/// Runs the default experiment (SetupExperiment with its tolerance, start and stop time) after
/// `settings`, recording `names` at every communication point; terminates the instance.
pub fn default_experiment(settings: &[(&str, Value)], names: &[&str]) -> Trace {
    let (start, stop, _, tol) = model().default_experiment();
    let mut inst = instantiate("default_experiment");
    for (n, v) in settings {
        let s = set(&mut inst, n, *v);
        expect_ok(&inst, s, &format!("set {n} = {v:?}"));
    }
    let s = inst.setup_experiment(Some(tol), start, Some(stop));
    expect_ok(&inst, s, "fmi2SetupExperiment");
    let s = inst.enter_initialization_mode();
    expect_ok(&inst, s, "fmi2EnterInitializationMode");
    let s = inst.exit_initialization_mode();
    expect_ok(&inst, s, "fmi2ExitInitializationMode");
    let trace = fmu_trace(&mut inst, &default_steps(), names);
    let s = inst.terminate();
    expect_ok(&inst, s, "fmi2Terminate");
    trace
}

/// Named columns sampled at communication points.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Column names.
    pub names: Vec<String>,
    /// Time of each row, s.
    pub times: Vec<f64>,
    /// One row per time, columns in `names` order.
    pub rows: Vec<Vec<f64>>,
}

impl Trace {
    /// An empty trace with columns `names`.
    pub fn new(names: &[&str]) -> Trace {
        Trace {
            names: names.iter().map(|s| s.to_string()).collect(),
            times: Vec::new(),
            rows: Vec::new(),
        }
    }

    /// Appends a row at time `t`.
    pub fn push(&mut self, t: f64, row: Vec<f64>) {
        self.times.push(t);
        self.rows.push(row);
    }

    /// The column `name`.
    pub fn col(&self, name: &str) -> Vec<f64> {
        let j = self
            .names
            .iter()
            .position(|n| n == name)
            .unwrap_or_else(|| panic!("trace has no column {name}"));
        self.rows.iter().map(|r| r[j]).collect()
    }

    /// The first value differing by more than `tol * max(1, |a|, |b|)` (NaN never equal), as a
    /// message; `None` if all agree. Shapes must match.
    pub fn first_difference(&self, other: &Trace, tol: f64) -> Option<String> {
        self.compare(other, |a, b| {
            (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
        })
    }

    /// The first value whose bits differ, as a message; `None` if bit-identical.
    pub fn first_bit_difference(&self, other: &Trace) -> Option<String> {
        self.compare(other, |a, b| a.to_bits() == b.to_bits())
    }

    fn compare(&self, other: &Trace, same: impl Fn(f64, f64) -> bool) -> Option<String> {
        if self.names != other.names || self.rows.len() != other.rows.len() {
            return Some(format!(
                "shapes differ: {:?} x {} vs {:?} x {}",
                self.names,
                self.rows.len(),
                other.names,
                other.rows.len()
            ));
        }
        for (i, (ra, rb)) in self.rows.iter().zip(&other.rows).enumerate() {
            for (j, (&a, &b)) in ra.iter().zip(rb).enumerate() {
                if !same(a, b) {
                    return Some(format!(
                        "{} differs at row {i} (t = {}): {a:e} vs {b:e} (diff {:e})",
                        self.names[j],
                        self.times[i],
                        a - b
                    ));
                }
            }
        }
        None
    }
}

/// Runs `call` on `inst` and panics unless it returns fmi2OK, showing `what` and the log.
pub fn ok(inst: &mut Inst, what: &str, call: impl FnOnce(&mut Inst) -> Status) {
    let s = call(inst);
    assert_eq!(s, Status::Ok, "{what} returned {s}; log: {:?}", inst.logs());
}
