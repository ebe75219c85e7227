//! Case builders of the values, from the model description alone: value references
//! ([`value_reference_cases`]), causality and variability ([`after_initialization_cases`]),
//! non-finite Reals ([`non_finite_cases`]), the declared `min`/`max` ([`declared_bounds_cases`])
//! and enumeration items ([`enumeration_cases`]).

use super::*;
use crate::common::model::Base;
use crate::common::run::errors;
use model_description::schema::{SimpleTypeKind, Variability};

/// The item values of the declared type of Enumeration variable `v`, from `<TypeDefinitions>`.
pub fn enumeration_items(fmu: &WorkspaceFmu, v: &Var) -> Vec<i32> {
    let ty = v.enum_type.as_deref().expect("an Enumeration variable");
    match fmu.model.md.simple_type(ty).map(|t| &t.kind) {
        Some(SimpleTypeKind::Enumeration(e)) => e.items.iter().map(|i| i.value).collect(),
        _ => panic!("{}: no enumeration <SimpleType> {ty}", fmu.id),
    }
}

/// The states a parameter or input `v` may be set in: before and during initialisation, and
/// during the run for inputs and tunable parameters.
fn settable_states(v: &Var) -> Vec<St> {
    let mut states = vec![St::Instantiated, St::InitializationMode];
    if v.causality == Causality::Input || v.variability == Variability::Tunable {
        states.push(St::StepComplete);
    }
    states
}

