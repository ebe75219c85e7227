//! Full FMI 2.0 Co-Simulation lifecycles through the packaged shared library: results
//! equal the physics core's, the model description validates and matches the archive, value
//! references and GUID are consistent, instances are independent, Reset and FMU states
//! reproduce runs bit for bit, and the library is self-contained.

mod common;

use std::collections::{HashMap, HashSet};
use std::ffi::{CString, c_char};

use common::logcap::{self, Capture};
use common::model::{Base, model, vr};
use common::reference::{CONTACT_MODELS, core_trace, params_with};
use common::run::{
    Inst, Trace, Value, default_experiment, default_steps, enum_value, errors, expect_ok,
    fmu_trace, guid, initialized, instantiate, ok, read, set, uniform_steps,
};
use common::{fmu_path, load, resource_uri, so_path};
use fmi2::FMI2_COSIMULATION as FMI2_CO_SIMULATION;
use fmi2_importer::Status;
use lunar_rover::model_description as md;
use lunar_rover::{ContactModel, Inputs, Params, QuarterCarRun};
use model_description::schema::{
    Causality, FmiModelDescription, Initial, RealVariable, Variability, VariableType,
};

/// The outputs compared with the core at every step.
const COMPARED: [&str; 5] = ["y1", "y2", "Fz", "a1", "a_w_rms"];
/// Agreement required between the FMU and the core (relative, floor 1).
const TOL: f64 = 1e-12;

/// Every Real output and the Boolean in_contact: what "continues bit-identically" covers.
fn all_output_names() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = model()
        .real_outputs()
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    names.extend(
        model()
            .filter(|v| v.base == Base::Boolean && v.causality == Causality::Output)
            .iter()
            .map(|v| v.name.as_str()),
    );
    names
}

fn contact_setting(item: &str) -> (&'static str, Value) {
    (
        "contact_model",
        Value::Int(enum_value("contact_model", item)),
    )
}

fn validation_problems(xml: &str) -> Vec<String> {
    match FmiModelDescription::from_xml(xml) {
        Ok(md) => common::validate::problems(&md),
        Err(e) => vec![e],
    }
}

#[test]
fn the_model_description_validates_and_the_archive_holds_the_same_bytes() {
    let problems = validation_problems(md::MODEL_DESCRIPTION_XML);
    assert!(
        problems.is_empty(),
        "MODEL_DESCRIPTION_XML: {} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
    let packaged = common::fmu::zip_entry(fmu_path(), "modelDescription.xml")
        .expect("read modelDescription.xml");
    let packaged =
        String::from_utf8(packaged).expect("modelDescription.xml in the .fmu is not UTF-8");
    let problems = validation_problems(&packaged);
    assert!(
        problems.is_empty(),
        "packaged modelDescription.xml: {} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
    assert!(
        packaged.as_bytes() == md::MODEL_DESCRIPTION_XML.as_bytes(),
        "modelDescription.xml in the .fmu ({} bytes) differs from MODEL_DESCRIPTION_XML ({} bytes)",
        packaged.len(),
        md::MODEL_DESCRIPTION_XML.len()
    );
    let unpacked =
        std::fs::read(common::fmu_dir().join("modelDescription.xml")).expect("unpacked XML");
    assert_eq!(unpacked, md::MODEL_DESCRIPTION_XML.as_bytes());
}

#[test]
fn the_validator_finds_each_broken_rule() {
    let mut md = model().md.clone();
    let vars = &mut md.model_variables.variables;
    let dup = vars[2].name.clone();
    vars[1].name = dup;
    let out = vars.iter().position(|v| v.name == "y1").expect("y1");
    if let VariableType::Real(r) = &mut vars[out].value {
        r.start = Some(0.0);
    }
    let input = vars.iter().position(|v| v.name == "v").expect("v");
    vars[input].initial = Some(Initial::Exact);
    vars[0].variability = Some(Variability::Discrete);
    md.fmi_version = "3.0".into();
    let outputs = md.model_structure.outputs.as_mut().expect("<Outputs>");
    outputs.unknowns.pop();
    outputs.unknowns[0].dependencies = Some("9999".into());
    outputs.unknowns[1].dependencies_kind = Some("dependent dependent".into());
    let problems = common::validate::problems(&md).join("\n");
    for want in [
        "Expected FMI version 2.0, but was 3.0",
        "Duplicate variable name",
        "The independent variable must be continuous.",
        "Variable 'y1' is calculated but provides a start value.",
        "for variable 'v'",
        "The outputs do not match",
        "Illegal variable index in dependencies: 9999",
        "The number of elements in dependenciesKind does not match",
    ] {
        assert!(
            problems.contains(want),
            "{want:?} not found in:\n{problems}"
        );
    }
}

/// The 1-based index of the variable `name`.
fn index_of(md: &FmiModelDescription, name: &str) -> u32 {
    md.variable(name).unwrap_or_else(|| panic!("{name}")).0
}

/// The `<Real>` element of the variable `name`.
fn real_of<'a>(md: &'a mut FmiModelDescription, name: &str) -> &'a mut RealVariable {
    let v = md
        .model_variables
        .variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name}"));
    match &mut v.value {
        VariableType::Real(r) => r,
        _ => panic!("{name} is not Real"),
    }
}

/// The `<Unknown>` of `list` (outputs, derivatives or initial unknowns) at position `i`.
fn unknowns(
    md: &mut FmiModelDescription,
    list: fn(
        &mut model_description::schema::ModelStructure,
    ) -> &mut Option<model_description::schema::Unknowns>,
) -> &mut Vec<model_description::schema::Unknown> {
    &mut list(&mut md.model_structure)
        .as_mut()
        .expect("the list is declared")
        .unknowns
}

