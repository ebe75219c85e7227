//! The FMUs' Windows binaries: `binaries/win64/<modelIdentifier>.dll`, cross-built from the same
//! sources with Debian's Rust and mingw-w64 in a Debian root that
//! `packaging/toolchain/win64/toolchain.sh` makes on first use (pinned packages, kept under
//! `<target>/tools/win64`), then read back by [`check_dll`] before they are zipped.
//!
//! Whether they are built is [`Win64Mode`]: by default they are when the toolchain can be made
//! (root, a Debian mirror) and skipped with one line naming the failed step when it cannot;
//! `LUNAR_FMU_WIN64=require` (the test suite) makes that an error, `--host-only` or
//! `LUNAR_FMU_WIN64=off` skips them.

use crate::pe;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The Rust target of the Windows binaries.
pub const RUST_TARGET: &str = "x86_64-pc-windows-gnu";

/// Environment variable choosing [`Win64Mode`]: `require`, `auto` (or unset) or `off`.
pub const WIN64_ENV: &str = "LUNAR_FMU_WIN64";

/// Whether `build` makes the Windows binaries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Win64Mode {
    /// Always; a toolchain that cannot be made is an error.
    Require,
    /// When the toolchain can be made; otherwise one line says which step failed and the FMUs
    /// carry linux64 alone.
    Auto,
    /// Never (`--host-only`): the FMUs carry linux64 alone.
    Off,
}

/// The mode from the `--host-only` flag and the value of [`WIN64_ENV`].
pub fn mode_from(host_only: bool, env: Option<&str>) -> Result<Win64Mode, String> {
    match (host_only, env.map(str::trim)) {
        (true, Some("require")) => Err(format!(
            "--host-only contradicts {WIN64_ENV}=require: the Windows binaries cannot be both skipped and required"
        )),
        (true, _) | (false, Some("off")) => Ok(Win64Mode::Off),
        (false, None | Some("" | "auto")) => Ok(Win64Mode::Auto),
        (false, Some("require")) => Ok(Win64Mode::Require),
        (false, Some(other)) => Err(format!(
            "{WIN64_ENV}={other:?}: allowed values are require, auto (the default) and off"
        )),
    }
}

/// The mode of this process: `--host-only` or the environment.
pub fn mode_from_env(host_only: bool) -> Result<Win64Mode, String> {
    let env = std::env::var(WIN64_ENV).ok();
    mode_from(host_only, env.as_deref())
}

/// The toolchain script of the workspace.
pub fn toolchain_script(workspace: &Path) -> PathBuf {
    workspace.join("packaging/toolchain/win64/toolchain.sh")
}

/// The Windows binaries of one build: each library crate's DLL.
pub struct Win64Build {
    dlls: Vec<(String, PathBuf)>,
}

impl Win64Build {
    /// The DLL of library crate `krate`.
    pub fn dll(&self, krate: &str) -> Result<&Path, String> {
        self.dlls
            .iter()
            .find(|(k, _)| k == krate)
            .map(|(_, p)| p.as_path())
            .ok_or_else(|| format!("no win64 DLL was built for {krate}"))
    }
}

/// The last line of a failed toolchain step (the script names the step in it).
fn last_line(text: &str) -> &str {
    text.lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("(no output)")
}

