//! Case builders of the calls themselves, from the model description alone: every function in
//! every state ([`forbidden_call_cases`], [`allowed_call_cases`]), a NULL component
//! ([`null_component_cases`]) and NULL arguments ([`null_argument_cases`]).

use std::ffi::{c_char, c_void};

use super::*;
use crate::common::model::{Base, Var};
use crate::common::states;
use fmi2::fmi2FMUstate;
use fmi2_importer::Fmi2Functions;
use model_description::schema::Variability;

/// A variable of one base type for calls that need one, with the value to set it to.
#[derive(Debug, Clone, Copy)]
pub struct Pick {
    /// Its value reference (0 if the model has no such variable: only for calls refused before
    /// the value reference is looked at).
    pub vr: u32,
    /// Its start value (0 if none).
    pub start: f64,
    /// Whether the model has such a variable.
    pub found: bool,
}

impl Pick {
    fn of(v: Option<&Var>) -> Pick {
        v.map_or(
            Pick {
                vr: 0,
                start: 0.0,
                found: false,
            },
            |v| Pick {
                vr: v.vr,
                start: v.start_f64().unwrap_or(0.0),
                found: true,
            },
        )
    }
}

/// The variables the calls of the catalogue use, chosen from the model description in
/// `<ModelVariables>` order.
#[derive(Debug, Clone, Copy)]
pub struct Picks {
    /// The first continuous Real output (else the independent variable): read, and the unknown of
    /// output and directional derivatives.
    pub real_out: u32,
    /// The first continuous Real input, if any: the known of directional derivatives and the
    /// input of input derivatives.
    pub real_input: Option<u32>,
    /// A Real parameter or input (settable before initialisation).
    pub real_settable: Pick,
    /// An Integer or Enumeration variable.
    pub integer: Pick,
    /// An Integer or Enumeration parameter or input.
    pub integer_settable: Pick,
    /// A Boolean variable.
    pub boolean: Pick,
    /// A Boolean parameter or input.
    pub boolean_settable: Pick,
}

impl Picks {
    /// The picks of `fmu`'s model description.
    pub fn of(fmu: &WorkspaceFmu) -> Picks {
        let m = &fmu.model;
        let first = |pred: &dyn Fn(&Var) -> bool| m.vars.iter().find(|v| pred(v));
        let continuous = |v: &Var| v.base == Base::Real && v.variability == Variability::Continuous;
        let real_out = first(&|v| continuous(v) && v.causality == Causality::Output)
            .map_or_else(|| time_vr(fmu), |v| v.vr);
        let real_input = first(&|v| continuous(v) && v.causality == Causality::Input).map(|v| v.vr);
        Picks {
            real_out,
            real_input,
            real_settable: Pick::of(first(&|v| v.base == Base::Real && v.is_settable_kind())),
            integer: Pick::of(first(&|v| v.base == Base::Integer)),
            integer_settable: Pick::of(first(&|v| v.base == Base::Integer && v.is_settable_kind())),
            boolean: Pick::of(first(&|v| v.base == Base::Boolean)),
            boolean_settable: Pick::of(first(&|v| v.base == Base::Boolean && v.is_settable_kind())),
        }
    }
}

