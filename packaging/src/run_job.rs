//! `run` and `rover`: build, then run the quarter car through the FMI 2.0 importer exactly as a
//! master would (CSV, SVG and the ride summary), or the rover's system of FMUs against the
//! monolithic rover.

use crate::cli::{BuildOptions, RunOptions, USAGE};
use crate::quarter_car_fmu::{
    TempDir, channels, default_experiment, platform_binary, summary_vrs, unit_of,
};
use crate::{Paths, build_fmus, report, rover_system, sim, svg, vars};
use fmi2_importer::archive;
use lunar_rover::model_description::RegisteredFmu;
use model_description::schema::FmiModelDescription;

/// `rover`: builds, then runs the rover system against the monolithic rover.
pub fn rover(paths: &Paths, opts: &RunOptions) -> Result<(), String> {
    if opts.step.is_some() || !opts.settings.is_empty() {
        return Err(format!(
            "rover takes --stop, --out, --host-glibc and --host-only only\n{USAGE}"
        ));
    }
    let built = build_fmus::build(
        paths,
        BuildOptions::from_env(opts.host_glibc, opts.host_only)?,
    )?;
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| paths.workspace.join("out"));
    rover_system::rover_cmd(
        paths,
        built.fmu(RegisteredFmu::LunarRoverChassis),
        built.fmu(RegisteredFmu::LunarRoverCorner),
        opts.stop.unwrap_or(10.0),
        &out,
    )
}

/// Timed runs of each of the system and the monolithic rover behind `rover-speed`.
const SPEED_REPEATS: usize = 5;

/// `rover-speed`: builds, then times the rover system at 1 ms steps against the monolithic
/// rover (to `--stop`, default 10 s) and prints the speeds and their ratio.
pub fn rover_speed(paths: &Paths, opts: &RunOptions) -> Result<(), String> {
    if opts.step.is_some() || !opts.settings.is_empty() || opts.out.is_some() {
        return Err(format!(
            "rover-speed takes --stop, --host-glibc and --host-only only\n{USAGE}"
        ));
    }
    let built = build_fmus::build(
        paths,
        BuildOptions::from_env(opts.host_glibc, opts.host_only)?,
    )?;
    let fmus = rover_system::load_fmus(
        paths,
        built.fmu(RegisteredFmu::LunarRoverChassis),
        built.fmu(RegisteredFmu::LunarRoverCorner),
    )?;
    let stop = opts.stop.unwrap_or(10.0);
    let setup = lunar_rover::rover::system::RoverSetup {
        stop,
        ..Default::default()
    };
    let speed = crate::rover_speed::measure(&fmus, &setup, 0.001, stop, SPEED_REPEATS)?;
    println!("{}", speed.line(setup.corner.h_max));
    Ok(())
}

pub fn run(paths: &Paths, opts: &RunOptions) -> Result<(), String> {
    let built = build_fmus::build(
        paths,
        BuildOptions::from_env(opts.host_glibc, opts.host_only)?,
    )?;
    let tmp = TempDir(std::env::temp_dir().join(format!("lunar_rover_fmu_{}", std::process::id())));
    let _ = std::fs::remove_dir_all(&tmp.0);
    archive::unzip(built.fmu(RegisteredFmu::LunarRoverQuarterCar), &tmp.0)?;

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
    for fmu in built.archives() {
        println!("fmu: {}", fmu.display());
    }
    println!("csv: {}", csv_path.display());
    println!("svg: {}", svg_path.display());
    Ok(())
}
