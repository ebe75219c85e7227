//! The model-independent misuse catalogue, run over every FMU of the workspace
//! (`common::fmu::WORKSPACE_FMUS`, the registry's list): each FMU is a test module with
//! one `#[test]` per category (`road_profile::state_machine`, ...), so that a failure names
//! the FMU. Every case is derived from the FMU's own `modelDescription.xml` (variables, types,
//! causality, variability, declared ranges, start values, enumeration items, log categories,
//! GUID, capabilities) and checks the status, the single error line naming the function and
//! the offending variable or value, and that the instance still works afterwards (see
//! `common/misuse/mod.rs` for the choices where the standard leaves room).
//!
//! Categories: `state_machine` (every function in every reachable state, allowed or refused),
//! `allowed_everywhere` (fmi2Reset and the FMU-state functions), `null_component`,
//! `null_arguments`, `value_references`, `getters` (every variable in every state that
//! allows reading), `set_after_init` (causality and variability),
//! `non_finite`, `bounds` (the next value outside each declared min/max refused, the ends
//! accepted), `enumerations` (values that are no item), `do_step`, `debug_logging`,
//! `instantiate` (and a NULL logger), `deserialize` (truncated, corrupted and other models'
//! states), foreign FMU-state pointers (in a child process). `lifecycle_under_valgrind` is a
//! full lifecycle with an FMU-state round trip, what `tests/valgrind.sh` runs under memcheck.
//! `catalogue_size` prints the number of cases per FMU and category and writes the list to
//! `target/tmp/misuse_models_catalogue.txt`.
//!
//! The quarter car's own cases (its physics ranges, its capabilities, values far outside its
//! bounds) stay in `tests/quarter_car_misuse.rs`.

mod common;
#[path = "common/misuse/mod.rs"]
mod misuse;

use std::fmt::Write as _;

use common::fmu::{WORKSPACE_FMUS, WorkspaceFmu, workspace_fmu};
use common::model::Base;
use common::run::{Inst, Trace, expect_ok, initialize, read_var};
use misuse::calls::{
    allowed_call_cases, forbidden_call_cases, null_argument_cases, null_component_cases,
};
use misuse::lifecycle::{
    allowed_everywhere_cases, corrupt_state_cases, debug_logging_cases, do_step_cases,
    foreign_model_state_cases, instantiate_cases, serialization_cases,
};
use misuse::values::{
    after_initialization_cases, declared_bounds_cases, enumeration_cases, getter_cases,
    non_finite_cases, value_reference_cases,
};
use misuse::{Case, STEP, run_all};
use model_description::schema::Causality;