/// Unknown value references of every type, value references of another type (where the type
/// spaces differ in size), and nvr larger than the model, in initialisation mode and
/// stepComplete.
pub fn value_reference_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let f = fmu.library.functions();
    let m = &fmu.model;
    let unknown_real = m.unused_vr(Base::Real);
    let unknown_int = m.unused_vr(Base::Integer);
    let unknown_bool = m.unused_vr(Base::Boolean);
    let max_real = m.max_vr(Base::Real).expect("Real variables");
    let is = |base: Base, r: u32| m.vars.iter().any(|v| v.base == base && v.vr == r);
    // A Real value reference that is no Integer one, an Integer one that is no Boolean one.
    let real_only = (!is(Base::Integer, max_real)).then_some(max_real);
    let int_only = m.max_vr(Base::Integer).filter(|r| !is(Base::Boolean, *r));
    let strings = m.vars.iter().any(|v| v.base == Base::String);
    // Two Real variables (outputs if there are two) to surround an unknown one, and a Real
    // settable during the run (an input, else a tunable parameter).
    let outputs = m.filter(|v| v.base == Base::Real && v.causality == Causality::Output);
    let reals = if outputs.len() >= 2 {
        outputs
    } else {
        m.filter(|v| v.base == Base::Real)
    };
    let (a, b) = (reals[0], reals[reals.len().min(2) - 1]);
    let (y1, y2, a_name, b_name) = (a.vr, b.vr, a.name.clone(), b.name.clone());
    let real_with = |causality: Causality, variability: Option<Variability>| {
        m.vars.iter().find(move |v| {
            v.base == Base::Real
                && v.causality == causality
                && variability.is_none_or(|x| v.variability == x)
        })
    };
    let during = real_with(Causality::Input, None)
        .or_else(|| real_with(Causality::Parameter, Some(Variability::Tunable)))
        .map(|v| (v.vr, v.start_f64().unwrap_or(0.0), v.name.clone()));
    // Every value reference from 0 to past the largest Real one: the first unknown is named.
    let vrs: Vec<u32> = (0..unknown_real + 3).collect();
    let first_unknown = *vrs
        .iter()
        .find(|r| !is(Base::Real, **r))
        .expect("past the largest");
    let mut cases = Vec::new();
    macro_rules! add {
        ($func:literal, $state:expr, $args:expr, $log:expr, $body:expr) => {
            cases.push(inst_case(
                "value_references",
                $func,
                $state,
                $args,
                Status::Error,
                $log,
                cont(),
                Box::new(move |i: &mut Inst| {
                    let c = i.raw();
                    // SAFETY: live instance, arrays sized for nvr.
                    ($func, st_of(unsafe { $body(c) }))
                }),
            ))
        };
    }
    for s in [St::InitializationMode, St::StepComplete] {
        let num = |x: u32| text(&x.to_string());
        add!(
            "fmi2GetReal",
            s,
            format!("unknown vr {unknown_real}"),
            vec![num(unknown_real)],
            |c| { (f.fmi2GetReal)(c, [unknown_real].as_ptr(), 1, [0.0].as_mut_ptr()) }
        );
        add!(
            "fmi2GetReal",
            s,
            format!("[{a_name}, {unknown_real}, {b_name}]"),
            vec![num(unknown_real)],
            |c| { (f.fmi2GetReal)(c, [y1, unknown_real, y2].as_ptr(), 3, [0.0; 3].as_mut_ptr()) }
        );
        add!(
            "fmi2GetReal",
            s,
            "u32::MAX".to_string(),
            vec![num(u32::MAX)],
            |c| { (f.fmi2GetReal)(c, [u32::MAX].as_ptr(), 1, [0.0].as_mut_ptr()) }
        );
        if let Some((v, x, name)) = during.clone() {
            add!(
                "fmi2SetReal",
                s,
                format!("[{name}, {unknown_real}]"),
                vec![num(unknown_real)],
                |c| { (f.fmi2SetReal)(c, [v, unknown_real].as_ptr(), 2, [x, 1.0].as_ptr()) }
            );
        } else {
            add!(
                "fmi2SetReal",
                s,
                format!("unknown vr {unknown_real}"),
                vec![num(unknown_real)],
                |c| { (f.fmi2SetReal)(c, [unknown_real].as_ptr(), 1, [1.0].as_ptr()) }
            );
        }
        add!(
            "fmi2GetInteger",
            s,
            format!("unknown vr {unknown_int}"),
            vec![num(unknown_int)],
            |c| { (f.fmi2GetInteger)(c, [unknown_int].as_ptr(), 1, [0].as_mut_ptr()) }
        );
        if let Some(r) = real_only {
            add!(
                "fmi2GetInteger",
                s,
                format!("Real-only vr {r}"),
                vec![num(r)],
                |c| { (f.fmi2GetInteger)(c, [r].as_ptr(), 1, [0].as_mut_ptr()) }
            );
            add!(
                "fmi2SetInteger",
                s,
                format!("Real-only vr {r}"),
                vec![num(r)],
                |c| { (f.fmi2SetInteger)(c, [r].as_ptr(), 1, [1].as_ptr()) }
            );
        }
        add!(
            "fmi2GetBoolean",
            s,
            format!("unknown vr {unknown_bool}"),
            vec![num(unknown_bool)],
            |c| { (f.fmi2GetBoolean)(c, [unknown_bool].as_ptr(), 1, [0].as_mut_ptr()) }
        );
        if let Some(r) = int_only {
            add!(
                "fmi2GetBoolean",
                s,
                format!("Integer (no Boolean) vr {r}"),
                vec![num(r)],
                |c| { (f.fmi2GetBoolean)(c, [r].as_ptr(), 1, [0].as_mut_ptr()) }
            );
            add!(
                "fmi2SetBoolean",
                s,
                format!("Integer (no Boolean) vr {r}"),
                vec![num(r)],
                |c| { (f.fmi2SetBoolean)(c, [r].as_ptr(), 1, [1].as_ptr()) }
            );
        }
        if !strings {
            add!(
                "fmi2GetString",
                s,
                "vr 0 (no String variables)".to_string(),
                vec![],
                |c| { (f.fmi2GetString)(c, [0].as_ptr(), 1, [std::ptr::null()].as_mut_ptr()) }
            );
            add!(
                "fmi2SetString",
                s,
                "vr 0 (no String variables)".to_string(),
                vec![],
                |c| { (f.fmi2SetString)(c, [0].as_ptr(), 1, [c"x".as_ptr()].as_ptr()) }
            );
        }
        // nvr larger than the model: every vr 0..n (the continuous states and derivatives
        // are answered in Co-Simulation too), the first unknown one must be named.
        let vrs = vrs.clone();
        let n = vrs.len();
        add!(
            "fmi2GetReal",
            s,
            format!("nvr = {n} > number of Real variables"),
            vec![num(first_unknown)],
            |c| {
                let mut out = vec![0.0; vrs.len()];
                (f.fmi2GetReal)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
            }
        );
    }
    cases
}

/// A different value for parameter or input `v` of `fmu` (for "set after initialization"
/// cases), inside its declared range where it has one: 1.1 times the start (0.5 for a zero
/// start, the middle of the range if that leaves it), another item of an enumeration, the
/// start + 1 of an Integer.
pub fn other_value(fmu: &WorkspaceFmu, v: &Var) -> Value {
    match v.base {
        Base::Real => {
            let s = v.start_f64().expect("start");
            let x = if s == 0.0 { 0.5 } else { s * 1.1 };
            let inside = v.min.is_none_or(|lo| x >= lo) && v.max.is_none_or(|hi| x <= hi);
            Value::Real(match (inside, v.min, v.max) {
                (true, _, _) => x,
                (false, Some(lo), Some(hi)) => 0.5 * (lo + hi),
                (false, _, _) => s,
            })
        }
        Base::Integer => {
            let s = v.start_i32().expect("start");
            Value::Int(match &v.enum_type {
                Some(_) => enumeration_items(fmu, v)
                    .into_iter()
                    .find(|i| *i != s)
                    .unwrap_or(s),
                None => s.saturating_add(1),
            })
        }
        Base::Boolean => Value::Bool(v.start_i32() != Some(1)),
        Base::String => panic!("no String variables expected"),
    }
}

