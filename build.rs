// Build script: generates modelDescription.xml and the value references from the single-source
// variable table in modelDescription/ (schema.rs + variables.rs, also compiled into the library by
// src/model_description.rs).
//
// Outputs, in $OUT_DIR:
// - modelDescription.xml: the FMI 2.0 Co-Simulation model description, written with quick-xml;
//   its guid is the FNV-1a 128 hash of the XML written with a placeholder guid.
// - value_references.rs: GUID, `pub mod vr` (one constant per variable), VARIABLE_VRS and the
//   O(1) lookup tables used by src/model_description.rs.
//
// The table is located for rerun-if-changed through LUNAR_MD_DIR, else
// $CARGO_MANIFEST_DIR/modelDescription; the compiled-in copy (include! relative to this file)
// must be byte-identical to it.
//
// No inner attributes or `//!` docs here: the file is also `include!`d by scratch crates.

use std::collections::HashSet;
use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

#[allow(dead_code)]
mod table {
    include!("modelDescription/schema.rs");
    include!("modelDescription/variables.rs");
}

#[allow(dead_code)]
mod guid {
    include!("modelDescription/guid.rs");
}

mod date {
    include!("modelDescription/date.rs");
}

use table::*;

type BuildResult<T> = Result<T, Box<dyn Error>>;

/// Compiled-in table sources, to check that LUNAR_MD_DIR points at the same bytes.
const TABLE_SOURCES: [(&str, &str); 4] = [
    ("schema.rs", include_str!("modelDescription/schema.rs")),
    (
        "variables.rs",
        include_str!("modelDescription/variables.rs"),
    ),
    ("guid.rs", include_str!("modelDescription/guid.rs")),
    ("date.rs", include_str!("modelDescription/date.rs")),
];

/// Value references and ModelStructure indices derived from the table.
struct Numbering {
    /// Value reference of each VARIABLES entry.
    vrs: Vec<u32>,
    /// Table index of each value reference, per space.
    real: Vec<usize>,
    integer: Vec<usize>,
    boolean: Vec<usize>,
    /// 1-based ModelVariables indices of the outputs.
    outputs: Vec<usize>,
    /// 1-based ModelVariables indices of the initial unknowns.
    initial_unknowns: Vec<usize>,
}

fn main() -> BuildResult<()> {
    let md_dir = match std::env::var_os("LUNAR_MD_DIR") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(std::env::var("CARGO_MANIFEST_DIR")?).join("modelDescription"),
    };
    check_table_location(&md_dir)?;
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=LUNAR_MD_DIR");
    println!("cargo:rerun-if-env-changed=SOURCE_DATE_EPOCH");

    validate_table()?;
    let numbering = number_variables();
    let date = generation_date()?;

    let with_placeholder = write_xml(&numbering, guid::GUID_PLACEHOLDER, &date)?;
    let guid = guid::guid_of(&with_placeholder);
    let xml = write_xml(&numbering, &guid, &date)?;
    if xml != with_placeholder.replacen(guid::GUID_PLACEHOLDER, &guid, 1) {
        return Err("the guid placeholder occurs more than once in modelDescription.xml".into());
    }

    let out_dir = PathBuf::from(std::env::var("OUT_DIR")?);
    std::fs::write(out_dir.join("modelDescription.xml"), &xml)?;
    std::fs::write(
        out_dir.join("value_references.rs"),
        rust_source(&numbering, &guid)?,
    )?;
    Ok(())
}

