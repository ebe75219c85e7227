//! The four structs of a model module (`Params`, `Inputs`, `Outputs`, `Calculated`): one
//! documented field per variable of the group, `Default` from the start values, the declared-
//! range checks of `Params` and `Inputs`, and the accessors by table index (and, for `Outputs`
//! and `Calculated`, by name) that the FMI layer uses.

use super::lit;
use crate::table::*;
use std::fmt::Write as _;

/// What a generated struct holds.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Group {
    Params,
    Inputs,
    Outputs,
    Calculated,
}

impl Group {
    pub(super) const ALL: [Group; 4] = [
        Group::Params,
        Group::Inputs,
        Group::Outputs,
        Group::Calculated,
    ];

    fn name(self) -> &'static str {
        match self {
            Group::Params => "Params",
            Group::Inputs => "Inputs",
            Group::Outputs => "Outputs",
            Group::Calculated => "Calculated",
        }
    }

    fn holds(self, v: &Variable) -> bool {
        matches!(
            (self, v.causality),
            (Group::Params, Causality::Parameter)
                | (Group::Inputs, Causality::Input)
                | (Group::Outputs, Causality::Output)
                | (Group::Calculated, Causality::CalculatedParameter)
        )
    }

    fn doc(self, model: &str) -> String {
        match self {
            Group::Params => {
                format!("The parameters of {model}, in SI units; `Default` gives the start values.")
            }
            Group::Inputs => {
                format!("The inputs of {model}, in SI units; `Default` gives the start values.")
            }
            Group::Outputs => format!(
                "The outputs of {model} at one instant, in SI units. The local variables (the \
                 continuous states that are no outputs and the state derivatives) are in no \
                 struct: `real` gives `None` for them; `state_position` and \
                 `derivative_position` place them in the continuous-state vector."
            ),
            Group::Calculated => format!(
                "The calculated parameters of {model} (fixed by the parameters, or by the tunable ones), in SI units."
            ),
        }
    }
}

/// The Rust type of a variable's field.
pub(super) fn rust_type(v: &Variable) -> String {
    match v.base {
        BaseType::Real => "f64".into(),
        BaseType::Integer => "i32".into(),
        BaseType::Boolean => "bool".into(),
        BaseType::Enumeration(t) => t.into(),
    }
}

/// The doc comment of a variable's field.
fn field_doc(v: &Variable) -> String {
    let mut d = v.description.to_string();
    if let Some(u) = v.unit
        && u != "1"
    {
        write!(d, ", {u}").unwrap();
    }
    let range = match (v.min, v.max) {
        (Some(lo), Some(hi)) => format!(", declared {lo} ..= {hi}"),
        (Some(lo), None) => format!(", declared >= {lo}"),
        (None, Some(hi)) => format!(", declared <= {hi}"),
        (None, None) => String::new(),
    };
    format!("{d} (FMI `{}`, {}{range}).", v.name, v.variability.as_str())
}

/// The allowed range of a declared range check, as the error states it.
fn allowed(v: &Variable) -> Option<String> {
    let name = v.name;
    match (v.min, v.max) {
        (Some(lo), Some(hi)) => Some(format!("{lo} <= {name} <= {hi}")),
        (Some(lo), None) => Some(format!("{name} >= {lo}")),
        (None, Some(hi)) => Some(format!("{name} <= {hi}")),
        (None, None) => None,
    }
}

