//! Output derivatives and directional derivatives through the C API:
//! every value against central finite differences of the FMU's own functions (the FMU computes
//! them exactly: analytic or forward-mode AD), and the Jacobian's sparsity against the declared
//! dependencies.

mod common;

use common::me::{MeSim, Method, layout};
use common::model::{Base, model, vr};
use common::run::{Inst, Value, enum_value, initialized};
use fmi2_importer::Status;
use model_description::schema::Causality;
use std::collections::BTreeSet;

/// A configuration of the model and its label.
type Config = (&'static str, Vec<(&'static str, Value)>);

/// The configurations, each with slip s = 0.1: the Wong-Reece laws depend on |s|, whose kink
/// at the default s = 0 leaves a central difference in s only first-order accurate there.
fn configs() -> Vec<Config> {
    let mut all = base_configs();
    for (_, settings) in &mut all {
        settings.push(("s", Value::Real(0.1)));
    }
    all
}

fn base_configs() -> Vec<Config> {
    let cm = |item| {
        (
            "contact_model",
            Value::Int(enum_value("contact_model", item)),
        )
    };
    let law = |item| ("load_law", Value::Int(enum_value("load_law", item)));
    let road = |item| ("road_method", Value::Int(enum_value("road_method", item)));
    vec![
        ("soil/paper", vec![cm("soil"), law("paper")]),
        (
            "soil/wong_reece c_s",
            vec![cm("soil"), law("wong_reece"), ("c_s", Value::Real(800.0))],
        ),
        (
            "soil/quadrature",
            vec![cm("soil"), law("wong_reece_quadrature")],
        ),
        (
            "soil/bekker external",
            vec![
                cm("soil"),
                law("bekker"),
                road("external"),
                ("c_s", Value::Real(500.0)),
            ],
        ),
        (
            "soil/quadrature external",
            vec![cm("soil"), law("wong_reece_quadrature"), road("external")],
        ),
        (
            "soil/paper harmonic",
            vec![cm("soil"), law("paper"), road("harmonic")],
        ),
        ("rigid", vec![cm("rigid")]),
    ]
}

/// A small counter-based generator (deterministic: failures reproduce).
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn between(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

/// The Real outputs with value references.
fn real_outputs() -> Vec<(&'static str, u32)> {
    model()
        .filter(|v| v.base == Base::Real && v.causality == Causality::Output)
        .iter()
        .map(|v| (leak(&v.name), v.vr))
        .collect()
}

fn leak(s: &str) -> &'static str {
    Box::leak(s.to_string().into_boxed_str())
}

/// The Real inputs with value references.
fn real_inputs() -> Vec<(&'static str, u32)> {
    model()
        .real_inputs()
        .iter()
        .map(|v| (leak(&v.name), v.vr))
        .collect()
}

/// The derivatives (Model Exchange: `nx` > 0) and outputs at the instance's current time and
/// states.
fn unknown_values(inst: &Inst, nx: usize, outputs: &[u32]) -> Vec<f64> {
    let mut v = if nx > 0 {
        inst.get_derivatives(nx).expect("derivatives")
    } else {
        vec![]
    };
    v.extend(inst.get_real(outputs).expect("outputs"));
    v
}

/// Distance from `x` m to the nearest node of the AR(1) road (and the rigid envelope) of the
/// default spacing, m.
fn to_node(x: f64) -> f64 {
    let dx = model().var("dx_road").start_f64().expect("dx_road");
    let s = x / dx;
    (s - s.round()).abs() * dx
}

