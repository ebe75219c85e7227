//! Reading an FMU (a ZIP archive): extracting it ([`unzip`]), listing its entries
//! ([`entry_names`]) and reading one ([`read_entry`]). The one ZIP reader of the workspace:
//! packaging's runs and checks and the integration tests unpack FMUs with it.

use std::fs::File;
use std::path::Path;

fn open(fmu: &Path) -> Result<zip::ZipArchive<File>, String> {
    let file = File::open(fmu).map_err(|e| format!("cannot open {}: {e}", fmu.display()))?;
    zip::ZipArchive::new(file).map_err(|e| format!("{} is not a ZIP archive: {e}", fmu.display()))
}

/// Extracts every entry of the ZIP archive `fmu` below `dest` (created if needed). Refuses, with
/// the entry named, an entry whose name is not valid and one whose name escapes `dest` (`..`
/// above the root: zip slip); an absolute name is taken below `dest` (the zip crate's
/// `enclosed_name`), so nothing is written outside it.
pub fn unzip(fmu: &Path, dest: &Path) -> Result<(), String> {
    let mut archive = open(fmu)?;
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

/// The raw entry names of the ZIP archive `fmu` (bytes as stored, lossily UTF-8), in archive
/// order.
pub fn entry_names(fmu: &Path) -> Result<Vec<String>, String> {
    Ok(open(fmu)?
        .file_names_raw()
        .map(|n| String::from_utf8_lossy(n).into_owned())
        .collect())
}

/// The bytes of entry `name` of the ZIP archive `fmu`.
pub fn read_entry(fmu: &Path, name: &str) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let mut archive = open(fmu)?;
    let mut entry = archive
        .by_name(name)
        .map_err(|e| format!("{}: no entry {name}: {e}", fmu.display()))?;
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{}: cannot read {name}: {e}", fmu.display()))?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
        let mut w = zip::ZipWriter::new(File::create(path).expect("create"));
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        for (name, data) in entries {
            w.start_file(*name, opts).expect("start");
            w.write_all(data).expect("write");
        }
        w.finish().expect("finish");
    }

    fn scratch(tag: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("fmi2_importer_{tag}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("mkdir");
        d
    }

    #[test]
    fn extracts_lists_and_reads() {
        let d = scratch("archive_ok");
        let fmu = d.join("a.fmu");
        write_zip(
            &fmu,
            &[
                ("modelDescription.xml", b"<x/>"),
                ("binaries/linux64/M.so", b"elf"),
            ],
        );
        assert_eq!(
            entry_names(&fmu).expect("names"),
            ["modelDescription.xml", "binaries/linux64/M.so"]
        );
        assert_eq!(
            read_entry(&fmu, "modelDescription.xml").expect("xml"),
            b"<x/>"
        );
        assert!(read_entry(&fmu, "nothing").is_err());
        let out = d.join("out");
        unzip(&fmu, &out).expect("unzip");
        assert_eq!(
            std::fs::read(out.join("binaries/linux64/M.so")).expect("so"),
            b"elf"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn refuses_entries_that_escape() {
        let d = scratch("archive_slip");
        for (i, name) in ["../evil.txt", "a/../../evil.txt"].into_iter().enumerate() {
            let fmu = d.join(format!("slip{i}.fmu"));
            write_zip(&fmu, &[(name, b"x")]);
            let out = d.join(format!("out{i}"));
            let e = unzip(&fmu, &out).expect_err(name);
            assert!(e.contains("escapes"), "{name}: {e}");
        }
        assert!(!d.join("evil.txt").exists());
        // An absolute name lands below the destination, not at the root.
        let fmu = d.join("abs.fmu");
        write_zip(&fmu, &[("/fmi2_importer_abs_test/evil.txt", b"x")]);
        unzip(&fmu, &d.join("out_abs")).expect("absolute name");
        assert!(!std::path::Path::new("/fmi2_importer_abs_test").exists());
        let inside = d.join("out_abs/fmi2_importer_abs_test/evil.txt");
        assert_eq!(std::fs::read(&inside).expect("inside"), b"x");
        assert!(unzip(&d.join("missing.fmu"), &d.join("o")).is_err());
        let _ = std::fs::remove_dir_all(&d);
    }
}
