//! Tests of the monolithic rover: static equilibrium, symmetry, the rear wheel's delay, and
//! its corners against the quarter car where the body decouples them.

use super::*;
use crate::params::{ContactModel, Params};
use crate::simulation::QuarterCarRun;

fn derivatives_at_start(r: &mut Rover) -> RoverState {
    let x = *r.state();
    let mut dx = [0.0; N];
    r.derivatives(0.0, &x, &mut dx);
    dx
}

#[test]
fn the_start_is_a_static_equilibrium_on_four_different_roads() {
    for contact in [ContactModel::Soil, ContactModel::Rigid] {
        let p = Params {
            contact_model: contact,
            ..Params::default()
        };
        let mut r =
            Rover::start(RoverParams::decoupled(p.corner(), Tracks::Independent)).expect("start");
        let dx = derivatives_at_start(&mut r);
        // The body at rest, every suspension force zero (each corner is set up at its own
        // static equilibrium). The rigid contact's damper sees the road's rate under the
        // moving wheel (slope times speed), as the quarter car's start does: its wheels start
        // with that force, the body at rest.
        for j in [1, 3, 5] {
            assert_eq!(dx[j], 0.0, "{contact:?}: body acceleration {j}");
        }
        if contact == ContactModel::Soil {
            for j in [7, 9, 11, 13] {
                let a = dx[j];
                assert!(
                    a.abs() < 1e-9,
                    "{contact:?}: wheel acceleration {j} = {a:e}"
                );
            }
        }
        // The four roads differ, and so do the wheels' static heights.
        let x = r.state();
        assert!(
            x[WHEELS] != x[WHEELS + 2] && x[WHEELS] != x[WHEELS + 4],
            "{x:?}"
        );
        assert_eq!(&x[..WHEELS], &[0.0; 6]);
    }
}

#[test]
fn identical_tracks_give_no_roll() {
    let mut r = Rover::start(RoverParams::decoupled(
        Params::default().corner(),
        Tracks::Identical,
    ))
    .expect("start");
    for _ in 0..20_000 {
        r.step(1e-4);
    }
    let x = r.state();
    assert_eq!(x[4], 0.0, "roll");
    assert_eq!(x[5], 0.0, "roll rate");
    assert_eq!(x[WHEELS], x[WHEELS + 2], "front left and right wheels");
    assert!(x[2].abs() > 1e-4, "the body pitches: {}", x[2]);
}

#[test]
fn each_corner_is_its_quarter_car_when_the_body_decouples_them() {
    // Identical tracks and the decoupling inertias: the front corners move as the quarter car
    // at X0, the rear ones as the quarter car a wheelbase behind (X0 - 2.29 m): the rear wheel
    // sees the front wheel's road delayed by wheelbase / v.
    let p = Params {
        x0: 10.0,
        ..Params::default()
    };
    let rover = RoverParams::decoupled(p.corner(), Tracks::Identical);
    let mut r = Rover::start(rover.clone()).expect("start");
    let quarter = |x0: f64| {
        QuarterCarRun::new(
            &Params {
                x0,
                m1: rover.body.mass / 4.0,
                h_max: 1e-4,
                ..p.clone()
            }
            .quarter_car()
            .expect("valid parameters"),
        )
        .expect("quarter car")
    };
    let mut front = quarter(10.0);
    let mut rear = quarter(10.0 - rover.body.wheelbase);
    let (mut worst_front, mut worst_rear, mut range) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..3000 {
        for _ in 0..10 {
            r.step(1e-4);
        }
        let t = (k + 1) as f64 * 1e-3;
        front.advance(t - 1e-3, 1e-3).expect("front");
        rear.advance(t - 1e-3, 1e-3).expect("rear");
        let x = *r.state();
        let za_front = r.attachment(0, &x).0 + r.corners()[0].static_height();
        let za_rear = r.attachment(2, &x).0 + r.corners()[2].static_height();
        worst_front = worst_front.max((za_front - front.state()[0]).abs());
        worst_rear = worst_rear.max((za_rear - rear.state()[0]).abs());
        worst_front = worst_front.max((x[WHEELS] - front.state()[2]).abs());
        worst_rear = worst_rear.max((x[WHEELS + 4] - rear.state()[2]).abs());
        range = range.max((r.attachment(0, &x).0 - x[0]).abs());
    }
    eprintln!(
        "rover corners vs quarter cars over 3 s: front {worst_front:.2e} m, rear {worst_rear:.2e} m (pitch lever up to {range:.3} m)"
    );
    assert!(
        worst_front < 1e-6 && worst_rear < 1e-6,
        "{worst_front:e} {worst_rear:e}"
    );
    assert!(
        range > 1e-3,
        "the body pitched by {range} m at the front axle"
    );
}

#[test]
fn unsupported_configurations_are_refused() {
    let hyst = Params {
        contact_model: ContactModel::SoilHysteretic,
        ..Params::default()
    };
    assert!(Rover::start(RoverParams::decoupled(hyst.corner(), Tracks::Identical)).is_err());
    let mut bad = RoverParams::decoupled(Params::default().corner(), Tracks::Identical);
    bad.body.roll_inertia = 0.0;
    let e = Rover::start(bad).unwrap_err().to_string();
    assert!(e.contains("I_roll = 0"), "{e}");
}

#[test]
fn the_monolithic_reference_is_far_more_accurate_than_the_coupling_it_measures() {
    // The LRV-class rover on the corners' class C road at 10 km/h for 5 s at RK4 steps of
    // 0.1 ms (the reference's) against 0.05 ms: the difference must stay well below the
    // smallest coupling error the system tests assert (about 5e-3 of the peak-to-peak).
    let setup = super::system::RoverSetup::default();
    let run = |h: f64| {
        let mut r = Rover::start(setup.monolithic()).expect("start");
        let n = (0.01 / h).round() as usize;
        let mut out = Vec::new();
        for _ in 0..500 {
            for _ in 0..n {
                r.step(h);
            }
            let s = body_state(r.state());
            out.push([s[0], s[2], s[4]]);
        }
        out
    };
    let (a, b) = (run(1e-4), run(5e-5));
    for j in 0..3 {
        let (lo, hi) = b.iter().fold((f64::MAX, f64::MIN), |(lo, hi), v| {
            (lo.min(v[j]), hi.max(v[j]))
        });
        let worst = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |w, (x, y)| w.max((x[j] - y[j]).abs()));
        eprintln!(
            "reference step halving, motion {j}: {:.2e} of the peak-to-peak",
            worst / (hi - lo)
        );
        assert!(
            worst < 5e-4 * (hi - lo),
            "motion {j}: {worst:e} of {}",
            hi - lo
        );
    }
}