#[test]
fn the_validator_finds_each_broken_model_exchange_rule() {
    let clean = &model().md;
    assert_eq!(common::validate::problems(clean), Vec::<String>::new());
    type Break = fn(&mut FmiModelDescription);
    let cases: [(&str, &str, Break); 11] = [
        (
            "der(wk1) points at the fixed parameter k",
            "referenced by the derivative der(wk1) is not continuous",
            |md| real_of(md, "der(wk1)").derivative = Some(index_of(md, "k")),
        ),
        (
            "der(y1) points at an Enumeration",
            "referenced by the derivative der(y1) is not a Real variable",
            |md| real_of(md, "der(y1)").derivative = Some(index_of(md, "contact_model")),
        ),
        (
            "der(y1) points nowhere",
            "Attribute derivative of variable der(y1) is not a valid variable index",
            |md| real_of(md, "der(y1)").derivative = Some(9999),
        ),
        (
            "a derivative missing from <Derivatives>",
            "The derivatives do not list exactly the variables with a derivative attribute",
            |md| {
                unknowns(md, |m| &mut m.derivatives).pop();
            },
        ),
        (
            "<Derivatives> out of order",
            "The derivatives do not list exactly the variables with a derivative attribute, in order",
            |md| unknowns(md, |m| &mut m.derivatives).swap(0, 1),
        ),
        (
            "numberOfEventIndicators absent",
            "<ModelExchange> requires the attribute numberOfEventIndicators.",
            |md| md.number_of_event_indicators = None,
        ),
        (
            "the derivative der(y1) missing from <InitialUnknowns>",
            "The initial unknowns do not match the expected set of variables",
            |md| {
                let der = index_of(md, "der(y1)");
                unknowns(md, |m| &mut m.initial_unknowns).retain(|u| u.index != der);
            },
        ),
        (
            "the local state wk1 missing from <InitialUnknowns>",
            "The initial unknowns do not match the expected set of variables",
            |md| {
                let wk1 = index_of(md, "wk1");
                unknowns(md, |m| &mut m.initial_unknowns).retain(|u| u.index != wk1);
            },
        ),
        (
            "<InitialUnknowns> out of order",
            "The initial unknowns are not in strictly ascending index order",
            |md| {
                let list = unknowns(md, |m| &mut m.initial_unknowns);
                let n = list.len();
                list.swap(0, n - 1);
            },
        ),
        (
            "der(y1) depends on the parameter k",
            "which is neither an input nor a continuous state",
            |md| {
                let k = index_of(md, "k").to_string();
                unknowns(md, |m| &mut m.derivatives)[0].dependencies = Some(k);
            },
        ),
        (
            "y1 depends on the derivative der(y1)",
            "which is neither an input nor a continuous state",
            |md| {
                let der = index_of(md, "der(y1)").to_string();
                unknowns(md, |m| &mut m.outputs)[0].dependencies = Some(der);
            },
        ),
    ];
    for (what, want, break_it) in cases {
        let mut md = clean.clone();
        break_it(&mut md);
        let problems = common::validate::problems(&md).join("\n");
        assert!(
            problems.contains(want),
            "{what}: {want:?} not found in:\n{problems}"
        );
    }
}

#[test]
fn capabilities_and_default_experiment_are_declared() {
    let m = &model().md;
    let me = m.model_exchange.as_ref().expect("<ModelExchange> missing");
    assert_eq!(me.model_identifier, md::MODEL_IDENTIFIER);
    assert!(me.can_get_and_set_fmu_state(), "ME canGetAndSetFMUstate");
    assert!(me.can_serialize_fmu_state(), "ME canSerializeFMUstate");
    assert!(me.can_not_use_memory_management_functions());
    assert_eq!(me.completed_integrator_step_not_needed, Some(false));
    assert_eq!(me.provides_directional_derivative, Some(true));
    assert_eq!(
        m.number_of_event_indicators,
        Some(md::NUMBER_OF_EVENT_INDICATORS as u32)
    );
    assert_eq!(
        m.model_structure.derivatives().len(),
        md::NUMBER_OF_CONTINUOUS_STATES
    );
    let cs = m.co_simulation.as_ref().expect("<CoSimulation> missing");
    assert_eq!(cs.model_identifier, md::MODEL_IDENTIFIER);
    assert_eq!(cs.model_identifier, "LunarRoverQuarterCar");
    assert!(
        cs.can_handle_variable_communication_step_size(),
        "canHandleVariableCommunicationStepSize"
    );
    assert!(cs.can_get_and_set_fmu_state(), "canGetAndSetFMUstate");
    assert!(cs.can_serialize_fmu_state(), "canSerializeFMUstate");
    assert!(
        cs.can_not_use_memory_management_functions(),
        "canNotUseMemoryManagementFunctions"
    );
    assert!(cs.can_interpolate_inputs(), "canInterpolateInputs");
    assert_eq!(
        cs.max_output_derivative_order(),
        1,
        "maxOutputDerivativeOrder"
    );
    assert!(
        cs.provides_directional_derivative(),
        "providesDirectionalDerivative"
    );
    assert_eq!(model().default_experiment(), (0.0, 10.0, 1e-3, 1e-4));
    let cats: Vec<&str> = m.categories().iter().map(|c| c.name.as_str()).collect();
    for c in [
        "logEvents",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
        "logAll",
        "logCalls",
    ] {
        assert!(cats.contains(&c), "log category {c} not declared: {cats:?}");
    }
}

#[test]
fn value_references_are_unique_per_base_type_and_agree_with_the_crate() {
    let mut seen: HashMap<(Base, u32), &str> = HashMap::new();
    let mut dup = Vec::new();
    for v in &model().vars {
        if let Some(first) = seen.insert((v.base, v.vr), &v.name) {
            dup.push(format!(
                "{:?} vr {} used by {first} and {}",
                v.base, v.vr, v.name
            ));
        }
    }
    assert!(
        dup.is_empty(),
        "duplicate value references:\n{}",
        dup.join("\n")
    );
    assert_eq!(model().var("time").vr, 0, "time must be Real vr 0");
    assert_eq!(model().var("time").base, Base::Real);
    for v in &model().vars {
        assert_eq!(
            vr(&v.name),
            v.vr,
            "by_name({}) disagrees with the XML",
            v.name
        );
        let kind = match v.base {
            Base::Real => md::BaseKind::Real,
            Base::Integer => md::BaseKind::Integer,
            Base::Boolean => md::BaseKind::Boolean,
            Base::String => md::BaseKind::String,
        };
        let found = md::find(kind, v.vr).map(|(_, var)| var.name);
        assert_eq!(
            found,
            Some(v.name.as_str()),
            "find({kind:?}, {}) must give {}",
            v.vr,
            v.name
        );
    }
    // The generated constants are the same numbers.
    assert_eq!(md::vr::time, model().var("time").vr);
    assert_eq!(md::vr::y1, model().var("y1").vr);
    assert_eq!(md::vr::K, model().var("K").vr);
    assert_eq!(md::vr::k, model().var("k").vr);
    assert_eq!(md::vr::seed, model().var("seed").vr);
    assert_eq!(md::vr::in_contact, model().var("in_contact").vr);
    assert_eq!(md::VARIABLES.len(), model().vars.len());
}

