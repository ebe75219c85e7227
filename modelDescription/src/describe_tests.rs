//! Tests of `describe`: the model descriptions of the workspace's tables, read back with the
//! schema types, against the FMI 2.0 rules and the tables.

use super::*;
use crate::models::quarter_car::TABLE as QC;
use crate::models::road_profile::TABLE as ROAD;
use crate::models::rover_chassis::TABLE as CHASSIS;
use crate::schema::{self as s, VariableType};
use std::collections::{HashMap, HashSet};

/// The described table and its parse.
fn parsed(t: &ModelTable) -> (Described, FmiModelDescription) {
    let d = build(t, t.generation_date_fallback).expect("a valid table");
    let md = FmiModelDescription::from_xml(&d.xml).expect("parses");
    (d, md)
}

fn tables() -> [&'static ModelTable; 3] {
    [&QC, &ROAD, &CHASSIS]
}

#[test]
fn the_model_description_round_trips_through_its_xml() {
    for t in tables() {
        let (d, md) = parsed(t);
        assert_eq!(
            md,
            describe(t, &d.numbering, &d.guid, t.generation_date_fallback)
        );
        assert_eq!(
            md.to_xml().expect("writes"),
            d.xml,
            "{}",
            t.model_identifier
        );
    }
}

#[test]
fn value_references_unique_and_dense_per_base_type() {
    for t in tables() {
        let n = number(t);
        for kind in [BaseKind::Real, BaseKind::Integer, BaseKind::Boolean] {
            let vrs: Vec<u32> = t
                .variables
                .iter()
                .zip(&n.vrs)
                .filter(|(v, _)| v.kind() == kind)
                .map(|(_, vr)| *vr)
                .collect();
            let expected: Vec<u32> = (0..vrs.len() as u32).collect();
            assert_eq!(vrs, expected, "{kind:?} not numbered in table order");
        }
        assert_eq!(
            n.real.len() + n.integer.len() + n.boolean.len(),
            t.variables.len()
        );
    }
    let n = number(&QC);
    let vr = |name: &str| n.vrs[QC.variable(name).unwrap().0];
    assert_eq!(vr("time"), 0);
    assert_eq!(vr("r"), 1);
    assert_ne!(vr("K"), vr("k"));
    // Enumeration shares the Integer space with `seed`.
    let ints: Vec<u32> = [
        "contact_model",
        "load_law",
        "soil_preset",
        "road_method",
        "road_class",
        "seed",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    assert_eq!(ints, vec![0, 1, 2, 3, 4, 5]);
    assert_eq!(vr("in_contact"), 0);
}

#[test]
fn element_order_and_root_attributes() {
    let (d, md) = parsed(&QC);
    // The XSD's order of the top-level elements.
    let order = [
        "<ModelExchange",
        "<CoSimulation",
        "<UnitDefinitions>",
        "<TypeDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
    ];
    let positions: Vec<usize> = order
        .iter()
        .map(|e| d.xml.find(e).unwrap_or_else(|| panic!("{e} missing")))
        .collect();
    assert!(positions.windows(2).all(|w| w[0] < w[1]), "{positions:?}");
    assert!(d.xml.starts_with(s::XML_DECLARATION));
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "LunarRoverQuarterCar");
    assert_eq!(md.variable_naming_convention.as_deref(), Some("flat"));
    assert_eq!(md.number_of_event_indicators, Some(3));
    let me = md.model_exchange.as_ref().expect("ModelExchange");
    assert_eq!(me.model_identifier, "LunarRoverQuarterCar");
    assert_eq!(me.can_get_and_set_fmu_state, Some(true));
    assert_eq!(me.can_serialize_fmu_state, Some(true));
    assert_eq!(me.completed_integrator_step_not_needed, Some(false));
    assert_eq!(me.provides_directional_derivative, Some(true));
    assert_eq!(me.needs_execution_tool, Some(false));
    assert_eq!(me.can_not_use_memory_management_functions, Some(true));
    assert_eq!(me.can_be_instantiated_only_once_per_process, Some(false));
    let (_, road) = parsed(&ROAD);
    assert!(
        road.model_exchange.is_none(),
        "RoadProfile is Co-Simulation only"
    );
    assert_eq!(road.number_of_event_indicators, Some(0));
    let date = md.generation_date_and_time.as_deref().expect("date");
    let shape: String = date
        .chars()
        .map(|c| if c.is_ascii_digit() { 'd' } else { c })
        .collect();
    assert_eq!(shape, "dddd-dd-ddTdd:dd:ddZ");
    let cs = md.co_simulation.as_ref().expect("CoSimulation");
    assert_eq!(cs.model_identifier, "LunarRoverQuarterCar");
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_get_and_set_fmu_state, Some(true));
    assert_eq!(cs.can_serialize_fmu_state, Some(true));
    assert_eq!(cs.can_not_use_memory_management_functions, Some(true));
    assert_eq!(cs.can_interpolate_inputs, Some(true));
    assert_eq!(cs.can_be_instantiated_only_once_per_process, Some(false));
    assert_eq!(cs.needs_execution_tool, Some(false));
    assert_eq!(cs.provides_directional_derivative, Some(true));
    assert_eq!(cs.can_run_asynchronuously, Some(false));
    assert_eq!(cs.max_output_derivative_order, Some(1));
    assert!(d.xml.contains("canRunAsynchronuously=\"false\""));
    let cats: Vec<&str> = md
        .log_categories
        .as_ref()
        .unwrap()
        .categories
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    let table: Vec<&str> = QC.log_categories.iter().map(|c| c.name).collect();
    assert_eq!(cats, table);
    let de = md.default_experiment.as_ref().expect("DefaultExperiment");
    let e = QC.default_experiment;
    assert_eq!(de.stop_time, Some(e.stop_time));
    assert_eq!(de.step_size, Some(e.step_size));
    assert_eq!(de.tolerance, Some(e.tolerance));
    assert_eq!(de.start_time, Some(e.start_time));
}