/// A call with ordinary valid arguments of FMI function `func` on an instance of `fmu` at time
/// `t`: the variables are the [`Picks`] of its model description (each setter sets its
/// variable to its start value).
pub fn valid_call(fmu: &'static WorkspaceFmu, func: &'static str, t: f64) -> Act {
    let f = fmu.library.functions();
    let p = Picks::of(fmu);
    let (y1, v) = (p.real_out, p.real_input.unwrap_or(0));
    let n_known = usize::from(p.real_input.is_some());
    let (get_int, get_bool) = (p.integer.vr, p.boolean.vr);
    let (set_real, x_real) = (p.real_settable.vr, p.real_settable.start);
    let (set_int, x_int) = (p.integer_settable.vr, p.integer_settable.start as i32);
    let (set_bool, x_bool) = (p.boolean_settable.vr, p.boolean_settable.start as i32);
    macro_rules! raw {
        ($body:expr) => {
            Box::new(move |i: &mut Inst| {
                let c = i.raw();
                // SAFETY: c is a live instance, all arrays are local and sized for the call.
                (func, st_of(unsafe { $body(c) }))
            })
        };
    }
    match func {
        "fmi2SetupExperiment" => raw!(|c| (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0)),
        "fmi2EnterInitializationMode" => raw!(|c| (f.fmi2EnterInitializationMode)(c)),
        "fmi2ExitInitializationMode" => raw!(|c| (f.fmi2ExitInitializationMode)(c)),
        "fmi2Terminate" => raw!(|c| (f.fmi2Terminate)(c)),
        "fmi2DoStep" => raw!(|c| (f.fmi2DoStep)(c, t, STEP, 1)),
        "fmi2CancelStep" => raw!(|c| (f.fmi2CancelStep)(c)),
        "fmi2GetReal" => raw!(|c| {
            let mut x = [0.0];
            (f.fmi2GetReal)(c, [y1].as_ptr(), 1, x.as_mut_ptr())
        }),
        "fmi2GetInteger" => raw!(|c| {
            let mut x = [0];
            (f.fmi2GetInteger)(c, [get_int].as_ptr(), 1, x.as_mut_ptr())
        }),
        "fmi2GetBoolean" => raw!(|c| {
            let mut x = [0];
            (f.fmi2GetBoolean)(c, [get_bool].as_ptr(), 1, x.as_mut_ptr())
        }),
        "fmi2GetString" => raw!(|c| {
            let mut x = [std::ptr::null::<c_char>()];
            (f.fmi2GetString)(c, [0u32].as_ptr(), 1, x.as_mut_ptr())
        }),
        "fmi2SetReal" => raw!(|c| (f.fmi2SetReal)(c, [set_real].as_ptr(), 1, [x_real].as_ptr())),
        "fmi2SetInteger" => {
            raw!(|c| (f.fmi2SetInteger)(c, [set_int].as_ptr(), 1, [x_int].as_ptr()))
        }
        "fmi2SetBoolean" => {
            raw!(|c| (f.fmi2SetBoolean)(c, [set_bool].as_ptr(), 1, [x_bool].as_ptr()))
        }
        "fmi2SetString" => raw!(|c| {
            let s = c"x";
            (f.fmi2SetString)(c, [0u32].as_ptr(), 1, [s.as_ptr()].as_ptr())
        }),
        "fmi2SetRealInputDerivatives" => {
            raw!(|c| (f.fmi2SetRealInputDerivatives)(
                c,
                [v].as_ptr(),
                1,
                [1].as_ptr(),
                [0.0].as_ptr()
            ))
        }
        "fmi2GetRealOutputDerivatives" => raw!(|c| {
            let mut x = [0.0];
            (f.fmi2GetRealOutputDerivatives)(c, [y1].as_ptr(), 1, [1].as_ptr(), x.as_mut_ptr())
        }),
        "fmi2GetDirectionalDerivative" => raw!(|c| {
            let mut x = [0.0];
            (f.fmi2GetDirectionalDerivative)(
                c,
                [y1].as_ptr(),
                1,
                [v].as_ptr(),
                n_known,
                [1.0].as_ptr(),
                x.as_mut_ptr(),
            )
        }),
        "fmi2GetStatus" => raw!(|c| {
            let mut x = 0;
            (f.fmi2GetStatus)(c, 0, &mut x)
        }),
        "fmi2GetRealStatus" => raw!(|c| {
            let mut x = 0.0;
            (f.fmi2GetRealStatus)(c, 2, &mut x)
        }),
        "fmi2GetIntegerStatus" => raw!(|c| {
            let mut x = 0;
            (f.fmi2GetIntegerStatus)(c, 0, &mut x)
        }),
        "fmi2GetBooleanStatus" => raw!(|c| {
            let mut x = 0;
            (f.fmi2GetBooleanStatus)(c, 3, &mut x)
        }),
        "fmi2GetStringStatus" => raw!(|c| {
            let mut x = std::ptr::null::<c_char>();
            (f.fmi2GetStringStatus)(c, 1, &mut x)
        }),
        other => panic!("no valid call for {other}"),
    }
}