#[test]
fn guid_of_the_xml_is_the_binarys() {
    assert_eq!(
        guid(),
        md::GUID,
        "XML guid vs lunar_rover::model_description::GUID"
    );
    let so = std::fs::read(so_path()).expect("read the .so");
    let needle = md::GUID.as_bytes();
    assert!(
        so.windows(needle.len()).any(|w| w == needle),
        "the packaged .so does not contain the GUID {}",
        md::GUID
    );
    // Instantiation with the XML's GUID works and logs no error.
    let inst = instantiate("guid_ok");
    assert!(errors(&inst.logs()).is_empty(), "{:?}", inst.logs());
    // A wrong GUID is refused with a log line.
    let wrong = "{00000000-0000-0000-0000-000000000000}";
    let err = fmi2_importer::Instance::instantiate(
        load(),
        "guid_wrong",
        wrong,
        &resource_uri(),
        false,
        false,
    )
    .err()
    .expect("fmi2Instantiate accepted a wrong GUID");
    assert_eq!(
        errors(&err.logs).len(),
        1,
        "one error line expected: {:?}",
        err.logs
    );
    assert!(
        err.logs[0].message.contains(wrong),
        "the log line must name the wrong GUID: {:?}",
        err.logs
    );
}

#[test]
fn archive_layout_follows_the_standard() {
    let names = common::fmu::zip_entry_names(fmu_path()).expect("list the .fmu");
    let so = format!("binaries/linux64/{}.so", md::MODEL_IDENTIFIER);
    let dll = format!("binaries/win64/{}.dll", md::MODEL_IDENTIFIER);
    // The suite requires the Windows binary (tests/run_all.sh sets LUNAR_FMU_WIN64=require);
    // a local `--host-only` build packages linux64 alone.
    let win64_required = std::env::var("LUNAR_FMU_WIN64").as_deref() == Ok("require");
    let mut required = vec![
        "modelDescription.xml",
        so.as_str(),
        "documentation/index.html",
    ];
    if win64_required {
        required.push(dll.as_str());
    }
    for required in required {
        assert!(
            names.iter().any(|n| n == required),
            "{required} missing from the .fmu: {names:?}"
        );
    }
    let allowed_top = [
        "modelDescription.xml",
        "model.png",
        "binaries",
        "documentation",
        "resources",
        "sources",
        "extra",
    ];
    for n in &names {
        assert!(!n.contains('\\'), "backslash in entry {n:?}");
        assert!(
            !n.starts_with('/') && !n.starts_with("./"),
            "entry {n:?} must be relative without ./"
        );
        assert!(
            !n.split('/').any(|p| p == ".." || p == "."),
            "entry {n:?} has . or .. components"
        );
        let top = n.split('/').next().unwrap_or("");
        assert!(
            allowed_top.contains(&top),
            "unexpected top-level entry {n:?}"
        );
        if let Some(rest) = n.strip_prefix("binaries/") {
            assert!(
                rest.is_empty()
                    || rest == "linux64/"
                    || rest == "win64/"
                    || rest == format!("linux64/{}.so", md::MODEL_IDENTIFIER)
                    || rest == format!("win64/{}.dll", md::MODEL_IDENTIFIER),
                "unexpected binary entry {n:?}"
            );
        }
    }
    let unique: HashSet<&String> = names.iter().collect();
    assert_eq!(unique.len(), names.len(), "duplicate entries: {names:?}");
    let so_bytes = common::fmu::zip_entry(fmu_path(), &so).expect("read the .so entry");
    assert!(so_bytes.starts_with(b"\x7fELF"), "{so} is not an ELF file");
    if names.contains(&dll) {
        let dll_bytes = common::fmu::zip_entry(fmu_path(), &dll).expect("read the .dll entry");
        assert!(dll_bytes.starts_with(b"MZ"), "{dll} is not a PE file");
    }
    let doc = String::from_utf8(
        common::fmu::zip_entry(fmu_path(), "documentation/index.html").expect("index.html"),
    )
    .expect("index.html is not UTF-8");
    for v in &model().vars {
        assert!(
            doc.contains(&v.name),
            "documentation/index.html does not mention variable {}",
            v.name
        );
    }
}

#[test]
#[cfg_attr(
    windows,
    ignore = "reads the ELF binary with objdump; the DLL's imports are checked by packaging (pe.rs)"
)]
fn the_library_depends_only_on_libc_libm_libgcc_s_and_the_loader() {
    let out = std::process::Command::new("objdump")
        .arg("-p")
        .arg(so_path())
        .output()
        .expect("run objdump -p");
    assert!(
        out.status.success(),
        "objdump failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let needed: Vec<&str> = text
        .lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            (it.next() == Some("NEEDED")).then(|| it.next().unwrap_or(""))
        })
        .collect();
    assert!(
        needed.contains(&"libc.so.6"),
        "no NEEDED libc.so.6 parsed from objdump -p: {needed:?}"
    );
    // libpthread and libdl are parts of glibc, separate libraries before glibc 2.34: the
    // portable build (linked against glibc 2.17) names them.
    let allowed = |n: &str| {
        n.starts_with("libc.so.")
            || n.starts_with("libm.so.")
            || n.starts_with("libgcc_s.so.")
            || n.starts_with("ld-linux")
            || n.starts_with("libpthread.so.")
            || n.starts_with("libdl.so.")
    };
    let extra: Vec<&&str> = needed.iter().filter(|n| !allowed(n)).collect();
    assert!(
        extra.is_empty(),
        "unexpected dynamic dependencies {extra:?} (all: {needed:?})"
    );
}

#[test]
fn version_and_types_platform() {
    assert_eq!(load().get_version(), "2.0");
    assert_eq!(load().get_types_platform(), "default");
}

/// FMU with `contact` vs the core with the same parameters, 2 s at 1e-3, COMPARED to TOL.
fn fmu_matches_core(item: &str, contact: ContactModel) {
    let steps = uniform_steps(0.0, 1e-3, 2000);
    let mut inst = initialized(&format!("core_{item}"), &[contact_setting(item)]);
    let fmu = fmu_trace(&mut inst, &steps, &COMPARED);
    let core = core_trace(&params_with(contact), Inputs::default(), &steps, &COMPARED);
    if let Some(d) = fmu.first_difference(&core, TOL) {
        panic!("contact_model {item}: FMU vs core: {d}");
    }
    assert!(errors(&inst.logs()).is_empty(), "{:?}", inst.logs());
    // The comparison is not vacuous: the sprung mass moves.
    let y1 = fmu.col("y1");
    let spread =
        y1.iter().cloned().fold(f64::MIN, f64::max) - y1.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 1e-4, "{item}: y1 barely moves ({spread} m)");
}

