//! The trends of the paper's studies (MODEL.md section 8) as this model gives them.
//!
//! Class E road (AR(1)), lunar nominal soil, default parameters unless varied. Every comparison
//! is made seed by seed on the same road (paired), over a few seeds and runs long enough that the
//! margins hold for each of seeds 1..12 (checked with these runs; the "Measured" figures are
//! 4-seed, 200 s means of the Rust core): they sit well below the effects and well above their
//! seed-to-seed scatter.
//!
//! These are the fast trend tests of the physics core. The study itself, with its tables and
//! figures, runs through the packaged FMU: `packaging/study` (`bash packaging/study/run.sh`),
//! the one source of the study's numbers and figures.

use lunar_rover::{ContactModel, Inputs, Params, QuarterCarRun, RoadClass};

/// Seeds of the roads; every assertion must hold on each.
const SEEDS: [i32; 4] = [1, 2, 3, 4];

/// Simulated time per run, s.
const DURATION: f64 = 200.0;

/// Distance per run when the speed varies (the same stretch of road at every speed), m.
const DISTANCE: f64 = 500.0;

/// Communication step, s (the model's results do not depend on it beyond rounding).
const STEP: f64 = 0.05;

/// 10 km/h in m/s.
const V10: f64 = 10.0 / 3.6;

/// Ride metrics at the end of one run.
#[derive(Clone, Copy, Debug)]
struct Ride {
    /// Unweighted RMS of the sprung acceleration, m/s^2.
    a_rms: f64,
    /// Wk-weighted RMS of the sprung acceleration, m/s^2.
    a_w_rms: f64,
    /// Fraction of the time the wheel is airborne.
    airborne: f64,
}

/// Runs `params` at speed `v` m/s on the road of `seed` for `duration` s.
fn ride(params: &Params, v: f64, seed: i32, duration: f64) -> Ride {
    let p = Params {
        seed,
        ..params.clone()
    };
    let inputs = Inputs {
        v,
        ..Inputs::default()
    };
    let mut sim = QuarterCarRun::start(&p.quarter_car().expect("valid parameters"), inputs, 0.0)
        .expect("valid parameters");
    let n = (duration / STEP).round() as usize;
    for i in 0..n {
        sim.advance(i as f64 * STEP, STEP).expect("step");
    }
    let out = sim.outputs();
    let get = |name: &str| out.get(name).expect("output exists");
    let r = Ride {
        a_rms: get("a_rms"),
        a_w_rms: get("a_w_rms"),
        airborne: get("airborne_fraction"),
    };
    assert!(
        r.a_rms.is_finite() && r.a_rms > 0.0 && r.a_w_rms.is_finite() && r.a_w_rms > 0.0,
        "{r:?}"
    );
    r
}

/// For each seed, the ride of every variant in `variants` (parameters and speed), in order,
/// over `DURATION` s each.
fn sweep(variants: &[(Params, f64)]) -> Vec<Vec<Ride>> {
    SEEDS
        .iter()
        .map(|&seed| {
            variants
                .iter()
                .map(|(p, v)| ride(p, *v, seed, DURATION))
                .collect()
        })
        .collect()
}

/// As `sweep`, but each variant covers the same `DISTANCE` m of road whatever its speed.
fn sweep_distance(variants: &[(Params, f64)]) -> Vec<Vec<Ride>> {
    SEEDS
        .iter()
        .map(|&seed| {
            variants
                .iter()
                .map(|(p, v)| ride(p, *v, seed, DISTANCE / v))
                .collect()
        })
        .collect()
}

/// Default parameters with one change.
fn with(f: impl Fn(&mut Params)) -> Params {
    let mut p = Params::default();
    f(&mut p);
    p
}

