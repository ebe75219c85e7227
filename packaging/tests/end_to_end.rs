//! End to end: `packaging run` builds the FMU, runs it through the importer and writes the CSV
//! and SVG; the archive and the outputs are checked here from the outside.

#[path = "../src/pe.rs"]
#[allow(dead_code)]
mod pe;

use std::path::PathBuf;
use std::process::Command;

use fmi2_importer::workspace::target_dir;

/// Whether the build must have made the win64 binaries (tests/run_all.sh sets
/// `LUNAR_FMU_WIN64=require`; a local `--host-only` or toolchain-less build has none).
fn win64_required() -> bool {
    std::env::var("LUNAR_FMU_WIN64").as_deref() == Ok("require")
}

/// Runs `packaging run --stop 2 --set road_class=D --out DIR` (DIR unique per `tag`), returns DIR.
fn run_once(tag: &str) -> PathBuf {
    let out = std::env::temp_dir().join(format!("packaging_e2e_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let res = Command::new(env!("CARGO_BIN_EXE_packaging"))
        .args(["run", "--stop", "2", "--set", "road_class=D", "--out"])
        .arg(&out)
        .output()
        .expect("spawn packaging");
    let stdout = String::from_utf8_lossy(&res.stdout).into_owned();
    assert!(
        res.status.success(),
        "packaging run failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&res.stderr)
    );
    for key in [
        "a_w_rms",
        "mtvv",
        "vdv",
        "airborne_fraction",
        "z0",
        "f_mode1",
        "f_mode2",
        "csv:",
        "svg:",
    ] {
        assert!(stdout.contains(key), "summary lacks {key}:\n{stdout}");
    }
    out
}

#[test]
fn packaging_run_produces_fmu_csv_and_svg() {
    let out = run_once("layout");
    let id = lunar_rover::model_description::MODEL_IDENTIFIER;

    // The archive: exact entry names, no ./, modelDescription at the root, the .so is an ELF.
    let fmu = target_dir().join("fmu").join(format!("{id}.fmu"));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("open fmu")).expect("zip");
    let mut names: Vec<String> = zip
        .file_names_raw()
        .map(|n| String::from_utf8_lossy(n).into_owned())
        .collect();
    names.sort();
    let so_name = format!("binaries/linux64/{id}.so");
    let dll_name = format!("binaries/win64/{id}.dll");
    let has_dll = names.contains(&dll_name);
    assert!(has_dll || !win64_required(), "no {dll_name}: {names:?}");
    names.retain(|n| *n != dll_name);
    assert_eq!(
        names,
        vec![
            so_name.clone(),
            format!("documentation/{id}_ref.csv"),
            format!("documentation/{id}_ref.svg"),
            "documentation/index.html".to_string(),
            "modelDescription.xml".to_string()
        ]
    );
    let mut read = |name: &str| {
        let mut e = zip.by_name(name).expect(name);
        assert_eq!(
            e.compression(),
            zip::CompressionMethod::Deflated,
            "{name} not deflated"
        );
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut e, &mut v).expect("read entry");
        v
    };
    let xml = read("modelDescription.xml");
    assert_eq!(
        xml,
        lunar_rover::model_description::MODEL_DESCRIPTION_XML.as_bytes()
    );
    let so = read(&so_name);
    assert_eq!(&so[..4], b"\x7fELF", "binary is not an ELF");
    assert_eq!(so[4], 2, "binary is not ELF64");
    if has_dll {
        let dll = read(&dll_name);
        let info = pe::read_pe_info(&dll).expect("the DLL is a PE image");
        assert_eq!(info.check_fmu_binary(&pe::fmi2_functions()), Ok(()));
        assert!(
            info.imported_dlls
                .iter()
                .any(|d| d.eq_ignore_ascii_case("KERNEL32.dll"))
        );
    }
    let html = String::from_utf8(read("documentation/index.html")).expect("utf-8 html");
    assert!(html.contains("<svg") && html.contains("Corrections to the paper"));
    assert_eq!(
        html.contains(&dll_name),
        has_dll,
        "the page lists the binaries it carries"
    );
    assert!(html.contains("Model Exchange and Co-Simulation"));
    assert_eq!(
        html.matches("<polyline").count(),
        8,
        "doc plots: y1, y2, q, a1, Fz of the default run; y1 of CS and ME and their difference"
    );

    // The CSV: header, 2 s at 1 ms = 2001 rows, time column exact, in_contact 0/1.
    let csv = std::fs::read_to_string(out.join("default_run.csv")).expect("csv");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("time,y1,y2,q,z,Fz,a1,a_w,in_contact"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    assert!(
        rows.iter()
            .all(|r| r.len() == 9 && r.iter().all(|x| x.is_finite()))
    );
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[2000][0], 2.0);
    assert!(rows.iter().all(|r| r[8] == 0.0 || r[8] == 1.0));
    // static start: y1 - y2 stays bounded and the wheel touches the ground at t = 0
    assert_eq!(rows[0][8], 1.0, "wheel not in contact at the static start");

    // The SVG: well formed enough, two panels, five series.
    let svg = std::fs::read_to_string(out.join("default_run.svg")).expect("svg");
    assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<polyline").count(), 5);
    assert_eq!(svg.matches("class=\"panel\"").count(), 2);
    for label in [
        "y1 sprung mass",
        "y2 wheel centre",
        "q road height",
        "a1 sprung mass",
        "a_w Wk-weighted",
    ] {
        assert!(
            svg.contains(&format!("data-label=\"{label}\"")),
            "svg lacks {label}"
        );
    }
    assert_eq!(
        svg.matches('<').count() - svg.matches("</").count() - svg.matches("/>").count() - 1,
        svg.matches("</").count(),
        "unbalanced tags in the SVG"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// The importer against the real binary: the variadic logger receives the FMU's messages, a
/// wrong GUID is refused with a logged reason, an out-of-range parameter is an error naming it.
#[test]
fn importer_talks_to_the_real_binary() {
    use fmi2_importer::{FmuLibrary, Instance, Status};
    let out = run_once("importer");
    let _ = std::fs::remove_dir_all(&out);
    // The binary the FMU carries (the portable one by default), extracted from the archive.
    let id = lunar_rover::model_description::MODEL_IDENTIFIER;
    let fmu = target_dir().join("fmu").join(format!("{id}.fmu"));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("open fmu")).expect("zip");
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(
        &mut zip
            .by_name(&format!("binaries/linux64/{id}.so"))
            .expect("so entry"),
        &mut bytes,
    )
    .expect("read so");
    let so = std::env::temp_dir().join(format!("packaging_e2e_{}_{id}.so", std::process::id()));
    std::fs::write(&so, &bytes).expect("write so");
    let lib = FmuLibrary::load(&so).expect("load");
    assert_eq!(lib.get_version(), "2.0");
    assert_eq!(lib.get_types_platform(), "default");
    let err = Instance::instantiate(
        &lib,
        "wrong",
        "{00000000-0000-0000-0000-000000000000}",
        "",
        false,
        true,
    )
    .err()
    .expect("wrong GUID must be refused");
    assert!(
        !err.logs.is_empty(),
        "no log record for the wrong GUID: {err}"
    );
    assert!(
        err.logs
            .iter()
            .all(|r| r.instance == "wrong" && r.status == Status::Error),
        "{err}"
    );
    let guid = lunar_rover::model_description::GUID;
    let mut inst = Instance::instantiate(
        &lib,
        "ok",
        guid,
        "file:///nonexistent/resources",
        false,
        true,
    )
    .expect("instantiate");
    let (index, _) = lunar_rover::model_description::by_name("k").expect("k");
    let vr_k = lunar_rover::model_description::value_reference(index).expect("vr");
    assert_eq!(inst.set_real(&[vr_k], &[-1.0]), Status::Error);
    let logs = inst.take_logs();
    let msg = logs
        .iter()
        .find(|r| r.status == Status::Error)
        .map(|r| r.message.clone())
        .unwrap_or_default();
    assert!(
        msg.contains("k") && msg.contains("-1"),
        "error message does not name k = -1: {logs:?}"
    );
    assert!(!msg.contains("%s"), "logger format not rendered: {msg}");
    assert_eq!(inst.set_real(&[vr_k], &[7000.0]), Status::Ok);
    assert_eq!(
        inst.get_real(&[vr_k]),
        Err(Status::Error),
        "GetReal is illegal in Instantiated"
    );
    let logs = inst.free_instance();
    assert!(
        logs.iter().any(|r| r.message.contains("fmi2GetReal")),
        "illegal call not logged: {logs:?}"
    );
    drop(lib);
    let _ = std::fs::remove_file(&so);
}

/// The SSPs carry the component FMUs as packaged: with both platforms' binaries.
#[test]
fn the_ssps_carry_two_platform_fmus() {
    let out = run_once("ssp");
    let _ = std::fs::remove_dir_all(&out);
    for ssp in ["LunarRover.ssp", "LunarRover_decoupled.ssp"] {
        let path = target_dir().join("fmu").join(ssp);
        let mut zip =
            zip::ZipArchive::new(std::fs::File::open(&path).expect("open ssp")).expect("zip");
        let fmus: Vec<String> = zip
            .file_names_raw()
            .map(|n| String::from_utf8_lossy(n).into_owned())
            .filter(|n| n.ends_with(".fmu"))
            .collect();
        assert_eq!(fmus.len(), 2, "{ssp}: {fmus:?}");
        for name in fmus {
            let mut bytes = Vec::new();
            std::io::Read::read_to_end(&mut zip.by_name(&name).expect("fmu entry"), &mut bytes)
                .expect("read fmu");
            let inner = zip::ZipArchive::new(std::io::Cursor::new(bytes)).expect("inner zip");
            let id = name
                .trim_start_matches("resources/")
                .trim_end_matches(".fmu")
                .to_string();
            let entries: Vec<String> = inner
                .file_names_raw()
                .map(|n| String::from_utf8_lossy(n).into_owned())
                .collect();
            assert!(
                entries.contains(&format!("binaries/linux64/{id}.so")),
                "{ssp}/{name}: {entries:?}"
            );
            let has_dll = entries.contains(&format!("binaries/win64/{id}.dll"));
            assert!(has_dll || !win64_required(), "{ssp}/{name}: {entries:?}");
            assert_eq!(
                has_dll,
                entries.iter().any(|e| e.starts_with("binaries/win64/")),
                "{ssp}/{name}: {entries:?}"
            );
        }
    }
}