#[test]
fn fmu_matches_core_rigid() {
    let (item, cm) = CONTACT_MODELS[0];
    fmu_matches_core(item, cm);
}

#[test]
fn fmu_matches_core_soil() {
    let (item, cm) = CONTACT_MODELS[1];
    fmu_matches_core(item, cm);
}

#[test]
fn fmu_matches_core_soil_hysteretic() {
    let (item, cm) = CONTACT_MODELS[2];
    fmu_matches_core(item, cm);
}

/// Every enumeration item of the FMU reaches the core as the same choice: 0.3 s with the item
/// set through the FMU vs the core with the corresponding `Params` field.
#[test]
fn every_enumeration_item_maps_to_the_same_core_choice() {
    use lunar_rover::{LoadLaw, RoadClass, RoadMethod, SoilPreset};
    let d = Params::default;
    let cases: Vec<(&str, &str, Params)> = vec![
        (
            "load_law",
            "paper",
            Params {
                load_law: LoadLaw::Paper,
                ..d()
            },
        ),
        (
            "load_law",
            "bekker",
            Params {
                load_law: LoadLaw::Bekker,
                ..d()
            },
        ),
        (
            "load_law",
            "wong_reece",
            Params {
                load_law: LoadLaw::WongReece,
                ..d()
            },
        ),
        (
            "load_law",
            "wong_reece_quadrature",
            Params {
                load_law: LoadLaw::WongReeceQuadrature,
                ..d()
            },
        ),
        (
            "road_method",
            "ar1",
            Params {
                road_method: RoadMethod::Ar1,
                ..d()
            },
        ),
        (
            "road_method",
            "harmonic",
            Params {
                road_method: RoadMethod::Harmonic,
                ..d()
            },
        ),
        (
            "road_method",
            "time_filter",
            Params {
                road_method: RoadMethod::TimeFilter,
                ..d()
            },
        ),
        (
            "road_method",
            "external",
            Params {
                road_method: RoadMethod::External,
                ..d()
            },
        ),
        (
            "road_class",
            "A",
            Params {
                road_class: RoadClass::A,
                ..d()
            },
        ),
        (
            "road_class",
            "B",
            Params {
                road_class: RoadClass::B,
                ..d()
            },
        ),
        (
            "road_class",
            "C",
            Params {
                road_class: RoadClass::C,
                ..d()
            },
        ),
        (
            "road_class",
            "D",
            Params {
                road_class: RoadClass::D,
                ..d()
            },
        ),
        (
            "road_class",
            "E",
            Params {
                road_class: RoadClass::E,
                ..d()
            },
        ),
        (
            "road_class",
            "F",
            Params {
                road_class: RoadClass::F,
                ..d()
            },
        ),
        (
            "road_class",
            "G",
            Params {
                road_class: RoadClass::G,
                ..d()
            },
        ),
        (
            "road_class",
            "H",
            Params {
                road_class: RoadClass::H,
                ..d()
            },
        ),
        (
            "road_class",
            "custom",
            Params {
                road_class: RoadClass::Custom,
                ..d()
            },
        ),
        (
            "soil_preset",
            "custom",
            Params {
                soil_preset: SoilPreset::Custom,
                ..d()
            },
        ),
        (
            "soil_preset",
            "lunar_nominal",
            Params {
                soil_preset: SoilPreset::LunarNominal,
                ..d()
            },
        ),
        (
            "soil_preset",
            "lunar_simulant",
            Params {
                soil_preset: SoilPreset::LunarSimulant,
                ..d()
            },
        ),
        (
            "soil_preset",
            "lete_sand",
            Params {
                soil_preset: SoilPreset::LeteSand,
                ..d()
            },
        ),
        (
            "soil_preset",
            "dry_sand",
            Params {
                soil_preset: SoilPreset::DrySand,
                ..d()
            },
        ),
        (
            "soil_preset",
            "sandy_loam",
            Params {
                soil_preset: SoilPreset::SandyLoam,
                ..d()
            },
        ),
        (
            "soil_preset",
            "clayey_soil",
            Params {
                soil_preset: SoilPreset::ClayeySoil,
                ..d()
            },
        ),
        (
            "soil_preset",
            "snow",
            Params {
                soil_preset: SoilPreset::Snow,
                ..d()
            },
        ),
    ];
    // Every declared item is covered.
    for var in ["load_law", "road_method", "road_class", "soil_preset"] {
        let ty = model().var(var).enum_type.clone().expect("enumeration");
        let items = md::enum_type(&ty).expect("type").items;
        for it in items {
            assert!(
                cases.iter().any(|c| c.0 == var && c.1 == it.name),
                "{var} item {} not covered",
                it.name
            );
        }
    }
    let steps = uniform_steps(0.0, 1e-3, 300);
    for (var, item, params) in cases {
        let mut inst = initialized(
            &format!("{var}_{item}"),
            &[(var, Value::Int(enum_value(var, item)))],
        );
        let fmu = fmu_trace(&mut inst, &steps, &COMPARED);
        let core = core_trace(&params, Inputs::default(), &steps, &COMPARED);
        if let Some(diff) = fmu.first_difference(&core, TOL) {
            panic!("{var} = {item}: FMU vs core: {diff}");
        }
    }
}

#[test]
fn default_experiment_matches_core_in_every_output() {
    let names = all_output_names();
    let fmu = default_experiment(&[], &names);
    assert_eq!(fmu.rows.len(), 10_001);
    for (i, row) in fmu.rows.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            assert!(x.is_finite(), "{} = {x} at row {i}", names[j]);
        }
    }
    let core = core_trace(
        &Params::default(),
        Inputs::default(),
        &default_steps(),
        &names,
    );
    if let Some(d) = fmu.first_difference(&core, TOL) {
        panic!("default experiment, FMU vs core: {d}");
    }
}

