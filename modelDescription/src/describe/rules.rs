//! The FMI 2.0 rules a model table is checked against ([`validate`]): units, enumerations,
//! log categories, dependencies, derivatives and each variable's base type, bounds, causality,
//! variability, initial and start, and the Rust identifiers of the bindings.

use crate::table::*;
use std::collections::HashSet;

const RUST_KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "try", "typeof", "unsized", "virtual", "yield",
];

fn is_rust_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    first_ok
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && name != "_"
        && !RUST_KEYWORDS.contains(&name)
}

/// Checks `t` against the FMI 2.0 rules the XSD and fmpy check (and the rules of the Rust
/// bindings: names and fields that are Rust identifiers); the error lists every violation.
pub fn validate(t: &ModelTable) -> Result<(), String> {
    let mut errors = Vec::new();
    validate_units(t, &mut errors);
    validate_enums(t, &mut errors);
    let mut names = HashSet::new();
    for c in t.log_categories {
        if !names.insert(c.name) {
            errors.push(format!("log category {} declared twice", c.name));
        }
    }
    validate_dependencies(t, &mut errors);
    validate_derivatives(t, &mut errors);
    let mut names = HashSet::new();
    let mut idents = HashSet::new();
    let mut used_units = HashSet::new();
    for v in t.variables {
        if !names.insert(v.name) {
            errors.push(format!("variable {} declared twice", v.name));
        }
        if v.has_field() && (!is_rust_identifier(v.field_name()) || !is_snake_case(v.field_name()))
        {
            errors.push(format!(
                "variable {}: field {} is not a snake-case Rust identifier (give one with .field())",
                v.name,
                v.field_name()
            ));
        }
        let ident = v.rust_ident();
        if !is_rust_identifier(&ident) {
            errors.push(format!(
                "variable name {} is not a usable Rust identifier (nor der(<identifier>))",
                v.name
            ));
        } else if !idents.insert(ident.clone()) {
            errors.push(format!(
                "variable {}: its Rust identifier {ident} is another variable's",
                v.name
            ));
        }
        if let Some(u) = v.unit {
            used_units.insert(u);
        }
        validate_variable(t, v, &mut errors);
    }
    let independents = t
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .count();
    if independents != 1 {
        errors.push(format!(
            "{independents} independent variables, exactly 1 required"
        ));
    }
    for u in t.units {
        if !used_units.contains(u.name) {
            errors.push(format!(
                "unit {} is declared but no variable uses it",
                u.name
            ));
        }
    }
    let e = t.default_experiment;
    let times_ok = [e.start_time, e.stop_time, e.step_size, e.tolerance]
        .iter()
        .all(|x| x.is_finite());
    if !times_ok || e.stop_time <= e.start_time || e.step_size <= 0.0 || e.tolerance <= 0.0 {
        errors.push(format!(
            "the default experiment {e:?} is not a valid experiment"
        ));
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "invalid variable table of {}:\n  {}",
            t.model_identifier,
            errors.join("\n  ")
        ))
    }
}

/// Dependencies: declared by outputs and derivatives only, each a distinct input or continuous
/// state of the table.
fn validate_dependencies(t: &ModelTable, errors: &mut Vec<String>) {
    for v in t.variables {
        let Some(knowns) = v.dependencies else {
            continue;
        };
        if v.causality != Causality::Output && v.derivative_of.is_none() {
            errors.push(format!(
                "{}: only outputs and derivatives declare dependencies",
                v.name
            ));
        }
        let mut seen = HashSet::new();
        for name in knowns {
            if !seen.insert(*name) {
                errors.push(format!("{}: dependency '{name}' listed twice", v.name));
            }
            let is_input = t
                .variable(name)
                .is_some_and(|(_, u)| u.causality == Causality::Input);
            if !is_input && !t.is_state(name) {
                errors.push(format!(
                    "{}: dependency '{name}' is neither an input nor a continuous state",
                    v.name
                ));
            }
        }
    }
}

