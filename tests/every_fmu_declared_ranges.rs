//! Every declared `[min, max]` is the range the FMU enforces: walking the `modelDescription.xml`
//! of every registered FMU (`lunar_rover::for_each_fmu!`, one test module each; read with the
//! workspace's serde schema, the types build.rs writes it with), every settable Real, Integer
//! and Enumeration is accepted at both ends of its declared range and refused one representable
//! value outside each end, with fmi2Error and a log line that names the variable and its range,
//! through the C API of the binary. Inputs and tunable parameters are walked again during the
//! run: outside the range is refused there too; an end may be refused only by a rule beyond the
//! declared range (the stability of the step for a tuned suspension), with its own message.

mod common;

use common::fmu::workspace_fmu;
use fmi2_importer::{FmuLibrary, Instance, LogRecord, Status};
use model_description::schema::{
    Causality, FmiModelDescription, ScalarVariable, SimpleTypeKind, Variability, VariableType,
};

/// One FMU under test.
struct Fmu {
    lib: &'static FmuLibrary,
    md: &'static FmiModelDescription,
    resources: String,
}

/// The registered FMU `id`, packaged, unpacked and loaded.
fn fmu(id: &str) -> Fmu {
    let f = workspace_fmu(id);
    Fmu {
        lib: &f.library,
        md: &f.model.md,
        resources: f.resource_uri(),
    }
}

/// A value to set, in the variable's base type.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Val {
    Real(f64),
    Int(i32),
}

/// A settable variable with a declared range: its name, value reference, the values at its
/// ends and the values just outside them (`None` where the type has no value outside).
struct Ranged {
    name: String,
    vr: u32,
    causality: Causality,
    variability: Variability,
    ends: [Val; 2],
    outside: [Option<Val>; 2],
}

/// The settable variables of `md` that declare a range (an Enumeration's is its items').
fn ranged(md: &FmiModelDescription) -> Vec<Ranged> {
    md.model_variables
        .variables
        .iter()
        .filter(|v| matches!(v.causality(), Causality::Parameter | Causality::Input))
        .filter_map(|v| range_of(md, v))
        .collect()
}

fn range_of(md: &FmiModelDescription, v: &ScalarVariable) -> Option<Ranged> {
    let (ends, outside) = match &v.value {
        VariableType::Real(r) => {
            let (lo, hi) = (r.min?, r.max?);
            (
                [Val::Real(lo), Val::Real(hi)],
                [
                    Some(Val::Real(lo.next_down())),
                    Some(Val::Real(hi.next_up())),
                ],
            )
        }
        VariableType::Integer(i) => {
            let (lo, hi) = (i.min?, i.max?);
            (
                [Val::Int(lo), Val::Int(hi)],
                [
                    lo.checked_sub(1).map(Val::Int),
                    hi.checked_add(1).map(Val::Int),
                ],
            )
        }
        VariableType::Enumeration(e) => {
            let SimpleTypeKind::Enumeration(t) = &md.simple_type(&e.declared_type)?.kind else {
                panic!("{}: {} is not an enumeration type", v.name, e.declared_type);
            };
            let values: Vec<i32> = t.items.iter().map(|i| i.value).collect();
            let (lo, hi) = (
                e.min.unwrap_or(*values.iter().min()?),
                e.max.unwrap_or(*values.iter().max()?),
            );
            (
                [Val::Int(lo), Val::Int(hi)],
                [Some(Val::Int(lo - 1)), Some(Val::Int(hi + 1))],
            )
        }
        _ => return None,
    };
    Some(Ranged {
        name: v.name.clone(),
        vr: v.value_reference,
        causality: v.causality(),
        variability: v.variability(),
        ends,
        outside,
    })
}

fn instantiate(fmu: &Fmu, name: &str) -> Instance<'static> {
    Instance::instantiate(fmu.lib, name, &fmu.md.guid, &fmu.resources, false, false)
        .unwrap_or_else(|e| panic!("fmi2Instantiate: {e}"))
}

fn set(inst: &mut Instance<'_>, vr: u32, x: Val) -> Status {
    match x {
        Val::Real(x) => inst.set_real(&[vr], &[x]),
        Val::Int(i) => inst.set_integer(&[vr], &[i]),
    }
}

fn running(fmu: &Fmu, name: &str) -> Instance<'static> {
    let mut inst = instantiate(fmu, name);
    for s in [
        inst.setup_experiment(None, 0.0, None),
        inst.enter_initialization_mode(),
        inst.exit_initialization_mode(),
    ] {
        assert_eq!(s, Status::Ok, "{:?}", inst.logs());
    }
    let s = inst.do_step(0.0, 1e-3, true);
    assert_eq!(s, Status::Ok, "{:?}", inst.logs());
    inst
}

/// Settings that let a declared end be reached where a rule beyond the declared range ties it
/// to another parameter at its default: the soil grid may be at most a quarter of the wheel
/// radius, so its declared maximum (a quarter of the largest radius) needs the largest wheel;
/// the chassis' seats must be on its plan, so their declared ends need the longest and widest
/// body.
const COMPANIONS: &[(&str, &[(&str, f64)])] = &[
    ("dx_soil", &[("r", 5.0)]),
    ("x_seat", &[("wheelbase", 20.0)]),
    ("y_seat", &[("track", 20.0)]),
];

