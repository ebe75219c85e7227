//! Tests of a corner on its own (`corner_run`) and of its FMI model (`crate::fmu::rover_corner`).

use super::corner::{Corner, RIGHT_SEED_OFFSET, Track};
use super::corner_run::{CornerInputs, CornerRun};
use crate::codec::{ByteReader, ByteWriter};
use crate::fmu::rover_corner::LunarRoverCorner;
use crate::model_description::rover_corner::{NAME_INDEX, Params as CornerParams};
use crate::params::{ContactModel, Params};
use crate::simulation::QuarterCarRun;
use fmi2::export::{Experiment, Interface, Model};

fn held(z_a: f64, v_a: f64) -> CornerInputs {
    CornerInputs {
        z_a,
        v_a,
        v: crate::params::Inputs::default().v,
        q_ext: 0.0,
        s: 0.0,
    }
}

fn run(p: &Params, x_offset: f64, track: Track) -> CornerRun {
    CornerRun::start(
        Corner::new(&p.corner(), x_offset, track, (0.0, 0.0)).expect("corner"),
        0.0,
    )
    .expect("run")
}

fn index(name: &str) -> usize {
    NAME_INDEX
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, i)| *i)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

#[test]
fn the_corner_starts_at_rest_with_no_force_on_the_chassis() {
    for contact_model in [ContactModel::Soil, ContactModel::Rigid] {
        let p = Params {
            contact_model,
            h_max: 1e-4,
            ..Params::default()
        };
        let mut r = run(&p, 0.0, Track::Left);
        let load = r.corner().static_load();
        // Standing still the wheel is at rest on either contact; rolling, the rigid contact's
        // damper sees the road's rate under the moving wheel (as the quarter car's start
        // does), so only the soil's wheel starts at rest.
        let standing = CornerInputs {
            v: 0.0,
            ..held(0.0, 0.0)
        };
        for (u, at_rest) in [
            (standing, true),
            (held(0.0, 0.0), contact_model == ContactModel::Soil),
        ] {
            let now = r.instant(&u);
            assert_eq!(now.force, 0.0, "{contact_model:?}");
            assert_eq!(now.deflection, 0.0);
            if at_rest {
                assert!(
                    now.wheel.acceleration.abs() < 1e-9,
                    "{contact_model:?}: {now:?}"
                );
                assert!((now.wheel.contact.fz - load).abs() < 1e-9 * load, "{now:?}");
            } else {
                // m2*a2 = Fz - load, and the contact's damping force is what moves it.
                let m2 = r.corner().spec().contact.wheel.m2;
                assert!(
                    (m2 * now.wheel.acceleration - (now.wheel.contact.fz - load)).abs() < 1e-9,
                    "{now:?}"
                );
            }
        }
    }
}

#[test]
fn a_lifted_attachment_settles_where_suspension_and_contact_balance() {
    // Standing still (v = 0): the attachment 10 mm up pulls the wheel up, the contact unloads
    // by the suspension's pull and the chassis feels it as a downward force.
    let p = Params {
        h_max: 1e-4,
        ..Params::default()
    };
    let mut r = run(&p, 0.0, Track::Left);
    let u = CornerInputs {
        v: 0.0,
        ..held(0.01, 0.0)
    };
    for _ in 0..500 {
        r.advance(1e-2, &u).expect("step");
    }
    let now = r.instant(&u);
    let load = r.corner().static_load();
    assert!(now.force < 0.0 && now.force > -p.k * 0.01, "{}", now.force);
    assert!(
        (now.wheel.contact.fz - (load + now.force)).abs() < 1e-6,
        "Fz {} vs {}",
        now.wheel.contact.fz,
        load + now.force
    );
    assert!(now.wheel.acceleration.abs() < 1e-6);
}

#[test]
fn the_rear_wheel_rolls_over_the_front_wheels_road_and_the_right_track_is_another() {
    let p = Params {
        x0: 5.0,
        ..Params::default()
    };
    let wheelbase = 2.29;
    let mut front = Corner::new(&p.corner(), 0.0, Track::Left, (0.0, 0.0)).unwrap();
    let mut rear = Corner::new(&p.corner(), -wheelbase, Track::Left, (0.0, 0.0)).unwrap();
    let mut right = Corner::new(&p.corner(), 0.0, Track::Right, (0.0, 0.0)).unwrap();
    assert_eq!(right.spec().road.seed, p.seed + RIGHT_SEED_OFFSET);
    let (mut same, mut differ) = (0.0f64, 0.0f64);
    for k in 0..2000 {
        let x = 5.0 + k as f64 * 0.01;
        same = same.max((front.road_height(x) - rear.road_height(x + wheelbase)).abs());
        differ = differ.max((front.road_height(x) - right.road_height(x)).abs());
    }
    assert!(same < 1e-12, "rear vs front a wheelbase later: {same:e}");
    assert!(differ > 1e-3, "left vs right track: {differ:e}");
}

