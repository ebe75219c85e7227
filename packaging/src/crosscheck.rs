//! The FMI cross-check package: reference results of the DefaultExperiment, written into the
//! FMU's `documentation/` and into a tree laid out as the FMI cross-check rules ask,
//!
//! ```text
//! <target>/fmu/cross-check/fmus/2.0/cs/linux64/<TOOL>/<VERSION>/LunarRoverQuarterCar/
//!     LunarRoverQuarterCar.fmu  LunarRoverQuarterCar_ref.csv  LunarRoverQuarterCar_ref.opt
//!     LunarRoverQuarterCar_in.csv  README.md
//! ```
//!
//! for each platform the FMU carries (`linux64`, and `win64` with the reference computed by the
//! Windows binary under Wine), so that any tool can rerun the FMU and compare (`python -m
//! fmpy.cross_check.validate_vendor_repo` checks the tree). `_ref.csv` holds [`REF_SIGNALS`] at
//! every communication point of the `StepSize` of `_ref.opt` (a rerun at that step compares
//! sample for sample; the rules cap a CSV at 1 MiB, which bounds the signals to four at full
//! precision); `_in.csv` gives every input at every communication point, with `q_ext` equal to
//! the road height `q` of the reference run, so the same file also drives the external road
//! (`road_method = external`) over the default road.

use crate::sim::{Channel, RunOutput, Trajectory};
use crate::svg::{Figure, PALETTE, Panel, Series};
use crate::vars;
use lunar_rover::model_description::{self as md, Causality};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The exporting tool's name in the tree (`fmus/2.0/cs/linux64/<TOOL>/<VERSION>/`).
pub const TOOL: &str = "lunar_rover_packaging";

/// The exporting tool's version in the tree: this packaging tool's version.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The signals of `_ref.csv` (Real outputs): the sprung mass and the wheel, the contact force
/// (its spikes at touchdown) and the ride metric.
pub const REF_SIGNALS: [&str; 4] = ["y1", "y2", "Fz", "a_w_rms"];

/// The signals recorded by the reference run and plotted in the documentation's reference
/// figure: positions, road, sinkage, contact force, deflection, accelerations and two ride
/// metrics ([`REF_SIGNALS`] among them).
pub const PLOT_SIGNALS: [&str; 10] = [
    "y1",
    "y2",
    "q",
    "z",
    "Fz",
    "d",
    "a1",
    "a_w",
    "a_w_rms",
    "airborne_fraction",
];

/// The largest CSV the cross-check rules accept, bytes (fmpy's validator reads at most 1 MiB).
pub const MAX_CSV_BYTES: usize = 1 << 20;

/// The inputs written to `_in.csv`, in order.
pub const INPUTS: [&str; 4] = ["v", "q_ext", "F_ext", "s"];

/// The FMU's file names of the reference result and its plot (under `documentation/`).
pub fn doc_file_names() -> (String, String) {
    (
        format!("{}_ref.csv", md::MODEL_IDENTIFIER),
        format!("{}_ref.svg", md::MODEL_IDENTIFIER),
    )
}

/// The channels of the reference run: [`PLOT_SIGNALS`] then [`INPUTS`] (inputs read back with
/// fmi2GetReal, so `_in.csv` holds what the FMU used).
pub fn channels() -> Result<Vec<Channel>, String> {
    PLOT_SIGNALS
        .iter()
        .chain(INPUTS.iter())
        .map(|n| {
            let r = vars::resolve_real(n)?;
            let want = if INPUTS.contains(n) {
                Causality::Input
            } else {
                Causality::Output
            };
            if r.var.causality != want {
                return Err(format!(
                    "{n} is a {}, expected {}",
                    r.var.causality.as_str(),
                    want.as_str()
                ));
            }
            Ok(Channel::Real(n.to_string(), r.vr))
        })
        .collect()
}