/// The companions of `name`, as (value reference, value).
fn companions(md: &FmiModelDescription, name: &str) -> Vec<(u32, f64)> {
    COMPANIONS
        .iter()
        .filter(|(n, _)| *n == name)
        .flat_map(|(_, c)| c.iter())
        .map(|(n, x)| {
            let (_, v) = md.variable(n).unwrap_or_else(|| panic!("no companion {n}"));
            (v.value_reference, *x)
        })
        .collect()
}

/// A refusal's log line names the variable and says what its range is.
fn names_the_range(logs: &[LogRecord], name: &str) -> bool {
    logs.iter().any(|r| {
        r.status == Status::Error
            && r.message.contains(name)
            && (r.message.contains("outside its declared range")
                || r.message.contains("allowed")
                || r.message.contains("not an item")
                || r.message.contains("range"))
    })
}

/// Walks the ranges of `fmu` before initialisation and, for inputs and tunable parameters,
/// during the run; returns every departure from the rule, and the number of checks made.
fn walk(fmu: &Fmu) -> (Vec<String>, usize) {
    let id = &fmu.md.model_name;
    let vars = ranged(fmu.md);
    assert!(!vars.is_empty(), "{id}: no ranged variable found");
    let (mut bad, mut checks) = (Vec::new(), 0);
    for v in &vars {
        // Before initialisation: both ends accepted, outside refused, one fresh instance per
        // value so that no earlier setting decides the outcome.
        for x in v.ends {
            let mut inst = instantiate(fmu, "ends");
            let mut s = set(&mut inst, v.vr, x);
            let with = companions(fmu.md, &v.name);
            if s != Status::Ok && !with.is_empty() {
                let mut inst2 = instantiate(fmu, "ends_with_companions");
                for (vr, y) in &with {
                    let c = inst2.set_real(&[*vr], &[*y]);
                    assert_eq!(c, Status::Ok, "companion of {}: {:?}", v.name, inst2.logs());
                }
                s = set(&mut inst2, v.vr, x);
                inst = inst2;
            }
            checks += 1;
            if s != Status::Ok {
                bad.push(format!(
                    "{id}: {} = {x:?} (a declared end) gives {s}: {:?}",
                    v.name,
                    inst.take_logs()
                ));
            }
        }
        for x in v.outside.iter().flatten() {
            let mut inst = instantiate(fmu, "outside");
            let s = set(&mut inst, v.vr, *x);
            let logs = inst.take_logs();
            checks += 1;
            if s != Status::Error || !names_the_range(&logs, &v.name) {
                bad.push(format!(
                    "{id}: {} = {x:?} (outside) gives {s}: {logs:?}",
                    v.name
                ));
            }
        }
        // During the run.
        let during = v.causality == Causality::Input || v.variability == Variability::Tunable;
        if !during {
            continue;
        }
        let mut inst = running(fmu, "during");
        for x in v.outside.iter().flatten() {
            let s = set(&mut inst, v.vr, *x);
            let logs = inst.take_logs();
            checks += 1;
            if s != Status::Error || !names_the_range(&logs, &v.name) {
                bad.push(format!(
                    "{id}: {} = {x:?} (outside, running) gives {s}: {logs:?}",
                    v.name
                ));
            }
        }
        for x in v.ends {
            let mut inst = running(fmu, "during_ends");
            let s = set(&mut inst, v.vr, x);
            let logs = inst.take_logs();
            checks += 1;
            let beyond_range = s == Status::Error
                && v.causality == Causality::Parameter
                && logs.iter().any(|r| r.message.contains(&v.name))
                && !logs
                    .iter()
                    .any(|r| r.message.contains("outside its declared range"));
            if s != Status::Ok && !beyond_range {
                bad.push(format!(
                    "{id}: {} = {x:?} (a declared end, running) gives {s}: {logs:?}",
                    v.name
                ));
            }
        }
    }
    (bad, checks)
}

/// Walks FMU `id` and fails with every departure from the rule.
fn check(id: &str) {
    let (bad, checks) = walk(&fmu(id));
    println!("{id}: {checks} checks");
    assert!(
        bad.is_empty(),
        "{} of {checks} checks failed:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// One test module per registered FMU (`lunar_rover::for_each_fmu!`), so that a failure names
/// the FMU.
macro_rules! range_walks {
    ($($module:ident: $id:literal),* $(,)?) => {$(
        #[doc = concat!("The declared-range walk of ", $id, ".")]
        mod $module {
            #[test]
            fn enforces_exactly_its_declared_ranges() {
                super::check($id);
            }
        }
    )*};
}

lunar_rover::for_each_fmu!(range_walks);

#[test]
fn the_walk_sees_every_kind_of_range() {
    // The walk is only as good as what it finds: Reals with both ends, enumerations by their
    // items, inputs and tunable parameters for the run.
    let md = fmu(lunar_rover::model_description::MODEL_IDENTIFIER).md;
    let vars = ranged(md);
    let names: Vec<&str> = vars.iter().map(|v| v.name.as_str()).collect();
    for n in [
        "k",
        "c",
        "m1",
        "v",
        "F_ext",
        "n00",
        "contact_model",
        "road_class",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    let k = vars.iter().find(|v| v.name == "k").expect("k");
    assert_eq!(k.variability, Variability::Tunable);
    let Val::Real(lo) = k.ends[0] else { panic!() };
    assert_eq!(k.outside[0], Some(Val::Real(lo.next_down())));
    let cm = vars
        .iter()
        .find(|v| v.name == "contact_model")
        .expect("contact_model");
    assert_eq!(cm.ends, [Val::Int(1), Val::Int(3)]);
    assert_eq!(cm.outside, [Some(Val::Int(0)), Some(Val::Int(4))]);
}
