//! Writing the .fmu archive: fixed layout, forward slashes, no `./` prefix, deflate.

use std::fs::File;
use std::io::Write;
use std::path::Path;

/// One file of the archive: its entry name and its bytes.
pub struct Entry {
    /// Entry name inside the archive, e.g. `binaries/linux64/X.so`.
    pub name: String,
    /// File contents.
    pub data: Vec<u8>,
}

/// Checks that an entry name follows the FMI packaging rules: relative, forward slashes only,
/// no `./` or `..` component, not empty.
pub fn check_entry_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("empty entry name".into());
    }
    if name.starts_with('/') || name.contains('\\') {
        return Err(format!(
            "entry name {name:?} must be relative with forward slashes"
        ));
    }
    if name
        .split('/')
        .any(|c| c.is_empty() || c == "." || c == "..")
    {
        return Err(format!(
            "entry name {name:?} has an empty, '.' or '..' component"
        ));
    }
    Ok(())
}

/// The binaries of one FMU, each read back and checked before it is zipped, with what the
/// documentation says of it.
pub struct Binaries {
    /// The Linux shared library's bytes.
    pub linux64: Vec<u8>,
    /// Its highest GLIBC symbol version and the kind of build (the documentation's text).
    pub linux64_text: String,
    /// The Windows DLL's bytes and the documentation's text on it, when it was built.
    pub win64: Option<(Vec<u8>, String)>,
}

/// The platform folders of `binaries/` that `b` fills, in archive order.
pub fn platforms(b: &Binaries) -> Vec<&'static str> {
    let mut p = vec!["linux64"];
    if b.win64.is_some() {
        p.push("win64");
    }
    p
}

/// The entries of an FMU: `modelDescription.xml` at the root, the binaries under
/// `binaries/linux64/<model_identifier>.so` and `binaries/win64/<model_identifier>.dll`,
/// `documentation/index.html`.
pub fn fmu_entries(
    model_identifier: &str,
    model_description_xml: &str,
    binaries: &Binaries,
    doc_html: String,
) -> Vec<Entry> {
    let mut entries = vec![
        Entry {
            name: "modelDescription.xml".into(),
            data: model_description_xml.as_bytes().to_vec(),
        },
        Entry {
            name: format!("binaries/linux64/{model_identifier}.so"),
            data: binaries.linux64.clone(),
        },
    ];
    if let Some((dll, _)) = &binaries.win64 {
        entries.push(Entry {
            name: format!("binaries/win64/{model_identifier}.dll"),
            data: dll.clone(),
        });
    }
    entries.push(Entry {
        name: "documentation/index.html".into(),
        data: doc_html.into_bytes(),
    });
    entries
}

/// [`write_zip`], then reads the archive's entry names back: they must be `entries`, in order.
pub fn write_zip_checked(path: &Path, entries: &[Entry]) -> Result<(), String> {
    write_zip(path, entries)?;
    let written = fmi2_importer::archive::entry_names(path)?;
    let expected: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
    if written != expected {
        return Err(format!(
            "{} holds {written:?}, expected {expected:?}",
            path.display()
        ));
    }
    Ok(())
}

/// Writes `entries` as a deflated ZIP archive to `path` (parent directories created); the
/// archive is written to a per-process temporary name and renamed, so neither a failure nor a
/// concurrent build leaves a partial .fmu.
pub fn write_zip(path: &Path, entries: &[Entry]) -> Result<(), String> {
    for e in entries {
        check_entry_name(&e.name)?;
    }
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    let tmp = path.with_extension(format!("fmu.partial.{}", std::process::id()));
    let file = File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut zw = zip::ZipWriter::new(file);
    let base = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for e in entries {
        let mode = if e.name.ends_with(".so") || e.name.ends_with(".dll") {
            0o755
        } else {
            0o644
        };
        let opts = base.unix_permissions(mode);
        zw.start_file(e.name.as_str(), opts)
            .map_err(|err| format!("cannot add {}: {err}", e.name))?;
        zw.write_all(&e.data)
            .map_err(|err| format!("cannot write {}: {err}", e.name))?;
    }
    zw.finish()
        .map_err(|e| format!("cannot finish {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path)
        .map_err(|e| format!("cannot rename {} to {}: {e}", tmp.display(), path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_names_are_checked() {
        assert!(check_entry_name("binaries/linux64/X.so").is_ok());
        for bad in [
            "",
            "./modelDescription.xml",
            "/abs",
            "a\\b",
            "a//b",
            "a/../b",
            "dir/",
        ] {
            assert!(check_entry_name(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn zip_layout_round_trips() {
        let dir = std::env::temp_dir().join(format!("packaging_zip_test_{}", std::process::id()));
        let path = dir.join("M.fmu");
        let elf = b"\x7fELF\x02\x01\x01 fake shared object".to_vec();
        let dll = b"MZ fake DLL".to_vec();
        let mut binaries = Binaries {
            linux64: elf.clone(),
            linux64_text: String::new(),
            win64: None,
        };
        assert_eq!(platforms(&binaries), ["linux64"]);
        let names: Vec<String> = fmu_entries("M", "", &binaries, String::new())
            .into_iter()
            .map(|e| e.name)
            .collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/M.so",
                "documentation/index.html"
            ]
        );
        binaries.win64 = Some((dll.clone(), String::new()));
        assert_eq!(platforms(&binaries), ["linux64", "win64"]);
        let entries = fmu_entries(
            "M",
            "<fmiModelDescription/>",
            &binaries,
            "<html></html>".into(),
        );
        write_zip(&path, &entries).expect("write");
        let names = fmi2_importer::archive::entry_names(&path).expect("names");
        assert_eq!(
            names,
            vec![
                "modelDescription.xml",
                "binaries/linux64/M.so",
                "binaries/win64/M.dll",
                "documentation/index.html"
            ]
        );

        let out = dir.join("x");
        fmi2_importer::archive::unzip(&path, &out).expect("unzip");
        assert_eq!(
            std::fs::read(out.join("binaries/linux64/M.so")).expect("so"),
            elf
        );
        assert_eq!(
            std::fs::read(out.join("binaries/win64/M.dll")).expect("dll"),
            dll
        );
        assert_eq!(
            std::fs::read_to_string(out.join("modelDescription.xml")).expect("md"),
            "<fmiModelDescription/>"
        );
        // deflated, not stored
        let file = File::open(&path).expect("open");
        let mut zip = zip::ZipArchive::new(file).expect("zip");
        for i in 0..zip.len() {
            assert_eq!(
                zip.by_index(i).expect("entry").compression(),
                zip::CompressionMethod::Deflated
            );
        }
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .expect("list")
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains("partial"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
        let bad = vec![Entry {
            name: "./x".into(),
            data: vec![],
        }];
        assert!(write_zip(&dir.join("bad.fmu"), &bad).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