/// A CSV by the cross-check rules: quoted header `"time","a",...`, unquoted numbers (shortest
/// representation that reads back exactly), rows `0, every, 2*every, ...` and always the last.
fn cross_check_csv(traj: &Trajectory, names: &[&str], every: usize) -> Result<String, String> {
    if every == 0 {
        return Err("row interval 0: must be >= 1".into());
    }
    let cols: Vec<&[f64]> = names
        .iter()
        .map(|n| {
            traj.column(n)
                .ok_or_else(|| format!("the reference run has no column {n}"))
        })
        .collect::<Result<_, _>>()?;
    let n = traj.time.len();
    if n < 2 {
        return Err(format!(
            "the reference run has {n} points; at least 2 needed"
        ));
    }
    let mut o = String::from("\"time\"");
    for name in names {
        let _ = write!(o, ",\"{name}\"");
    }
    o.push('\n');
    let rows = (0..n).filter(|i| i % every == 0 || *i == n - 1);
    for i in rows {
        let _ = write!(o, "{}", traj.time[i]);
        for c in &cols {
            let v = c[i];
            if !v.is_finite() {
                return Err(format!("non-finite value {v} at t = {}", traj.time[i]));
            }
            let _ = write!(o, ",{v}");
        }
        o.push('\n');
    }
    if o.len() > MAX_CSV_BYTES {
        return Err(format!(
            "{} bytes, over the {MAX_CSV_BYTES} bytes the cross-check rules allow",
            o.len()
        ));
    }
    Ok(o)
}

/// `_ref.csv`: [`REF_SIGNALS`] at every communication point.
pub fn ref_csv(traj: &Trajectory) -> Result<String, String> {
    cross_check_csv(traj, &REF_SIGNALS, 1).map_err(|e| format!("_ref.csv: {e}"))
}

/// `_in.csv`: [`INPUTS`] at every communication point, `q_ext` set to the road height `q` of
/// the run (the default road method ignores `q_ext`; `road_method = external` follows it).
pub fn in_csv(traj: &Trajectory) -> Result<String, String> {
    let q = traj
        .column("q")
        .ok_or("_in.csv: the reference run has no column q")?
        .to_vec();
    let mut t = traj.clone();
    let j = t
        .names
        .iter()
        .position(|n| n == "q_ext")
        .ok_or("_in.csv: the reference run has no column q_ext")?;
    t.columns[j] = q;
    cross_check_csv(&t, &INPUTS, 1).map_err(|e| format!("_in.csv: {e}"))
}

/// `_ref.opt` of `exp`: start, stop, step and relative tolerance, one `Name, value` a line.
pub fn ref_opt(exp: &crate::sim::Experiment) -> String {
    format!(
        "StartTime, {}\nStopTime, {}\nStepSize, {}\nRelTol, {}\n",
        exp.start,
        exp.stop,
        exp.step,
        exp.tolerance.unwrap_or(1e-4)
    )
}

/// The plot of the reference signals (four panels), as a figure for [`crate::svg`].
pub fn ref_figure(traj: &Trajectory) -> Result<Figure, String> {
    let s = |name: &str, scale: f64, color: usize| -> Result<Series, String> {
        let col = traj
            .column(name)
            .ok_or_else(|| format!("the reference run has no column {name}"))?;
        Ok(Series {
            label: name.to_string(),
            color: PALETTE[color % PALETTE.len()].to_string(),
            values: col.iter().map(|v| v * scale).collect(),
        })
    };
    Ok(Figure {
        title: format!(
            "{}: reference run of the DefaultExperiment ({} signals)",
            md::MODEL_IDENTIFIER,
            PLOT_SIGNALS.len()
        ),
        x_label: "time, s".into(),
        x: traj.time.clone(),
        panels: vec![
            Panel {
                y_label: "position, mm".into(),
                series: vec![
                    s("q", 1e3, 2)?,
                    s("y2", 1e3, 1)?,
                    s("y1", 1e3, 0)?,
                    s("z", 1e3, 4)?,
                    s("d", 1e3, 3)?,
                ],
            },
            Panel {
                y_label: "acceleration, m/s²".into(),
                series: vec![s("a1", 1.0, 0)?, s("a_w", 1.0, 3)?, s("a_w_rms", 1.0, 1)?],
            },
            Panel {
                y_label: "contact force, N".into(),
                series: vec![s("Fz", 1.0, 1)?],
            },
            Panel {
                y_label: "airborne fraction".into(),
                series: vec![s("airborne_fraction", 1.0, 5)?],
            },
        ],
    })
}

