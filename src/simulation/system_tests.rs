//! System-level tests of the physics core (MODEL.md sections 1, 5, 7; the speed and accuracy targets).

use crate::dynamics::{self, NS};
use crate::outputs::Readout;
use crate::params::{ContactModel, Inputs, Params, RoadMethod};
use crate::road::RoadClass;
use crate::simulation::QuarterCarRun;
use crate::terramechanics::LoadLaw;

fn run(p: &Params, duration: f64, dt: f64) -> (QuarterCarRun, Vec<(f64, Readout)>) {
    let mut sim =
        QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("valid scenario");
    let n = (duration / dt).round() as usize;
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let t = i as f64 * dt;
        sim.advance(t, dt).expect("step");
        out.push((sim.time(), sim.outputs()));
    }
    (sim, out)
}

fn get(o: &Readout, name: &str) -> f64 {
    o.get(name).unwrap_or_else(|| panic!("no output {name}"))
}

#[test]
fn starts_at_static_equilibrium_for_every_contact_model() {
    for cm in ContactModel::ALL {
        let p = Params {
            contact_model: cm,
            ..Params::default()
        };
        // At rest (v = 0): with speed, the contact damping also sees the road's rate at t = 0.
        let rest = Inputs {
            v: 0.0,
            ..Inputs::default()
        };
        let sim =
            QuarterCarRun::start(&p.quarter_car().expect("valid parameters"), rest, 0.0).unwrap();
        let o = sim.outputs();
        let w = p.corner().static_load();
        assert!(
            (get(&o, "Fz") - w).abs() < 1e-6 * w,
            "{cm:?}: Fz {}",
            get(&o, "Fz")
        );
        assert!(
            get(&o, "a1").abs() < 1e-9 && get(&o, "a2").abs() < 1e-6,
            "{cm:?}"
        );
        assert_eq!(get(&o, "d"), 0.0);
        assert!(get(&o, "z0") > 0.0 && get(&o, "in_contact") == 1.0);
    }
}

#[test]
fn static_sinkage_of_each_load_law_matches_model_md() {
    let cases = [
        (LoadLaw::Paper, 1.62, 13.41e-3),
        (LoadLaw::Bekker, 1.62, 17.58e-3),
        (LoadLaw::WongReece, 1.62, 22.46e-3),
        (LoadLaw::Paper, 9.81, 44.6e-3),
    ];
    for (law, g, z0) in cases {
        let p = Params {
            load_law: law,
            g,
            ..Params::default()
        };
        let sim = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).unwrap();
        let got = sim.statics().z0;
        assert!((got - z0).abs() < 0.05e-3, "{law:?} g={g}: {got}");
        // The wheel sits at q(0) + r - z0.
        let o = sim.outputs();
        assert!((get(&o, "y2") - (get(&o, "q") + p.r - z0)).abs() < 0.05e-3);
    }
}

#[test]
fn linearised_modes_match_model_md() {
    // Soil, paper law: eigenvalues about -416 and -1.12 rad/s and a bounce mode at 2.12 Hz,
    // damping ratio 0.16; linearised soil stiffness 29 890 N/m.
    let sim =
        QuarterCarRun::new(&Params::default().quarter_car().expect("valid parameters")).unwrap();
    let st = sim.statics();
    assert!(
        (st.k_soil - 29_890.0).abs() < 0.005 * 29_890.0,
        "{}",
        st.k_soil
    );
    let mut reals: Vec<f64> = st
        .eigenvalues
        .iter()
        .filter(|e| e.1 == 0.0)
        .map(|e| e.0)
        .collect();
    reals.sort_by(f64::total_cmp);
    assert_eq!(reals.len(), 2, "{:?}", st.eigenvalues);
    assert!((reals[0] + 416.0).abs() < 0.01 * 416.0, "{reals:?}");
    assert!((reals[1] + 1.12).abs() < 0.01 * 1.12, "{reals:?}");
    let o = sim.outputs();
    assert!(
        (get(&o, "f_mode1") - 2.12).abs() < 0.01,
        "{}",
        get(&o, "f_mode1")
    );
    assert!((get(&o, "zeta_mode1") - 0.16).abs() < 0.005);
    // Rigid road with the wheel locked: the 1-DOF sprung mass, 1.028 Hz, damping ratio 2.97.
    let (mode, poles) = crate::modal::one_dof(150.0, 6260.0, 5753.0);
    assert!((mode.frequency - 1.028).abs() < 0.001 && (mode.damping_ratio - 2.97).abs() < 0.005);
    assert!((poles[0].re + 1.12).abs() < 0.01 && (poles[1].re + 37.2).abs() < 0.1);
}

