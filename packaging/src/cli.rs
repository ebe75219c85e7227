//! The command line of `packaging`: its usage text and the options of `build`, `run` and
//! `rover`, parsed strictly (an unknown flag, a missing or unparsable value is an error).

use crate::{portable, vars, win64};
use std::path::PathBuf;

/// Options of `run`.
pub struct RunOptions {
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub out: Option<PathBuf>,
    pub settings: Vec<vars::Setting>,
    /// Build against the host's glibc instead of the portable baseline.
    pub host_glibc: bool,
    /// Build the host's binaries alone (no win64).
    pub host_only: bool,
}

/// How `build` makes the binaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuildOptions {
    /// The Linux binary's build.
    pub kind: portable::BuildKind,
    /// Whether the Windows binaries are built.
    pub win64: win64::Win64Mode,
    /// Whether the registry's test models are built too (for the test suites; not the product).
    pub test_models: bool,
}

/// The environment variable that asks `build` for the registry's test models too: `1` (yes) or
/// `0` (no, as when unset).
pub const TEST_MODELS_ENV: &str = "LUNAR_FMU_TEST_MODELS";

impl BuildOptions {
    /// From the `--host-glibc` and `--host-only` flags and the environment.
    pub fn from_env(host_glibc: bool, host_only: bool) -> Result<BuildOptions, String> {
        Ok(BuildOptions {
            kind: portable::kind_from_env(host_glibc)?,
            win64: win64::mode_from_env(host_only)?,
            test_models: test_models_from(std::env::var(TEST_MODELS_ENV).ok().as_deref())?,
        })
    }
}

/// Whether the value of [`TEST_MODELS_ENV`] asks for the test models (strictly `1` or `0`).
fn test_models_from(value: Option<&str>) -> Result<bool, String> {
    match value {
        None | Some("" | "0") => Ok(false),
        Some("1") => Ok(true),
        Some(other) => Err(format!("{TEST_MODELS_ENV}={other:?} (allowed: 1 or 0)")),
    }
}

pub const USAGE: &str = "usage: packaging [build] [--host-glibc] [--host-only] [--test-models]
       packaging run [--stop SECONDS] [--step SECONDS] [--out DIR] [--set name=value]... [--host-glibc] [--host-only]
       packaging rover [--stop SECONDS] [--out DIR] [--host-glibc] [--host-only]
       packaging rover-speed [--stop SECONDS] [--host-glibc] [--host-only]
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
       default the build says which step failed and packages linux64 alone); --test-models
       (or LUNAR_FMU_TEST_MODELS=1) also builds the registry's test models (SpringDamper), for
       the test suites, and <target>/fmu/registry.txt then lists them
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
       DIR/LunarRover.csv and DIR/LunarRover.svg (DIR = <workspace>/out)
rover-speed
       build, then time LunarRover.ssp at 1 ms steps through the Jacobi master against the
       monolithic rover to SECONDS (default 10), in turn, five runs of each, and print the
       speed of both and their ratio (a benchmark: it prints figures)";

fn parse_f64(flag: &str, v: Option<String>) -> Result<f64, String> {
    let v = v.ok_or_else(|| format!("{flag} needs a value"))?;
    v.parse()
        .map_err(|_| format!("{flag}: {v:?} is not a number"))
}

pub fn parse_run(mut args: impl Iterator<Item = String>) -> Result<RunOptions, String> {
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

/// The flags of `build`: `--host-glibc`, `--host-only` and `--test-models`, each at most once.
pub fn parse_build(args: impl Iterator<Item = String>) -> Result<BuildOptions, String> {
    let (mut host_glibc, mut host_only, mut test_models) = (false, false, false);
    for a in args {
        match a.as_str() {
            "--host-glibc" if !host_glibc => host_glibc = true,
            "--host-only" if !host_only => host_only = true,
            "--test-models" if !test_models => test_models = true,
            other => {
                return Err(format!(
                    "build takes only --host-glibc, --host-only and --test-models, got {other:?}\n{USAGE}"
                ));
            }
        }
    }
    let mut o = BuildOptions::from_env(host_glibc, host_only)?;
    o.test_models |= test_models;
    Ok(o)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
    fn the_test_models_are_asked_for_strictly() {
        assert_eq!(test_models_from(None), Ok(false));
        assert_eq!(test_models_from(Some("0")), Ok(false));
        assert_eq!(test_models_from(Some("1")), Ok(true));
        assert!(
            test_models_from(Some("yes"))
                .unwrap_err()
                .contains("allowed: 1 or 0")
        );
        assert!(
            parse_build(
                ["--test-models", "--test-models"]
                    .iter()
                    .map(|s| s.to_string())
            )
            .is_err()
        );
    }
}