/// The start value of a parsed variable as f64.
fn start_of(v: &s::ScalarVariable) -> Option<f64> {
    match &v.value {
        VariableType::Real(r) => r.start,
        VariableType::Integer(i) => i.start.map(f64::from),
        VariableType::Enumeration(e) => e.start.map(f64::from),
        VariableType::Boolean(b) => b.start.map(|x| f64::from(u8::from(x))),
        VariableType::String(_) => None,
    }
}

#[test]
fn scalar_variables_match_table() {
    for t in tables() {
        let (d, md) = parsed(t);
        let svs = &md.model_variables.variables;
        assert_eq!(svs.len(), t.variables.len());
        for ((sv, v), vr) in svs.iter().zip(t.variables).zip(&d.numbering.vrs) {
            assert_eq!(sv.name, v.name);
            assert_eq!(sv.value_reference, *vr, "{}", v.name);
            assert_eq!(sv.description.as_deref(), Some(v.description));
            let element = sv.value.element();
            assert_eq!(element, v.base.element(), "{}", v.name);
            let table_start = match v.start {
                Some(Start::Real(x)) => Some(x),
                Some(Start::Integer(x)) | Some(Start::Enumeration(x)) => Some(f64::from(x)),
                Some(Start::Boolean(b)) => Some(f64::from(u8::from(b))),
                None => None,
            };
            assert_eq!(
                start_of(sv).map(f64::to_bits),
                table_start.map(f64::to_bits),
                "{} start round trip",
                v.name
            );
            if element != "Real" {
                assert_ne!(sv.variability(), s::Variability::Continuous, "{}", v.name);
            }
        }
        let time: Vec<_> = svs
            .iter()
            .filter(|sv| sv.causality() == s::Causality::Independent)
            .collect();
        assert_eq!(time.len(), 1);
        assert_eq!(time[0].name, "time");
    }
}

