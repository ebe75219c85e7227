//! Tests of the chassis' physics run and its FMI model without FMI: rest, exact integration of
//! held forces, the corners and signs, the force prediction against the body on springs, the
//! ride metrics, the saved run and its refusals.

use super::*;
use crate::fmu::rover_chassis::LunarRoverChassis;
use crate::rover::body::{CORNERS, LRV_SEATS};
use fmi2::export::codec::{ByteReader, ByteWriter};
use fmi2::export::{Experiment, Interface, Model};
use nalgebra::SMatrix;

/// Parameters with the force prediction off (the input forces held exactly).
fn held() -> Params {
    Params {
        k_coupling: 0.0,
        c_coupling: 0.0,
        ..Params::default()
    }
}

fn run(params: &Params) -> ChassisRun {
    ChassisRun::start(params, 0.0).expect("starts")
}

/// `n` steps of `h` from the run's time under `forces`; the outputs after the last.
fn steps(r: &mut ChassisRun, h: f64, n: usize, forces: &[f64; 4]) -> Outputs {
    let mut o = r.outputs(forces);
    for _ in 0..n {
        o = r.step(r.time(), h, forces).expect("step");
    }
    o
}

fn bits(o: &Outputs) -> Vec<u64> {
    o.reals().iter().map(|(_, v)| v.to_bits()).collect()
}

#[test]
fn the_table_defaults_are_the_lrv_body_seats_and_the_corners_suspension() {
    let p = Params::default();
    assert_eq!(p.body(), Body::default());
    assert_eq!(p.seats(), LRV_SEATS);
    // The force prediction's defaults are the corners' suspension (the quarter car's k, c).
    let qc = crate::params::Params::default();
    assert_eq!((p.k_coupling, p.c_coupling), (qc.k, qc.c));
    p.validate().expect("the defaults are valid");
}

#[test]
fn at_rest_every_output_stays_exactly_zero_for_ten_seconds() {
    let mut r = run(&Params::default());
    let zero = [0.0; 4];
    for k in 0..10_000 {
        let o = r.step(r.time(), 1e-3, &zero).expect("step");
        if let Some((name, v)) = o.reals().into_iter().find(|(_, v)| *v != 0.0) {
            panic!("{name} = {v} after {} steps", k + 1);
        }
    }
    assert!((r.time() - 10.0).abs() < 1e-9);
}

#[test]
fn held_forces_are_integrated_exactly_for_a_constant_acceleration() {
    // With the prediction off the accelerations are constant: RK4 is exact for them, so each
    // step is the closed form q0 + v0*h + a*h^2/2 to a few roundings, over sub-steps and steps
    // of any length (a whole number of h_max or not), and so is the whole run.
    let p = Params {
        h_max: 2.5e-3,
        ..held()
    };
    let mut r = run(&p);
    let forces = [120.0, -35.0, 60.0, 10.0];
    let acc = p.body().accelerations(&forces, 0.0);
    let mut t = 0.0;
    for h in [0.01, 0.0037, 2.5e-3, 0.05, 1e-3, 0.0123] {
        let x0 = *r.state();
        r.step(t, h, &forces).expect("step");
        t += h;
        let x = r.state();
        for (q, a) in [(HEAVE, acc[0]), (PITCH, acc[1]), (ROLL, acc[2])] {
            let (q0, v0) = (x0[q], x0[q + 1]);
            let terms = [q0, v0 * h, 0.5 * a * h * h];
            let cases = [
                (x[q + 1], v0 + a * h, v0.abs().max((a * h).abs()), "rate"),
                (
                    x[q],
                    q0 + v0 * h + 0.5 * a * h * h,
                    terms.iter().fold(0.0f64, |m, v| m.max(v.abs())),
                    "position",
                ),
            ];
            for (got, want, scale, what) in cases {
                let ulps = (got - want).abs() / (f64::EPSILON * scale);
                assert!(
                    ulps <= 16.0,
                    "{} {what} after the step of {h} s to t = {t}: {got:e} vs {want:e} ({ulps} ulp)",
                    STATE_NAMES[q]
                );
            }
            // The whole run from rest: a*t^2/2.
            let whole = 0.5 * a * t * t;
            assert!(
                (x[q] - whole).abs() <= 1e-13 * whole.abs(),
                "{} at {t}",
                STATE_NAMES[q]
            );
        }
    }
}

