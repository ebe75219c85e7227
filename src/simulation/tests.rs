//! Unit tests of the simulation that read its private state (the step control, the flight
//! step, the schemes, the saved state); a sibling file, as they outweigh most of its modules.

use super::*;
use crate::codec::{ByteReader, ByteWriter};
use crate::params::{ContactModel, Params};

/// a1 every 1 ms over `duration` s of the default scenario with `params`.
fn a1_series(params: &Params, duration: f64) -> Vec<f64> {
    let mut sim = QuarterCarRun::new(&params.quarter_car().expect("valid parameters"))
        .expect("valid scenario");
    let n = (duration / 1e-3).round() as usize;
    (0..n)
        .map(|i| {
            sim.advance(i as f64 * 1e-3, 1e-3).expect("step");
            sim.now.instant.a1
        })
        .collect()
}

/// RMS of `a - b` relative to the RMS of `b`.
fn relative_rms_error(a: &[f64], b: &[f64]) -> f64 {
    let e: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let r: f64 = b.iter().map(|y| y * y).sum();
    (e / r).sqrt()
}

/// Relative RMS errors of a1 over `duration` s at `h_max` and at `h_max/2` of `p`, against
/// a run at `h_max/16`.
fn errors_at_h_and_half(p: &Params, duration: f64) -> (f64, f64) {
    let run = |h: f64| {
        a1_series(
            &Params {
                h_max: h,
                ..p.clone()
            },
            duration,
        )
    };
    let r = run(p.h_max / 16.0);
    (
        relative_rms_error(&run(p.h_max), &r),
        relative_rms_error(&run(p.h_max / 2.0), &r),
    )
}

#[test]
fn default_step_meets_the_accuracy_target() {
    // The accuracy target: soil, paper law, class E at 10 km/h: RMS error of a1 below 1e-5 of its RMS
    // against a converged run (here h_max/16) at the default h_max.
    let p = Params::default();
    assert_eq!(p.h_max, 1e-3);
    let fine = Params {
        h_max: p.h_max / 16.0,
        ..p.clone()
    };
    let a = a1_series(&p, 4.0);
    let r = a1_series(&fine, 4.0);
    let err = relative_rms_error(&a, &r);
    assert!(err < 1e-5, "relative RMS error of a1 {err}");
    // The error must also shrink with the step.
    let half = Params {
        h_max: p.h_max / 2.0,
        ..p.clone()
    };
    let err_half = relative_rms_error(&a1_series(&half, 4.0), &r);
    assert!(err_half < err, "{err_half} vs {err}");
}

#[test]
fn point_soil_error_falls_faster_than_h_cubed() {
    // The graded contact steps restore the scheme's order at touchdown and lift-off, where
    // the force's singular derivatives would leave an error falling as h^2.5.
    let (e1, e2) = errors_at_h_and_half(&Params::default(), 20.0);
    assert!(e1 < 5e-6, "{e1}");
    assert!(e2 < e1 / 8.0, "{e2} vs {e1}");
}

#[test]
fn distance_travelled_does_not_depend_on_the_internal_step() {
    // X comes from the start of each communication step, not from a sum over internal
    // steps: the same bits at every communication point whatever h_max.
    let p = Params::default();
    let fine = Params {
        h_max: p.h_max / 8.0,
        ..p.clone()
    };
    let mut a = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).unwrap();
    let mut b = QuarterCarRun::new(&fine.quarter_car().expect("valid parameters")).unwrap();
    for i in 0..3000 {
        let t = i as f64 * 1e-3;
        a.advance(t, 1e-3).unwrap();
        b.advance(t, 1e-3).unwrap();
        assert_eq!(a.state()[dynamics::X], b.state()[dynamics::X], "at {t}");
    }
    let v = Inputs::default().v;
    assert!((a.state()[dynamics::X] - 3.0 * v).abs() < 1e-12);
}

#[test]
fn a_wheel_started_at_x0_rolls_the_road_from_there() {
    // A rear wheel 2.5 m behind the front one (X0 = -2.5 m), on the same road: where the front
    // wheel was at the start, the rear one is after 2.5/v s, and the road under each is the
    // road at its own X; every contact model, the settled start included.
    let v = 2.5;
    for cm in ContactModel::ALL {
        let front = Params {
            contact_model: cm,
            ..Params::default()
        };
        let rear = Params {
            x0: -2.5,
            ..front.clone()
        };
        let inputs = Inputs {
            v,
            ..Inputs::default()
        };
        let mut a =
            QuarterCarRun::start(&front.quarter_car().expect("valid parameters"), inputs, 0.0)
                .expect("front");
        let mut b =
            QuarterCarRun::start(&rear.quarter_car().expect("valid parameters"), inputs, 0.0)
                .expect("rear");
        assert_eq!(b.state()[dynamics::X], -2.5);
        let q_front_start = a.outputs().dynamic.q;
        let mut saved = ByteWriter::new();
        for i in 0..1000 {
            if i == 400 {
                b.save(&mut saved);
            }
            let t = i as f64 * 1e-3;
            a.advance(t, 1e-3).expect("front step");
            b.advance(t, 1e-3).expect("rear step");
        }
        let (xa, xb) = (a.state()[dynamics::X], b.state()[dynamics::X]);
        assert!((xa - xb - 2.5).abs() < 1e-12, "{cm:?}: {xa} vs {xb}");
        // The rear wheel is now where the front one started.
        assert!(xb.abs() < 1e-12, "{cm:?}: {xb}");
        let q_rear_now = b.outputs().dynamic.q;
        assert!(
            (q_rear_now - q_front_start).abs() < 1e-9,
            "{cm:?}: rear {q_rear_now} vs front at start {q_front_start}"
        );
        // A saved run of the rear wheel restores (its position is within reach of X0), and
        // one whose X0 is forged away from its position does not.
        // (At 0.4 s the rear wheel is at X = -1.5 m.)
        let mut c =
            QuarterCarRun::start(&rear.quarter_car().expect("valid parameters"), inputs, 0.0)
                .expect("rear again");
        c.restore(&mut ByteReader::new(&saved.buf))
            .expect("restores");
        let mut d =
            QuarterCarRun::start(&front.quarter_car().expect("valid parameters"), inputs, 0.0)
                .expect("front again");
        let e = d.restore(&mut ByteReader::new(&saved.buf)).unwrap_err();
        assert!(e.contains("and X0 = 0 m"), "{cm:?}: {e}");
    }
}

