//! Building, unpacking and loading the workspace's FMUs, once per test binary.
//!
//! `cargo run --release -p packaging` builds every FMU of the workspace into
//! `<target>/fmu/<modelIdentifier>.fmu`; [`workspace_fmu`] gives any of them by its model
//! identifier, unpacked into a directory of this test binary, its shared library loaded and its
//! `modelDescription.xml` parsed. The quarter car's functions ([`load`], [`fmu_dir`], ...) and
//! RoadProfile's ([`load_road_profile`], [`road_profile_dir`]) are thin wrappers over it.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Mutex, OnceLock};

use fmi2_importer::archive::unzip;
/// The importer's archive readers, under the names the tests use.
#[allow(unused_imports)]
pub use fmi2_importer::archive::{entry_names as zip_entry_names, read_entry as zip_entry};
use fmi2_importer::workspace::target_dir;
use fmi2_importer::{FmuLibrary, Instance};
use lunar_rover::model_description::MODEL_IDENTIFIER;

use super::model::Model;

/// Environment variable naming a directory of already packaged FMUs (`<dir>/<id>.fmu`): the
/// tests then take them from there and build nothing. The Windows build of the tests (run under
/// Wine by `tests/win64/run.sh`, where no cargo runs) needs it.
pub const FMU_ARCHIVES_ENV: &str = "LUNAR_TEST_FMU_ARCHIVES";

/// The platform folder of `binaries/` whose library the tests load: the one of the platform the
/// test binary was built for.
pub const PLATFORM: &str = if cfg!(windows) { "win64" } else { "linux64" };

/// Environment variable naming an already unpacked FMU directory of the quarter car (set for
/// child processes, so that they neither rebuild nor re-extract while the parent uses the
/// files); the other FMUs are then taken from its siblings `<dir>-<modelIdentifier>`.
pub const FMU_DIR_ENV: &str = "LUNAR_TEST_FMU_DIR";

/// The model identifiers of every FMU the workspace packages (the generic suites run over
/// each): the registry's (`model_description::models::REGISTRY`), the quarter car first. The
/// suites that make one test module per FMU take the same list from `lunar_rover::for_each_fmu!`.
pub static WORKSPACE_FMUS: std::sync::LazyLock<Vec<&'static str>> =
    std::sync::LazyLock::new(|| {
        model_description::models::REGISTRY
            .iter()
            .map(|f| f.table.model_identifier)
            .collect()
    });

/// Model identifier of the workspace's second FMU (packaging builds it with the quarter car).
pub const ROAD_PROFILE: &str = "RoadProfile";
/// Model identifier of the rover's chassis FMU (packaging builds it with the quarter car).
pub const ROVER_CHASSIS: &str = "LunarRoverChassis";

/// One packaged FMU of the workspace, unpacked and loaded for this test binary.
pub struct WorkspaceFmu {
    /// Its model identifier (the `.fmu` and `.so` file names).
    pub id: String,
    /// The packaged archive, `<target>/fmu/<id>.fmu`.
    pub fmu: PathBuf,
    /// The directory it was unpacked into.
    pub dir: PathBuf,
    /// The importer's handle of `binaries/<PLATFORM>/<id>.so` (`.dll`) in `dir`.
    pub library: FmuLibrary,
    /// Its unpacked `modelDescription.xml`, parsed with the schema types.
    pub model: Model,
}

impl WorkspaceFmu {
    /// `file:///...` URI of the unpacked `resources` directory (which may not exist).
    pub fn resource_uri(&self) -> String {
        fmi2_importer::file_uri(&self.dir.join("resources"))
    }

    /// The shared library inside the unpacked `.fmu`.
    pub fn so_path(&self) -> PathBuf {
        so_in(&self.dir, &self.id)
    }

    /// The GUID of its model description.
    pub fn guid(&self) -> &str {
        &self.model.md.guid
    }

    /// Instantiates it as Co-Simulation with its GUID (panics with the log on failure).
    pub fn instantiate(&'static self, name: &str) -> Instance<'static> {
        Instance::instantiate(
            &self.library,
            name,
            self.guid(),
            &self.resource_uri(),
            false,
            false,
        )
        .unwrap_or_else(|e| panic!("fmi2Instantiate of {} failed: {e}", self.id))
    }
}

/// The FMUs unpacked so far (leaked: they live as long as the test binary).
static REGISTRY: Mutex<Vec<&'static WorkspaceFmu>> = Mutex::new(Vec::new());
/// The outcome of the one packaging build of this test binary.
static BUILT: OnceLock<Result<(), String>> = OnceLock::new();

/// The packaged FMU whose model identifier is `id`: built (once per test binary, every FMU at
/// once), unpacked, loaded and its model description parsed on first use. Panics with the
/// reason if any of it fails.
pub fn workspace_fmu(id: &str) -> &'static WorkspaceFmu {
    let mut registry = REGISTRY.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(found) = registry.iter().find(|f| f.id == id) {
        return found;
    }
    let fmu: &'static WorkspaceFmu =
        Box::leak(Box::new(open(id).unwrap_or_else(|e| panic!("{id}: {e}"))));
    registry.push(fmu);
    fmu
}

