//! Building, unpacking and loading the FMU, once per test binary.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use fmi2_importer::FmuLibrary;
use lunar_rover::model_description::MODEL_IDENTIFIER;

/// Environment variable naming an already unpacked FMU directory (set for child processes, so
/// that they neither rebuild nor re-extract while the parent uses the files).
pub const FMU_DIR_ENV: &str = "LUNAR_TEST_FMU_DIR";

/// The packaged archive and the directory it was unpacked into.
struct Unpacked {
    fmu: PathBuf,
    dir: PathBuf,
}

static UNPACKED: OnceLock<Result<Unpacked, String>> = OnceLock::new();
static LIBRARY: OnceLock<FmuLibrary> = OnceLock::new();
static ROAD: OnceLock<Result<Unpacked, String>> = OnceLock::new();
static ROAD_LIBRARY: OnceLock<FmuLibrary> = OnceLock::new();
static CHASSIS: OnceLock<Result<Unpacked, String>> = OnceLock::new();
static CHASSIS_LIBRARY: OnceLock<FmuLibrary> = OnceLock::new();

/// Model identifier of the workspace's second FMU (packaging builds it with the quarter car).
pub const ROAD_PROFILE: &str = "RoadProfile";
/// Model identifier of the rover's chassis FMU (packaging builds it with the quarter car).
pub const ROVER_CHASSIS: &str = "LunarRoverChassis";

/// The cargo target directory (parent of `CARGO_TARGET_TMPDIR`).
pub fn target_dir() -> PathBuf {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    tmp.parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| tmp.to_path_buf())
}

/// Path of the packaged `.fmu` (built on first use).
pub fn fmu_path() -> &'static Path {
    &unpacked().fmu
}

/// Directory holding the unpacked `.fmu` of this test binary.
pub fn fmu_dir() -> &'static Path {
    &unpacked().dir
}

/// The shared library inside the unpacked `.fmu`.
pub fn so_path() -> PathBuf {
    fmu_dir()
        .join("binaries")
        .join("linux64")
        .join(format!("{MODEL_IDENTIFIER}.so"))
}

/// `file:///...` URI of the unpacked `resources` directory (may not exist: the model needs none).
pub fn resource_uri() -> String {
    format!("file://{}/resources", fmu_dir().display())
}

/// The importer's library handle of the unpacked shared library (loaded once).
pub fn load() -> &'static FmuLibrary {
    LIBRARY.get_or_init(|| {
        let so = so_path();
        FmuLibrary::load(&so).unwrap_or_else(|e| panic!("cannot load {}: {e}", so.display()))
    })
}

/// The importer's library handle of the unpacked `RoadProfile.fmu` (built with the quarter car
/// on first use, loaded once).
pub fn load_road_profile() -> &'static FmuLibrary {
    ROAD_LIBRARY.get_or_init(|| {
        let so = road_profile_dir()
            .join("binaries")
            .join("linux64")
            .join(format!("{ROAD_PROFILE}.so"));
        FmuLibrary::load(&so).unwrap_or_else(|e| panic!("cannot load {}: {e}", so.display()))
    })
}

/// Directory holding the unpacked `RoadProfile.fmu` of this test binary.
pub fn road_profile_dir() -> &'static Path {
    let u = ROAD.get_or_init(|| {
        let built = unpacked();
        let fmu = built.fmu.with_file_name(format!("{ROAD_PROFILE}.fmu"));
        let dir = built.dir.with_file_name(format!(
            "{}-{ROAD_PROFILE}",
            built
                .dir
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        ));
        if dir.exists() {
            std::fs::remove_dir_all(&dir)
                .map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
        }
        unzip(&fmu, &dir)?;
        Ok(Unpacked { fmu, dir })
    });
    match u {
        Ok(u) => &u.dir,
        Err(e) => panic!("{e}"),
    }
}

/// The importer's library handle of the unpacked `LunarRoverChassis.fmu` (built with the
/// quarter car on first use, loaded once).
pub fn load_chassis() -> &'static FmuLibrary {
    CHASSIS_LIBRARY.get_or_init(|| {
        let so = chassis_dir()
            .join("binaries")
            .join("linux64")
            .join(format!("{ROVER_CHASSIS}.so"));
        FmuLibrary::load(&so).unwrap_or_else(|e| panic!("cannot load {}: {e}", so.display()))
    })
}