#[test]
fn a_force_under_one_corner_lifts_that_corner_most() {
    for (i, name) in CORNERS.iter().enumerate() {
        let mut forces = [0.0; 4];
        forces[i] = 100.0;
        let mut r = run(&Params::default());
        let o = steps(&mut r, 1e-3, 200, &forces);
        let z = [o.z_fl, o.z_fr, o.z_rl, o.z_rr];
        assert!(z[i] > 0.0, "{name}: {z:?}");
        for (j, zj) in z.iter().enumerate() {
            if j != i {
                assert!(
                    *zj < z[i],
                    "{name}: corner {} at {zj} above {}",
                    CORNERS[j],
                    z[i]
                );
            }
        }
    }
}

#[test]
fn signs_are_iso_8855_pitch_nose_down_and_roll_left_side_up() {
    // A push up at the rear axle lifts the rear: nose down, positive pitch.
    let mut r = run(&Params::default());
    let o = steps(&mut r, 1e-3, 100, &[0.0, 0.0, 50.0, 50.0]);
    assert!(
        o.pitch > 0.0 && o.a_pitch > 0.0 && o.pitch_rate > 0.0,
        "{o:?}"
    );
    // No roll, to the rounding of the sum of the four moments.
    assert!(o.roll.abs() <= 1e-12 * o.pitch && o.a_roll == 0.0, "{o:?}");
    assert!(o.z_rl > o.z_fl && (o.z_rl - o.z_rr).abs() <= 1e-12 * o.z_rl);
    // A push up on the left side lifts it: positive roll.
    let mut r = run(&Params::default());
    let o = steps(&mut r, 1e-3, 100, &[50.0, 0.0, 50.0, 0.0]);
    assert!(o.roll > 0.0 && o.a_roll > 0.0 && o.roll_rate > 0.0, "{o:?}");
    assert!(o.pitch.abs() <= 1e-12 * o.roll && o.a_pitch == 0.0, "{o:?}");
    assert!(o.z_fl > o.z_fr && (o.z_fl - o.z_rl).abs() <= 1e-12 * o.z_fl);
    assert!(o.a_seat_l > o.a_seat_r);
}