/// The functions of the "state_machine" category: every function of a Co-Simulation instance
/// but fmi2Reset, fmi2FreeInstance, the FMU-state functions and fmi2SetDebugLogging (allowed in
/// every state: categories of their own) and fmi2CancelStep (allowed in stepInProgress only,
/// which a synchronous step never leaves the instance in: refused in every state, below).
pub const STATE_MACHINE_FUNCTIONS: [&str; 21] = [
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2DoStep",
    "fmi2Terminate",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2SetRealInputDerivatives",
    "fmi2GetDirectionalDerivative",
    "fmi2GetRealOutputDerivatives",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every function of [`STATE_MACHINE_FUNCTIONS`] called in every reachable state the FMI 2.0
/// state table (`common::states`) forbids: fmi2Error with "fmi2X: Illegal call sequence.", and
/// the instance goes on.
pub fn forbidden_call_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let table: Vec<(&'static str, Vec<St>)> = STATE_MACHINE_FUNCTIONS
        .iter()
        .map(|&func| (func, states::forbidden_among(func, &CS_STATES)))
        .collect();
    let mut cases = Vec::new();
    for (func, in_states) in table {
        for s in in_states {
            cases.push(inst_case(
                "state_machine",
                func,
                s,
                "valid arguments",
                Status::Error,
                vec![text(&format!("{func}: Illegal call sequence."))],
                cont(),
                valid_call(fmu, func, state_time(s)),
            ));
        }
    }
    cases
}

/// Every function of [`STATE_MACHINE_FUNCTIONS`] called in the reachable states the FMI 2.0
/// state table (`common::states`) allows it in, with valid arguments: fmi2OK where the model
/// description declares the capability and the model has a variable to call it with, fmi2Error
/// with one line naming the function where it declares the capability absent
/// (`canInterpolateInputs`, `maxOutputDerivativeOrder`, `providesDirectionalDerivative`,
/// asynchronous steps and their status); and the instance goes on. fmi2CancelStep is refused
/// in every state (no asynchronous steps). fmi2Reset, the FMU-state functions and
/// fmi2SetDebugLogging have categories of their own.
pub fn allowed_call_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    use St::*;
    let cs = fmu.model.md.co_simulation.as_ref().expect("<CoSimulation>");
    assert!(
        !cs.can_run_asynchronuously(),
        "{}: canRunAsynchronuously is declared: the catalogue knows synchronous steps only",
        fmu.id
    );
    let p = Picks::of(fmu);
    let ok_if = |declared: bool| if declared { Status::Ok } else { Status::Error };
    let inputs = p.real_input.is_some();
    let derivatives = ok_if(cs.can_interpolate_inputs() && inputs);
    let output_derivatives = ok_if(cs.max_output_derivative_order() >= 1);
    let directional = ok_if(cs.provides_directional_derivative());
    // (function, the states the table allows it in, expected status, what must work afterwards).
    let row = |func: &'static str, expect: Status, after: After| {
        (func, states::allowed_among(func, &CS_STATES), expect, after)
    };
    let mut table: Vec<(&'static str, Vec<St>, Status, After)> = vec![
        row(
            "fmi2SetupExperiment",
            Status::Ok,
            After::ContinueFrom(Instantiated),
        ),
        row(
            "fmi2EnterInitializationMode",
            Status::Ok,
            After::ContinueFrom(InitializationMode),
        ),
        row("fmi2DoStep", Status::Ok, After::Terminate),
        row("fmi2Terminate", Status::Ok, After::ContinueFrom(Terminated)),
        row("fmi2GetReal", Status::Ok, cont()),
        row("fmi2SetRealInputDerivatives", derivatives, cont()),
        row("fmi2GetRealOutputDerivatives", output_derivatives, cont()),
        row("fmi2GetDirectionalDerivative", directional, cont()),
        // No asynchronous steps: fmi2DoStepStatus and fmi2PendingStatus are undefined, and FMI
        // 2.0 defines no Integer status.
        row("fmi2GetStatus", Status::Error, cont()),
        row("fmi2GetRealStatus", Status::Ok, cont()),
        row("fmi2GetIntegerStatus", Status::Error, cont()),
        row("fmi2GetBooleanStatus", Status::Ok, cont()),
        row("fmi2GetStringStatus", Status::Error, cont()),
        // Allowed in stepInProgress only, never reached: refused everywhere.
        ("fmi2CancelStep", CS_STATES.to_vec(), Status::Error, cont()),
    ];
    if p.integer.found {
        table.push(row("fmi2GetInteger", Status::Ok, cont()));
    }
    if p.boolean.found {
        table.push(row("fmi2GetBoolean", Status::Ok, cont()));
    }
    // The setters with a parameter before the run; in stepComplete only inputs and tunable
    // parameters may be set (below, variable by variable).
    for (func, pick) in [
        ("fmi2SetReal", p.real_settable),
        ("fmi2SetInteger", p.integer_settable),
        ("fmi2SetBoolean", p.boolean_settable),
    ] {
        if pick.found {
            let before_the_run = states::allowed_among(func, &[Instantiated, InitializationMode]);
            table.push((func, before_the_run, Status::Ok, cont()));
        }
    }
    let mut cases = Vec::new();
    for (func, in_states, expect, after) in table {
        for s in in_states {
            cases.push(inst_case(
                "state_machine",
                func,
                s,
                format!("valid arguments (allowed in {s:?})"),
                expect,
                vec![],
                after.clone(),
                valid_call(fmu, func, state_time(s)),
            ));
        }
    }
    // fmi2ExitInitializationMode, then the first step from the start time.
    assert!(states::allowed(
        "fmi2ExitInitializationMode",
        InitializationMode
    ));
    cases.push(inst_case(
        "state_machine",
        "fmi2ExitInitializationMode",
        InitializationMode,
        "valid arguments (allowed in InitializationMode), then fmi2DoStep",
        Status::Ok,
        vec![],
        cont_from_step_complete(),
        Box::new(|i: &mut Inst| {
            let s = i.exit_initialization_mode();
            if s != Status::Ok {
                return ("fmi2ExitInitializationMode", s);
            }
            match i.do_step(0.0, STEP, true) {
                Status::Ok => ("fmi2ExitInitializationMode", s),
                other => ("fmi2DoStep", other),
            }
        }),
    ));
    // Inputs and tunable parameters may be set during the run (to their start values).
    for v in fmu.model.filter(|v| {
        v.causality == Causality::Input
            || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
    }) {
        let Some(x) = v.start_f64() else { continue };
        let value = match v.base {
            Base::Real => Value::Real(x),
            Base::Integer => Value::Int(x as i32),
            Base::Boolean => Value::Bool(x != 0.0),
            Base::String => continue,
        };
        let (func, act) = setter(v, value);
        assert!(states::allowed(func, StepComplete));
        cases.push(inst_case(
            "state_machine",
            func,
            StepComplete,
            format!(
                "{:?} {} = {value:?} (allowed in StepComplete)",
                v.causality, v.name
            ),
            Status::Ok,
            vec![],
            cont(),
            act,
        ));
    }
    cases
}