#[test]
fn under_the_quarter_cars_body_motion_the_corner_is_the_quarter_cars_wheel() {
    // The quarter car's sprung mass, recorded every 0.1 ms, drives the corner's attachment
    // (held over each 0.1 ms): the corner's wheel follows the quarter car's to the hold's
    // first-order error. Same wheel, suspension, contact and road.
    let p = Params {
        h_max: 1e-4,
        ..Params::default()
    };
    let mut qc =
        QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("quarter car");
    let mut r = run(&p, 0.0, Track::Left);
    let y1_static = qc.state()[0];
    assert!((qc.state()[2] - r.corner().static_height()).abs() < 1e-12);
    let (h, mut worst, mut range) = (1e-4, 0.0f64, (f64::MAX, f64::MIN));
    for k in 0..30_000 {
        let s = *qc.state();
        let u = held(s[0] - y1_static, s[1]);
        qc.advance(k as f64 * h, h).expect("quarter car step");
        r.advance(h, &u).expect("corner step");
        let y2 = r.state()[0];
        worst = worst.max((y2 - qc.state()[2]).abs());
        range = (range.0.min(y2), range.1.max(y2));
    }
    let pp = range.1 - range.0;
    eprintln!("corner vs quarter car wheel over 3 s: {worst:.2e} m of {pp:.3e} m peak-to-peak");
    assert!(pp > 5e-3, "the wheel moved {pp} m");
    assert!(worst < 3e-4 * pp, "{worst:e}");
}

#[test]
fn an_h_max_too_long_for_rk4_is_refused_by_name() {
    let p = Params {
        contact_model: ContactModel::Rigid,
        h_max: 5e-3,
        ..Params::default()
    };
    let e = CornerRun::start(
        Corner::new(&p.corner(), 0.0, Track::Left, (0.0, 0.0)).unwrap(),
        0.0,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("h_max = 0.005") && e.contains("h_max <= "),
        "{e}"
    );
}

#[test]
fn the_model_refuses_what_a_corner_cannot_be() {
    let mut m = LunarRoverCorner::new();
    let e = m.set_integer(index("track"), 2).unwrap_err();
    assert!(
        e.contains("track = 2") && e.contains("0 (left) or 1 (right)"),
        "{e}"
    );
    // The hysteretic soil is no item of the corner's contact models.
    let e = m.set_integer(index("contact_model"), 3).unwrap_err();
    assert!(e.contains("contact_model"), "{e}");
    m.set_integer(index("track"), 1).expect("the right track");
    assert_eq!(m.params().track, 1);
    // A rule on two parameters is checked when the run starts (either may be set first).
    m.set_real(index("c1"), 0.9).unwrap();
    m.set_real(index("c2"), 0.2).unwrap();
    let e = m.initialize(0.0, Interface::CoSimulation).unwrap_err();
    assert!(e.contains("c1 + c2"), "{e}");
    assert!(!m.is_running());
}