/// Fixed parameters set after initialization, calculated values, constants and `time` set at
/// all (refused, naming the variable, which keeps its value), and inputs and tunable
/// parameters set in stepComplete (accepted).
pub fn after_initialization_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let m = &fmu.model;
    let mut cases = Vec::new();
    for v in
        m.filter(|v| v.causality == Causality::Parameter && v.variability == Variability::Fixed)
    {
        let value = other_value(fmu, v);
        let (func, act) = setter(v, value);
        let holds = Some((v.name.clone(), v.start_f64().expect("start")));
        cases.push(inst_case(
            "set_after_init",
            func,
            St::StepComplete,
            format!("fixed parameter {} = {value:?}", v.name),
            Status::Error,
            vec![word(&v.name)],
            After::Continue { holds },
            act,
        ));
    }
    let calculated = m.filter(|v| {
        matches!(
            v.causality,
            Causality::Output | Causality::CalculatedParameter | Causality::Independent
        ) || v.variability == Variability::Constant
    });
    for v in calculated {
        let value = match v.base {
            Base::Real => Value::Real(1.0),
            Base::Integer => Value::Int(1),
            Base::Boolean => Value::Bool(true),
            Base::String => continue,
        };
        for s in [St::Instantiated, St::InitializationMode, St::StepComplete] {
            let (func, act) = setter(v, value);
            cases.push(inst_case(
                "set_after_init",
                func,
                s,
                format!("{:?} {} = {value:?}", v.causality, v.name),
                Status::Error,
                vec![word(&v.name)],
                cont(),
                act,
            ));
        }
    }
    // Positive controls: inputs and tunable parameters may be set in stepComplete.
    for v in m.filter(|v| {
        (v.causality == Causality::Input)
            || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
    }) {
        let value = other_value(fmu, v);
        let Value::Real(x) = value else { continue };
        let (func, act) = setter(v, value);
        cases.push(inst_case(
            "set_after_init",
            func,
            St::StepComplete,
            format!("{} = {x} (allowed)", v.name),
            Status::Ok,
            vec![],
            After::Continue {
                holds: Some((v.name.clone(), x)),
            },
            act,
        ));
    }
    cases
}

/// NaN and ±inf for every Real parameter and input, before and during initialization, and for
/// inputs and tunable parameters in stepComplete.
pub fn non_finite_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let mut cases = Vec::new();
    for v in fmu
        .model
        .filter(|v| v.base == Base::Real && v.is_settable_kind())
    {
        let changeable_after_init =
            v.causality == Causality::Input || v.variability == Variability::Tunable;
        let mut states = vec![St::Instantiated, St::InitializationMode];
        if changeable_after_init {
            states.push(St::StepComplete);
        }
        for s in states {
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let (func, act) = setter(v, Value::Real(x));
                cases.push(inst_case(
                    "non_finite",
                    func,
                    s,
                    format!("{} = {x}", v.name),
                    Status::Error,
                    vec![word(&v.name), value(x)],
                    After::Continue {
                        holds: Some((v.name.clone(), v.start_f64().expect("start"))),
                    },
                    act,
                ));
            }
        }
    }
    cases
}

/// Sets `var` to a value its declaration allows (an end of its range, an item of its type):
/// fmi2OK, or a refusal by a rule of the model (one line naming the variable that is not the
/// declared-range refusal, e.g. the quarter car's `dx_soil <= r/4` with the default `r`), which
/// is reported as accepted by the declaration and printed as a note.
fn declared_value(var: &Var, value: Value) -> Act {
    let var = var.clone();
    let func = set_function(value);
    Box::new(move |i: &mut Inst| {
        let s = set_var(i, &var, value);
        if s != Status::Error {
            return (func, s);
        }
        let logs = i.logs();
        let lines = errors(&logs);
        let model_rule = lines.len() == 1
            && M::Word(var.name.clone()).found_in(&lines[0].message)
            && !lines[0].message.contains("declared range");
        if model_rule {
            println!(
                "note: {} = {value:?} is declared but refused by a model rule: {}",
                var.name, lines[0].message
            );
            i.take_logs();
            return (func, Status::Ok);
        }
        (func, s)
    })
}

