//! The misuse catalogue of the quarter car, data-driven: every case names the FMI function, the
//! state the instance is in, the arguments, the expected status and what the single error log
//! line must say, and what must still work afterwards. Each `#[test]` runs one category; the
//! `catalogue_size` test prints the count per category and in total.
//!
//! Choices where the standard leaves room (following FMI2-NOTES and Reference-FMUs):
//! - A call in a forbidden state returns fmi2Error with "fmi2X: Illegal call sequence." and
//!   leaves the state unchanged; the state is checked before the arguments (so the String
//!   functions, which have no variable to reach, are called with a plausible vr 0).
//! - An argument error (NULL array, unknown vr, non-finite or out-of-range value, bad step)
//!   returns fmi2Error, changes nothing, and the instance stays usable: the same lifecycle then
//!   continues normally (FMI2-NOTES "the instance stays usable"). Only when a parameter error
//!   can only surface at fmi2Enter/ExitInitializationMode (cross-parameter checks) is the
//!   instance recovered with fmi2Reset, which the standard allows in every state.
//! - Range errors may be reported either by fmi2SetReal/fmi2SetInteger or at the end of
//!   initialization; inputs also by the next fmi2DoStep. Non-finite values must be refused by
//!   fmi2SetReal itself (FMI2-NOTES).
//! - A NULL component has no logger: only the status is checked. fmi2FreeInstance(NULL) and
//!   fmi2FreeFMUstate(c, &NULL) are no-ops.
//! - fmi2Instantiate signals refusal by returning NULL (status "Error" in the table) and
//!   accepts the resource URI forms of FMI2-NOTES (status "OK": a non-NULL instance).
//! - Values declared with min/max in modelDescription.xml are a contract: values outside are
//!   refused like the physics ranges (category "bounds").
//! - Stop time: a step ending past a defined stopTime (beyond rounding) is refused.

//!
//! The machinery and the case builders that need nothing but the model description are
//! shared with `tests/every_fmu_misuse.rs` (which runs them over every workspace FMU):
//! `tests/common/misuse/`. The quarter car's own cases are here: the declared capabilities
//! ("unsupported"), its physics ranges ("range") and values far outside its declared bounds
//! ("bounds").

mod common;
#[path = "common/misuse/mod.rs"]
mod misuse;

use std::fmt::Write as _;

use common::fmu::{WorkspaceFmu, workspace_fmu};
use common::model::{Base, model};
use common::run::Value;
use common::states;
use fmi2_importer::Status;
use lunar_rover::model_description::MODEL_IDENTIFIER;
use misuse::calls::{forbidden_call_cases, null_argument_cases, null_component_cases, valid_call};
use misuse::lifecycle::{
    allowed_everywhere_cases, debug_logging_cases, do_step_cases, foreign_state_pointers_refused,
    instantiate_cases, null_logger_survived, run_child, serialization_cases,
};
use misuse::values::{after_initialization_cases, non_finite_cases, value_reference_cases};
use misuse::{
    After, CS_STATES, Case, Group, Kind, M, St, cont, inst_case, run_all, staged, text, value, word,
};
use model_description::schema::{Causality, Variability};

/// The quarter car, packaged and loaded.
fn qc() -> &'static WorkspaceFmu {
    workspace_fmu(MODEL_IDENTIFIER)
}

/// [`misuse::range_case`] for the quarter car's variable `name`.
fn range_case(category: &'static str, state: St, name: &str, val: Value, log: Vec<Group>) -> Case {
    misuse::range_case(category, state, model().var(name), val, log)
}

/// The optional functions: fmi2CancelStep (no asynchronous steps) gives fmi2Error in every
/// state; the declared capabilities (input derivatives, output derivatives, directional
/// derivatives) answer fmi2OK with valid arguments in the states the FMI 2.0 state table
/// (`common::states`) allows them in (the others are in "state_machine").
fn unsupported_cases() -> Vec<Case> {
    let cs = model().md.co_simulation.as_ref().expect("<CoSimulation>");
    assert!(
        cs.can_interpolate_inputs(),
        "canInterpolateInputs is not declared: update the catalogue"
    );
    assert_eq!(
        cs.max_output_derivative_order(),
        1,
        "maxOutputDerivativeOrder != 1: update the catalogue"
    );
    assert!(
        cs.provides_directional_derivative(),
        "providesDirectionalDerivative is not declared: update the catalogue"
    );
    assert!(
        !cs.can_run_asynchronuously(),
        "canRunAsynchronuously: update the catalogue"
    );
    let mut cases = Vec::new();
    for s in CS_STATES {
        cases.push(inst_case(
            "unsupported",
            "fmi2CancelStep",
            s,
            "valid arguments",
            Status::Error,
            vec![],
            cont(),
            valid_call(qc(), "fmi2CancelStep", misuse::state_time(s)),
        ));
    }
    for func in [
        "fmi2SetRealInputDerivatives",
        "fmi2GetRealOutputDerivatives",
        "fmi2GetDirectionalDerivative",
    ] {
        for s in states::allowed_among(func, &CS_STATES) {
            cases.push(inst_case(
                "unsupported",
                func,
                s,
                "valid arguments (a declared capability)",
                Status::Ok,
                vec![],
                cont(),
                valid_call(qc(), func, misuse::state_time(s)),
            ));
        }
    }
    cases
}