/// The body at rest on four springs `k` and dampers `c` anchored at the static attachment
/// points under the constant forces `f`, written in generalised coordinates with the
/// attachment Jacobian (no use of the chassis' code): RK4 at `dt` to `t_end`, returns (z,
/// theta, phi).
fn body_on_springs(body: &Body, k: f64, c: f64, f: &[f64; 4], t_end: f64, dt: f64) -> [f64; 3] {
    let jac: Vec<[f64; 3]> = body
        .corner_positions()
        .iter()
        .map(|&(x, y)| [1.0, -x, y])
        .collect();
    let m = [body.mass, body.pitch_inertia, body.roll_inertia];
    let rhs = |s: &[f64; 6]| -> [f64; 6] {
        let mut generalised = [0.0; 3];
        for (i, j) in jac.iter().enumerate() {
            let z = j[0] * s[0] + j[1] * s[2] + j[2] * s[4];
            let v = j[0] * s[1] + j[1] * s[3] + j[2] * s[5];
            let force = f[i] - k * z - c * v;
            for d in 0..3 {
                generalised[d] += j[d] * force;
            }
        }
        [
            s[1],
            generalised[0] / m[0],
            s[3],
            generalised[1] / m[1],
            s[5],
            generalised[2] / m[2],
        ]
    };
    let mut s = [0.0; 6];
    let n = (t_end / dt).round() as usize;
    for _ in 0..n {
        let add = |a: &[f64; 6], b: &[f64; 6], h: f64| -> [f64; 6] {
            std::array::from_fn(|i| a[i] + h * b[i])
        };
        let k1 = rhs(&s);
        let k2 = rhs(&add(&s, &k1, 0.5 * dt));
        let k3 = rhs(&add(&s, &k2, 0.5 * dt));
        let k4 = rhs(&add(&s, &k3, dt));
        s = std::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    [s[0], s[2], s[4]]
}

#[test]
fn over_a_long_step_the_prediction_is_the_body_on_the_corners_springs() {
    // k_coupling = k, c_coupling = c, the body at rest: over one step of 0.5 s the held
    // forces, corrected by the chassis' own motion, are those of the body on the corners'
    // springs and dampers anchored where the step started; the reference integrates that
    // system independently at a 20 times finer step.
    let p = Params::default();
    let forces = [200.0, 0.0, 0.0, -80.0];
    let mut r = run(&p);
    r.step(0.0, 0.5, &forces).expect("one long step");
    let x = r.state();
    let got = [x[HEAVE], x[PITCH], x[ROLL]];
    let want = body_on_springs(&p.body(), p.k_coupling, p.c_coupling, &forces, 0.5, 5e-6);
    for d in 0..3 {
        let err = (got[d] - want[d]).abs();
        assert!(
            err <= 1e-9 * want[d].abs(),
            "{}: {:e} vs the reference {:e}",
            ["heave", "pitch", "roll"][d],
            got[d],
            want[d]
        );
    }
    // ... and far from the free body under the held forces (the prediction matters).
    let mut free = run(&held());
    free.step(0.0, 0.5, &forces).expect("step");
    assert!(free.state()[HEAVE] > 5.0 * got[0].abs(), "{got:?}");
}

#[test]
fn the_coupling_rate_is_the_fastest_eigenvalue_of_the_body_on_springs() {
    let body = Body::default();
    for (k, c) in [
        (6260.0, 5753.0),
        (6260.0, 0.0),
        (1e6, 10.0),
        (0.0, 5753.0),
        (0.0, 0.0),
    ] {
        // The 6x6 first-order system in generalised coordinates, from the Jacobian.
        let mut a = SMatrix::<f64, 6, 6>::zeros();
        let m = [body.mass, body.pitch_inertia, body.roll_inertia];
        let jac: Vec<[f64; 3]> = body
            .corner_positions()
            .iter()
            .map(|&(x, y)| [1.0, -x, y])
            .collect();
        for d in 0..3 {
            a[(2 * d, 2 * d + 1)] = 1.0;
            for e in 0..3 {
                let s: f64 = jac.iter().map(|j| j[d] * j[e]).sum();
                a[(2 * d + 1, 2 * e)] = -k * s / m[d];
                a[(2 * d + 1, 2 * e + 1)] = -c * s / m[d];
            }
        }
        let fastest = a
            .complex_eigenvalues()
            .iter()
            .map(|l| l.norm_sqr().sqrt())
            .fold(0.0, f64::max);
        let ours = coupling_rate(&body, k, c);
        assert!(
            (ours - fastest).abs() <= 1e-7 * fastest.max(1.0),
            "k = {k}, c = {c}: {ours} vs {fastest}"
        );
    }
}

#[test]
fn sub_steps_are_whole_numbers_of_h_max_to_rounding() {
    assert_eq!(substeps(1e-3, 1e-4), 10);
    assert_eq!(substeps(0.0040000000000000036, 1e-4), 40);
    assert_eq!(substeps(1.0000000000000009e-3, 1e-4), 10);
    assert_eq!(substeps(1.5e-4, 1e-4), 2);
    assert_eq!(substeps(1e-7, 1e-4), 1);
}

#[test]
fn the_ride_metrics_are_those_of_the_weighted_seat_accelerations() {
    // Held forces (a constant seat acceleration, a transient a_w), steps of h_max: the
    // communication points are the sub-step ends, where the peaks and the running RMS are
    // sampled. The metrics against sums over the sampled a_w, pitch and roll.
    let p = held();
    let h = p.h_max;
    let forces = [30.0, -10.0, 0.0, 20.0];
    let mut r = run(&p);
    // The Wk filter driven alone by the left seat's (constant) acceleration, the same RK4.
    let wk = WkFilter::new();
    let (_, seat) = r.chassis().accelerations(&forces);
    let mut w = [0.0; 8];
    let (mut sum2, mut sum4, mut sum_pitch2) = (0.0, 0.0, 0.0);
    let (mut prev_aw, mut prev_pitch, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    let (mut peak_aw, mut first_window) = (0.0f64, (0.0, 0.0));
    let n = 12_000;
    let mut o = r.outputs(&forces);
    for step in 1..=n {
        o = r.step(r.time(), h, &forces).expect("step");
        let mut k = [[0.0; 8]; 4];
        let stage = |x: &[f64; 8], kk: &[f64; 8], f: f64| -> [f64; 8] {
            std::array::from_fn(|i| x[i] + f * kk[i])
        };
        wk.derivatives(&w, seat[0], &mut k[0]);
        wk.derivatives(&stage(&w, &k[0], 0.5 * h), seat[0], &mut k[1]);
        wk.derivatives(&stage(&w, &k[1], 0.5 * h), seat[0], &mut k[2]);
        wk.derivatives(&stage(&w, &k[2], h), seat[0], &mut k[3]);
        w = std::array::from_fn(|i| {
            w[i] + h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i])
        });
        let a_w = wk.output(&w, seat[0]);
        assert!(
            (o.a_w_l - a_w).abs() <= 1e-12 * (1.0 + a_w.abs()),
            "{} vs {a_w}",
            o.a_w_l
        );
        // Trapezoids of a_w^2, a_w^4 and pitch^2.
        sum2 += 0.5 * h * (prev_aw.powi(2) + o.a_w_l.powi(2));
        sum4 += 0.5 * h * (prev_aw.powi(4) + o.a_w_l.powi(4));
        sum_pitch2 += 0.5 * h * (prev_pitch.powi(2) + o.pitch.powi(2));
        peak = peak.max(o.pitch.abs());
        peak_aw = peak_aw.max(o.a_w_l.abs());
        if step == 10_000 {
            first_window = (o.mtvv_l, o.a_w_rms_l);
        }
        (prev_aw, prev_pitch) = (o.a_w_l, o.pitch);
    }
    let t = n as f64 * h;
    let close = |got: f64, want: f64, what: &str| {
        assert!(
            (got - want).abs() <= 1e-4 * want.abs(),
            "{what}: {got:e} vs {want:e}"
        );
    };
    close(o.a_w_rms_l, (sum2 / t).sqrt(), "a_w_rms_L");
    close(o.vdv_l, sum4.powf(0.25), "vdv_L");
    close(o.pitch_rms, (sum_pitch2 / t).sqrt(), "pitch_rms");
    assert_eq!(o.pitch_peak, peak);
    assert!(o.pitch_peak > 0.0 && o.roll_peak > 0.0 && o.a_w_rms_r > 0.0);
    // MTVV: the running RMS over 1 s, at least the RMS of its first full window (at t = 1 s
    // they are the same mean square) and at most the peak |a_w| (a mean square never exceeds
    // the largest square).
    assert!(
        first_window.0 >= first_window.1 * (1.0 - 1e-9),
        "{first_window:?}"
    );
    assert!(
        o.mtvv_l > 0.0 && o.mtvv_l <= 1.001 * peak_aw,
        "{} vs {peak_aw}",
        o.mtvv_l
    );
}

