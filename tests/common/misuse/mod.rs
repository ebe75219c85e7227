//! The machinery of the misuse catalogues (`tests/quarter_car_misuse.rs`, the quarter car's, and
//! `tests/every_fmu_misuse.rs`, every workspace FMU's): a [`Case`] names the FMI function, the
//! state the instance is brought into, the arguments, the expected status, what the single
//! error log line must say, and what must still work afterwards; [`run_case`] runs one on a
//! [`WorkspaceFmu`], [`run_all`] a category; the states, and which function each allows, are
//! the tests' one FMI 2.0 state table (`common::states`). The case builders that need nothing
//! but the model description are the submodules: [`calls`] (every function in every state,
//! NULL component and arguments), [`values`] (value references, variabilities, non-finite
//! values, declared bounds and enumerations), [`lifecycle`] (steps, debug logging,
//! instantiation, FMU states).
//!
//! Included by the two catalogues only (`#[path = "common/misuse/mod.rs"] mod misuse;`), so
//! that the other test binaries do not compile it.

#![allow(dead_code)]

pub mod calls;
pub mod lifecycle;
pub mod values;

use std::ffi::{CString, c_char, c_void};
use std::fmt::Write as _;

use crate::common::fmu::WorkspaceFmu;
use crate::common::logcap::Capture;
use crate::common::model::Var;
use crate::common::run::{Inst, Value, errors, read_var, set_var};
pub use crate::common::states::{CS_STATES, St};
use fmi2::fmi2CallbackFunctions;
use fmi2_importer::{Fmi2Functions, LogRecord, Status};
use model_description::schema::Causality;

/// Communication step used throughout, s.
pub const STEP: f64 = 1e-3;
/// Time of an instance in stepComplete / terminated (one step taken), s.
pub const T_SC: f64 = 1e-3;

/// One thing the error line must contain.
#[derive(Debug, Clone)]
pub enum M {
    /// A whole word (variable names: `r` must not match inside "error").
    Word(String),
    /// A case-insensitive substring.
    Text(String),
}

impl M {
    /// Whether the message `msg` contains it.
    pub fn found_in(&self, msg: &str) -> bool {
        match self {
            M::Text(t) => msg.to_lowercase().contains(&t.to_lowercase()),
            M::Word(w) => {
                let is_word = |c: char| c.is_alphanumeric() || c == '_';
                msg.match_indices(w.as_str()).any(|(i, _)| {
                    let before = msg[..i].chars().next_back();
                    let after = msg[i + w.len()..].chars().next();
                    !before.is_some_and(is_word) && !after.is_some_and(is_word)
                })
            }
        }
    }
}

/// Any of these alternatives.
pub type Group = Vec<M>;

pub fn word(w: &str) -> Group {
    vec![M::Word(w.to_string())]
}

pub fn text(t: &str) -> Group {
    vec![M::Text(t.to_string())]
}

/// The ways a number may be printed.
pub fn value(v: f64) -> Group {
    if v.is_nan() {
        return text("nan");
    }
    if v.is_infinite() {
        return text(if v > 0.0 { "inf" } else { "-inf" });
    }
    vec![
        M::Text(format!("{v}")),
        M::Text(format!("{v:?}")),
        M::Text(format!("{v:e}")),
        M::Text(format!("{v:E}")),
    ]
}

