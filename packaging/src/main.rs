//! `packaging`: builds the workspace's FMUs, LunarRoverQuarterCar, RoadProfile,
//! LunarRoverCorner and LunarRoverChassis, each with a linux64 and a win64 binary (`build`, the
//! default), and runs the quarter car through an FMI 2.0 importer exactly as a master would
//! (`run`).
//!
//! ```text
//! cargo run -p packaging                      # build target/fmu/<modelIdentifier>.fmu
//! cargo run -p packaging -- run [--stop S] [--step H] [--out DIR] [--set name=value]...
//! cargo run -p packaging -- build --host-glibc # against the host's glibc (not portable)
//! cargo run -p packaging -- build --host-only  # linux64 alone (no win64 binaries)
//! ```

// Plots, tables and reference models here are no FMU's numbers: the platform's functions do.
#![allow(clippy::disallowed_methods)]

mod chassis_fmu;
mod component_fmu;
mod corner_fmu;
mod crosscheck;
mod doc;
mod elf;
mod fmu_zip;
mod me_sim;
mod pe;
mod portable;
mod report;
mod road_fmu;
mod rover_system;
mod sim;
mod svg;
mod unpack;
mod vars;
mod win64;

use lunar_rover::model_description as md;
use model_description::schema::FmiModelDescription;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Names of the summary values printed by `run` and shown in the documentation.
const SUMMARY: [&str; 7] = [
    "a_w_rms",
    "mtvv",
    "vdv",
    "airborne_fraction",
    "z0",
    "f_mode1",
    "f_mode2",
];

/// Variables recorded for the CSV and the plots.
const RECORDED: [&str; 8] = ["y1", "y2", "q", "z", "Fz", "a1", "a_w", "in_contact"];

/// Where things are.
struct Paths {
    /// Workspace root (the directory of the root Cargo.toml).
    workspace: PathBuf,
    /// Cargo target directory.
    target: PathBuf,
}

impl Paths {
    fn discover() -> Result<Paths, String> {
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
        let workspace = manifest
            .parent()
            .ok_or_else(|| format!("{} has no parent directory", manifest.display()))?
            .to_path_buf();
        let target = match std::env::var_os("CARGO_TARGET_DIR") {
            Some(t) if !t.is_empty() => {
                let t = PathBuf::from(t);
                if t.is_absolute() {
                    t
                } else {
                    std::env::current_dir()
                        .map_err(|e| format!("no current directory: {e}"))?
                        .join(t)
                }
            }
            _ => workspace.join("target"),
        };
        Ok(Paths { workspace, target })
    }

    fn fmu(&self) -> PathBuf {
        self.target
            .join("fmu")
            .join(format!("{}.fmu", md::MODEL_IDENTIFIER))
    }
}

/// Options of `run`.
struct RunOptions {
    stop: Option<f64>,
    step: Option<f64>,
    out: Option<PathBuf>,
    settings: Vec<vars::Setting>,
    /// Build against the host's glibc instead of the portable baseline.
    host_glibc: bool,
    /// Build the host's binaries alone (no win64).
    host_only: bool,
}

/// How `build` makes the binaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct BuildOptions {
    /// The Linux binary's build.
    kind: portable::BuildKind,
    /// Whether the Windows binaries are built.
    win64: win64::Win64Mode,
}

impl BuildOptions {
    /// From the `--host-glibc` and `--host-only` flags and the environment.
    fn from_env(host_glibc: bool, host_only: bool) -> Result<BuildOptions, String> {
        Ok(BuildOptions {
            kind: portable::kind_from_env(host_glibc)?,
            win64: win64::mode_from_env(host_only)?,
        })
    }
}

const USAGE: &str = "usage: packaging [build] [--host-glibc] [--host-only]
       packaging run [--stop SECONDS] [--step SECONDS] [--out DIR] [--set name=value]... [--host-glibc] [--host-only]
       packaging rover [--stop SECONDS] [--out DIR] [--host-glibc] [--host-only]
       packaging reference FMU OUT