#[test]
fn inputs_reach_the_core() {
    // External road, speed, external force and slip changed between steps, with the quadrature
    // load law so that the slip matters.
    let settings = [
        (
            "road_method",
            Value::Int(enum_value("road_method", "external")),
        ),
        (
            "load_law",
            Value::Int(enum_value("load_law", "wong_reece_quadrature")),
        ),
    ];
    let params = Params {
        road_method: lunar_rover::RoadMethod::External,
        load_law: lunar_rover::LoadLaw::WongReeceQuadrature,
        ..Params::default()
    };
    let mut inst = initialized("inputs", &settings);
    let steps = uniform_steps(0.0, 1e-3, 1000);
    let input_at = |i: usize| {
        let t = i as f64 * 1e-3;
        Inputs {
            v: 2.0 + t,
            q_ext: 0.02 * lunar_rover::math::sin(2.0 * std::f64::consts::PI * 1.5 * t),
            f_ext: 40.0 * t,
            s: 0.3 * t,
        }
    };
    let mut sim = QuarterCarRun::start(
        &params.quarter_car().expect("valid parameters"),
        Inputs::default(),
        0.0,
    )
    .expect("core start");
    for (i, &(t, h)) in steps.iter().enumerate() {
        let u = input_at(i);
        let s = inst.set_real(
            &[vr("v"), vr("q_ext"), vr("F_ext"), vr("s")],
            &[u.v, u.q_ext, u.f_ext, u.s],
        );
        expect_ok(&inst, s, "set inputs");
        sim.set_inputs(u).expect("core set_inputs");
        ok(&mut inst, "fmi2DoStep", |i| i.do_step(t, h, true));
        sim.advance(t, h).expect("core advance");
        let got = read(&inst, &COMPARED);
        let out = sim.outputs();
        for (n, g) in COMPARED.iter().zip(got) {
            let want = out.get(n).expect("core output");
            assert!(
                (g - want).abs() <= TOL * 1f64.max(g.abs()),
                "{n} at t = {}: FMU {g:e} vs core {want:e}",
                t + h
            );
        }
    }
    // The FMU reports the inputs it was given.
    let back = read(&inst, &["v", "q_ext", "F_ext", "s"]);
    let u = input_at(999);
    assert_eq!(back, vec![u.v, u.q_ext, u.f_ext, u.s]);
    let q = read(&inst, &["q"])[0];
    assert!(
        (q - u.q_ext).abs() < 1e-12,
        "external road: q = {q} vs q_ext = {}",
        u.q_ext
    );
}

#[test]
fn tunable_suspension_change_takes_effect_like_in_the_core() {
    let steps = uniform_steps(0.0, 1e-3, 1000);
    let mut inst = initialized("tunable", &[]);
    let mut sim = QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
        .expect("core");
    let mut changed_vs_default = false;
    let mut reference = initialized("tunable_ref", &[]);
    for (i, &(t, h)) in steps.iter().enumerate() {
        if i == 500 {
            let s = inst.set_real(&[vr("k"), vr("c")], &[20_000.0, 3000.0]);
            expect_ok(&inst, s, "set tunable k, c in stepComplete");
            sim.set_suspension(20_000.0, 3000.0)
                .expect("core set_suspension");
        }
        ok(&mut inst, "fmi2DoStep", |i| i.do_step(t, h, true));
        ok(&mut reference, "fmi2DoStep", |i| i.do_step(t, h, true));
        sim.advance(t, h).expect("core advance");
        let got = read(&inst, &COMPARED);
        let unchanged = read(&reference, &COMPARED);
        changed_vs_default |= got
            .iter()
            .zip(&unchanged)
            .any(|(a, b)| a.to_bits() != b.to_bits());
        let out = sim.outputs();
        for (n, g) in COMPARED.iter().zip(got) {
            let want = out.get(n).expect("core output");
            assert!(
                (g - want).abs() <= TOL * 1f64.max(g.abs()),
                "{n} at t = {}: FMU {g:e} vs core {want:e}",
                t + h
            );
        }
    }
    assert!(changed_vs_default, "changing k and c had no effect");
    assert_eq!(read(&inst, &["k", "c"]), vec![20_000.0, 3000.0]);
}

#[test]
fn calculated_parameters_are_finite_and_equal_the_cores_after_initialization() {
    let inst = initialized("calculated", &[]);
    let sim = QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
        .expect("core");
    let out = sim.outputs();
    let calc = model().calculated_parameters();
    assert!(
        calc.len() >= 14,
        "expected ks, ct, z0, k_soil, f_mode1/2, zeta_mode1/2, eig*: {}",
        calc.len()
    );
    for v in calc {
        let got = read(&inst, &[v.name.as_str()])[0];
        assert!(
            got.is_finite(),
            "{} = {got} after ExitInitializationMode",
            v.name
        );
        let want = out
            .get(&v.name)
            .unwrap_or_else(|| panic!("core has no {}", v.name));
        assert!(
            (got - want).abs() <= TOL * 1f64.max(got.abs()),
            "{}: FMU {got:e} vs core {want:e}",
            v.name
        );
    }
    let [z0, ks, f1, f2] = read(&inst, &["z0", "ks", "f_mode1", "f_mode2"])[..] else {
        unreachable!()
    };
    // MODEL.md section 7: ks = 826 087 N/m^3, z0 (paper law) = 13.41 mm.
    assert!((ks - 826_087.0).abs() < 1.0, "ks = {ks}");
    assert!((z0 - 13.41e-3).abs() < 0.01e-3, "z0 = {z0} m");
    assert!(f1 <= f2, "modes not sorted: {f1} > {f2}");
}

/// Runs seeds interleaved in one thread and checks each equals its solo run.
fn solo(seed: i32, steps: &[(f64, f64)]) -> Trace {
    let mut inst = initialized(&format!("solo{seed}"), &[("seed", Value::Int(seed))]);
    fmu_trace(&mut inst, steps, &COMPARED)
}

