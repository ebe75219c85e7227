//! Model Exchange through the packaged shared library and the C API, with a master of
//! our own (`common::me`: fixed-step RK4 or Euler, state events located by bisection on the
//! event indicators, event iteration with fmi2NewDiscreteStates, fmi2CompletedIntegratorStep
//! after every accepted step). The behaviour asserted (FMI 2.0 Model
//! Exchange as this FMU implements it):
//!
//! - the layout: 21 continuous states in the order of the dynamics' state vector, each
//!   derivative declared with `derivative=`, `numberOfEventIndicators`, nominals;
//! - ME against Co-Simulation of the same FMU on the default experiment, for the rigid wheel
//!   and the point soil with every load law, on y1, y2, Fz and a1 (the tolerance is measured
//!   in the test from each interface's own step refinement, see [`compare_me_with_cs`]);
//! - soil_hysteretic and road_method = time_filter refused at fmi2ExitInitializationMode with a
//!   message; road_method = external works with q_ext set by the master;
//! - the event indicators change sign at touchdown and lift-off and the master locates every
//!   flight the Co-Simulation run sees;
//! - FMU states and their serialisation round trip in ME and continue bit for bit;
//! - the ME misuse catalogue: every ME function (and the common ones) in every reachable state
//!   (allowed or refused as the tests' one FMI 2.0 state table, `common::states`, says), NULL
//!   arrays, wrong sizes, non-finite states and time, time before the start, event iteration
//!   misuse, DoStep in ME and ME functions in CS, the NULL component; and no fmi2OK with a
//!   non-finite derivative, event indicator or output.
//!
//! Value references and the state layout come from modelDescription.xml through
//! `model_description::schema` (`common::me::layout`), never by hand.

mod common;

use std::fmt::Write as _;

use common::load;
use common::me::{EventKind, MeSim, Method, instantiate_me, layout, ok, okv};
use common::model::{Base, model, vr};
use common::run::{
    Inst, Trace, Value, default_experiment, enum_value, errors, instantiate, read, set,
};
use common::states::{self, CS_STATES, ME_STATES, St};
use fmi2::{FMI2_FALSE, FMI2_TRUE, fmi2Boolean, fmi2EventInfo};
use fmi2_importer::Status;
use model_description::schema::Causality;

// ---------------------------------------------------------------------------------------------
// Layout and instantiation
// ---------------------------------------------------------------------------------------------

/// The states the spec puts first, in this order (the dynamics' state vector).
const FIRST_STATES: [&str; 5] = ["y1", "v1", "y2", "v2", "X"];

#[test]
fn the_layout_comes_from_the_model_description() {
    let lay = layout();
    let me = model().md.model_exchange.as_ref().expect("<ModelExchange>");
    assert_eq!(
        me.model_identifier,
        model()
            .md
            .co_simulation
            .as_ref()
            .expect("<CoSimulation>")
            .model_identifier,
        "ModelExchange and CoSimulation must share the binary"
    );
    let firsts: Vec<&str> = lay.states.iter().take(5).map(|s| s.0.as_str()).collect();
    assert_eq!(firsts, FIRST_STATES, "state order: {:?}", lay.states);
    for ((s, _), (d, _)) in lay.states.iter().zip(&lay.derivatives) {
        assert_eq!(d, &format!("der({s})"), "derivative of {s}");
    }
    assert!(lay.ni >= 1, "numberOfEventIndicators = {}", lay.ni);
    assert!(
        load().has_model_exchange(),
        "missing ME functions: {:?}",
        load().missing_model_exchange_functions()
    );
    // States and derivatives are Real, continuous, and their value references are distinct.
    let mut vrs: Vec<u32> = lay.state_vrs();
    vrs.extend(lay.derivative_vrs());
    let n = vrs.len();
    vrs.sort_unstable();
    vrs.dedup();
    assert_eq!(
        vrs.len(),
        n,
        "state and derivative value references collide"
    );
    println!(
        "ME layout: nx = {}, ni = {}, states {:?}",
        lay.nx, lay.ni, lay.states
    );
}

#[test]
fn an_me_instance_initialises_and_reports_its_states_nominals_and_indicators() {
    let lay = layout();
    let sim =
        MeSim::start("layout", &[], 0.0, None, 1e-4, Method::Rk4).unwrap_or_else(|e| panic!("{e}"));
    // The continuous states are the values of the state variables.
    let by_get_real = sim.inst.get_real(&lay.state_vrs()).unwrap_or_else(|s| {
        panic!(
            "fmi2GetReal of the states {:?}: {s}; log {:?}",
            lay.states,
            sim.inst.logs()
        )
    });
    for (i, (name, _)) in lay.states.iter().enumerate() {
        assert_eq!(
            sim.x[i].to_bits(),
            by_get_real[i].to_bits(),
            "state {name}: fmi2GetContinuousStates {} vs fmi2GetReal {}",
            sim.x[i],
            by_get_real[i]
        );
    }
    // The derivatives are the values of the derivative variables.
    let d = sim
        .inst
        .get_derivatives(lay.nx)
        .expect("fmi2GetDerivatives");
    let by_name = sim
        .inst
        .get_real(&lay.derivative_vrs())
        .expect("fmi2GetReal of the derivatives");
    for (i, (name, _)) in lay.derivatives.iter().enumerate() {
        assert!(d[i].is_finite(), "{name} = {}", d[i]);
        assert_eq!(
            d[i].to_bits(),
            by_name[i].to_bits(),
            "{name}: {} vs {}",
            d[i],
            by_name[i]
        );
    }
    // der(y1) = v1, der(y2) = v2, der(X) = v (the kinematic rows).
    let ix = |n: &str| lay.state_index(n);
    assert_eq!(d[ix("y1")], sim.x[ix("v1")], "der(y1) != v1");
    assert_eq!(d[ix("y2")], sim.x[ix("v2")], "der(y2) != v2");
    let v = read(&sim.inst, &["v"])[0];
    assert_eq!(d[ix("X")], v, "der(X) != v");
    // Nominals positive and finite.
    let nom = sim
        .inst
        .get_nominals_of_continuous_states(lay.nx)
        .expect("fmi2GetNominalsOfContinuousStates");
    for (i, (name, _)) in lay.states.iter().enumerate() {
        assert!(
            nom[i].is_finite() && nom[i] > 0.0,
            "nominal of {name} = {}",
            nom[i]
        );
    }
    // Indicators finite; at the static start the wheel is in contact: z > 0.
    assert_eq!(sim.z.len(), lay.ni);
    assert!(sim.z.iter().all(|z| z.is_finite()), "{:?}", sim.z);
    let z = read(&sim.inst, &["z"])[0];
    assert!(
        z > 0.0 && sim.z[0] > 0.0,
        "static start: z = {z}, indicator 0 = {}",
        sim.z[0]
    );
    assert_eq!(sim.z[0], z, "indicator 0 is the penetration z (soil)");
}

// ---------------------------------------------------------------------------------------------
// ME against CS
// ---------------------------------------------------------------------------------------------

/// The columns compared.
const COMPARED: [&str; 4] = ["y1", "y2", "Fz", "a1"];

fn contact(name: &str) -> (&'static str, Value) {
    (
        "contact_model",
        Value::Int(enum_value("contact_model", name)),
    )
}

fn load_law(name: &str) -> (&'static str, Value) {
    ("load_law", Value::Int(enum_value("load_law", name)))
}

fn road_method(name: &str) -> (&'static str, Value) {
    ("road_method", Value::Int(enum_value("road_method", name)))
}