/// After a case that left the instance in stepComplete at `T_SC`: the lifecycle continues.
fn cont_from_step_complete() -> After {
    After::ContinueFrom(St::StepComplete)
}

/// Every function with a NULL component (fmi2Error, nothing to log to), and
/// fmi2FreeInstance(NULL), a no-op.
pub fn null_component_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let p = Picks::of(fmu);
    let (y1, v) = (p.real_out, p.real_input.unwrap_or(0));
    type Call = Box<dyn Fn(&Fmi2Functions) -> Status>;
    let n = std::ptr::null_mut::<c_void>();
    macro_rules! nc {
        ($name:literal, $body:expr) => {
            (
                $name,
                Box::new(move |f: &Fmi2Functions| {
                    // SAFETY: NULL component, every other pointer valid: the FMU must refuse.
                    st_of(unsafe { $body(f) })
                }) as Call,
            )
        };
    }
    let calls: Vec<(&'static str, Call)> = vec![
        nc!("fmi2SetDebugLogging", |f: &Fmi2Functions| (f
            .fmi2SetDebugLogging)(
            n,
            1,
            0,
            std::ptr::null()
        )),
        nc!("fmi2SetupExperiment", |f: &Fmi2Functions| (f
            .fmi2SetupExperiment)(
            n, 0, 0.0, 0.0, 0, 0.0
        )),
        nc!("fmi2EnterInitializationMode", |f: &Fmi2Functions| (f
            .fmi2EnterInitializationMode)(
            n
        )),
        nc!("fmi2ExitInitializationMode", |f: &Fmi2Functions| (f
            .fmi2ExitInitializationMode)(
            n
        )),
        nc!("fmi2Terminate", |f: &Fmi2Functions| (f.fmi2Terminate)(n)),
        nc!("fmi2Reset", |f: &Fmi2Functions| (f.fmi2Reset)(n)),
        nc!("fmi2GetReal", |f: &Fmi2Functions| (f.fmi2GetReal)(
            n,
            [y1].as_ptr(),
            1,
            [0.0].as_mut_ptr()
        )),
        nc!("fmi2GetInteger", |f: &Fmi2Functions| (f.fmi2GetInteger)(
            n,
            [0].as_ptr(),
            1,
            [0].as_mut_ptr()
        )),
        nc!("fmi2GetBoolean", |f: &Fmi2Functions| (f.fmi2GetBoolean)(
            n,
            [0].as_ptr(),
            1,
            [0].as_mut_ptr()
        )),
        nc!("fmi2GetString", |f: &Fmi2Functions| (f.fmi2GetString)(
            n,
            [0].as_ptr(),
            1,
            [std::ptr::null()].as_mut_ptr()
        )),
        nc!("fmi2SetReal", |f: &Fmi2Functions| (f.fmi2SetReal)(
            n,
            [v].as_ptr(),
            1,
            [1.0].as_ptr()
        )),
        nc!("fmi2SetInteger", |f: &Fmi2Functions| (f.fmi2SetInteger)(
            n,
            [0].as_ptr(),
            1,
            [1].as_ptr()
        )),
        nc!("fmi2SetBoolean", |f: &Fmi2Functions| (f.fmi2SetBoolean)(
            n,
            [0].as_ptr(),
            1,
            [1].as_ptr()
        )),
        nc!("fmi2SetString", |f: &Fmi2Functions| (f.fmi2SetString)(
            n,
            [0].as_ptr(),
            1,
            [c"x".as_ptr()].as_ptr()
        )),
        nc!("fmi2GetFMUstate", |f: &Fmi2Functions| {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            (f.fmi2GetFMUstate)(n, &mut s)
        }),
        nc!("fmi2SetFMUstate", |f: &Fmi2Functions| (f.fmi2SetFMUstate)(
            n,
            std::ptr::null_mut()
        )),
        nc!("fmi2FreeFMUstate", |f: &Fmi2Functions| {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            (f.fmi2FreeFMUstate)(n, &mut s)
        }),
        nc!("fmi2SerializedFMUstateSize", |f: &Fmi2Functions| {
            let mut k = 0usize;
            (f.fmi2SerializedFMUstateSize)(n, std::ptr::null_mut(), &mut k)
        }),
        nc!("fmi2SerializeFMUstate", |f: &Fmi2Functions| {
            let mut b = [0 as c_char; 16];
            (f.fmi2SerializeFMUstate)(n, std::ptr::null_mut(), b.as_mut_ptr(), 16)
        }),
        nc!("fmi2DeSerializeFMUstate", |f: &Fmi2Functions| {
            let b = [0 as c_char; 16];
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            (f.fmi2DeSerializeFMUstate)(n, b.as_ptr(), 16, &mut s)
        }),
        nc!("fmi2GetDirectionalDerivative", |f: &Fmi2Functions| {
            (f.fmi2GetDirectionalDerivative)(
                n,
                [y1].as_ptr(),
                1,
                [v].as_ptr(),
                1,
                [1.0].as_ptr(),
                [0.0].as_mut_ptr(),
            )
        }),
        nc!("fmi2SetRealInputDerivatives", |f: &Fmi2Functions| {
            (f.fmi2SetRealInputDerivatives)(n, [v].as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
        }),
        nc!("fmi2GetRealOutputDerivatives", |f: &Fmi2Functions| {
            (f.fmi2GetRealOutputDerivatives)(n, [y1].as_ptr(), 1, [1].as_ptr(), [0.0].as_mut_ptr())
        }),
        nc!("fmi2DoStep", |f: &Fmi2Functions| (f.fmi2DoStep)(
            n, 0.0, STEP, 1
        )),
        nc!("fmi2CancelStep", |f: &Fmi2Functions| (f.fmi2CancelStep)(n)),
        nc!("fmi2GetStatus", |f: &Fmi2Functions| (f.fmi2GetStatus)(
            n, 0, &mut 0
        )),
        nc!("fmi2GetRealStatus", |f: &Fmi2Functions| (f
            .fmi2GetRealStatus)(
            n, 2, &mut 0.0
        )),
        nc!("fmi2GetIntegerStatus", |f: &Fmi2Functions| (f
            .fmi2GetIntegerStatus)(
            n, 0, &mut 0
        )),
        nc!("fmi2GetBooleanStatus", |f: &Fmi2Functions| (f
            .fmi2GetBooleanStatus)(
            n, 3, &mut 0
        )),
        nc!("fmi2GetStringStatus", |f: &Fmi2Functions| (f
            .fmi2GetStringStatus)(
            n,
            1,
            &mut std::ptr::null()
        )),
    ];
    let mut cases: Vec<Case> = calls
        .into_iter()
        .map(|(func, call)| Case {
            category: "null_component",
            funcs: vec![func],
            args: "c = NULL".into(),
            expect: Status::Error,
            log: vec![],
            kind: Kind::NullComponent(call),
        })
        .collect();
    cases.push(Case {
        category: "null_component",
        funcs: vec!["fmi2FreeInstance"],
        args: "c = NULL (a no-op)".into(),
        expect: Status::Ok,
        log: vec![],
        kind: Kind::NullComponent(Box::new(|f: &Fmi2Functions| {
            // SAFETY: fmi2FreeInstance(NULL) must be a no-op.
            unsafe { (f.fmi2FreeInstance)(std::ptr::null_mut()) };
            Status::Ok
        })),
    });
    cases
}