#[test]
fn a_saved_corner_continues_bit_for_bit_and_a_forged_one_is_refused() {
    let exp = Experiment {
        start: 0.0,
        stop: None,
    };
    let mut a = LunarRoverCorner::new();
    a.set_real(index("z_a"), 0.002).unwrap();
    a.initialize(0.0, Interface::CoSimulation).unwrap();
    for k in 0..37 {
        a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let mut w = ByteWriter::new();
    a.save(&mut w);
    let mut b = LunarRoverCorner::load(&mut ByteReader::new(&w.buf), exp, true).expect("loads");
    let outputs: Vec<usize> = ["F", "y2", "Fz", "dlc", "d_peak", "X"]
        .iter()
        .map(|n| index(n))
        .collect();
    for k in 37..300 {
        a.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        b.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        for &i in &outputs {
            assert_eq!(
                a.get_real(i).unwrap().to_bits(),
                b.get_real(i).unwrap().to_bits()
            );
        }
    }
    // A distance the speed limit cannot reach in 37 ms: X is the third state, after the
    // parameters, the five inputs, the run flag, the start inputs and the time.
    let mut forged = w.buf.clone();
    let n = forged.len();
    let at = n - 8 * (2 + 8) + 16;
    forged[at..at + 8].copy_from_slice(&1e6f64.to_le_bytes());
    let e = LunarRoverCorner::load(&mut ByteReader::new(&forged), exp, true).unwrap_err();
    assert!(e.contains("distance travelled"), "{e}");
    let mut truncated = w.buf.clone();
    truncated.pop();
    assert!(LunarRoverCorner::load(&mut ByteReader::new(&truncated), exp, true).is_err());
}

#[test]
fn the_tables_shared_rows_bind_the_quarter_cars_values() {
    // The corner's wheel, suspension, contact and masses default to the quarter car's; its
    // road is the class C road on ar1 (the quarter car's default road is rougher) and it
    // has no hysteretic soil.
    let c = CornerParams::default().spec();
    let q = Params::default().corner();
    assert_eq!((c.m1, c.g, c.suspension), (q.m1, q.g, q.suspension));
    assert_eq!(c.contact.nodes, None);
    assert_eq!(
        c.contact,
        crate::contact::ContactSpec {
            nodes: None,
            ..q.contact
        }
    );
    let class_c = crate::road::RoadSpectrum::iso(crate::road::RoadClass::C, c.road.spectrum.n00);
    assert_eq!(Some(c.road.spectrum), class_c);
    assert_eq!(c.road.method, crate::params::RoadMethod::Ar1);
}

#[test]
fn an_external_bump_lifts_the_wheel_and_pushes_the_chassis_up() {
    let p = Params {
        road_method: crate::params::RoadMethod::External,
        h_max: 1e-4,
        ..Params::default()
    };
    let mut r = run(&p, 0.0, Track::Left);
    let y2_0 = r.state()[0];
    let (mut f_max, mut y2_max) = (f64::MIN, f64::MIN);
    for k in 0..2000 {
        // A 20 mm half-sine of 0.2 s under the wheel.
        let t = k as f64 * 1e-3;
        let q = if t < 0.2 {
            0.02 * (std::f64::consts::PI * t / 0.2).sin()
        } else {
            0.0
        };
        let u = CornerInputs {
            q_ext: q,
            ..held(0.0, 0.0)
        };
        r.advance(1e-3, &u).expect("step");
        let now = r.instant(&u);
        f_max = f_max.max(now.force);
        y2_max = y2_max.max(r.state()[0] - y2_0);
    }
    // The soil gives way under the extra load: the wheel rises by less than the bump.
    assert!(y2_max > 0.005 && y2_max < 0.02, "wheel lift {y2_max}");
    assert!(f_max > 0.0, "the suspension pushed the chassis up: {f_max}");
    let settled = r.instant(&held(0.0, 0.0));
    assert!(
        settled.force.abs() < 1e-2,
        "back at rest: {}",
        settled.force
    );
}

#[test]
fn a_restored_run_must_be_one_the_corner_can_be_in() {
    let p = Params {
        h_max: 1e-4,
        ..Params::default()
    };
    let r = run(&p, 0.0, Track::Left);
    let (x, peaks) = (*r.state(), r.peaks());
    let corner = || r.corner().clone();
    CornerRun::restore(corner(), 0.0, 1.0, x, peaks).expect("the start, one second later");
    let mut far = x;
    far[0] = 1e300;
    let e = CornerRun::restore(corner(), 0.0, 1.0, far, peaks).unwrap_err();
    assert!(e.contains("from its static height"), "{e}");
    let mut airborne = x;
    airborne[7] = 2.0;
    let e = CornerRun::restore(corner(), 0.0, 1.0, airborne, peaks).unwrap_err();
    assert!(e.contains("time airborne 2 s after 1 s"), "{e}");
    // An h_max the run would refuse at its start (rigid contact, 5 ms).
    let rigid = Params {
        contact_model: ContactModel::Rigid,
        h_max: 5e-3,
        ..Params::default()
    };
    let c = Corner::new(&rigid.corner(), 0.0, Track::Left, (0.0, 0.0)).unwrap();
    let e = CornerRun::restore(c, 0.0, 1.0, x, peaks).unwrap_err();
    assert!(e.contains("h_max = 0.005"), "{e}");
}

#[test]
fn a_small_wheel_and_a_slipping_wong_reece_wheel_start_at_rest() {
    // r = 0.015 m: the quarter car's hysteretic-soil node spacing (unused here) must not
    // refuse it. The Wong-Reece law's sinkage depends on the slip the run starts with.
    let mut m = LunarRoverCorner::new();
    m.set_real(index("r"), 0.015).unwrap();
    m.set_real(index("m1"), 1.0).unwrap();
    m.set_real(index("m2"), 1.0).unwrap();
    m.set_real(index("h_max"), 1e-5).unwrap();
    m.initialize(0.0, Interface::CoSimulation)
        .expect("a small, light wheel");
    let mut m = LunarRoverCorner::new();
    m.set_integer(index("load_law"), 3).unwrap();
    m.set_real(index("s"), 0.4).unwrap();
    m.initialize(0.0, Interface::CoSimulation)
        .expect("slipping");
    let a2 = m.get_real(index("a2")).unwrap();
    assert!(a2.abs() < 1e-9, "wheel acceleration at the start {a2}");
    assert_eq!(m.get_real(index("F")).unwrap(), 0.0);
}

#[test]
fn the_contact_alone_is_the_contact_of_the_wheel_evaluation() {
    // The spindle cut's terrain side must give the same force as the whole corner's
    // evaluation at the same wheel state, on both contacts and off the static state.
    for contact_model in [ContactModel::Soil, ContactModel::Rigid] {
        let p = Params {
            contact_model,
            ..Params::default()
        };
        let mut c = Corner::new(&p.corner(), -2.29, Track::Right, (0.0, 0.0)).expect("corner");
        let y2 = c.static_height() - 0.004;
        let mut loaded = 0;
        for (t, x, v2) in [(0.0, 0.0, 0.0), (0.37, 1.03, -0.2), (1.5, 4.2, 0.31)] {
            let e = c.wheel(t, (0.01, 0.02), (y2, v2), x, 2.78, 0.1);
            let f = c.contact_at(t, (y2, v2), x, 2.78, 0.1);
            assert_eq!(e.contact, f, "{contact_model:?} at t = {t}");
            loaded += usize::from(f.fz > 0.0);
        }
        assert!(loaded > 0, "{contact_model:?}: in contact somewhere");
    }
}

#[test]
fn a_road_sample_gives_the_contact_that_height_and_rate() {
    // On the external road, a sample (q, rate) at t: the ground is q at t, and the soil's
    // damping sees the rate (the sinkage rate rises by the road's rate).
    let p = Params {
        road_method: crate::params::RoadMethod::External,
        ..Params::default()
    };
    let mut c = Corner::new(&p.corner(), 0.0, Track::Left, (0.0, 0.0)).expect("corner");
    let y2 = c.static_height();
    let flat = c.contact_at(2.0, (y2, 0.0), 5.0, 2.78, 0.0);
    c.set_road_sample(0.003, 0.05, 2.0);
    let raised = c.contact_at(2.0, (y2, 0.0), 5.0, 2.78, 0.0);
    assert_eq!(raised.ground, 0.003);
    assert!((raised.sinkage - flat.sinkage - 0.003).abs() < 1e-15);
    assert!((raised.rate - flat.rate - 0.05).abs() < 1e-15);
    assert!(raised.fz > flat.fz);
    // Held again: the rate is gone.
    c.set_road_input(0.003);
    let held = c.contact_at(2.0, (y2, 0.0), 5.0, 2.78, 0.0);
    assert_eq!(held.rate, flat.rate);
}

#[test]
fn a_refused_step_leaves_the_run_as_it_was_and_it_continues_bit_for_bit() {
    // A speed that is not a number makes the state non-finite within the step: the step is
    // refused after integrating, and undone in place.
    for road_method in [
        crate::params::RoadMethod::Ar1,
        crate::params::RoadMethod::External,
    ] {
        let p = Params {
            road_method,
            h_max: 1e-4,
            ..Params::default()
        };
        let mut r = run(&p, 0.0, Track::Left);
        let u = CornerInputs {
            q_ext: 0.01,
            ..held(0.002, 0.01)
        };
        for _ in 0..50 {
            r.advance(1e-3, &u).expect("step");
        }
        let twin = r.clone();
        let before = r.undo_point();
        let bad = CornerInputs {
            v: f64::NAN,
            q_ext: 0.03,
            ..u
        };
        let e = r.advance(1e-3, &bad).unwrap_err();
        assert!(e.to_string().contains("became"), "{road_method:?}: {e}");
        assert_eq!(r.undo_point(), before, "{road_method:?}");
        let mut twin = twin;
        for _ in 0..50 {
            let a = r.advance(1e-3, &u).expect("step");
            let b = twin.advance(1e-3, &u).expect("twin's step");
            assert_eq!(a.force.to_bits(), b.force.to_bits(), "{road_method:?}");
        }
        let bits = |r: &CornerRun| r.state().map(f64::to_bits);
        assert_eq!(bits(&r), bits(&twin), "{road_method:?}");
        assert_eq!(r.peaks(), twin.peaks(), "{road_method:?}");
    }
}
