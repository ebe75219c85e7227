//! Looking variables up by name in `lunar_rover::model_description` and turning `--set
//! name=value` into typed settings.

use lunar_rover::model_description::{self as md, BaseKind, BaseType, Causality, Start, Variable};

/// A variable resolved by name: its table row and value reference.
#[derive(Debug, Clone, Copy)]
pub struct Resolved {
    /// The table row.
    pub var: &'static Variable,
    /// Value reference in the space of `var.base.kind()`.
    pub vr: u32,
}

/// Finds `name` (exact, case-sensitive) in the variable table.
pub fn resolve(name: &str) -> Result<Resolved, String> {
    let (index, var) = md::by_name(name)
        .ok_or_else(|| format!("no variable named {name:?} in {}", md::MODEL_IDENTIFIER))?;
    let vr = md::value_reference(index)
        .ok_or_else(|| format!("variable {name:?} has no value reference"))?;
    Ok(Resolved { var, vr })
}

/// Finds `name` and checks it is a Real variable.
pub fn resolve_real(name: &str) -> Result<Resolved, String> {
    let r = resolve(name)?;
    if r.var.base.kind() != BaseKind::Real {
        return Err(format!("variable {name:?} is {:?}, not Real", r.var.base));
    }
    Ok(r)
}

/// A typed value to set before initialisation.
#[derive(Debug, Clone, PartialEq)]
pub enum SetValue {
    /// `fmi2SetReal`.
    Real(f64),
    /// `fmi2SetInteger` (Integer and Enumeration).
    Integer(i32),
}

impl std::fmt::Display for SetValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetValue::Real(x) => write!(f, "{x}"),
            SetValue::Integer(x) => write!(f, "{x}"),
        }
    }
}

/// One `--set name=value`, resolved.
#[derive(Debug, Clone)]
pub struct Setting {
    /// Variable name.
    pub name: String,
    /// Value reference.
    pub vr: u32,
    /// Causality (parameters are set in Instantiated, inputs in Initialization Mode).
    pub causality: Causality,
    /// The value.
    pub value: SetValue,
}

/// Parses `name=value`: Real parameters/inputs take a float, Integer an integer, Enumeration an
/// item name or value (checked against the declared type).
pub fn parse_setting(arg: &str) -> Result<Setting, String> {
    let (name, value) = arg
        .split_once('=')
        .ok_or_else(|| format!("--set expects name=value, got {arg:?}"))?;
    let (name, value) = (name.trim(), value.trim());
    let r = resolve(name)?;
    if !matches!(r.var.causality, Causality::Parameter | Causality::Input) {
        return Err(format!(
            "{name} is a {} and cannot be set",
            r.var.causality.as_str()
        ));
    }
    let value = match r.var.base {
        BaseType::Real => {
            let x: f64 = value
                .parse()
                .map_err(|_| format!("{name}: {value:?} is not a number"))?;
            if !x.is_finite() {
                return Err(format!("{name}: {value:?} is not finite"));
            }
            SetValue::Real(x)
        }
        BaseType::Integer => SetValue::Integer(
            value
                .parse()
                .map_err(|_| format!("{name}: {value:?} is not an integer"))?,
        ),
        BaseType::Enumeration(type_name) => {
            let ty = md::enum_type(type_name)
                .ok_or_else(|| format!("{name}: unknown enumeration type {type_name}"))?;
            let item = match value.parse::<i32>() {
                Ok(v) => ty.item_by_value(v),
                Err(_) => ty.item_by_name(value),
            };
            let item = item.ok_or_else(|| {
                let names: Vec<String> = ty
                    .items
                    .iter()
                    .map(|i| format!("{}={}", i.name, i.value))
                    .collect();
                format!(
                    "{name}: {value:?} is not an item of {type_name} ({})",
                    names.join(", ")
                )
            })?;
            SetValue::Integer(item.value)
        }
        BaseType::Boolean => {
            return Err(format!(
                "{name}: Boolean variables cannot be set with --set"
            ));
        }
    };
    Ok(Setting {
        name: name.to_string(),
        vr: r.vr,
        causality: r.var.causality,
        value,
    })
}

/// The start value as text (enumerations as `item (value)`), "" when there is none.
pub fn start_text(var: &Variable) -> String {
    match (var.start, var.base) {
        (Some(Start::Real(x)), _) => format!("{x}"),
        (Some(Start::Integer(x)), _) => x.to_string(),
        (Some(Start::Boolean(b)), _) => b.to_string(),
        (Some(Start::Enumeration(x)), BaseType::Enumeration(t)) => match md::enum_item(t, x) {
            Some(item) => format!("{} ({x})", item.name),
            None => x.to_string(),
        },
        (Some(Start::Enumeration(x)), _) => x.to_string(),
        (None, _) => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_parse_by_type() {
        let s = parse_setting("k=9000").expect("k");
        assert_eq!(s.value, SetValue::Real(9000.0));
        assert_eq!(s.vr, resolve("k").expect("k").vr);
        let s = parse_setting("contact_model=rigid").expect("enum by name");
        assert_eq!(s.value, SetValue::Integer(1));
        assert_eq!(
            parse_setting("road_class=3").expect("enum by value").value,
            SetValue::Integer(3)
        );
        assert_eq!(
            parse_setting("seed=42").expect("int").value,
            SetValue::Integer(42)
        );
        assert_eq!(
            parse_setting("v=1.5").expect("input").causality,
            Causality::Input
        );
        assert!(parse_setting("contact_model=bogus").is_err());
        assert!(parse_setting("y1=0").is_err(), "outputs cannot be set");
        assert!(parse_setting("nope=1").is_err());
        assert!(parse_setting("k=abc").is_err());
        assert!(parse_setting("k=inf").is_err());
        assert!(parse_setting("k").is_err());
    }
}