/// NULL arrays, pointers and strings with nvr > 0, and nvr = 0 with NULL arrays (legal): the
/// NULL is refused before anything else is looked at, so the variables are the [`Picks`].
pub fn null_argument_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let f = fmu.library.functions();
    let p = Picks::of(fmu);
    let (y1, v) = (p.real_out, p.real_settable.vr);
    let (seed, in_contact) = (p.integer_settable.vr, p.boolean_settable.vr);
    let nul = || text("null");
    // A NULL FMUstate may be reported as NULL or as "not a state of this instance".
    let nul_or_state = || vec![M::Text("null".into()), M::Word("FMUstate".into())];
    let mut cases = Vec::new();
    macro_rules! add {
        ($func:literal, $state:expr, $args:literal, $expect:expr, $log:expr, $body:expr) => {
            cases.push(inst_case(
                "null_arguments",
                $func,
                $state,
                $args,
                $expect,
                $log,
                cont(),
                Box::new(move |i: &mut Inst| {
                    let c = i.raw();
                    // SAFETY: live instance; the NULL pointers are the point of the case, every
                    // non-NULL pointer is valid.
                    ($func, st_of(unsafe { $body(c) }))
                }),
            ))
        };
    }
    use St::StepComplete as S;
    let null_f = std::ptr::null_mut::<f64>();
    let null_i = std::ptr::null_mut::<i32>();
    let null_vr = std::ptr::null::<u32>();
    add!(
        "fmi2GetReal",
        S,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2GetReal)(c, null_vr, 1, [0.0].as_mut_ptr())
    );
    add!(
        "fmi2GetReal",
        S,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2GetReal)(c, [y1].as_ptr(), 1, null_f)
    );
    add!(
        "fmi2GetInteger",
        S,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2GetInteger)(c, null_vr, 1, [0].as_mut_ptr())
    );
    add!(
        "fmi2GetInteger",
        S,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2GetInteger)(c, [seed].as_ptr(), 1, null_i)
    );
    add!(
        "fmi2GetBoolean",
        S,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2GetBoolean)(c, null_vr, 1, [0].as_mut_ptr())
    );
    add!(
        "fmi2GetBoolean",
        S,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2GetBoolean)(c, [in_contact].as_ptr(), 1, null_i)
    );
    add!(
        "fmi2GetString",
        S,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![],
        |c| (f.fmi2GetString)(c, null_vr, 1, [std::ptr::null()].as_mut_ptr())
    );
    add!(
        "fmi2GetString",
        S,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![],
        |c| (f.fmi2GetString)(c, [0].as_ptr(), 1, std::ptr::null_mut())
    );
    add!(
        "fmi2SetReal",
        S,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetReal)(c, null_vr, 1, [1.0].as_ptr())
    );
    add!(
        "fmi2SetReal",
        S,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetReal)(c, [v].as_ptr(), 1, null_f)
    );
    add!(
        "fmi2SetInteger",
        St::Instantiated,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetInteger)(c, null_vr, 1, [1].as_ptr())
    );
    add!(
        "fmi2SetInteger",
        St::Instantiated,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetInteger)(c, [seed].as_ptr(), 1, null_i)
    );
    add!(
        "fmi2SetBoolean",
        S,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetBoolean)(c, null_vr, 1, [1].as_ptr())
    );
    add!(
        "fmi2SetBoolean",
        S,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetBoolean)(c, [in_contact].as_ptr(), 1, null_i)
    );
    add!(
        "fmi2SetString",
        S,
        "vr = NULL, nvr = 1",
        Status::Error,
        vec![],
        |c| (f.fmi2SetString)(c, null_vr, 1, [c"x".as_ptr()].as_ptr())
    );
    add!(
        "fmi2SetString",
        S,
        "value = NULL, nvr = 1",
        Status::Error,
        vec![],
        |c| (f.fmi2SetString)(c, [0].as_ptr(), 1, std::ptr::null())
    );
    add!(
        "fmi2SetString",
        S,
        "value[0] = NULL string",
        Status::Error,
        vec![],
        |c| (f.fmi2SetString)(c, [0].as_ptr(), 1, [std::ptr::null()].as_ptr())
    );
    // nvr = 0 with NULL arrays is a legal no-op.
    add!(
        "fmi2GetReal",
        S,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2GetReal)(c, null_vr, 0, null_f)
    );
    add!(
        "fmi2GetInteger",
        S,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2GetInteger)(c, null_vr, 0, null_i)
    );
    add!(
        "fmi2GetBoolean",
        S,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2GetBoolean)(c, null_vr, 0, null_i)
    );
    add!(
        "fmi2GetString",
        S,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2GetString)(c, null_vr, 0, std::ptr::null_mut())
    );
    add!(
        "fmi2SetReal",
        S,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2SetReal)(c, null_vr, 0, null_f)
    );
    add!(
        "fmi2SetInteger",
        St::Instantiated,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2SetInteger)(c, null_vr, 0, null_i)
    );
    add!(
        "fmi2SetBoolean",
        S,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2SetBoolean)(c, null_vr, 0, null_i)
    );
    add!(
        "fmi2SetString",
        S,
        "nvr = 0, NULL arrays",
        Status::Ok,
        vec![],
        |c| (f.fmi2SetString)(c, null_vr, 0, std::ptr::null())
    );
    // Debug logging.
    add!(
        "fmi2SetDebugLogging",
        S,
        "nCategories = 1, categories = NULL",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetDebugLogging)(c, 1, 1, std::ptr::null())
    );
    add!(
        "fmi2SetDebugLogging",
        S,
        "categories = [NULL]",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2SetDebugLogging)(c, 1, 1, [std::ptr::null()].as_ptr())
    );
    // FMU state pointers.
    add!(
        "fmi2GetFMUstate",
        S,
        "FMUstate* = NULL",
        Status::Error,
        vec![nul()],
        |c| (f.fmi2GetFMUstate)(c, std::ptr::null_mut())
    );
    add!(
        "fmi2SetFMUstate",
        S,
        "FMUstate = NULL",
        Status::Error,
        vec![nul_or_state()],
        |c| (f.fmi2SetFMUstate)(c, std::ptr::null_mut())
    );
    add!(
        "fmi2FreeFMUstate",
        S,
        "*FMUstate = NULL (ignored)",
        Status::Ok,
        vec![],
        |c| {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            (f.fmi2FreeFMUstate)(c, &mut s)
        }
    );
    add!(
        "fmi2SerializedFMUstateSize",
        S,
        "FMUstate = NULL",
        Status::Error,
        vec![nul_or_state()],
        |c| {
            let mut k = 0usize;
            (f.fmi2SerializedFMUstateSize)(c, std::ptr::null_mut(), &mut k)
        }
    );
    add!(
        "fmi2SerializeFMUstate",
        S,
        "FMUstate = NULL",
        Status::Error,
        vec![nul_or_state()],
        |c| {
            let mut b = vec![0 as c_char; 1 << 16];
            (f.fmi2SerializeFMUstate)(c, std::ptr::null_mut(), b.as_mut_ptr(), b.len())
        }
    );
    add!(
        "fmi2DeSerializeFMUstate",
        S,
        "serializedState = NULL, size = 64",
        Status::Error,
        vec![nul()],
        |c| {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            (f.fmi2DeSerializeFMUstate)(c, std::ptr::null(), 64, &mut s)
        }
    );
    // Status queries (allowed in stepComplete) with a NULL out pointer.
    add!(
        "fmi2GetStatus",
        S,
        "value = NULL",
        Status::Error,
        vec![],
        |c| (f.fmi2GetStatus)(c, 0, std::ptr::null_mut())
    );
    add!(
        "fmi2GetRealStatus",
        S,
        "value = NULL",
        Status::Error,
        vec![],
        |c| (f.fmi2GetRealStatus)(c, 2, std::ptr::null_mut())
    );
    add!(
        "fmi2GetIntegerStatus",
        S,
        "value = NULL",
        Status::Error,
        vec![],
        |c| (f.fmi2GetIntegerStatus)(c, 0, std::ptr::null_mut())
    );
    add!(
        "fmi2GetBooleanStatus",
        S,
        "value = NULL",
        Status::Error,
        vec![],
        |c| (f.fmi2GetBooleanStatus)(c, 3, std::ptr::null_mut())
    );
    add!(
        "fmi2GetStringStatus",
        S,
        "value = NULL",
        Status::Error,
        vec![],
        |c| (f.fmi2GetStringStatus)(c, 1, std::ptr::null_mut())
    );
    // FMU-state functions with a valid state but NULL out arguments.
    for (func, args) in [
        ("fmi2SerializedFMUstateSize", "size* = NULL"),
        ("fmi2SerializeFMUstate", "serializedState = NULL"),
        ("fmi2DeSerializeFMUstate", "FMUstate* = NULL"),
    ] {
        cases.push(inst_case(
            "null_arguments",
            func,
            S,
            args,
            Status::Error,
            vec![nul()],
            cont(),
            Box::new(move |i: &mut Inst| {
                let c = i.raw();
                let mut st: fmi2FMUstate = std::ptr::null_mut();
                // SAFETY: live instance, valid out pointer.
                if st_of(unsafe { (f.fmi2GetFMUstate)(c, &mut st) }) != Status::Ok {
                    return ("fmi2GetFMUstate", Status::Error);
                }
                let mut size = 0usize;
                // SAFETY: st is a state of c, valid out pointer.
                let _ = unsafe { (f.fmi2SerializedFMUstateSize)(c, st, &mut size) };
                let bytes = vec![0 as c_char; size.max(1)];
                // SAFETY: the NULL argument is the point of the case; others are valid.
                let s = unsafe {
                    match func {
                        "fmi2SerializedFMUstateSize" => {
                            (f.fmi2SerializedFMUstateSize)(c, st, std::ptr::null_mut())
                        }
                        "fmi2SerializeFMUstate" => {
                            (f.fmi2SerializeFMUstate)(c, st, std::ptr::null_mut(), size)
                        }
                        _ => (f.fmi2DeSerializeFMUstate)(
                            c,
                            bytes.as_ptr(),
                            bytes.len(),
                            std::ptr::null_mut(),
                        ),
                    }
                };
                // SAFETY: st is a state of c, freed once.
                let _ = unsafe { (f.fmi2FreeFMUstate)(c, &mut st) };
                (func, st_of(s))
            }),
        ));
    }
    cases
}