/// The accepted contact models: rigid, and soil with every load law.
fn accepted_models() -> Vec<(String, Vec<(&'static str, Value)>)> {
    let mut v = vec![("rigid".to_string(), vec![contact("rigid")])];
    for law in ["paper", "bekker", "wong_reece", "wong_reece_quadrature"] {
        v.push((format!("soil/{law}"), vec![contact("soil"), load_law(law)]));
    }
    v
}

/// The default experiment in ME with our master (step `h`), sampled like the CS run of
/// `run::default_experiment` (communication points `t_i + step`).
fn me_default_experiment(
    settings: &[(&str, Value)],
    h: f64,
    method: Method,
    names: &[&str],
) -> (Trace, MeSim) {
    let (start, stop, step, _) = model().default_experiment();
    let mut sim = MeSim::start("me_default", settings, start, Some(stop), h, method)
        .unwrap_or_else(|e| panic!("ME start: {e}"));
    let mut trace = Trace::new(names);
    trace.push(start, sim.read(names));
    let n = ((stop - start) / step).round() as usize;
    for i in 0..n {
        let t = start + i as f64 * step + step;
        sim.advance_to(t)
            .unwrap_or_else(|e| panic!("ME run ({settings:?}) at t = {}: {e}", sim.t));
        assert!(
            !sim.terminated,
            "the FMU asked to terminate at t = {}",
            sim.t
        );
        trace.push(t, sim.read(names));
    }
    let s = sim.inst.terminate();
    assert_eq!(s, Status::Ok, "fmi2Terminate: {:?}", sim.inst.logs());
    (trace, sim)
}

/// CS run of the default experiment with the internal step `h_max`.
fn cs_default_experiment(settings: &[(&str, Value)], h_max: f64, names: &[&str]) -> Trace {
    let mut s = settings.to_vec();
    s.push(("h_max", Value::Real(h_max)));
    default_experiment(&s, names)
}

/// max |a - b| over the run for column `name`, relative to the peak-to-peak of `b`.
fn rel_max_diff(a: &Trace, b: &Trace, name: &str) -> f64 {
    let (x, y) = (a.col(name), b.col(name));
    assert_eq!(x.len(), y.len(), "{name}: different lengths");
    let ptp = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - y.iter().cloned().fold(f64::INFINITY, f64::min);
    let d = x
        .iter()
        .zip(&y)
        .map(|(p, q)| (p - q).abs())
        .fold(
            0.0,
            |m: f64, e| if e.is_nan() { f64::INFINITY } else { m.max(e) },
        );
    d / ptp
}

/// ME step of the comparison, s, and the finer one of the refinement.
const ME_H: f64 = 1e-4;
/// CS internal step of the comparison (`h_max`), s, and the finer one of the refinement.
const CS_H: f64 = 1e-4;

/// The agreement required of ME and CS, relative to the peak-to-peak of each column: the
/// difference of the finer runs must be within `AGREEMENT_FACTOR` times the sum of the two
/// interfaces' own discretisation errors, each estimated from halving its step (for a method
/// of order p the error of the fine run is about e/(2^p - 1) <= e, e the difference between
/// the coarse and the fine run, so a factor 4 leaves room for a non-asymptotic order), with a
/// floor of `AGREEMENT_FLOOR` for when both estimates vanish (rounding-level agreement); and,
/// for the positions y1 and y2, never above `AGREEMENT_CAP`, the bound (1e-4 of
/// peak-to-peak). Two interfaces that converge to different solutions fail the first rule
/// however small their steps.
///
/// Measured CS accuracy on the default experiment (10 s, class E, 10 km/h), max difference
/// over the 1 ms grid relative to peak-to-peak, h_max = 1e-4 vs 5e-5 s (and 5e-5 vs 2.5e-5):
/// soil/paper y1 3.5e-11 (1.4e-10), Fz 8.0e-11 (4.6e-10); soil/wong_reece_quadrature y1
/// 2.7e-11 (6.2e-11); rigid y1 3.8e-5 (2.3e-5), y2 4.6e-5 (2.6e-5), Fz 1.2e-3 (7.5e-4), a1
/// 3.0e-3 (1.4e-3). The soil runs are converged to rounding (the comparison then measures our
/// master); the rigid wheel's CS converges slowly (barely first order, its hard impacts), so
/// there the CS refinement sets the tolerance, which is why the cap is not applied to Fz and a1.
const AGREEMENT_FACTOR: f64 = 4.0;
/// See [`AGREEMENT_FACTOR`].
const AGREEMENT_CAP: f64 = 1e-4;
/// See [`AGREEMENT_FACTOR`].
const AGREEMENT_FLOOR: f64 = 1e-9;

/// Runs ME (steps ME_H and ME_H/2) and CS (h_max CS_H and CS_H/2) of the default experiment
/// with `settings` and checks the agreement; returns the report line.
fn compare_me_with_cs(label: &str, settings: &[(&str, Value)]) -> Result<String, String> {
    let (me, sim) = me_default_experiment(settings, ME_H, Method::Rk4, &COMPARED);
    let (me2, _) = me_default_experiment(settings, ME_H / 2.0, Method::Rk4, &COMPARED);
    let cs = cs_default_experiment(settings, CS_H, &COMPARED);
    let cs2 = cs_default_experiment(settings, CS_H / 2.0, &COMPARED);
    let state_events = sim
        .events
        .iter()
        .filter(|e| e.kind == EventKind::State)
        .count();
    let mut line = format!(
        "{label}: {} ME steps, {state_events} state events;",
        sim.stats.steps
    );
    let mut fail = String::new();
    for name in COMPARED {
        let e_me = rel_max_diff(&me, &me2, name);
        let e_cs = rel_max_diff(&cs, &cs2, name);
        let d = rel_max_diff(&me2, &cs2, name);
        let d_coarse = rel_max_diff(&me, &cs, name);
        let tol = (AGREEMENT_FACTOR * (e_me + e_cs)).max(AGREEMENT_FLOOR);
        let _ = write!(
            line,
            " {name}: |ME-CS| {d:.2e} (coarse {d_coarse:.2e}), ME refinement {e_me:.2e}, \
             CS refinement {e_cs:.2e};"
        );
        let cap = if matches!(name, "y1" | "y2") {
            AGREEMENT_CAP
        } else {
            f64::INFINITY
        };
        if !(d <= tol && d <= cap) {
            let _ = write!(
                fail,
                "\n  {label} {name}: max |ME - CS| / ptp = {d:.3e} exceeds min({AGREEMENT_FACTOR} x \
                 (ME {e_me:.3e} + CS {e_cs:.3e}) = {tol:.3e}, cap {cap:e}); {}",
                me2.first_difference(&cs2, tol.min(cap)).unwrap_or_default()
            );
        }
    }
    if fail.is_empty() {
        Ok(line)
    } else {
        Err(format!("{line}{fail}"))
    }
}

#[test]
fn me_agrees_with_cs_for_the_rigid_wheel() {
    let (label, settings) = &accepted_models()[0];
    match compare_me_with_cs(label, settings) {
        Ok(line) => println!("{line}"),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn me_agrees_with_cs_for_the_soil_with_every_load_law() {
    let mut failures = String::new();
    for (label, settings) in accepted_models().iter().skip(1) {
        match compare_me_with_cs(label, settings) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                println!("{e}");
                failures.push_str(&e);
                failures.push('\n');
            }
        }
    }
    assert!(failures.is_empty(), "{failures}");
}

#[test]
fn euler_runs_the_default_experiment_for_every_accepted_model() {
    // Explicit Euler at 1e-5 s (inside its stability region for the damper mode, -422 rad/s,
    // and the rigid contact): it must run to the end with finite outputs; its first-order error
    // is not compared.
    for (label, settings) in accepted_models() {
        let (tr, sim) = me_default_experiment(&settings, 1e-5, Method::Euler, &COMPARED);
        for name in COMPARED {
            assert!(
                tr.col(name).iter().all(|v| v.is_finite()),
                "{label}: Euler gave a non-finite {name}"
            );
        }
        let (_, stop, _, _) = model().default_experiment();
        assert_eq!(sim.t, stop, "{label}: Euler stopped at {}", sim.t);
    }
}

// ---------------------------------------------------------------------------------------------
// Refused configurations, external road
// ---------------------------------------------------------------------------------------------

/// ExitInitializationMode of an ME instance with `settings`: fmi2Error with one error line
/// containing every string of `must` (any case); then fmi2Reset gives a working instance.
fn check_refused(settings: &[(&str, Value)], must: &[&[&str]]) {
    let mut inst = instantiate_me("refused").unwrap_or_else(|e| panic!("{e}"));
    for (n, v) in settings {
        let s = set(&mut inst, n, *v);
        assert_eq!(s, Status::Ok, "set {n}: {:?}", inst.logs());
    }
    assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(
        inst.enter_initialization_mode(),
        Status::Ok,
        "{:?}",
        inst.logs()
    );
    let _ = inst.take_logs();
    let s = inst.exit_initialization_mode();
    let logs = inst.take_logs();
    assert_eq!(
        s,
        Status::Error,
        "{settings:?}: fmi2ExitInitializationMode returned {s}; {logs:?}"
    );
    let errs = errors(&logs);
    assert!(
        !errs.is_empty(),
        "{settings:?}: refused without an error line"
    );
    let msg = errs
        .iter()
        .map(|r| r.message.to_lowercase())
        .collect::<Vec<_>>()
        .join(" | ");
    println!("{settings:?} refused: {msg}");
    for alternatives in must {
        assert!(
            alternatives.iter().any(|m| msg.contains(&m.to_lowercase())),
            "{settings:?}: the refusal {msg:?} says none of {alternatives:?}"
        );
    }
    // Nothing continues as if initialised.
    let s = inst.enter_continuous_time_mode();
    assert_eq!(
        s,
        Status::Error,
        "fmi2EnterContinuousTimeMode after the refusal returned {s}"
    );
    let _ = inst.take_logs();
    // fmi2Reset recovers the instance; with soil it runs.
    assert_eq!(inst.reset(), Status::Ok, "fmi2Reset: {:?}", inst.logs());
    assert_eq!(
        set(&mut inst, "contact_model", contact("soil").1),
        Status::Ok
    );
    assert_eq!(
        set(&mut inst, "road_method", road_method("ar1").1),
        Status::Ok
    );
    assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(
        inst.exit_initialization_mode(),
        Status::Ok,
        "after reset: {:?}",
        inst.logs()
    );
}

#[test]
fn the_hysteretic_soil_is_refused_at_exit_initialization_mode() {
    check_refused(
        &[contact("soil_hysteretic")],
        &[&["hysteretic"], &["co-simulation", "cosimulation"]],
    );
}

#[test]
fn the_time_filter_road_is_refused_at_exit_initialization_mode() {
    check_refused(
        &[road_method("time_filter")],
        &[&["time_filter"], &["co-simulation", "cosimulation"]],
    );
}

/// The external road input of communication step `k` (held over the step by both masters).
fn q_ext_at(k: usize, step: f64) -> f64 {
    let t = k as f64 * step;
    0.02 * lunar_rover::math::sin(2.0 * std::f64::consts::PI * 0.7 * t)
        + if (k / 1500) % 2 == 1 { 0.01 } else { 0.0 }
}

#[test]
fn the_external_road_works_with_q_ext_set_by_the_master() {
    let names = ["y1", "y2", "Fz", "a1", "q"];
    for c in ["rigid", "soil"] {
        let settings = vec![contact(c), road_method("external")];
        let (start, stop, step, _) = model().default_experiment();
        let n = ((stop - start) / step).round() as usize;
        // ME: q_ext set at each communication point, held to the next.
        let mut sim = MeSim::start(
            "me_external",
            &settings,
            start,
            Some(stop),
            ME_H / 2.0,
            Method::Rk4,
        )
        .unwrap_or_else(|e| panic!("{c}: {e}"));
        let q_vr = vr("q_ext");
        let mut me = Trace::new(&names);
        let mut cs_inst = instantiate("cs_external");
        for (nm, v) in settings.iter().chain([&("h_max", Value::Real(CS_H / 2.0))]) {
            assert_eq!(set(&mut cs_inst, nm, *v), Status::Ok);
        }
        assert_eq!(
            cs_inst.setup_experiment(None, start, Some(stop)),
            Status::Ok
        );
        assert_eq!(cs_inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(
            cs_inst.exit_initialization_mode(),
            Status::Ok,
            "{:?}",
            cs_inst.logs()
        );
        let mut cs = Trace::new(&names);
        for k in 0..n {
            let t = start + k as f64 * step;
            let q = q_ext_at(k, step);
            let s = sim.inst.set_real(&[q_vr], &[q]);
            assert_eq!(
                s,
                Status::Ok,
                "{c}: ME fmi2SetReal(q_ext) in continuous time: {:?}",
                sim.inst.logs()
            );
            // The input changed: the indicators at (t, x) are those of the new road height.
            sim.z = sim
                .inst
                .get_event_indicators(layout().ni)
                .expect("indicators after q_ext");
            sim.advance_to(t + step)
                .unwrap_or_else(|e| panic!("{c}: {e}"));
            me.push(t + step, sim.read(&names));
            assert_eq!(cs_inst.set_real(&[q_vr], &[q]), Status::Ok);
            assert_eq!(
                cs_inst.do_step(t, step, true),
                Status::Ok,
                "{:?}",
                cs_inst.logs()
            );
            cs.push(t + step, read(&cs_inst, &names));
        }
        // q is the input (both interfaces).
        let q_me = me.col("q");
        for (k, q) in q_me.iter().enumerate() {
            assert_eq!(*q, q_ext_at(k, step), "{c}: ME q at step {k} is not q_ext");
        }
        let mut line = format!("external road, {c}:");
        for name in ["y1", "y2", "Fz", "a1"] {
            let d = rel_max_diff(&me, &cs, name);
            let _ = write!(line, " {name} {d:.2e}");
            // The positions within the bound; the force and acceleration within 100x
            // it (the rigid wheel's CS refines Fz and a1 only to ~1e-3 of peak-to-peak at
            // h_max = 5e-5 s on the class E road, see AGREEMENT_FACTOR).
            let cap = if matches!(name, "y1" | "y2") {
                AGREEMENT_CAP
            } else {
                100.0 * AGREEMENT_CAP
            };
            assert!(
                d <= cap,
                "{c}: external road, max |ME - CS| / ptp of {name} = {d:.3e} > {cap:e}"
            );
        }
        println!("{line}");
    }
}

// ---------------------------------------------------------------------------------------------
// Events
// ---------------------------------------------------------------------------------------------

/// Maximal runs of `false` in `in_contact` sampled at the communication points: (first index,
/// last index).
fn flights_of(samples: &[f64]) -> Vec<(usize, usize)> {
    let mut v = Vec::new();
    let mut start = None;
    for (i, &c) in samples.iter().enumerate() {
        match (c == 0.0, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                v.push((s, i - 1));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        v.push((s, samples.len() - 1));
    }
    v
}

/// On the default class E road at 10 km/h the wheel leaves the ground many times: every
/// touchdown and lift-off is a located sign change of an event indicator, `in_contact` changes
/// only across such events, and each flight the CS run sees at the communication points is a
/// flight of the ME run, and conversely for every ME flight long enough to hold a grid point.
fn check_events(label: &str, settings: &[(&str, Value)]) {
    let (start, stop, step, _) = model().default_experiment();
    let mut sim = MeSim::start("events", settings, start, Some(stop), ME_H, Method::Rk4)
        .unwrap_or_else(|e| panic!("{label}: {e}"));
    sim.watch_names(&["in_contact", "z"]);
    let n = ((stop - start) / step).round() as usize;
    let mut contact_me = vec![read(&sim.inst, &["in_contact"])[0]];
    let mut times = vec![start];
    for i in 0..n {
        let t = start + i as f64 * step + step;
        sim.advance_to(t).unwrap_or_else(|e| panic!("{label}: {e}"));
        contact_me.push(read(&sim.inst, &["in_contact"])[0]);
        times.push(t);
    }
    // Neither in_contact nor the sign of z changes across a step without a located event: no
    // step jumps over a touchdown or a lift-off.
    let unlocated = &sim.unlocated;
    assert!(
        unlocated.is_empty(),
        "{label}: in_contact or the sign of z changed across steps without an event \
         (t0, t1, [in_contact, z] before, after): {:?}",
        &unlocated[..unlocated.len().min(10)]
    );
    let state_events: Vec<_> = sim
        .events
        .iter()
        .filter(|e| e.kind == EventKind::State)
        .collect();
    // Every in_contact change happened at a state event where an indicator changed sign.
    let mut lift_offs = Vec::new();
    let mut touchdowns = Vec::new();
    for e in sim.events.iter().filter(|e| !e.watch_before.is_empty()) {
        let (b, a) = (e.watch_before[0], e.watch_after[0]);
        if b == a {
            continue;
        }
        assert_eq!(
            e.kind,
            EventKind::State,
            "{label}: in_contact changed at a {:?} event at t = {}",
            e.kind,
            e.t
        );
        assert!(
            !e.crossed.is_empty(),
            "{label}: in_contact changed at t = {} with no sign change",
            e.t
        );
        assert!(
            e.bracket <= 1e-11,
            "{label}: event at t = {} located only to {} s",
            e.t,
            e.bracket
        );
        if b != 0.0 {
            lift_offs.push(e.t)
        } else {
            touchdowns.push(e.t)
        }
    }
    // At a touchdown the penetration indicator changes sign, or (a damped contact already
    // penetrating) the unclamped contact force does.
    for e in state_events.iter().filter(|e| {
        !e.watch_before.is_empty() && e.watch_before[0] == 0.0 && e.watch_after[0] != 0.0
    }) {
        assert!(
            e.crossed.contains(&0) || e.crossed.contains(&1),
            "{label}: touchdown at t = {} without a sign change of indicator 0 or 1 ({:?} -> {:?})",
            e.t,
            e.z_before,
            e.z_at
        );
    }
    // CS at the same communication points.
    let cs = cs_default_experiment(settings, CS_H, &["in_contact"]);
    let contact_cs = cs.col("in_contact");
    let f_cs = flights_of(&contact_cs);
    let f_me_grid = flights_of(&contact_me);
    println!(
        "{label}: {} state events ({} lift-offs, {} touchdowns located); flights at the grid \
         points: ME {}, CS {}",
        state_events.len(),
        lift_offs.len(),
        touchdowns.len(),
        f_me_grid.len(),
        f_cs.len()
    );
    assert!(
        f_cs.len() >= 5,
        "{label}: the CS run has only {} flights on the class E road: the test would see nothing",
        f_cs.len()
    );
    assert!(!lift_offs.is_empty(), "{label}: no lift-off located");
    // Each CS flight [a, b] (grid indices) holds a located ME lift-off in (t_{a-1}, t_a] and
    // touchdown in [t_b, t_{b+1}), to within 1 us (the two runs differ by their discretisation
    // errors only).
    let slack = 1e-6;
    let mut unmatched = String::new();
    for &(a, b) in &f_cs {
        let lo = times[a.saturating_sub(1)] - slack;
        let hi = times[a] + slack;
        let has_lift = lift_offs.iter().any(|&t| t > lo && t <= hi);
        let end_ok = b + 1 >= times.len()
            || touchdowns
                .iter()
                .any(|&t| t >= times[b] - slack && t < times[b + 1] + slack);
        if !has_lift || !end_ok {
            let _ = writeln!(
                unmatched,
                "  CS flight {}..{} s: ME lift-off located in it: {has_lift}, touchdown: {end_ok}",
                times[a], times[b]
            );
        }
    }
    assert!(
        unmatched.is_empty(),
        "{label}: CS flights without located ME events:\n{unmatched}"
    );
    assert_eq!(
        f_me_grid.len(),
        f_cs.len(),
        "{label}: flights at the grid points, ME {f_me_grid:?} vs CS {f_cs:?}"
    );
    // Every ME flight longer than a communication step contains a grid point, at which CS is
    // in flight too (two flights separated by a contact shorter than a step make one flight
    // at the grid points).
    let mut missed = Vec::new();
    let mut long = 0;
    let tds: Vec<f64> = touchdowns
        .iter()
        .copied()
        .filter(|&t| t > lift_offs[0])
        .collect();
    for (&lo, &td) in lift_offs.iter().zip(&tds) {
        if td - lo <= step {
            continue;
        }
        long += 1;
        let seen = times
            .iter()
            .zip(&contact_cs)
            .any(|(&t, &c)| t > lo && t < td && c == 0.0);
        if !seen {
            missed.push((lo, td));
        }
    }
    assert!(
        missed.is_empty(),
        "{label}: ME flights longer than {step} s that CS does not see at any grid point: {missed:?}"
    );
    println!("{label}: {long} ME flights longer than {step} s, each seen by CS");
}

#[test]
fn indicators_change_sign_at_touchdown_and_lift_off_soil() {
    check_events("soil/paper", &[contact("soil")]);
}

#[test]
fn indicators_change_sign_at_touchdown_and_lift_off_rigid() {
    check_events("rigid", &[contact("rigid")]);
}

#[test]
fn indicators_are_continuous_and_located_events_sit_on_their_roots() {
    // An indicator that jumps instead of crossing zero would leave the bisection at the jump
    // with a large value at the bracket's end: at every located crossing the crossed indicator
    // is within 1e-6 of its typical magnitude (the largest |value| before the events) of zero.
    // And for the soil the penetration indicator is the output z.
    let (start, _, _, _) = model().default_experiment();
    for (label, settings) in accepted_models() {
        let mut sim = MeSim::start("roots", &settings, start, None, ME_H, Method::Rk4)
            .unwrap_or_else(|e| panic!("{label}: {e}"));
        sim.advance_to(3.0)
            .unwrap_or_else(|e| panic!("{label}: {e}"));
        let ni = sim.lay.ni;
        let scale: Vec<f64> = (0..ni)
            .map(|i| {
                sim.events
                    .iter()
                    .map(|e| e.z_before[i].abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let mut n_crossed = vec![0usize; ni];
        for e in sim.events.iter().filter(|e| e.kind == EventKind::State) {
            for &i in &e.crossed {
                n_crossed[i] += 1;
                assert!(
                    e.z_at[i].abs() <= 1e-6 * scale[i],
                    "{label}: indicator {i} = {:e} at its located crossing t = {} (typical \
                     magnitude {:e}, bracket {:e} s): not continuous there",
                    e.z_at[i],
                    e.t,
                    scale[i],
                    e.bracket
                );
            }
        }
        println!("{label}: crossings per indicator over 3 s: {n_crossed:?}");
        assert!(
            n_crossed[0] > 0,
            "{label}: indicator 0 never crossed: no touchdown or lift-off?"
        );
        if label.starts_with("soil") {
            let z_out = read(&sim.inst, &["z"])[0];
            assert!(
                (sim.z[0] - z_out).abs() <= 1e-12 * z_out.abs().max(1e-3),
                "{label}: indicator 0 {} is not z {z_out}",
                sim.z[0]
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// FMU states in ME
// ---------------------------------------------------------------------------------------------

/// Every Real output, in_contact, the states and the time, as bits.
fn snapshot(sim: &MeSim) -> Vec<u64> {
    let mut vrs: Vec<u32> = model().real_outputs().iter().map(|v| v.vr).collect();
    vrs.push(vr("time"));
    let mut out: Vec<u64> = sim
        .inst
        .get_real(&vrs)
        .unwrap_or_else(|s| panic!("fmi2GetReal: {s}"))
        .into_iter()
        .map(f64::to_bits)
        .collect();
    out.extend(
        sim.inst
            .get_continuous_states(sim.lay.nx)
            .expect("fmi2GetContinuousStates")
            .into_iter()
            .map(f64::to_bits),
    );
    out.push(u64::from(read(&sim.inst, &["in_contact"])[0] != 0.0));
    out
}

/// Advances to each of `points`, recording a snapshot at each.
fn run_points(sim: &mut MeSim, points: &[f64]) -> Vec<Vec<u64>> {
    points
        .iter()
        .map(|&t| {
            sim.advance_to(t).unwrap_or_else(|e| panic!("{e}"));
            snapshot(sim)
        })
        .collect()
}

/// The master's own state is (t, x, z, next event time): taken from the FMU after a restore.
fn resync(sim: &mut MeSim) {
    sim.t = read(&sim.inst, &["time"])[0];
    sim.x = sim.inst.get_continuous_states(sim.lay.nx).expect("x");
    sim.z = sim.inst.get_event_indicators(sim.lay.ni).expect("z");
}

fn check_me_round_trip(label: &str, settings: &[(&str, Value)]) {
    let (t1, t2) = (0.7, 1.5);
    let points: Vec<f64> = (1..=80).map(|k| t1 + k as f64 * (t2 - t1) / 80.0).collect();
    let mut a = MeSim::start(
        &format!("rt_{label}"),
        settings,
        0.0,
        None,
        ME_H,
        Method::Rk4,
    )
    .unwrap_or_else(|e| panic!("{label}: {e}"));
    a.advance_to(t1).unwrap_or_else(|e| panic!("{e}"));
    let at_t1 = snapshot(&a);
    let (t_a, x_a, z_a, next_a) = (a.t, a.x.clone(), a.z.clone(), a.next_event_time);
    let state = a
        .inst
        .get_fmu_state()
        .unwrap_or_else(|s| panic!("{label}: fmi2GetFMUstate in continuous time: {s}"));
    let bytes = a
        .inst
        .serialize_fmu_state(&state)
        .unwrap_or_else(|s| panic!("{label}: serialise: {s}"));
    let first = run_points(&mut a, &points);
    assert_ne!(first.last(), Some(&at_t1), "{label}: the run did not move");

    assert_eq!(
        a.inst.set_fmu_state(&state),
        Status::Ok,
        "{label}: {:?}",
        a.inst.logs()
    );
    resync(&mut a);
    assert_eq!(
        snapshot(&a),
        at_t1,
        "{label}: restored snapshot differs from t1"
    );
    assert_eq!(
        (a.t, &a.x, &a.z),
        (t_a, &x_a, &z_a),
        "{label}: restored master state"
    );
    a.next_event_time = next_a;
    let again = run_points(&mut a, &points);
    assert_eq!(
        first, again,
        "{label}: restored in place, the continuation differs"
    );

    // Deserialised into a fresh ME instance.
    let mut fresh = MeSim::start(
        &format!("rt_fresh_{label}"),
        settings,
        0.0,
        None,
        ME_H,
        Method::Rk4,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let copy = fresh
        .inst
        .deserialize_fmu_state(&bytes)
        .unwrap_or_else(|s| panic!("{label}: deserialise: {s}: {:?}", fresh.inst.logs()));
    assert_eq!(
        fresh.inst.set_fmu_state(&copy),
        Status::Ok,
        "{:?}",
        fresh.inst.logs()
    );
    resync(&mut fresh);
    fresh.next_event_time = next_a;
    assert_eq!(
        snapshot(&fresh),
        at_t1,
        "{label}: deserialised snapshot differs from t1"
    );
    let resumed = run_points(&mut fresh, &points);
    assert_eq!(
        first, resumed,
        "{label}: deserialised, the continuation differs"
    );
    let bytes2 = fresh.inst.serialize_fmu_state(&copy).expect("re-serialise");
    assert_eq!(bytes, bytes2, "{label}: serialise(deserialise(b)) != b");

    // Deserialised into a fresh instance that was only instantiated.
    let mut bare = instantiate_me("rt_bare").unwrap_or_else(|e| panic!("{e}"));
    let copy2 = bare
        .deserialize_fmu_state(&bytes)
        .expect("deserialise into a bare instance");
    assert_eq!(bare.set_fmu_state(&copy2), Status::Ok, "{:?}", bare.logs());
    let mut bare_sim = fresh_shell(settings);
    drop(std::mem::replace(&mut bare_sim.inst, bare));
    resync(&mut bare_sim);
    bare_sim.next_event_time = next_a;
    let bare_run = run_points(&mut bare_sim, &points);
    assert_eq!(
        first, bare_run,
        "{label}: deserialised into a bare instance, the continuation differs"
    );

    assert_eq!(a.inst.free_fmu_state(state), Status::Ok);
    assert_eq!(fresh.inst.free_fmu_state(copy), Status::Ok);
    assert_eq!(bare_sim.inst.free_fmu_state(copy2), Status::Ok);
}

/// A master shell (its instance replaced by the caller).
fn fresh_shell(settings: &[(&str, Value)]) -> MeSim {
    MeSim::start("shell", settings, 0.0, None, ME_H, Method::Rk4).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn fmu_states_round_trip_in_me_soil() {
    check_me_round_trip("soil", &[contact("soil")]);
}

#[test]
fn fmu_states_round_trip_in_me_rigid() {
    check_me_round_trip("rigid", &[contact("rigid")]);
}

#[test]
fn fmu_states_round_trip_in_me_wong_reece_quadrature() {
    check_me_round_trip("wrq", &[contact("soil"), load_law("wong_reece_quadrature")]);
}

#[test]
fn an_fmu_state_saved_in_event_mode_restores_event_mode() {
    let mut inst = instantiate_me("ev_state").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let st = inst.get_fmu_state().expect("fmi2GetFMUstate in event mode");
    let info = inst.new_discrete_states().expect("fmi2NewDiscreteStates");
    println!("initial event: {info:?}");
    assert_eq!(inst.enter_continuous_time_mode(), Status::Ok);
    // Back to event mode by restoring: NewDiscreteStates is legal again, SetContinuousStates not.
    assert_eq!(inst.set_fmu_state(&st), Status::Ok, "{:?}", inst.logs());
    assert!(
        inst.new_discrete_states().is_ok(),
        "after restoring an event-mode state: {:?}",
        inst.logs()
    );
    let _ = inst.take_logs();
    assert_eq!(
        inst.completed_integrator_step(true).err(),
        Some(Status::Error),
        "CompletedIntegratorStep in a restored event mode"
    );
    assert_eq!(inst.enter_continuous_time_mode(), Status::Ok);
    assert!(inst.completed_integrator_step(true).is_ok());
    assert_eq!(inst.free_fmu_state(st), Status::Ok);
}

// ---------------------------------------------------------------------------------------------
// The ME misuse catalogue
// ---------------------------------------------------------------------------------------------

/// What the standard says of a call in a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    /// Legal: fmi2OK, no error line; the instance is then in the given state.
    Legal(St),
    /// Illegal: fmi2Error, one error line "fmiX: Illegal call sequence.", state unchanged.
    Illegal,
    /// The FMI 2.0 table and the Reference FMUs differ: either of the above (no crash).
    Either(St),
}

/// The time of the continuous-time state of [`bring`], s.
const T_CT: f64 = 1e-4;

/// Brings a fresh ME instance (default parameters) into `state`; every call must succeed.
fn bring(state: St) -> Result<Inst, String> {
    assert!(
        ME_STATES.contains(&state),
        "{state:?} is no Model Exchange state"
    );
    let mut inst = instantiate_me("me_misuse")?;
    if state == St::Instantiated {
        return Ok(inst);
    }
    let s = inst.setup_experiment(None, 0.0, None);
    ok(&inst, s, "fmi2SetupExperiment")?;
    let s = inst.enter_initialization_mode();
    ok(&inst, s, "fmi2EnterInitializationMode")?;
    if state == St::InitializationMode {
        return Ok(inst);
    }
    let s = inst.exit_initialization_mode();
    ok(&inst, s, "fmi2ExitInitializationMode")?;
    if state == St::EventMode {
        return Ok(inst);
    }
    to_continuous_time(&mut inst)?;
    one_step(&mut inst)?;
    if state == St::Terminated {
        let s = inst.terminate();
        ok(&inst, s, "fmi2Terminate")?;
    }
    let logs = inst.take_logs();
    if !errors(&logs).is_empty() {
        return Err(format!("preparing {state:?} logged errors: {logs:?}"));
    }
    Ok(inst)
}

/// Event iteration and fmi2EnterContinuousTimeMode (from event mode).
fn to_continuous_time(inst: &mut Inst) -> Result<(), String> {
    for _ in 0..100 {
        let r = inst.new_discrete_states();
        let info = okv(inst, r, "fmi2NewDiscreteStates")?;
        if !info.new_discrete_states_needed {
            let s = inst.enter_continuous_time_mode();
            return ok(inst, s, "fmi2EnterContinuousTimeMode");
        }
    }
    Err("the event iteration did not end".into())
}

/// One Euler step of T_CT in continuous time from the FMU's own time and states.
fn one_step(inst: &mut Inst) -> Result<(), String> {
    let nx = layout().nx;
    let t = okv(inst, inst.get_real(&[vr("time")]), "fmi2GetReal(time)")?[0];
    let x = okv(
        inst,
        inst.get_continuous_states(nx),
        "fmi2GetContinuousStates",
    )?;
    let d = okv(inst, inst.get_derivatives(nx), "fmi2GetDerivatives")?;
    let s = inst.set_time(t + T_CT);
    ok(inst, s, "fmi2SetTime")?;
    let x1: Vec<f64> = x.iter().zip(&d).map(|(a, b)| a + T_CT * b).collect();
    let s = inst.set_continuous_states(&x1);
    ok(inst, s, "fmi2SetContinuousStates")?;
    let d1 = okv(inst, inst.get_derivatives(nx), "fmi2GetDerivatives")?;
    if let Some(i) = d1.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "non-finite {} after one step",
            layout().derivatives[i].0
        ));
    }
    let _ = okv(
        inst,
        inst.get_event_indicators(layout().ni),
        "fmi2GetEventIndicators",
    )?;
    let r = inst.completed_integrator_step(true);
    let r = okv(inst, r, "fmi2CompletedIntegratorStep")?;
    if r.enter_event_mode {
        let s = inst.enter_event_mode();
        ok(inst, s, "fmi2EnterEventMode")?;
        to_continuous_time(inst)?;
    }
    Ok(())
}

/// Continues the lifecycle from `state` through a continuous-time step to fmi2Terminate.
fn continue_from(inst: &mut Inst, state: St) -> Result<(), String> {
    match state {
        St::Instantiated => {
            let s = inst.setup_experiment(None, 0.0, None);
            ok(inst, s, "afterwards fmi2SetupExperiment")?;
            let s = inst.enter_initialization_mode();
            ok(inst, s, "afterwards fmi2EnterInitializationMode")?;
            continue_from(inst, St::InitializationMode)
        }
        St::InitializationMode => {
            let s = inst.exit_initialization_mode();
            ok(inst, s, "afterwards fmi2ExitInitializationMode")?;
            continue_from(inst, St::EventMode)
        }
        St::EventMode => {
            to_continuous_time(inst)?;
            continue_from(inst, St::ContinuousTimeMode)
        }
        St::ContinuousTimeMode => {
            one_step(inst)?;
            one_step(inst)?;
            let s = inst.terminate();
            ok(inst, s, "afterwards fmi2Terminate")
        }
        St::Terminated => {
            let s = inst.reset();
            ok(inst, s, "afterwards fmi2Reset")?;
            continue_from(inst, St::Instantiated)
        }
        St::StepComplete => Err("stepComplete is no Model Exchange state".into()),
    }
}

/// A valid call of `func`, returning its status (`x` is a valid state vector).
type Call = Box<dyn Fn(&mut Inst) -> Status>;

/// A valid state vector (that of the static start, in continuous time).
fn valid_x() -> Vec<f64> {
    use std::sync::OnceLock;
    static X: OnceLock<Vec<f64>> = OnceLock::new();
    X.get_or_init(|| {
        let inst = bring(St::ContinuousTimeMode).unwrap_or_else(|e| panic!("{e}"));
        inst.get_continuous_states(layout().nx).expect("x")
    })
    .clone()
}

fn valid_call(func: &'static str, state: St) -> Call {
    let (nx, ni) = (layout().nx, layout().ni);
    fn st(r: Result<(), Status>) -> Status {
        r.err().unwrap_or(Status::Ok)
    }
    let t = if state == St::ContinuousTimeMode {
        2.0 * T_CT
    } else {
        0.0
    };
    match func {
        "fmi2EnterEventMode" => Box::new(|i| i.enter_event_mode()),
        "fmi2NewDiscreteStates" => Box::new(move |i| st(i.new_discrete_states().map(|_| ()))),
        "fmi2EnterContinuousTimeMode" => Box::new(|i| i.enter_continuous_time_mode()),
        "fmi2CompletedIntegratorStep" => {
            Box::new(move |i| st(i.completed_integrator_step(true).map(|_| ())))
        }
        "fmi2SetTime" => Box::new(move |i| i.set_time(t)),
        "fmi2SetContinuousStates" => {
            let x = valid_x();
            Box::new(move |i| i.set_continuous_states(&x))
        }
        "fmi2GetDerivatives" => Box::new(move |i| st(i.get_derivatives(nx).map(|_| ()))),
        "fmi2GetEventIndicators" => Box::new(move |i| st(i.get_event_indicators(ni).map(|_| ()))),
        "fmi2GetContinuousStates" => Box::new(move |i| st(i.get_continuous_states(nx).map(|_| ()))),
        "fmi2GetNominalsOfContinuousStates" => {
            Box::new(move |i| st(i.get_nominals_of_continuous_states(nx).map(|_| ())))
        }
        "fmi2SetupExperiment" => Box::new(|i| i.setup_experiment(None, 0.0, None)),
        "fmi2EnterInitializationMode" => Box::new(|i| i.enter_initialization_mode()),
        "fmi2ExitInitializationMode" => Box::new(|i| i.exit_initialization_mode()),
        "fmi2Terminate" => Box::new(|i| i.terminate()),
        "fmi2DoStep" => Box::new(move |i| i.do_step(t, 1e-3, true)),
        "fmi2GetReal" => Box::new(|i| st(i.get_real(&[vr("y1")]).map(|_| ()))),
        "fmi2SetReal" => Box::new(|i| i.set_real(&[vr("v")], &[2.0])),
        "fmi2GetFMUstate" => Box::new(|i| {
            // get, set, serialise, deserialise, set, free: the whole family in this state.
            let Ok(s) = i.get_fmu_state() else {
                return Status::Error;
            };
            let r = i.set_fmu_state(&s);
            let b = i.serialize_fmu_state(&s);
            let _ = i.free_fmu_state(s);
            if r != Status::Ok {
                return r;
            }
            let Ok(b) = b else { return Status::Error };
            let Ok(c) = i.deserialize_fmu_state(&b) else {
                return Status::Error;
            };
            let r = i.set_fmu_state(&c);
            let _ = i.free_fmu_state(c);
            r
        }),
        "fmi2Reset" => Box::new(|i| i.reset()),
        other => panic!("no valid call for {other}"),
    }
}

/// The rules, per function, in the states of [`ME_STATES`], from the tests' one FMI 2.0 state
/// table (`common::states`: `Either` where the standard and the Reference FMUs differ), with the
/// state a legal call leads to.
fn rules(func: &str) -> [Rule; 5] {
    ME_STATES.map(|state| {
        if states::is_disputed(func, state) {
            Rule::Either(next_state(func, state))
        } else if states::allowed(func, state) {
            Rule::Legal(next_state(func, state))
        } else {
            Rule::Illegal
        }
    })
}

/// The Model Exchange state a legal call of `func` in `state` leads to.
fn next_state(func: &str, state: St) -> St {
    match func {
        "fmi2EnterInitializationMode" => St::InitializationMode,
        "fmi2ExitInitializationMode" | "fmi2EnterEventMode" => St::EventMode,
        "fmi2EnterContinuousTimeMode" => St::ContinuousTimeMode,
        "fmi2Terminate" => St::Terminated,
        "fmi2Reset" => St::Instantiated,
        _ => state,
    }
}

const ME_FUNCTIONS: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

const COMMON_FUNCTIONS: [&str; 9] = [
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2DoStep",
    "fmi2GetReal",
    "fmi2SetReal",
    "fmi2GetFMUstate",
    "fmi2Reset",
];

/// Exactly one error line, naming "`func`: Illegal call sequence.".
fn check_illegal_log(func: &str, logs: &[fmi2_importer::LogRecord]) -> Result<(), String> {
    let errs = errors(logs);
    let want = format!("{func}: Illegal call sequence.");
    if errs.len() != 1 || !errs[0].message.contains(&want) {
        return Err(format!("expected one error line {want:?}, got {errs:?}"));
    }
    Ok(())
}

/// Exactly one error line naming `func` that says the call is illegal: "Illegal call
/// sequence.", or (a function of the other interface) names both interfaces.
fn check_wrong_interface_log(func: &str, logs: &[fmi2_importer::LogRecord]) -> Result<(), String> {
    if check_illegal_log(func, logs).is_ok() {
        return Ok(());
    }
    let errs = errors(logs);
    let ok = errs.len() == 1 && {
        let m = &errs[0].message;
        m.contains(func) && m.contains("Model Exchange") && m.contains("Co-Simulation")
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "expected one error line naming {func} and saying it is illegal (Illegal call \
             sequence, or the wrong interface), got {errs:?}"
        ))
    }
}

/// One (function, state) case; `Err` describes the failure.
fn run_state_case(func: &'static str, state: St, rule: Rule) -> Result<String, String> {
    let mut inst = bring(state)?;
    let status = valid_call(func, state)(&mut inst);
    let logs = inst.take_logs();
    let (legal_next, outcome) = match (rule, status) {
        (Rule::Legal(next), Status::Ok) | (Rule::Either(next), Status::Ok) => {
            if !errors(&logs).is_empty() {
                return Err(format!("fmi2OK with error lines {logs:?}"));
            }
            (Some(next), "legal")
        }
        (Rule::Illegal, Status::Error) | (Rule::Either(_), Status::Error) => {
            if func == "fmi2DoStep" {
                check_wrong_interface_log(func, &logs)?;
            } else {
                check_illegal_log(func, &logs)?;
            }
            (None, "refused")
        }
        (r, s) => return Err(format!("returned {s}, rule {r:?}; log {logs:?}")),
    };
    let next = legal_next.unwrap_or(state);
    continue_from(&mut inst, next)?;
    let late = errors(&inst.take_logs())
        .into_iter()
        .cloned()
        .collect::<Vec<_>>();
    if !late.is_empty() {
        return Err(format!("the follow-up logged errors: {late:?}"));
    }
    Ok(outcome.to_string())
}

fn run_table(funcs: &[&'static str]) {
    let mut failures = String::new();
    let (mut n, mut n_fail) = (0, 0);
    let mut either = String::new();
    for &func in funcs {
        for (k, state) in ME_STATES.into_iter().enumerate() {
            let rule = rules(func)[k];
            n += 1;
            match run_state_case(func, state, rule) {
                Ok(outcome) => {
                    if matches!(rule, Rule::Either(_)) {
                        let _ = write!(either, " {func}/{state:?}: {outcome};");
                    }
                }
                Err(e) => {
                    n_fail += 1;
                    let _ = writeln!(failures, "- {func} in {state:?} ({rule:?}): {e}");
                }
            }
        }
    }
    println!("ME state machine: {n} cases, {n_fail} failed; either-cases:{either}");
    assert!(n_fail == 0, "{n_fail} of {n} cases failed:\n{failures}");
}

#[test]
fn misuse_me_functions_in_every_state() {
    run_table(&ME_FUNCTIONS);
}

#[test]
fn misuse_common_functions_in_every_me_state() {
    run_table(&COMMON_FUNCTIONS);
}

#[test]
fn misuse_me_functions_on_a_cs_instance() {
    // Every ME function on a Co-Simulation instance, in each CS state: fmi2Error with "Illegal
    // call sequence.", and the CS instance carries on.
    let mut failures = String::new();
    let mut n = 0;
    for cs_state in CS_STATES {
        for func in ME_FUNCTIONS {
            n += 1;
            let mut inst = instantiate("cs_me_misuse");
            let prep: Vec<Status> = match cs_state {
                St::Instantiated => vec![],
                St::InitializationMode => vec![
                    inst.setup_experiment(None, 0.0, None),
                    inst.enter_initialization_mode(),
                ],
                _ => {
                    let mut v = vec![
                        inst.setup_experiment(None, 0.0, None),
                        inst.enter_initialization_mode(),
                        inst.exit_initialization_mode(),
                        inst.do_step(0.0, 1e-3, true),
                    ];
                    if cs_state == St::Terminated {
                        v.push(inst.terminate());
                    }
                    v
                }
            };
            assert!(prep.iter().all(|s| *s == Status::Ok), "{prep:?}");
            let _ = inst.take_logs();
            let state = if cs_state == St::StepComplete {
                St::ContinuousTimeMode
            } else {
                St::EventMode
            };
            let s = valid_call(func, state)(&mut inst);
            let logs = inst.take_logs();
            let verdict = if s != Status::Error {
                Err(format!("returned {s}; log {logs:?}"))
            } else {
                check_wrong_interface_log(func, &logs)
            };
            // The CS instance goes on.
            let go_on = match cs_state {
                St::Instantiated => [
                    inst.setup_experiment(None, 0.0, None),
                    inst.enter_initialization_mode(),
                    inst.exit_initialization_mode(),
                    inst.do_step(0.0, 1e-3, true),
                ]
                .to_vec(),
                St::InitializationMode => {
                    vec![
                        inst.exit_initialization_mode(),
                        inst.do_step(0.0, 1e-3, true),
                    ]
                }
                St::StepComplete => vec![inst.do_step(1e-3, 1e-3, true)],
                _ => vec![inst.reset()],
            };
            let verdict = verdict.and_then(|_| {
                if go_on.iter().all(|s| *s == Status::Ok) {
                    Ok(())
                } else {
                    Err(format!(
                        "the CS instance stopped working: {go_on:?} {:?}",
                        inst.logs()
                    ))
                }
            });
            if let Err(e) = verdict {
                let _ = writeln!(failures, "- {func} on CS in {cs_state:?}: {e}");
            }
        }
    }
    println!("ME functions on a CS instance: {n} cases");
    assert!(failures.is_empty(), "{failures}");
}

/// Canary written into output buffers: a refused call must leave it.
const CANARY: f64 = -12345.678;

/// The array functions of ME (getters) by name, with their size.
fn getters() -> Vec<(&'static str, usize)> {
    let (nx, ni) = (layout().nx, layout().ni);
    vec![
        ("fmi2GetDerivatives", nx),
        ("fmi2GetEventIndicators", ni),
        ("fmi2GetContinuousStates", nx),
        ("fmi2GetNominalsOfContinuousStates", nx),
    ]
}

/// Calls getter `func` with pointer `p` and count `n`.
///
/// # Safety
/// `p` is NULL or valid for `n` writes.
unsafe fn raw_get(inst: &Inst, func: &str, p: *mut f64, n: usize) -> Status {
    // SAFETY: forwarded.
    unsafe {
        match func {
            "fmi2GetDerivatives" => inst.get_derivatives_raw(p, n),
            "fmi2GetEventIndicators" => inst.get_event_indicators_raw(p, n),
            "fmi2GetContinuousStates" => inst.get_continuous_states_raw(p, n),
            "fmi2GetNominalsOfContinuousStates" => inst.get_nominals_of_continuous_states_raw(p, n),
            other => panic!("{other} is not a getter"),
        }
    }
}

/// fmi2Error with one error line naming `func`.
fn check_refusal(func: &str, s: Status, logs: &[fmi2_importer::LogRecord]) -> Result<(), String> {
    if s != Status::Error {
        return Err(format!("returned {s}, expected fmi2Error; log {logs:?}"));
    }
    let errs = errors(logs);
    if errs.len() != 1 || !errs[0].message.contains(func) {
        return Err(format!(
            "expected one error line naming {func}, got {errs:?}"
        ));
    }
    Ok(())
}

fn collect(failures: &mut String, what: String, r: Result<(), String>) {
    if let Err(e) = r {
        let _ = writeln!(failures, "- {what}: {e}");
    }
}

#[test]
fn misuse_null_arrays_and_wrong_sizes() {
    let mut failures = String::new();
    let (nx, ni) = (layout().nx, layout().ni);
    for state in [St::EventMode, St::ContinuousTimeMode] {
        for (func, n) in getters() {
            let sizes: Vec<(String, bool, usize)> = vec![
                ("NULL".into(), true, n),
                (format!("n = {}", n - 1), false, n - 1),
                (format!("n = {}", n + 1), false, n + 1),
                ("n = 0".into(), false, 0),
            ];
            for (what, null, m) in sizes {
                let r = (|| {
                    let mut inst = bring(state)?;
                    let mut buf = vec![CANARY; n + 2];
                    let p = if null {
                        std::ptr::null_mut()
                    } else {
                        buf.as_mut_ptr()
                    };
                    // SAFETY: buf has n + 2 >= m elements.
                    let s = unsafe { raw_get(&inst, func, p, m) };
                    check_refusal(func, s, &inst.take_logs())?;
                    if buf.iter().any(|v| v.to_bits() != CANARY.to_bits()) {
                        return Err(format!("the refused call wrote into the array: {buf:?}"));
                    }
                    continue_from(&mut inst, state)
                })();
                collect(&mut failures, format!("{func}({what}) in {state:?}"), r);
            }
        }
    }
    // SetContinuousStates: NULL, wrong nx; nothing changes.
    for (what, null, m) in [
        ("NULL", true, nx),
        ("nx - 1", false, nx - 1),
        ("nx + 1", false, nx + 1),
        ("nx = 0", false, 0),
    ] {
        let r = (|| {
            let mut inst = bring(St::ContinuousTimeMode)?;
            let before = okv(&inst, inst.get_continuous_states(nx), "x")?;
            let mut x: Vec<f64> = before.iter().map(|v| v + 1e-3).collect();
            x.push(0.0);
            let p = if null { std::ptr::null() } else { x.as_ptr() };
            // SAFETY: x has nx + 1 >= m elements.
            let s = unsafe { inst.set_continuous_states_raw(p, m) };
            check_refusal("fmi2SetContinuousStates", s, &inst.take_logs())?;
            let after = okv(&inst, inst.get_continuous_states(nx), "x")?;
            if before != after {
                return Err("the refused call changed the states".into());
            }
            continue_from(&mut inst, St::ContinuousTimeMode)
        })();
        collect(&mut failures, format!("fmi2SetContinuousStates({what})"), r);
    }
    // NewDiscreteStates(NULL) in event mode.
    let r = (|| {
        let mut inst = bring(St::EventMode)?;
        // SAFETY: NULL is what is tested.
        let s = unsafe { inst.new_discrete_states_raw(std::ptr::null_mut()) };
        check_refusal("fmi2NewDiscreteStates", s, &inst.take_logs())?;
        continue_from(&mut inst, St::EventMode)
    })();
    collect(&mut failures, "fmi2NewDiscreteStates(NULL)".into(), r);
    // CompletedIntegratorStep with NULL out pointers.
    for (what, e_null, t_null) in [
        ("both NULL", true, true),
        ("enterEventMode NULL", true, false),
        ("terminateSimulation NULL", false, true),
    ] {
        let r = (|| {
            let mut inst = bring(St::ContinuousTimeMode)?;
            let (mut e, mut t): (fmi2Boolean, fmi2Boolean) = (7, 7);
            let pe = if e_null {
                std::ptr::null_mut()
            } else {
                &mut e as *mut _
            };
            let pt = if t_null {
                std::ptr::null_mut()
            } else {
                &mut t as *mut _
            };
            // SAFETY: NULL or valid out pointers.
            let s = unsafe { inst.completed_integrator_step_raw(FMI2_TRUE, pe, pt) };
            check_refusal("fmi2CompletedIntegratorStep", s, &inst.take_logs())?;
            continue_from(&mut inst, St::ContinuousTimeMode)
        })();
        collect(
            &mut failures,
            format!("fmi2CompletedIntegratorStep({what})"),
            r,
        );
    }
    let _ = ni;
    assert!(failures.is_empty(), "{failures}");
}

#[test]
fn misuse_null_component() {
    let f = load().functions();
    let n = std::ptr::null_mut();
    let mut buf = [0.0; 64];
    let mut info = fmi2EventInfo::default();
    let (mut e, mut t): (fmi2Boolean, fmi2Boolean) = (FMI2_FALSE, FMI2_FALSE);
    fn m<F>(o: Option<F>, name: &str) -> F {
        o.unwrap_or_else(|| panic!("the binary lacks fmi2{name}"))
    }
    // SAFETY: a NULL component with valid other arguments: the FMU must refuse.
    let got = unsafe {
        [
            (
                "fmi2EnterEventMode",
                m(f.fmi2EnterEventMode, "EnterEventMode")(n),
            ),
            (
                "fmi2NewDiscreteStates",
                m(f.fmi2NewDiscreteStates, "NewDiscreteStates")(n, &mut info),
            ),
            (
                "fmi2EnterContinuousTimeMode",
                m(f.fmi2EnterContinuousTimeMode, "EnterContinuousTimeMode")(n),
            ),
            (
                "fmi2CompletedIntegratorStep",
                m(f.fmi2CompletedIntegratorStep, "CompletedIntegratorStep")(n, 1, &mut e, &mut t),
            ),
            ("fmi2SetTime", m(f.fmi2SetTime, "SetTime")(n, 0.0)),
            (
                "fmi2SetContinuousStates",
                m(f.fmi2SetContinuousStates, "SetContinuousStates")(n, buf.as_ptr(), layout().nx),
            ),
            (
                "fmi2GetDerivatives",
                m(f.fmi2GetDerivatives, "GetDerivatives")(n, buf.as_mut_ptr(), layout().nx),
            ),
            (
                "fmi2GetEventIndicators",
                m(f.fmi2GetEventIndicators, "GetEventIndicators")(n, buf.as_mut_ptr(), layout().ni),
            ),
            (
                "fmi2GetContinuousStates",
                m(f.fmi2GetContinuousStates, "GetContinuousStates")(
                    n,
                    buf.as_mut_ptr(),
                    layout().nx,
                ),
            ),
            (
                "fmi2GetNominalsOfContinuousStates",
                m(f.fmi2GetNominalsOfContinuousStates, "GetNominals")(
                    n,
                    buf.as_mut_ptr(),
                    layout().nx,
                ),
            ),
        ]
    };
    let bad: Vec<_> = got
        .iter()
        .filter(|(_, s)| Status::from_raw(*s) != Status::Error)
        .collect();
    assert!(bad.is_empty(), "NULL component not refused: {bad:?}");
}

#[test]
fn misuse_non_finite_states_and_time() {
    let mut failures = String::new();
    let nx = layout().nx;
    let positions = [
        layout().state_index("y1"),
        layout().state_index("v2"),
        layout().state_index("X"),
        nx - 1,
    ];
    for &i in &positions {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let r = (|| {
                let mut inst = bring(St::ContinuousTimeMode)?;
                let before = okv(&inst, inst.get_continuous_states(nx), "x")?;
                let mut x = before.clone();
                x[i] = bad;
                let s = inst.set_continuous_states(&x);
                check_refusal("fmi2SetContinuousStates", s, &inst.take_logs())?;
                let after = okv(&inst, inst.get_continuous_states(nx), "x")?;
                if before
                    .iter()
                    .zip(&after)
                    .any(|(a, b)| a.to_bits() != b.to_bits())
                {
                    return Err("the refused call changed the states".into());
                }
                continue_from(&mut inst, St::ContinuousTimeMode)
            })();
            collect(
                &mut failures,
                format!("fmi2SetContinuousStates({} = {bad})", layout().states[i].0),
                r,
            );
        }
    }
    for state in [St::EventMode, St::ContinuousTimeMode] {
        for (what, t) in [
            ("NaN", f64::NAN),
            ("inf", f64::INFINITY),
            ("-inf", f64::NEG_INFINITY),
            ("before the start", -1.0),
        ] {
            let r = (|| {
                let mut inst = bring(state)?;
                let before = okv(&inst, inst.get_real(&[vr("time")]), "time")?[0];
                let s = inst.set_time(t);
                check_refusal("fmi2SetTime", s, &inst.take_logs())?;
                let after = okv(&inst, inst.get_real(&[vr("time")]), "time")?[0];
                if before.to_bits() != after.to_bits() {
                    return Err(format!("time changed {before} -> {after}"));
                }
                continue_from(&mut inst, state)
            })();
            collect(
                &mut failures,
                format!("fmi2SetTime({what}) in {state:?}"),
                r,
            );
        }
    }
    // A start other than 0: time before it is refused, time at it accepted.
    let r = (|| {
        let mut inst = instantiate_me("start5")?;
        let s = inst.setup_experiment(None, 5.0, None);
        ok(&inst, s, "setup at 5 s")?;
        let s = inst.enter_initialization_mode();
        ok(&inst, s, "enter")?;
        let s = inst.exit_initialization_mode();
        ok(&inst, s, "exit")?;
        to_continuous_time(&mut inst)?;
        check_refusal("fmi2SetTime", inst.set_time(4.5), &inst.take_logs())?;
        let s = inst.set_time(5.0);
        ok(&inst, s, "fmi2SetTime(start)")?;
        one_step(&mut inst)
    })();
    collect(
        &mut failures,
        "fmi2SetTime before a start time of 5 s".into(),
        r,
    );
    assert!(failures.is_empty(), "{failures}");
}

#[test]
fn misuse_event_iteration() {
    // The event-iteration misuses, explicitly (the state table covers them too):
    let mut failures = String::new();
    // EnterContinuousTimeMode from continuous time.
    let r = (|| {
        let mut inst = bring(St::ContinuousTimeMode)?;
        let s = inst.enter_continuous_time_mode();
        check_refusal("fmi2EnterContinuousTimeMode", s, &inst.take_logs())?;
        continue_from(&mut inst, St::ContinuousTimeMode)
    })();
    collect(
        &mut failures,
        "EnterContinuousTimeMode in continuous time".into(),
        r,
    );
    // NewDiscreteStates in continuous time, and after fmi2EnterContinuousTimeMode.
    let r = (|| {
        let mut inst = bring(St::ContinuousTimeMode)?;
        let s = inst.new_discrete_states().err().unwrap_or(Status::Ok);
        check_refusal("fmi2NewDiscreteStates", s, &inst.take_logs())?;
        // A proper event then works: EnterEventMode, NewDiscreteStates, EnterContinuousTimeMode.
        let s = inst.enter_event_mode();
        ok(&inst, s, "fmi2EnterEventMode")?;
        to_continuous_time(&mut inst)?;
        continue_from(&mut inst, St::ContinuousTimeMode)
    })();
    collect(
        &mut failures,
        "NewDiscreteStates in continuous time".into(),
        r,
    );
    // NewDiscreteStates in initialization mode (before ExitInitializationMode).
    let r = (|| {
        let mut inst = bring(St::InitializationMode)?;
        let s = inst.new_discrete_states().err().unwrap_or(Status::Ok);
        check_refusal("fmi2NewDiscreteStates", s, &inst.take_logs())?;
        continue_from(&mut inst, St::InitializationMode)
    })();
    collect(
        &mut failures,
        "NewDiscreteStates in initialization mode".into(),
        r,
    );
    // CompletedIntegratorStep and SetContinuousStates-then-step in event mode.
    let r = (|| {
        let mut inst = bring(St::EventMode)?;
        let s = inst
            .completed_integrator_step(true)
            .err()
            .unwrap_or(Status::Ok);
        check_refusal("fmi2CompletedIntegratorStep", s, &inst.take_logs())?;
        continue_from(&mut inst, St::EventMode)
    })();
    collect(
        &mut failures,
        "CompletedIntegratorStep in event mode".into(),
        r,
    );
    // DoStep in continuous time of an ME instance.
    let r = (|| {
        let mut inst = bring(St::ContinuousTimeMode)?;
        let s = inst.do_step(T_CT, 1e-3, true);
        check_refusal("fmi2DoStep", s, &inst.take_logs())?;
        continue_from(&mut inst, St::ContinuousTimeMode)
    })();
    collect(&mut failures, "DoStep on an ME instance".into(), r);
    assert!(failures.is_empty(), "{failures}");
}

/// (function, its result, the name of each value, its log).
type Check = (
    &'static str,
    Result<Vec<f64>, Status>,
    Vec<String>,
    Vec<fmi2_importer::LogRecord>,
);

/// No ME getter returns fmi2OK with a non-finite value: states that make the right-hand side
/// overflow (finite, but far beyond any physical value) give fmi2Error/fmi2Discard, or finite
/// values. X is kept (the road far away is another question).
#[test]
fn no_fmi2ok_with_a_non_finite_derivative_indicator_or_output() {
    let lay = layout();
    let nx = lay.nx;
    let outputs: Vec<(String, u32)> = model()
        .filter(|v| {
            v.base == Base::Real && matches!(v.causality, Causality::Output | Causality::Local)
        })
        .iter()
        .map(|v| (v.name.clone(), v.vr))
        .collect();
    let mut failures = String::new();
    let mut refused = 0;
    let mut n = 0;
    for c in ["soil", "rigid"] {
        let x0 = {
            let sim = MeSim::start("nf", &[contact(c)], 0.0, None, ME_H, Method::Rk4)
                .unwrap_or_else(|e| panic!("{e}"));
            sim.x.clone()
        };
        let mut cases: Vec<(String, Vec<f64>)> = Vec::new();
        let big = [1e150, 1e300, f64::MAX];
        for &b in &big {
            for (name, sign) in [
                ("y1", 1.0),
                ("y2", -1.0),
                ("v1", 1.0),
                ("v2", -1.0),
                ("y1", -1.0),
            ] {
                let mut x = x0.clone();
                x[lay.state_index(name)] = sign * b;
                cases.push((format!("{name} = {:e}", sign * b), x));
            }
            let mut x = x0.clone();
            for (name, _) in &lay.states {
                if name != "X" {
                    x[lay.state_index(name)] = b;
                }
            }
            cases.push((format!("every state but X = {b:e}"), x));
        }
        for (what, x) in cases {
            n += 1;
            let r = (|| {
                let mut inst = {
                    let mut s = MeSim::start("nf", &[contact(c)], 0.0, None, ME_H, Method::Rk4)?;
                    s.advance_to(T_CT)?;
                    s.master.inst
                };
                let s = inst.set_continuous_states(&x);
                let _ = inst.take_logs();
                if s != Status::Ok {
                    refused += 1;
                    return Ok(());
                }
                let out_vrs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
                let mut checks: Vec<Check> = Vec::new();
                // Each getter's log is taken right after it (a refusal must log its own line).
                let r = inst.get_derivatives(nx);
                let logs = inst.take_logs();
                checks.push((
                    "fmi2GetDerivatives",
                    r,
                    lay.derivatives.iter().map(|d| d.0.clone()).collect(),
                    logs,
                ));
                let r = inst.get_event_indicators(lay.ni);
                let logs = inst.take_logs();
                checks.push((
                    "fmi2GetEventIndicators",
                    r,
                    (0..lay.ni).map(|i| format!("indicator {i}")).collect(),
                    logs,
                ));
                let r = inst.get_real(&out_vrs);
                let logs = inst.take_logs();
                checks.push((
                    "fmi2GetReal",
                    r,
                    outputs.iter().map(|o| o.0.clone()).collect(),
                    logs,
                ));
                for (func, res, names, logs) in checks {
                    match res {
                        Ok(v) => {
                            if let Some(i) = v.iter().position(|y| !y.is_finite()) {
                                return Err(format!(
                                    "{func} returned fmi2OK with {} = {}",
                                    names[i], v[i]
                                ));
                            }
                        }
                        Err(Status::Error | Status::Discard) => {
                            refused += 1;
                            if errors(&logs).is_empty()
                                && !logs.iter().any(|r| r.status == Status::Discard)
                            {
                                return Err(format!("{func} refused without a log line"));
                            }
                        }
                        Err(s) => return Err(format!("{func} returned {s}")),
                    }
                }
                let r = inst.completed_integrator_step(true);
                if let Err(s) = r
                    && !matches!(s, Status::Error | Status::Discard)
                {
                    return Err(format!("fmi2CompletedIntegratorStep returned {s}"));
                }
                // The instance survives: reset and run.
                let s = inst.reset();
                ok(&inst, s, "fmi2Reset")?;
                continue_from(&mut inst, St::Instantiated)
            })();
            collect(&mut failures, format!("{c}: {what}"), r);
        }
    }
    println!("non-finite guarantee: {n} extreme state vectors, {refused} refusals");
    assert!(failures.is_empty(), "{failures}");
}

/// After a refused fmi2ExitInitializationMode (an error the instance cannot continue from),
/// every ME function returns fmi2OK or fmi2Error with a log line, nothing crashes, and
/// fmi2Reset gives a working instance.
#[test]
fn after_an_error_every_me_function_is_survived() {
    let mut failures = String::new();
    for func in ME_FUNCTIONS
        .iter()
        .chain(COMMON_FUNCTIONS.iter().filter(|f| **f != "fmi2Reset"))
    {
        let r = (|| {
            let mut inst = instantiate_me("after_error")?;
            let s = set(&mut inst, "contact_model", contact("soil_hysteretic").1);
            ok(&inst, s, "set")?;
            let s = inst.setup_experiment(None, 0.0, None);
            ok(&inst, s, "setup")?;
            let s = inst.enter_initialization_mode();
            ok(&inst, s, "enter")?;
            if inst.exit_initialization_mode() != Status::Error {
                return Err("soil_hysteretic was not refused".into());
            }
            let _ = inst.take_logs();
            let s = valid_call(func, St::EventMode)(&mut inst);
            let logs = inst.take_logs();
            match s {
                Status::Ok => {}
                Status::Error => {
                    if errors(&logs).is_empty() {
                        return Err("fmi2Error without a log line".into());
                    }
                }
                other => return Err(format!("returned {other}")),
            }
            let s = inst.reset();
            ok(&inst, s, "fmi2Reset")?;
            continue_from(&mut inst, St::Instantiated)
        })();
        collect(&mut failures, format!("{func} after the error"), r);
    }
    assert!(failures.is_empty(), "{failures}");
}