/// Makes the toolchain (unless current), then builds the release DLLs of `crates` in one cargo
/// run. `Ok(None)` when `mode` is [`Win64Mode::Off`], or [`Win64Mode::Auto`] and the toolchain
/// cannot be made (said in one line); a failed compilation is always an error.
pub fn build_dlls(
    workspace: &Path,
    target: &Path,
    crates: &[&str],
    mode: Win64Mode,
) -> Result<Option<Win64Build>, String> {
    if mode == Win64Mode::Off {
        eprintln!("packaging: --host-only: no win64 binaries, the FMUs carry linux64 alone");
        return Ok(None);
    }
    let script = toolchain_script(workspace);
    let ensure = Command::new("bash")
        .arg(&script)
        .arg("ensure")
        .current_dir(workspace)
        .env("CARGO_TARGET_DIR", target)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .map_err(|e| format!("cannot run bash {}: {e}", script.display()))?;
    let log = String::from_utf8_lossy(&ensure.stderr);
    for line in log.lines() {
        eprintln!("packaging: {line}");
    }
    if !ensure.status.success() {
        let why = last_line(&log);
        return match mode {
            Win64Mode::Require => Err(format!(
                "the win64 toolchain cannot be made ({why}) and {WIN64_ENV}=require"
            )),
            _ => {
                eprintln!(
                    "packaging: no win64 binaries ({why}); the FMUs carry linux64 alone ({WIN64_ENV}=require makes this an error)"
                );
                Ok(None)
            }
        };
    }
    let mut cmd = Command::new("bash");
    cmd.arg(&script)
        .args(["cargo", "build", "--release", "--lib", "--quiet"])
        .current_dir(workspace)
        .env("CARGO_TARGET_DIR", target)
        .stdin(Stdio::null());
    for k in crates {
        cmd.args(["-p", k]);
    }
    eprintln!(
        "packaging: cargo build --release --lib --target {RUST_TARGET} -p {} (Debian's Rust in the win64 root)",
        crates.join(" -p ")
    );
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run bash {}: {e}", script.display()))?;
    if !status.success() {
        return Err(format!("building the win64 DLLs failed ({status})"));
    }
    let release = target.join("win64").join(RUST_TARGET).join("release");
    let dlls = crates
        .iter()
        .map(|k| {
            let p = release.join(format!("{k}.dll"));
            if p.is_file() {
                Ok((k.to_string(), p))
            } else {
                Err(format!(
                    "the win64 build succeeded but {} does not exist",
                    p.display()
                ))
            }
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Some(Win64Build { dlls }))
}

/// The quarter car's cross-check reference computed by its win64 binary: builds this program
/// for Windows, runs its `reference` command under Wine on the archive `fmu`, and returns the
/// `_ref.csv` and `_in.csv` it wrote.
pub fn reference_under_wine(
    workspace: &Path,
    target: &Path,
    fmu: &Path,
) -> Result<(String, String), String> {
    let script = toolchain_script(workspace);
    let run = |args: &[&std::ffi::OsStr], what: &str| -> Result<(), String> {
        let status = Command::new("bash")
            .arg(&script)
            .args(args)
            .current_dir(workspace)
            .env("CARGO_TARGET_DIR", target)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .status()
            .map_err(|e| format!("cannot run bash {}: {e}", script.display()))?;
        if status.success() {
            Ok(())
        } else {
            Err(format!("{what} failed ({status})"))
        }
    };
    eprintln!("packaging: the win64 reference: packaging.exe reference under Wine");
    let os = |s: &'static str| std::ffi::OsStr::new(s);
    run(
        &[
            os("cargo"),
            os("build"),
            os("--release"),
            os("--quiet"),
            os("-p"),
            os("packaging"),
            os("--bin"),
            os("packaging"),
        ],
        "building packaging.exe",
    )?;
    let exe = target
        .join("win64")
        .join(RUST_TARGET)
        .join("release")
        .join("packaging.exe");
    // One folder per build: concurrent builds (the tests run two) must not share it.
    let out = target
        .join("win64")
        .join(format!("reference-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    run(
        &[
            os("run"),
            os("/usr/lib/wine/wine64"),
            exe.as_os_str(),
            os("reference"),
            fmu.as_os_str(),
            out.as_os_str(),
        ],
        "the reference run of the win64 binary under Wine",
    )?;
    let id = lunar_rover::model_description::MODEL_IDENTIFIER;
    let read = |suffix: &str| {
        let p = out.join(format!("{id}{suffix}"));
        std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))
    };
    let files = read("_ref.csv").and_then(|r| Ok((r, read("_in.csv")?)));
    let _ = std::fs::remove_dir_all(&out);
    files
}

/// Reads the DLL image that is going to be zipped and refuses it unless it meets
/// [`pe::PeInfo::check_fmu_binary`] for every FMI 2.0 function; returns one line for the
/// documentation and prints what it found.
pub fn check_dll(path: &Path, image: &[u8]) -> Result<String, String> {
    let info = pe::read_pe_info(image).map_err(|e| format!("{}: {e}", path.display()))?;
    let all = pe::fmi2_functions();
    info.check_fmu_binary(&all)
        .map_err(|e| format!("{} is no valid win64 FMU binary: {e}", path.display()))?;
    let (major, minor) = info.subsystem_version;
    let newest: Vec<&str> = ["api-ms-win-core-synch", "bcryptprimitives"]
        .iter()
        .flat_map(|d| info.functions_from(d))
        .collect();
    println!(
        "binary {}: x86-64 DLL; imports only {} (the newest functions: {}); exports all {} fmi2 \
         common, Co-Simulation and Model Exchange functions; subsystem version {major}.{minor}",
        path.display(),
        info.imported_dlls.join(", "),
        newest.join(", "),
        all.len()
    );
    Ok(doc_text(&info))
}