#[test]
fn result_does_not_depend_on_how_the_caller_slices_time() {
    // Default scenario (class E, 10 km/h, 10 s) in 1 ms and 20 ms slices, and in slices that
    // are not multiples of the internal grid (1.3 ms): a_w RMS within 0.5 %, y1 within 1 % of
    // its peak-to-peak at common times.
    let p = Params::default();
    let (_, fine) = run(&p, 10.0, 1e-3);
    let (_, coarse) = run(&p, 10.0, 20e-3);
    let (_, odd) = run(&p, 9.1, 1.3e-3);
    let y1: Vec<f64> = fine.iter().map(|(_, o)| get(o, "y1")).collect();
    let p2p =
        y1.iter().cloned().fold(f64::MIN, f64::max) - y1.iter().cloned().fold(f64::MAX, f64::min);
    assert!(p2p > 0.01, "the road must excite the car: p2p {p2p}");
    for (other, label) in [(&coarse, "20 ms"), (&odd, "1.3 ms")] {
        let mut worst: f64 = 0.0;
        let mut common = 0;
        for (t, o) in other.iter() {
            let i = (t / 1e-3).round() as usize - 1;
            if ((i + 1) as f64 * 1e-3 - t).abs() > 1e-9 {
                continue; // no common time
            }
            common += 1;
            worst = worst.max((get(o, "y1") - y1[i]).abs());
        }
        assert!(common >= 60, "{label}: only {common} common times");
        assert!(
            worst < 0.01 * p2p,
            "{label}: worst y1 difference {worst} vs p2p {p2p}"
        );
        let (t_end, last) = other.last().unwrap();
        let i_end = (t_end / 1e-3).round() as usize - 1;
        let a = get(last, "a_w_rms");
        let b = get(&fine[i_end].1, "a_w_rms");
        assert!((a - b).abs() < 0.005 * b, "{label}: a_w_rms {a} vs {b}");
    }
    // Slices on the grid give the same state at common times, to rounding of the times.
    let (a, b) = (get(&fine[19].1, "y1"), get(&coarse[0].1, "y1"));
    assert!((a - b).abs() < 1e-12, "{a} vs {b}");
}

/// Total mechanical energy of the undamped system on a flat road: kinetic + spring + gravity
/// (the weight acts on the wheel in this formulation) + elastic soil energy int_0^z Fz dz.
fn energy(sim: &QuarterCarRun, p: &Params) -> f64 {
    let x = sim.state();
    let z = sim.contact_now().sinkage.max(0.0);
    let ks = p.contact().ks();
    let kz = (2.0 * p.r).sqrt() * p.b * ks; // paper law, F = 1
    let e = p.n + 1.5;
    0.5 * p.m1 * x[dynamics::V1].powi(2)
        + 0.5 * p.m2 * x[dynamics::V2].powi(2)
        + 0.5 * p.k * (x[dynamics::Y1] - x[dynamics::Y2]).powi(2)
        + p.corner().static_load() * x[dynamics::Y2]
        + kz * z.powf(e) / e
}