/// The reference files derived from one run of the DefaultExperiment.
pub struct Reference {
    /// `_ref.csv` text.
    pub ref_csv: String,
    /// `_in.csv` text.
    pub in_csv: String,
    /// `_ref.opt` text.
    pub ref_opt: String,
    /// SVG of [`ref_figure`].
    pub plot_svg: String,
}

impl Reference {
    /// Builds the files from the run `out` of `exp` (recorded with [`channels`]).
    pub fn from_run(out: &RunOutput, exp: &crate::sim::Experiment) -> Result<Reference, String> {
        let svg = crate::svg::render_svg(&ref_figure(&out.trajectory)?)?;
        Ok(Reference {
            ref_csv: ref_csv(&out.trajectory)?,
            in_csv: in_csv(&out.trajectory)?,
            ref_opt: ref_opt(exp),
            plot_svg: format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{svg}"),
        })
    }
}

/// The model directory of the tree below `root` for `platform` (`linux64`, `win64`).
pub fn model_dir(root: &Path, platform: &str) -> PathBuf {
    root.join("fmus")
        .join("2.0")
        .join("cs")
        .join(platform)
        .join(TOOL)
        .join(VERSION)
        .join(md::MODEL_IDENTIFIER)
}

/// The tree's `README.md` for `platform`, whose binary `binary` describes.
fn readme(exp: &crate::sim::Experiment, platform: &str, binary: &str) -> String {
    let id = md::MODEL_IDENTIFIER;
    let external = md::enum_type("RoadMethod")
        .and_then(|t| t.item_by_name("external"))
        .map(|i| i.value)
        .unwrap_or(0);
    format!(
        "# {id}: cross-check files\n\n\
         FMI 2.0 Co-Simulation FMU for {platform} (binary: {binary}), exported by {TOOL} {VERSION}; \
         the reference was computed by the {platform} binary.\n\n\
         - `{id}.fmu`: the FMU.\n\
         - `{id}_ref.opt`: the DefaultExperiment: start {start} s, stop {stop} s, communication step {step} s, \
         relative tolerance {tol}.\n\
         - `{id}_ref.csv`: the reference result of that experiment with every parameter at its start value \
         (class E road, seed 1, 10 km/h on lunar nominal soil, paper load law), computed by stepping the FMU \
         with fixed steps of {step} s from {start} s; {n} signals ({signals}) at every step.\n\
         - `{id}_in.csv`: the inputs at every communication point: `v` = 10/3.6 m/s, `F_ext` = 0, `s` = 0 \
         (their start values) and `q_ext` = the road height `q` of the reference run. With the default \
         `road_method` (ar1) the FMU ignores `q_ext`; with `road_method` = external ({external}) it drives \
         the same road through the input, and the result agrees with `{id}_ref.csv` within the cross-check \
         tolerance (the FMU holds `q_ext` over each step, where the built-in road interpolates between its \
         1 cm nodes).\n\n\
         The model is deterministic: a tool that steps the FMU with the options of `{id}_ref.opt` reproduces \
         the reference to rounding. Check the tree with\n\n\
         ```sh\npython -m fmpy.cross_check.validate_vendor_repo <the directory that holds fmus/>\n```\n",
        start = exp.start,
        stop = exp.stop,
        step = exp.step,
        tol = exp.tolerance.unwrap_or(1e-4),
        n = REF_SIGNALS.len(),
        signals = REF_SIGNALS.join(", "),
    )
}

