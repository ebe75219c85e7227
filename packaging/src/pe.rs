//! Reading what a Windows DLL needs and exports, with the `object` crate (PE/COFF headers, the
//! import and export directories), and the rules a win64 FMU binary must meet: x86-64, a DLL,
//! every FMI function exported by its plain name, and imports from Windows' own DLLs only (the
//! mingw runtime, libgcc and winpthread linked in statically, so that nothing but Windows is
//! needed beside the FMU).

use object::Object;
use object::pe;
use object::read::pe::{ImageNtHeaders, ImageOptionalHeader, PeFile64};

/// What the Windows loader needs to load a DLL, and what it exports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PeInfo {
    /// The machine of the COFF header is x86-64 (`IMAGE_FILE_MACHINE_AMD64`).
    pub x86_64: bool,
    /// The image is a DLL (`IMAGE_FILE_DLL`).
    pub dll: bool,
    /// The DLLs it imports from, as named in its import directory (e.g. `KERNEL32.dll`).
    pub imported_dlls: Vec<String>,
    /// Every imported function, as (DLL, function name); by-ordinal imports as `#N`.
    pub imports: Vec<(String, String)>,
    /// The names of its export directory.
    pub exports: Vec<String>,
    /// The subsystem version of the optional header, (major, minor): the loader refuses a DLL
    /// that asks for a newer Windows than it runs on.
    pub subsystem_version: (u16, u16),
}

/// The Windows DLLs a win64 FMU binary may import from (compared case-insensitively): the
/// Win32 API and the C runtime that ships with every Windows (msvcrt), the API sets that Rust's
/// standard library links (`api-ms-win-core-*`), and `bcryptprimitives` (its random numbers).
pub const ALLOWED_DLLS: [&str; 9] = [
    "kernel32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcryptprimitives.dll",
    "advapi32.dll",
    "shell32.dll",
    "api-ms-win-core-",
];

/// A name as text, an ordinal as `#N`.
fn name_or_ordinal(n: object::read::NameOrOrdinal<&[u8]>) -> String {
    match n {
        object::read::NameOrOrdinal::Name(b) => String::from_utf8_lossy(b).into_owned(),
        object::read::NameOrOrdinal::Ordinal(o) => format!("#{o}"),
    }
}

/// Parses a 64-bit PE image.
pub fn read_pe_info(image: &[u8]) -> Result<PeInfo, String> {
    match object::FileKind::parse(image).map_err(|e| format!("not a PE file ({e})"))? {
        object::FileKind::Pe64 => {}
        object::FileKind::Pe32 => return Err("a 32-bit PE image, not x86-64".into()),
        other => return Err(format!("not a PE file ({other:?})")),
    }
    let bad = |e: object::Error| format!("malformed PE: {e}");
    let file = PeFile64::parse(image).map_err(bad)?;
    let header = file.nt_headers().file_header();
    let optional = file.nt_headers().optional_header();
    let mut info = PeInfo {
        x86_64: header.machine.get(object::LittleEndian) == pe::IMAGE_FILE_MACHINE_AMD64,
        dll: header
            .characteristics
            .get(object::LittleEndian)
            .contains(pe::IMAGE_FILE_DLL),
        imported_dlls: Vec::new(),
        imports: Vec::new(),
        exports: Vec::new(),
        subsystem_version: (
            optional.major_subsystem_version(),
            optional.minor_subsystem_version(),
        ),
    };
    for import in file.imports().map_err(bad)? {
        let import = import.map_err(bad)?;
        let dll = String::from_utf8_lossy(import.library()).into_owned();
        if !info.imported_dlls.contains(&dll) {
            info.imported_dlls.push(dll.clone());
        }
        info.imports.push((dll, name_or_ordinal(import.name())));
    }
    for export in file.exports().map_err(bad)? {
        let export = export.map_err(bad)?;
        info.exports.push(name_or_ordinal(export.name()));
    }
    Ok(info)
}

impl PeInfo {
    /// The imported DLLs outside [`ALLOWED_DLLS`].
    pub fn disallowed_dlls(&self) -> Vec<String> {
        self.imported_dlls
            .iter()
            .filter(|d| {
                let d = d.to_ascii_lowercase();
                !ALLOWED_DLLS.iter().any(|a| {
                    if a.ends_with('-') {
                        d.starts_with(a)
                    } else {
                        d == *a
                    }
                })
            })
            .cloned()
            .collect()
    }