#[test]
fn the_mtvv_does_not_depend_on_how_the_master_slices_time() {
    // Held forces: 1 ms steps and 0.5 ms steps give the same run at the common points, the
    // running RMS fed on the same h_max grid; steps that are no whole number of h_max feed it
    // from the interpolated integral, within a small fraction.
    let p = held();
    let forces = [40.0, 0.0, -25.0, 0.0];
    let mut coarse = run(&p);
    let mut fine = run(&p);
    let mut odd = run(&p);
    let a = steps(&mut coarse, 1e-3, 1500, &forces);
    let b = steps(&mut fine, 5e-4, 3000, &forces);
    let c = steps(&mut odd, 3.7e-4, 4054, &forces);
    for (name, x) in a.reals() {
        let y = b.get(name).expect("same outputs");
        assert!(
            (x - y).abs() <= 1e-9 * x.abs().max(1e-12),
            "{name}: {x} vs {y}"
        );
    }
    assert!(a.mtvv_l > 0.0);
    assert!(
        (c.mtvv_l - a.mtvv_l).abs() <= 1e-3 * a.mtvv_l,
        "{} vs {}",
        c.mtvv_l,
        a.mtvv_l
    );
}

/// The model saved into bytes.
fn saved(m: &LunarRoverChassis) -> Vec<u8> {
    let mut w = ByteWriter::new();
    m.save(&mut w);
    w.buf
}