/// Out-of-range parameters and slip (MODEL.md section 6), before and during initialization;
/// the tunable ones and the slip also in stepComplete; boundary values accepted.
fn range_cases() -> Vec<Case> {
    let singles: &[(&str, &[f64])] = &[
        ("m1", &[0.0, -150.0]),
        ("m2", &[0.0, -15.0]),
        ("r", &[0.0, -0.41]),
        ("b", &[0.0, -0.23]),
        ("k", &[0.0, -6260.0]),
        ("n", &[0.0, -1.0, 2.5]),
        ("c", &[-1.0]),
        ("c_s", &[-1.0]),
        ("s", &[1.5, -1.5]),
    ];
    let mut cases = Vec::new();
    for &(name, values) in singles {
        let tunable_or_input = {
            let v = model().var(name);
            v.causality == Causality::Input || v.variability == Variability::Tunable
        };
        for &x in values {
            let mut states = vec![St::Instantiated, St::InitializationMode];
            if tunable_or_input {
                states.push(St::StepComplete);
            }
            for s in states {
                cases.push(range_case(
                    "range",
                    s,
                    name,
                    Value::Real(x),
                    vec![word(name), value(x)],
                ));
            }
        }
    }
    // Cross-parameter ranges: ks = kc/b + kphi <= 0; c1 + c2 >= 1 (exactly 1 and above).
    for s in [St::Instantiated, St::InitializationMode] {
        let ks_names = vec![
            M::Word("kphi".into()),
            M::Word("ks".into()),
            M::Word("kc".into()),
        ];
        cases.push(range_case(
            "range",
            s,
            "kphi",
            Value::Real(-1e6),
            vec![ks_names],
        ));
        let c12 = vec![M::Word("c1".into()), M::Word("c2".into())];
        cases.push(range_case(
            "range",
            s,
            "c1",
            Value::Real(0.7),
            vec![c12.clone()],
        ));
        cases.push(range_case("range", s, "c2", Value::Real(0.57), vec![c12]));
    }
    // Enumerations outside their items.
    for (name, values) in [
        ("contact_model", [0, 4]),
        ("load_law", [0, 5]),
        ("road_method", [0, 5]),
        ("road_class", [0, 10]),
        ("soil_preset", [0, 9]),
    ] {
        for x in values {
            for s in [St::Instantiated, St::InitializationMode] {
                cases.push(range_case(
                    "range",
                    s,
                    name,
                    Value::Int(x),
                    vec![word(name), text(&x.to_string())],
                ));
            }
        }
    }
    // Boundary values are accepted all the way to a DoStep.
    for (name, x) in [
        ("n", 2.0),
        ("s", 1.0),
        ("s", -1.0),
        ("c", 0.0),
        ("c2", 0.56),
        ("c1", 0.0),
    ] {
        let act = staged(St::Instantiated, model().var(name), Value::Real(x));
        cases.push(Case {
            category: "range",
            funcs: vec!["fmi2DoStep"],
            args: format!("{name} = {x} (boundary, allowed)"),
            expect: Status::Ok,
            log: vec![],
            kind: Kind::Instance {
                state: St::Instantiated,
                act,
                after: After::Nothing,
            },
        });
    }
    cases
}

/// Values outside the min/max declared in modelDescription.xml.
fn bounds_cases() -> Vec<Case> {
    let mut cases = Vec::new();
    for v in model().filter(|v| v.base == Base::Real && v.is_settable_kind()) {
        let mut outside = Vec::new();
        if let Some(lo) = v.min {
            outside.push(lo - 1f64.max(lo.abs()));
        }
        if let Some(hi) = v.max {
            outside.push(hi + 1f64.max(hi.abs()));
        }
        for x in outside {
            cases.push(range_case(
                "bounds",
                St::Instantiated,
                &v.name,
                Value::Real(x),
                vec![word(&v.name), value(x)],
            ));
        }
    }
    cases
}

