//! Unit tests of the run under an external solver: a small solver of the tests' own (classical
//! RK4 at a fixed step, event location by bisection on the indicators' signs) against the
//! model's own stepping.

use super::*;
use crate::codec::{ByteReader, ByteWriter};
use crate::dynamics::NS;
use crate::params::{ContactModel, Params, RoadMethod};
use crate::terramechanics::LoadLaw;

/// Sets time `t` and state `x` and evaluates.
fn eval(sim: &mut QuarterCarRun, t: f64, x: &State) -> (State, [f64; N_EVENT_INDICATORS]) {
    sim.set_time_continuous(t);
    sim.set_state_continuous(x).expect("finite state");
    sim.refresh_continuous();
    (sim.derivatives_now(), sim.event_indicators_now())
}

/// One classical RK4 step of `h` s from (`t`, `x`).
fn rk4(sim: &mut QuarterCarRun, t: f64, x: &State, h: f64) -> State {
    rk4_with(sim, t, x, h, |sim, t, x| eval(sim, t, x).0)
}

/// [`rk4`] with the derivatives from `f` (which may set inputs at the stage time first).
fn rk4_with(
    sim: &mut QuarterCarRun,
    t: f64,
    x: &State,
    h: f64,
    f: impl Fn(&mut QuarterCarRun, f64, &State) -> State,
) -> State {
    let add = |x: &State, k: &State, f: f64| {
        let mut y = *x;
        for i in 0..NS {
            y[i] += f * k[i];
        }
        y
    };
    let k1 = f(sim, t, x);
    let k2 = f(sim, t + 0.5 * h, &add(x, &k1, 0.5 * h));
    let k3 = f(sim, t + 0.5 * h, &add(x, &k2, 0.5 * h));
    let k4 = f(sim, t + h, &add(x, &k3, h));
    let mut y = *x;
    for i in 0..NS {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    y
}

/// A Model Exchange master of the tests' own: RK4 steps of at most `h` s to `t_end`, each
/// step that changes the sign of an indicator cut back by bisection to the first change (to
/// 1e-12 s), then the event update there. Returns y1 at every `every` s and the number of
/// contact events (touchdowns and lift-offs).
fn solve(sim: &mut QuarterCarRun, t_end: f64, h: f64, every: f64) -> (Vec<f64>, usize) {
    let mut t = sim.time();
    let mut x = *sim.state();
    let (_, mut z) = eval(sim, t, &x);
    let mut samples = vec![x[dynamics::Y1]];
    let mut next_sample = t + every;
    let mut contact_events = 0;
    let changed = |a: &[f64; N_EVENT_INDICATORS], b: &[f64; N_EVENT_INDICATORS]| {
        (0..N_EVENT_INDICATORS).find(|&i| (a[i] > 0.0) != (b[i] > 0.0))
    };
    while t < t_end - 1e-12 {
        let step = h.min(t_end - t).min(next_sample - t);
        let y = rk4(sim, t, &x, step);
        let (_, zy) = eval(sim, t + step, &y);
        let (t_new, x_new, z_new) = match changed(&z, &zy) {
            None => (t + step, y, zy),
            Some(_) => {
                // Bisect the step for the first sign change.
                let (mut lo, mut hi) = (0.0, step);
                while hi - lo > 1e-12 {
                    let mid = 0.5 * (lo + hi);
                    let ym = rk4(sim, t, &x, mid);
                    let (_, zm) = eval(sim, t + mid, &ym);
                    if changed(&z, &zm).is_some() {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let ye = rk4(sim, t, &x, hi);
                let (_, ze) = eval(sim, t + hi, &ye);
                if changed(&z, &ze) == Some(0) {
                    contact_events += 1;
                }
                sim.event_update();
                let (_, ze) = eval(sim, t + hi, &ye);
                (t + hi, ye, ze)
            }
        };
        t = t_new;
        x = x_new;
        z = z_new;
        eval(sim, t, &x);
        sim.completed_integrator_step();
        if (t - next_sample).abs() < 1e-9 {
            samples.push(x[dynamics::Y1]);
            next_sample += every;
        }
    }
    (samples, contact_events)
}

/// y1 every `every` s to `t_end` of the model's own stepping, and its contact events (sign
/// changes of the sinkage at the sample points: a lower bound).
fn own(params: &Params, t_end: f64, every: f64) -> Vec<f64> {
    let mut sim =
        QuarterCarRun::new(&params.quarter_car().expect("valid parameters")).expect("start");
    let mut out = vec![sim.state()[dynamics::Y1]];
    let n = (t_end / every).round() as usize;
    for i in 0..n {
        sim.advance(i as f64 * every, every).expect("step");
        out.push(sim.state()[dynamics::Y1]);
    }
    out
}

fn peak_to_peak(v: &[f64]) -> f64 {
    let max = v.iter().cloned().fold(f64::MIN, f64::max);
    let min = v.iter().cloned().fold(f64::MAX, f64::min);
    max - min
}

#[test]
fn derivatives_are_the_right_hand_side_of_the_stepper() {
    let mut sim = QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
        .expect("start");
    sim.advance(0.0, 0.3).expect("step");
    sim.enter_continuous_time()
        .expect("soil runs in continuous time");
    let x = *sim.state();
    let t = sim.time();
    let (dx, z) = eval(&mut sim, t, &x);
    let mut reference = [0.0; NS];
    let instant = dynamics::derivatives(t, &x, &mut environment!(sim), &mut reference);
    assert_eq!(dx.map(f64::to_bits), reference.map(f64::to_bits));
    assert_eq!(z[0], instant.contact.sinkage);
    // No soil damping by default: indicator 1 is the constant 1; the AR(1) road has nodes.
    assert_eq!(z[1], 1.0);
    assert!(z[2] > 0.0 && z[2] <= Params::default().dx_road, "{}", z[2]);
}

#[test]
fn an_external_solver_follows_the_model_s_own_stepping_with_flights() {
    // Class E at 10 km/h (the defaults): the wheel flies many times in 3 s.
    for (contact, law) in [
        (ContactModel::Soil, LoadLaw::Paper),
        (ContactModel::Soil, LoadLaw::WongReece),
        (ContactModel::Rigid, LoadLaw::Paper),
    ] {
        let p = Params {
            contact_model: contact,
            load_law: law,
            h_max: 1e-4,
            ..Params::default()
        };
        let reference = own(&p, 3.0, 1e-3);
        let mut sim =
            QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
        sim.enter_continuous_time().expect("continuous time");
        let h = if contact == ContactModel::Rigid {
            2e-5
        } else {
            1e-4
        };
        let (me, events) = solve(&mut sim, 3.0, h, 1e-3);
        assert_eq!(me.len(), reference.len());
        let err = me
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let p2p = peak_to_peak(&reference);
        eprintln!(
            "{contact:?} {law:?}: max |y1 error| {err:.3e} m of peak-to-peak {p2p:.4} m, {events} contact events"
        );
        assert!(
            err < 1e-4 * p2p,
            "{contact:?} {law:?}: max |y1 error| {err:e} m vs peak-to-peak {p2p} m"
        );
        assert!(events >= 4, "{contact:?}: {events} contact events");
        // The metrics integrate as states: the airborne time is the states' own.
        let air = sim.state()[dynamics::I_AIR];
        assert!(air > 0.05 && air < 3.0, "{contact:?}: airborne {air} s");
    }
}

#[test]
fn models_that_cannot_run_under_an_external_solver_say_why() {
    let hyst = Params {
        contact_model: ContactModel::SoilHysteretic,
        ..Params::default()
    };
    let e = QuarterCarRun::check_continuous_time(&hyst.quarter_car().expect("valid parameters"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("soil_hysteretic") && e.contains("path-dependent"),
        "{e}"
    );
    let tf = Params {
        road_method: RoadMethod::TimeFilter,
        ..Params::default()
    };
    let e = QuarterCarRun::check_continuous_time(&tf.quarter_car().expect("valid parameters"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("time_filter") && e.contains("white noise"),
        "{e}"
    );
    let mut sim =
        QuarterCarRun::new(&hyst.quarter_car().expect("valid parameters")).expect("start");
    assert!(sim.enter_continuous_time().is_err());
    assert!(sim.continuous_time().is_none());
}

#[test]
fn road_node_events_move_the_discrete_state_ahead() {
    let p = Params::default();
    let mut sim = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    sim.enter_continuous_time().expect("continuous time");
    let first = sim.continuous_time().expect("on").next_breakpoint;
    assert!((first - p.dx_road).abs() < 1e-12, "{first}");
    // A state exactly on the node, and one a rounding error short of it: both move on.
    for short in [0.0, 1e-12] {
        let mut x = *sim.state();
        let node = sim.continuous_time().expect("on").next_breakpoint;
        x[dynamics::X] = node - short;
        sim.set_state_continuous(&x).expect("finite");
        sim.event_update();
        let next = sim.continuous_time().expect("on").next_breakpoint;
        assert!((next - node - p.dx_road).abs() < 1e-12, "{node} -> {next}");
        assert!(sim.event_indicators_now()[2] > 0.0);
    }
    // Away from a node nothing changes.
    let before = *sim.continuous_time().expect("on");
    sim.event_update();
    assert_eq!(*sim.continuous_time().expect("on"), before);
}

#[test]
fn a_continuous_time_run_saves_and_restores_exactly() {
    let p = Params::default();
    let mut sim = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    sim.enter_continuous_time().expect("continuous time");
    solve(&mut sim, 0.4, 1e-4, 1e-3);
    let mut w = ByteWriter::new();
    sim.save(&mut w);
    let mut fresh = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    fresh
        .restore(&mut ByteReader::new(&w.buf))
        .expect("restores");
    assert_eq!(fresh.continuous_time(), sim.continuous_time());
    assert_eq!(
        fresh.state().map(f64::to_bits),
        sim.state().map(f64::to_bits)
    );
    assert_eq!(fresh.outputs().bits(), sim.outputs().bits());
    // Both continue identically.
    let (a, _) = solve(&mut sim, 0.6, 1e-4, 1e-3);
    let (b, _) = solve(&mut fresh, 0.6, 1e-4, 1e-3);
    assert_eq!(
        a.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    // A state whose X is far past the node waited on (a solver's trial, a master that handles
    // no event) restores.
    let mut ahead = sim.clone();
    let mut x = *ahead.state();
    x[dynamics::X] += 0.05;
    ahead.set_state_continuous(&x).expect("reachable");
    let mut w = ByteWriter::new();
    ahead.save(&mut w);
    let mut target =
        QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    target
        .restore(&mut ByteReader::new(&w.buf))
        .expect("a state past its node restores");
    // A node ahead that is no node of the road is refused.
    let mut bad = sim.clone();
    if let Some(ct) = &mut bad.continuous {
        ct.next_breakpoint += 0.3 * p.dx_road;
    }
    let mut w = ByteWriter::new();
    bad.save(&mut w);
    let mut target =
        QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    let e = target.restore(&mut ByteReader::new(&w.buf)).unwrap_err();
    assert!(e.contains("next road node"), "{e}");
}

#[test]
fn a_position_the_run_cannot_reach_is_refused() {
    let mut sim = QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
        .expect("start");
    sim.enter_continuous_time().expect("continuous time");
    let mut x = *sim.state();
    x[dynamics::X] = 1e12;
    let e = sim.set_state_continuous(&x).unwrap_err().to_string();
    assert!(e.contains("X = 1e12 m") && e.contains("allowed"), "{e}");
    assert_eq!(sim.state()[dynamics::X], 0.0);
    x[dynamics::X] = -150.0;
    assert!(sim.set_state_continuous(&x).is_err());
    // 10 s later the wheel may be up to 300 m (+ the margin) down the road.
    sim.set_time_continuous(10.0);
    x[dynamics::X] = 350.0;
    sim.set_state_continuous(&x).expect("reachable");
}

#[test]
fn under_an_external_solver_a_road_input_is_not_held() {
    // The half-sine bump of the input-derivative tests through q_ext, which an external
    // solver's master sets at every evaluation: no held-input error. Reference: the model's
    // own stepping with the input set every 1 us.
    let bump = |x: f64| {
        if (0.5..1.0).contains(&x) {
            0.05 * (std::f64::consts::PI * (x - 0.5) / 0.5).sin()
        } else {
            0.0
        }
    };
    let p = Params {
        road_method: RoadMethod::External,
        h_max: 1e-4,
        ..Params::default()
    };
    let mut own = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    let v = own.inputs().v;
    let mut reference = vec![];
    for i in 0..1_000_000 {
        let t = i as f64 * 1e-6;
        let mut u = *own.inputs();
        u.q_ext = bump(v * t);
        own.set_inputs(u).expect("input");
        own.advance(t, 1e-6).expect("step");
        if (i + 1) % 1000 == 0 {
            reference.push(own.state()[dynamics::Y1]);
        }
    }
    let mut sim = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    sim.enter_continuous_time().expect("continuous time");
    let mut x = *sim.state();
    let mut me = vec![];
    let h = 1e-4;
    let eval_at = |sim: &mut QuarterCarRun, t: f64, x: &State| {
        let mut u = *sim.inputs();
        u.q_ext = bump(v * t);
        sim.set_inputs(u).expect("input");
        eval(sim, t, x).0
    };
    for i in 0..10_000 {
        x = rk4_with(&mut sim, i as f64 * h, &x, h, eval_at);
        if (i + 1) % 10 == 0 {
            me.push(x[dynamics::Y1]);
        }
    }
    let err = me
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let p2p = peak_to_peak(&reference);
    eprintln!(
        "bump through q_ext under an external solver: max |y1 error| {:.2e} of peak-to-peak",
        err / p2p
    );
    // The held input at 1 ms communication steps is 2.1e-3 of peak-to-peak (see
    // input_derivatives.rs): a hundredth of that.
    assert!(err < 2e-5 * p2p, "{err:e} of {p2p}");
}