/// A call on a prepared instance: returns the function whose status it reports.
pub type Act = Box<dyn Fn(&mut Inst) -> (&'static str, Status)>;

/// What must work after the case.
#[derive(Debug, Clone)]
pub enum After {
    /// Nothing more.
    Nothing,
    /// The lifecycle continues from the case's state to a DoStep; `holds` (name, value) is
    /// checked as soon as reading is legal.
    Continue { holds: Option<(String, f64)> },
    /// The lifecycle continues from the given state (the case moved the instance there).
    ContinueFrom(St),
    /// fmi2GetReal and fmi2Terminate still work.
    Terminate,
    /// `Continue` if a Set function refused the value, else `Reset`.
    Auto { holds: Option<(String, f64)> },
}

/// Arguments of a raw fmi2Instantiate case.
pub struct InstArgs {
    /// `instanceName` (None: NULL).
    pub name: Option<String>,
    /// `fmuType`.
    pub fmu_type: i32,
    /// `fmuGUID` (None: NULL).
    pub guid: Option<String>,
    /// `fmuResourceLocation` (None: NULL).
    pub uri: Option<String>,
    /// The callbacks passed.
    pub callbacks: Callbacks,
}

#[derive(Debug, Clone, Copy)]
pub enum Callbacks {
    /// A logger that records (calloc/free).
    Capture,
    /// A NULL `functions` pointer.
    NullPointer,
    /// A struct whose logger is NULL.
    NullLogger,
}

pub enum Kind {
    /// A call on an instance brought into `state`.
    Instance { state: St, act: Act, after: After },
    /// A call with a NULL component (nothing can be logged).
    NullComponent(Box<dyn Fn(&Fmi2Functions) -> Status>),
    /// A raw fmi2Instantiate (Error = NULL returned, Ok = instance returned).
    Instantiate(InstArgs),
}

pub struct Case {
    /// The category (one `#[test]` each).
    pub category: &'static str,
    /// Functions allowed to report the outcome (the error line must name the one that did).
    pub funcs: Vec<&'static str>,
    /// Human-readable arguments.
    pub args: String,
    /// The status the standard prescribes.
    pub expect: Status,
    /// What the single error line must contain besides the function name.
    pub log: Vec<Group>,
    /// What to run.
    pub kind: Kind,
}

impl Case {
    /// One line: category, functions, arguments, state.
    pub fn describe(&self) -> String {
        let state = match &self.kind {
            Kind::Instance { state, .. } => format!("{state:?}"),
            Kind::NullComponent(_) => "no instance".into(),
            Kind::Instantiate(_) => "no instance".into(),
        };
        format!(
            "[{}] {}({}) in {state}",
            self.category,
            self.funcs.join("|"),
            self.args
        )
    }
}

/// The importer's status of a raw `fmi2Status`.
pub fn st_of(raw: i32) -> Status {
    Status::from_raw(raw)
}

/// Brings a fresh instance into `state`; every call must succeed silently.
pub fn bring(fmu: &'static WorkspaceFmu, state: St) -> Result<Inst, String> {
    let mut inst = fmu.instantiate("misuse");
    type Prep = Box<dyn Fn(&mut Inst) -> Status>;
    let steps: Vec<(&str, Prep)> = match state {
        St::EventMode | St::ContinuousTimeMode => {
            return Err(format!("{state:?} is no Co-Simulation state"));
        }
        St::Instantiated => vec![],
        St::InitializationMode => vec![
            (
                "fmi2SetupExperiment",
                Box::new(|i: &mut Inst| i.setup_experiment(None, 0.0, None)),
            ),
            (
                "fmi2EnterInitializationMode",
                Box::new(|i: &mut Inst| i.enter_initialization_mode()),
            ),
        ],
        St::StepComplete | St::Terminated => vec![
            (
                "fmi2SetupExperiment",
                Box::new(|i: &mut Inst| i.setup_experiment(None, 0.0, None)),
            ),
            (
                "fmi2EnterInitializationMode",
                Box::new(|i: &mut Inst| i.enter_initialization_mode()),
            ),
            (
                "fmi2ExitInitializationMode",
                Box::new(|i: &mut Inst| i.exit_initialization_mode()),
            ),
            (
                "fmi2DoStep",
                Box::new(|i: &mut Inst| i.do_step(0.0, STEP, true)),
            ),
        ],
    };
    for (name, f) in steps {
        let s = f(&mut inst);
        if s != Status::Ok {
            return Err(format!(
                "preparing {state:?}: {name} returned {s}: {:?}",
                inst.take_logs()
            ));
        }
    }
    if state == St::Terminated {
        let s = inst.terminate();
        if s != Status::Ok {
            return Err(format!(
                "preparing Terminated: fmi2Terminate returned {s}: {:?}",
                inst.take_logs()
            ));
        }
    }
    let logs = inst.take_logs();
    if !errors(&logs).is_empty() {
        return Err(format!("preparing {state:?} logged errors: {logs:?}"));
    }
    Ok(inst)
}

/// Checks the log of a case: exactly one error line naming `func` and every group.
pub fn check_log(case: &Case, func: &str, logs: &[LogRecord]) -> Result<(), String> {
    let errs = errors(logs);
    if case.expect == Status::Ok {
        return if errs.is_empty() {
            Ok(())
        } else {
            Err(format!("expected no error line, got {errs:?}"))
        };
    }
    if errs.len() != 1 {
        return Err(format!(
            "expected exactly one error log line, got {}: {errs:?}",
            errs.len()
        ));
    }
    let msg = &errs[0].message;
    if std::env::var_os("LUNAR_MISUSE_VERBOSE").is_some() {
        println!("{} => {msg}", case.describe());
    }
    if !msg.contains(func) {
        return Err(format!("the error line does not name {func}: {msg:?}"));
    }
    for g in &case.log {
        if !g.iter().any(|m| m.found_in(msg)) {
            return Err(format!("the error line {msg:?} lacks any of {g:?}"));
        }
    }
    Ok(())
}

/// A status-checked call in the follow-up of a case.
pub fn step_ok(
    inst: &mut Inst,
    what: &str,
    f: impl FnOnce(&mut Inst) -> Status,
) -> Result<(), String> {
    let s = f(inst);
    if s == Status::Ok {
        Ok(())
    } else {
        Err(format!(
            "afterwards {what} returned {s}: {:?}",
            inst.take_logs()
        ))
    }
}

/// Checks that variable `holds.0` of `fmu` reads `holds.1` (bit for bit).
pub fn check_holds(
    fmu: &WorkspaceFmu,
    inst: &Inst,
    holds: &Option<(String, f64)>,
) -> Result<(), String> {
    if let Some((name, want)) = holds {
        let got = read_var(inst, fmu.model.var(name))
            .map_err(|s| format!("afterwards reading {name} returned {s}"))?;
        if got.to_bits() != want.to_bits() {
            return Err(format!(
                "afterwards {name} = {got}, expected it to hold {want}"
            ));
        }
    }
    Ok(())
}

/// Continues the lifecycle from `state` to a successful DoStep.
pub fn continue_from(
    fmu: &WorkspaceFmu,
    inst: &mut Inst,
    state: St,
    holds: &Option<(String, f64)>,
) -> Result<(), String> {
    match state {
        St::EventMode | St::ContinuousTimeMode => {
            return Err(format!("{state:?} is no Co-Simulation state"));
        }
        St::Instantiated => {
            step_ok(inst, "fmi2SetupExperiment", |i| {
                i.setup_experiment(None, 0.0, None)
            })?;
            step_ok(inst, "fmi2EnterInitializationMode", |i| {
                i.enter_initialization_mode()
            })?;
            check_holds(fmu, inst, holds)?;
            step_ok(inst, "fmi2ExitInitializationMode", |i| {
                i.exit_initialization_mode()
            })?;
            step_ok(inst, "fmi2DoStep", |i| i.do_step(0.0, STEP, true))?;
        }
        St::InitializationMode => {
            check_holds(fmu, inst, holds)?;
            step_ok(inst, "fmi2ExitInitializationMode", |i| {
                i.exit_initialization_mode()
            })?;
            step_ok(inst, "fmi2DoStep", |i| i.do_step(0.0, STEP, true))?;
        }
        St::StepComplete => {
            check_holds(fmu, inst, holds)?;
            step_ok(inst, "fmi2DoStep", |i| i.do_step(T_SC, STEP, true))?;
        }
        St::Terminated => {
            check_holds(fmu, inst, holds)?;
            reset_and_run(fmu, inst)?;
        }
    }
    Ok(())
}

/// fmi2Reset, then the lifecycle from the start to a successful DoStep.
pub fn reset_and_run(fmu: &WorkspaceFmu, inst: &mut Inst) -> Result<(), String> {
    step_ok(inst, "fmi2Reset", |i| i.reset())?;
    continue_from(fmu, inst, St::Instantiated, &None)
}

/// Runs one case; `Err` describes the failure.
pub fn run_case(fmu: &'static WorkspaceFmu, case: &Case) -> Result<(), String> {
    match &case.kind {
        Kind::Instance { state, act, after } => {
            let mut inst = bring(fmu, *state)?;
            let (func, status) = act(&mut inst);
            let logs = inst.take_logs();
            if !case.funcs.contains(&func) {
                return Err(format!(
                    "reported by {func}, expected one of {:?} (status {status}, log {logs:?})",
                    case.funcs
                ));
            }
            if status != case.expect {
                return Err(format!(
                    "{func} returned {status}, expected {}; log {logs:?}",
                    case.expect
                ));
            }
            check_log(case, func, &logs)?;
            let set_refused = func.starts_with("fmi2Set")
                && !func.contains("FMUstate")
                && status == Status::Error;
            let result = match after {
                After::Nothing => Ok(()),
                After::Continue { holds } => continue_from(fmu, &mut inst, *state, holds),
                After::ContinueFrom(s) => continue_from(fmu, &mut inst, *s, &None),
                After::Terminate => {
                    let t = inst
                        .get_real(&[time_vr(fmu)])
                        .map_err(|s| format!("afterwards fmi2GetReal returned {s}"));
                    t.and_then(|_| step_ok(&mut inst, "fmi2Terminate", |i| i.terminate()))
                }
                After::Auto { holds } => {
                    if set_refused {
                        continue_from(fmu, &mut inst, *state, holds)
                    } else {
                        reset_and_run(fmu, &mut inst)
                    }
                }
            };
            result?;
            let late = errors(&inst.take_logs())
                .into_iter()
                .cloned()
                .collect::<Vec<_>>();
            if late.is_empty() {
                Ok(())
            } else {
                Err(format!("the follow-up logged errors: {late:?}"))
            }
        }
        Kind::NullComponent(call) => {
            let s = call(fmu.library.functions());
            if s == case.expect {
                Ok(())
            } else {
                Err(format!("returned {s}, expected {}", case.expect))
            }
        }
        Kind::Instantiate(args) => run_instantiate(fmu, case, args),
    }
}

/// The C string of `s` (None: no string).
pub fn cstr(s: &Option<String>) -> Option<CString> {
    s.as_ref()
        .map(|t| CString::new(t.as_str()).expect("no NUL in test strings"))
}

/// The pointer of `c` (None: NULL).
pub fn ptr(c: &Option<CString>) -> *const c_char {
    c.as_ref().map_or(std::ptr::null(), |c| c.as_ptr())
}

/// Runs a raw fmi2Instantiate case.
pub fn run_instantiate(
    fmu: &'static WorkspaceFmu,
    case: &Case,
    a: &InstArgs,
) -> Result<(), String> {
    let f = fmu.library.functions();
    let cap = Capture::default();
    let mut cbs: fmi2CallbackFunctions = cap.callbacks();
    if let Callbacks::NullLogger = a.callbacks {
        cbs.logger = None;
    }
    let cb_ptr: *const fmi2CallbackFunctions = match a.callbacks {
        Callbacks::NullPointer => std::ptr::null(),
        _ => &cbs,
    };
    let (name, g, uri) = (cstr(&a.name), cstr(&a.guid), cstr(&a.uri));
    // SAFETY: every pointer is NULL or valid for the call.
    let c =
        unsafe { (f.fmi2Instantiate)(ptr(&name), a.fmu_type, ptr(&g), ptr(&uri), cb_ptr, 0, 0) };
    let logs = cap.take();
    let got = if c.is_null() {
        Status::Error
    } else {
        Status::Ok
    };
    let verdict = instantiate_verdict(fmu, case, a, c, got, &logs, &cap);
    if !c.is_null() {
        // SAFETY: c is live and freed once.
        unsafe { (f.fmi2FreeInstance)(c) };
    }
    verdict
}

/// The verdict of a raw fmi2Instantiate: the status, the log, and a working instance or
/// library afterwards.
pub fn instantiate_verdict(
    fmu: &'static WorkspaceFmu,
    case: &Case,
    a: &InstArgs,
    c: *mut c_void,
    got: Status,
    logs: &[LogRecord],
    cap: &Capture,
) -> Result<(), String> {
    let f = fmu.library.functions();
    {
        if got != case.expect {
            return Err(format!(
                "fmi2Instantiate {}, expected {}; log {logs:?}",
                if c.is_null() {
                    "returned NULL"
                } else {
                    "returned an instance"
                },
                if case.expect == Status::Ok {
                    "an instance"
                } else {
                    "NULL"
                }
            ));
        }
        if matches!(a.callbacks, Callbacks::Capture) {
            check_log(case, "fmi2Instantiate", logs)?;
        }
        if !c.is_null() {
            // The instance works: a short lifecycle.
            // SAFETY: c is a live instance; plain arguments.
            let statuses = unsafe {
                [
                    (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
                    (f.fmi2EnterInitializationMode)(c),
                    (f.fmi2ExitInitializationMode)(c),
                    (f.fmi2DoStep)(c, 0.0, STEP, 1),
                    (f.fmi2DoStep)(c, 5.0, STEP, 1),
                ]
            };
            let want = [0, 0, 0, 0, 3];
            if statuses != want {
                return Err(format!(
                    "lifecycle after instantiate gave {statuses:?}, expected {want:?}: {:?}",
                    cap.take()
                ));
            }
            if let Callbacks::Capture = a.callbacks {
                let e = cap.take();
                if errors(&e).len() != 1 {
                    return Err(format!("the refused DoStep must log one error line: {e:?}"));
                }
            }
        } else {
            // The library is still fine for a normal instance.
            let mut inst = fmu.instantiate("after_refused_instantiate");
            continue_from(fmu, &mut inst, St::Instantiated, &None)?;
        }
        Ok(())
    }
}

/// Runs every case of `cases`, panicking with all failures and the count.
pub fn run_all(fmu: &'static WorkspaceFmu, label: &str, cases: Vec<Case>) {
    assert!(!cases.is_empty(), "{} {label}: no cases", fmu.id);
    let mut failures = String::new();
    let mut n_fail = 0;
    for case in &cases {
        if let Err(e) = run_case(fmu, case) {
            n_fail += 1;
            let _ = writeln!(failures, "- {}: {e}", case.describe());
        }
    }
    println!(
        "misuse catalogue {} {label}: {} cases, {n_fail} failed",
        fmu.id,
        cases.len()
    );
    assert!(
        n_fail == 0,
        "{} {label}: {n_fail} of {} cases failed:\n{failures}",
        fmu.id,
        cases.len()
    );
}

/// One row of the table: every column is an argument.
#[allow(clippy::too_many_arguments)]
pub fn inst_case(
    category: &'static str,
    func: &'static str,
    state: St,
    args: impl Into<String>,
    expect: Status,
    log: Vec<Group>,
    after: After,
    act: Act,
) -> Case {
    Case {
        category,
        funcs: vec![func],
        args: args.into(),
        expect,
        log,
        kind: Kind::Instance { state, act, after },
    }
}

/// The lifecycle continues to a DoStep, nothing held.
pub fn cont() -> After {
    After::Continue { holds: None }
}

/// The value reference of the independent variable (`time`), else of the first Real variable.
pub fn time_vr(fmu: &WorkspaceFmu) -> u32 {
    let m = &fmu.model;
    m.vars
        .iter()
        .find(|v| v.causality == Causality::Independent)
        .or_else(|| {
            m.vars
                .iter()
                .find(|v| v.base == crate::common::model::Base::Real)
        })
        .map_or(0, |v| v.vr)
}

/// The fmi2Set function of `value`'s type.
pub fn set_function(value: Value) -> &'static str {
    match value {
        Value::Real(_) => "fmi2SetReal",
        Value::Int(_) => "fmi2SetInteger",
        Value::Bool(_) => "fmi2SetBoolean",
    }
}

/// Sets `var = value` (the act of a setter case).
pub fn setter(var: &Var, value: Value) -> (&'static str, Act) {
    let var = var.clone();
    let func = set_function(value);
    (
        func,
        Box::new(move |i: &mut Inst| (func, set_var(i, &var, value))),
    )
}

/// Sets `var = value` in `state`, then runs the lifecycle on to the first DoStep; reports the
/// first call that does not return fmi2OK (or the DoStep's fmi2OK).
pub fn staged(state: St, var: &Var, value: Value) -> Act {
    let var = var.clone();
    Box::new(move |i: &mut Inst| {
        let s = set_var(i, &var, value);
        if s != Status::Ok {
            return (set_function(value), s);
        }
        let mut t = 0.0;
        if state == St::Instantiated {
            let s = i.setup_experiment(None, 0.0, None);
            if s != Status::Ok {
                return ("fmi2SetupExperiment", s);
            }
            let s = i.enter_initialization_mode();
            if s != Status::Ok {
                return ("fmi2EnterInitializationMode", s);
            }
        }
        if matches!(state, St::Instantiated | St::InitializationMode) {
            let s = i.exit_initialization_mode();
            if s != Status::Ok {
                return ("fmi2ExitInitializationMode", s);
            }
        } else {
            t = T_SC;
        }
        ("fmi2DoStep", i.do_step(t, STEP, true))
    })
}

/// A value refused by a set function or a range check at initialisation (or, for an input or
/// in stepComplete, by the next fmi2DoStep), set in `state` and staged to a DoStep; afterwards
/// the lifecycle continues (the variable keeps its start value) or, if the refusal came later,
/// the instance is reset and run.
pub fn range_case(category: &'static str, state: St, v: &Var, val: Value, log: Vec<Group>) -> Case {
    let mut funcs = vec![
        set_function(val),
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
    ];
    if v.causality == Causality::Input || state == St::StepComplete {
        funcs.push("fmi2DoStep");
    }
    Case {
        category,
        funcs,
        args: format!("{} = {val:?}", v.name),
        expect: Status::Error,
        log,
        kind: Kind::Instance {
            state,
            act: staged(state, v, val),
            after: After::Auto {
                holds: Some((v.name.clone(), v.start_f64().expect("start"))),
            },
        },
    }
}

/// Flips bits of byte `at` of a copy of `b`.
pub fn flip(b: &[u8], at: usize) -> Vec<u8> {
    let mut v = b.to_vec();
    v[at] ^= 0x5A;
    v
}

/// The time of an instance brought into `s`.
pub fn state_time(s: St) -> f64 {
    match s {
        St::Instantiated | St::InitializationMode => 0.0,
        St::StepComplete | St::Terminated => T_SC,
        St::EventMode | St::ContinuousTimeMode => panic!("{s:?} is no Co-Simulation state"),
    }
}

/// The arguments of a raw fmi2Instantiate case.
pub fn inst_args(
    name: Option<&str>,
    fmu_type: i32,
    guid: Option<&str>,
    uri: Option<String>,
    callbacks: Callbacks,
) -> InstArgs {
    InstArgs {
        name: name.map(str::to_string),
        fmu_type,
        guid: guid.map(str::to_string),
        uri,
        callbacks,
    }
}