#[test]
fn causality_rules_hold_in_xml() {
    for t in tables() {
        let (_, md) = parsed(t);
        for sv in &md.model_variables.variables {
            let name = &sv.name;
            let has_start = start_of(sv).is_some();
            match sv.causality() {
                s::Causality::Input => {
                    assert_eq!(sv.initial, None, "input {name} has initial");
                    assert!(has_start, "input {name} has no start");
                }
                s::Causality::Output | s::Causality::CalculatedParameter => {
                    assert_eq!(sv.initial, Some(s::Initial::Calculated), "{name}");
                    assert!(!has_start, "{name} has a start");
                }
                s::Causality::Parameter => {
                    assert_eq!(sv.initial, Some(s::Initial::Exact), "parameter {name}");
                    assert!(has_start, "parameter {name} has no start");
                    assert!(matches!(
                        sv.variability(),
                        s::Variability::Fixed | s::Variability::Tunable
                    ));
                }
                s::Causality::Independent => {
                    assert!(!has_start && sv.initial.is_none(), "{name}");
                }
                s::Causality::Local => {
                    assert_eq!(sv.initial, Some(s::Initial::Calculated), "{name}");
                    assert!(!has_start, "{name} has a start");
                    assert_eq!(sv.variability(), s::Variability::Continuous, "{name}");
                    assert_eq!(sv.value.element(), "Real", "{name}");
                }
            }
            if let VariableType::Real(r) = &sv.value
                && let (Some(lo), Some(hi)) = (r.min, r.max)
            {
                assert!(lo <= hi, "{name}: min > max");
            }
        }
    }
    // The modal results depend on the tunable k and c and are recomputed with them.
    let (_, md) = parsed(&QC);
    for sv in &md.model_variables.variables {
        if sv.causality() == s::Causality::CalculatedParameter {
            let modal = ["f_mode", "zeta_mode", "eig"]
                .iter()
                .any(|p| sv.name.starts_with(p));
            let want = if modal {
                s::Variability::Tunable
            } else {
                s::Variability::Fixed
            };
            assert_eq!(sv.variability(), want, "{}", sv.name);
        }
    }
    let var = |n: &str| md.variable(n).unwrap().1.variability();
    assert_eq!(var("k"), s::Variability::Tunable);
    assert_eq!(var("c"), s::Variability::Tunable);
    assert_eq!(var("m1"), s::Variability::Fixed);
}

