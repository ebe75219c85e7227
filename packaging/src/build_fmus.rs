//! `build`: every FMU of the registry compiled (linux64, and win64 where the toolchain is
//! there), checked, documented with a run through the importer, and zipped; then the rover's
//! SSPs and the registry's listing for the Python tests.

use crate::cli::BuildOptions;
use crate::{
    Paths, chassis_fmu, component_fmu, corner_fmu, elf, fmu_zip, pe, portable, quarter_car_fmu,
    road_fmu, rover_system, win64,
};
use lunar_rover::model_description::RegisteredFmu;
use std::path::{Path, PathBuf};

/// What `build` produced: the archive of every registered FMU.
pub struct Built {
    /// (FMU, its archive), in registry order.
    fmus: Vec<(RegisteredFmu, PathBuf)>,
}

impl Built {
    /// The archive of `fmu`.
    pub fn fmu(&self, fmu: RegisteredFmu) -> &Path {
        self.fmus
            .iter()
            .find(|(f, _)| *f == fmu)
            .map(|(_, p)| p.as_path())
            .expect("build packages every registered FMU")
    }

    /// Every archive, in registry order.
    pub fn archives(&self) -> impl Iterator<Item = &Path> {
        self.fmus.iter().map(|(_, p)| p.as_path())
    }
}

/// `build` from the command line.
pub fn build_cmd(opts: BuildOptions) -> Result<(), String> {
    Paths::discover().and_then(|p| build(&p, opts).map(|_| ()))
}

/// Parses the ELF image that is going to be zipped; fails on any dependency beyond
/// [`elf::ALLOWED_NEEDED`] and, for a portable build, on any glibc version above the baseline.
pub fn check_binary(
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

/// Builds the Linux library of `krate` and reads it back, and reads back its win64 DLL of
/// `win` when there is one: both checked, with their documentation texts. Returns the path of
/// the Linux library (the documentation run loads it) and the binaries.
pub fn binaries(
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

/// `build`: every registered FMU of the product (and the test models if asked) compiled,
/// checked, documented (with a default run through the importer) and packaged, then the
/// rover's SSPs, then `<target>/fmu/registry.txt` (the model identifiers of the FMUs built, one
/// per line, registry order: the Python tests' list of FMUs). A test model not asked for is
/// removed from `<target>/fmu`, so that the folder holds what the listing says.
pub fn build(paths: &Paths, opts: BuildOptions) -> Result<Built, String> {
    let (wanted, skipped): (Vec<RegisteredFmu>, Vec<RegisteredFmu>) = RegisteredFmu::ALL
        .into_iter()
        .partition(|f| opts.test_models || !f.entry().test_only);
    let crates: Vec<&str> = wanted.iter().map(|f| f.entry().library_crate).collect();
    let win = win64::build_dlls(&paths.workspace, &paths.target, &crates, opts.win64)?;
    let mut fmus = Vec::new();
    for fmu in wanted {
        let (so, bins) = binaries(paths, opts.kind, win.as_ref(), fmu.entry().library_crate)?;
        // The FMUs with documentation of their own; any other (the test model, an FMU just
        // registered) gets the page the generic component makes from its table. The arm stays
        // when every FMU has its own, hence the allow.
        let component = match fmu {
            RegisteredFmu::LunarRoverQuarterCar => None,
            RegisteredFmu::RoadProfile => Some(road_fmu::component()),
            RegisteredFmu::LunarRoverCorner => Some(corner_fmu::component()),
            RegisteredFmu::LunarRoverChassis => Some(chassis_fmu::component()),
            #[allow(unreachable_patterns)]
            other => Some(component_fmu::Component::generic(other)),
        };
        let archive = match component {
            None => quarter_car_fmu::package(paths, &so, &bins)?,
            Some(c) => component_fmu::package(paths, &so, &bins, &c)?,
        };
        fmus.push((fmu, archive));
    }
    for fmu in skipped {
        let stale = paths.fmu_of(fmu.identifier());
        if stale.exists() {
            std::fs::remove_file(&stale)
                .map_err(|e| format!("cannot remove {}: {e}", stale.display()))?;
        }
    }
    let built = Built { fmus };
    rover_system::build(
        paths,
        built.fmu(RegisteredFmu::LunarRoverChassis),
        built.fmu(RegisteredFmu::LunarRoverCorner),
    )?;
    let listing = paths.target.join("fmu").join("registry.txt");
    let text: String = built
        .fmus
        .iter()
        .map(|(f, _)| format!("{}\n", f.identifier()))
        .collect();
    std::fs::write(&listing, text)
        .map_err(|e| format!("cannot write {}: {e}", listing.display()))?;
    Ok(built)
}
