//! The boundary scan: every settable Real (each parameter before initialisation, each
//! input and tunable parameter also during the run) at its declared ends, at the representable
//! values next to them on both sides, mid-range and at the smallest subnormals where they lie in
//! range, under every contact model and road method it matters for, followed by tiny, normal and
//! large communication steps, through the C API of the packaged FMU. Whatever the value, no
//! call may return fmi2OK (or fmi2Warning) while a value it hands out, or an output the next
//! getter would read, is non-finite: a value the model cannot take is refused with fmi2Error
//! and a log line naming it, and a step whose result would not be finite returns fmi2Discard
//! with the instance still at the communication point it started from.

mod common;

use common::model::{Base, Var, model, vr};
use common::run::{Inst, Value, enum_value, errors, instantiate, set};
use fmi2_importer::{Status, StatusKind};
use model_description::schema::{Causality, Variability};

/// Communication steps after each setting: tiny (the 1e-300), normal, large, s.
const STEPS: [f64; 3] = [1e-300, 1e-3, 0.25];

/// A base configuration: enumeration settings applied before the scanned value.
struct Context {
    label: &'static str,
    settings: Vec<(&'static str, Value)>,
}

fn contexts() -> Vec<Context> {
    let e = |var: &str, item: &str| Value::Int(enum_value(var, item));
    vec![
        Context {
            label: "soil/paper/ar1",
            settings: vec![],
        },
        Context {
            label: "soil/wong_reece_quadrature",
            settings: vec![("load_law", e("load_law", "wong_reece_quadrature"))],
        },
        Context {
            label: "rigid",
            settings: vec![("contact_model", e("contact_model", "rigid"))],
        },
        Context {
            label: "soil_hysteretic",
            settings: vec![("contact_model", e("contact_model", "soil_hysteretic"))],
        },
        Context {
            label: "harmonic/custom class",
            settings: vec![
                ("road_method", e("road_method", "harmonic")),
                ("road_class", e("road_class", "custom")),
            ],
        },
        Context {
            label: "time_filter",
            settings: vec![("road_method", e("road_method", "time_filter"))],
        },
        Context {
            label: "external",
            settings: vec![("road_method", e("road_method", "external"))],
        },
    ]
}

/// The scanned values of `var`: its declared ends (the largest finite numbers where it declares
/// none) and their neighbours on both sides, mid-range, zero and the smallest subnormals where
/// they lie in range, and its start value.
fn scan_values(var: &Var) -> Vec<f64> {
    let lo = var.min.unwrap_or(-f64::MAX);
    let hi = var.max.unwrap_or(f64::MAX);
    let mut v = vec![
        lo,
        lo.next_down(),
        lo.next_up(),
        hi,
        hi.next_down(),
        hi.next_up(),
    ];
    v.push(0.5 * lo + 0.5 * hi);
    for x in [
        0.0,
        f64::from_bits(1),
        -f64::from_bits(1),
        f64::MIN_POSITIVE,
    ] {
        if (lo..=hi).contains(&x) {
            v.push(x);
        }
    }
    if let Some(s) = var.start_f64() {
        v.push(s);
    }
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| a.to_bits() == b.to_bits());
    v
}

fn real_outputs() -> Vec<(String, u32)> {
    model()
        .vars
        .iter()
        .filter(|v| {
            v.base == Base::Real
                && matches!(
                    v.causality,
                    Causality::Output
                        | Causality::CalculatedParameter
                        | Causality::Parameter
                        | Causality::Input
                        | Causality::Independent
                )
        })
        .map(|v| (v.name.clone(), v.vr))
        .collect()
}

/// What the scan found: one line per violation.
#[derive(Default)]
struct Findings(Vec<String>);

impl Findings {
    fn add(&mut self, what: String) {
        if self.0.len() < 200 {
            self.0.push(what);
        }
    }
}

/// Reads every Real; a violation unless the getter fails or every value is finite.
fn check_reals(inst: &Inst, what: &str, findings: &mut Findings) {
    let outs = real_outputs();
    let vrs: Vec<u32> = outs.iter().map(|(_, r)| *r).collect();
    let mut values = vec![0.0; vrs.len()];
    let f = inst.library().functions().fmi2GetReal;
    // SAFETY: a live component, arrays of vrs.len() elements.
    let s =
        Status::from_raw(unsafe { f(inst.raw(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) });
    if matches!(s, Status::Ok | Status::Warning) {
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            findings.add(format!(
                "{what}: fmi2GetReal returned {s} with {} = {}",
                outs[i].0, values[i]
            ));
        }
    } else if s == Status::Error && errors(&inst.logs()).is_empty() {
        findings.add(format!(
            "{what}: fmi2GetReal returned fmi2Error without a log line"
        ));
    }
}

/// The phrase of the FMU's last line of defence, the check that every value it hands out is
/// finite (`lunar_rover::checked`).
const GUARD: &str = "is not a finite number";