/// The documentation's sentence on the DLL: what it imports and the Windows it needs.
pub fn doc_text(info: &pe::PeInfo) -> String {
    format!(
        "x86-64 Windows DLL built with mingw-w64 and the mingw runtime linked in statically; \
         imports only Windows' own {}; {MIN_WINDOWS}",
        info.imported_dlls.join(", ")
    )
}

/// The lowest Windows the binaries are claimed for, and why.
pub const MIN_WINDOWS: &str = "its imports resolve on Windows 8 / Server 2012 and later \
    (WaitOnAddress of the synchronisation API set and ProcessPrng of bcryptprimitives.dll are \
    the newest), and Rust's standard library for this target supports Windows 10 / Server 2016 \
    and later, the lowest versions claimed; tested under Wine 10";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mode_from_flag_and_environment() {
        assert_eq!(mode_from(false, None), Ok(Win64Mode::Auto));
        assert_eq!(mode_from(false, Some("")), Ok(Win64Mode::Auto));
        assert_eq!(mode_from(false, Some("auto")), Ok(Win64Mode::Auto));
        assert_eq!(mode_from(false, Some("require")), Ok(Win64Mode::Require));
        assert_eq!(mode_from(false, Some("off")), Ok(Win64Mode::Off));
        assert_eq!(mode_from(true, None), Ok(Win64Mode::Off));
        assert_eq!(mode_from(true, Some("auto")), Ok(Win64Mode::Off));
        let e = mode_from(true, Some("require")).unwrap_err();
        assert!(e.contains("contradicts"), "{e}");
        let e = mode_from(false, Some("yes")).unwrap_err();
        assert!(e.contains(WIN64_ENV) && e.contains("\"yes\""), "{e}");
    }

    #[test]
    fn the_failed_step_is_the_last_line() {
        assert_eq!(
            last_line("win64 toolchain: debootstrap ...\nwin64 toolchain: step 'x' failed\n\n"),
            "win64 toolchain: step 'x' failed"
        );
        assert_eq!(last_line(""), "(no output)");
    }

    /// A root that cannot be made (here: a mirror nobody serves, a closed port on loopback; or
    /// no root) fails at once with a line naming the step, which `build_dlls` reports.
    #[test]
    fn a_toolchain_that_cannot_be_made_names_its_step() {
        let workspace = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .expect("workspace");
        let tools = std::env::temp_dir().join(format!("win64_tools_test_{}", std::process::id()));
        let out = Command::new("bash")
            .arg(toolchain_script(workspace))
            .arg("ensure")
            .env("LUNAR_WIN64_TOOLS", &tools)
            .env("LUNAR_WIN64_MIRROR", "http://127.0.0.1:9/debian")
            .stdin(Stdio::null())
            .output()
            .expect("run toolchain.sh");
        let _ = std::fs::remove_dir_all(&tools);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        let line = last_line(&err);
        assert!(line.starts_with("win64 toolchain: step '"), "{err}");
        assert!(
            line.contains("debootstrap trixie from http://127.0.0.1:9/debian")
                || line.contains("needs root"),
            "{err}"
        );
        assert!(!tools.join("win64").join("root").exists());
    }

    #[test]
    fn the_toolchain_is_pinned_exactly() {
        let pins = include_str!("../toolchain/win64/pins.txt");
        let lines: Vec<&str> = pins
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .collect();
        assert!(lines.iter().any(|l| l.starts_with("suite ")));
        for name in [
            "rustc-web",
            "cargo-web",
            "rust-web-src",
            "gcc-mingw-w64-x86-64",
            "wine64",
        ] {
            assert!(
                lines.iter().any(|l| l.starts_with(&format!("{name}="))),
                "{name} is not pinned"
            );
        }
        for l in lines.iter().filter(|l| !l.starts_with("suite ")) {
            let (_, version) = l
                .split_once('=')
                .unwrap_or_else(|| panic!("{l} has no version"));
            assert!(
                !version.is_empty() && !version.contains('*'),
                "{l} is no exact pin"
            );
        }
        assert!(
            toolchain_script(Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()).is_file()
        );
    }
}
