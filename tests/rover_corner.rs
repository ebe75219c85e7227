//! `LunarRoverCorner.fmu` through the importer on its packaged binary: the `dependencies` of
//! its `<ModelStructure><Outputs>` are truthful (an output that does not list an input does not
//! change when that input changes at a communication point; one that lists it changes for at
//! least one scenario), for the soil and rigid contacts, soil damping, the Wong-Reece
//! quadrature and the external road. (The FMI rules, the misuse catalogue, valgrind and the
//! validators run over it in the generic suites; its physics in `src/rover/corner_tests.rs`.)

mod common;

use common::fmu::workspace_fmu;
use fmi2_importer::{Instance, Status};
use lunar_rover::model_description::rover_corner::{NAME_INDEX, TABLE, VARIABLE_VRS};
use model_description::table::{BaseType, Causality};

type Inst = Instance<'static>;

/// The table index of variable `name`.
fn index(name: &str) -> usize {
    NAME_INDEX
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, i)| *i)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// The value reference of variable `name`.
fn vr(name: &str) -> u32 {
    VARIABLE_VRS[index(name)]
}

/// An initialised corner with `reals` and `ints` set before initialisation, stepped `steps`
/// times by 1 ms so that it is off its static equilibrium.
fn corner(reals: &[(&str, f64)], ints: &[(&str, i32)], steps: usize) -> Inst {
    let mut c = workspace_fmu(TABLE.model_identifier).instantiate("corner");
    for (n, v) in reals {
        assert_eq!(c.set_real(&[vr(n)], &[*v]), Status::Ok, "{n}");
    }
    for (n, v) in ints {
        assert_eq!(c.set_integer(&[vr(n)], &[*v]), Status::Ok, "{n}");
    }
    assert_eq!(c.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(c.enter_initialization_mode(), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    for k in 0..steps {
        // The attachment moving, so that the suspension works.
        let t = k as f64 * 1e-3;
        let z = 0.01 * lunar_rover::math::sin(7.0 * t);
        assert_eq!(
            c.set_real(
                &[vr("z_a"), vr("v_a")],
                &[z, 0.07 * lunar_rover::math::cos(7.0 * t)]
            ),
            Status::Ok
        );
        assert_eq!(c.do_step(t, 1e-3, true), Status::Ok, "step {k}");
    }
    c
}

/// Every output (Real or Boolean) as a number.
fn outputs(c: &Inst) -> Vec<(&'static str, f64)> {
    TABLE
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| {
            let x = if matches!(v.base, BaseType::Boolean) {
                f64::from(u8::from(c.get_boolean(&[vr(v.name)]).expect("get")[0]))
            } else {
                c.get_real(&[vr(v.name)]).expect("get")[0]
            };
            (v.name, x)
        })
        .collect()
}

/// A configuration: its label, the Real and the Integer parameters it sets.
type Scenario = (
    &'static str,
    Vec<(&'static str, f64)>,
    Vec<(&'static str, i32)>,
);

#[test]
fn declared_output_dependencies_are_truthful() {
    let rigid = 1;
    let external = 3;
    let quadrature = 4;
    let scenarios: Vec<Scenario> = vec![
        ("soil, ar1", vec![], vec![]),
        ("soil, ar1, soil damping", vec![("c_s", 500.0)], vec![]),
        (
            "soil, external road, Wong-Reece quadrature, soil damping",
            vec![("c_s", 500.0), ("q_ext", 0.01)],
            vec![("road_method", external), ("load_law", quadrature)],
        ),
        ("rigid, ar1", vec![], vec![("contact_model", rigid)]),
        (
            "rigid, external road",
            vec![],
            vec![("contact_model", rigid), ("road_method", external)],
        ),
    ];
    let probes = [
        ("z_a", 0.004),
        ("v_a", 0.05),
        ("v", 4.0),
        ("q_ext", 0.02),
        ("s", 0.3),
    ];
    let declared: Vec<(&str, &[&str])> = TABLE
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| (v.name, v.dependencies.expect("declared")))
        .collect();
    let mut used = vec![vec![false; probes.len()]; declared.len()];
    for (label, reals, ints) in &scenarios {
        let mut c = corner(reals, ints, 300);
        for (p, (input, delta)) in probes.iter().enumerate() {
            let before = outputs(&c);
            let old = c.get_real(&[vr(input)]).expect("get")[0];
            assert_eq!(
                c.set_real(&[vr(input)], &[old + delta]),
                Status::Ok,
                "{label}: {input}"
            );
            let after = outputs(&c);
            assert_eq!(c.set_real(&[vr(input)], &[old]), Status::Ok);
            assert_eq!(outputs(&c), before, "{label}: restoring {input}");
            for (j, ((name, deps), ((_, b), (_, a)))) in
                declared.iter().zip(before.iter().zip(&after)).enumerate()
            {
                let changed = a.to_bits() != b.to_bits();
                if deps.contains(input) {
                    used[j][p] |= changed;
                } else {
                    assert!(
                        !changed,
                        "{label}: {name} changed with {input} ({b} -> {a}) but does not declare it"
                    );
                }
            }
        }
    }
    for (j, (name, deps)) in declared.iter().enumerate() {
        // A Boolean changes only where a perturbation crosses its threshold (in_contact: a
        // wheel at lift-off), which these scenarios need not meet.
        if *name == "in_contact" {
            continue;
        }
        for (p, (input, _)) in probes.iter().enumerate() {
            if deps.contains(input) {
                assert!(
                    used[j][p],
                    "{name} declares {input} but never changed with it"
                );
            }
        }
    }
}