/// A model loaded from `bytes` (the reader consumed exactly).
fn loaded(bytes: &[u8], exp: Experiment) -> Result<LunarRoverChassis, String> {
    let mut r = ByteReader::new(bytes);
    let m = LunarRoverChassis::load(&mut r, exp, true)?;
    if r.remaining() != 0 {
        return Err(format!("{} bytes left", r.remaining()));
    }
    Ok(m)
}

/// The table index of variable `name`.
fn index(name: &str) -> usize {
    crate::model_description::rover_chassis::TABLE
        .variable(name)
        .unwrap_or_else(|| panic!("{name}"))
        .0
}

const EXP: Experiment = Experiment {
    start: 0.0,
    stop: None,
};

/// A model run for 137 ms under changing forces.
fn model_in_motion() -> LunarRoverChassis {
    let mut m = LunarRoverChassis::new();
    m.initialize(0.0, Interface::CoSimulation)
        .expect("initialises");
    for k in 0..137 {
        let f = 50.0 * (k as f64 * 0.1).sin();
        m.set_real(index("F_FL"), f).expect("input");
        m.set_real(index("F_RR"), -0.5 * f).expect("input");
        m.do_step(k as f64 * 1e-3, 1e-3).expect("step");
    }
    m
}

#[test]
fn a_saved_run_continues_bit_for_bit() {
    let mut a = model_in_motion();
    let bytes = saved(&a);
    let mut b = loaded(&bytes, EXP).expect("loads");
    assert_eq!(saved(&b), bytes);
    let mut t = 0.137;
    for (k, h) in [1e-3, 2.5e-4, 3.3e-3, 1e-3, 0.05]
        .iter()
        .cycle()
        .take(40)
        .enumerate()
    {
        for m in [&mut a, &mut b] {
            m.set_real(index("F_FR"), 30.0 * (k as f64).cos())
                .expect("input");
            m.do_step(t, *h).expect("step");
        }
        t += h;
        assert_eq!(
            bits(&a.outputs().unwrap()),
            bits(&b.outputs().unwrap()),
            "step {k}"
        );
    }
    assert_eq!(saved(&a), saved(&b));
}