#[test]
fn undamped_soil_oscillation_conserves_energy() {
    let p = Params {
        c: 0.0,
        c_s: 0.0,
        road_method: RoadMethod::External,
        ..Params::default()
    };
    // Static with a 100 N pull on the sprung mass, then released.
    let mut sim = QuarterCarRun::start(
        &p.quarter_car().expect("valid parameters"),
        Inputs {
            f_ext: 100.0,
            ..Inputs::default()
        },
        0.0,
    )
    .unwrap();
    let e_eq = {
        let s0 = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).unwrap();
        energy(&s0, &p)
    };
    sim.set_inputs(Inputs::default()).unwrap();
    let e0 = energy(&sim, &p);
    let excess = e0 - e_eq;
    assert!(
        excess > 0.1,
        "displaced state must carry energy: {excess} J"
    );
    let mut worst: f64 = 0.0;
    let mut min_fz = f64::MAX;
    for i in 0..10_000 {
        sim.advance(i as f64 * 1e-3, 1e-3).unwrap();
        worst = worst.max((energy(&sim, &p) - e0).abs());
        min_fz = min_fz.min(sim.contact_now().fz);
    }
    assert!(
        min_fz > 0.0,
        "stays in contact (smooth law), min Fz {min_fz}"
    );
    assert!(
        worst < 1e-6 * excess,
        "energy drift {worst} J of {excess} J oscillation energy"
    );
    assert!(worst / e0.abs() < 1e-6);
}

#[test]
fn harsh_roads_never_give_negative_force_or_nan() {
    for (class, speed) in [(RoadClass::E, 5.0), (RoadClass::H, 5.0)] {
        for cm in ContactModel::ALL {
            let p = Params {
                contact_model: cm,
                road_class: class,
                ..Params::default()
            };
            let mut sim = QuarterCarRun::start(
                &p.quarter_car().expect("valid parameters"),
                Inputs {
                    v: speed,
                    ..Inputs::default()
                },
                0.0,
            )
            .unwrap();
            for i in 0..5000 {
                sim.advance(i as f64 * 2e-3, 2e-3).unwrap();
                let o = sim.outputs();
                assert!(o.first_non_finite().is_none(), "{cm:?} {class:?}: {o:?}");
                assert!(get(&o, "Fz") >= 0.0);
            }
            let o = sim.outputs();
            assert!(
                get(&o, "airborne_fraction") > 0.0,
                "{cm:?} {class:?} never airborne"
            );
            assert!(get(&o, "a_w_rms") > 0.0 && get(&o, "vdv") > 0.0 && get(&o, "mtvv") > 0.0);
        }
    }
}

#[test]
fn metrics_are_consistent() {
    let (sim, out) = run(&Params::default(), 10.0, 1e-3);
    let o = sim.outputs();
    // RMS from the integrated states against the RMS of the 1 ms samples of the same signals.
    let n = out.len() as f64;
    let sample_rms =
        |name: &str| (out.iter().map(|(_, o)| get(o, name).powi(2)).sum::<f64>() / n).sqrt();
    for (metric, signal) in [("a_w_rms", "a_w"), ("a_rms", "a1"), ("d_rms", "d")] {
        let a = get(&o, metric);
        let b = sample_rms(signal);
        assert!((a - b).abs() < 0.02 * b, "{metric} {a} vs sampled {b}");
    }
    let peak = out
        .iter()
        .map(|(_, o)| get(o, "a_w").abs())
        .fold(0.0, f64::max);
    assert!(get(&o, "crest_factor") >= peak / get(&o, "a_w_rms") - 1e-9);
    assert!(
        get(&o, "mtvv") >= get(&o, "a_w_rms"),
        "MTVV is at least the overall RMS here"
    );
    let air = out
        .iter()
        .filter(|(_, o)| get(o, "in_contact") == 0.0)
        .count() as f64
        / n;
    assert!((get(&o, "airborne_fraction") - air).abs() < 0.02, "{air}");
    assert!(get(&o, "dlc") > 0.0 && get(&o, "z_peak") >= get(&o, "z_rms"));
    let vdv4: f64 = out.iter().map(|(_, o)| get(o, "a_w").powi(4) * 1e-3).sum();
    assert!((get(&o, "vdv") - vdv4.powf(0.25)).abs() < 0.02 * get(&o, "vdv"));
}

