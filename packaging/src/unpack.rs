//! Extracting an .fmu (ZIP) archive.

use std::fs::File;
use std::path::Path;

/// Extracts every entry of the ZIP archive `fmu` below `dest` (created if needed); refuses
/// entries whose names escape `dest` (absolute paths, `..`).
pub fn unzip(fmu: &Path, dest: &Path) -> Result<(), String> {
    let file = File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    let mut archive = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not a ZIP archive: {e}", fmu.display()))?;
    std::fs::create_dir_all(dest).map_err(|e| format!("cannot create {}: {e}", dest.display()))?;
    for i in 0..archive.len() {
        let mut entry = archive
            .by_index(i)
            .map_err(|e| format!("{}: cannot read entry {i}: {e}", fmu.display()))?;
        let name = entry
            .name()
            .map_err(|e| format!("{}: entry {i} has an invalid name: {e}", fmu.display()))?
            .into_owned();
        let rel = entry.enclosed_name().ok_or_else(|| {
            format!(
                "{}: entry {name:?} escapes the extraction directory",
                fmu.display()
            )
        })?;
        let out = dest.join(rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&out)
                .map_err(|e| format!("cannot create {}: {e}", out.display()))?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
        }
        let mut f =
            File::create(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
        std::io::copy(&mut entry, &mut f).map_err(|e| format!("cannot extract {name:?}: {e}"))?;
    }
    Ok(())
}

/// The raw entry names of the ZIP archive `fmu` (bytes as stored, lossily UTF-8), in archive order.
pub fn entry_names(fmu: &Path) -> Result<Vec<String>, String> {
    let file = File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    let archive = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not a ZIP archive: {e}", fmu.display()))?;
    Ok(archive
        .file_names_raw()
        .map(|n| String::from_utf8_lossy(n).into_owned())
        .collect())
}

/// The bytes of entry `name` of the ZIP archive `fmu`.
pub fn read_entry(fmu: &Path, name: &str) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let file = File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    let mut archive = zip::ZipArchive::new(file)
        .map_err(|e| format!("{} is not a ZIP archive: {e}", fmu.display()))?;
    let mut entry = archive
        .by_name(name)
        .map_err(|e| format!("{}: no entry {name}: {e}", fmu.display()))?;
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{}: cannot read {name}: {e}", fmu.display()))?;
    Ok(bytes)
}