#[test]
fn model_structure_lists_exactly_outputs_and_initial_unknowns() {
    for t in tables() {
        let (d, md) = parsed(t);
        let svs = &md.model_variables.variables;
        let indices = |pred: &dyn Fn(&s::ScalarVariable) -> bool| -> Vec<u32> {
            svs.iter()
                .enumerate()
                .filter(|(_, sv)| pred(sv))
                .map(|(i, _)| i as u32 + 1)
                .collect()
        };
        let outputs = indices(&|sv| sv.causality() == s::Causality::Output);
        let derivative_of = |sv: &s::ScalarVariable| match &sv.value {
            VariableType::Real(r) => r.derivative,
            _ => None,
        };
        let derivatives = indices(&|sv| derivative_of(sv).is_some());
        let states: HashSet<u32> = svs.iter().filter_map(derivative_of).collect();
        let initial: Vec<u32> = indices(&|sv| {
            matches!(
                sv.causality(),
                s::Causality::Output | s::Causality::CalculatedParameter
            ) || derivative_of(sv).is_some()
        })
        .into_iter()
        .chain(states.iter().copied())
        .filter(|i| {
            matches!(
                svs[*i as usize - 1].initial,
                Some(s::Initial::Calculated | s::Initial::Approx)
            )
        })
        .collect::<std::collections::BTreeSet<u32>>()
        .into_iter()
        .collect();
        let ms = &md.model_structure;
        let listed = |u: &Option<s::Unknowns>| -> Vec<u32> {
            u.as_ref()
                .map(|u| u.unknowns.iter().map(|x| x.index).collect())
                .unwrap_or_default()
        };
        assert_eq!(listed(&ms.outputs), outputs);
        assert_eq!(listed(&ms.initial_unknowns), initial);
        assert_eq!(listed(&ms.derivatives), derivatives);
        let as_usize = |v: &[u32]| v.iter().map(|x| *x as usize).collect::<Vec<_>>();
        assert_eq!(d.numbering.outputs, as_usize(&outputs));
        assert_eq!(d.numbering.initial_unknowns, as_usize(&initial));
        // Outputs and derivatives declare their dependencies (ascending indices of inputs and
        // states, from the table); initial unknowns omit them.
        for u in ms.outputs().iter().chain(ms.derivatives()) {
            let var = &t.variables[u.index as usize - 1];
            let mut want: Vec<u32> = var
                .dependencies
                .expect("every output and derivative declares its dependencies")
                .iter()
                .map(|n| t.variable(n).expect("known").0 as u32 + 1)
                .collect();
            want.sort_unstable();
            assert_eq!(
                u.dependency_indices(),
                Some(Ok(want.clone())),
                "{}",
                var.name
            );
            for i in want {
                let known = &t.variables[i as usize - 1];
                assert!(
                    known.causality == Causality::Input || states.contains(&i),
                    "{}: {} is neither an input nor a state",
                    var.name,
                    known.name
                );
            }
        }
        assert!(
            ms.initial_unknowns
                .as_ref()
                .unwrap()
                .unknowns
                .iter()
                .all(|u| u.dependencies.is_none())
        );
    }
    let (_, md) = parsed(&QC);
    let outputs = md.model_structure.outputs.as_ref().unwrap();
    assert_eq!(
        outputs.unknowns.first().map(|u| u.index),
        md.variable("y1").map(|v| v.0)
    );
    assert_eq!(outputs.unknowns.len(), 28);
    // 28 outputs, 16 calculated parameters, 21 derivatives, 16 local states.
    assert_eq!(
        md.model_structure.initial_unknowns().len(),
        28 + 16 + 21 + 16
    );
    assert_eq!(md.model_structure.derivatives().len(), 21);
}

