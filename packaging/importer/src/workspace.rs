//! Where this workspace's build puts things: the one rule for the cargo target directory, used
//! by packaging (where it writes the FMUs), packaging's tests and the FMU integration tests
//! (where they find them).

use std::path::{Path, PathBuf};

/// The workspace root: the directory of the root `Cargo.toml` (two levels above this crate's
/// manifest, `packaging/importer`, as compiled).
pub fn root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .parent()
        .and_then(Path::parent)
        .unwrap_or(manifest)
        .to_path_buf()
}

/// The cargo target directory as cargo itself resolves it from the environment:
/// `CARGO_TARGET_DIR` when set and not empty (a relative one taken from the current directory),
/// else `target` below the workspace [`root`]. (A `--target-dir` flag or a `build.target-dir`
/// configuration is not seen: the workspace uses neither.)
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(t) if !t.is_empty() => {
            let t = PathBuf::from(t);
            if t.is_absolute() {
                t
            } else {
                std::env::current_dir().map_or(t.clone(), |d| d.join(&t))
            }
        }
        _ => root().join("target"),
    }
}