/// Measured (4 seeds x 200 s): a_rms rigid 4.32, soil 2.33 m/s^2 (ratio 1.86); a_w_rms 3.39 vs
/// 1.60 (2.11). The stiff rigid contact (2e6 N/m) passes the road's short waves and impacts;
/// the soil contact (about 3e4 N/m) filters them. The hysteretic soil, which dissipates, is
/// softer still (a_rms 1.53).
#[test]
fn rigid_road_is_much_harsher_than_soil() {
    let runs = sweep(&[
        (with(|p| p.contact_model = ContactModel::Rigid), V10),
        (Params::default(), V10),
        (
            with(|p| p.contact_model = ContactModel::SoilHysteretic),
            V10,
        ),
    ]);
    for (seed, r) in SEEDS.iter().zip(&runs) {
        let (rigid, soil, hyst) = (r[0], r[1], r[2]);
        eprintln!(
            "seed {seed}: a_rms rigid/soil {:.3}, a_w_rms rigid/soil {:.3}, a_rms hysteretic/soil {:.3}",
            rigid.a_rms / soil.a_rms,
            rigid.a_w_rms / soil.a_w_rms,
            hyst.a_rms / soil.a_rms
        );
        assert!(
            rigid.a_rms > 1.5 * soil.a_rms,
            "seed {seed}: {rigid:?} vs {soil:?}"
        );
        assert!(
            rigid.a_w_rms > 1.7 * soil.a_w_rms,
            "seed {seed}: {rigid:?} vs {soil:?}"
        );
        assert!(
            hyst.a_rms < 0.8 * soil.a_rms,
            "seed {seed}: {hyst:?} vs {soil:?}"
        );
    }
}

/// Measured: a_rms 2.03 (r = 0.15 m), 2.21 (0.3), 2.38 (0.5) m/s^2. In the point contact the
/// radius only stiffens the soil (Fz ~ sqrt(2r)), so a bigger wheel rides harsher.
#[test]
fn acceleration_rises_with_wheel_radius() {
    let runs = sweep(&[
        (with(|p| p.r = 0.15), V10),
        (with(|p| p.r = 0.3), V10),
        (with(|p| p.r = 0.5), V10),
    ]);
    for (seed, r) in SEEDS.iter().zip(&runs) {
        eprintln!(
            "seed {seed}: a_rms r 0.3/0.15 {:.3}, 0.5/0.3 {:.3}",
            r[1].a_rms / r[0].a_rms,
            r[2].a_rms / r[1].a_rms
        );
        assert!(r[1].a_rms > r[0].a_rms, "seed {seed}: {r:?}");
        assert!(r[2].a_rms > r[1].a_rms, "seed {seed}: {r:?}");
        assert!(r[2].a_rms > 1.10 * r[0].a_rms, "seed {seed}: {r:?}");
    }
}

/// Measured: a_rms 2.322 (k = 3000), 2.314 (9000), 2.324 (6000), 2.773 (60000 N/m). With the
/// Table 1 damper (c*omega = 7.2e4 N/m at the 2 Hz bounce) the spring is negligible until k
/// approaches c*omega.
#[test]
fn stiffness_matters_little_up_to_9000_and_more_up_to_60000() {
    let runs = sweep(&[
        (with(|p| p.k = 3000.0), V10),
        (with(|p| p.k = 9000.0), V10),
        (with(|p| p.k = 6000.0), V10),
        (with(|p| p.k = 60000.0), V10),
    ]);
    for (seed, r) in SEEDS.iter().zip(&runs) {
        let small = r[1].a_rms / r[0].a_rms;
        let large = r[3].a_rms / r[2].a_rms;
        eprintln!("seed {seed}: a_rms k 9000/3000 {small:.3}, 60000/6000 {large:.3}");
        assert!((small - 1.0).abs() < 0.04, "seed {seed}: {r:?}");
        assert!(large > 1.10, "seed {seed}: {r:?}");
        assert!(
            large - 1.0 > 3.0 * (small - 1.0).abs(),
            "seed {seed}: {r:?}"
        );
    }
}