/// A refusal of a setting or of initialisation must come from the validation of a parameter,
/// with a message that names it and its range, not from the finiteness guard: a value that
/// only the guard stops is a root cause still to fix (steps may legitimately overflow, e.g.
/// under a huge force, and are not checked here).
fn check_refusal_names_a_parameter(inst: &Inst, what: &str, findings: &mut Findings) {
    for r in errors(&inst.logs()) {
        if r.message.contains(GUARD) {
            findings.add(format!(
                "{what}: refused only by the finiteness guard: {}",
                r.message
            ));
        }
    }
}

/// Checks the status of a call that may refuse: Error needs a log line; Discard the protocol.
fn check_status(inst: &Inst, s: Status, what: &str, findings: &mut Findings) {
    match s {
        Status::Ok | Status::Warning => {}
        Status::Error => {
            if errors(&inst.logs()).is_empty() {
                findings.add(format!("{what}: fmi2Error without a log line"));
            }
        }
        Status::Discard => {
            if inst.get_boolean_status(StatusKind::Terminated) != Ok(true) {
                findings.add(format!("{what}: fmi2Discard without fmi2Terminated"));
            }
        }
        other => findings.add(format!("{what}: returned {other}")),
    }
}

/// The steps of `STEPS` from the current time: every OK step must leave finite values, a
/// discarded one the instance at its communication point with finite values.
fn step_and_check(inst: &mut Inst, what: &str, findings: &mut Findings) {
    for h in STEPS {
        let Ok(t) = inst.get_real(&[vr("time")]).map(|v| v[0]) else {
            findings.add(format!("{what}: time not readable"));
            return;
        };
        let s = inst.do_step(t, h, true);
        let step = format!("{what}, fmi2DoStep({t:e}, {h:e})");
        check_status(inst, s, &step, findings);
        check_reals(inst, &step, findings);
        if s == Status::Discard {
            match inst.get_real_status(StatusKind::LastSuccessfulTime) {
                Ok(last) if last == t => {}
                other => findings.add(format!(
                    "{step}: discarded, fmi2LastSuccessfulTime {other:?} is not the communication point {t}"
                )),
            }
            return;
        }
        if s != Status::Ok {
            return;
        }
    }
}

fn apply(inst: &mut Inst, ctx: &Context, what: &str, findings: &mut Findings) -> bool {
    for (n, v) in &ctx.settings {
        let s = set(inst, n, *v);
        if s != Status::Ok {
            findings.add(format!("{what}: setting context {n} = {v:?} returned {s}"));
            return false;
        }
    }
    true
}

/// A parameter or input set before initialisation, then initialisation and the steps.
fn scan_before_init(ctx: &Context, var: &Var, x: f64, findings: &mut Findings) {
    let what = format!("[{}] {} = {x:e} before initialisation", ctx.label, var.name);
    let mut inst = instantiate("scan");
    if !apply(&mut inst, ctx, &what, findings) {
        return;
    }
    let s = inst.set_real(&[var.vr], &[x]);
    check_status(&inst, s, &format!("{what}: fmi2SetReal"), findings);
    if s != Status::Ok {
        return;
    }
    let s = inst.setup_experiment(None, 0.0, None);
    check_status(&inst, s, &format!("{what}: fmi2SetupExperiment"), findings);
    let s = inst.enter_initialization_mode();
    check_status(
        &inst,
        s,
        &format!("{what}: fmi2EnterInitializationMode"),
        findings,
    );
    check_reals(&inst, &format!("{what}, initialisation mode"), findings);
    let s = inst.exit_initialization_mode();
    check_status(
        &inst,
        s,
        &format!("{what}: fmi2ExitInitializationMode"),
        findings,
    );
    if s != Status::Ok {
        check_refusal_names_a_parameter(&inst, &what, findings);
        return;
    }
    check_reals(&inst, &format!("{what}, after initialisation"), findings);
    step_and_check(&mut inst, &what, findings);
}

/// An input or tunable parameter set during the run (after one normal step), then the steps.
fn scan_during_run(ctx: &Context, var: &Var, x: f64, findings: &mut Findings) {
    let what = format!("[{}] {} = {x:e} during the run", ctx.label, var.name);
    let mut inst = instantiate("scan");
    if !apply(&mut inst, ctx, &what, findings) {
        return;
    }
    for s in [
        inst.setup_experiment(None, 0.0, None),
        inst.enter_initialization_mode(),
        inst.exit_initialization_mode(),
        inst.do_step(0.0, 1e-3, true),
    ] {
        if s != Status::Ok {
            findings.add(format!("{what}: the context does not run ({s})"));
            return;
        }
    }
    let before = inst.get_real(&[vr("y1"), vr("a2")]);
    let s = inst.set_real(&[var.vr], &[x]);
    check_status(&inst, s, &format!("{what}: fmi2SetReal"), findings);
    check_reals(&inst, &format!("{what}, after fmi2SetReal"), findings);
    if s != Status::Ok {
        check_refusal_names_a_parameter(&inst, &what, findings);
        // A refused value changes nothing.
        let after = inst.get_real(&[vr("y1"), vr("a2")]);
        if before != after {
            findings.add(format!(
                "{what}: refused, but the outputs changed ({before:?} -> {after:?})"
            ));
        }
        return;
    }
    step_and_check(&mut inst, &what, findings);
}

