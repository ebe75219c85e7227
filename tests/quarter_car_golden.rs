//! The golden results: the outputs of 10 s runs of the default scenario and of every
//! contact model, load law and road method, through the FMU's C API, pinned bit for bit.
//!
//! For each case, every Real output and calculated parameter (by name) is read at every 1 ms
//! communication point; the file `tests/golden/outputs.txt` holds, per case, an FNV-1a hash of
//! all those bits and the values themselves (as bits) at t = 1, 2, ..., 10 s, so that a
//! mismatch names the first output and time that differ. A refactoring must leave this test
//! passing; a deliberate change of the numbers regenerates the file with
//! `LUNAR_GOLDEN_WRITE=1 cargo test --release --test quarter_car_golden` and says why in its commit.

mod common;

use common::model::{Base, model, vr};
use common::run::{Inst, Value, enum_value, initialized};
use fmi2_importer::Status;
use model_description::schema::Causality;
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::PathBuf;

/// One pinned case: its name and the settings before initialisation.
struct Case {
    name: &'static str,
    settings: Vec<(&'static str, Value)>,
}

fn cases() -> Vec<Case> {
    let e = |var: &str, item: &str| Value::Int(enum_value(var, item));
    let mut out = vec![Case {
        name: "default",
        settings: vec![],
    }];
    for cm in ["rigid", "soil_hysteretic"] {
        out.push(Case {
            name: cm,
            settings: vec![("contact_model", e("contact_model", cm))],
        });
    }
    for law in ["bekker", "wong_reece", "wong_reece_quadrature"] {
        out.push(Case {
            name: law,
            settings: vec![("load_law", e("load_law", law))],
        });
    }
    for road in ["harmonic", "time_filter", "external"] {
        out.push(Case {
            name: road,
            settings: vec![("road_method", e("road_method", road))],
        });
    }
    out
}

/// The external road of the `external` case: a 5 cm bump train, m, at time `t` s.
fn q_ext(t: f64) -> f64 {
    // Portable math: the Windows run feeds the very same input.
    0.05 * lunar_rover::math::sin(std::f64::consts::PI * t)
        .max(0.0)
        .powi(2)
}

/// Every Real output and calculated parameter, by name.
fn pinned_names() -> Vec<String> {
    let mut names: Vec<String> = model()
        .vars
        .iter()
        .filter(|v| {
            v.base == Base::Real
                && matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                )
        })
        .map(|v| v.name.clone())
        .collect();
    names.sort();
    names
}

