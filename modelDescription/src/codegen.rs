//! The Rust bindings of a model table, as source text for a model crate's `build.rs` to write
//! into `OUT_DIR` and the crate to `include!`.
//!
//! For a table, [`model_module`] writes: the GUID and the model description's text (from the
//! file `build.rs` wrote), the value references (`vr::<name>`) and the lookup tables of the FMI
//! layer, and four structs with one named field per variable, each documented from its row:
//! `Params` (the parameters: Real as `f64`, Integer as `i32`, Enumeration as its enum), `Inputs`,
//! `Outputs` (Real as `f64`, Boolean as `bool`) and `Calculated` (the calculated parameters).
//! `Params` and `Inputs` get their start values as `Default` and a `check_declared_ranges`
//! that refuses a value outside the declared `[min, max]` (or not finite) with an error naming
//! the variable, its value and the range; all four get accessors by table index for the FMI
//! layer (`real`, `set_real`, `integer`, `set_integer`, `boolean`), `Outputs` and `Calculated`
//! also by name (`get`) and the first value that is not finite (`first_non_finite`).
//! The local variables (continuous states that are no outputs, state derivatives) bind to no
//! struct; for Model Exchange the module gives `NUMBER_OF_CONTINUOUS_STATES`,
//! `NUMBER_OF_EVENT_INDICATORS`, `STATE_VRS` and `DERIVATIVE_VRS` (Real value references in
//! state-vector order), `STATE_INDICES` and `DERIVATIVE_INDICES` (table indices) and
//! `state_position` / `derivative_position` (table index to state-vector position). A
//! derivative's `vr` constant is spelled `der_x` for `der(x)`.
//! [`enums_module`] writes the enumerations of several tables, once each: one variant per item
//! (its name in CamelCase), with the item values, names and descriptions.
//!
//! The generated code refers to `crate::error::ParamError` (`ParamError::new(name, value,
//! allowed)`) of the including crate.

use crate::describe::Numbering;
use crate::table::*;
use std::fmt::Write as _;

/// What a generated struct holds.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Group {
    Params,
    Inputs,
    Outputs,
    Calculated,
}