/// One platform's part of the tree: its name, the reference its binary computed and what the
/// README says of the binary.
pub struct PlatformReference<'a> {
    /// `linux64` or `win64`.
    pub platform: &'a str,
    /// The reference files of that platform's run.
    pub reference: &'a Reference,
    /// The binary, for the README (its GLIBC baseline, its Windows imports).
    pub binary: &'a str,
}

/// Writes the tree below `root` (replacing a previous one): for each platform the FMU at `fmu`,
/// the reference files and the README. Returns the model directory of the first platform.
pub fn write_tree(
    root: &Path,
    fmu: &Path,
    platforms: &[PlatformReference<'_>],
    exp: &crate::sim::Experiment,
) -> Result<PathBuf, String> {
    let id = md::MODEL_IDENTIFIER;
    let first = platforms
        .first()
        .ok_or("no platform for the cross-check tree")?;
    let partial = root.with_extension(format!("partial.{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&partial);
    for p in platforms {
        let dir = model_dir(&partial, p.platform);
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let copy = dir.join(format!("{id}.fmu"));
        std::fs::copy(fmu, &copy)
            .map_err(|e| format!("cannot copy {} to {}: {e}", fmu.display(), copy.display()))?;
        let files = [
            (format!("{id}_ref.csv"), p.reference.ref_csv.as_str()),
            (format!("{id}_in.csv"), p.reference.in_csv.as_str()),
            (format!("{id}_ref.opt"), p.reference.ref_opt.as_str()),
            ("README.md".to_string(), &readme(exp, p.platform, p.binary)),
        ];
        for (name, text) in &files {
            let f = dir.join(name);
            std::fs::write(&f, text).map_err(|e| format!("cannot write {}: {e}", f.display()))?;
        }
    }
    // Several packaging runs may finish at once (the tests run two): the old tree is moved
    // aside by an atomic rename before it is removed, and the new one renamed into place,
    // again if another run put its tree there in between.
    let mut last = String::new();
    for attempt in 0..8 {
        if root.exists() {
            let old = root.with_extension(format!("old.{}.{attempt}", std::process::id()));
            if std::fs::rename(root, &old).is_ok() {
                let _ = std::fs::remove_dir_all(&old);
            }
        }
        match std::fs::rename(&partial, root) {
            Ok(()) => return Ok(model_dir(root, first.platform)),
            Err(e) => last = e.to_string(),
        }
    }
    let _ = std::fs::remove_dir_all(&partial);
    Err(format!(
        "cannot rename {} to {}: {last}",
        partial.display(),
        root.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Experiment;

    fn traj(n: usize) -> Trajectory {
        let names: Vec<String> = PLOT_SIGNALS
            .iter()
            .chain(INPUTS.iter())
            .map(|s| s.to_string())
            .collect();
        let time: Vec<f64> = (0..n).map(|i| i as f64 * 1e-3).collect();
        let columns = (0..names.len())
            .map(|j| time.iter().map(|t| t * j as f64 + 0.1).collect())
            .collect();
        Trajectory {
            names,
            time,
            columns,
        }
    }

    #[test]
    fn channels_are_outputs_then_inputs() {
        let c = channels().expect("channels");
        assert_eq!(c.len(), PLOT_SIGNALS.len() + INPUTS.len());
        assert_eq!(c[0].name(), "y1");
        assert_eq!(c[PLOT_SIGNALS.len()].name(), "v");
        assert!(REF_SIGNALS.iter().all(|s| PLOT_SIGNALS.contains(s)));
    }

    #[test]
    fn ref_csv_follows_the_rules() {
        let text = ref_csv(&traj(10001)).expect("csv");
        let mut lines = text.lines();
        let header = lines.next().expect("header");
        assert_eq!(header, "\"time\",\"y1\",\"y2\",\"Fz\",\"a_w_rms\"");
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
            .collect();
        // every communication point: 10 s at 1 ms
        assert_eq!(rows.len(), 10001);
        assert_eq!(rows[0][0], 0.0);
        assert_eq!(rows[10000][0], 10.0);
        assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
        // values read back exactly (shortest round-trip representation)
        let t7 = 7.0 * 1e-3;
        assert_eq!(rows[7][1], t7 * 0.0 + 0.1);
        assert_eq!(rows[7][2], t7 + 0.1);
        assert!(text.len() < MAX_CSV_BYTES);
        // rows of every other point, the last one kept when the count is odd
        let text = cross_check_csv(&traj(26), &REF_SIGNALS, 2).expect("csv");
        assert!(text.lines().last().expect("last").starts_with("0.025,"));
        assert_eq!(text.lines().count(), 1 + 14);
        assert!(ref_csv(&traj(1)).is_err());
        let mut bad = traj(30);
        let fz = bad.names.iter().position(|n| n == "Fz").expect("Fz");
        bad.columns[fz][20] = f64::NAN;
        assert!(ref_csv(&bad).is_err());
    }

    #[test]
    fn in_csv_carries_q_as_q_ext() {
        let t = traj(101);
        let text = in_csv(&t).expect("in");
        let header = text.lines().next().expect("header");
        assert_eq!(header, "\"time\",\"v\",\"q_ext\",\"F_ext\",\"s\"");
        assert_eq!(text.lines().count(), 102);
        let q = t.column("q").expect("q");
        let row50: Vec<f64> = text
            .lines()
            .nth(51)
            .expect("row")
            .split(',')
            .map(|x| x.parse().expect("number"))
            .collect();
        assert_eq!(row50[2], q[50]);
    }

    #[test]
    fn ref_opt_lines() {
        let exp = Experiment {
            start: 0.0,
            stop: 10.0,
            step: 1e-3,
            tolerance: Some(1e-4),
        };
        assert_eq!(
            ref_opt(&exp),
            "StartTime, 0\nStopTime, 10\nStepSize, 0.001\nRelTol, 0.0001\n"
        );
        let r = readme(&exp, "win64", "x86-64 Windows DLL");
        assert!(r.contains("_ref.opt") && r.contains("_in.csv") && r.contains("external"));
        assert!(r.contains("FMU for win64 (binary: x86-64 Windows DLL)"));
        assert!(r.contains("computed by the win64 binary") && r.contains("at every step"));
    }

    #[test]
    fn tree_layout() {
        let root = std::env::temp_dir().join(format!("crosscheck_test_{}", std::process::id()));
        let fmu = root.with_extension("fmu");
        std::fs::write(&fmu, b"PK fake").expect("fmu");
        let t = traj(101);
        let reference = Reference {
            ref_csv: ref_csv(&t).expect("ref"),
            in_csv: in_csv(&t).expect("in"),
            ref_opt: "StartTime, 0\n".into(),
            plot_svg: String::new(),
        };
        let exp = Experiment {
            start: 0.0,
            stop: 0.1,
            step: 1e-3,
            tolerance: None,
        };
        std::fs::create_dir_all(root.join("stale")).expect("stale");
        let platforms = [
            PlatformReference {
                platform: "linux64",
                reference: &reference,
                binary: "GLIBC_2.14",
            },
            PlatformReference {
                platform: "win64",
                reference: &reference,
                binary: "DLL",
            },
        ];
        let dir = write_tree(&root, &fmu, &platforms, &exp).expect("tree");
        assert!(dir.ends_with(format!(
            "fmus/2.0/cs/linux64/{TOOL}/{VERSION}/{}",
            md::MODEL_IDENTIFIER
        )));
        assert!(model_dir(&root, "win64").join("README.md").is_file());
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .expect("list")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        let id = md::MODEL_IDENTIFIER;
        assert_eq!(
            names,
            vec![
                format!("{id}.fmu"),
                format!("{id}_in.csv"),
                format!("{id}_ref.csv"),
                format!("{id}_ref.opt"),
                "README.md".to_string()
            ]
        );
        assert!(!root.join("stale").exists(), "the old tree was replaced");
        let _ = std::fs::remove_dir_all(&root);
        let _ = std::fs::remove_file(&fmu);
    }
}
