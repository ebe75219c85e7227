//! `LunarRover.ssp`, the rover as a system of five FMUs (one `LunarRoverChassis`, four
//! `LunarRoverCorner`s, `lunar_rover::rover::system`), and the `rover` command: builds the
//! FMUs and the SSP, runs the system through the importer's Jacobi master (ecos' and fmpy's
//! algorithm) and the monolithic rover (`lunar_rover::rover::Rover`) of the same vehicle, and
//! reports their agreement as the communication step shrinks, the speed of both, a CSV and a
//! plot.

use crate::{Paths, fmu_zip, svg};
use fmi2_importer::FmuLibrary;
use fmi2_importer::archive;
use fmi2_importer::master::{LoadedFmu, Master};
use lunar_rover::rover::body::{PITCH, ROLL};
use lunar_rover::rover::system::{
    CHASSIS, CHASSIS_IDENTIFIER, CORNER_IDENTIFIER, PARAMETER_SET, RoverSetup,
};
use lunar_rover::rover::{Rover, body_state};
use model_description::schema::FmiModelDescription;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The two SSPs packaging writes: the default rover, and the same with the decoupled body
/// (`Body::decoupled`): (file stem, label of its reference columns).
pub const VARIANTS: [(&str, &str); 2] = [
    ("LunarRover", "rover"),
    ("LunarRover_decoupled", "rover_decoupled"),
];

/// The setup of variant `k` of [`VARIANTS`].
pub fn variant(k: usize) -> RoverSetup {
    let setup = RoverSetup::default();
    if k == 0 { setup } else { setup.decoupled() }
}

/// Where the SSP of variant `stem` is written.
pub fn ssp_path(paths: &Paths, stem: &str) -> PathBuf {
    paths.target.join("fmu").join(format!("{stem}.ssp"))
}

/// The model description inside the FMU at `fmu`.
pub fn description_of(fmu: &Path) -> Result<FmiModelDescription, String> {
    let xml = archive::read_entry(fmu, "modelDescription.xml")?;
    let xml = String::from_utf8(xml).map_err(|e| format!("{}: {e}", fmu.display()))?;
    FmiModelDescription::from_xml(&xml).map_err(|e| format!("{}: {e}", fmu.display()))
}