impl Group {
    const ALL: [Group; 4] = [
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

/// A number as Rust source (round-trips bit for bit).
fn lit(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The Rust type of a variable's field.
fn rust_type(v: &Variable) -> String {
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
fn write_struct(s: &mut String, t: &ModelTable, group: Group) {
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

/// The bindings of `t` (numbered `n`, GUID `guid`), whose model description `build.rs` wrote to
/// the file `xml_path`.
pub fn model_module(t: &ModelTable, n: &Numbering, guid: &str, xml_path: &str) -> String {
    let mut s = String::new();
    writeln!(
        s,
        "// Generated by build.rs from the table of {} (model_description). Do not edit.\n",
        t.model_identifier
    )
    .unwrap();
    writeln!(
        s,
        "/// GUID of the model description: FNV-1a 128 of its text written with the guid placeholder."
    )
    .unwrap();
    writeln!(s, "pub const GUID: &str = {guid:?};\n").unwrap();
    writeln!(s, "/// The complete `modelDescription.xml` (UTF-8).").unwrap();
    writeln!(
        s,
        "pub const MODEL_DESCRIPTION_XML: &str = include_str!({xml_path:?});\n"
    )
    .unwrap();
    writeln!(
        s,
        "/// Value references, one constant per variable, named exactly as the FMI variable."
    )
    .unwrap();
    writeln!(s, "pub mod vr {{\n    #![allow(non_upper_case_globals)]").unwrap();
    for (v, vr) in t.variables.iter().zip(&n.vrs) {
        let unit = v.unit.map(|u| format!(", {u}")).unwrap_or_default();
        writeln!(
            s,
            "    /// `{}`: {}{unit} ({}, {}).",
            v.name,
            v.description,
            v.base.element(),
            v.causality.as_str()
        )
        .unwrap();
        writeln!(s, "    pub const {}: u32 = {vr};", v.rust_ident()).unwrap();
    }
    writeln!(s, "}}\n").unwrap();
    let list = |xs: &[usize]| {
        xs.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let vrs: Vec<String> = n.vrs.iter().map(|x| x.to_string()).collect();
    writeln!(
        s,
        "/// Value reference of each variable of the table, in table order."
    )
    .unwrap();
    writeln!(
        s,
        "pub static VARIABLE_VRS: [u32; {}] = [{}];",
        vrs.len(),
        vrs.join(", ")
    )
    .unwrap();
    for (name, space, what) in [
        ("REAL_INDEX", &n.real, "Real"),
        ("INTEGER_INDEX", &n.integer, "Integer (and Enumeration)"),
        ("BOOLEAN_INDEX", &n.boolean, "Boolean"),
    ] {
        writeln!(
            s,
            "/// Table index of each {what} value reference (array index = value reference)."
        )
        .unwrap();
        writeln!(
            s,
            "pub static {name}: [usize; {}] = [{}];",
            space.len(),
            list(space)
        )
        .unwrap();
    }
    let mut by_name: Vec<(&str, usize)> = t
        .variables
        .iter()
        .enumerate()
        .map(|(i, v)| (v.name, i))
        .collect();
    by_name.sort_unstable();
    let by_name: Vec<String> = by_name
        .iter()
        .map(|(k, i)| format!("({k:?}, {i})"))
        .collect();
    writeln!(
        s,
        "/// (name, table index), sorted by name for binary search."
    )
    .unwrap();
    writeln!(
        s,
        "pub static NAME_INDEX: [(&str, usize); {}] = [{}];",
        by_name.len(),
        by_name.join(", ")
    )
    .unwrap();
    writeln!(
        s,
        "/// 1-based `ModelVariables` indices listed in `<ModelStructure><Outputs>`."
    )
    .unwrap();
    writeln!(
        s,
        "pub static OUTPUT_INDICES: [usize; {}] = [{}];",
        n.outputs.len(),
        list(&n.outputs)
    )
    .unwrap();
    writeln!(
        s,
        "/// 1-based `ModelVariables` indices listed in `<ModelStructure><InitialUnknowns>`."
    )
    .unwrap();
    writeln!(
        s,
        "pub static INITIAL_UNKNOWN_INDICES: [usize; {}] = [{}];\n",
        n.initial_unknowns.len(),
        list(&n.initial_unknowns)
    )
    .unwrap();
    write_continuous_states(&mut s, t, n);
    write_model_info(&mut s, t);
    write_real_ids(&mut s, t, n, Causality::Input, "RealInput", "Real inputs");
    write_real_ids(
        &mut s,
        t,
        n,
        Causality::Output,
        "RealOutput",
        "Real outputs",
    );
    for g in Group::ALL {
        write_struct(&mut s, t, g);
    }
    s
}

/// Writes `name`, the enum of the table's Real variables of `causality`: one variant per
/// variable, named as the FMI variable, with `ALL`, `name`, `index` (table index), `vr` and
/// `from_index`. Code that treats each of them (the Jacobian's rows, the input derivatives)
/// matches on it, so that a variable added to the table and not to that code is a compile error.
fn write_real_ids(
    s: &mut String,
    t: &ModelTable,
    n: &Numbering,
    causality: Causality,
    name: &str,
    what: &str,
) {
    let vars: Vec<(usize, &Variable)> = t
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == causality && v.base.kind() == BaseKind::Real)
        .collect();
    writeln!(
        s,
        "/// The {what} of `{}`, one variant per variable, named as the FMI variable.\n\
         #[allow(non_camel_case_types)]\n\
         #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]\n\
         pub enum {name} {{",
        t.model_identifier
    )
    .unwrap();
    for (_, v) in &vars {
        let unit = v.unit.map(|u| format!(", {u}")).unwrap_or_default();
        writeln!(s, "    /// `{}`: {}{unit}.", v.name, v.description).unwrap();
        writeln!(s, "    {},", v.rust_ident()).unwrap();
    }
    writeln!(s, "}}\n").unwrap();
    let arms = |f: &dyn Fn(usize, &Variable) -> String| -> String {
        if vars.is_empty() {
            return "        match self {}".to_string();
        }
        let mut a = String::from("        match self {\n");
        for (i, v) in &vars {
            writeln!(a, "            {name}::{} => {},", v.rust_ident(), f(*i, v)).unwrap();
        }
        a.push_str("        }");
        a
    };
    let all: Vec<String> = vars
        .iter()
        .map(|(_, v)| format!("{name}::{}", v.rust_ident()))
        .collect();
    let from_index = if vars.is_empty() {
        "        let _ = index;\n        None".to_string()
    } else {
        let mut a = String::from("        match index {\n");
        for (i, v) in &vars {
            writeln!(a, "            {i} => Some({name}::{}),", v.rust_ident()).unwrap();
        }
        a.push_str("            _ => None,\n        }");
        a
    };
    writeln!(
        s,
        "impl {name} {{\n    \
         /// Every one, in table order.\n    \
         pub const ALL: [{name}; {}] = [{}];\n\n    \
         /// Its FMI name.\n    \
         pub const fn name(self) -> &'static str {{\n{}\n    }}\n\n    \
         /// Its table index (0-based, into `TABLE.variables`).\n    \
         pub const fn index(self) -> usize {{\n{}\n    }}\n\n    \
         /// Its value reference.\n    \
         pub const fn vr(self) -> u32 {{\n{}\n    }}\n\n    \
         /// The one at table `index`, if that variable is one.\n    \
         pub const fn from_index(index: usize) -> Option<{name}> {{\n{from_index}\n    }}\n}}\n",
        all.len(),
        all.join(", "),
        arms(&|_, v| format!("{:?}", v.name)),
        arms(&|i, _| i.to_string()),
        arms(&|i, _| n.vrs[i].to_string()),
    )
    .unwrap();
}

/// Writes `MODEL_INFO`, the static description of the model for the generic FMI 2.0 layer
/// (crate `fmi2`), from the table and its numbering.
fn write_model_info(s: &mut String, t: &ModelTable) {
    let model_exchange = if t.model_exchange.is_some() {
        "Some(fmi2::export::ModelExchangeSizes {\n        states: NUMBER_OF_CONTINUOUS_STATES,\n        \
         event_indicators: NUMBER_OF_EVENT_INDICATORS,\n    })"
    } else {
        "None"
    };
    writeln!(
        s,
        "/// The static description of `{}` for the generic FMI 2.0 layer: its identifier, GUID, \
         variables and their value references, log categories, state magic and Model Exchange \
         sizes.\n\
         pub static MODEL_INFO: fmi2::export::ModelInfo = fmi2::export::ModelInfo {{\n    \
         identifier: TABLE.model_identifier,\n    guid: GUID,\n    variables: TABLE.variables,\n    \
         vrs: &VARIABLE_VRS,\n    real_index: &REAL_INDEX,\n    integer_index: &INTEGER_INDEX,\n    \
         boolean_index: &BOOLEAN_INDEX,\n    log_categories: TABLE.log_categories,\n    \
         state_magic: TABLE.state_magic,\n    model_exchange: {model_exchange},\n}};\n",
        t.model_identifier
    )
    .unwrap();
}

/// The module tree of the bindings of every registered FMU, for the including crate's
/// `model_description` module: one `pub mod <module>` per FMU that includes `<module>.rs` from
/// `OUT_DIR` beside its `TABLE` (`model_description::models::<module>::TABLE`), the enumerations'
/// `use`, a compile-time check that the adapter `crate::fmu::<module>::<ModelIdentifier>`
/// exists and implements `fmi2::export::Model`, the enum `RegisteredFmu` of the
/// FMUs, and `for_each_fmu!`, the macro that hands the
/// list of (module, model identifier) pairs to a macro of the caller's (the tests make one test
/// module per FMU with it).
pub fn bindings_module(registry: &[crate::models::Fmu]) -> String {
    let mut s = String::from(
        "// Generated by build.rs from the FMU registry (model_description). Do not edit.\n\n",
    );
    for f in registry {
        let (m, id) = (f.module, f.table.model_identifier);
        let has = |c: Causality| f.table.variables.iter().any(|v| v.causality == c);
        for (group, causality) in [
            ("Outputs", Causality::Output),
            ("Calculated", Causality::CalculatedParameter),
        ] {
            if has(causality) {
                writeln!(
                    s,
                    "// Its {group} are handed out only while finite.\n\
                     crate::finite::finite_values!({m}::{group});\n"
                )
                .unwrap();
            }
        }
        writeln!(
            s,
            "/// `{id}`: the generated bindings of its table.\n\
             pub mod {m} {{\n    \
             #[allow(unused_imports)]\n    use super::enums::*;\n\n    \
             include!(concat!(env!(\"OUT_DIR\"), \"/{m}.rs\"));\n\n    \
             /// The table the bindings were generated from.\n    \
             pub const TABLE: model_description::table::ModelTable =\n        \
             model_description::models::{m}::TABLE;\n}}\n\n\
             // Its parameters as the adapters handle them (set with their own rules, saved\n\
             // and loaded in table order).\n\
             crate::table_params::table_params!({m}::Params, {m}::TABLE);\n\n\
             // The registered adapter of `{id}` exists and is a model of the FMI layer.\n\
             const _: &fmi2::export::ModelInfo =\n    \
             <crate::fmu::{m}::{id} as fmi2::export::Model>::INFO;\n"
        )
        .unwrap();
    }
    let variants: Vec<&str> = registry.iter().map(|f| f.table.model_identifier).collect();
    let arms = |item: &str| -> String {
        registry
            .iter()
            .map(|f| {
                let (amp, name) = match item.strip_prefix('&') {
                    Some(n) => ("&", n),
                    None => ("", item),
                };
                format!(
                    "            RegisteredFmu::{} => {amp}{}::{name},",
                    f.table.model_identifier, f.module
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    writeln!(
        s,
        "/// The registered FMUs, one variant per FMU named by its model identifier, in registry \
         order: a `match` over it is where the code that differs per FMU must name every FMU.\n\
         #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]\n\
         pub enum RegisteredFmu {{\n{}\n}}\n\n\
         impl RegisteredFmu {{\n    \
         /// Every registered FMU, in registry order.\n    \
         pub const ALL: [RegisteredFmu; {}] = [{}];\n\n    \
         /// Its entry of the registry.\n    \
         pub fn entry(self) -> &'static model_description::models::Fmu {{\n        \
         &model_description::models::REGISTRY[self as usize]\n    }}\n\n    \
         /// Its model identifier.\n    \
         pub fn identifier(self) -> &'static str {{\n        \
         self.entry().table.model_identifier\n    }}\n\n    \
         /// The GUID of its model description.\n    \
         pub fn guid(self) -> &'static str {{\n        match self {{\n{}\n        }}\n    }}\n\n    \
         /// Its `modelDescription.xml`.\n    \
         pub fn model_description_xml(self) -> &'static str {{\n        match self {{\n{}\n        }}\n    }}\n\n    \
         /// The value reference of each of its variables, in table order.\n    \
         pub fn variable_vrs(self) -> &'static [u32] {{\n        match self {{\n{}\n        }}\n    }}\n}}\n",
        variants
            .iter()
            .map(|v| format!("    /// `{v}`.\n    {v},"))
            .collect::<Vec<_>>()
            .join("\n"),
        variants.len(),
        variants
            .iter()
            .map(|v| format!("RegisteredFmu::{v}"))
            .collect::<Vec<_>>()
            .join(", "),
        arms("GUID"),
        arms("MODEL_DESCRIPTION_XML"),
        arms("&VARIABLE_VRS"),
    )
    .unwrap();
    let checks: Vec<String> = registry
        .iter()
        .map(|f| {
            format!(
                "    assert!(std::ptr::eq(\n        <crate::fmu::{m}::{id} as fmi2::export::Model>::INFO,\n        &{m}::MODEL_INFO\n    ));",
                m = f.module,
                id = f.table.model_identifier
            )
        })
        .collect();
    writeln!(
        s,
        "/// Each adapter describes itself to the FMI layer with the `MODEL_INFO` of its table.\n\
         #[cfg(test)]\n#[test]\nfn every_adapter_uses_the_model_info_generated_from_its_table() {{\n{}\n}}\n",
        checks.join("\n")
    )
    .unwrap();
    let pairs: Vec<String> = registry
        .iter()
        .map(|f| format!("            {}: {:?},", f.module, f.table.model_identifier))
        .collect();
    writeln!(
        s,
        "/// Calls `$callback! {{ module: \"ModelIdentifier\", ... }}` with every registered FMU, \
         the quarter car first.\n\
         #[macro_export]\n\
         macro_rules! for_each_fmu {{\n    ($callback:ident) => {{\n        $callback! {{\n{}\n        }}\n    }};\n}}",
        pairs.join("\n")
    )
    .unwrap();
    s
}

/// Writes the Model Exchange items: the numbers of continuous states and event indicators, the
/// value references and table indices of the states and derivatives in state-vector order, and
/// the lookups from a table index to a position in that vector.
fn write_continuous_states(s: &mut String, t: &ModelTable, n: &Numbering) {
    let nx = n.states.len();
    let indicators = t.model_exchange.map_or(0, |m| m.event_indicators);
    let vrs = |xs: &[usize]| {
        xs.iter()
            .map(|i| n.vrs[*i].to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let list = |xs: &[usize]| {
        xs.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let names = |xs: &[usize]| {
        xs.iter()
            .map(|i| t.variables[*i].name)
            .collect::<Vec<_>>()
            .join(", ")
    };
    writeln!(
        s,
        "/// Number of continuous states (Model Exchange `nx`: the length of the vectors of \
         `fmi2GetContinuousStates` and `fmi2GetDerivatives`); 0 without Model Exchange."
    )
    .unwrap();
    writeln!(s, "pub const NUMBER_OF_CONTINUOUS_STATES: usize = {nx};").unwrap();
    writeln!(
        s,
        "/// Number of event indicators (`numberOfEventIndicators`, the `ni` of \
         `fmi2GetEventIndicators`); 0 without Model Exchange."
    )
    .unwrap();
    writeln!(
        s,
        "pub const NUMBER_OF_EVENT_INDICATORS: usize = {indicators};"
    )
    .unwrap();
    writeln!(
        s,
        "/// Real value references of the continuous states, in state-vector order: [{}].",
        names(&n.states)
    )
    .unwrap();
    writeln!(
        s,
        "pub static STATE_VRS: [u32; {nx}] = [{}];",
        vrs(&n.states)
    )
    .unwrap();
    writeln!(
        s,
        "/// Real value references of the state derivatives, in state-vector order (the \
         `<Derivatives>` of `<ModelStructure>`): [{}].",
        names(&n.derivatives)
    )
    .unwrap();
    writeln!(
        s,
        "pub static DERIVATIVE_VRS: [u32; {nx}] = [{}];",
        vrs(&n.derivatives)
    )
    .unwrap();
    writeln!(
        s,
        "/// Table indices (0-based, into `TABLE.variables`) of the continuous states, in \
         state-vector order."
    )
    .unwrap();
    writeln!(
        s,
        "pub static STATE_INDICES: [usize; {nx}] = [{}];",
        list(&n.states)
    )
    .unwrap();
    writeln!(
        s,
        "/// Table indices (0-based) of the state derivatives, in state-vector order."
    )
    .unwrap();
    writeln!(
        s,
        "pub static DERIVATIVE_INDICES: [usize; {nx}] = [{}];\n",
        list(&n.derivatives)
    )
    .unwrap();
    for (name, xs, what) in [
        (
            "state_position",
            &n.states,
            "a continuous state (an output such as `y1` or a local such as `wk1`)",
        ),
        ("derivative_position", &n.derivatives, "a state derivative"),
    ] {
        writeln!(
            s,
            "/// Position in the continuous-state vector of the variable at table `index` if it \
             is {what}; `None` otherwise."
        )
        .unwrap();
        writeln!(s, "pub const fn {name}(index: usize) -> Option<usize> {{").unwrap();
        if xs.is_empty() {
            writeln!(s, "    let _ = index;\n    None\n}}\n").unwrap();
            continue;
        }
        writeln!(s, "    match index {{").unwrap();
        for (k, i) in xs.iter().enumerate() {
            writeln!(s, "        {i} => Some({k}),").unwrap();
        }
        writeln!(s, "        _ => None,\n    }}\n}}\n").unwrap();
    }
}

/// The enumerations of `tables`, each type once (a type declared by two tables must be the
/// same constant: checked, the error names it).
pub fn enums_module(tables: &[&ModelTable]) -> Result<String, String> {
    let mut seen: Vec<&EnumType> = Vec::new();
    for t in tables {
        for e in t.enum_types {
            match seen.iter().find(|s| s.name == e.name) {
                Some(s) if *s != *e => {
                    return Err(format!(
                        "enumeration type {} is declared differently by two tables",
                        e.name
                    ));
                }
                Some(_) => {}
                None => seen.push(e),
            }
        }
    }
    let mut s = String::new();
    writeln!(
        s,
        "// Generated by build.rs from the tables' enumeration types (model_description). Do not edit.\n"
    )
    .unwrap();
    for e in seen {
        let ty = e.name;
        writeln!(s, "/// {} (FMI enumeration type `{ty}`).", e.description).unwrap();
        writeln!(s, "#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]").unwrap();
        writeln!(s, "pub enum {ty} {{").unwrap();
        for i in e.items {
            writeln!(s, "    /// {} (`{}`).", i.description, i.name).unwrap();
            writeln!(s, "    {} = {},", variant_name(i.name), i.value).unwrap();
        }
        writeln!(s, "}}\n").unwrap();
        let variants: Vec<String> = e
            .items
            .iter()
            .map(|i| format!("{ty}::{}", variant_name(i.name)))
            .collect();
        writeln!(s, "impl {ty} {{").unwrap();
        writeln!(s, "    /// Every item, in declaration order.").unwrap();
        writeln!(
            s,
            "    pub const ALL: [{ty}; {}] = [{}];\n",
            variants.len(),
            variants.join(", ")
        )
        .unwrap();
        writeln!(s, "    /// The item's value in the model description.").unwrap();
        writeln!(
            s,
            "    pub const fn value(self) -> i32 {{\n        self as i32\n    }}\n"
        )
        .unwrap();
        writeln!(s, "    /// The item with value `value`, if there is one.").unwrap();
        writeln!(s, "    pub fn from_value(value: i32) -> Option<{ty}> {{").unwrap();
        writeln!(
            s,
            "        {ty}::ALL.into_iter().find(|x| x.value() == value)\n    }}\n"
        )
        .unwrap();
        writeln!(
            s,
            "    /// The item's name in the model description, e.g. `{}`.",
            e.items[0].name
        )
        .unwrap();
        writeln!(
            s,
            "    pub const fn name(self) -> &'static str {{\n        match self {{"
        )
        .unwrap();
        for i in e.items {
            writeln!(
                s,
                "            {ty}::{} => {:?},",
                variant_name(i.name),
                i.name
            )
            .unwrap();
        }
        writeln!(s, "        }}\n    }}\n").unwrap();
        writeln!(s, "    /// The item named `name`, if there is one.").unwrap();
        writeln!(s, "    pub fn from_name(name: &str) -> Option<{ty}> {{").unwrap();
        writeln!(
            s,
            "        {ty}::ALL.into_iter().find(|x| x.name() == name)\n    }}\n"
        )
        .unwrap();
        writeln!(s, "    /// The item's description.").unwrap();
        writeln!(
            s,
            "    pub const fn description(self) -> &'static str {{\n        match self {{"
        )
        .unwrap();
        for i in e.items {
            writeln!(
                s,
                "            {ty}::{} => {:?},",
                variant_name(i.name),
                i.description
            )
            .unwrap();
        }
        writeln!(s, "        }}\n    }}\n").unwrap();
        let items: Vec<String> = e
            .items
            .iter()
            .map(|i| format!("{} = {}", i.value, i.name))
            .collect();
        writeln!(
            s,
            "    /// The error of a variable `variable` set to `value`, which is no item."
        )
        .unwrap();
        writeln!(
            s,
            "    pub fn not_an_item(variable: &str, value: i32) -> String {{"
        )
        .unwrap();
        writeln!(
            s,
            "        format!(\"{{variable}} = {{value}} is no item of {ty} (allowed: {})\")\n    }}",
            items.join(", ")
        )
        .unwrap();
        writeln!(s, "}}\n").unwrap();
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::describe;
    use crate::models::quarter_car::TABLE;

    #[test]
    fn numbers_round_trip_as_rust_literals() {
        for x in [
            0.41,
            1e-4,
            2e8,
            0.0,
            -1e9,
            2.7777777777777777,
            0.6108652381980153,
            1.0,
        ] {
            let s = lit(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
            assert!(s.contains(['.', 'e']), "{s} is not a float literal");
        }
    }

    #[test]
    fn the_quarter_car_module_binds_every_variable_once() {
        let n = describe::number(&TABLE);
        let src = model_module(&TABLE, &n, "{g}", "/x.xml");
        for v in TABLE.variables {
            if !v.has_field() {
                assert!(
                    !src.contains(&format!("    pub {}: ", v.field_name())),
                    "{} binds to a field",
                    v.name
                );
                continue;
            }
            let decl = format!("    pub {}: {},", v.field_name(), rust_type(v));
            assert_eq!(src.matches(&decl).count(), 1, "{}", v.name);
            assert!(
                src.contains(&format!("pub const {}: u32", v.rust_ident())),
                "{}",
                v.name
            );
        }
        assert!(src.contains("pub shear_k: f64,"));
        assert!(src.contains("pub soil_preset: SoilPreset,"));
        assert!(src.contains("soil_preset: SoilPreset::Custom,"));
        assert!(src.contains("pub in_contact: bool,"));
        assert!(src.contains(
            r#"return Err(crate::error::ParamError::new("r", self.r, "0.01 <= r <= 5"));"#
        ));
        assert!(src.contains("pub struct Calculated {"));
    }

    #[test]
    fn the_continuous_states_and_derivatives_are_listed_in_state_order() {
        let n = describe::number(&TABLE);
        let src = model_module(&TABLE, &n, "{g}", "/x.xml");
        let vr = |name: &str| n.vrs[TABLE.variable(name).expect(name).0];
        let states = ["y1", "v1", "y2", "v2", "X", "wk1"];
        let vrs: Vec<String> = states.iter().map(|x| vr(x).to_string()).collect();
        let want = format!("pub static STATE_VRS: [u32; 21] = [{}, ", vrs.join(", "));
        assert!(src.contains(&want), "{want}");
        let ders: Vec<String> = ["der(y1)", "der(v1)"]
            .iter()
            .map(|x| vr(x).to_string())
            .collect();
        let want = format!(
            "pub static DERIVATIVE_VRS: [u32; 21] = [{}, ",
            ders.join(", ")
        );
        assert!(src.contains(&want), "{want}");
        assert!(src.contains("pub const NUMBER_OF_CONTINUOUS_STATES: usize = 21;"));
        assert!(src.contains("pub const NUMBER_OF_EVENT_INDICATORS: usize = 3;"));
        assert!(src.contains(&format!("pub const der_y1: u32 = {};", vr("der(y1)"))));
        let y1 = TABLE.variable("y1").unwrap().0;
        assert!(src.contains(&format!("        {y1} => Some(0),")));
        let road = describe::number(&crate::models::road_profile::TABLE);
        let src = model_module(&crate::models::road_profile::TABLE, &road, "{g}", "/x.xml");
        assert!(src.contains("pub static STATE_VRS: [u32; 0] = [];"));
        assert!(src.contains("pub const NUMBER_OF_EVENT_INDICATORS: usize = 0;"));
    }

    #[test]
    fn parameters_without_integers_still_answer_set_integer() {
        // The chassis has Real parameters only: its integer and set_integer answer nothing,
        // with no match of a single arm (unreachable code, clippy's match_single_binding).
        let t = &crate::models::rover_chassis::TABLE;
        let src = model_module(t, &describe::number(t), "{g}", "/x.xml");
        for (f, none) in [
            (
                "pub fn set_integer(&mut self, index: usize, value: i32)",
                "Ok(false)",
            ),
            ("pub fn integer(&self, index: usize)", "None"),
        ] {
            let body = src
                .split(f)
                .nth(1)
                .and_then(|s| s.split("\n    }\n").next())
                .expect(f);
            assert!(body.contains(none) && !body.contains("match"), "{body}");
        }
    }

    #[test]
    fn enumerations_are_written_once_with_their_items() {
        let src = enums_module(&[&TABLE, &TABLE]).expect("same types");
        assert_eq!(src.matches("pub enum RoadClass {").count(), 1);
        assert!(src.contains("    SoilHysteretic = 3,"));
        assert!(src.contains("RoadClass::E => \"E\","));
        assert!(src.contains("(allowed: 1 = rigid, 2 = soil, 3 = soil_hysteretic)"));
    }
}
