//! The `dependencies` of `<ModelStructure><Outputs>` are truthful with respect to the inputs: an
//! output that does not list an input must not change when that input changes within a
//! communication point (no DoStep in between), and an output that lists it must change for at
//! least one scenario. The lists also name continuous states (for Model Exchange); a
//! Co-Simulation master cannot set those, so only their input entries are probed here. Probed
//! through the packaged `.so` for every contact model and the external road.

mod common;

use common::model::vr;
use common::run::{Inst, Value, enum_value, initialized};
use fmi2_importer::Status;
use lunar_rover::model_description::{self as md, Causality};

/// Whether the table's variable `name` is an input.
fn is_input(name: &str) -> bool {
    md::by_name(name).is_some_and(|(_, v)| v.causality == Causality::Input)
}

/// Real and Boolean outputs of the table with the inputs among their declared dependencies.
fn outputs() -> Vec<(&'static str, Vec<&'static str>, bool)> {
    md::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| {
            let deps = v
                .dependencies
                .unwrap_or_else(|| panic!("output {} declares no dependencies", v.name));
            let inputs = deps.iter().copied().filter(|d| is_input(d)).collect();
            (v.name, inputs, matches!(v.base, md::BaseType::Boolean))
        })
        .collect()
}

fn read(inst: &mut Inst, name: &str, boolean: bool) -> f64 {
    if boolean {
        f64::from(u8::from(inst.get_boolean(&[vr(name)]).expect("get")[0]))
    } else {
        inst.get_real(&[vr(name)]).expect("get")[0]
    }
}

/// Perturbations of each input that keep it valid.
const PROBES: [(&str, f64); 4] = [("v", 5.0), ("q_ext", 0.03), ("F_ext", 120.0), ("s", 0.4)];

#[test]
fn declared_output_dependencies_are_truthful() {
    let scenarios: Vec<(&str, Vec<(&str, Value)>)> = vec![
        ("soil, ar1", vec![]),
        ("soil, ar1, soil damping", vec![("c_s", Value::Real(50.0))]),
        (
            "soil, external road, wong_reece, c_s",
            vec![
                (
                    "road_method",
                    Value::Int(enum_value("road_method", "external")),
                ),
                (
                    "load_law",
                    Value::Int(enum_value("load_law", "wong_reece_quadrature")),
                ),
                ("c_s", Value::Real(500.0)),
            ],
        ),
        (
            "rigid, ar1",
            vec![(
                "contact_model",
                Value::Int(enum_value("contact_model", "rigid")),
            )],
        ),
        (
            "hysteretic, external road",
            vec![
                (
                    "contact_model",
                    Value::Int(enum_value("contact_model", "soil_hysteretic")),
                ),
                (
                    "road_method",
                    Value::Int(enum_value("road_method", "external")),
                ),
            ],
        ),
    ];
    let outs = outputs();
    for (input, _) in PROBES {
        assert!(is_input(input), "{input} is no input");
    }
    let declared: usize = outs.iter().map(|(_, deps, _)| deps.len()).sum();
    assert!(
        declared >= 10,
        "only {declared} input dependencies declared"
    );
    let mut seen_changing = std::collections::HashSet::new();
    for (label, settings) in &scenarios {
        let mut inst = initialized("deps", settings);
        let mut t = 0.0;
        // Probe at several instants (in contact and in flight), restoring each input after.
        for _ in 0..12 {
            for _ in 0..73 {
                assert_eq!(inst.do_step(t, 1e-3, true), Status::Ok);
                t += 1e-3;
            }
            for (input, value) in PROBES {
                let original = inst.get_real(&[vr(input)]).expect("get input")[0];
                let before: Vec<f64> = outs
                    .iter()
                    .map(|(n, _, b)| read(&mut inst, n, *b))
                    .collect();
                assert_eq!(
                    inst.set_real(&[vr(input)], &[value]),
                    Status::Ok,
                    "{label}: {input}"
                );
                for ((name, deps, boolean), old) in outs.iter().zip(before) {
                    let new = read(&mut inst, name, *boolean);
                    if new.to_bits() != old.to_bits() {
                        assert!(
                            deps.contains(&input),
                            "{label}, t = {t}: {name} changed ({old} -> {new}) when {input} was set, but does not declare it"
                        );
                        seen_changing.insert((*name, input));
                    }
                }
                assert_eq!(inst.set_real(&[vr(input)], &[original]), Status::Ok);
            }
        }
    }
    // Each declared dependency of a Real output is real in at least one scenario (the Boolean
    // in_contact flips only when an input moves Fz across zero, too rare to probe).
    for (name, deps, boolean) in &outs {
        if *boolean {
            continue;
        }
        for input in deps.iter() {
            assert!(
                seen_changing.contains(&(*name, *input)),
                "{name} declares {input}, but no probe showed a direct effect"
            );
        }
    }
}