#[test]
fn forged_or_corrupt_states_are_refused() {
    let m = model_in_motion();
    let good = saved(&m);
    loaded(&good, EXP).expect("the genuine state loads");
    // Truncated, or with bytes left over.
    assert!(
        loaded(&good[..good.len() - 3], EXP)
            .unwrap_err()
            .contains("truncated")
    );
    let mut long = good.clone();
    long.push(0);
    assert!(loaded(&long, EXP).is_err());
    // Past the experiment's stop time.
    let e = loaded(
        &good,
        Experiment {
            start: 0.0,
            stop: Some(0.1),
        },
    )
    .unwrap_err();
    assert!(e.contains("past the stop time"), "{e}");
    // Runs that cannot be: forged through the run's own fields, saved again.
    let forge = |what: &str, f: &dyn Fn(&mut ChassisRun), want: &str| {
        let mut run = m.run().expect("running").clone();
        f(&mut run);
        let mut w = ByteWriter::new();
        // The parameters and inputs of the genuine state, then the forged run.
        let head = good.len() - run_bytes(m.run().unwrap()).len();
        w.bytes(&good[..head]);
        run.save(&mut w);
        let e = loaded(&w.buf, EXP).expect_err(what);
        assert!(e.contains(want), "{what}: {e}");
    };
    forge(
        "time before the start",
        &|r| r.t = -1.0,
        "at least the start time",
    );
    forge(
        "non-finite state",
        &|r| r.x[ROLL_RATE] = f64::NAN,
        "roll_rate = NaN",
    );
    forge(
        "negative integral",
        &|r| r.x[INT_AW4[1]] = -1e-9,
        "integral of a_w_R^4",
    );
    forge(
        "peak below its angle",
        &|r| r.peaks[1] = 0.5 * r.x[ROLL].abs(),
        "roll_peak",
    );
    forge(
        "samples not on the grid",
        &|r| r.sampled += 1,
        "running-RMS samples",
    );
    forge(
        "history above the integral",
        &|r| r.x[INT_AW2[0]] *= 0.5,
        "left seat: running RMS sample",
    );
    forge(
        "a ring of another window",
        &|r| r.running[0] = RunningRms::new(0.5, 1e-4).unwrap(),
        "running-RMS ring",
    );
    forge(
        "motion at the start time",
        &|r| {
            let fresh = run(&Params::default());
            r.t = 0.0;
            r.sampled = 0;
            r.running = fresh.running.clone();
        },
        "away from rest at the start time",
    );
    // Parameters and inputs outside their declared ranges.
    let mut bad = good.clone();
    bad[..8].copy_from_slice(&0.5f64.to_le_bytes()); // M
    assert!(
        loaded(&bad, EXP)
            .unwrap_err()
            .contains("M = 0.5 is outside")
    );
    let mut bad = good.clone();
    let f_fl = 11 * 8;
    bad[f_fl..f_fl + 8].copy_from_slice(&2e7f64.to_le_bytes());
    assert!(loaded(&bad, EXP).unwrap_err().contains("F_FL"));
}

/// The bytes [`ChassisRun::save`] writes for `r`.
fn run_bytes(r: &ChassisRun) -> Vec<u8> {
    let mut w = ByteWriter::new();
    r.save(&mut w);
    w.buf
}

#[test]
fn a_step_that_would_not_be_finite_is_refused_and_changes_nothing() {
    let mut m = model_in_motion();
    // A run whose pitch is at the edge of the floats: pitch^2 overflows in the next step.
    let mut r = m.run().expect("running").clone();
    r.x[PITCH] = 1e300;
    r.peaks[0] = 1e300;
    let mut w = ByteWriter::new();
    let good = saved(&m);
    w.bytes(&good[..good.len() - run_bytes(m.run().unwrap()).len()]);
    r.save(&mut w);
    m = loaded(&w.buf, EXP).expect("a finite state loads");
    let before = saved(&m);
    let outputs = m.outputs().unwrap();
    let e = m.do_step(0.137, 1e-3).unwrap_err();
    assert!(e.contains("integral of pitch^2 = inf"), "{e}");
    assert_eq!(saved(&m), before, "the refused step changed the model");
    assert_eq!(bits(&m.outputs().unwrap()), bits(&outputs));
}