#[test]
fn state_round_trips_through_bytes() {
    for cm in [ContactModel::Soil, ContactModel::SoilHysteretic] {
        for method in [RoadMethod::Ar1, RoadMethod::TimeFilter] {
            let p = Params {
                contact_model: cm,
                road_method: method,
                ..Params::default()
            };
            let (mut a, _) = run(&p, 1.0, 1e-3);
            let mut w = crate::codec::ByteWriter::new();
            a.save(&mut w);
            let mut b = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).unwrap();
            b.restore(&mut crate::codec::ByteReader::new(&w.buf))
                .unwrap();
            for i in 0..500 {
                let t = 1.0 + i as f64 * 1e-3;
                a.advance(t, 1e-3).unwrap();
                b.advance(t, 1e-3).unwrap();
            }
            let (sa, sb): (&[f64; NS], &[f64; NS]) = (a.state(), b.state());
            assert_eq!(sa, sb, "{cm:?} {method:?}");
            assert_eq!(a.outputs(), b.outputs());
            // Truncated data is rejected and leaves the simulation unchanged.
            let before = b.outputs();
            assert!(
                b.restore(&mut crate::codec::ByteReader::new(
                    &w.buf[..w.buf.len() - 3]
                ))
                .is_err()
            );
            assert_eq!(b.outputs(), before);
        }
    }
}

#[test]
fn every_road_method_runs_and_external_road_moves_the_wheel() {
    for method in RoadMethod::ALL {
        let p = Params {
            road_method: method,
            ..Params::default()
        };
        let (sim, _) = run(&p, 1.0, 1e-3);
        assert!(sim.outputs().first_non_finite().is_none(), "{method:?}");
    }
    let p = Params {
        road_method: RoadMethod::External,
        ..Params::default()
    };
    let mut sim = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).unwrap();
    let y0 = sim.state()[dynamics::Y2];
    sim.advance(0.0, 0.5).unwrap();
    assert!(
        (sim.state()[dynamics::Y2] - y0).abs() < 1e-9,
        "flat road: the wheel stays put"
    );
    sim.set_inputs(Inputs {
        q_ext: 0.05,
        ..Inputs::default()
    })
    .unwrap();
    sim.advance(0.5, 3.0).unwrap();
    let dy = sim.state()[dynamics::Y2] - y0;
    assert!(
        (dy - 0.05).abs() < 1e-3,
        "a 50 mm step lifts the wheel 50 mm: {dy}"
    );
}

/// Writes the physics core's own default run (DefaultExperiment: 0..10 s in 1 ms steps) to
/// `target/core_reference/default.csv`, which the Python suite compares with the FMU run by
/// fmpy; also checks the file reads back to the same numbers.
#[test]
fn writes_core_reference_of_the_default_experiment() {
    let (_, out) = run(&Params::default(), 10.0, 1e-3);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/core_reference");
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from("time,y1,y2,Fz,a_w_rms\n");
    for (t, o) in &out {
        csv.push_str(&format!(
            "{t:?},{:?},{:?},{:?},{:?}\n",
            get(o, "y1"),
            get(o, "y2"),
            get(o, "Fz"),
            get(o, "a_w_rms")
        ));
    }
    let path = dir.join("default.csv");
    std::fs::write(&path, &csv).unwrap();
    let back = std::fs::read_to_string(&path).unwrap();
    let last: Vec<f64> = back
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(last[0], out.last().unwrap().0);
    assert_eq!(last[4], get(&out.last().unwrap().1, "a_w_rms"));
    assert_eq!(back.lines().count(), 10_001);
}

