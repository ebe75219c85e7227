//! The packaged binary against its baseline: `packaging build` (the default,
//! portable build unless `LUNAR_FMU_HOST_GLIBC=1`) zips a `.so` whose GLIBC symbol versions are
//! all at or below the baseline its documentation states, read both by the packaging tool's
//! ELF reader and independently by `objdump -T`; and the cross-check tree holds that same FMU.

#[path = "../src/elf.rs"]
#[allow(dead_code)]
mod elf;
#[path = "../src/portable.rs"]
#[allow(dead_code)]
mod portable;

use lunar_rover::model_description::MODEL_IDENTIFIER as ID;
use std::path::Path;
use std::process::Command;

use fmi2_importer::workspace::target_dir;

fn entry(fmu: &Path, name: &str) -> Vec<u8> {
    fmi2_importer::archive::read_entry(fmu, name).unwrap_or_else(|e| panic!("{e}"))
}

/// Every `GLIBC_x.y[.z]` version `objdump -T` lists for the file at `so`.
fn objdump_glibc_versions(so: &Path) -> Vec<(u32, u32, u32)> {
    let out = Command::new("objdump")
        .arg("-T")
        .arg(so)
        .output()
        .expect("run objdump -T");
    assert!(out.status.success(), "objdump -T failed: {out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    let mut v: Vec<(u32, u32, u32)> = text
        .split(|c: char| c.is_whitespace() || c == '(' || c == ')')
        .filter(|w| w.starts_with("GLIBC_"))
        .map(|w| elf::glibc_version(w).unwrap_or_else(|| panic!("unnumbered version {w}")))
        .collect();
    v.sort();
    v.dedup();
    v
}

#[test]
fn packaged_binary_stays_within_its_stated_baseline() {
    let build = Command::new(env!("CARGO_BIN_EXE_packaging"))
        .arg("build")
        .output()
        .expect("spawn packaging build");
    let stdout = String::from_utf8_lossy(&build.stdout).into_owned();
    assert!(
        build.status.success(),
        "packaging build failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let kind = portable::kind_from_env(false).expect("LUNAR_FMU_HOST_GLIBC");
    let fmu = target_dir().join("fmu").join(format!("{ID}.fmu"));
    let so_bytes = entry(&fmu, &format!("binaries/linux64/{ID}.so"));
    let info = elf::read_dynamic_info(&so_bytes).expect("parse the packaged .so");
    let assessment = portable::assess(&info, kind).expect("the packaged .so meets its baseline");

    // The documentation states exactly what the binary reached, and the build log said so too.
    let html = String::from_utf8(entry(&fmu, "documentation/index.html")).expect("utf-8");
    let stated = assessment.doc_text();
    assert!(
        html.contains(&stated),
        "index.html does not state {stated:?}"
    );
    assert!(
        stdout.contains(&stated),
        "the build log does not state {stated:?}:\n{stdout}"
    );

    // objdump agrees with the packaging tool's reader.
    let so = std::env::temp_dir().join(format!("portable_test_{}_{ID}.so", std::process::id()));
    std::fs::write(&so, &so_bytes).expect("write .so");
    let versions = objdump_glibc_versions(&so);
    let _ = std::fs::remove_file(&so);
    let max = versions
        .last()
        .copied()
        .expect("the .so needs some GLIBC version");
    assert_eq!(
        Some(max),
        assessment.max_glibc.as_deref().and_then(elf::glibc_version),
        "objdump and the ELF reader disagree: {versions:?}"
    );
    match kind {
        portable::BuildKind::Portable => {
            assert!(
                max <= portable::BASELINE,
                "portable build needs GLIBC {max:?}, above {}: {versions:?}",
                portable::BASELINE_NAME
            );
            assert!(html.contains("portable build against the GLIBC_2.17 baseline"));
        }
        portable::BuildKind::Host => {
            assert!(
                !html.contains("portable build against"),
                "a host build called portable"
            );
        }
    }

    // The cross-check tree carries the same FMU, the reference and its options.
    let dir = target_dir()
        .join("fmu")
        .join("cross-check")
        .join("fmus/2.0/cs/linux64/lunar_rover_packaging")
        .join(env!("CARGO_PKG_VERSION"))
        .join(ID);
    assert_eq!(
        std::fs::read(dir.join(format!("{ID}.fmu"))).expect("tree fmu"),
        std::fs::read(&fmu).expect("fmu"),
        "the tree's FMU is not the packaged one"
    );
    let tree_ref = std::fs::read(dir.join(format!("{ID}_ref.csv"))).expect("tree _ref.csv");
    assert_eq!(
        tree_ref,
        entry(&fmu, &format!("documentation/{ID}_ref.csv")),
        "the FMU's documentation carries a different reference"
    );
    let opt = std::fs::read_to_string(dir.join(format!("{ID}_ref.opt"))).expect("_ref.opt");
    for key in [
        "StartTime, 0",
        "StopTime, 10",
        "StepSize, 0.001",
        "RelTol, ",
    ] {
        assert!(opt.contains(key), "_ref.opt lacks {key:?}:\n{opt}");
    }
    let svg = String::from_utf8(entry(&fmu, &format!("documentation/{ID}_ref.svg"))).expect("svg");
    assert_eq!(
        svg.matches("<polyline").count(),
        10,
        "one line per reference signal"
    );
}