/// Emits rerun-if-changed for the table files and checks they match the compiled-in copy.
fn check_table_location(md_dir: &Path) -> BuildResult<()> {
    for (file, compiled) in TABLE_SOURCES {
        let path = md_dir.join(file);
        println!("cargo:rerun-if-changed={}", path.display());
        let on_disk = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read the variable table {}: {e}", path.display()))?;
        if on_disk != compiled {
            return Err(format!(
                "{} differs from the table compiled into build.rs; set LUNAR_MD_DIR to the \
                 modelDescription/ directory beside build.rs",
                path.display()
            )
            .into());
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Table validation: the FMI 2.0 rules the XSD and fmpy check, refused at build time.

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

fn find_unit(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}

fn find_enum(name: &str) -> Option<&'static EnumType> {
    ENUM_TYPES.iter().find(|t| t.name == name)
}

fn validate_table() -> BuildResult<()> {
    let mut errors = Vec::new();
    validate_units(&mut errors);
    validate_enums(&mut errors);
    let mut names = HashSet::new();
    for c in LOG_CATEGORIES {
        if !names.insert(c.name) {
            errors.push(format!("log category {} declared twice", c.name));
        }
    }
    for v in VARIABLES {
        if let Some(inputs) = v.direct_inputs {
            if v.causality != Causality::Output {
                errors.push(format!(
                    "{}: only outputs declare direct input dependencies",
                    v.name
                ));
            }
            for name in inputs {
                let is_input = VARIABLES
                    .iter()
                    .any(|u| u.name == *name && u.causality == Causality::Input);
                if !is_input {
                    errors.push(format!("{}: dependency '{name}' is not an input", v.name));
                }
            }
        }
    }
    let mut names = HashSet::new();
    let mut used_units = HashSet::new();
    for v in VARIABLES {
        if !names.insert(v.name) {
            errors.push(format!("variable {} declared twice", v.name));
        }
        if !is_rust_identifier(v.name) {
            errors.push(format!(
                "variable name {} is not a usable Rust identifier",
                v.name
            ));
        }
        if let Some(u) = v.unit {
            used_units.insert(u);
        }
        validate_variable(v, &mut errors);
    }
    let independents = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .count();
    if independents != 1 {
        errors.push(format!(
            "{independents} independent variables, exactly 1 required"
        ));
    }
    for u in UNITS {
        if !used_units.contains(u.name) {
            errors.push(format!(
                "unit {} is declared but no variable uses it",
                u.name
            ));
        }
    }
    let e = DEFAULT_EXPERIMENT;
    let times_ok = [e.start_time, e.stop_time, e.step_size, e.tolerance]
        .iter()
        .all(|x| x.is_finite());
    if !times_ok || e.stop_time <= e.start_time || e.step_size <= 0.0 || e.tolerance <= 0.0 {
        errors.push(format!(
            "DEFAULT_EXPERIMENT {e:?} is not a valid experiment"
        ));
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(format!("invalid variable table:\n  {}", errors.join("\n  ")).into())
    }
}

fn validate_units(errors: &mut Vec<String>) {
    let mut names = HashSet::new();
    for u in UNITS {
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

fn validate_enums(errors: &mut Vec<String>) {
    let mut names = HashSet::new();
    for t in ENUM_TYPES {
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

fn validate_variable(v: &Variable, errors: &mut Vec<String>) {
    let name = v.name;
    let mut err = |m: String| errors.push(format!("{name}: {m}"));
    // base type vs variability, unit, start type
    match v.base {
        BaseType::Real => {
            match v.unit {
                None => err("Real variable without unit".into()),
                Some(u) => match find_unit(u) {
                    None => err(format!("unit {u} is not declared in UNITS")),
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
    if let BaseType::Enumeration(t) = v.base {
        match find_enum(t) {
            None => err(format!(
                "enumeration type {t} is not declared in ENUM_TYPES"
            )),
            Some(ty) => {
                if let Some(Start::Enumeration(s)) = v.start
                    && ty.item_by_value(s).is_none()
                {
                    err(format!("start {s} is not an item value of {t}"));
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
    }
}

// ---------------------------------------------------------------------------------------------
// Numbering

fn number_variables() -> Numbering {
    let mut n = Numbering {
        vrs: Vec::with_capacity(VARIABLES.len()),
        real: Vec::new(),
        integer: Vec::new(),
        boolean: Vec::new(),
        outputs: Vec::new(),
        initial_unknowns: Vec::new(),
    };
    for (i, v) in VARIABLES.iter().enumerate() {
        let space = match v.base {
            BaseType::Real => &mut n.real,
            BaseType::Integer | BaseType::Enumeration(_) => &mut n.integer,
            BaseType::Boolean => &mut n.boolean,
        };
        n.vrs.push(space.len() as u32);
        space.push(i);
        let initial_unknown = matches!(v.initial, Some(Initial::Calculated | Initial::Approx));
        if v.causality == Causality::Output {
            n.outputs.push(i + 1);
        }
        if initial_unknown
            && matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        {
            n.initial_unknowns.push(i + 1);
        }
    }
    n
}

// ---------------------------------------------------------------------------------------------
// Generation date

/// `generationDateAndTime`: SOURCE_DATE_EPOCH (seconds since 1970, UTC) if set, else the table's.
fn generation_date() -> BuildResult<String> {
    let Ok(epoch) = std::env::var("SOURCE_DATE_EPOCH") else {
        return Ok(GENERATION_DATE_FALLBACK.to_string());
    };
    let secs: i64 = epoch
        .trim()
        .parse()
        .map_err(|e| format!("SOURCE_DATE_EPOCH = {epoch:?} is not an integer: {e}"))?;
    date::format_utc(secs).ok_or_else(|| {
        format!(
            "SOURCE_DATE_EPOCH = {secs} outside 0..={}",
            date::MAX_EPOCH_SECONDS
        )
        .into()
    })
}

// ---------------------------------------------------------------------------------------------
// XML

type Xml = Writer<Vec<u8>>;
type Attrs<'a> = Vec<(&'a str, String)>;

fn real(x: f64) -> String {
    format!("{x}")
}

fn boolean(b: bool) -> String {
    b.to_string()
}

fn empty(w: &mut Xml, name: &str, attrs: &Attrs) -> std::io::Result<()> {
    w.create_element(name)
        .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
        .write_empty()?;
    Ok(())
}

fn element<F>(w: &mut Xml, name: &str, attrs: &Attrs, inner: F) -> std::io::Result<()>
where
    F: FnOnce(&mut Xml) -> std::io::Result<()>,
{
    w.create_element(name)
        .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(inner)?;
    Ok(())
}

fn write_xml(n: &Numbering, guid: &str, date: &str) -> BuildResult<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let root: Attrs = vec![
        ("fmiVersion", "2.0".into()),
        ("modelName", MODEL_NAME.into()),
        ("guid", guid.into()),
        ("description", MODEL_DESCRIPTION_TEXT.into()),
        ("author", MODEL_AUTHOR.into()),
        ("version", MODEL_VERSION.into()),
        ("generationTool", GENERATION_TOOL.into()),
        ("generationDateAndTime", date.into()),
        ("variableNamingConvention", "flat".into()),
        ("numberOfEventIndicators", "0".into()),
    ];
    element(&mut w, "fmiModelDescription", &root, |w| {
        write_co_simulation(w)?;
        write_units(w)?;
        write_types(w)?;
        element(w, "LogCategories", &vec![], |w| {
            LOG_CATEGORIES.iter().try_for_each(|c| {
                empty(
                    w,
                    "Category",
                    &vec![
                        ("name", c.name.into()),
                        ("description", c.description.into()),
                    ],
                )
            })
        })?;
        let e = DEFAULT_EXPERIMENT;
        let experiment: Attrs = vec![
            ("startTime", real(e.start_time)),
            ("stopTime", real(e.stop_time)),
            ("tolerance", real(e.tolerance)),
            ("stepSize", real(e.step_size)),
        ];
        empty(w, "DefaultExperiment", &experiment)?;
        write_variables(w, n)?;
        write_structure(w, n)
    })?;
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    Ok(String::from_utf8(bytes)?)
}

fn write_co_simulation(w: &mut Xml) -> std::io::Result<()> {
    let attrs: Attrs = vec![
        ("modelIdentifier", MODEL_IDENTIFIER.into()),
        ("needsExecutionTool", boolean(false)),
        ("canHandleVariableCommunicationStepSize", boolean(true)),
        ("canInterpolateInputs", boolean(false)),
        ("canRunAsynchronuously", boolean(false)),
        ("canBeInstantiatedOnlyOncePerProcess", boolean(false)),
        ("canNotUseMemoryManagementFunctions", boolean(true)),
        ("canGetAndSetFMUstate", boolean(true)),
        ("canSerializeFMUstate", boolean(true)),
        ("providesDirectionalDerivative", boolean(false)),
    ];
    empty(w, "CoSimulation", &attrs)
}

fn write_units(w: &mut Xml) -> std::io::Result<()> {
    element(w, "UnitDefinitions", &vec![], |w| {
        for u in UNITS {
            let attrs: Attrs = vec![("name", u.name.into())];
            if u.base.is_none() && u.display_units.is_empty() {
                empty(w, "Unit", &attrs)?;
                continue;
            }
            element(w, "Unit", &attrs, |w| {
                if let Some(b) = u.base {
                    let mut attrs: Attrs = Vec::new();
                    for (k, e) in [("kg", b.kg), ("m", b.m), ("s", b.s), ("rad", b.rad)] {
                        if e != 0 {
                            attrs.push((k, e.to_string()));
                        }
                    }
                    if b.factor != 1.0 {
                        attrs.push(("factor", real(b.factor)));
                    }
                    if b.offset != 0.0 {
                        attrs.push(("offset", real(b.offset)));
                    }
                    empty(w, "BaseUnit", &attrs)?;
                }
                for d in u.display_units {
                    let mut attrs: Attrs =
                        vec![("name", d.name.into()), ("factor", real(d.factor))];
                    if d.offset != 0.0 {
                        attrs.push(("offset", real(d.offset)));
                    }
                    empty(w, "DisplayUnit", &attrs)?;
                }
                Ok(())
            })?;
        }
        Ok(())
    })
}

fn write_types(w: &mut Xml) -> std::io::Result<()> {
    element(w, "TypeDefinitions", &vec![], |w| {
        for t in ENUM_TYPES {
            let attrs = vec![
                ("name", t.name.into()),
                ("description", t.description.into()),
            ];
            element(w, "SimpleType", &attrs, |w| {
                element(w, "Enumeration", &vec![], |w| {
                    t.items.iter().try_for_each(|i| {
                        let attrs = vec![
                            ("name", i.name.into()),
                            ("value", i.value.to_string()),
                            ("description", i.description.into()),
                        ];
                        empty(w, "Item", &attrs)
                    })
                })
            })?;
        }
        Ok(())
    })
}

fn write_variables(w: &mut Xml, n: &Numbering) -> std::io::Result<()> {
    element(w, "ModelVariables", &vec![], |w| {
        for (i, v) in VARIABLES.iter().enumerate() {
            let mut attrs: Attrs = vec![
                ("name", v.name.into()),
                ("valueReference", n.vrs[i].to_string()),
                ("description", v.description.into()),
                ("causality", v.causality.as_str().into()),
                ("variability", v.variability.as_str().into()),
            ];
            if let Some(init) = v.initial {
                attrs.push(("initial", init.as_str().into()));
            }
            element(w, "ScalarVariable", &attrs, |w| {
                empty(w, v.base.element(), &type_attrs(v))
            })?;
        }
        Ok(())
    })
}

/// Attributes of the type-specific child of `<ScalarVariable>`.
fn type_attrs(v: &Variable) -> Attrs<'static> {
    let mut attrs: Attrs = Vec::new();
    if let BaseType::Enumeration(t) = v.base {
        attrs.push(("declaredType", t.into()));
    }
    if let Some(u) = v.unit {
        attrs.push(("unit", u.into()));
    }
    if let Some(d) = v.display_unit {
        attrs.push(("displayUnit", d.into()));
    }
    let bound = |x: f64| match v.base {
        BaseType::Real => real(x),
        _ => format!("{}", x as i64),
    };
    if let Some(lo) = v.min {
        attrs.push(("min", bound(lo)));
    }
    if let Some(hi) = v.max {
        attrs.push(("max", bound(hi)));
    }
    match v.start {
        Some(Start::Real(x)) => attrs.push(("start", real(x))),
        Some(Start::Integer(i)) | Some(Start::Enumeration(i)) => {
            attrs.push(("start", i.to_string()))
        }
        Some(Start::Boolean(b)) => attrs.push(("start", boolean(b))),
        None => {}
    }
    attrs
}

fn write_structure(w: &mut Xml, n: &Numbering) -> std::io::Result<()> {
    let unknowns = |w: &mut Xml, list: &[usize]| {
        list.iter()
            .try_for_each(|i| empty(w, "Unknown", &vec![("index", i.to_string())]))
    };
    // Outputs with their direct input dependencies (1-based ModelVariables indices).
    let outputs = |w: &mut Xml, list: &[usize]| {
        list.iter().try_for_each(|i| {
            let mut attrs = vec![("index", i.to_string())];
            if let Some(inputs) = VARIABLES[i - 1].direct_inputs {
                let idx: Vec<String> = inputs
                    .iter()
                    .filter_map(|name| VARIABLES.iter().position(|v| v.name == *name))
                    .map(|k| (k + 1).to_string())
                    .collect();
                attrs.push(("dependencies", idx.join(" ")));
            }
            empty(w, "Unknown", &attrs)
        })
    };
    element(w, "ModelStructure", &vec![], |w| {
        if !n.outputs.is_empty() {
            element(w, "Outputs", &vec![], |w| outputs(w, &n.outputs))?;
        }
        if !n.initial_unknowns.is_empty() {
            element(w, "InitialUnknowns", &vec![], |w| {
                unknowns(w, &n.initial_unknowns)
            })?;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------------
// Rust source

fn rust_source(n: &Numbering, guid: &str) -> BuildResult<String> {
    let mut s = String::new();
    writeln!(
        s,
        "// Generated by build.rs from modelDescription/variables.rs. Do not edit."
    )?;
    writeln!(
        s,
        "/// GUID of modelDescription.xml: FNV-1a 128 of its text written with the guid placeholder."
    )?;
    writeln!(s, "pub const GUID: &str = {guid:?};")?;
    writeln!(
        s,
        "/// Value references, one constant per variable, named exactly as the FMI variable."
    )?;
    writeln!(s, "pub mod vr {{")?;
    writeln!(s, "    #![allow(non_upper_case_globals)]")?;
    for (i, v) in VARIABLES.iter().enumerate() {
        let ty = match v.base {
            BaseType::Real => "Real".to_string(),
            BaseType::Integer => "Integer".to_string(),
            BaseType::Boolean => "Boolean".to_string(),
            BaseType::Enumeration(t) => format!("Enumeration {t}, Integer space"),
        };
        let unit = v.unit.map(|u| format!(", {u}")).unwrap_or_default();
        writeln!(
            s,
            "    /// `{}`: {}{unit} ({ty}, {}).",
            v.name,
            v.description,
            v.causality.as_str()
        )?;
        writeln!(s, "    pub const {}: u32 = {};", v.name, n.vrs[i])?;
    }
    writeln!(s, "}}")?;
    let list = |xs: &[usize]| {
        xs.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let vrs = n
        .vrs
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    writeln!(
        s,
        "/// Value reference of each `VARIABLES` entry, same order."
    )?;
    writeln!(
        s,
        "pub static VARIABLE_VRS: [u32; {}] = [{vrs}];",
        n.vrs.len()
    )?;
    for (name, space, what) in [
        ("REAL_INDEX", &n.real, "Real"),
        ("INTEGER_INDEX", &n.integer, "Integer (and Enumeration)"),
        ("BOOLEAN_INDEX", &n.boolean, "Boolean"),
    ] {
        writeln!(
            s,
            "/// `VARIABLES` index of each {what} value reference (array index = value reference)."
        )?;
        writeln!(
            s,
            "pub static {name}: [usize; {}] = [{}];",
            space.len(),
            list(space)
        )?;
    }
    let mut by_name: Vec<(&str, usize)> = VARIABLES
        .iter()
        .enumerate()
        .map(|(i, v)| (v.name, i))
        .collect();
    by_name.sort_unstable();
    let by_name = by_name
        .iter()
        .map(|(k, i)| format!("({k:?}, {i})"))
        .collect::<Vec<_>>()
        .join(", ");
    writeln!(
        s,
        "/// (name, `VARIABLES` index), sorted by name for binary search."
    )?;
    writeln!(
        s,
        "pub static NAME_INDEX: [(&str, usize); {}] = [{by_name}];",
        VARIABLES.len()
    )?;
    writeln!(
        s,
        "/// 1-based `ModelVariables` indices listed in `<ModelStructure><Outputs>`."
    )?;
    writeln!(
        s,
        "pub static OUTPUT_INDICES: [usize; {}] = [{}];",
        n.outputs.len(),
        list(&n.outputs)
    )?;
    writeln!(
        s,
        "/// 1-based `ModelVariables` indices listed in `<ModelStructure><InitialUnknowns>`."
    )?;
    writeln!(
        s,
        "pub static INITIAL_UNKNOWN_INDICES: [usize; {}] = [{}];",
        n.initial_unknowns.len(),
        list(&n.initial_unknowns)
    )?;
    Ok(s)
}