/// Derivatives: `der(<state>)` of a distinct continuous Real output or local, themselves
/// continuous Real locals or outputs, only where the table declares Model Exchange.
fn validate_derivatives(t: &ModelTable, errors: &mut Vec<String>) {
    let mut states = HashSet::new();
    for v in t.variables {
        let Some(state) = v.derivative_of else {
            continue;
        };
        let mut err = |m: String| errors.push(format!("{}: {m}", v.name));
        if t.model_exchange.is_none() {
            err("a derivative in a table without Model Exchange".into());
        }
        if v.name != format!("der({state})") {
            err(format!(
                "the derivative of {state} must be called der({state})"
            ));
        }
        let continuous_real = |u: &Variable| {
            u.base == BaseType::Real
                && u.variability == Variability::Continuous
                && matches!(u.causality, Causality::Output | Causality::Local)
        };
        if !continuous_real(v) {
            err("a derivative must be a continuous Real output or local".into());
        }
        match t.variable(state) {
            None => err(format!("state {state} is not declared")),
            Some((_, s)) if !continuous_real(s) => err(format!(
                "state {state} is not a continuous Real output or local"
            )),
            Some(_) => {}
        }
        if !states.insert(state) {
            err(format!("state {state} has a second derivative"));
        }
    }
}

fn validate_units(t: &ModelTable, errors: &mut Vec<String>) {
    let mut names = HashSet::new();
    for u in t.units {
        if !names.insert(u.name) {
            errors.push(format!("unit {} declared twice", u.name));
        }
        let mut display_names = HashSet::new();
        for d in u.display_units {
            if !display_names.insert(d.name) {
                errors.push(format!(
                    "display unit {} declared twice under {}",
                    d.name, u.name
                ));
            }
            if !d.factor.is_finite() || d.factor == 0.0 || !d.offset.is_finite() {
                errors.push(format!(
                    "display unit {} has factor {} offset {}",
                    d.name, d.factor, d.offset
                ));
            }
        }
        if let Some(b) = u.base
            && (!b.factor.is_finite() || b.factor == 0.0 || !b.offset.is_finite())
        {
            errors.push(format!(
                "unit {} has base factor {} offset {}",
                u.name, b.factor, b.offset
            ));
        }
    }
}

fn validate_enums(table: &ModelTable, errors: &mut Vec<String>) {
    let mut names = HashSet::new();
    for t in table.enum_types {
        if !names.insert(t.name) {
            errors.push(format!("enumeration type {} declared twice", t.name));
        }
        let mut items = HashSet::new();
        for (i, item) in t.items.iter().enumerate() {
            if !items.insert(item.name) {
                errors.push(format!("{}: item {} declared twice", t.name, item.name));
            }
            if usize::try_from(item.value).ok() != Some(i + 1) {
                errors.push(format!(
                    "{}: item {} has value {}, items must be numbered 1, 2, ... in order",
                    t.name, item.name, item.value
                ));
            }
        }
        if t.items.is_empty() {
            errors.push(format!("enumeration type {} has no items", t.name));
        }
    }
}