type Builder = fn() -> Vec<Case>;

/// NaN and ±inf for every Real parameter and input (about 30 parameters and 4 inputs).
fn quarter_car_non_finite_cases() -> Vec<Case> {
    let cases = non_finite_cases(qc());
    assert!(
        cases.len() >= 3 * 2 * 34,
        "expected about 30 Real parameters and 4 inputs, got {} cases",
        cases.len()
    );
    cases
}

/// Every category, in order.
fn catalogue() -> Vec<(&'static str, Builder)> {
    vec![
        ("state_machine", || forbidden_call_cases(qc())),
        ("allowed_everywhere", || allowed_everywhere_cases(qc())),
        ("unsupported", unsupported_cases),
        ("null_component", || null_component_cases(qc())),
        ("null_arguments", || null_argument_cases(qc())),
        ("value_references", || value_reference_cases(qc())),
        ("set_after_init", || after_initialization_cases(qc())),
        ("non_finite", quarter_car_non_finite_cases),
        ("range", range_cases),
        ("bounds", bounds_cases),
        ("do_step", do_step_cases),
        ("debug_logging", || debug_logging_cases(qc())),
        ("instantiate", || instantiate_cases(qc())),
        ("deserialize", || serialization_cases(qc())),
    ]
}

fn run_category(name: &str) {
    let (label, build) = catalogue()
        .into_iter()
        .find(|(n, _)| *n == name)
        .expect("category");
    run_all(qc(), label, build());
}

#[test]
fn catalogue_size() {
    let mut total = 0;
    let mut lines = String::new();
    let mut listing = String::new();
    for (label, build) in catalogue() {
        let cases = build();
        total += cases.len();
        let _ = writeln!(lines, "  {label}: {}", cases.len());
        for c in &cases {
            let _ = writeln!(listing, "{} -> {}", c.describe(), c.expect);
        }
    }
    // + 1 for the foreign-pointer case and 1 for the NULL-logger case, run in their own tests.
    total += 2;
    let _ = writeln!(
        listing,
        "[foreign_state_pointer] fmi2SetFMUstate(never-issued pointers) -> fmi2Error"
    );
    let _ = writeln!(
        listing,
        "[null_logger] fmi2Instantiate(functions->logger = NULL) -> NULL or usable"
    );
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("misuse_catalogue.txt");
    std::fs::write(&path, &listing).expect("write the catalogue listing");
    println!(
        "misuse catalogue: {total} cases (listed in {})\n{lines}  foreign_state_pointer: 1\n  null_logger: 1",
        path.display()
    );
    assert_eq!(listing.lines().count(), total);
    assert!(total > 500, "the catalogue shrank to {total} cases");
}

#[test]
fn misuse_state_machine() {
    run_category("state_machine");
}

#[test]
fn misuse_allowed_everywhere() {
    run_category("allowed_everywhere");
}

#[test]
fn misuse_unsupported_functions() {
    run_category("unsupported");
}

#[test]
fn misuse_null_component() {
    run_category("null_component");
}

#[test]
fn misuse_null_arguments() {
    run_category("null_arguments");
}

#[test]
fn misuse_value_references() {
    run_category("value_references");
}

#[test]
fn misuse_set_after_initialization() {
    run_category("set_after_init");
}

#[test]
fn misuse_non_finite_values() {
    run_category("non_finite");
}

#[test]
fn misuse_out_of_range_parameters() {
    run_category("range");
}

#[test]
fn misuse_outside_declared_bounds() {
    run_category("bounds");
}

#[test]
fn misuse_do_step() {
    run_category("do_step");
}

#[test]
fn misuse_debug_logging() {
    run_category("debug_logging");
}

#[test]
fn misuse_instantiate() {
    run_category("instantiate");
}

#[test]
fn misuse_deserialize() {
    run_category("deserialize");
}

#[test]
fn null_logger_is_survived() {
    if let Err(e) = null_logger_survived(qc()) {
        panic!("{e}");
    }
}

/// Name of the child test run in its own process by `set_fmu_state_refuses_foreign_pointers`.
const CHILD: &str = "foreign_state_pointer_child";

#[test]
fn set_fmu_state_refuses_foreign_pointers() {
    // A pointer the FMU never handed out may crash a careless FMU: run it in a child process.
    if let Err(e) = run_child(CHILD, &[]) {
        panic!("fmi2SetFMUstate with foreign pointers: {e}");
    }
}

#[test]
#[ignore = "run in a child process by set_fmu_state_refuses_foreign_pointers"]
fn foreign_state_pointer_child() {
    foreign_state_pointers_refused(qc());
}