/// Directory holding the unpacked `LunarRoverChassis.fmu` of this test binary.
pub fn chassis_dir() -> &'static Path {
    let u = CHASSIS.get_or_init(|| {
        let built = unpacked();
        let fmu = built.fmu.with_file_name(format!("{ROVER_CHASSIS}.fmu"));
        let dir = built.dir.with_file_name(format!(
            "{}-{ROVER_CHASSIS}",
            built
                .dir
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        ));
        if dir.exists() {
            std::fs::remove_dir_all(&dir)
                .map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
        }
        unzip(&fmu, &dir)?;
        Ok(Unpacked { fmu, dir })
    });
    match u {
        Ok(u) => &u.dir,
        Err(e) => panic!("{e}"),
    }
}

fn unpacked() -> &'static Unpacked {
    match UNPACKED.get_or_init(build_and_unpack) {
        Ok(u) => u,
        Err(e) => panic!("{e}"),
    }
}

fn build_and_unpack() -> Result<Unpacked, String> {
    let fmu = target_dir()
        .join("fmu")
        .join(format!("{MODEL_IDENTIFIER}.fmu"));
    if let Some(dir) = std::env::var_os(FMU_DIR_ENV) {
        return Ok(Unpacked {
            fmu,
            dir: PathBuf::from(dir),
        });
    }
    build_fmu()?;
    if !fmu.is_file() {
        return Err(format!(
            "`cargo run --release -p packaging` did not write {}",
            fmu.display()
        ));
    }
    let stem = std::env::current_exe()
        .ok()
        .and_then(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "tests".to_string());
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fmu-{stem}"));
    if dir.exists() {
        std::fs::remove_dir_all(&dir)
            .map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
    }
    unzip(&fmu, &dir)?;
    Ok(Unpacked { fmu, dir })
}

/// Runs `cargo run --release -p packaging` in the crate root with the `CARGO` of this test run.
fn build_fmu() -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = Command::new(&cargo)
        .args(["run", "--release", "-p", "packaging"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "`cargo run --release -p packaging` failed ({}):\n{}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// Extracts every entry of `archive` below `dest`, refusing entries that escape it.
pub fn unzip(archive: &Path, dest: &Path) -> Result<(), String> {
    let file =
        std::fs::File::open(archive).map_err(|e| format!("open {}: {e}", archive.display()))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not a ZIP: {e}", archive.display()))?;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| format!("entry {i}: {e}"))?;
        let rel = entry
            .enclosed_name()
            .ok_or_else(|| format!("entry {i} ({:?}) escapes the directory", entry.name().ok()))?;
        let out = dest.join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&out).map_err(|e| format!("mkdir {}: {e}", out.display()))?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| format!("mkdir {}: {e}", parent.display()))?;
        }
        let mut f =
            std::fs::File::create(&out).map_err(|e| format!("create {}: {e}", out.display()))?;
        std::io::copy(&mut entry, &mut f).map_err(|e| format!("extract {}: {e}", out.display()))?;
    }
    Ok(())
}

/// The entry names of `archive`, in archive order.
pub fn zip_entry_names(archive: &Path) -> Result<Vec<String>, String> {
    let file =
        std::fs::File::open(archive).map_err(|e| format!("open {}: {e}", archive.display()))?;
    let zip = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not a ZIP: {e}", archive.display()))?;
    zip.file_names()
        .map(|n| {
            n.map(|n| n.into_owned())
                .map_err(|e| format!("entry name: {e}"))
        })
        .collect()
}

/// The bytes of entry `name` of `archive`.
pub fn zip_entry(archive: &Path, name: &str) -> Result<Vec<u8>, String> {
    use std::io::Read as _;
    let file =
        std::fs::File::open(archive).map_err(|e| format!("open {}: {e}", archive.display()))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not a ZIP: {e}", archive.display()))?;
    let mut entry = zip.by_name(name).map_err(|e| format!("{name}: {e}"))?;
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| format!("read {name}: {e}"))?;
    Ok(bytes)
}