fn fnv(h: u64, bits: u64) -> u64 {
    bits.to_le_bytes().iter().fold(h, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Runs a case: the hash over every output at every communication point and the outputs at
/// whole seconds.
fn run(case: &Case, names: &[String]) -> (u64, Vec<Vec<u64>>) {
    let mut inst: Inst = initialized("golden", &case.settings);
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let external = case.name == "external";
    let mut hash = 0xcbf2_9ce4_8422_2325;
    let mut seconds = Vec::new();
    for k in 0..10_000 {
        let t = k as f64 * 1e-3;
        if external {
            assert_eq!(inst.set_real(&[vr("q_ext")], &[q_ext(t)]), Status::Ok);
        }
        let s = inst.do_step(t, 1e-3, true);
        assert_eq!(s, Status::Ok, "{}: step {k}: {:?}", case.name, inst.logs());
        let values = inst.get_real(&vrs).expect("outputs");
        for v in &values {
            hash = fnv(hash, v.to_bits());
        }
        if (k + 1) % 1000 == 0 {
            seconds.push(values.iter().map(|v| v.to_bits()).collect());
        }
    }
    (hash, seconds)
}

fn golden_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/outputs.txt")
}

/// The file: a header line with the names, then per case `case <name> <hash>` and ten lines
/// `t=<s> <bits of each output in hex>`.
fn render(names: &[String], results: &[(String, u64, Vec<Vec<u64>>)]) -> String {
    let mut s = String::new();
    writeln!(
        s,
        "# golden outputs of tests/quarter_car_golden.rs; columns: {}",
        names.join(" ")
    )
    .unwrap();
    for (name, hash, seconds) in results {
        writeln!(s, "case {name} {hash:016x}").unwrap();
        for (i, row) in seconds.iter().enumerate() {
            let hex: Vec<String> = row.iter().map(|b| format!("{b:016x}")).collect();
            writeln!(s, "t={} {}", i + 1, hex.join(" ")).unwrap();
        }
    }
    s
}

/// `case -> (hash, rows)` of a rendered file.
type Parsed = BTreeMap<String, (u64, Vec<Vec<u64>>)>;

fn parse(text: &str) -> (Vec<String>, Parsed) {
    let mut lines = text.lines();
    let header = lines.next().expect("header line");
    let names: Vec<String> = header
        .split_once("columns: ")
        .expect("columns")
        .1
        .split(' ')
        .map(str::to_string)
        .collect();
    let mut cases = Parsed::new();
    let mut current = None;
    for line in lines {
        if let Some(rest) = line.strip_prefix("case ") {
            let (name, hash) = rest.split_once(' ').expect("case line");
            let hash = u64::from_str_radix(hash, 16).expect("hash");
            cases.insert(name.to_string(), (hash, Vec::new()));
            current = Some(name.to_string());
        } else if let Some(rest) = line.strip_prefix("t=") {
            let row: Vec<u64> = rest
                .split(' ')
                .skip(1)
                .map(|h| u64::from_str_radix(h, 16).expect("bits"))
                .collect();
            let name = current.as_ref().expect("a case line first");
            cases.get_mut(name).expect("case").1.push(row);
        }
    }
    (names, cases)
}

#[test]
fn outputs_of_every_contact_model_load_law_and_road_method_are_pinned_bit_for_bit() {
    let names = pinned_names();
    assert!(names.len() > 40, "{} pinned outputs", names.len());
    let results: Vec<(String, u64, Vec<Vec<u64>>)> = cases()
        .iter()
        .map(|c| {
            let (h, s) = run(c, &names);
            (c.name.to_string(), h, s)
        })
        .collect();
    let path = golden_path();
    if std::env::var_os("LUNAR_GOLDEN_WRITE").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, render(&names, &results)).unwrap();
        println!("wrote {}", path.display());
        return;
    }
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (LUNAR_GOLDEN_WRITE=1 writes it)", path.display()));
    let (golden_names, golden) = parse(&text);
    assert_eq!(
        golden_names, names,
        "the pinned outputs are not those of the file"
    );
    for (name, hash, seconds) in &results {
        let (g_hash, g_rows) = golden
            .get(name)
            .unwrap_or_else(|| panic!("case {name} is not in the golden file"));
        for (i, (row, g_row)) in seconds.iter().zip(g_rows).enumerate() {
            for (j, (b, g)) in row.iter().zip(g_row).enumerate() {
                assert_eq!(
                    b,
                    g,
                    "{name}: {} at t = {} s is {} (golden {})",
                    names[j],
                    i + 1,
                    f64::from_bits(*b),
                    f64::from_bits(*g)
                );
            }
        }
        assert_eq!(
            hash, g_hash,
            "{name}: the outputs differ from the golden ones between the whole seconds"
        );
    }
    assert_eq!(golden.len(), results.len(), "cases of the golden file");
}

#[test]
fn the_golden_file_round_trips_and_a_changed_bit_is_caught() {
    let names = vec!["a".to_string(), "b".to_string()];
    let results = vec![("x".to_string(), 7u64, vec![vec![1u64, 2]])];
    let text = render(&names, &results);
    let (n, parsed) = parse(&text);
    assert_eq!(n, names);
    assert_eq!(parsed["x"], (7, vec![vec![1, 2]]));
    let changed = text.replace(&format!("{:016x}", 2u64), &format!("{:016x}", 3u64));
    assert_ne!(parse(&changed).1["x"], parsed["x"]);
}