#[test]
fn no_settable_real_at_or_next_to_its_bounds_gives_ok_with_a_non_finite_value() {
    let m = model();
    let settable: Vec<&Var> = m.filter(|v| {
        v.base == Base::Real && matches!(v.causality, Causality::Parameter | Causality::Input)
    });
    assert!(settable.len() >= 30, "{} settable Reals", settable.len());
    let mut findings = Findings::default();
    let mut cases = 0;
    for ctx in contexts() {
        for var in &settable {
            for x in scan_values(var) {
                scan_before_init(&ctx, var, x, &mut findings);
                cases += 1;
                let during =
                    var.causality == Causality::Input || var.variability == Variability::Tunable;
                if during {
                    scan_during_run(&ctx, var, x, &mut findings);
                    cases += 1;
                }
            }
        }
    }
    println!(
        "boundary scan: {cases} cases, {} findings",
        findings.0.len()
    );
    assert!(
        findings.0.is_empty(),
        "{} findings:\n{}",
        findings.0.len(),
        findings.0.join("\n")
    );
}

#[test]
fn no_integer_parameter_at_its_extremes_gives_ok_with_a_non_finite_value() {
    // The Integer parameters (the road seed) at the ends of their type and around 0, and every
    // Enumeration at its declared items and one past each end, in every context.
    let m = model();
    let ints: Vec<&Var> =
        m.filter(|v| v.base == Base::Integer && v.causality == Causality::Parameter);
    assert!(ints.iter().any(|v| v.name == "seed"));
    let mut findings = Findings::default();
    let mut cases = 0;
    for ctx in contexts() {
        for var in &ints {
            let values: Vec<i32> = match &var.enum_type {
                Some(ty) => {
                    let items: Vec<i32> = lunar_rover::model_description::enum_type(ty)
                        .expect("declared type")
                        .items
                        .iter()
                        .map(|i| i.value)
                        .collect();
                    let (lo, hi) = (items[0], items[items.len() - 1]);
                    [lo - 1].into_iter().chain(items).chain([hi + 1]).collect()
                }
                None => vec![i32::MIN, i32::MIN + 1, -1, 0, 1, i32::MAX - 1, i32::MAX],
            };
            for x in values {
                let what = format!("[{}] {} = {x} before initialisation", ctx.label, var.name);
                let mut inst = instantiate("scan");
                if !apply(&mut inst, &ctx, &what, &mut findings) {
                    continue;
                }
                cases += 1;
                let s = inst.set_integer(&[var.vr], &[x]);
                check_status(&inst, s, &format!("{what}: fmi2SetInteger"), &mut findings);
                if s != Status::Ok {
                    continue;
                }
                for s in [
                    inst.setup_experiment(None, 0.0, None),
                    inst.enter_initialization_mode(),
                ] {
                    check_status(&inst, s, &what, &mut findings);
                }
                check_reals(
                    &inst,
                    &format!("{what}, initialisation mode"),
                    &mut findings,
                );
                let s = inst.exit_initialization_mode();
                check_status(
                    &inst,
                    s,
                    &format!("{what}: fmi2ExitInitializationMode"),
                    &mut findings,
                );
                if s != Status::Ok {
                    check_refusal_names_a_parameter(&inst, &what, &mut findings);
                    continue;
                }
                check_reals(
                    &inst,
                    &format!("{what}, after initialisation"),
                    &mut findings,
                );
                step_and_check(&mut inst, &what, &mut findings);
            }
        }
    }
    println!("integer scan: {cases} cases, {} findings", findings.0.len());
    assert!(
        findings.0.is_empty(),
        "{} findings:\n{}",
        findings.0.len(),
        findings.0.join("\n")
    );
}

#[test]
fn the_scan_covers_both_sides_of_every_declared_end() {
    let k = model().var("k");
    let v = scan_values(k);
    let (lo, hi) = (k.min.unwrap(), k.max.unwrap());
    for x in [
        lo,
        hi,
        lo.next_down(),
        lo.next_up(),
        hi.next_down(),
        hi.next_up(),
    ] {
        assert!(v.contains(&x), "{x} missing from {v:?}");
    }
    let n00 = model().var("n00");
    let v = scan_values(n00);
    if n00.min.unwrap() <= 0.0 {
        assert!(v.contains(&f64::from_bits(1)), "{v:?}");
    }
    // A side without a declared end is scanned at the largest finite number.
    for v in model().filter(|v| v.base == Base::Real && v.is_settable_kind()) {
        if v.max.is_none() {
            assert!(scan_values(v).contains(&f64::MAX), "{}", v.name);
        }
        if v.min.is_none() {
            assert!(scan_values(v).contains(&-f64::MAX), "{}", v.name);
        }
    }
}