/// Builds (unless a parent process did), unpacks, loads and parses FMU `id`.
fn open(id: &str) -> Result<WorkspaceFmu, String> {
    let archives = std::env::var_os(FMU_ARCHIVES_ENV).map(PathBuf::from);
    if archives.is_none() && cfg!(windows) {
        return Err(format!(
            "the Windows build of the tests builds no FMU: set {FMU_ARCHIVES_ENV} to the folder of the packaged .fmu files (tests/win64/run.sh does)"
        ));
    }
    let fmu = archives
        .unwrap_or_else(archive_dir)
        .join(format!("{id}.fmu"));
    let dir = unpack_dir(id);
    let from_parent = std::env::var_os(FMU_DIR_ENV).is_some();
    if !(from_parent && dir.join("modelDescription.xml").is_file()) {
        if !from_parent && std::env::var_os(FMU_ARCHIVES_ENV).is_none() {
            BUILT.get_or_init(build_fmu).clone()?;
        }
        if !fmu.is_file() {
            return Err(format!(
                "`cargo run --release -p packaging` did not write {}",
                fmu.display()
            ));
        }
        if dir.exists() {
            std::fs::remove_dir_all(&dir)
                .map_err(|e| format!("cannot clear {}: {e}", dir.display()))?;
        }
        unzip(&fmu, &dir)?;
    }
    let xml_path = dir.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&xml_path)
        .map_err(|e| format!("read {}: {e}", xml_path.display()))?;
    let model = Model::from_xml(&xml)?;
    let so = so_in(&dir, id);
    let library =
        FmuLibrary::load(&so).map_err(|e| format!("cannot load {}: {e}", so.display()))?;
    Ok(WorkspaceFmu {
        id: id.to_string(),
        fmu,
        dir,
        library,
        model,
    })
}

/// `binaries/linux64/<id>.so` (Windows: `binaries/win64/<id>.dll`) below `dir`.
fn so_in(dir: &Path, id: &str) -> PathBuf {
    let file = if cfg!(windows) {
        format!("{id}.dll")
    } else {
        format!("{id}.so")
    };
    dir.join("binaries").join(PLATFORM).join(file)
}

/// Where FMU `id` is unpacked: `<tmp>/fmu-<test binary>` for the quarter car (or the directory
/// [`FMU_DIR_ENV`] names), its sibling `...-<id>` for the others.
fn unpack_dir(id: &str) -> PathBuf {
    let base = match std::env::var_os(FMU_DIR_ENV) {
        Some(dir) => PathBuf::from(dir),
        None => {
            let stem = std::env::current_exe()
                .ok()
                .and_then(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
                .unwrap_or_else(|| "tests".to_string());
            Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fmu-{stem}"))
        }
    };
    if id == MODEL_IDENTIFIER {
        return base;
    }
    let name = base
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    base.with_file_name(format!("{name}-{id}"))
}

/// The quarter car (the crate's own model identifier).
fn quarter_car() -> &'static WorkspaceFmu {
    workspace_fmu(MODEL_IDENTIFIER)
}

/// The folder of the packaged `.fmu` files: [`FMU_ARCHIVES_ENV`], else `<target>/fmu` (the
/// target directory of `fmi2_importer::workspace::target_dir`, where packaging writes them).
pub fn archive_dir() -> PathBuf {
    std::env::var_os(FMU_ARCHIVES_ENV).map_or_else(|| target_dir().join("fmu"), PathBuf::from)
}

/// Path of the packaged `.fmu` (built on first use).
pub fn fmu_path() -> &'static Path {
    &quarter_car().fmu
}

/// Directory holding the unpacked `.fmu` of this test binary.
pub fn fmu_dir() -> &'static Path {
    &quarter_car().dir
}

/// The shared library inside the unpacked `.fmu`.
pub fn so_path() -> PathBuf {
    quarter_car().so_path()
}

/// `file:///...` URI of the unpacked `resources` directory (may not exist: the model needs none).
pub fn resource_uri() -> String {
    quarter_car().resource_uri()
}

/// The importer's library handle of the unpacked shared library (loaded once).
pub fn load() -> &'static FmuLibrary {
    &quarter_car().library
}

/// The importer's library handle of the unpacked `RoadProfile.fmu` (built with the quarter car
/// on first use, loaded once).
pub fn load_road_profile() -> &'static FmuLibrary {
    &workspace_fmu(ROAD_PROFILE).library
}

/// Directory holding the unpacked `RoadProfile.fmu` of this test binary.
pub fn road_profile_dir() -> &'static Path {
    &workspace_fmu(ROAD_PROFILE).dir
}

/// The importer's library handle of the unpacked `LunarRoverChassis.fmu` (built with the
/// quarter car on first use, loaded once).
pub fn load_chassis() -> &'static FmuLibrary {
    &workspace_fmu(ROVER_CHASSIS).library
}

/// Directory holding the unpacked `LunarRoverChassis.fmu` of this test binary.
pub fn chassis_dir() -> &'static Path {
    &workspace_fmu(ROVER_CHASSIS).dir
}

/// Runs `cargo run --release -p packaging -- build --test-models` in the crate root with the
/// `CARGO` of this test run: every FMU of the registry, its test models included.
fn build_fmu() -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = Command::new(&cargo)
        .args([
            "run",
            "--release",
            "-p",
            "packaging",
            "--",
            "build",
            "--test-models",
        ])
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