/// Writes `pub struct <group>` with its `Default`, range checks and accessors.
pub(super) fn write_struct(s: &mut String, t: &ModelTable, group: Group) {
    let rows: Vec<(usize, &Variable)> = t
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| group.holds(v))
        .collect();
    if rows.is_empty() {
        return;
    }
    let name = group.name();
    let copy = if rows
        .iter()
        .all(|(_, v)| !matches!(v.base, BaseType::Enumeration(_)))
    {
        "Copy, "
    } else {
        ""
    };
    writeln!(s, "/// {}", group.doc(t.model_identifier)).unwrap();
    writeln!(s, "#[derive(Clone, {copy}Debug, PartialEq)]").unwrap();
    writeln!(s, "pub struct {name} {{").unwrap();
    for (_, v) in &rows {
        writeln!(s, "    /// {}", field_doc(v)).unwrap();
        writeln!(s, "    pub {}: {},", v.field_name(), rust_type(v)).unwrap();
    }
    writeln!(s, "}}\n").unwrap();

    // Default: start values (parameters, inputs) or zero (outputs, calculated parameters).
    writeln!(s, "impl Default for {name} {{").unwrap();
    writeln!(s, "    fn default() -> Self {{").unwrap();
    writeln!(s, "        {name} {{").unwrap();
    for (_, v) in &rows {
        let value = match (v.base, v.start) {
            (BaseType::Real, Some(Start::Real(x))) => lit(x),
            (BaseType::Real, _) => "0.0".into(),
            (BaseType::Integer, Some(Start::Integer(i))) => i.to_string(),
            (BaseType::Integer, _) => "0".into(),
            (BaseType::Boolean, Some(Start::Boolean(b))) => b.to_string(),
            (BaseType::Boolean, _) => "false".into(),
            (BaseType::Enumeration(ty), Some(Start::Enumeration(i))) => {
                let item = t
                    .enum_type(ty)
                    .and_then(|e| e.item_by_value(i))
                    .map(|it| variant_name(it.name))
                    .unwrap_or_else(|| "MISSING_ITEM".into());
                format!("{ty}::{item}")
            }
            (BaseType::Enumeration(ty), _) => {
                let first = t
                    .enum_type(ty)
                    .and_then(|e| e.items.first())
                    .map(|it| variant_name(it.name))
                    .unwrap_or_else(|| "MISSING_ITEM".into());
                format!("{ty}::{first}")
            }
        };
        writeln!(s, "            {}: {value},", v.field_name()).unwrap();
    }
    writeln!(s, "        }}\n    }}\n}}\n").unwrap();

    writeln!(s, "impl {name} {{").unwrap();
    if matches!(group, Group::Params | Group::Inputs) {
        writeln!(
            s,
            "    /// Checks every Real against its declared range (and that it is finite); the error \
             names the first variable outside, its value and the range."
        )
        .unwrap();
        writeln!(
            s,
            "    pub fn check_declared_ranges(&self) -> Result<(), crate::error::ParamError> {{"
        )
        .unwrap();
        for (_, v) in &rows {
            if v.base != BaseType::Real {
                continue;
            }
            let f = v.field_name();
            writeln!(s, "        if !self.{f}.is_finite() {{").unwrap();
            writeln!(
                s,
                "            return Err(crate::error::ParamError::new({:?}, self.{f}, \"a finite number\"));",
                v.name
            )
            .unwrap();
            writeln!(s, "        }}").unwrap();
            if let Some(range) = allowed(v) {
                let mut conds = Vec::new();
                if let Some(lo) = v.min {
                    conds.push(format!("self.{f} < {}", lit(lo)));
                }
                if let Some(hi) = v.max {
                    conds.push(format!("self.{f} > {}", lit(hi)));
                }
                writeln!(s, "        if {} {{", conds.join(" || ")).unwrap();
                writeln!(
                    s,
                    "            return Err(crate::error::ParamError::new({:?}, self.{f}, {range:?}));",
                    v.name
                )
                .unwrap();
                writeln!(s, "        }}").unwrap();
            }
        }
        writeln!(s, "        Ok(())\n    }}\n").unwrap();
    }
    // Accessors by table index.
    let reals: Vec<_> = rows
        .iter()
        .filter(|(_, v)| v.base == BaseType::Real)
        .collect();
    let ints: Vec<_> = rows
        .iter()
        .filter(|(_, v)| matches!(v.base, BaseType::Integer | BaseType::Enumeration(_)))
        .collect();
    let bools: Vec<_> = rows
        .iter()
        .filter(|(_, v)| v.base == BaseType::Boolean)
        .collect();
    writeln!(
        s,
        "    /// The Real variable at `index` of the table (`None`: not a Real of this struct)."
    )
    .unwrap();
    writeln!(s, "    pub fn real(&self, index: usize) -> Option<f64> {{").unwrap();
    writeln!(s, "        match index {{").unwrap();
    for (i, v) in &reals {
        writeln!(s, "            {i} => Some(self.{}),", v.field_name()).unwrap();
    }
    writeln!(s, "            _ => None,\n        }}\n    }}\n").unwrap();
    if matches!(group, Group::Params | Group::Inputs) {
        writeln!(
            s,
            "    /// Sets the Real variable at `index` of the table; false if it is none of this struct."
        )
        .unwrap();
        writeln!(
            s,
            "    pub fn set_real(&mut self, index: usize, value: f64) -> bool {{"
        )
        .unwrap();
        writeln!(s, "        match index {{").unwrap();
        for (i, v) in &reals {
            writeln!(s, "            {i} => self.{} = value,", v.field_name()).unwrap();
        }
        writeln!(
            s,
            "            _ => return false,\n        }}\n        true\n    }}\n"
        )
        .unwrap();
    }
    if !ints.is_empty() || matches!(group, Group::Params) {
        writeln!(
            s,
            "    /// The Integer or Enumeration variable at `index` of the table (an item's value)."
        )
        .unwrap();
        writeln!(
            s,
            "    pub fn integer(&self, index: usize) -> Option<i32> {{"
        )
        .unwrap();
        if ints.is_empty() {
            writeln!(s, "        let _ = index;\n        None\n    }}\n").unwrap();
        } else {
            writeln!(s, "        match index {{").unwrap();
            for (i, v) in &ints {
                let f = v.field_name();
                match v.base {
                    BaseType::Enumeration(_) => {
                        writeln!(s, "            {i} => Some(self.{f}.value()),").unwrap()
                    }
                    _ => writeln!(s, "            {i} => Some(self.{f}),").unwrap(),
                }
            }
            writeln!(s, "            _ => None,\n        }}\n    }}\n").unwrap();
        }
        if matches!(group, Group::Params | Group::Inputs) {
            writeln!(
                s,
                "    /// Sets the Integer or Enumeration variable at `index` of the table: `Ok(false)` if it \
                 is none of this struct, an error naming the items if `value` is no item."
            )
            .unwrap();
            writeln!(
                s,
                "    pub fn set_integer(&mut self, index: usize, value: i32) -> Result<bool, String> {{"
            )
            .unwrap();
            if ints.is_empty() {
                // A model without Integer parameters: nothing to set.
                writeln!(
                    s,
                    "        let _ = (index, value);\n        Ok(false)\n    }}\n"
                )
                .unwrap();
            } else {
                writeln!(s, "        match index {{").unwrap();
            }
            for (i, v) in &ints {
                let f = v.field_name();
                match v.base {
                    BaseType::Enumeration(ty) => {
                        writeln!(
                            s,
                            "            {i} => self.{f} = {ty}::from_value(value).ok_or_else(|| {ty}::not_an_item({:?}, value))?,",
                            v.name
                        )
                        .unwrap();
                    }
                    _ => writeln!(s, "            {i} => self.{f} = value,").unwrap(),
                }
            }
            if !ints.is_empty() {
                writeln!(
                    s,
                    "            _ => return Ok(false),\n        }}\n        Ok(true)\n    }}\n"
                )
                .unwrap();
            }
        }
    }
    if !bools.is_empty() {
        writeln!(s, "    /// The Boolean variable at `index` of the table.").unwrap();
        writeln!(
            s,
            "    pub fn boolean(&self, index: usize) -> Option<bool> {{"
        )
        .unwrap();
        writeln!(s, "        match index {{").unwrap();
        for (i, v) in &bools {
            writeln!(s, "            {i} => Some(self.{}),", v.field_name()).unwrap();
        }
        writeln!(s, "            _ => None,\n        }}\n    }}\n").unwrap();
    }
    if matches!(group, Group::Outputs | Group::Calculated) {
        writeln!(s, "    /// Every Real with its FMI name, in table order.").unwrap();
        writeln!(
            s,
            "    pub fn reals(&self) -> [(&'static str, f64); {}] {{",
            reals.len()
        )
        .unwrap();
        let list: Vec<String> = reals
            .iter()
            .map(|(_, v)| format!("({:?}, self.{})", v.name, v.field_name()))
            .collect();
        writeln!(s, "        [{}]\n    }}\n", list.join(", ")).unwrap();
        writeln!(
            s,
            "    /// The variable called `name` (its FMI name; a Boolean as 0 or 1)."
        )
        .unwrap();
        writeln!(s, "    pub fn get(&self, name: &str) -> Option<f64> {{").unwrap();
        writeln!(s, "        match name {{").unwrap();
        for (_, v) in &rows {
            let f = v.field_name();
            match v.base {
                BaseType::Boolean => writeln!(
                    s,
                    "            {:?} => Some(f64::from(u8::from(self.{f}))),",
                    v.name
                )
                .unwrap(),
                _ => writeln!(s, "            {:?} => Some(self.{f}),", v.name).unwrap(),
            }
        }
        writeln!(s, "            _ => None,\n        }}\n    }}\n").unwrap();
        writeln!(
            s,
            "    /// The first Real that is not finite, with its FMI name (`None`: all are)."
        )
        .unwrap();
        writeln!(
            s,
            "    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {{"
        )
        .unwrap();
        writeln!(
            s,
            "        // A sum is finite when every term is (short of overflow): the search only then."
        )
        .unwrap();
        let sum: Vec<String> = reals
            .iter()
            .map(|(_, v)| format!("self.{}", v.field_name()))
            .collect();
        if sum.is_empty() {
            writeln!(s, "        None\n    }}").unwrap();
        } else {
            writeln!(s, "        if ({}).is_finite() {{", sum.join(" + ")).unwrap();
            writeln!(s, "            return None;\n        }}").unwrap();
            writeln!(
                s,
                "        self.reals().into_iter().find(|(_, x)| !x.is_finite())\n    }}"
            )
            .unwrap();
        }
    }
    writeln!(s, "}}\n").unwrap();
}