fn validate_variable(t: &ModelTable, v: &Variable, errors: &mut Vec<String>) {
    let name = v.name;
    let mut err = |m: String| errors.push(format!("{name}: {m}"));
    // base type vs variability, unit, start type
    match v.base {
        BaseType::Real => {
            match v.unit {
                None if v.causality == Causality::Local => {}
                None => err("Real variable without unit".into()),
                Some(u) => match t.unit(u) {
                    None => err(format!("unit {u} is not declared in the table's units")),
                    Some(unit) => {
                        if let Some(d) = v.display_unit
                            && !unit.display_units.iter().any(|x| x.name == d)
                        {
                            err(format!("display unit {d} is not declared under unit {u}"));
                        }
                    }
                },
            }
            if matches!(v.start, Some(s) if !matches!(s, Start::Real(_))) {
                err("Real variable with a non-Real start".into());
            }
        }
        BaseType::Integer | BaseType::Boolean | BaseType::Enumeration(_) => {
            if v.variability == Variability::Continuous {
                err("Integer, Boolean and Enumeration variables cannot be continuous".into());
            }
            if v.unit.is_some() || v.display_unit.is_some() {
                err("only Real variables carry a unit".into());
            }
            let start_ok = matches!(
                (v.base, v.start),
                (_, None)
                    | (BaseType::Integer, Some(Start::Integer(_)))
                    | (BaseType::Boolean, Some(Start::Boolean(_)))
                    | (BaseType::Enumeration(_), Some(Start::Enumeration(_)))
            );
            if !start_ok {
                err("start value of the wrong type".into());
            }
        }
    }
    if let BaseType::Enumeration(name) = v.base {
        match t.enum_type(name) {
            None => err(format!(
                "enumeration type {name} is not declared in the table's enum_types"
            )),
            Some(ty) => {
                if let Some(Start::Enumeration(s)) = v.start
                    && ty.item_by_value(s).is_none()
                {
                    err(format!("start {s} is not an item value of {name}"));
                }
            }
        }
        if v.min.is_some() || v.max.is_some() {
            err("Enumeration bounds come from the type; give no min/max".into());
        }
    }
    if v.base == BaseType::Boolean && (v.min.is_some() || v.max.is_some()) {
        err("Boolean variables have no min/max".into());
    }
    // bounds
    for bound in [v.min, v.max].into_iter().flatten() {
        if !bound.is_finite() {
            err(format!("bound {bound} is not finite"));
        }
        if v.base == BaseType::Integer && (bound.fract() != 0.0 || bound.abs() > i32::MAX as f64) {
            err(format!("Integer bound {bound} is not a 32-bit integer"));
        }
    }
    if let (Some(lo), Some(hi)) = (v.min, v.max)
        && lo > hi
    {
        err(format!("min {lo} > max {hi}"));
    }
    let start_num = match v.start {
        Some(Start::Real(x)) => Some(x),
        Some(Start::Integer(i)) | Some(Start::Enumeration(i)) => Some(f64::from(i)),
        _ => None,
    };
    if let Some(x) = start_num {
        if !x.is_finite() {
            err(format!("start {x} is not finite"));
        }
        if v.min.is_some_and(|lo| x < lo) || v.max.is_some_and(|hi| x > hi) {
            err(format!("start {x} outside [{:?}, {:?}]", v.min, v.max));
        }
    }
    // causality / variability / initial / start
    let has_start = v.start.is_some();
    match v.causality {
        Causality::Independent => {
            if v.base != BaseType::Real || v.variability != Variability::Continuous {
                err("the independent variable must be a continuous Real".into());
            }
            if has_start || v.initial.is_some() {
                err("the independent variable has neither start nor initial".into());
            }
        }
        Causality::Parameter => {
            if !matches!(v.variability, Variability::Fixed | Variability::Tunable) {
                err("a parameter must be fixed or tunable".into());
            }
            if v.initial != Some(Initial::Exact) || !has_start {
                err("a parameter needs initial=\"exact\" and a start".into());
            }
        }
        Causality::CalculatedParameter => {
            if !matches!(v.variability, Variability::Fixed | Variability::Tunable) {
                err("a calculatedParameter must be fixed or tunable".into());
            }
            match v.initial {
                Some(Initial::Calculated) if !has_start => {}
                Some(Initial::Approx) if has_start => {}
                _ => err(
                    "a calculatedParameter is calculated without start or approx with one".into(),
                ),
            }
        }
        Causality::Input => {
            if !matches!(
                v.variability,
                Variability::Discrete | Variability::Continuous
            ) {
                err("an input must be discrete or continuous".into());
            }
            if v.initial.is_some() || !has_start {
                err("an input needs a start and no initial".into());
            }
        }
        Causality::Output => {
            if !matches!(
                v.variability,
                Variability::Discrete | Variability::Continuous
            ) {
                err("an output must be discrete or continuous".into());
            }
            match v.initial {
                Some(Initial::Calculated) if !has_start => {}
                Some(Initial::Exact | Initial::Approx) if has_start => {}
                _ => err("an output is calculated without start, or exact/approx with one".into()),
            }
        }
        Causality::Local => {
            if !matches!(
                v.variability,
                Variability::Discrete | Variability::Continuous
            ) {
                err("a local variable must be discrete or continuous".into());
            }
            match v.initial {
                Some(Initial::Calculated) if !has_start => {}
                Some(Initial::Exact | Initial::Approx) if has_start => {}
                _ => err(
                    "a local variable is calculated without start, or exact/approx with one".into(),
                ),
            }
            if v.field.is_some() {
                err("a local variable binds to no struct field; give no .field()".into());
            }
        }
    }
}

/// Snake case: lower-case letters, digits and underscores.
fn is_snake_case(name: &str) -> bool {
    name.chars()
        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}