build  build the release libraries portable to glibc 2.17 (cargo-zigbuild and zig, installed
       on first use into <target>/tools/zigbuild) and the win64 DLLs (Debian's Rust and
       mingw-w64 in a Debian root made on first use into <target>/tools/win64), check their
       dependencies, symbol versions and exports, write <target>/fmu/LunarRoverQuarterCar.fmu
       (model description, binaries, documentation), its cross-check tree,
       <target>/fmu/RoadProfile.fmu (the road as an FMU of its own),
       <target>/fmu/LunarRoverCorner.fmu and <target>/fmu/LunarRoverChassis.fmu (the rover's
       corner and body) and the rover's SSPs; --host-glibc (or LUNAR_FMU_HOST_GLIBC=1) builds
       the Linux binary with plain cargo against the host's glibc instead (quick, not
       portable); --host-only (or LUNAR_FMU_WIN64=off) builds no win64 binaries;
       LUNAR_FMU_WIN64=require makes a win64 toolchain that cannot be made an error (by
       default the build says which step failed and packages linux64 alone)
run    build, unzip the FMU, run it through the FMI 2.0 importer (DefaultExperiment unless
       --stop/--step), write DIR/default_run.csv and DIR/default_run.svg (DIR = <workspace>/out)
       and print the ride summary; --set takes any Real/Integer/Enumeration parameter or input
       (enumerations by item name or value), e.g. --set contact_model=rigid --set k=9000
reference FMU OUT
       run the quarter car's DefaultExperiment from the archive FMU with the binary of the
       platform this program runs on, and write OUT/LunarRoverQuarterCar_ref.csv and _in.csv
       (the cross-check reference; the build runs the Windows build of this program on the
       win64 binary under Wine)
rover  build, then run LunarRover.ssp (the chassis and four corners) through the Jacobi master
       and the monolithic rover of the same vehicle to SECONDS (default 10): print their
       agreement at communication steps of 10 to 1 ms and the speed of both, write
       DIR/LunarRover.csv and DIR/LunarRover.svg (DIR = <workspace>/out)";

fn parse_f64(flag: &str, v: Option<String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.parse()
        .map_err(|_| format!("{flag}: {v:?} is not a number"))
}