#[test]
fn two_instances_in_one_thread_stay_independent() {
    let steps = uniform_steps(0.0, 1e-3, 1000);
    let mut a = initialized("a", &[("seed", Value::Int(1))]);
    let mut b = initialized("b", &[("seed", Value::Int(2))]);
    let mut c = initialized("c", &[("seed", Value::Int(1))]);
    let (mut ta, mut tb, mut tc) = (
        Trace::new(&COMPARED),
        Trace::new(&COMPARED),
        Trace::new(&COMPARED),
    );
    ta.push(0.0, read(&a, &COMPARED));
    tb.push(0.0, read(&b, &COMPARED));
    tc.push(0.0, read(&c, &COMPARED));
    for &(t, h) in &steps {
        for (inst, tr) in [(&mut a, &mut ta), (&mut b, &mut tb), (&mut c, &mut tc)] {
            ok(inst, "fmi2DoStep", |i| i.do_step(t, h, true));
            tr.push(t + h, read(inst, &COMPARED));
        }
    }
    let solo1 = solo(1, &steps);
    let solo2 = solo(2, &steps);
    assert_eq!(
        ta.first_bit_difference(&solo1),
        None,
        "seed 1 interleaved vs alone"
    );
    assert_eq!(
        tc.first_bit_difference(&solo1),
        None,
        "second seed-1 instance vs alone"
    );
    assert_eq!(
        tb.first_bit_difference(&solo2),
        None,
        "seed 2 interleaved vs alone"
    );
    assert!(
        ta.first_bit_difference(&tb).is_some(),
        "seeds 1 and 2 gave identical runs"
    );
}

#[test]
fn instances_in_two_threads_stay_independent() {
    let steps = uniform_steps(0.0, 1e-3, 1000);
    let run = |seed: i32| {
        let steps = steps.clone();
        std::thread::spawn(move || {
            let mut inst = initialized(&format!("thread{seed}"), &[("seed", Value::Int(seed))]);
            fmu_trace(&mut inst, &steps, &COMPARED)
        })
    };
    let handles = [run(3), run(4), run(3), run(4)];
    let traces: Vec<Trace> = handles
        .into_iter()
        .map(|h| h.join().expect("thread panicked"))
        .collect();
    let solo3 = solo(3, &steps);
    let solo4 = solo(4, &steps);
    assert_eq!(
        traces[0].first_bit_difference(&solo3),
        None,
        "seed 3 in a thread vs alone"
    );
    assert_eq!(
        traces[2].first_bit_difference(&solo3),
        None,
        "second seed 3 thread vs alone"
    );
    assert_eq!(
        traces[1].first_bit_difference(&solo4),
        None,
        "seed 4 in a thread vs alone"
    );
    assert_eq!(
        traces[3].first_bit_difference(&solo4),
        None,
        "second seed 4 thread vs alone"
    );
    assert!(
        solo3.first_bit_difference(&solo4).is_some(),
        "seeds 3 and 4 gave identical runs"
    );
}

/// Applies `settings` in the instantiated state, initialises and runs `steps`.
fn run_from_instantiated(
    inst: &mut Inst,
    settings: &[(&str, Value)],
    steps: &[(f64, f64)],
    names: &[&str],
) -> Trace {
    for (n, v) in settings {
        let s = set(inst, n, *v);
        expect_ok(inst, s, &format!("set {n}"));
    }
    ok(inst, "fmi2SetupExperiment", |i| {
        i.setup_experiment(None, 0.0, None)
    });
    ok(inst, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    });
    ok(inst, "fmi2ExitInitializationMode", |i| {
        i.exit_initialization_mode()
    });
    fmu_trace(inst, steps, names)
}

#[test]
fn reset_restores_start_values_and_reproduces_the_first_run() {
    let names = all_output_names();
    let steps = uniform_steps(0.0, 1e-3, 800);
    let settings = [
        contact_setting("soil_hysteretic"),
        ("seed", Value::Int(7)),
        ("k", Value::Real(7000.0)),
        ("v", Value::Real(3.0)),
    ];
    let mut inst = instantiate("reset");
    let first = run_from_instantiated(&mut inst, &settings, &steps, &names);
    ok(&mut inst, "fmi2Reset", |i| i.reset());
    let second = run_from_instantiated(&mut inst, &settings, &steps, &names);
    assert_eq!(
        second.first_bit_difference(&first),
        None,
        "run after Reset vs first run"
    );

    // A Reset while stepping, then nothing set: every start value is back (checked in
    // initialization mode) and the run equals a fresh default instance's.
    ok(&mut inst, "fmi2Reset", |i| i.reset());
    ok(&mut inst, "fmi2SetupExperiment", |i| {
        i.setup_experiment(None, 0.0, None)
    });
    ok(&mut inst, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    });
    for v in model().filter(|v| v.is_settable_kind()) {
        let want = v
            .start_f64()
            .unwrap_or_else(|| panic!("{} has no start", v.name));
        let got = read(&inst, &[v.name.as_str()])[0];
        assert_eq!(
            got.to_bits(),
            want.to_bits(),
            "{} after Reset: {got} vs start {want}",
            v.name
        );
    }
    ok(&mut inst, "fmi2ExitInitializationMode", |i| {
        i.exit_initialization_mode()
    });
    let after_reset = fmu_trace(&mut inst, &steps, &names);
    let mut fresh = initialized("fresh", &[]);
    let fresh_run = fmu_trace(&mut fresh, &steps, &names);
    assert_eq!(
        after_reset.first_bit_difference(&fresh_run),
        None,
        "default run after Reset vs fresh instance"
    );
}

/// Continues `inst` over `steps`, recording every output.
fn continue_run(inst: &mut Inst, steps: &[(f64, f64)], names: &[&str]) -> Trace {
    fmu_trace(inst, steps, names)
}

fn state_round_trip(item: &str) {
    let names = all_output_names();
    let settings = [contact_setting(item), ("seed", Value::Int(11))];
    let mut inst = initialized(&format!("state_{item}"), &settings);
    let first = uniform_steps(0.0, 1e-3, 500);
    let second = uniform_steps(0.5, 1e-3, 500);
    continue_run(&mut inst, &first, &names);
    let state = inst
        .get_fmu_state()
        .unwrap_or_else(|s| panic!("fmi2GetFMUstate: {s}; {:?}", inst.logs()));
    let a = continue_run(&mut inst, &second, &names);
    ok(&mut inst, "fmi2SetFMUstate", |i| i.set_fmu_state(&state));
    let b = continue_run(&mut inst, &second, &names);
    assert_eq!(
        b.first_bit_difference(&a),
        None,
        "{item}: continuation after SetFMUstate differs"
    );
    // Metric accumulators are part of the state: they must not be reset to zero.
    let [rms, mtvv, vdv] = read(&inst, &["a_w_rms", "mtvv", "vdv"])[..] else {
        unreachable!()
    };
    assert!(
        rms > 0.0 && mtvv > 0.0 && vdv > 0.0,
        "{item}: metrics {rms} {mtvv} {vdv}"
    );

    // Overwriting the same state with fmi2GetFMUstate, then restoring it, continues as well.
    let mut state = state;
    ok(&mut inst, "fmi2GetFMUstate (update)", |i| {
        i.update_fmu_state(&mut state)
    });
    let third = uniform_steps(1.0, 1e-3, 200);
    let c = continue_run(&mut inst, &third, &names);
    ok(&mut inst, "fmi2SetFMUstate", |i| i.set_fmu_state(&state));
    let d = continue_run(&mut inst, &third, &names);
    assert_eq!(
        d.first_bit_difference(&c),
        None,
        "{item}: continuation after updated state differs"
    );
    ok(&mut inst, "fmi2FreeFMUstate", |i| i.free_fmu_state(state));
    assert!(errors(&inst.logs()).is_empty(), "{:?}", inst.logs());
}

