//! Input derivatives in Co-Simulation through the C API: a master loop of the
//! test's own feeds a bump road through `q_ext` at 1 ms communication steps, held or with its
//! first derivative (`fmi2SetRealInputDerivatives`), and measures both against a reference at
//! 1 us steps; plus the rules of the function (which variables, orders, values, states).

mod common;

use common::model::vr;
use common::run::{Inst, Value, enum_value, initialized, instantiate};
use fmi2_importer::Status;

/// A 50 mm high, 0.5 m long half-sine bump 0.5 m down the road: height m at distance `x` m.
fn bump(x: f64) -> f64 {
    let (x0, len, height) = (0.5, 0.5, 0.05);
    if (x0..x0 + len).contains(&x) {
        height * lunar_rover::math::sin(std::f64::consts::PI * (x - x0) / len)
    } else {
        0.0
    }
}

/// The quarter car on the external road, internal steps of at most 0.1 ms (so that what is
/// measured is the input's error over a communication step, not the scheme's).
fn on_external_road(name: &str) -> Inst {
    initialized(
        name,
        &[
            (
                "road_method",
                Value::Int(enum_value("road_method", "external")),
            ),
            ("h_max", Value::Real(1e-4)),
        ],
    )
}

/// y1 at every 1 ms over 1 s at the default 10 km/h, the bump fed at steps of `h` s: held, or
/// with the slope of the interval to the next point as q_ext's first derivative (what a master
/// that interpolates a sampled input linearly passes).
fn run(h: f64, with_derivative: bool) -> Vec<f64> {
    let mut inst = on_external_road(&format!("bump_{h}_{with_derivative}"));
    let v = inst.get_real(&[vr("v")]).expect("v")[0];
    let (q_ext, y1) = (vr("q_ext"), vr("y1"));
    let n = (1.0 / h).round() as usize;
    let every = (1e-3 / h).round() as usize;
    let mut out = vec![inst.get_real(&[y1]).expect("y1")[0]];
    for i in 0..n {
        let t = i as f64 * h;
        let q = bump(v * t);
        assert_eq!(inst.set_real(&[q_ext], &[q]), Status::Ok);
        if with_derivative {
            let slope = (bump(v * (t + h)) - q) / h;
            let s = inst.set_real_input_derivatives(&[q_ext], &[1], &[slope]);
            assert_eq!(s, Status::Ok, "{:?}", inst.take_logs());
        }
        let s = inst.do_step(t, h, true);
        assert_eq!(s, Status::Ok, "{:?}", inst.take_logs());
        if (i + 1) % every == 0 {
            out.push(inst.get_real(&[y1]).expect("y1")[0]);
        }
    }
    out
}

#[test]
fn first_order_input_derivatives_cut_the_held_input_error_tenfold() {
    let reference = run(1e-6, false);
    let p2p = reference.iter().cloned().fold(f64::MIN, f64::max)
        - reference.iter().cloned().fold(f64::MAX, f64::min);
    let error = |r: &[f64]| {
        r.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / p2p
    };
    let held = error(&run(1e-3, false));
    let ramped = error(&run(1e-3, true));
    println!(
        "bump road at 1 ms communication steps, max |y1 - reference| / peak-to-peak: held {held:.2e}, with q_ext' {ramped:.2e} ({:.0}x)",
        held / ramped
    );
    assert!(
        held > 1e-3,
        "held error {held:e}: too small to measure a gain"
    );
    assert!(
        ramped * 10.0 <= held,
        "held {held:e}, with derivative {ramped:e}"
    );
}

#[test]
fn the_derivatives_hold_for_one_step_and_a_new_value_resets_them() {
    let mut inst = on_external_road("one_step");
    let (q_ext, q) = (vr("q_ext"), vr("q"));
    assert_eq!(
        inst.set_real_input_derivatives(&[q_ext], &[1], &[0.5]),
        Status::Ok
    );
    assert_eq!(inst.do_step(0.0, 0.01, true), Status::Ok);
    // The road rose by 0.5 m/s * 10 ms, and the input is held there afterwards.
    let after = inst.get_real(&[q, q_ext]).expect("q");
    assert!((after[0] - 0.005).abs() < 1e-15, "{after:?}");
    assert_eq!(after[0], after[1]);
    assert_eq!(inst.do_step(0.01, 0.01, true), Status::Ok);
    assert_eq!(inst.get_real(&[q]).expect("q")[0], after[0]);
    // A value set after the derivative cancels it.
    assert_eq!(
        inst.set_real_input_derivatives(&[q_ext], &[1], &[1.0]),
        Status::Ok
    );
    assert_eq!(inst.set_real(&[q_ext], &[0.0]), Status::Ok);
    assert_eq!(inst.do_step(0.02, 0.01, true), Status::Ok);
    assert_eq!(inst.get_real(&[q]).expect("q")[0], 0.0);
}