type Builder = fn(&'static WorkspaceFmu) -> Vec<Case>;

/// Every category of the generic catalogue with its builders, in order.
const CATEGORIES: &[(&str, &[Builder])] = &[
    ("state_machine", &[forbidden_call_cases, allowed_call_cases]),
    ("allowed_everywhere", &[allowed_everywhere_cases]),
    ("null_component", &[null_component_cases]),
    ("null_arguments", &[null_argument_cases]),
    ("value_references", &[value_reference_cases]),
    ("getters", &[getter_cases]),
    ("set_after_init", &[after_initialization_cases]),
    ("non_finite", &[non_finite_cases]),
    ("bounds", &[declared_bounds_cases]),
    ("enumerations", &[enumeration_cases]),
    ("do_step", &[|_| do_step_cases()]),
    ("debug_logging", &[debug_logging_cases]),
    ("instantiate", &[instantiate_cases]),
    (
        "deserialize",
        &[
            serialization_cases,
            corrupt_state_cases,
            foreign_model_state_cases,
        ],
    ),
];

/// The cases of category `name` for `fmu`.
fn cases(fmu: &'static WorkspaceFmu, name: &str) -> Vec<Case> {
    let (_, builders) = CATEGORIES
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no category {name}"));
    builders.iter().flat_map(|build| build(fmu)).collect()
}

/// Runs category `name` over FMU `id`. A category the model description gives no case for
/// (no enumeration, no declared range) passes only if that is why.
fn run_category(id: &str, name: &str) {
    let fmu = workspace_fmu(id);
    let cases = cases(fmu, name);
    if cases.is_empty() {
        let m = &fmu.model;
        let why = match name {
            "enumerations" => m.vars.iter().all(|v| v.enum_type.is_none()),
            "bounds" => m.vars.iter().all(|v| v.min.is_none() && v.max.is_none()),
            "non_finite" => m.real_parameters().is_empty() && m.real_inputs().is_empty(),
            _ => false,
        };
        assert!(why, "{id}: no {name} cases");
        println!("misuse catalogue {id} {name}: no variable to test");
        return;
    }
    run_all(fmu, name, cases);
}

/// Reads every Real, Integer and Boolean output now.
fn outputs(fmu: &WorkspaceFmu, inst: &Inst) -> Vec<f64> {
    fmu.model
        .filter(|v| v.causality == Causality::Output && v.base != Base::String)
        .into_iter()
        .map(|v| {
            read_var(inst, v).unwrap_or_else(|s| {
                panic!(
                    "{}: reading {} returned {s}: {:?}",
                    fmu.id,
                    v.name,
                    inst.logs()
                )
            })
        })
        .collect()
}

/// Steps `first..first + n` of `STEP` (communication points `k * STEP`, so that runs compared
/// bit for bit meet the same points), the outputs after each; every step must return fmi2OK.
fn steps(fmu: &WorkspaceFmu, inst: &mut Inst, first: usize, n: usize) -> Trace {
    let names: Vec<&str> = fmu
        .model
        .filter(|v| v.causality == Causality::Output && v.base != Base::String)
        .into_iter()
        .map(|v| v.name.as_str())
        .collect();
    let mut trace = Trace::new(&names);
    for k in first..first + n {
        let tc = k as f64 * STEP;
        let s = inst.do_step(tc, STEP, true);
        expect_ok(inst, s, &format!("{}: fmi2DoStep({tc})", fmu.id));
        trace.push(tc + STEP, outputs(fmu, inst));
    }
    trace
}

/// The last `n` rows of `trace`.
fn tail(trace: &Trace, n: usize) -> Trace {
    let k = trace.rows.len() - n;
    Trace {
        names: trace.names.clone(),
        times: trace.times[k..].to_vec(),
        rows: trace.rows[k..].to_vec(),
    }
}

/// A whole lifecycle of FMU `id` through its C API: instantiate, every parameter and input set
/// to its start value, set-up with the DefaultExperiment's tolerance, initialisation, steps;
/// an FMU state saved, serialised and deserialised, each restored continues bit for bit like
/// the run after the save; reset and a second run, the same as the first; reset, and the
/// deserialised state restored into the reset instance continues the same way; terminate;
/// free. What valgrind checks.
fn lifecycle(id: &str) {
    let fmu = workspace_fmu(id);
    let mut inst = fmu.instantiate("lifecycle");
    for v in fmu.model.filter(|v| v.is_settable_kind()) {
        let Some(x) = v.start_f64() else { continue };
        let s = match v.base {
            Base::Real => inst.set_real(&[v.vr], &[x]),
            Base::Integer => inst.set_integer(&[v.vr], &[x as i32]),
            Base::Boolean => inst.set_boolean(&[v.vr], &[x != 0.0]),
            Base::String => continue,
        };
        expect_ok(&inst, s, &format!("{id}: set {} to its start {x}", v.name));
    }
    let tolerance = fmu
        .model
        .md
        .default_experiment
        .as_ref()
        .and_then(|d| d.tolerance);
    initialize(&mut inst, tolerance);
    let (before, after) = (40, 20);
    steps(fmu, &mut inst, 0, before);
    let saved = inst.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = inst
        .serialize_fmu_state(&saved)
        .expect("fmi2SerializeFMUstate");
    let reference = steps(fmu, &mut inst, before, after);
    let s = inst.set_fmu_state(&saved);
    expect_ok(&inst, s, "fmi2SetFMUstate");
    let again = steps(fmu, &mut inst, before, after);
    let restored = inst
        .deserialize_fmu_state(&bytes)
        .expect("fmi2DeSerializeFMUstate");
    let s = inst.set_fmu_state(&restored);
    expect_ok(&inst, s, "fmi2SetFMUstate (deserialised)");
    let from_bytes = steps(fmu, &mut inst, before, after);
    for st in [saved, restored] {
        let s = inst.free_fmu_state(st);
        expect_ok(&inst, s, "fmi2FreeFMUstate");
    }
    for (what, trace) in [("restored", &again), ("deserialised", &from_bytes)] {
        assert_eq!(
            reference.first_bit_difference(trace),
            None,
            "{id}: the {what} state does not continue like the saved one"
        );
    }
    let s = inst.reset();
    expect_ok(&inst, s, "fmi2Reset");
    initialize(&mut inst, None);
    let rerun = steps(fmu, &mut inst, 0, before + after);
    assert_eq!(
        reference.first_bit_difference(&tail(&rerun, after)),
        None,
        "{id}: the run after fmi2Reset is not the first run"
    );
    // The serialised state restored into an instance reset to "instantiated": it is back at
    // the saved communication point, in stepComplete, and continues the same way.
    let s = inst.reset();
    expect_ok(&inst, s, "fmi2Reset");
    let restored = inst
        .deserialize_fmu_state(&bytes)
        .expect("fmi2DeSerializeFMUstate");
    let s = inst.set_fmu_state(&restored);
    expect_ok(&inst, s, "fmi2SetFMUstate after fmi2Reset");
    let s = inst.free_fmu_state(restored);
    expect_ok(&inst, s, "fmi2FreeFMUstate");
    let after_reset = steps(fmu, &mut inst, before, after);
    assert_eq!(
        reference.first_bit_difference(&after_reset),
        None,
        "{id}: the state restored after fmi2Reset does not continue like the saved one"
    );
    let s = inst.terminate();
    expect_ok(&inst, s, "fmi2Terminate");
    let logs = inst.free_instance();
    let errors = common::run::errors(&logs);
    assert!(
        errors.is_empty(),
        "{id}: the lifecycle logged errors: {errors:?}"
    );
}

/// One test module per workspace FMU, one `#[test]` per category.
macro_rules! fmu_suites {
    ($($module:ident: $id:literal),* $(,)?) => {$(
        #[doc = concat!("The generic misuse catalogue of ", $id, ".")]
        mod $module {
            use super::*;

            #[test]
            fn state_machine() {
                run_category($id, "state_machine");
            }

            #[test]
            fn allowed_everywhere() {
                run_category($id, "allowed_everywhere");
            }

            #[test]
            fn null_component() {
                run_category($id, "null_component");
            }

            #[test]
            fn null_arguments() {
                run_category($id, "null_arguments");
            }

            #[test]
            fn value_references() {
                run_category($id, "value_references");
            }

            #[test]
            fn getters() {
                run_category($id, "getters");
            }

            #[test]
            fn set_after_init() {
                run_category($id, "set_after_init");
            }

            #[test]
            fn non_finite() {
                run_category($id, "non_finite");
            }

            #[test]
            fn bounds() {
                run_category($id, "bounds");
            }

            #[test]
            fn enumerations() {
                run_category($id, "enumerations");
            }

            #[test]
            fn do_step() {
                run_category($id, "do_step");
            }

            #[test]
            fn debug_logging() {
                run_category($id, "debug_logging");
            }

            #[test]
            fn instantiate() {
                run_category($id, "instantiate");
            }

            #[test]
            fn null_logger() {
                if let Err(e) = misuse::lifecycle::null_logger_survived(workspace_fmu($id)) {
                    panic!("{}: {e}", $id);
                }
            }

            #[test]
            fn deserialize() {
                run_category($id, "deserialize");
            }

            #[test]
            fn foreign_state_pointers() {
                // A pointer the FMU never handed out may crash it: in a child process.
                workspace_fmu($id);
                let child = concat!(stringify!($module), "::foreign_state_pointer_child");
                if let Err(e) = misuse::lifecycle::run_child(child, &[]) {
                    panic!("{}: fmi2SetFMUstate with foreign pointers: {e}", $id);
                }
            }

            #[test]
            #[ignore = "run in a child process by foreign_state_pointers"]
            fn foreign_state_pointer_child() {
                misuse::lifecycle::foreign_state_pointers_refused(workspace_fmu($id));
            }

            #[test]
            fn lifecycle_under_valgrind() {
                lifecycle($id);
            }
        }
    )*};
}

lunar_rover::for_each_fmu!(fmu_suites);

#[test]
fn catalogue_size() {
    let mut listing = String::new();
    let mut table = String::new();
    let mut total = 0;
    for id in WORKSPACE_FMUS.iter() {
        let fmu = workspace_fmu(id);
        let mut per_fmu = 0;
        for (name, _) in CATEGORIES {
            let cases = cases(fmu, name);
            per_fmu += cases.len();
            let _ = writeln!(table, "  {id} {name}: {}", cases.len());
            for c in &cases {
                let _ = writeln!(listing, "{id} {} -> {}", c.describe(), c.expect);
            }
            let model_free = !matches!(*name, "enumerations" | "bounds" | "non_finite");
            assert!(
                !model_free || !cases.is_empty(),
                "{id}: the {name} category is empty"
            );
        }
        // The NULL logger and the two foreign pointers, run in tests of their own.
        let _ = writeln!(
            table,
            "  {id} null_logger: 1\n  {id} foreign_state_pointer: 2"
        );
        let _ = writeln!(
            listing,
            "{id} [null_logger] fmi2Instantiate(functions->logger = NULL) -> NULL or usable"
        );
        for what in ["a zeroed block", "the component pointer"] {
            let _ = writeln!(
                listing,
                "{id} [foreign_state_pointer] fmi2SetFMUstate({what}) -> fmi2Error"
            );
        }
        total += per_fmu + 3;
        let _ = writeln!(table, "  {id}: {} cases", per_fmu + 3);
    }
    let path =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("misuse_models_catalogue.txt");
    std::fs::write(&path, &listing).expect("write the catalogue listing");
    println!(
        "generic misuse catalogue: {total} cases over {} FMUs (listed in {})\n{table}",
        WORKSPACE_FMUS.len(),
        path.display()
    );
    assert_eq!(listing.lines().count(), total);
}

#[test]
fn workspace_fmus_are_the_packaged_ones() {
    // A new FMU that packaging builds but the list lacks would escape every generic suite.
    for id in WORKSPACE_FMUS.iter() {
        workspace_fmu(id);
    }
    let dir = common::fmu::archive_dir();
    let mut packaged: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("read {}: {e}", dir.display()))
        .filter_map(|e| {
            let path = e.ok()?.path();
            let stem = path.file_stem()?.to_string_lossy().into_owned();
            (path.extension()? == "fmu").then_some(stem)
        })
        .collect();
    packaged.sort();
    let mut listed: Vec<String> = WORKSPACE_FMUS.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(
        packaged,
        listed,
        "the FMUs in {} are not WORKSPACE_FMUS (the registry, model_description::models::REGISTRY)",
        dir.display()
    );
}
