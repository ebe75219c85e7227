//! `packaging`: builds every FMU of the registry (`model_description::models::REGISTRY`:
//! LunarRoverQuarterCar, RoadProfile, LunarRoverCorner, LunarRoverChassis), each with a linux64
//! and a win64 binary (`build`, the default, [`build_fmus`]), and runs the quarter car through
//! an FMI 2.0 importer exactly as a master would (`run`, [`run_job`]). [`cli`] parses the
//! command line.
//!
//! ```text
//! cargo run -p packaging                      # build target/fmu/<modelIdentifier>.fmu
//! cargo run -p packaging -- run [--stop S] [--step H] [--out DIR] [--set name=value]...
//! cargo run -p packaging -- build --host-glibc # against the host's glibc (not portable)
//! cargo run -p packaging -- build --host-only  # linux64 alone (no win64 binaries)
//! ```

// Plots, tables and reference models here are no FMU's numbers: the platform's functions do.
#![allow(clippy::disallowed_methods)]

mod build_fmus;
mod chassis_fmu;
mod cli;
mod component_fmu;
mod corner_fmu;
mod crosscheck;
mod doc;
mod elf;
mod fmu_zip;
mod me_sim;
mod pe;
mod portable;
mod quarter_car_fmu;
mod report;
mod road_fmu;
mod rover_speed;
mod rover_system;
mod run_job;
mod sim;
mod svg;
mod vars;
mod win64;

use cli::{USAGE, parse_build, parse_run};
use lunar_rover::model_description as md;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Where things are.
struct Paths {
    /// Workspace root (the directory of the root Cargo.toml).
    workspace: PathBuf,
    /// Cargo target directory.
    target: PathBuf,
}

impl Paths {
    fn discover() -> Result<Paths, String> {
        Ok(Paths {
            workspace: fmi2_importer::workspace::root(),
            target: fmi2_importer::workspace::target_dir(),
        })
    }

    /// Where `build` writes the FMU of model `identifier`.
    fn fmu_of(&self, identifier: &str) -> PathBuf {
        self.target.join("fmu").join(format!("{identifier}.fmu"))
    }

    /// Where `build` writes the quarter car's FMU.
    fn fmu(&self) -> PathBuf {
        self.fmu_of(md::MODEL_IDENTIFIER)
    }
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let result = match args.next().as_deref() {
        None | Some("build") => parse_build(args).and_then(build_fmus::build_cmd),
        Some("run") => {
            parse_run(args).and_then(|o| Paths::discover().and_then(|p| run_job::run(&p, &o)))
        }
        Some("rover") => {
            parse_run(args).and_then(|o| Paths::discover().and_then(|p| run_job::rover(&p, &o)))
        }
        Some("rover-speed") => parse_run(args)
            .and_then(|o| Paths::discover().and_then(|p| run_job::rover_speed(&p, &o))),
        Some("reference") => match (args.next(), args.next(), args.next()) {
            (Some(fmu), Some(out), None) => {
                quarter_car_fmu::reference_cmd(Path::new(&fmu), Path::new(&out))
            }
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