#[test]
fn every_continuous_input_takes_first_and_second_derivatives() {
    let mut inst = initialized("all_inputs", &[]);
    let names = ["v", "q_ext", "F_ext", "s"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let before = inst.get_real(&vrs).expect("inputs");
    for order in [1, 2] {
        let s = inst.set_real_input_derivatives(&vrs, &[order; 4], &[0.1, 0.0, 10.0, 0.01]);
        assert_eq!(s, Status::Ok, "order {order}: {:?}", inst.take_logs());
    }
    assert_eq!(inst.do_step(0.0, 0.1, true), Status::Ok);
    let after = inst.get_real(&vrs).expect("inputs");
    // u(0.1) = u + u'*0.1 + u''*0.01/2 with u' = u'' = the values set.
    for (k, name) in names.iter().enumerate() {
        let d = [0.1, 0.0, 10.0, 0.01][k];
        let expected = before[k] + d * 0.1 + 0.5 * d * 0.01;
        assert!(
            (after[k] - expected).abs() <= 1e-12 * (1.0 + expected.abs()),
            "{name}: {} vs {expected}",
            after[k]
        );
    }
}

#[test]
fn invalid_derivatives_are_refused_with_a_message() {
    let mut inst = initialized("invalid", &[]);
    let cases: Vec<(Vec<u32>, i32, f64, &str)> = vec![
        (vec![vr("y1")], 1, 1.0, "not a continuous Real input"),
        (vec![vr("k")], 1, 1.0, "not a continuous Real input"),
        (vec![vr("q_ext")], 0, 1.0, "order 0"),
        (vec![vr("q_ext")], -1, 1.0, "order -1"),
        (vec![vr("q_ext")], 3, 1.0, "1 ..= 2"),
        (vec![vr("q_ext")], 1, f64::NAN, "not a finite number"),
        (vec![vr("q_ext")], 1, f64::INFINITY, "not a finite number"),
        (vec![9999], 1, 1.0, "unknown Real value reference 9999"),
    ];
    for (vrs, order, value, message) in cases {
        let s = inst.set_real_input_derivatives(&vrs, &[order], &[value]);
        let logs = inst.take_logs();
        assert_eq!(s, Status::Error, "{vrs:?} order {order} value {value}");
        assert!(
            logs.iter().any(|r| r.message.contains(message)),
            "{message}: {logs:?}"
        );
    }
    // A speed that would fall below 0 within the step: the step is discarded, the instance
    // stays at its communication point.
    assert_eq!(
        inst.set_real_input_derivatives(&[vr("v")], &[1], &[-1000.0]),
        Status::Ok
    );
    let s = inst.do_step(0.0, 0.01, true);
    let logs = inst.take_logs();
    assert_eq!(s, Status::Discard, "{logs:?}");
    assert!(logs.iter().any(|r| r.message.contains("v =")), "{logs:?}");
    assert_eq!(inst.get_real(&[vr("time")]).expect("time")[0], 0.0);
}

#[test]
fn input_derivatives_are_part_of_the_fmu_state() {
    let mut a = on_external_road("state_a");
    let q_ext = vr("q_ext");
    assert_eq!(
        a.set_real_input_derivatives(&[q_ext], &[1], &[0.3]),
        Status::Ok
    );
    let state = a.get_fmu_state().expect("state");
    let bytes = a.serialize_fmu_state(&state).expect("serialises");
    assert_eq!(a.free_fmu_state(state), Status::Ok);
    let mut b = instantiate("state_b");
    let restored = b.deserialize_fmu_state(&bytes).expect("deserialises");
    assert_eq!(
        b.set_fmu_state(&restored),
        Status::Ok,
        "{:?}",
        b.take_logs()
    );
    assert_eq!(b.free_fmu_state(restored), Status::Ok);
    for inst in [&mut a, &mut b] {
        assert_eq!(inst.do_step(0.0, 0.01, true), Status::Ok);
    }
    let qa = a.get_real(&[vr("q"), vr("y2")]).expect("a");
    let qb = b.get_real(&[vr("q"), vr("y2")]).expect("b");
    assert_eq!(qa, qb);
    assert!((qa[0] - 0.003).abs() < 1e-15, "{qa:?}");
}