fn parse_run(mut args: impl Iterator<Item = String>) -> Result<RunOptions, String> {
    let mut o = RunOptions {
        stop: None,
        step: None,
        out: None,
        settings: Vec::new(),
        host_glibc: false,
        host_only: false,
    };
    while let Some(a) = args.next() {
        match a.as_str() {
            "--host-glibc" => o.host_glibc = true,
            "--host-only" => o.host_only = true,
            "--stop" => o.stop = Some(parse_f64("--stop", args.next())?),
            "--step" => o.step = Some(parse_f64("--step", args.next())?),
            "--out" => o.out = Some(PathBuf::from(args.next().ok_or("--out needs a directory")?)),
            "--set" => o.settings.push(vars::parse_setting(
                &args.next().ok_or("--set needs name=value")?,
            )?),
            other => return Err(format!("unknown option {other:?}\n{USAGE}")),
        }
    }
    Ok(o)
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let result = match args.next().as_deref() {
        None | Some("build") => parse_build(args).and_then(build_cmd),
        Some("run") => parse_run(args).and_then(|o| Paths::discover().and_then(|p| run(&p, &o))),
        Some("rover") => {
            parse_run(args).and_then(|o| Paths::discover().and_then(|p| rover(&p, &o)))
        }
        Some("reference") => match (args.next(), args.next(), args.next()) {
            (Some(fmu), Some(out), None) => reference_cmd(Path::new(&fmu), Path::new(&out)),
            _ => Err(format!("reference takes FMU and OUT\n{USAGE}")),
        },
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown subcommand {other:?}\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The crate of the FMU's shared library (packaging/fmus/quarter_car).
const LIBRARY_CRATE: &str = "lunar_rover_quarter_car";

/// What `build` produced.
struct Built {
    /// The quarter car.
    fmu: PathBuf,
    /// The road profile.
    road_fmu: PathBuf,
    /// The rover corner.
    corner_fmu: PathBuf,
    /// The chassis.
    chassis_fmu: PathBuf,
}

/// The flags of `build`: `--host-glibc` and `--host-only`, each at most once.
fn parse_build(args: impl Iterator<Item = String>) -> Result<BuildOptions, String> {
    let (mut host_glibc, mut host_only) = (false, false);
    for a in args {
        match a.as_str() {
            "--host-glibc" if !host_glibc => host_glibc = true,
            "--host-only" if !host_only => host_only = true,
            other => {
                return Err(format!(
                    "build takes only --host-glibc and --host-only, got {other:?}\n{USAGE}"
                ));
            }
        }
    }
    BuildOptions::from_env(host_glibc, host_only)
}

/// `build` from the command line.
fn build_cmd(opts: BuildOptions) -> Result<(), String> {
    Paths::discover().and_then(|p| build(&p, opts).map(|_| ()))
}

/// Parses the ELF image that is going to be zipped; fails on any dependency beyond
/// [`elf::ALLOWED_NEEDED`] and, for a portable build, on any glibc version above the baseline.
fn check_binary(
    so: &Path,
    image: &[u8],
    kind: portable::BuildKind,
) -> Result<portable::Assessment, String> {
    let info = elf::read_dynamic_info(image).map_err(|e| format!("{}: {e}", so.display()))?;
    let bad = info.disallowed_needed();
    if !bad.is_empty() {
        return Err(format!(
            "{} needs {} (found NEEDED: {}); an FMU binary may need only {}",
            so.display(),
            bad.join(", "),
            info.needed.join(", "),
            elf::ALLOWED_NEEDED.join(", ")
        ));
    }
    let all = pe::fmi2_functions();
    let missing = info.missing_exports(&all);
    if !missing.is_empty() {
        return Err(format!(
            "{} does not export {} (FMI 2.0 common, Co-Simulation and Model Exchange functions)",
            so.display(),
            missing.join(", ")
        ));
    }
    let a = portable::assess(&info, kind).map_err(|e| format!("{}: {e}", so.display()))?;
    println!(
        "binary {}: NEEDED {}; highest GLIBC symbol version {} (needed by: {}); \
         exports all {} fmi2 common, Co-Simulation and Model Exchange functions",
        so.display(),
        info.needed.join(", "),
        a.doc_text(),
        a.culprits.join(", "),
        all.len()
    );
    Ok(a)
}

/// Resolves the recorded channels from the variable table.
fn channels() -> Result<Vec<sim::Channel>, String> {
    RECORDED
        .iter()
        .map(|n| {
            let r = vars::resolve(n)?;
            Ok(match r.var.base.kind() {
                md::BaseKind::Boolean => sim::Channel::Boolean(n.to_string(), r.vr),
                md::BaseKind::Real => sim::Channel::Real(n.to_string(), r.vr),
                other => {
                    return Err(format!(
                        "{n} is {other:?}; only Real and Boolean are recorded"
                    ));
                }
            })
        })
        .collect()
}

/// Resolves the summary variables (all Real).
fn summary_vrs() -> Result<Vec<(String, u32)>, String> {
    SUMMARY
        .iter()
        .map(|n| vars::resolve_real(n).map(|r| (n.to_string(), r.vr)))
        .collect()
}

/// The unit of a variable from the table ("" if none).
fn unit_of(name: &str) -> String {
    vars::resolve(name)
        .ok()
        .and_then(|r| r.var.unit)
        .unwrap_or("")
        .to_string()
}

fn default_experiment() -> sim::Experiment {
    let de = md::default_experiment();
    sim::Experiment {
        start: de.start_time,
        stop: de.stop_time,
        step: de.step_size,
        tolerance: Some(de.tolerance),
    }
}

/// The documentation's comparison of the Model Exchange run with the Co-Simulation run of the
/// same experiment: the figure (y1 of both, and their difference) and the numbers.
fn me_comparison(cs: &sim::Trajectory, me: &me_sim::MeRun) -> Result<doc::MeComparison, String> {
    let y1 = cs
        .column("y1")
        .ok_or("the default run does not record y1")?
        .to_vec();
    if y1.len() != me.y1.len() {
        return Err(format!(
            "Model Exchange run has {} points, Co-Simulation {}",
            me.y1.len(),
            y1.len()
        ));
    }
    let ptp =
        y1.iter().cloned().fold(f64::MIN, f64::max) - y1.iter().cloned().fold(f64::MAX, f64::min);
    let diff: Vec<f64> = me.y1.iter().zip(&y1).map(|(a, b)| (a - b) * 1e6).collect();
    let max_diff = diff.iter().fold(0.0f64, |m, d| m.max(d.abs())) * 1e-6;
    let fig = svg::Figure {
        title: format!(
            "{}: DefaultExperiment, Model Exchange (RK4 {} s, events located) and Co-Simulation",
            md::MODEL_IDENTIFIER,
            me_sim::STEP
        ),
        x_label: "time, s".into(),
        x: cs.time.clone(),
        panels: vec![
            svg::Panel {
                y_label: "y1, mm".into(),
                series: vec![
                    svg::Series {
                        label: "Co-Simulation".into(),
                        color: svg::PALETTE[0].into(),
                        values: y1.iter().map(|v| v * 1e3).collect(),
                    },
                    svg::Series {
                        label: "Model Exchange".into(),
                        color: svg::PALETTE[1].into(),
                        values: me.y1.iter().map(|v| v * 1e3).collect(),
                    },
                ],
            },
            svg::Panel {
                y_label: "ME - CS, µm".into(),
                series: vec![svg::Series {
                    label: "y1 difference".into(),
                    color: svg::PALETTE[2].into(),
                    values: diff,
                }],
            },
        ],
    };
    Ok(doc::MeComparison {
        svg: svg::render_svg(&fig)?,
        max_difference: max_diff,
        peak_to_peak: ptp,
        events: me.events,
        step: me_sim::STEP,
    })
}

/// The library crates of every FMU, the quarter car's first.
fn library_crates(components: &[component_fmu::Component]) -> Vec<&'static str> {
    std::iter::once(LIBRARY_CRATE)
        .chain(components.iter().map(|c| c.library_crate))
        .collect()
}

/// Builds the Linux library of `krate` and reads it back, and reads back its win64 DLL of
/// `win` when there is one: both checked, with their documentation texts. Returns the path of
/// the Linux library (the documentation run loads it) and the binaries.
fn binaries(
    paths: &Paths,
    kind: portable::BuildKind,
    win: Option<&win64::Win64Build>,
    krate: &str,
) -> Result<(PathBuf, fmu_zip::Binaries), String> {
    let so = portable::build_library(&paths.workspace, &paths.target, krate, kind)?;
    let linux64 = std::fs::read(&so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let linux64_text = check_binary(&so, &linux64, kind)?.doc_text();
    let win64 = match win {
        Some(w) => {
            let dll = w.dll(krate)?;
            let bytes =
                std::fs::read(dll).map_err(|e| format!("cannot read {}: {e}", dll.display()))?;
            let text = win64::check_dll(dll, &bytes)?;
            Some((bytes, text))
        }
        None => None,
    };
    Ok((
        so,
        fmu_zip::Binaries {
            linux64,
            linux64_text,
            win64,
        },
    ))
}

/// `build`: compile, check, document (with a default run through the importer), package.
fn build(paths: &Paths, opts: BuildOptions) -> Result<Built, String> {
    let components = [
        road_fmu::component(),
        corner_fmu::component(),
        chassis_fmu::component(),
    ];
    let win = win64::build_dlls(
        &paths.workspace,
        &paths.target,
        &library_crates(&components),
        opts.win64,
    )?;
    let (so, bins) = binaries(paths, opts.kind, win.as_ref(), LIBRARY_CRATE)?;

    // Default run for the documentation, through the importer, on the binary just built.
    let lib = fmi2_importer::FmuLibrary::load(&so)?;
    let resources = sim::file_uri(&paths.target.join("fmu").join("resources"));
    let out = sim::simulate(
        &lib,
        md::GUID,
        &resources,
        &default_experiment(),
        &[],
        &channels()?,
        &summary_vrs()?,
    )
    .map_err(|e| format!("default run for the documentation failed: {e}"))?;
    // The reference result of the cross-check package, from the same binary.
    let exp = default_experiment();
    let reference = reference_run(&lib, &resources)
        .map_err(|e| format!("reference run of the cross-check package failed: {e}"))?;
    // The same experiment through the Model Exchange interface, against the CS run.
    let me = me_sim::simulate(
        &lib,
        md::GUID,
        &resources,
        (exp.start, exp.stop, exp.step),
        md::NUMBER_OF_CONTINUOUS_STATES,
        md::NUMBER_OF_EVENT_INDICATORS,
        md::vr::y1,
    )
    .map_err(|e| format!("Model Exchange run for the documentation failed: {e}"))?;
    let me_figure = me_comparison(&out.trajectory, &me)?;
    drop(lib);
    let fig = report::doc_figure(
        &out.trajectory,
        &format!(
            "{}: DefaultExperiment with default parameters",
            md::MODEL_IDENTIFIER
        ),
    )?;
    let plot = svg::render_svg(&fig)?;
    let summary: Vec<(String, f64, String)> = out
        .summary
        .iter()
        .map(|(n, v)| (n.clone(), *v, unit_of(n)))
        .collect();
    let (ref_csv_name, ref_svg_name) = crosscheck::doc_file_names();
    let html = doc::index_html(
        &doc::DocModel::quarter_car(),
        &doc::DocContext {
            plot_svg: &plot,
            summary: &summary,
            binaries: &bins,
            reference_files: Some((&ref_csv_name, &ref_svg_name)),
            model_exchange: Some(&me_figure),
        },
    );

    let fmu = paths.fmu();
    let mut entries =
        fmu_zip::fmu_entries(md::MODEL_IDENTIFIER, md::MODEL_DESCRIPTION_XML, &bins, html);
    for (name, text) in [
        (&ref_csv_name, &reference.ref_csv),
        (&ref_svg_name, &reference.plot_svg),
    ] {
        entries.push(fmu_zip::Entry {
            name: format!("documentation/{name}"),
            data: text.clone().into_bytes(),
        });
    }
    fmu_zip::write_zip_checked(&fmu, &entries)?;
    println!(
        "fmu: {} ({})",
        fmu.display(),
        fmu_zip::platforms(&bins).join(", ")
    );
    let mut platforms = vec![crosscheck::PlatformReference {
        platform: "linux64",
        reference: &reference,
        binary: &bins.linux64_text,
    }];
    // The win64 reference is the Windows binary's own run, under Wine; the two platforms compute
    // the same numbers, so the files must be the same text.
    let win_reference;
    if let Some((_, text)) = &bins.win64 {
        let (ref_csv, in_csv) = win64::reference_under_wine(&paths.workspace, &paths.target, &fmu)?;
        for (name, linux, windows) in [
            ("_ref.csv", &reference.ref_csv, &ref_csv),
            ("_in.csv", &reference.in_csv, &in_csv),
        ] {
            if linux != windows {
                let line = linux
                    .lines()
                    .zip(windows.lines())
                    .position(|(a, b)| a != b)
                    .map_or_else(
                        || "their lengths".to_string(),
                        |i| format!("line {}", i + 1),
                    );
                return Err(format!(
                    "the win64 binary's {name} differs from the linux64 one's at {line}: the platforms must compute the same numbers"
                ));
            }
        }
        win_reference = crosscheck::Reference {
            ref_csv,
            in_csv,
            ref_opt: reference.ref_opt.clone(),
            plot_svg: reference.plot_svg.clone(),
        };
        platforms.push(crosscheck::PlatformReference {
            platform: "win64",
            reference: &win_reference,
            binary: text,
        });
    }
    let tree = crosscheck::write_tree(
        &paths.target.join("fmu").join("cross-check"),
        &fmu,
        &platforms,
        &exp,
    )?;
    println!(
        "cross-check files: {} (platforms {})",
        tree.display(),
        platforms
            .iter()
            .map(|p| p.platform)
            .collect::<Vec<_>>()
            .join(", ")
    );
    let [road, corner, chassis] = &components;
    let road_fmu = component_fmu::build(paths, opts.kind, win.as_ref(), road)?;
    let corner_fmu = component_fmu::build(paths, opts.kind, win.as_ref(), corner)?;
    let chassis_fmu = component_fmu::build(paths, opts.kind, win.as_ref(), chassis)?;
    rover_system::build(paths, &chassis_fmu, &corner_fmu)?;
    Ok(Built {
        fmu,
        road_fmu,
        corner_fmu,
        chassis_fmu,
    })
}

/// The platform folder of `binaries/` whose library this program loads, and its file name.
fn platform_binary(id: &str) -> (&'static str, String) {
    if cfg!(windows) {
        ("win64", format!("{id}.dll"))
    } else {
        ("linux64", format!("{id}.so"))
    }
}

/// The cross-check reference of the quarter car's DefaultExperiment, run on `lib` (the build's
/// own on the Linux binary, `reference` on this platform's binary).
fn reference_run(
    lib: &fmi2_importer::FmuLibrary,
    resources: &str,
) -> Result<crosscheck::Reference, String> {
    let exp = default_experiment();
    let run = sim::simulate(
        lib,
        md::GUID,
        resources,
        &exp,
        &[],
        &crosscheck::channels()?,
        &[],
    )?;
    crosscheck::Reference::from_run(&run, &exp)
}

/// `reference`: the cross-check reference of the quarter car from the archive `fmu`, computed
/// by the binary of this platform, written to `out`.
fn reference_cmd(fmu: &Path, out: &Path) -> Result<(), String> {
    let tmp = TempDir(std::env::temp_dir().join(format!("lunar_rover_ref_{}", std::process::id())));
    let _ = std::fs::remove_dir_all(&tmp.0);
    unpack::unzip(fmu, &tmp.0)?;
    let (platform, file) = platform_binary(md::MODEL_IDENTIFIER);
    let so = tmp.0.join("binaries").join(platform).join(file);
    let lib = fmi2_importer::FmuLibrary::load(&so)?;
    let reference = reference_run(&lib, &sim::file_uri(&tmp.0.join("resources")))
        .map_err(|e| format!("reference run of {} failed: {e}", so.display()))?;
    drop(lib);
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for (suffix, text) in [
        ("_ref.csv", &reference.ref_csv),
        ("_in.csv", &reference.in_csv),
    ] {
        let p = out.join(format!("{}{suffix}", md::MODEL_IDENTIFIER));
        std::fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    println!(
        "reference of {} on {platform}: {}",
        fmu.display(),
        out.display()
    );
    Ok(())
}

/// Removes a directory tree when dropped.
struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `run`: build, unzip, load as an importer would, simulate, write CSV and SVG, print summary.
/// `rover`: builds, then runs the rover system against the monolithic rover.
fn rover(paths: &Paths, opts: &RunOptions) -> Result<(), String> {
    if opts.step.is_some() || !opts.settings.is_empty() {
        return Err(format!(
            "rover takes --stop, --out, --host-glibc and --host-only only\n{USAGE}"
        ));
    }
    let built = build(
        paths,
        BuildOptions::from_env(opts.host_glibc, opts.host_only)?,
    )?;
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| paths.workspace.join("out"));
    rover_system::rover_cmd(
        paths,
        &built.chassis_fmu,
        &built.corner_fmu,
        opts.stop.unwrap_or(10.0),
        &out,
    )
}

fn run(paths: &Paths, opts: &RunOptions) -> Result<(), String> {
    let built = build(
        paths,
        BuildOptions::from_env(opts.host_glibc, opts.host_only)?,
    )?;
    let tmp = TempDir(std::env::temp_dir().join(format!("lunar_rover_fmu_{}", std::process::id())));
    let _ = std::fs::remove_dir_all(&tmp.0);
    unpack::unzip(&built.fmu, &tmp.0)?;

    // As an importer: everything from the unzipped archive.
    let md_path = tmp.0.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&md_path)
        .map_err(|e| format!("cannot read {}: {e}", md_path.display()))?;
    let desc =
        FmiModelDescription::from_xml(&xml).map_err(|e| format!("{}: {e}", md_path.display()))?;
    let guid = &desc.guid;
    let id = &desc
        .co_simulation
        .as_ref()
        .ok_or("modelDescription.xml has no CoSimulation modelIdentifier")?
        .model_identifier;
    let chans = channels()?;
    let summary = summary_vrs()?;
    let table_names = chans
        .iter()
        .map(|c| match c {
            sim::Channel::Real(n, vr) | sim::Channel::Boolean(n, vr) => (n.as_str(), *vr),
        })
        .chain(summary.iter().map(|(n, vr)| (n.as_str(), *vr)))
        .chain(opts.settings.iter().map(|s| (s.name.as_str(), s.vr)));
    for (name, vr) in table_names {
        vars::check_declared(&desc, name, vr)?;
    }
    let (platform, file) = platform_binary(id);
    let so = tmp.0.join("binaries").join(platform).join(file);
    let lib = fmi2_importer::FmuLibrary::load(&so)?;
    println!(
        "loaded {} (fmi2GetVersion {}, types platform {})",
        so.display(),
        lib.get_version(),
        lib.get_types_platform()
    );
    let resources = sim::file_uri(&tmp.0.join("resources"));

    let mut exp = default_experiment();
    if let Some(s) = opts.stop {
        exp.stop = s;
    }
    if let Some(h) = opts.step {
        exp.step = h;
    }
    let t0 = std::time::Instant::now();
    let out = sim::simulate(
        &lib,
        guid,
        &resources,
        &exp,
        &opts.settings,
        &chans,
        &summary,
    )?;
    let wall = t0.elapsed().as_secs_f64();
    drop(lib);

    let out_dir = opts
        .out
        .clone()
        .unwrap_or_else(|| paths.workspace.join("out"));
    std::fs::create_dir_all(&out_dir)
        .map_err(|e| format!("cannot create {}: {e}", out_dir.display()))?;
    let csv_path = out_dir.join("default_run.csv");
    std::fs::write(&csv_path, report::csv(&out.trajectory)?)
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    let mut title = format!("{id}: {} to {} s, step {} s", exp.start, exp.stop, exp.step);
    if !opts.settings.is_empty() {
        let s: Vec<String> = opts
            .settings
            .iter()
            .map(|s| format!("{}={}", s.name, s.value))
            .collect();
        title.push_str(&format!(" ({})", s.join(", ")));
    }
    let svg_text = svg::render_svg(&report::run_figure(&out.trajectory, &title)?)?;
    let svg_path = out_dir.join("default_run.svg");
    std::fs::write(
        &svg_path,
        format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{svg_text}"),
    )
    .map_err(|e| format!("cannot write {}: {e}", svg_path.display()))?;

    println!(
        "ran {} steps ({} to {} s, h = {} s) in {wall:.2} s wall time",
        out.trajectory.time.len() - 1,
        exp.start,
        exp.stop,
        exp.step
    );
    for r in out
        .logs
        .iter()
        .filter(|r| !matches!(r.status, fmi2_importer::Status::Ok))
    {
        println!("FMU log [{}] {}: {}", r.status, r.category, r.message);
    }
    println!("summary:");
    for (name, v) in &out.summary {
        println!("  {name:<18} = {v:>12.6} {}", unit_of(name));
    }
    println!("fmu: {}", built.fmu.display());
    println!("fmu: {}", built.road_fmu.display());
    println!("fmu: {}", built.corner_fmu.display());
    println!("fmu: {}", built.chassis_fmu.display());
    println!("csv: {}", csv_path.display());
    println!("svg: {}", svg_path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_options_parse() {
        let args = [
            "--stop",
            "2",
            "--step",
            "0.01",
            "--out",
            "/tmp/x",
            "--set",
            "k=7000",
            "--set",
            "road_class=A",
            "--host-glibc",
            "--host-only",
        ];
        let o = parse_run(args.iter().map(|s| s.to_string())).expect("parse");
        assert_eq!(o.stop, Some(2.0));
        assert_eq!(o.step, Some(0.01));
        assert_eq!(o.out.as_deref(), Some(Path::new("/tmp/x")));
        assert_eq!(o.settings.len(), 2);
        assert_eq!(o.settings[1].value, vars::SetValue::Integer(1));
        assert!(o.host_glibc && o.host_only);
        assert!(
            !parse_run(std::iter::empty())
                .expect("no options")
                .host_glibc
        );
        assert!(parse_run(["--stop"].iter().map(|s| s.to_string())).is_err());
        assert!(parse_run(["--bogus"].iter().map(|s| s.to_string())).is_err());
        assert!(parse_run(["--stop", "x"].iter().map(|s| s.to_string())).is_err());
    }

    #[test]
    fn recorded_and_summary_variables_resolve() {
        let c = channels().expect("channels");
        assert_eq!(c.len(), RECORDED.len());
        assert!(matches!(c.last(), Some(sim::Channel::Boolean(n, _)) if n == "in_contact"));
        assert_eq!(summary_vrs().expect("summary").len(), SUMMARY.len());
        for col in report::CSV_COLUMNS {
            assert!(
                RECORDED.contains(&col),
                "{col} is in the CSV but not recorded"
            );
        }
    }
}