#[test]
fn fmu_state_round_trip_rigid() {
    state_round_trip("rigid");
}

#[test]
fn fmu_state_round_trip_soil() {
    state_round_trip("soil");
}

#[test]
fn fmu_state_round_trip_soil_hysteretic() {
    state_round_trip("soil_hysteretic");
}

fn serialize_round_trip(item: &str) {
    let names = all_output_names();
    // Non-default parameters and inputs: the fresh instance is left at its defaults, so all of
    // them must come from the serialized state.
    let settings = [
        contact_setting(item),
        ("seed", Value::Int(5)),
        ("k", Value::Real(7000.0)),
        ("v", Value::Real(3.5)),
    ];
    let mut a = initialized(&format!("ser_{item}"), &settings);
    continue_run(&mut a, &uniform_steps(0.0, 1e-3, 500), &names);
    let state = a
        .get_fmu_state()
        .unwrap_or_else(|s| panic!("fmi2GetFMUstate: {s}; {:?}", a.logs()));
    let bytes = a
        .serialize_fmu_state(&state)
        .unwrap_or_else(|s| panic!("serialize: {s}; {:?}", a.logs()));
    let again = a.serialize_fmu_state(&state).expect("serialize twice");
    assert_eq!(bytes, again, "{item}: serialization is not deterministic");
    let second = uniform_steps(0.5, 1e-3, 500);
    let reference = continue_run(&mut a, &second, &names);

    let mut b = initialized(&format!("fresh_{item}"), &[]);
    let restored = b
        .deserialize_fmu_state(&bytes)
        .unwrap_or_else(|s| panic!("deserialize: {s}; {:?}", b.logs()));
    ok(&mut b, "fmi2SetFMUstate of the deserialized state", |i| {
        i.set_fmu_state(&restored)
    });
    let time = read(&b, &["time"])[0];
    assert!(
        (time - 0.5).abs() < 1e-9,
        "{item}: time after restore = {time}"
    );
    assert_eq!(
        read(&b, &["k", "v", "seed", "contact_model"]),
        read(&a, &["k", "v", "seed", "contact_model"])
    );
    let continued = continue_run(&mut b, &second, &names);
    assert_eq!(
        continued.first_bit_difference(&reference),
        None,
        "{item}: deserialized continuation differs"
    );
    // Deserialising into the instance that made it works too.
    let again_state = a
        .deserialize_fmu_state(&bytes)
        .expect("deserialize into the source instance");
    ok(&mut a, "fmi2SetFMUstate", |i| i.set_fmu_state(&again_state));
    let continued_a = continue_run(&mut a, &second, &names);
    assert_eq!(
        continued_a.first_bit_difference(&reference),
        None,
        "{item}: source instance continuation differs"
    );
    ok(&mut a, "fmi2FreeFMUstate", |i| i.free_fmu_state(state));
    ok(&mut a, "fmi2FreeFMUstate", |i| {
        i.free_fmu_state(again_state)
    });
    ok(&mut b, "fmi2FreeFMUstate", |i| i.free_fmu_state(restored));
}

#[test]
fn serialize_round_trip_rigid() {
    serialize_round_trip("rigid");
}

#[test]
fn serialize_round_trip_soil() {
    serialize_round_trip("soil");
}

#[test]
fn serialize_round_trip_soil_hysteretic() {
    serialize_round_trip("soil_hysteretic");
}

#[test]
fn fmpy_like_accumulated_communication_points_are_accepted() {
    // fmpy accumulates t += h: ten steps of 0.1 reach 0.9999999999999999, and its output grid
    // gives h = 0.0040000000000000036.
    let mut steps = Vec::new();
    let mut t = 0.0f64;
    for _ in 0..10 {
        steps.push((t, 0.1));
        t += 0.1;
    }
    assert_eq!(t, 0.9999999999999999);
    let h = 0.0040000000000000036;
    for _ in 0..250 {
        steps.push((t, h));
        t += h;
    }
    let mut inst = initialized("fmpy_times", &[]);
    let fmu = fmu_trace(&mut inst, &steps, &COMPARED);
    let time = read(&inst, &["time"])[0];
    assert!((time - t).abs() < 1e-9, "time = {time}, master's t = {t}");
    let core = core_trace(&Params::default(), Inputs::default(), &steps, &COMPARED);
    if let Some(d) = fmu.first_difference(&core, TOL) {
        panic!("accumulated times, FMU vs core: {d}");
    }
}

#[test]
fn variable_communication_step_sizes_match_the_core() {
    let sizes = [
        1e-3,
        2.5e-3,
        0.1,
        1e-4,
        1.0 / 30.0,
        0.2,
        7e-4,
        0.05,
        3e-3,
        0.123,
    ];
    let mut steps = Vec::new();
    let mut t = 0.0;
    for i in 0..40 {
        let h = sizes[i % sizes.len()];
        steps.push((t, h));
        t += h;
    }
    for item in ["soil", "soil_hysteretic"] {
        let contact = CONTACT_MODELS
            .iter()
            .find(|c| c.0 == item)
            .map(|c| c.1)
            .expect("model");
        let mut inst = initialized(&format!("varstep_{item}"), &[contact_setting(item)]);
        let fmu = fmu_trace(&mut inst, &steps, &COMPARED);
        let core = core_trace(&params_with(contact), Inputs::default(), &steps, &COMPARED);
        if let Some(d) = fmu.first_difference(&core, TOL) {
            panic!("{item}, variable steps, FMU vs core: {d}");
        }
        let time = read(&inst, &["time"])[0];
        assert!((time - t).abs() < 1e-9, "time = {time} vs {t}");
    }
}