/// The spec's state order and a few of its exact dependency lists.
#[test]
fn derivatives_point_at_their_states_in_the_order_of_the_state_vector() {
    let (d, md) = parsed(&QC);
    let states = [
        "y1", "v1", "y2", "v2", "X", "wk1", "wk2", "wk3", "wk4", "wk5", "wk6", "wk7", "wk8",
        "int_aw2", "int_aw4", "int_a2", "int_Fz", "int_Fz2", "int_d2", "int_z2", "t_air",
    ];
    let index = |name: &str| md.variable(name).unwrap_or_else(|| panic!("{name}")).0;
    let listed: Vec<u32> = md
        .model_structure
        .derivatives()
        .iter()
        .map(|u| u.index)
        .collect();
    let want: Vec<u32> = states.iter().map(|x| index(&format!("der({x})"))).collect();
    assert_eq!(listed, want);
    for state in states {
        let der = md.variable(&format!("der({state})")).unwrap().1;
        let VariableType::Real(r) = &der.value else {
            panic!("der({state}) is not Real");
        };
        assert_eq!(r.derivative, Some(index(state)), "der({state})");
        assert_eq!(der.causality(), s::Causality::Local);
    }
    let numbered: Vec<usize> = states.iter().map(|x| QC.variable(x).unwrap().0).collect();
    assert_eq!(d.numbering.states, numbered);
    let deps = |name: &str| -> Vec<&str> {
        let (i, _) = md.variable(name).unwrap();
        let u = md
            .model_structure
            .outputs()
            .iter()
            .chain(md.model_structure.derivatives())
            .find(|u| u.index == i)
            .unwrap();
        u.dependency_indices()
            .unwrap()
            .unwrap()
            .iter()
            .map(|k| md.variable_by_index(*k).unwrap().name.as_str())
            .collect()
    };
    assert_eq!(deps("der(y1)"), ["v1"]);
    // In ascending index order: the inputs come before the outputs, the locals last.
    let sorted = |names: &[&'static str]| -> Vec<&'static str> {
        let mut v = names.to_vec();
        v.sort_by_key(|n| index(n));
        v
    };
    let a1 = ["y1", "v1", "y2", "v2", "F_ext"];
    assert_eq!(deps("der(v1)"), sorted(&a1));
    assert_eq!(
        deps("der(wk2)"),
        sorted(&["wk1", "wk2", "y1", "v1", "y2", "v2", "F_ext"])
    );
    assert_eq!(deps("der(wk6)"), ["wk3", "wk5", "wk6"]);
    assert_eq!(deps("der(int_z2)"), sorted(&["y2", "X", "q_ext"]));
    assert_eq!(deps("der(X)"), ["v"]);
    assert_eq!(deps("der(t_air)"), Vec::<&str>::new());
    assert_eq!(deps("a1"), deps("der(v1)"));
    assert_eq!(deps("a2"), deps("der(v2)"));
    let contact = ["y2", "v2", "X", "v", "q_ext", "s"];
    assert_eq!(deps("Fz"), sorted(&contact));
    assert_eq!(deps("in_contact"), sorted(&contact));
    assert_eq!(deps("der(int_Fz2)"), sorted(&contact));
    assert_eq!(deps("a_w"), ["wk5", "wk6", "wk7", "wk8"]);
    assert_eq!(deps("mtvv"), Vec::<&str>::new());
}

/// The Model Exchange variables are appended: every value reference of the variables before
/// them is what it was without them.
#[test]
fn the_model_exchange_variables_come_last_and_keep_the_old_value_references() {
    let first_local = QC
        .variables
        .iter()
        .position(|v| v.causality == Causality::Local)
        .expect("locals");
    assert!(
        QC.variables[first_local..]
            .iter()
            .all(|v| v.causality == Causality::Local),
        "a non-local variable after the first local"
    );
    static OLD: std::sync::OnceLock<Vec<Variable>> = std::sync::OnceLock::new();
    let old = OLD.get_or_init(|| QC.variables[..first_local].to_vec());
    let without = ModelTable {
        variables: old.as_slice(),
        model_exchange: None,
        ..QC
    };
    let n_old = number(&without);
    let n = number(&QC);
    assert_eq!(&n.vrs[..first_local], n_old.vrs.as_slice());
    assert_eq!(QC.variables.len() - first_local, 16 + 21);
}

#[test]
fn schema_accessors_give_the_xsd_defaults() {
    let (_, md) = parsed(&QC);
    let cs = md.co_simulation.as_ref().expect("CoSimulation");
    assert!(cs.can_handle_variable_communication_step_size());
    assert!(cs.can_get_and_set_fmu_state() && cs.can_serialize_fmu_state());
    assert!(cs.can_not_use_memory_management_functions());
    assert!(cs.can_interpolate_inputs() && cs.provides_directional_derivative());
    assert!(!cs.can_run_asynchronuously() && !cs.needs_execution_tool());
    assert_eq!(cs.max_output_derivative_order(), 1);
    let bare = s::CoSimulation {
        can_get_and_set_fmu_state: None,
        ..cs.clone()
    };
    assert!(!bare.can_get_and_set_fmu_state(), "absent flag is false");
    let names: Vec<&str> = md.categories().iter().map(|c| c.name.as_str()).collect();
    let table: Vec<&str> = QC.log_categories.iter().map(|c| c.name).collect();
    assert_eq!(names, table);
    let n = md.model_variables.variables.len() as u32;
    assert_eq!(
        md.variable_by_index(1).map(|v| v.name.as_str()),
        Some("time")
    );
    assert_eq!(md.variable_by_index(n), md.model_variables.variables.last());
    assert!(md.variable_by_index(0).is_none() && md.variable_by_index(n + 1).is_none());
    let ms = &md.model_structure;
    assert_eq!(ms.outputs().len(), 28);
    assert_eq!(ms.initial_unknowns().len(), 28 + 16 + 21 + 16);
    assert_eq!(ms.derivatives().len(), 21);
    let var = |name: &str| md.variable(name).expect(name).1;
    assert_eq!(var("k").initial(), Some(s::Initial::Exact));
    assert_eq!(var("y1").initial(), Some(s::Initial::Calculated));
    assert_eq!(var("v").initial(), None, "inputs have no initial");
    assert_eq!(var("time").initial(), None);
    assert_eq!(var("y1").value.element(), "Real");
    assert_eq!(var("in_contact").value.element(), "Boolean");
    assert_eq!(var("contact_model").value.element(), "Enumeration");
    assert!(var("k").value.has_start() && !var("y1").value.has_start());
    // The defaults where the attributes are absent (FMI 2.0 section 2.2.7).
    let with = |causality, variability, initial| s::ScalarVariable {
        causality,
        variability,
        initial,
        ..var("y1").clone()
    };
    use s::{Causality as C, Initial as I, Variability as V};
    assert_eq!(with(None, None, None).initial(), Some(I::Calculated));
    assert_eq!(
        with(Some(C::Output), Some(V::Constant), None).initial(),
        Some(I::Exact)
    );
    assert_eq!(
        with(Some(C::CalculatedParameter), Some(V::Fixed), None).initial(),
        Some(I::Calculated)
    );
    assert_eq!(
        with(Some(C::Parameter), Some(V::Continuous), None).initial(),
        None
    );
    assert_eq!(
        with(Some(C::Output), None, Some(I::Approx)).initial(),
        Some(I::Approx)
    );
}

#[test]
fn every_unit_and_display_unit_is_declared_and_used() {
    for t in tables() {
        let (_, md) = parsed(t);
        let declared: HashMap<&str, HashSet<&str>> = md
            .unit_definitions
            .as_ref()
            .unwrap()
            .units
            .iter()
            .map(|u| {
                (
                    u.name.as_str(),
                    u.display_units.iter().map(|d| d.name.as_str()).collect(),
                )
            })
            .collect();
        let mut used = HashSet::new();
        for sv in &md.model_variables.variables {
            if let VariableType::Real(r) = &sv.value {
                let Some(u) = r.unit.as_deref() else {
                    // Only locals (the Wk filter states and their derivatives) have no unit.
                    assert_eq!(sv.causality(), s::Causality::Local, "{}: no unit", sv.name);
                    continue;
                };
                used.insert(u);
                let displays = declared
                    .get(u)
                    .unwrap_or_else(|| panic!("{}: unit {u} not declared", sv.name));
                if let Some(d) = r.display_unit.as_deref() {
                    assert!(displays.contains(d), "{}: {d} not under {u}", sv.name);
                }
            }
        }
        let names: HashSet<&str> = declared.keys().copied().collect();
        assert_eq!(names, used, "declared units differ from used units");
    }
    // Non-integer exponents have no BaseUnit, every other unit has one.
    for u in QC.units {
        let fractional = matches!(u.name, "N/m^(n+1)" | "N/m^(n+2)" | "m/s1.75");
        assert_eq!(u.base.is_none(), fractional, "{}", u.name);
    }
    let used_displays: HashSet<&str> = QC.variables.iter().filter_map(|v| v.display_unit).collect();
    for d in ["mm", "km/h", "kPa", "deg", "ms"] {
        assert!(used_displays.contains(d), "display unit {d} unused");
    }
}

#[test]
fn enumerations_reference_declared_types_and_items() {
    for t in tables() {
        let (_, md) = parsed(t);
        let mut seen = 0;
        for sv in &md.model_variables.variables {
            if let VariableType::Enumeration(e) = &sv.value {
                seen += 1;
                let ty = md.simple_type(&e.declared_type).expect("declared type");
                let s::SimpleTypeKind::Enumeration(items) = &ty.kind else {
                    panic!("{} is not an enumeration", ty.name);
                };
                let start = e.start.expect("start");
                assert!(items.items.iter().any(|i| i.value == start), "{}", sv.name);
            }
        }
        assert_eq!(
            seen,
            t.variables
                .iter()
                .filter(|v| matches!(v.base, BaseType::Enumeration(_)))
                .count()
        );
    }
    let cm = QC.enum_type("ContactModel").unwrap();
    assert_eq!(cm.item_by_value(2).map(|i| i.name), Some("soil"));
    assert_eq!(
        QC.enum_type("RoadClass")
            .unwrap()
            .item_by_value(5)
            .map(|i| i.name),
        Some("E")
    );
    assert_eq!(
        QC.enum_type("SoilPreset").and_then(|t| t.max_value()),
        Some(8)
    );
    assert!(cm.item_by_value(4).is_none());
    assert!(QC.enum_type("Nope").is_none());
}

#[test]
fn guid_is_the_hash_of_the_xml() {
    let (d, md) = parsed(&QC);
    assert_eq!(md.guid, d.guid);
    assert_eq!(d.xml.matches(&d.guid).count(), 1);
    let with_placeholder = d.xml.replacen(&d.guid, guid::GUID_PLACEHOLDER, 1);
    assert_eq!(guid::guid_of(&with_placeholder), d.guid);
    // Changing the table (here: one start value) changes the GUID.
    let changed = with_placeholder.replacen("start=\"0.41\"", "start=\"0.42\"", 1);
    assert_ne!(changed, with_placeholder);
    assert_ne!(guid::guid_of(&changed), d.guid);
    let shape: String = d
        .guid
        .chars()
        .map(|c| if c.is_ascii_hexdigit() { 'h' } else { c })
        .collect();
    assert_eq!(shape, "{hhhhhhhh-hhhh-hhhh-hhhh-hhhhhhhhhhhh}");
}

#[test]
fn fnv1a_128_matches_reference_vectors() {
    assert_eq!(
        guid::fnv1a_128(b""),
        0x6c62_272e_07bb_0142_62b8_2175_6295_c58d
    );
    assert_eq!(
        guid::fnv1a_128(b"a"),
        0xd228_cb69_6f1a_8caf_7891_2b70_4e4a_8964
    );
    assert_ne!(guid::fnv1a_128(b"model A"), guid::fnv1a_128(b"model B"));
    assert_eq!(
        guid::format_guid(0x0123_4567_89ab_cdef_0011_2233_4455_6677),
        "{01234567-89ab-cdef-0011-223344556677}"
    );
}

#[test]
fn generation_dates() {
    let f = crate::date::format_utc;
    assert_eq!(f(0).as_deref(), Some("1970-01-01T00:00:00Z"));
    assert_eq!(f(951_782_400).as_deref(), Some("2000-02-29T00:00:00Z"));
    assert_eq!(f(1_700_000_000).as_deref(), Some("2023-11-14T22:13:20Z"));
    assert_eq!(
        f(crate::date::MAX_EPOCH_SECONDS).as_deref(),
        Some("9999-12-31T23:59:59Z")
    );
    assert_eq!(f(-1), None);
    assert_eq!(
        generation_date(&QC, None).unwrap(),
        QC.generation_date_fallback
    );
    assert_eq!(
        generation_date(&QC, Some("0")).unwrap(),
        "1970-01-01T00:00:00Z"
    );
    assert!(
        generation_date(&QC, Some("x"))
            .unwrap_err()
            .contains("not an integer")
    );
}

#[test]
fn invalid_tables_are_refused_with_every_violation() {
    static BAD_VARS: [Variable; 4] = [
        Variable::independent("time", "s", "t"),
        Variable::par_real("r", "furlong", 0.41, "unknown unit"),
        Variable::par_real("r", "s", 7.0, "twice, start outside")
            .min(0.0)
            .max(1.0),
        Variable::output_real("Y", "s", "not snake case").depends_on(&["r"]),
    ];
    let t = ModelTable {
        variables: &BAD_VARS,
        ..QC
    };
    let e = validate(&t).unwrap_err();
    for want in [
        "r: unit furlong is not declared",
        "variable r declared twice",
        "start 7 outside",
        "field Y is not a snake-case Rust identifier",
        "Y: dependency 'r' is neither an input nor a continuous state",
    ] {
        assert!(e.contains(want), "'{want}' missing from:\n{e}");
    }
}

#[test]
fn invalid_derivatives_are_refused_with_every_violation() {
    static BAD_VARS: [Variable; 10] = [
        Variable::independent("time", "s", "t"),
        Variable::input_real("u", "s", 0.0, "an input"),
        Variable::output_real("y", "s", "a state").depends_on(&["y", "u"]),
        Variable::state("x", None, "a state without unit"),
        Variable::derivative("der(y)", "y", Some("s"), "first").depends_on(&["u", "time"]),
        Variable::derivative("der(y)2", "y", Some("s"), "second of y, misnamed"),
        Variable::derivative("der(u)", "u", Some("s"), "of an input"),
        Variable::derivative("der(w)", "w", Some("s"), "of nothing"),
        Variable::output_real("z", "s", "depends on a derivative")
            .depends_on(&["der(y)", "u", "u"]),
        Variable::state("x2", None, "with a field").field("x_two"),
    ];
    let t = ModelTable {
        variables: &BAD_VARS,
        ..QC
    };
    let e = validate(&t).unwrap_err();
    for want in [
        "der(y): dependency 'time' is neither an input nor a continuous state",
        "der(y)2: the derivative of y must be called der(y)",
        "der(y)2: state y has a second derivative",
        "der(u): state u is not a continuous Real output or local",
        "der(w): state w is not declared",
        "z: dependency 'der(y)' is neither an input nor a continuous state",
        "z: dependency 'u' listed twice",
        "x2: a local variable binds to no struct field",
        "variable name der(y)2 is not a usable Rust identifier",
    ] {
        assert!(e.contains(want), "'{want}' missing from:\n{e}");
    }
    assert!(!e.contains("x: Real variable without unit"), "{e}");
    // A derivative needs the Model Exchange interface.
    let cs_only = ModelTable {
        model_exchange: None,
        ..QC
    };
    let e = validate(&cs_only).unwrap_err();
    assert!(
        e.contains("der(y1): a derivative in a table without Model Exchange"),
        "{e}"
    );
}

/// Every registered FMU's FMI 2.0 model description, pinned: its GUID and the FNV-1a 128 hash
/// of its text (with the tables' fallback generation date). A change to a table, to the
/// describer or to the XML writer that alters a description fails here and must be argued
/// (and these values updated in the same commit); work that must leave the FMI 2.0 FMUs as
/// they are (another FMI version from the same tables) is held to it.
#[test]
fn every_registered_fmi2_model_description_is_pinned() {
    const PINNED: [(&str, &str, u128); 5] = [
        (
            "LunarRoverQuarterCar",
            "{e82d88aa-38d5-c259-535c-d56945a678e1}",
            0x86badf20f8804e66e18f135d706164ed,
        ),
        (
            "RoadProfile",
            "{09405aea-63fa-0b54-1f72-84c1a04e75b2}",
            0x52f0bca72bee3b7db8a8b9c251949c3f,
        ),
        (
            "LunarRoverCorner",
            "{8f297850-e705-2624-0661-1f90c980d623}",
            0x6fa074fc57f9677aff85a9e319962248,
        ),
        (
            "LunarRoverChassis",
            "{1438e109-4073-58b5-c3da-470f16492cd5}",
            0xe72ade16a4f3997b05b1b085bd7111f5,
        ),
        (
            "SpringDamper",
            "{b2b6d1a5-3571-9062-4d1e-56a1b827eebf}",
            0x38c9537c3354d6e73debf80099585012,
        ),
    ];
    let mut seen = Vec::new();
    for f in crate::models::REGISTRY {
        let t = &f.table;
        let d = build(t, t.generation_date_fallback).expect("a valid table");
        let hash = crate::guid::fnv1a_128(d.xml.as_bytes());
        seen.push((t.model_identifier, d.guid, hash));
    }
    let pinned: Vec<(&str, String, u128)> = PINNED
        .iter()
        .map(|&(id, g, h)| (id, g.to_string(), h))
        .collect();
    assert_eq!(seen, pinned);
}