/// Measured: a_rms 1.13 (c = 500), 1.44 (1500), 1.84 (3000), 2.33 (5753), 2.75 (10000 N*s/m).
/// The Table 1 damper (damping ratio 2.97) nearly locks the suspension, so the whole vehicle
/// bounces on the soil; a softer damper isolates the sprung mass.
#[test]
fn lower_damping_gives_lower_acceleration() {
    let cs = [500.0, 1500.0, 3000.0, 5753.0, 10000.0];
    let variants: Vec<(Params, f64)> = cs.iter().map(|&c| (with(|p| p.c = c), V10)).collect();
    let runs = sweep(&variants);
    for (seed, r) in SEEDS.iter().zip(&runs) {
        for i in 1..cs.len() {
            assert!(
                r[i].a_rms > 1.05 * r[i - 1].a_rms,
                "seed {seed}: c {} vs {}: {:?} vs {:?}",
                cs[i],
                cs[i - 1],
                r[i],
                r[i - 1]
            );
            assert!(
                r[i].a_w_rms > r[i - 1].a_w_rms,
                "seed {seed}: c {} vs {}: {:?} vs {:?}",
                cs[i],
                cs[i - 1],
                r[i],
                r[i - 1]
            );
        }
        assert!(r[0].a_rms < 0.6 * r[3].a_rms, "seed {seed}: {r:?}");
    }
}

/// Measured: a_rms 1.81 (5 km/h), 2.33 (10), 2.86 (18 km/h); airborne 26, 43, 56 %. The correct
/// road's input in time grows with v (its PSD in time scales with v). Each speed covers the same
/// 500 m of road, so the comparison is paired (per seed 18/5 km/h is 1.52..1.60 over seeds 1..12).
#[test]
fn acceleration_rises_with_speed() {
    let runs = sweep_distance(&[
        (Params::default(), 5.0 / 3.6),
        (Params::default(), V10),
        (Params::default(), 18.0 / 3.6),
    ]);
    for (seed, r) in SEEDS.iter().zip(&runs) {
        eprintln!(
            "seed {seed}: a_rms 10/5 km/h {:.3}, 18/10 km/h {:.3}",
            r[1].a_rms / r[0].a_rms,
            r[2].a_rms / r[1].a_rms
        );
        assert!(r[1].a_rms > 1.1 * r[0].a_rms, "seed {seed}: {r:?}");
        assert!(r[2].a_rms > 1.05 * r[1].a_rms, "seed {seed}: {r:?}");
        assert!(r[2].a_rms > 1.35 * r[0].a_rms, "seed {seed}: {r:?}");
        assert!(r[2].airborne > r[0].airborne + 0.1, "seed {seed}: {r:?}");
    }
}

/// The paper's claim that speed barely changes the acceleration, reproduced on the road its
/// eq. 18 produces (no sqrt(v): Gd(n0) replaced by Gd(n0)/v, v in m/s). Measured: a_rms 1.58
/// (5 km/h), 1.59 (10), 1.55 (18 km/h), against 1.81 -> 2.86 on the correct road.
#[test]
fn paper_speed_claim_is_an_artefact_of_its_road() {
    let gd_e = RoadClass::E.gd_n0().expect("class E has a Gd");
    let paper_road = |v: f64| {
        (
            with(|p| {
                p.road_class = RoadClass::Custom;
                p.gd_n0 = gd_e / v;
                p.w = 2.0;
            }),
            v,
        )
    };
    let runs = sweep_distance(&[paper_road(5.0 / 3.6), paper_road(18.0 / 3.6)]);
    for (seed, r) in SEEDS.iter().zip(&runs) {
        let ratio = r[1].a_rms / r[0].a_rms;
        eprintln!("seed {seed}: paper road a_rms 18/5 km/h {ratio:.3}");
        assert!((ratio - 1.0).abs() < 0.12, "seed {seed}: {r:?}");
    }
}