#[test]
fn exact_flight_steps_agree_with_the_general_step() {
    // The same scenario with the flight propagator switched off: flights integrated by the
    // ETDRK4 stages. The two differ by the (tiny) truncation error of the latter.
    for cm in [ContactModel::Soil, ContactModel::Rigid] {
        let p = Params {
            contact_model: cm,
            ..Params::default()
        };
        let mut with = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).unwrap();
        let mut without = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).unwrap();
        assert!(with.flight.is_some());
        without.flight = None;
        let (mut e, mut r, mut airborne) = (0.0, 0.0, 0);
        for i in 0..3000 {
            let t = i as f64 * 1e-3;
            with.advance(t, 1e-3).unwrap();
            without.advance(t, 1e-3).unwrap();
            let (x, y) = (with.now.instant.a1, without.now.instant.a1);
            e += (x - y) * (x - y);
            r += y * y;
            airborne += usize::from(!with.now.instant.contact.in_contact());
        }
        assert!(airborne > 300, "{cm:?}: {airborne} airborne samples");
        let rel = (e / r).sqrt();
        assert!(rel < 1e-6, "{cm:?}: {rel}");
    }
}

#[test]
fn hysteretic_soil_converges_at_second_order() {
    let p = Params {
        contact_model: ContactModel::SoilHysteretic,
        ..Params::default()
    };
    let (e1, e2) = errors_at_h_and_half(&p, 2.0);
    assert!(e1 < 2e-3, "{e1}");
    assert!(e2 < 0.5 * e1, "{e2} vs {e1}");
}

#[test]
fn set_suspension_refreshes_the_stepping_schemes() {
    let mut sim = QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
        .expect("start");
    sim.set_suspension(8000.0, 3000.0)
        .expect("valid suspension");
    let fresh = {
        let p = Params {
            k: 8000.0,
            c: 3000.0,
            ..Params::default()
        };
        QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start")
    };
    let lambda = dynamics::damper_rate(&fresh.coef);
    assert_eq!(sim.modes.lambda, lambda);
    assert_eq!(sim.modes.mu1, fresh.modes.mu1);
    assert_eq!(sim.etd.fixed, fresh.etd.fixed);
    assert_eq!(sim.etd.lambda, lambda);
    assert_eq!(sim.etd.fixed[0].lambda, lambda);
    assert_eq!(sim.etd.fixed[1].h, 0.5 * sim.grid.h);
}

#[test]
fn a_restored_state_continues_bit_for_bit_and_one_of_another_grid_is_refused() {
    // The grid position kept between calls of advance must follow a restored time.
    let p = Params::default();
    let mut a = QuarterCarRun::start(
        &p.quarter_car().expect("valid parameters"),
        Inputs::default(),
        1.75e-3,
    )
    .expect("start a");
    let mut b = QuarterCarRun::start(
        &p.quarter_car().expect("valid parameters"),
        Inputs::default(),
        1.75e-3,
    )
    .expect("start b");
    let mut t = 1.75e-3;
    for _ in 0..40 {
        a.advance(t, 0.7e-3).expect("a");
        t += 0.7e-3;
    }
    // b is elsewhere on the same grid.
    b.advance(1.75e-3, 0.0173).expect("b");
    let mut w = ByteWriter::new();
    a.save(&mut w);
    b.restore(&mut ByteReader::new(&w.buf)).expect("restore");
    assert_eq!(b.time(), a.time());
    for _ in 0..30 {
        a.advance(t, 0.7e-3).expect("a");
        b.advance(t, 0.7e-3).expect("b");
        t += 0.7e-3;
        assert_eq!(a.time().to_bits(), b.time().to_bits());
        assert_eq!(a.outputs().bits(), b.outputs().bits(), "t = {t}");
    }
    // A run started at another time has another grid: its states do not fit.
    let mut c = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start c");
    let e = c.restore(&mut ByteReader::new(&w.buf)).unwrap_err();
    assert!(
        e.contains("time grid starts at 0.00175 s, its experiment at 0 s"),
        "{e}"
    );
}

#[test]
fn tuning_the_suspension_changes_only_the_calculated_parameters() {
    // At a given state, the outputs that change with the state stay; the modes move.
    let mut sim = QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters"))
        .expect("start");
    sim.advance(0.0, 0.1).expect("step");
    let a = sim.outputs();
    sim.set_suspension(9000.0, 4000.0).expect("tune");
    let b = sim.outputs();
    assert_eq!(
        (a.dynamic.y1, a.dynamic.y2, a.dynamic.v1, a.dynamic.v2),
        (b.dynamic.y1, b.dynamic.y2, b.dynamic.v1, b.dynamic.v2)
    );
    assert_ne!(a.calculated.f_mode1, b.calculated.f_mode1);
    assert_ne!(a.calculated.zeta_mode2, b.calculated.zeta_mode2);
    assert_eq!(a.calculated.z0, b.calculated.z0);
}