/// Robustness: the harshest supported case, class H road at 18 km/h, for each contact model
/// with the stiff and the soft end of every parameter's studied range (MODEL.md sections 6 and
/// 8, the soil presets), never yields NaN or Inf in any output, and Fz is never negative. A run
/// that cannot continue must stop with an error and leave finite outputs.
#[test]
fn extremes_of_every_parameter_range_stay_finite_on_the_harshest_road() {
    use crate::terramechanics::SoilPreset;
    type Tweak = (&'static str, fn(&mut Params));
    let tweaks: Vec<Tweak> = vec![
        ("nominal", |_| {}),
        ("r = 0.15", |p| p.r = 0.15),
        ("r = 0.5", |p| p.r = 0.5),
        ("b = 0.1", |p| p.b = 0.1),
        ("b = 0.3", |p| p.b = 0.3),
        ("m1 = 50", |p| p.m1 = 50.0),
        ("m1 = 400", |p| p.m1 = 400.0),
        ("m2 = 5", |p| p.m2 = 5.0),
        ("m2 = 50", |p| p.m2 = 50.0),
        ("k = 3000", |p| p.k = 3000.0),
        ("k = 60000", |p| p.k = 60_000.0),
        ("c = 0", |p| p.c = 0.0),
        ("c = 20000", |p| p.c = 20_000.0),
        ("g = 9.81", |p| p.g = 9.81),
        ("n = 0.5", |p| p.n = 0.5),
        ("n = 2", |p| p.n = 2.0),
        ("c_s = 2000", |p| p.c_s = 2000.0),
        ("kt = 1e5", |p| p.kt = 1e5),
        ("kt = 2e7", |p| p.kt = 2e7),
        ("zeta_t = 0", |p| p.zeta_t = 0.0),
        ("zeta_t = 1", |p| p.zeta_t = 1.0),
        ("K_e = 1e6", |p| p.k_e = 1e6),
        ("K_e = 1e9", |p| p.k_e = 1e9),
        ("bekker", |p| p.load_law = LoadLaw::Bekker),
        ("wong_reece s", |p| p.load_law = LoadLaw::WongReece),
        ("quadrature", |p| p.load_law = LoadLaw::WongReeceQuadrature),
        ("harmonic road", |p| p.road_method = RoadMethod::Harmonic),
        ("time filter", |p| p.road_method = RoadMethod::TimeFilter),
    ];
    let mut runs = 0;
    for cm in ContactModel::ALL {
        let mut cases: Vec<(String, Params)> = tweaks
            .iter()
            .map(|(label, tweak)| {
                let mut p = Params {
                    contact_model: cm,
                    road_class: RoadClass::H,
                    ..Params::default()
                };
                tweak(&mut p);
                (label.to_string(), p)
            })
            .collect();
        for preset in SoilPreset::NAMED {
            cases.push((
                format!("{preset:?}"),
                Params {
                    contact_model: cm,
                    road_class: RoadClass::H,
                    soil_preset: preset,
                    ..Params::default()
                },
            ));
        }
        for (label, p) in cases {
            let inputs = Inputs {
                v: 5.0,
                s: 0.3,
                ..Inputs::default()
            };
            let mut sim =
                QuarterCarRun::start(&p.quarter_car().expect("valid parameters"), inputs, 0.0)
                    .unwrap_or_else(|e| panic!("{cm:?} {label}: {e}"));
            runs += 1;
            for i in 0..1000 {
                let t = i as f64 * 2e-3;
                let step = sim.advance(t, 2e-3);
                let o = sim.outputs();
                let bad: Vec<&str> = o
                    .reals()
                    .filter(|(_, v)| !v.is_finite())
                    .map(|(n, _)| n)
                    .collect();
                assert!(
                    bad.is_empty(),
                    "{cm:?} {label} at t = {t}: non-finite {bad:?}"
                );
                assert!(get(&o, "Fz") >= 0.0, "{cm:?} {label}: Fz < 0");
                if let Err(e) = step {
                    // Allowed only as a clean stop with finite outputs (checked above).
                    panic!("{cm:?} {label}: step failed at t = {t}: {e}");
                }
            }
        }
    }
    assert!(runs >= 3 * 35, "{runs} runs");
}

/// A contact too stiff for h_max is refused with an error naming h_max and the largest step that
/// works (nothing is clamped); with that step the run is stable and finite.
#[test]
fn too_stiff_for_h_max_is_an_error_that_names_the_step_that_works() {
    let stiff = Params {
        contact_model: ContactModel::Rigid,
        kt: 1e10,
        ..Params::default()
    };
    let e = QuarterCarRun::new(&stiff.quarter_car().expect("valid parameters"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("h_max = 0.001") && e.contains("reduce h_max"),
        "{e}"
    );
    let limit: f64 = e
        .split("h_max <= ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no limit in '{e}'"));
    let ok = Params {
        h_max: limit * 0.9,
        ..stiff.clone()
    };
    let mut sim = QuarterCarRun::new(&ok.quarter_car().expect("valid parameters")).unwrap();
    for i in 0..200 {
        sim.advance(i as f64 * 1e-3, 1e-3).unwrap();
    }
    let o = sim.outputs();
    assert!(o.first_non_finite().is_none());
    assert!(get(&o, "y2").abs() < 1.0, "stable: y2 = {}", get(&o, "y2"));
    // The hysteretic soil's elastic nodes count too.
    let hyst = Params {
        contact_model: ContactModel::SoilHysteretic,
        k_e: 1e12,
        ..Params::default()
    };
    let e = QuarterCarRun::new(&hyst.quarter_car().expect("valid parameters"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("h_max"), "{e}");
}

#[test]
fn a_refused_advance_leaves_the_simulation_exactly_as_it_was() {
    // Every contact model and road method, short and long communication steps (the long ones
    // wrap the running-RMS ring and trim the soil's node window): an advance refused after it
    // completed (by its acceptance check) must leave a simulation that continues bit for bit
    // like one that never tried.
    let bits = |o: &Readout| o.bits();
    for cm in ContactModel::ALL {
        for rm in RoadMethod::ALL {
            let p = Params {
                contact_model: cm,
                road_method: rm,
                rms_window: 0.2,
                ..Params::default()
            };
            let mut tried =
                QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
            let mut plain =
                QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
            let mut t = 0.0;
            for (i, h) in [1e-3, 0.25, 3.7e-4, 1.3, 1e-3, 0.02, 25.0, 1e-3]
                .into_iter()
                .enumerate()
            {
                let refused = tried.advance_checked(t, h, |s| {
                    assert!(s.time() > t);
                    Err(crate::error::SimError::Step("refused by the test".into()))
                });
                assert!(refused.is_err());
                assert_eq!(tried.time(), t, "{cm:?}/{rm:?} step {i}");
                assert_eq!(
                    bits(&tried.outputs()),
                    bits(&plain.outputs()),
                    "{cm:?}/{rm:?} {i}"
                );
                tried.advance(t, h).expect("step");
                plain.advance(t, h).expect("step");
                t += h;
                assert_eq!(tried.time().to_bits(), plain.time().to_bits());
                assert_eq!(
                    tried.state().map(f64::to_bits),
                    plain.state().map(f64::to_bits)
                );
                assert_eq!(
                    bits(&tried.outputs()),
                    bits(&plain.outputs()),
                    "{cm:?}/{rm:?} after step {i} to {t}"
                );
            }
        }
    }
}

#[test]
fn a_step_that_overflows_names_the_state_and_changes_nothing() {
    // A sprung mass 1e300 m above the wheel: finite, but the squared acceleration of the next
    // step is not (injected: no valid setting of the parameters and inputs gets there).
    let p = Params::default();
    let mut sim = QuarterCarRun::new(&p.quarter_car().expect("valid parameters")).expect("start");
    sim.advance(0.0, 0.01).expect("step");
    sim.inject_state(dynamics::Y1, 1e300);
    let before = sim.outputs();
    let state = *sim.state();
    let e = sim.advance(0.01, 0.01).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("is not a finite number after the internal step from t = 0.01 s"),
        "{msg}"
    );
    assert!(msg.starts_with("integral of a"), "{msg}");
    assert_eq!(sim.time(), 0.01);
    assert_eq!(sim.state().map(f64::to_bits), state.map(f64::to_bits));
    assert_eq!(sim.outputs().bits(), before.bits());
}