/// Writes `LunarRover.ssp` of `setup`: its `SystemStructure.ssd` at the root and the FMUs
/// (`fmus`: modelIdentifier and path) under `resources/`.
pub fn write_ssp(
    path: &Path,
    setup: &RoverSetup,
    fmus: &[(&'static str, PathBuf)],
) -> Result<(), String> {
    let descriptions = fmus
        .iter()
        .map(|(id, p)| description_of(p).map(|d| (*id, d)))
        .collect::<Result<Vec<_>, String>>()?;
    let ssd = setup.system()?.ssd(&descriptions)?;
    let mut entries = vec![fmu_zip::Entry {
        name: "SystemStructure.ssd".into(),
        data: ssd.into_bytes(),
    }];
    for (id, p) in fmus {
        entries.push(fmu_zip::Entry {
            name: format!("resources/{id}.fmu"),
            data: std::fs::read(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?,
        });
    }
    fmu_zip::write_zip_checked(path, &entries)
}

/// Where the monolithic reference of the SSPs is written.
pub fn reference_path(paths: &Paths) -> PathBuf {
    paths.target.join("fmu").join("LunarRover_reference.csv")
}

/// Writes the monolithic rover's heave (m), pitch and roll (rad) of both [`VARIANTS`] to
/// `path` as CSV (columns `heave_<label>`, ...), every 10 ms to the setups' stop time: what a
/// master of the SSPs is checked against.
pub fn write_reference(path: &Path) -> Result<(), String> {
    let every = 0.01;
    let runs = (0..VARIANTS.len())
        .map(|k| {
            let setup = variant(k);
            monolithic(&setup, setup.stop, every).map(|(m, _)| m)
        })
        .collect::<Result<Vec<_>, String>>()?;
    let mut csv = String::from("time");
    for (_, label) in VARIANTS {
        csv.push_str(&format!(",heave_{label},pitch_{label},roll_{label}"));
    }
    csv.push('\n');
    for (k, t) in runs[0].t.iter().enumerate() {
        csv.push_str(&format!("{t:?}"));
        for m in &runs {
            let x = m.hpr[k];
            csv.push_str(&format!(",{:?},{:?},{:?}", x[0], x[1], x[2]));
        }
        csv.push('\n');
    }
    std::fs::write(path, csv).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Builds the SSPs of [`VARIANTS`] from the FMUs at `chassis` and `corner`, and their
/// monolithic reference.
pub fn build(paths: &Paths, chassis: &Path, corner: &Path) -> Result<(), String> {
    for (k, (stem, _)) in VARIANTS.iter().enumerate() {
        let ssp = ssp_path(paths, stem);
        write_ssp(
            &ssp,
            &variant(k),
            &[
                (CHASSIS_IDENTIFIER, chassis.to_path_buf()),
                (CORNER_IDENTIFIER, corner.to_path_buf()),
            ],
        )?;
        println!("ssp: {}", ssp.display());
    }
    let reference = reference_path(paths);
    write_reference(&reference)?;
    println!("reference: {}", reference.display());
    Ok(())
}

/// An unpacked FMU, loaded.
pub struct Unpacked {
    /// modelIdentifier.
    pub identifier: &'static str,
    /// Its library.
    pub library: FmuLibrary,
    /// Its model description.
    pub description: FmiModelDescription,
    /// `file://` URI of its resources.
    pub resources: String,
}

/// Unpacks the FMU `fmu` of `identifier` below `dir` and loads its library.
pub fn unpack_fmu(identifier: &'static str, fmu: &Path, dir: &Path) -> Result<Unpacked, String> {
    let dest = dir.join(identifier);
    if dest.exists() {
        std::fs::remove_dir_all(&dest)
            .map_err(|e| format!("cannot remove {}: {e}", dest.display()))?;
    }
    archive::unzip(fmu, &dest)?;
    let so = dest
        .join("binaries")
        .join("linux64")
        .join(format!("{identifier}.so"));
    Ok(Unpacked {
        identifier,
        library: FmuLibrary::load(&so)?,
        description: description_of(fmu)?,
        resources: crate::sim::file_uri(&dest.join("resources")),
    })
}

/// The body's heave (m), pitch and roll (rad) over time.
#[derive(Clone, Debug, Default)]
pub struct Motion {
    /// Times, s.
    pub t: Vec<f64>,
    /// Heave, pitch, roll at each time.
    pub hpr: Vec<[f64; 3]>,
}

impl Motion {
    /// Peak-to-peak of each of heave, pitch and roll.
    pub fn peak_to_peak(&self) -> [f64; 3] {
        let mut r = [(f64::MAX, f64::MIN); 3];
        for v in &self.hpr {
            for j in 0..3 {
                r[j] = (r[j].0.min(v[j]), r[j].1.max(v[j]));
            }
        }
        r.map(|(lo, hi)| hi - lo)
    }

    /// The largest difference of each of heave, pitch and roll from `reference` at the
    /// common times, relative to the reference's peak-to-peak.
    pub fn error_against(&self, reference: &Motion) -> Result<[f64; 3], String> {
        if self.t.len() != reference.t.len() {
            return Err(format!(
                "{} samples against {} of the reference",
                self.t.len(),
                reference.t.len()
            ));
        }
        let pp = reference.peak_to_peak();
        let mut e = [0.0f64; 3];
        for (k, (a, b)) in self.hpr.iter().zip(&reference.hpr).enumerate() {
            if (self.t[k] - reference.t[k]).abs() > 1e-9 {
                return Err(format!(
                    "sample {k} at {} s and {} s",
                    self.t[k], reference.t[k]
                ));
            }
            for j in 0..3 {
                e[j] = e[j].max((a[j] - b[j]).abs());
            }
        }
        Ok([0, 1, 2].map(|j| e[j] / pp[j]))
    }
}

/// The monolithic rover of `setup` integrated at the corners' `h_max` to `stop`, sampled
/// every `every` s (a multiple of `h_max`); returns the motion and the wall-clock seconds.
pub fn monolithic(setup: &RoverSetup, stop: f64, every: f64) -> Result<(Motion, f64), String> {
    let h = setup.corner.h_max;
    let per = (every / h).round() as usize;
    let n = (stop / every).round() as usize;
    let clock = Instant::now();
    let mut rover = Rover::start(setup.monolithic()).map_err(|e| e.to_string())?;
    let mut m = Motion::default();
    for k in 1..=n {
        for _ in 0..per {
            rover.step(h);
        }
        let s = body_state(rover.state());
        m.t.push(k as f64 * every);
        m.hpr.push([s[0], s[PITCH], s[ROLL]]);
        if !s.iter().all(|v| v.is_finite()) {
            return Err(format!(
                "the monolithic rover diverged at {} s",
                k as f64 * every
            ));
        }
    }
    Ok((m, clock.elapsed().as_secs_f64()))
}

/// The system of `setup` run by the Jacobi master with communication step `step` to `stop`,
/// sampled every `every` s (a multiple of `step`); returns the motion and the wall-clock
/// seconds. A run whose motion exceeds 1 m or 1 rad (the coupling unstable at this step) is
/// an error.
pub fn cosimulate(
    fmus: &[Unpacked],
    setup: &RoverSetup,
    step: f64,
    stop: f64,
    every: f64,
) -> Result<(Motion, f64), String> {
    let loaded: Vec<LoadedFmu<'_>> = fmus
        .iter()
        .map(|u| LoadedFmu {
            identifier: u.identifier,
            library: &u.library,
            description: &u.description,
            resources: u.resources.clone(),
        })
        .collect();
    let system = setup.system()?;
    let per = (every / step).round() as usize;
    let n = (stop / every).round() as usize;
    let clock = Instant::now();
    let mut master = Master::new(&system, &loaded, PARAMETER_SET, 0.0)?;
    let mut m = Motion::default();
    for k in 1..=n {
        for _ in 0..per {
            master.step(step)?;
        }
        let hpr = [
            master.get(CHASSIS, "heave")?,
            master.get(CHASSIS, "pitch")?,
            master.get(CHASSIS, "roll")?,
        ];
        if hpr.iter().any(|v| v.is_nan() || v.abs() > 1.0) {
            return Err(format!(
                "the coupling is unstable at a {step} s communication step: heave, pitch, roll {hpr:?} at {} s",
                k as f64 * every
            ));
        }
        m.t.push(k as f64 * every);
        m.hpr.push(hpr);
    }
    master.terminate()?;
    Ok((m, clock.elapsed().as_secs_f64()))
}

/// One row of the convergence table: the communication step and the errors of heave, pitch
/// and roll relative to the reference's peak-to-peak.
pub type Row = (f64, [f64; 3]);

/// The system of `setup` at each communication step of `steps` against the monolithic
/// `reference`, sampled every `every` s.
pub fn convergence(
    fmus: &[Unpacked],
    setup: &RoverSetup,
    reference: &Motion,
    steps: &[f64],
    stop: f64,
    every: f64,
) -> Result<Vec<Row>, String> {
    steps
        .iter()
        .map(|&h| {
            let (m, _) = cosimulate(fmus, setup, h, stop, every)?;
            Ok((h, m.error_against(reference)?))
        })
        .collect()
}

/// The observed order of each column between the first and the last row.
pub fn observed_order(rows: &[Row]) -> [f64; 3] {
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    let ratio = (first.0 / last.0).ln();
    [0, 1, 2].map(|j| (first.1[j] / last.1[j]).ln() / ratio)
}

/// The table as text.
pub fn table_text(title: &str, rows: &[Row]) -> String {
    let mut o = format!(
        "{title}\n  step      heave     pitch     roll   (max |system - monolithic| / peak-to-peak)\n"
    );
    for (h, e) in rows {
        o.push_str(&format!(
            "  {:>4.1} ms  {:.2e}  {:.2e}  {:.2e}\n",
            h * 1e3,
            e[0],
            e[1],
            e[2]
        ));
    }
    let p = observed_order(rows);
    o.push_str(&format!(
        "  observed order {:.2} {:.2} {:.2}\n",
        p[0], p[1], p[2]
    ));
    o
}

/// The builds' FMUs of the system, unpacked below `target/fmu/rover-run` and loaded.
pub fn load_fmus(paths: &Paths, chassis: &Path, corner: &Path) -> Result<Vec<Unpacked>, String> {
    let dir = paths.target.join("fmu").join("rover-run");
    Ok(vec![
        unpack_fmu(CHASSIS_IDENTIFIER, chassis, &dir)?,
        unpack_fmu(CORNER_IDENTIFIER, corner, &dir)?,
    ])
}

/// The figure of the system at `step` against the monolithic rover: heave in mm, pitch and
/// roll in deg.
fn figure(system: &Motion, reference: &Motion, step: f64) -> svg::Figure {
    let series = |m: &Motion, j: usize, scale: f64, label: String, color: usize| svg::Series {
        label,
        color: svg::PALETTE[color].to_string(),
        values: m.hpr.iter().map(|v| v[j] * scale).collect(),
    };
    let deg = 180.0 / std::f64::consts::PI;
    let panel = |j: usize, name: &str, unit: &str, scale: f64| svg::Panel {
        y_label: format!("{name}, {unit}"),
        series: vec![
            series(reference, j, scale, format!("{name}, monolithic"), 0),
            series(
                system,
                j,
                scale,
                format!("{name}, 5 FMUs at {} ms", step * 1e3),
                1,
            ),
        ],
    };
    svg::Figure {
        title:
            "LunarRover.ssp: chassis + 4 corners through the Jacobi master against the monolithic rover"
                .into(),
        x_label: "time, s".into(),
        x: reference.t.clone(),
        panels: vec![
            panel(0, "heave", "mm", 1e3),
            panel(1, "pitch", "deg", deg),
            panel(2, "roll", "deg", deg),
        ],
    }
}

/// Timed runs of each of the system and the monolithic rover behind the `rover` command's
/// speed figure (see [`crate::rover_speed`]).
pub const SPEED_REPEATS: usize = 3;

/// The communication steps of the `rover` command's tables, s.
pub const TABLE_STEPS: [f64; 5] = [0.01, 0.005, 0.002, 0.001, 0.0005];

/// `rover`: runs the system of the default setup (the SSP's, built by `build`) and the
/// monolithic rover, prints the speed of both and the convergence tables (the SSP's two
/// parameter sets with the force prediction, then both with the forces held), writes
/// `LunarRover.csv` and `LunarRover.svg` (the system at 1 ms against the monolithic rover) to
/// `out`.
pub fn rover_cmd(
    paths: &Paths,
    chassis_fmu: &Path,
    corner_fmu: &Path,
    stop: f64,
    out: &Path,
) -> Result<(), String> {
    let setup = RoverSetup {
        stop,
        ..RoverSetup::default()
    };
    let fmus = load_fmus(paths, chassis_fmu, corner_fmu)?;
    let every = 0.01;
    let (reference, _) = monolithic(&setup, stop, every)?;
    let (system, _) = cosimulate(&fmus, &setup, 0.001, stop, every)?;
    let speed = crate::rover_speed::measure(&fmus, &setup, 0.001, stop, SPEED_REPEATS)?;
    println!("{}", speed.line(setup.corner.h_max));
    let decoupled = setup.decoupled();
    let (dref, _) = monolithic(&decoupled, stop, every)?;
    let held = setup.with_force_prediction(false);
    for (title, s, r) in [
        ("LRV-class body (LunarRover.ssp)", setup.clone(), &reference),
        (
            "decoupled body (LunarRover_decoupled.ssp)",
            decoupled.clone(),
            &dref,
        ),
        (
            "LRV-class body, forces held (k_coupling = c_coupling = 0)",
            held.clone(),
            &reference,
        ),
        ("decoupled body, forces held", held.decoupled(), &dref),
    ] {
        match convergence(&fmus, &s, r, &TABLE_STEPS, stop, every) {
            Ok(rows) => print!("{}", table_text(&format!("{title}, {stop} s:"), &rows)),
            Err(e) => println!("{title}: {e}"),
        }
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut csv = String::from(
        "time,heave_system,pitch_system,roll_system,heave_monolithic,pitch_monolithic,roll_monolithic\n",
    );
    for (k, t) in reference.t.iter().enumerate() {
        let (a, b) = (system.hpr[k], reference.hpr[k]);
        csv.push_str(&format!(
            "{t},{},{},{},{},{},{}\n",
            a[0], a[1], a[2], b[0], b[1], b[2]
        ));
    }
    let csv_path = out.join("LunarRover.csv");
    std::fs::write(&csv_path, csv)
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    let svg_path = out.join("LunarRover.svg");
    std::fs::write(
        &svg_path,
        svg::render_svg(&figure(&system, &reference, 0.001))?,
    )
    .map_err(|e| format!("cannot write {}: {e}", svg_path.display()))?;
    println!("csv: {}", csv_path.display());
    println!("svg: {}", svg_path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_description::system::ParamValue;
    use std::sync::OnceLock;

    /// The steps of the convergence tests: the decoupled body (first order from 10 ms) and the
    /// default LRV-class body (whose roll mode, 25 kg per corner against the 5753 N*s/m
    /// damper, makes held forces unstable at 10 ms; with the force prediction it is stable
    /// there, but first order only from 2 ms).
    const DECOUPLED_STEPS: [f64; 4] = [0.01, 0.005, 0.002, 0.001];
    /// See [`DECOUPLED_STEPS`].
    const LRV_STEPS: [f64; 3] = [0.002, 0.001, 0.0005];

    /// The chassis and corner FMUs, built once per test binary and unpacked.
    fn fmus() -> &'static [Unpacked] {
        static FMUS: OnceLock<Vec<Unpacked>> = OnceLock::new();
        FMUS.get_or_init(|| {
            let paths = Paths::discover().expect("paths");
            let opts = crate::cli::BuildOptions::from_env(false, false).expect("build options");
            let built = crate::build_fmus::build(&paths, opts).expect("build");
            let dir = paths.target.join("fmu").join("rover-test");
            vec![
                unpack_fmu(
                    CHASSIS_IDENTIFIER,
                    built.fmu(lunar_rover::model_description::RegisteredFmu::LunarRoverChassis),
                    &dir,
                )
                .expect("chassis"),
                unpack_fmu(
                    CORNER_IDENTIFIER,
                    built.fmu(lunar_rover::model_description::RegisteredFmu::LunarRoverCorner),
                    &dir,
                )
                .expect("corner"),
            ]
        })
    }

    fn loaded(fmus: &[Unpacked]) -> Vec<LoadedFmu<'_>> {
        fmus.iter()
            .map(|u| LoadedFmu {
                identifier: u.identifier,
                library: &u.library,
                description: &u.description,
                resources: u.resources.clone(),
            })
            .collect()
    }

    #[test]
    fn the_system_converges_to_the_monolithic_rover_at_first_order() {
        let stop = 5.0;
        let setup = RoverSetup {
            stop,
            ..RoverSetup::default()
        };
        let decoupled = setup.decoupled();
        // Bounds at the smallest step: about 1.5 times what was measured.
        for (set, steps, s, bound) in [
            (
                "decoupled",
                &DECOUPLED_STEPS[..],
                &decoupled,
                [0.018, 0.014, 0.011],
            ),
            ("LRV-class", &LRV_STEPS[..], &setup, [0.009, 0.017, 0.019]),
        ] {
            let (reference, _) = monolithic(s, stop, 0.01).expect("monolithic");
            let rows = convergence(fmus(), s, &reference, steps, stop, 0.01).expect("system runs");
            eprint!("{}", table_text(&format!("{set} body, {stop} s:"), &rows));
            for w in rows.windows(2) {
                for j in 0..3 {
                    assert!(w[1].1[j] < w[0].1[j], "{set}: the error grew: {rows:?}");
                }
            }
            let order = observed_order(&rows);
            assert!(order.iter().all(|p| *p > 0.9), "{set}: order {order:?}");
            let (h, last) = rows[rows.len() - 1];
            assert!(
                last.iter().zip(bound).all(|(e, b)| *e < b),
                "{set}: {last:?} at {h} s (bounds {bound:?})"
            );
        }
    }

    #[test]
    fn held_forces_are_unstable_at_10_ms_with_the_light_lrv_body_and_the_prediction_is_not() {
        // The roll mode's 25 kg per corner on the 5753 N*s/m damper: c*h/m = 2.3 > 2.
        let held = RoverSetup::default().with_force_prediction(false);
        let e = cosimulate(fmus(), &held, 0.01, 10.0, 0.01).unwrap_err();
        assert!(e.contains("unstable at a 0.01 s communication step"), "{e}");
        let setup = RoverSetup::default();
        let (m, _) =
            cosimulate(fmus(), &setup, 0.01, 10.0, 0.01).expect("stable with the prediction");
        // Bounded, but far from the monolithic rover at this step (the README's table).
        let (reference, _) = monolithic(&setup, 10.0, 0.01).expect("monolithic");
        let e = m.error_against(&reference).expect("same samples");
        assert!(e.iter().all(|x| *x < 1.0), "{e:?}");
    }

    #[test]
    fn the_start_is_the_exact_static_equilibrium_and_standing_still_stays_there() {
        let mut system = RoverSetup::default().system().expect("system");
        for c in &mut system.components[1..] {
            c.parameter_sets[0]
                .1
                .push(("road_class".into(), ParamValue::Integer(5)));
        }
        let fmus = fmus();
        let loaded = loaded(fmus);
        let mut m = Master::new(&system, &loaded, PARAMETER_SET, 0.0).expect("init");
        for c in lunar_rover::rover::CORNERS {
            m.set(c, "v", 0.0).expect("standing");
        }
        let all = |m: &Master<'_>| {
            let mut v = Vec::new();
            for q in ["heave", "pitch", "roll"] {
                v.push(m.get(CHASSIS, q).unwrap());
            }
            for c in lunar_rover::rover::CORNERS {
                v.push(m.get(CHASSIS, &format!("z_{c}")).unwrap());
                v.push(m.get(CHASSIS, &format!("v_{c}")).unwrap());
                v.push(m.get(c, "F").unwrap());
            }
            v
        };
        assert!(all(&m).iter().all(|v| *v == 0.0), "{:?}", all(&m));
        for _ in 0..1000 {
            m.step(1e-3).expect("step");
        }
        // Four different road heights under a standing rover (class E): the corners' static
        // sinkage is found to rounding, so the body moves by rounding only.
        let worst = all(&m).iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(worst < 1e-9, "after 1 s at rest: {worst:e}");
    }

    #[test]
    fn a_bump_under_one_wheel_lifts_that_corner_first() {
        // Every corner on a flat external road; a 30 mm half-sine 0.5 m long under the front
        // left wheel only.
        let mut system = RoverSetup::default().system().expect("system");
        for c in &mut system.components[1..] {
            c.parameter_sets[0]
                .1
                .push(("road_method".into(), ParamValue::Integer(3)));
        }
        let fmus = fmus();
        let loaded = loaded(fmus);
        let mut m = Master::new(&system, &loaded, PARAMETER_SET, 0.0).expect("init");
        let (x0, length) = (1.0, 0.5);
        let mut first: Option<(usize, f64)> = None;
        let mut rises = [0.0f64; 4];
        for k in 0..1500 {
            let x = m.get("FL", "X").unwrap();
            let q = if (x0..x0 + length).contains(&x) {
                0.03 * (std::f64::consts::PI * (x - x0) / length).sin()
            } else {
                0.0
            };
            m.set("FL", "q_ext", q).unwrap();
            m.step(1e-3).unwrap();
            for (i, c) in lunar_rover::rover::CORNERS.iter().enumerate() {
                let z = m.get(CHASSIS, &format!("z_{c}")).unwrap();
                rises[i] = rises[i].max(z);
                if first.is_none() && z > 1e-4 {
                    first = Some((i, k as f64 * 1e-3));
                }
            }
        }
        let (i, t) = first.expect("a corner rose by 0.1 mm");
        assert_eq!(
            i,
            0,
            "corner {} rose first, at {t} s: rises {rises:?}",
            lunar_rover::rover::CORNERS[i]
        );
        assert!(rises[1..].iter().all(|r| *r < rises[0]), "{rises:?}");
        // The wheel reaches the bump at X = x0 after x0 / v.
        let reach = x0 / lunar_rover::model_description::rover_corner::Inputs::default().v;
        assert!(
            t > 0.9 * reach && t < reach + 0.2,
            "the bump is reached at {reach} s: {t} s"
        );
    }
}