    /// The names of `wanted` that the export directory lacks (a decorated `name@8` does not
    /// count: importers look the plain name up), in `wanted`'s order.
    pub fn missing_exports<'a>(&self, wanted: &[&'a str]) -> Vec<&'a str> {
        wanted
            .iter()
            .filter(|w| !self.exports.iter().any(|e| e == *w))
            .copied()
            .collect()
    }

    /// The functions imported from DLLs whose name starts with `prefix` (case-insensitive).
    pub fn functions_from(&self, prefix: &str) -> Vec<&str> {
        let prefix = prefix.to_ascii_lowercase();
        self.imports
            .iter()
            .filter(|(d, _)| d.to_ascii_lowercase().starts_with(&prefix))
            .map(|(_, f)| f.as_str())
            .collect()
    }

    /// Checks the rules of a win64 FMU binary: x86-64, a DLL, imports only from
    /// [`ALLOWED_DLLS`], exports every name of `wanted`. The error names every broken rule.
    pub fn check_fmu_binary(&self, wanted: &[&str]) -> Result<(), String> {
        let mut broken = Vec::new();
        if !self.x86_64 {
            broken.push("its machine is not x86-64".to_string());
        }
        if !self.dll {
            broken.push("it is not a DLL (IMAGE_FILE_DLL unset)".to_string());
        }
        let bad = self.disallowed_dlls();
        if !bad.is_empty() {
            broken.push(format!(
                "it imports from {} (imports: {}); a win64 FMU binary may import only from Windows' own DLLs ({}): link the mingw runtime statically",
                bad.join(", "),
                self.imported_dlls.join(", "),
                ALLOWED_DLLS.join(", ")
            ));
        }
        let missing = self.missing_exports(wanted);
        if !missing.is_empty() {
            broken.push(format!(
                "it does not export {} by its plain name",
                missing.join(", ")
            ));
        }
        if broken.is_empty() {
            Ok(())
        } else {
            Err(broken.join("; "))
        }
    }
}

/// The FMI 2.0 functions every FMU binary of the workspace exports: `export_fmi2!` exports both
/// interfaces (a model without Model Exchange refuses `fmi2ModelExchange` at `fmi2Instantiate`).
pub fn fmi2_functions() -> Vec<&'static str> {
    fmi2::COMMON_AND_CS_FUNCTIONS
        .iter()
        .chain(fmi2::ME_FUNCTIONS.iter())
        .copied()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info() -> PeInfo {
        PeInfo {
            x86_64: true,
            dll: true,
            imported_dlls: vec![
                "KERNEL32.dll".into(),
                "api-ms-win-core-synch-l1-2-0.dll".into(),
            ],
            imports: vec![
                ("KERNEL32.dll".into(), "GetLastError".into()),
                (
                    "api-ms-win-core-synch-l1-2-0.dll".into(),
                    "WaitOnAddress".into(),
                ),
            ],
            exports: vec!["fmi2GetVersion".into(), "fmi2GetReal@16".into()],
            subsystem_version: (5, 2),
        }
    }

    #[test]
    fn the_rules_name_what_is_broken() {
        let ok = info();
        assert_eq!(ok.check_fmu_binary(&["fmi2GetVersion"]), Ok(()));
        assert_eq!(
            ok.functions_from("api-ms-win-core-synch"),
            ["WaitOnAddress"]
        );
        let e = ok
            .check_fmu_binary(&["fmi2GetVersion", "fmi2GetReal"])
            .unwrap_err();
        assert!(
            e.contains("does not export fmi2GetReal by its plain name"),
            "{e}"
        );

        let mut bad = info();
        bad.x86_64 = false;
        bad.dll = false;
        bad.imported_dlls.push("libgcc_s_seh-1.dll".into());
        bad.imported_dlls.push("libwinpthread-1.dll".into());
        let e = bad.check_fmu_binary(&[]).unwrap_err();
        for part in [
            "not x86-64",
            "not a DLL",
            "libgcc_s_seh-1.dll, libwinpthread-1.dll",
            "statically",
        ] {
            assert!(e.contains(part), "{part} not in {e}");
        }
    }

    #[test]
    fn an_elf_file_is_no_pe_file() {
        let candidates = [
            "/lib/x86_64-linux-gnu/libm.so.6",
            "/usr/lib/x86_64-linux-gnu/libm.so.6",
        ];
        let path = candidates
            .iter()
            .find(|p| std::path::Path::new(p).exists())
            .expect("libm.so.6");
        let e = read_pe_info(&std::fs::read(path).expect("read")).unwrap_err();
        assert!(e.starts_with("not a PE file"), "{e}");
        assert!(read_pe_info(b"MZ").is_err());
    }
}
