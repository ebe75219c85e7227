//! Tests of `wheel`: the static sinkage, load and stiffness tables of MODEL.md against
//! [`WheelSoil`], the exact partials against finite differences, and the range checks.

use super::super::soil::SoilPreset;
use super::*;

const W_MOON: f64 = 165.0 * 1.62;
const W_EARTH: f64 = 165.0 * 9.81;

fn rover(law: LoadLaw) -> WheelSoil {
    let soil = SoilPreset::LunarNominal.soil(0.0178).expect("named preset");
    WheelSoil::try_new(0.41, 0.23, soil, 0.43, 0.32, law).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn ks_and_quarter_load() {
    assert!((W_MOON - 267.3).abs() < 1e-9);
    assert!((rover(LoadLaw::Paper).ks() - 826_087.0).abs() < 0.5);
}

#[test]
fn static_sinkage_table_1() {
    let cases = [
        (LoadLaw::Paper, 13.41),
        (LoadLaw::Bekker, 17.58),
        (LoadLaw::WongReece, 22.46),
    ];
    for (law, mm) in cases {
        let w = rover(law);
        let z0 = w.static_sinkage(W_MOON, 0.0).unwrap();
        assert!((z0 * 1e3 - mm).abs() < 0.05, "{law:?}: {} mm", z0 * 1e3);
        assert!(rel(w.vertical_load(z0, 0.0), W_MOON) < 1e-12);
    }
    let earth = rover(LoadLaw::Paper).static_sinkage(W_EARTH, 0.0).unwrap();
    assert!((earth * 1e3 - 44.6).abs() < 0.05, "{} mm", earth * 1e3);
    // Quadrature: 22.50 mm, 0.04 mm deeper than the closed form.
    let q = rover(LoadLaw::WongReeceQuadrature);
    let zq = q.static_sinkage(W_MOON, 0.0).unwrap();
    assert!((zq * 1e3 - 22.50).abs() < 0.01, "{} mm", zq * 1e3);
    assert!(rel(q.vertical_load(zq, 0.0), W_MOON) < 1e-10);
}

#[test]
fn vertical_load_table_section_7() {
    let table = [
        (LoadLaw::Paper, [60.8, 172.1, 486.6]),
        (LoadLaw::Bekker, [40.6, 114.7, 324.4]),
        (LoadLaw::WongReece, [28.1, 79.4, 224.7]),
    ];
    let zs = [0.005, 0.01, 0.02];
    for (law, values) in table {
        let w = rover(law);
        for (z, v) in zs.iter().zip(values) {
            let f = w.vertical_load(*z, 0.0);
            assert!(rel(f, v) < 0.005, "{law:?} z={z}: {f} vs {v}");
        }
    }
    // The table's quadrature column is the normal stress alone (eq. 9 corrected) ...
    let q = rover(LoadLaw::WongReeceQuadrature);
    let quad = [28.0, 78.9, 221.8];
    for (z, v) in zs.iter().zip(quad) {
        let f = q.normal_vertical_load(*z, 0.0);
        assert!(rel(f, v) < 0.005, "normal only z={z}: {f} vs {v}");
    }
    // ... eq. 8 adds the shear's vertical component: 28.01 / 79.12 / 223.82 N, up to 0.9 %.
    for (z, v) in zs.iter().zip(quad) {
        let f = q.vertical_load(*z, 0.0);
        assert!(
            rel(f, v) < 0.01 && f > q.normal_vertical_load(*z, 0.0),
            "z={z}: {f}"
        );
    }
    let closed = rover(LoadLaw::WongReece);
    for i in 1..=40 {
        let z = 0.0005 * i as f64;
        let (fq, fc) = (q.vertical_load(z, 0.0), closed.vertical_load(z, 0.0));
        assert!(rel(fq, fc) < 0.015, "z={z}: quadrature {fq} vs closed {fc}");
    }
}

#[test]
fn linearised_stiffness() {
    let cases = [
        (LoadLaw::Paper, 29_890.0),
        (LoadLaw::Bekker, 22_811.0),
        (LoadLaw::WongReece, 17_855.0),
    ];
    for (law, k_ref) in cases {
        let w = rover(law);
        let z0 = w.static_sinkage(W_MOON, 0.0).unwrap();
        let (f, k) = w.vertical_load_and_stiffness(z0, 0.0);
        assert!(rel(f, W_MOON) < 1e-12);
        assert!(rel(k, k_ref) < 0.005, "{law:?}: {k} vs {k_ref}");
    }
}

#[test]
fn stiffness_matches_finite_difference() {
    for preset in [
        SoilPreset::LunarNominal,
        SoilPreset::ClayeySoil,
        SoilPreset::Snow,
    ] {
        let soil = preset.soil(0.0178).expect("named preset");
        for law in LoadLaw::ALL {
            let w = WheelSoil::new(0.41, 0.23, soil, 0.43, 0.32, law);
            for z in [0.001, 0.01, 0.05, 0.3, 0.4099, 0.5] {
                for s in [-0.4, 0.0, 0.6] {
                    let h = 1e-6 * z;
                    let fd = (w.vertical_load(z + h, s) - w.vertical_load(z - h, s)) / (2.0 * h);
                    let (f, k) = w.vertical_load_and_stiffness(z, s);
                    assert_eq!(f, w.vertical_load(z, s));
                    assert!(
                        rel(k, fd) < 1e-5,
                        "{preset:?} {law:?} z={z} s={s}: {k} vs fd {fd}"
                    );
                }
            }
        }
    }
}

#[test]
fn partials_are_exact_and_values_bitwise() {
    for preset in [
        SoilPreset::LunarNominal,
        SoilPreset::LeteSand,
        SoilPreset::Snow,
    ] {
        let soil = preset.soil(0.0178).expect("named preset");
        for law in LoadLaw::ALL {
            let w = WheelSoil::new(0.41, 0.23, soil, 0.43, 0.32, law);
            for z in [0.002, 0.013, 0.05, 0.3, 0.5] {
                for s in [-0.7, -0.2, 0.15, 0.6] {
                    let p = w.vertical_load_partials(z, s);
                    assert_eq!(p.value.to_bits(), w.vertical_load(z, s).to_bits());
                    // Beyond r the load carries k_r, a difference over 1e-4*r whose rounding
                    // a slip difference amplifies: a larger, fourth-order slip stencil.
                    let (hz, hs) = (1e-7 * z, if z > 0.41 { 1e-3 } else { 1e-6 });
                    let fz = (w.vertical_load(z + hz, s) - w.vertical_load(z - hz, s)) / (2.0 * hz);
                    let l = |ds: f64| w.vertical_load(z, s + ds);
                    let fs = (8.0 * (l(hs) - l(-hs)) - (l(2.0 * hs) - l(-2.0 * hs))) / (12.0 * hs);
                    let tol = |x: f64| 1e-6 * x.abs() + 1e-9 * p.value / z;
                    assert!(
                        (p.dz - fz).abs() < tol(fz),
                        "{law:?} z={z} s={s}: {p:?} {fz}"
                    );
                    assert!(
                        (p.ds - fs).abs() < tol(fs) + 1e-9 * p.value,
                        "{law:?} z={z} s={s}: {p:?} {fs}"
                    );
                    let rc = w.compaction_resistance_slope(z);
                    let rfd = (w.compaction_resistance(z + hz) - w.compaction_resistance(z - hz))
                        / (2.0 * hz);
                    assert!((rc - rfd).abs() < 1e-6 * rfd);
                    let f = w.wong_reece_forces(z, s);
                    let q = w.wong_reece_forces_partials(z, s);
                    assert_eq!(q.drawbar_pull.value.to_bits(), f.drawbar_pull.to_bits());
                    assert_eq!(q.torque.value.to_bits(), f.torque.to_bits());
                    assert_eq!(q.vertical_load.value.to_bits(), f.vertical_load.to_bits());
                    let g = |z: f64, s: f64| w.wong_reece_forces(z, s);
                    let d_z = (g(z + hz, s).drawbar_pull - g(z - hz, s).drawbar_pull) / (2.0 * hz);
                    let d_s = (g(z, s + 1e-6).torque - g(z, s - 1e-6).torque) / 2e-6;
                    let (sd, st) = (f.drawbar_pull.abs() / z, f.torque.abs());
                    assert!(
                        (q.drawbar_pull.dz - d_z).abs() < 1e-6 * d_z.abs() + 1e-9 * sd,
                        "{law:?} z={z} s={s}: {q:?} {d_z}"
                    );
                    assert!(
                        (q.torque.ds - d_s).abs() < 1e-6 * d_s.abs() + 1e-9 * st,
                        "{law:?} z={z} s={s}: {q:?} {d_s}"
                    );
                }
            }
            assert_eq!(w.vertical_load_partials(-1e-3, 0.2), SoilPartials::ZERO);
        }
    }
}

#[test]
fn drawbar_pull_and_torque_follow_slip() {
    let w = rover(LoadLaw::WongReeceQuadrature);
    let z = 0.015;
    let mut last = f64::NEG_INFINITY;
    // Rises monotonically up to s = 0.55 (43.7 N), see the module report for s > 0.55.
    for i in 0..=11 {
        let dp = w.wong_reece_forces(z, 0.05 * i as f64).drawbar_pull;
        assert!(dp > last, "s={}: {dp} <= {last}", 0.05 * i as f64);
        last = dp;
    }
    let brake = w.wong_reece_forces(z, -0.3);
    let drive = w.wong_reece_forces(z, 0.3);
    assert!(brake.drawbar_pull < 0.0 && drive.drawbar_pull > 0.0);
    assert!(brake.torque < 0.0 && drive.torque > 0.0);
    let full_lock = w.wong_reece_forces(z, -1.0);
    assert!(full_lock.torque < 0.0 && full_lock.drawbar_pull < brake.drawbar_pull * 0.5);
    assert!(full_lock.vertical_load > 0.0);
}

#[test]
fn compaction_resistance_formula() {
    for preset in [
        SoilPreset::LunarNominal,
        SoilPreset::ClayeySoil,
        SoilPreset::Snow,
    ] {
        let w = WheelSoil::new(
            0.41,
            0.23,
            preset.soil(0.0178).expect("named preset"),
            0.43,
            0.32,
            LoadLaw::Paper,
        );
        let n = w.soil().n;
        for z in [0.003, 0.02, 0.1] {
            // Rc is the work of the pressure b*ks*z^n per unit travel: integral_0^z.
            // u = z v^2 removes the u^n endpoint behaviour for the reference quadrature.
            let work = super::super::quadrature::integrate(
                |v: f64| w.b() * w.ks() * math::powf(z * v * v, n) * 2.0 * z * v,
                0.0,
                1.0,
            );
            let rc = w.compaction_resistance(z);
            assert!(rel(rc, work) < 1e-6, "{preset:?} z={z}: {rc} vs {work}");
        }
        assert_eq!(w.compaction_resistance(0.0), 0.0);
        assert_eq!(w.compaction_resistance(-0.01), 0.0);
    }
    let rc = rover(LoadLaw::Bekker).compaction_resistance(0.02);
    assert!((rc - 0.23 * 826_087.0 * 0.0004 / 2.0).abs() < 0.01, "{rc}");
}

#[test]
fn every_preset_sinks_finitely() {
    for preset in SoilPreset::NAMED {
        for law in LoadLaw::ALL {
            let w = WheelSoil::try_new(
                0.41,
                0.23,
                preset.soil(0.0178).expect("named preset"),
                0.43,
                0.32,
                law,
            )
            .unwrap();
            for s in [0.0, 0.5] {
                let z0 = w.static_sinkage(W_MOON, s).unwrap();
                assert!(z0 > 0.0 && z0 < 0.41, "{preset:?} {law:?}: {z0}");
                assert!(rel(w.vertical_load(z0, s), W_MOON) < 1e-9);
            }
        }
    }
}

#[test]
fn general_exponents() {
    for n in [0.5, 1.6] {
        let soil = Soil {
            n,
            ..SoilPreset::LunarNominal.soil(0.0178).expect("named preset")
        };
        let closed = WheelSoil::try_new(0.41, 0.23, soil, 0.43, 0.32, LoadLaw::WongReece).unwrap();
        let quad = WheelSoil::new(0.41, 0.23, soil, 0.43, 0.32, LoadLaw::WongReeceQuadrature);
        let bekker = WheelSoil::new(0.41, 0.23, soil, 0.43, 0.32, LoadLaw::Bekker);
        let expect_f = wong_reece_load_factor(n, 0.43 + 0.32 * 0.2);
        assert_eq!(closed.load_factor(0.2), expect_f);
        assert_eq!(closed.load_factor(-0.2), expect_f);
        assert_eq!(bekker.load_factor(0.7), bekker_load_factor(n));
        let mut last = 0.0;
        for i in 1..=20 {
            let z = 0.001 * i as f64;
            let (fc, fq) = (closed.vertical_load(z, 0.0), quad.vertical_load(z, 0.0));
            assert!(fq > last && rel(fq, fc) < 0.03, "n={n} z={z}: {fq} vs {fc}");
            last = fq;
        }
        for w in [&closed, &quad, &bekker] {
            let z0 = w.static_sinkage(W_MOON, 0.1).unwrap();
            assert!(z0 > 0.0 && z0 < 0.41);
            assert!(rel(w.vertical_load(z0, 0.1), W_MOON) < 1e-10);
        }
    }
}

#[test]
fn slip_cache_is_transparent() {
    let soil = SoilPreset::LeteSand.soil(0.0178).expect("named preset");
    let w = WheelSoil::new(0.41, 0.23, soil, 0.43, 0.32, LoadLaw::WongReece);
    let z = 0.01;
    let a = w.vertical_load(z, 0.3);
    let b = w.vertical_load(z, 0.0);
    assert!(a < b);
    assert_eq!(w.vertical_load(z, -0.3), a);
    assert_eq!(w.vertical_load(z, 0.0), b);
    let fresh = WheelSoil::new(0.41, 0.23, soil, 0.43, 0.32, LoadLaw::WongReece);
    assert_eq!(fresh.vertical_load(z, 0.3), a);
}

#[test]
fn beyond_the_radius_and_out_of_contact() {
    let q = rover(LoadLaw::WongReeceQuadrature);
    let r = 0.41;
    let below = q.vertical_load(r - 1e-9, 0.0);
    let at = q.vertical_load(r, 0.0);
    let above = q.vertical_load(r + 1e-9, 0.0);
    assert!(below <= at && at <= above && rel(above, below) < 1e-6);
    let mut last = at;
    for i in 1..=10 {
        let f = q.vertical_load(r + 0.05 * i as f64, 0.0);
        assert!(f.is_finite() && f > last);
        last = f;
    }
    let deep = q.wong_reece_forces(0.6, 0.2);
    assert!(deep.vertical_load.is_finite() && deep.drawbar_pull.is_finite());
    for law in LoadLaw::ALL {
        let w = rover(law);
        assert_eq!(w.vertical_load(0.0, 0.1), 0.0);
        assert_eq!(w.vertical_load(-0.1, 0.1), 0.0);
        assert_eq!(w.vertical_load_and_stiffness(-0.1, 0.1), (0.0, 0.0));
        assert_eq!(w.wong_reece_forces(-0.1, 0.1), WongReeceForces::ZERO);
        assert_eq!(w.static_sinkage(0.0, 0.0), Ok(0.0));
        let err = w.static_sinkage(1e6, 0.0).unwrap_err();
        assert!(err.contains("radius") && err.contains(law.name()), "{err}");
        assert!(w.static_sinkage(-1.0, 0.0).unwrap_err().contains("weight"));
        assert!(w.static_sinkage(100.0, 1.5).unwrap_err().contains("slip"));
    }
}

#[test]
fn try_new_rejects_out_of_range() {
    let soil = SoilPreset::LunarNominal.soil(0.0178).expect("named preset");
    let law = LoadLaw::Paper;
    let cases = [
        (WheelSoil::try_new(0.0, 0.23, soil, 0.43, 0.32, law), "r ="),
        (WheelSoil::try_new(0.41, -1.0, soil, 0.43, 0.32, law), "b ="),
        (
            WheelSoil::try_new(0.41, 0.23, soil, 0.8, 0.32, law),
            "c1 + c2",
        ),
        (
            WheelSoil::try_new(0.41, 0.23, soil, -0.1, 0.32, law),
            "c1 =",
        ),
        (
            WheelSoil::try_new(f64::NAN, 0.23, soil, 0.43, 0.32, law),
            "r =",
        ),
        (
            WheelSoil::try_new(0.41, 0.23, Soil { n: 3.0, ..soil }, 0.43, 0.32, law),
            "n =",
        ),
        (
            WheelSoil::try_new(0.41, 0.23, Soil { kc: -1e6, ..soil }, 0.43, 0.32, law),
            "ks",
        ),
    ];
    for (result, name) in cases {
        let err = result.unwrap_err();
        assert!(err.contains(name), "{err} should contain {name}");
    }
}