/// An ME instance of `settings` in continuous-time mode at a state of its own trajectory at
/// t = 3 s (inputs as set).
fn me_at_three_seconds(label: &str, settings: &[(&'static str, Value)]) -> MeSim {
    let mut sim = MeSim::start(label, settings, 0.0, None, 1e-4, Method::Rk4).expect("starts");
    sim.advance_to(3.0).expect("runs");
    sim
}

/// Random states around `x0`: positions shifted by up to +-6 cm (in contact and in flight),
/// velocities, Wk states, X along the road and the integrals drawn in plausible ranges.
fn random_state(rng: &mut Rng, x0: &[f64]) -> Vec<f64> {
    let lay = layout();
    let mut x = x0.to_vec();
    let i = |n: &str| lay.state_index(n);
    let dy = rng.between(-0.06, 0.03);
    x[i("y2")] += dy;
    x[i("y1")] += dy + rng.between(-0.02, 0.02);
    x[i("v1")] = rng.between(-0.5, 0.5);
    x[i("v2")] = rng.between(-0.5, 0.5);
    x[i("X")] = rng.between(0.5, 8.0);
    for k in 1..=8 {
        x[i(&format!("wk{k}"))] = rng.between(-0.5, 0.5);
    }
    for name in [
        "int_aw2", "int_aw4", "int_a2", "int_Fz", "int_Fz2", "int_d2", "int_z2", "t_air",
    ] {
        x[i(name)] = x0[i(name)] * rng.between(0.5, 1.5) + 1e-3;
    }
    x
}

/// Central differences of order 4 of the unknowns with respect to known `j` (a state index
/// below nx, else an input), and the floor below which they cannot resolve an entry (the
/// stencil's rounding on the largest value it combines, with a margin).
fn finite_difference(
    inst: &mut Inst,
    x: &[f64],
    j: usize,
    outputs: &[u32],
    inputs: &[(&str, u32)],
) -> (Vec<f64>, Vec<f64>) {
    let nx = x.len();
    let base = if j < nx {
        x[j]
    } else {
        inst.get_real(&[inputs[j - nx].1]).expect("input")[0]
    };
    let h = 1e-5 * (1.0 + base.abs());
    let mut at = |d: f64| {
        if j < nx {
            let mut y = x.to_vec();
            y[j] = base + d;
            assert_eq!(inst.set_continuous_states(&y), Status::Ok);
        } else {
            assert_eq!(inst.set_real(&[inputs[j - nx].1], &[base + d]), Status::Ok);
        }
        unknown_values(inst, nx, outputs)
    };
    let (p1, m1, p2, m2) = (at(h), at(-h), at(2.0 * h), at(-2.0 * h));
    // Back to the point.
    if j < nx {
        assert_eq!(inst.set_continuous_states(x), Status::Ok);
    } else {
        assert_eq!(inst.set_real(&[inputs[j - nx].1], &[base]), Status::Ok);
    }
    let fd = (0..p1.len())
        .map(|k| (8.0 * (p1[k] - m1[k]) - (p2[k] - m2[k])) / (12.0 * h))
        .collect();
    let floor = (0..p1.len())
        .map(|k| {
            let s = p1[k]
                .abs()
                .max(m1[k].abs())
                .max(p2[k].abs())
                .max(m2[k].abs());
            64.0 * f64::EPSILON * s / h
        })
        .collect();
    (fd, floor)
}

#[test]
fn directional_derivatives_equal_central_differences_at_random_states() {
    let lay = layout();
    let nx = lay.nx;
    let outputs = real_outputs();
    let out_vrs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
    let inputs = real_inputs();
    let mut unknowns = lay.derivative_vrs();
    unknowns.extend(&out_vrs);
    let mut knowns = lay.state_vrs();
    knowns.extend(inputs.iter().map(|i| i.1));
    let names: Vec<String> = (0..nx)
        .map(|k| format!("der({})", lay.states[k].0))
        .chain(outputs.iter().map(|o| o.0.to_string()))
        .collect();
    let known_names: Vec<String> = (0..nx)
        .map(|k| lay.states[k].0.clone())
        .chain(inputs.iter().map(|i| i.0.to_string()))
        .collect();
    let mut rng = Rng(0x5eed_0001);
    let (mut checked, mut worst, mut skipped, mut flights) = (0usize, 0.0f64, 0usize, 0usize);
    let mut failures = Vec::new();
    for (label, settings) in configs() {
        let mut sim = me_at_three_seconds(label, &settings);
        let x0 = sim.x.clone();
        let t = sim.t;
        for _ in 0..20 {
            let x = random_state(&mut rng, &x0);
            let inst = &mut sim.inst;
            assert_eq!(inst.set_time(t), Status::Ok);
            assert_eq!(inst.set_continuous_states(&x), Status::Ok);
            let z = inst.get_event_indicators(lay.ni).expect("indicators");
            // Kinks (touchdown, the clamp, a road node) within reach of the stencil: the
            // finite difference is meaningless there.
            if z.iter().any(|v| v.abs() < 1e-3) {
                skipped += 1;
                continue;
            }
            flights += usize::from(z[0] < 0.0);
            let at_x = lay.state_index("X");
            for (j, known) in knowns.iter().enumerate() {
                // The stencil in X must not straddle a road node (the slope jumps there).
                if j == at_x && to_node(x[at_x]) < 1e-3 {
                    skipped += 1;
                    continue;
                }
                let jac = inst
                    .get_directional_derivative(&unknowns, &[*known], &[1.0])
                    .unwrap_or_else(|s| panic!("{label}: {s} {:?}", inst.take_logs()));
                let (fd, floor) = finite_difference(inst, &x, j, &out_vrs, &inputs);
                for k in 0..unknowns.len() {
                    let err = (jac[k] - fd[k]).abs();
                    if err > 1e-6 * fd[k].abs() + floor[k] {
                        failures.push(format!(
                            "{label}: d {} / d {} = {} analytic, {} central difference",
                            names[k], known_names[j], jac[k], fd[k]
                        ));
                    } else if fd[k].abs() > 1e3 * floor[k] {
                        worst = worst.max(err / fd[k].abs());
                    }
                    checked += 1;
                }
            }
        }
    }
    println!(
        "{checked} entries checked ({flights} states in flight; {skipped} states or X columns next to a kink skipped), worst relative difference {worst:.1e}"
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures[..failures.len().min(30)].join("\n")
    );
    assert!(flights >= 10, "only {flights} states in flight");
    assert!(checked > 100_000, "{checked}");
}

#[test]
fn the_declared_dependencies_are_the_sparsity_of_the_jacobian() {
    let lay = layout();
    let md = &model().md;
    let inputs = real_inputs();
    let known_vrs: Vec<u32> = lay
        .state_vrs()
        .into_iter()
        .chain(inputs.iter().map(|i| i.1))
        .collect();
    // Unknown (1-based ModelVariables index) -> its declared knowns (indices).
    let index_of_vr = |v: u32| {
        (1..)
            .map_while(|i| md.variable_by_index(i).map(|s| (i, s)))
            .find(|(_, s)| {
                s.value_reference == v
                    && matches!(s.value, model_description::schema::VariableType::Real(_))
            })
            .map(|(i, _)| i)
            .expect("a Real variable")
    };
    let mut declared: BTreeSet<(u32, u32)> = BTreeSet::new();
    let lists = md
        .model_structure
        .derivatives()
        .iter()
        .chain(md.model_structure.outputs().iter());
    let mut unknown_index = Vec::new();
    for u in lists {
        let var = md.variable_by_index(u.index).expect("unknown");
        if !matches!(var.value, model_description::schema::VariableType::Real(_)) {
            continue;
        }
        unknown_index.push((u.index, var.value_reference));
        for d in u
            .dependency_indices()
            .expect("dependencies attribute")
            .expect("parses")
        {
            declared.insert((u.index, d));
        }
    }
    let unknown_vrs: Vec<u32> = unknown_index.iter().map(|u| u.1).collect();
    let known_index: Vec<u32> = known_vrs.iter().map(|v| index_of_vr(*v)).collect();
    let mut used: BTreeSet<(u32, u32)> = BTreeSet::new();
    let mut rng = Rng(0x5eed_0002);
    let mut undeclared = Vec::new();
    for (label, settings) in configs() {
        let mut sim = me_at_three_seconds(label, &settings);
        let x0 = sim.x.clone();
        for _ in 0..10 {
            let x = random_state(&mut rng, &x0);
            let inst = &mut sim.inst;
            assert_eq!(inst.set_continuous_states(&x), Status::Ok);
            for (j, known) in known_vrs.iter().enumerate() {
                let col = inst
                    .get_directional_derivative(&unknown_vrs, &[*known], &[1.0])
                    .expect("directional derivative");
                for (k, value) in col.iter().enumerate() {
                    if *value != 0.0 {
                        let pair = (unknown_index[k].0, known_index[j]);
                        used.insert(pair);
                        if !declared.contains(&pair) {
                            undeclared.push(format!(
                                "{label}: {} depends on {} ({value}) but does not declare it",
                                md.variable_by_index(pair.0).unwrap().name,
                                md.variable_by_index(pair.1).unwrap().name
                            ));
                        }
                    }
                }
            }
        }
    }
    undeclared.dedup();
    assert!(
        undeclared.is_empty(),
        "{}",
        undeclared[..undeclared.len().min(20)].join("\n")
    );
    let unused: Vec<String> = declared
        .difference(&used)
        .map(|(u, k)| {
            format!(
                "{} declares {} but never depends on it",
                md.variable_by_index(*u).unwrap().name,
                md.variable_by_index(*k).unwrap().name
            )
        })
        .collect();
    assert!(unused.is_empty(), "{}", unused.join("\n"));
    println!(
        "{} declared dependencies, each used; no undeclared one",
        declared.len()
    );
}

#[test]
fn co_simulation_directional_derivatives_are_the_outputs_partials_in_the_inputs() {
    let outputs = real_outputs();
    let out_vrs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
    let inputs = real_inputs();
    for (label, settings) in configs() {
        let mut inst = initialized(label, &settings);
        for i in 0..500 {
            assert_eq!(inst.do_step(i as f64 * 2e-3, 2e-3, true), Status::Ok);
        }
        for (j, (name, input)) in inputs.iter().enumerate() {
            let jac = inst
                .get_directional_derivative(&out_vrs, &[*input], &[1.0])
                .unwrap_or_else(|s| panic!("{label}: {s} {:?}", inst.take_logs()));
            // Setting an input in Co-Simulation re-evaluates the outputs at the same state:
            // their differences are the partial derivatives.
            let (fd, floor) = finite_difference(&mut inst, &[], j, &out_vrs, &inputs);
            let fd = &fd[..];
            for k in 0..out_vrs.len() {
                let err = (jac[k] - fd[k]).abs();
                assert!(
                    err <= 1e-6 * fd[k].abs() + floor[k],
                    "{label}: d {} / d {name} = {} analytic, {} central difference",
                    outputs[k].0,
                    jac[k],
                    fd[k]
                );
            }
        }
        // States are no knowns and derivatives no unknowns in Co-Simulation.
        let s = inst.get_directional_derivative(&[vr("y1")], &[vr("y2")], &[1.0]);
        assert_eq!(s, Err(Status::Error));
        let s = inst.get_directional_derivative(&[vr("der(y1)")], &[vr("v")], &[1.0]);
        assert_eq!(s, Err(Status::Error));
    }
}

#[test]
fn output_derivatives_equal_central_differences_in_time() {
    let names = ["y1", "y2", "v1", "v2", "X", "Fz"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    for (label, settings) in configs() {
        let mut inst = initialized(label, &settings);
        let h = 1e-5;
        let mut t = 0.0;
        let mut checked = 0;
        for point in 1..=40 {
            // To the next point, one step short of it (points off the road's node grid).
            let target = point as f64 * 0.05 + 0.0123;
            assert_eq!(inst.do_step(t, target - h - t, true), Status::Ok);
            t = target - h;
            let before = inst.get_real(&vrs).expect("before");
            let c0 = inst.get_real(&[vr("z")]).expect("z")[0];
            assert_eq!(inst.do_step(t, h, true), Status::Ok);
            t = target;
            let d = inst
                .get_real_output_derivatives(&vrs, &[1; 6])
                .unwrap_or_else(|s| panic!("{label}: {s} {:?}", inst.take_logs()));
            let c1 = inst.get_real(&[vr("z")]).expect("z")[0];
            assert_eq!(inst.do_step(t, h, true), Status::Ok);
            t = target + h;
            let after = inst.get_real(&vrs).expect("after");
            let c2 = inst.get_real(&[vr("z")]).expect("z")[0];
            // Not across touchdown or lift-off, nor a road node.
            let x_now = after[4];
            if (c0 > 0.0) != (c2 > 0.0)
                || (c1 > 0.0) != (c2 > 0.0)
                || c1.abs() < 1e-4
                || to_node(x_now) < 1e-4
            {
                continue;
            }
            for k in 0..names.len() {
                let fd = (after[k] - before[k]) / (2.0 * h);
                let scale = after[k].abs().max(before[k].abs());
                // The central difference's own error (~h^2 times the third derivative / 6)
                // and its rounding.
                let tol = 2e-3 * fd.abs() + 64.0 * f64::EPSILON * scale / h + 1e-9;
                let err = (d[k] - fd).abs();
                assert!(
                    err <= tol,
                    "{label} at t = {t}: d{}/dt = {} exact, {} central difference",
                    names[k],
                    d[k],
                    fd
                );
            }
            checked += 1;
        }
        assert!(checked >= 20, "{label}: {checked} points");
    }
}

#[test]
fn derivative_requests_outside_what_is_provided_are_refused() {
    let mut inst = initialized("refusals", &[]);
    assert_eq!(inst.do_step(0.0, 0.01, true), Status::Ok);
    for (vrs, order) in [
        (vec![vr("a1")], 1),
        (vec![vr("y1")], 2),
        (vec![vr("y1")], 0),
        (vec![vr("v")], 1),
    ] {
        let r = inst.get_real_output_derivatives(&vrs, &[order]);
        assert_eq!(r, Err(Status::Error), "{vrs:?} order {order}");
        let logs = inst.take_logs();
        assert!(!logs.is_empty());
    }
    let r = inst.get_directional_derivative(&[vr("y1")], &[vr("v")], &[f64::NAN]);
    assert_eq!(r, Err(Status::Error));
    let r = inst.get_directional_derivative(&[vr("v")], &[vr("v")], &[1.0]);
    assert_eq!(r, Err(Status::Error));
    // The hysteretic soil has no partial derivatives (its force comes from the node memory).
    let mut hyst = initialized(
        "refusals_hysteretic",
        &[(
            "contact_model",
            Value::Int(enum_value("contact_model", "soil_hysteretic")),
        )],
    );
    assert_eq!(hyst.do_step(0.0, 0.01, true), Status::Ok);
    let r = hyst.get_directional_derivative(&[vr("Fz")], &[vr("v")], &[1.0]);
    assert_eq!(r, Err(Status::Error));
    let logs = hyst.take_logs();
    assert!(
        logs.iter().any(|l| l.message.contains("hysteretic")),
        "{logs:?}"
    );
}