/// Every declared `min`/`max` of a Real or Integer parameter or input: the nearest
/// representable value outside (the next float, or the next integer) refused naming the
/// variable and the value, in every state it may be set in (the instance goes on, the variable
/// at its start value); the ends themselves not refused by the declared range (a rule of the
/// model may refuse them: [`declared_value`]); the instance is reset and run afterwards.
pub fn declared_bounds_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let mut cases = Vec::new();
    let settable = fmu.model.filter(|v| {
        v.is_settable_kind()
            && v.enum_type.is_none()
            && matches!(v.base, Base::Real | Base::Integer)
    });
    for v in settable {
        let as_value = |x: f64| match v.base {
            Base::Real => Value::Real(x),
            _ => Value::Int(x as i32),
        };
        let integer = v.base == Base::Integer;
        let mut outside = Vec::new();
        if let Some(lo) = v.min {
            let below = if integer { lo - 1.0 } else { lo.next_down() };
            if below >= f64::from(i32::MIN) || !integer {
                outside.push(below);
            }
        }
        if let Some(hi) = v.max {
            let above = if integer { hi + 1.0 } else { hi.next_up() };
            if above <= f64::from(i32::MAX) || !integer {
                outside.push(above);
            }
        }
        for &x in &outside {
            for s in settable_states(v) {
                cases.push(range_case(
                    "bounds",
                    s,
                    v,
                    as_value(x),
                    vec![word(&v.name), value(x)],
                ));
            }
        }
        for end in [v.min, v.max].into_iter().flatten() {
            cases.push(inst_case(
                "bounds",
                set_function(as_value(end)),
                St::Instantiated,
                format!(
                    "{} = {end} (a declared end, inside the declared range)",
                    v.name
                ),
                Status::Ok,
                vec![],
                After::Auto { holds: None },
                declared_value(v, as_value(end)),
            ));
        }
    }
    cases
}

/// Every settable Enumeration variable: values that are no item of its type (next to the
/// smallest and the largest item, in the gaps between items, and the ends of the Integer range)
/// refused naming the variable and the value, in every state it may be set in; every item
/// not refused as undeclared by fmi2SetInteger before initialisation (a rule of the model may
/// refuse it: [`declared_value`]).
pub fn enumeration_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let mut cases = Vec::new();
    for v in fmu
        .model
        .filter(|v| v.is_settable_kind() && v.enum_type.is_some())
    {
        let items = enumeration_items(fmu, v);
        let (lo, hi) = (
            *items.iter().min().expect("items"),
            *items.iter().max().expect("items"),
        );
        let mut not_items: Vec<i32> = vec![
            lo.saturating_sub(1),
            hi.saturating_add(1),
            i32::MIN,
            i32::MAX,
        ];
        not_items.extend((lo..hi).filter(|x| !items.contains(x)).take(3));
        not_items.retain(|x| !items.contains(x));
        not_items.sort_unstable();
        not_items.dedup();
        for &x in &not_items {
            for s in settable_states(v) {
                cases.push(range_case(
                    "enumerations",
                    s,
                    v,
                    Value::Int(x),
                    vec![word(&v.name), text(&x.to_string())],
                ));
            }
        }
        for &x in &items {
            cases.push(inst_case(
                "enumerations",
                "fmi2SetInteger",
                St::Instantiated,
                format!("{} = {x} (an item of its type)", v.name),
                Status::Ok,
                vec![],
                After::Auto { holds: None },
                declared_value(v, Value::Int(x)),
            ));
        }
    }
    cases
}

/// Every variable (but Strings) read with the getter of its type, alone, in each state that
/// allows getters (initialisation mode, stepComplete, terminated): fmi2OK (the layer hands out
/// finite values only), and the instance goes on. Initial unknowns may be read in
/// initialisation mode (FMI 2.0, 3.2.3).
pub fn getter_cases(fmu: &'static WorkspaceFmu) -> Vec<Case> {
    let mut cases = Vec::new();
    for v in fmu.model.filter(|v| v.base != Base::String) {
        let func = match v.base {
            Base::Real => "fmi2GetReal",
            Base::Integer => "fmi2GetInteger",
            _ => "fmi2GetBoolean",
        };
        for s in [St::InitializationMode, St::StepComplete, St::Terminated] {
            let var = v.clone();
            cases.push(inst_case(
                "getters",
                func,
                s,
                format!("{:?} {}", v.causality, v.name),
                Status::Ok,
                vec![],
                cont(),
                Box::new(move |i: &mut Inst| {
                    let s = read_var(i, &var).map_or_else(|e| e, |_| Status::Ok);
                    (func, s)
                }),
            ));
        }
    }
    cases
}