#[test]
fn parameters_are_refused_with_name_value_and_range() {
    let cases: [(&str, f64, &str); 5] = [
        (
            "x_seat",
            1.2,
            "x_seat = 1.2 is out of range (allowed: |x_seat| <= wheelbase/2 = 1.145 m",
        ),
        (
            "y_seat",
            1.0,
            "y_seat = 1 is out of range (allowed: 0 <= y_seat <= track/2 = 0.915 m",
        ),
        (
            "I_roll",
            0.0,
            "I_roll = 0 is out of range (allowed: 0.1 <= I_roll <= 1000000)",
        ),
        (
            "M",
            f64::NAN,
            "M = NaN is out of range (allowed: a finite number)",
        ),
        (
            "rms_window",
            100.0,
            "rms_window = 100 is out of range (allowed: rms_window <= 10000000 * h_max = ",
        ),
    ];
    for (name, value, want) in cases {
        let mut p = Params::default();
        if name == "rms_window" {
            p.h_max = 1e-6;
        }
        p.set_real(index(name), value);
        let e = p.validate().unwrap_err();
        assert_eq!(e.name, name);
        assert!(e.to_string().starts_with(want), "{e}");
        assert!(ChassisRun::start(&p, 0.0).unwrap_err().starts_with(want));
    }
    // RK4's stability, at the start of the run: every declared h_max can be set, and a step
    // too long for the Wk filter's 100 Hz pole, or for a stiff, light body, is refused with
    // the largest that works.
    for (p, want) in [
        (
            Params {
                h_max: 0.005,
                ..Params::default()
            },
            "h_max = 0.005 is out of range (allowed: h_max <= 3.979e-3 s",
        ),
        (
            Params {
                i_roll: 0.1,
                ..Params::default()
            },
            "h_max = 0.0001 is out of range (allowed: h_max <= 1.298e-5 s",
        ),
    ] {
        p.validate().expect("settable");
        let e = p.check_stability().unwrap_err().to_string();
        assert!(e.starts_with(want), "{e}");
        assert!(ChassisRun::start(&p, 0.0).unwrap_err().starts_with(want));
    }
    // Through the model: refused where the rule is the parameter's own, deferred to the
    // initialisation where it involves another one (a wheelbase too short for the seats).
    let mut m = LunarRoverChassis::new();
    assert!(
        m.set_real(index("x_seat"), 1.5)
            .unwrap_err()
            .contains("x_seat = 1.5")
    );
    m.set_real(index("wheelbase"), 0.2)
        .expect("checked with the other parameters later");
    let e = m.initialize(0.0, Interface::CoSimulation).unwrap_err();
    assert!(e.contains("x_seat = -0.15 is out of range"), "{e}");
    assert!(!m.is_running());
    m.set_real(index("x_seat"), 0.0).expect("on the short body");
    m.set_real(index("h_max"), 0.01)
        .expect("the declared maximum");
    let e = m.initialize(0.0, Interface::CoSimulation).unwrap_err();
    assert!(e.starts_with("h_max = 0.01 is out of range"), "{e}");
    m.set_real(index("h_max"), 1e-3).expect("a stable step");
    m.initialize(0.0, Interface::CoSimulation)
        .expect("initialises");
}

#[test]
fn only_the_accelerations_follow_a_new_input_at_a_communication_point() {
    let mut m = model_in_motion();
    let before = m.outputs().unwrap();
    m.set_real(index("F_RL"), 321.0).expect("input");
    let after = m.outputs().unwrap();
    for (name, x) in before.reals() {
        let y = after.get(name).unwrap();
        let direct = ["a_heave", "a_pitch", "a_roll", "a_seat_L", "a_seat_R"].contains(&name);
        assert_eq!(x != y, direct, "{name}: {x} -> {y}");
    }
    // Out of its declared range: refused, nothing changes.
    assert!(
        m.set_real(index("F_RL"), 1.5e7)
            .unwrap_err()
            .contains("F_RL")
    );
    assert_eq!(bits(&m.outputs().unwrap()), bits(&after));
}