#[test]
fn instance_name_and_callbacks_are_copied_during_instantiate() {
    let first = Capture::default();
    let second = Capture::default();
    let mut callbacks = first.callbacks();
    let mut name: Vec<u8> = b"copied_name\0".to_vec();
    let guid_c = CString::new(guid()).expect("guid");
    let uri = CString::new(resource_uri()).expect("uri");
    let f = load().functions();
    // SAFETY: valid strings and callbacks for the duration of the call.
    let c = unsafe {
        (f.fmi2Instantiate)(
            name.as_ptr() as *const c_char,
            FMI2_CO_SIMULATION,
            guid_c.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", first.take());
    // Overwrite what we passed: a copying FMU must not notice.
    callbacks = second.callbacks();
    name.copy_from_slice(b"XXXXXXXXXXX\0");
    std::hint::black_box((&callbacks, &name));
    // SAFETY: c is a live instance; DoStep in the instantiated state is illegal and logs.
    let s = unsafe { (f.fmi2DoStep)(c, 0.0, 1e-3, 1) };
    assert_eq!(Status::from_raw(s), Status::Error);
    let logs = first.take();
    assert!(
        second.take().is_empty(),
        "the FMU used the overwritten callbacks"
    );
    assert_eq!(errors(&logs).len(), 1, "{logs:?}");
    assert_eq!(
        logs[0].instance, "copied_name",
        "the FMU did not copy the instance name"
    );
    // SAFETY: c is live and freed once.
    unsafe { (f.fmi2FreeInstance)(c) };
}

#[test]
fn logger_with_a_null_component_environment_works_like_under_fmpy() {
    let callbacks = logcap::callbacks_with_env(std::ptr::null_mut());
    let name = CString::new("null_env_instance").expect("name");
    let guid_c = CString::new(guid()).expect("guid");
    let uri = CString::new(resource_uri()).expect("uri");
    let f = load().functions();
    // SAFETY: valid arguments for the call.
    let c = unsafe {
        (f.fmi2Instantiate)(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid_c.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(
        !c.is_null(),
        "{:?}",
        logcap::take_null_env("null_env_instance")
    );
    // SAFETY: live instance; an illegal call logs through the NULL environment.
    let s = unsafe { (f.fmi2ExitInitializationMode)(c) };
    assert_eq!(Status::from_raw(s), Status::Error);
    let logs = logcap::take_null_env("null_env_instance");
    assert_eq!(errors(&logs).len(), 1, "{logs:?}");
    // SAFETY: live instance, freed once.
    unsafe { (f.fmi2FreeInstance)(c) };
}

#[test]
fn null_memory_callbacks_are_accepted() {
    assert!(
        model()
            .md
            .co_simulation
            .as_ref()
            .is_some_and(|c| c.can_not_use_memory_management_functions())
    );
    let cap = Capture::default();
    let mut callbacks = cap.callbacks();
    callbacks.allocate_memory = None;
    callbacks.free_memory = None;
    let name = CString::new("no_alloc").expect("name");
    let guid_c = CString::new(guid()).expect("guid");
    let uri = CString::new(resource_uri()).expect("uri");
    let f = load().functions();
    // SAFETY: valid arguments for the call.
    let c = unsafe {
        (f.fmi2Instantiate)(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid_c.as_ptr(),
            uri.as_ptr(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null(), "{:?}", cap.take());
    // SAFETY: live instance, plain arguments.
    unsafe {
        assert_eq!((f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!((f.fmi2EnterInitializationMode)(c), 0);
        assert_eq!((f.fmi2ExitInitializationMode)(c), 0);
        for i in 0..10 {
            assert_eq!((f.fmi2DoStep)(c, f64::from(i) * 1e-3, 1e-3, 1), 0);
        }
        assert_eq!((f.fmi2Terminate)(c), 0);
        (f.fmi2FreeInstance)(c);
    }
    assert!(errors(&cap.take()).is_empty());
}

#[test]
fn debug_logging_honours_categories_and_formats() {
    let declared: HashSet<String> = model()
        .md
        .categories()
        .iter()
        .map(|c| c.name.clone())
        .collect();
    // Logging off: a clean lifecycle logs nothing.
    let mut quiet = initialized("quiet", &[]);
    ok(&mut quiet, "fmi2DoStep", |i| i.do_step(0.0, 1e-3, true));
    assert!(
        quiet.logs().is_empty(),
        "logging off, yet: {:?}",
        quiet.logs()
    );
    // Only logStatusError enabled: successful calls still log nothing.
    ok(&mut quiet, "fmi2SetDebugLogging", |i| {
        i.set_debug_logging(true, &["logStatusError"])
    });
    ok(&mut quiet, "fmi2DoStep", |i| i.do_step(1e-3, 1e-3, true));
    assert!(
        quiet.logs().is_empty(),
        "only logStatusError enabled, yet: {:?}",
        quiet.logs()
    );
    // Everything enabled: calls are logged, in declared categories, with a safe format.
    let mut loud = instantiate("loud");
    ok(&mut loud, "fmi2SetDebugLogging(all)", |i| {
        i.set_debug_logging(true, &[])
    });
    ok(&mut loud, "setup", |i| i.setup_experiment(None, 0.0, None));
    ok(&mut loud, "enter", |i| i.enter_initialization_mode());
    ok(&mut loud, "exit", |i| i.exit_initialization_mode());
    ok(&mut loud, "step", |i| i.do_step(0.0, 1e-3, true));
    assert_eq!(loud.do_step(5.0, 1e-3, true), Status::Error);
    let logs = loud.logs();
    assert!(logs.len() >= 2, "logAll/logCalls enabled but only {logs:?}");
    for r in &logs {
        assert!(
            declared.contains(&r.category),
            "undeclared category {:?} in {r:?}",
            r.category
        );
        let f = r.format.replace("%%", "");
        assert!(
            r.format == "%s" || !f.contains('%'),
            "unsafe printf format {:?}",
            r.format
        );
        assert_eq!(r.instance, "loud");
    }
    assert_eq!(errors(&logs).len(), 1, "{logs:?}");
    // Switching logging off again silences everything but errors.
    ok(&mut loud, "fmi2SetDebugLogging(off)", |i| {
        i.set_debug_logging(false, &[])
    });
    loud.take_logs();
    ok(&mut loud, "step", |i| i.do_step(1e-3, 1e-3, true));
    assert!(
        loud.logs().is_empty(),
        "logging off, yet: {:?}",
        loud.logs()
    );
}
