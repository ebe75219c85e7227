//! Load: many instances in threads of one process give the results of running
//! them one after another, bit for bit; instantiate/simulate/free cycles and a million
//! `fmi2DoStep` calls do not grow the resident memory.
//!
//! Resident memory is `VmRSS` of `/proc/self/status`, read after a warm-up (which fills the
//! allocator's pools, the FMU's caches and the test harness' buffers) and again after the
//! measured run. The tests of this file hold one lock, so no other test of the binary allocates
//! while a figure is taken.
//!
//! Bounds (both 2 MiB of growth after the warm-up): an instance of this model allocates tens to
//! hundreds of KiB (road blocks, the running-RMS buffer, the hysteretic soil nodes), so leaking
//! one instance per cycle would add well over 100 MiB in 1000 cycles; leaking as little as 2 KiB
//! per cycle, or 2 bytes per `fmi2DoStep`, crosses the bound. Small, one-off growth of the
//! allocator (a few pages of fragmentation) stays well below it. Leaks smaller than that are the
//! job of `tests/valgrind.sh`.

mod common;

use std::sync::{Barrier, Mutex, MutexGuard};
use std::time::Instant;

use common::model::{Base, model, vr};
use common::run::{Inst, Value, enum_value, initialized};
use fmi2_importer::Status;
use model_description::schema::Causality;

/// Serialises the tests of this file (memory figures must not see another test's allocations).
static SERIAL: Mutex<()> = Mutex::new(());

fn serial() -> MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|p| p.into_inner())
}

/// Resident set size of this process, bytes (`VmRSS` of `/proc/self/status`).
fn rss_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status")
        .unwrap_or_else(|e| panic!("cannot read /proc/self/status: {e}"));
    let line = status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))
        .unwrap_or_else(|| panic!("no VmRSS line in /proc/self/status"));
    let kib: u64 = line
        .split_whitespace()
        .nth(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("cannot parse {line:?}"));
    kib * 1024
}

/// Allowed growth of the resident memory after the warm-up, bytes (see the module docs).
const RSS_GROWTH_BOUND: u64 = 2 * 1024 * 1024;

fn mib(b: u64) -> f64 {
    b as f64 / (1024.0 * 1024.0)
}

/// Value references of every Real output (in `<ModelVariables>` order).
fn real_output_vrs() -> Vec<u32> {
    model().real_outputs().iter().map(|v| v.vr).collect()
}

/// Value references of the Boolean outputs.
fn bool_output_vrs() -> Vec<u32> {
    model()
        .filter(|v| v.base == Base::Boolean && v.causality == Causality::Output)
        .iter()
        .map(|v| v.vr)
        .collect()
}

const CONTACTS: [&str; 3] = ["rigid", "soil", "soil_hysteretic"];
const ROADS: [&str; 3] = ["ar1", "harmonic", "time_filter"];

/// Settings of instance `i` of the concurrency test: its own seed, contact model and road.
fn settings(i: usize) -> Vec<(&'static str, Value)> {
    vec![
        ("seed", Value::Int(1 + 7919 * i as i32)),
        (
            "contact_model",
            Value::Int(enum_value("contact_model", CONTACTS[i % 3])),
        ),
        (
            "road_method",
            Value::Int(enum_value("road_method", ROADS[(i / 3) % 3])),
        ),
        ("road_class", Value::Int(enum_value("road_class", "F"))),
    ]
}

/// Communication steps of each instance of the concurrency test.
const STEPS: usize = 2000;
/// Communication step, s.
const H: f64 = 1e-3;

/// Runs instance `i` (after `start` lets every thread go): every Real output's bits and the
/// Boolean outputs at every communication point, with a speed input that changes every step.
fn run_instance(i: usize, start: Option<&Barrier>) -> Vec<u64> {
    let mut inst: Inst = initialized(&format!("load{i}"), &settings(i));
    let reals = real_output_vrs();
    let bools = bool_output_vrs();
    let v_vr = vr("v");
    let mut bits = Vec::with_capacity((STEPS + 1) * (reals.len() + bools.len()));
    if let Some(b) = start {
        b.wait();
    }
    let record = |inst: &Inst, bits: &mut Vec<u64>| {
        let r = inst
            .get_real(&reals)
            .unwrap_or_else(|s| panic!("load{i}: fmi2GetReal returned {s}: {:?}", inst.logs()));
        bits.extend(r.iter().map(|x| x.to_bits()));
        let b = inst
            .get_boolean(&bools)
            .unwrap_or_else(|s| panic!("load{i}: fmi2GetBoolean returned {s}"));
        bits.extend(b.iter().map(|&x| u64::from(x)));
    };
    record(&inst, &mut bits);
    for k in 0..STEPS {
        let v = 2.0 + 0.5 * lunar_rover::math::sin((k + i) as f64 * 0.05);
        let s = inst.set_real(&[v_vr], &[v]);
        assert_eq!(s, Status::Ok, "load{i}: set v = {v}: {:?}", inst.logs());
        let t = k as f64 * H;
        let s = inst.do_step(t, H, true);
        assert_eq!(
            s,
            Status::Ok,
            "load{i}: fmi2DoStep({t}) returned {s}: {:?}",
            inst.logs()
        );
        record(&inst, &mut bits);
    }
    let s = inst.terminate();
    assert_eq!(s, Status::Ok, "load{i}: fmi2Terminate returned {s}");
    bits
}

/// Number of concurrently running instances.
const INSTANCES: usize = 64;

#[test]
fn sixty_four_instances_in_threads_match_sequential_runs_bit_for_bit() {
    let _g = serial();
    common::load();
    let t0 = Instant::now();
    let sequential: Vec<Vec<u64>> = (0..INSTANCES).map(|i| run_instance(i, None)).collect();
    let t_seq = t0.elapsed();

    let t1 = Instant::now();
    let barrier = Barrier::new(INSTANCES);
    let concurrent: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..INSTANCES)
            .map(|i| {
                let b = &barrier;
                std::thread::Builder::new()
                    .name(format!("load{i}"))
                    .spawn_scoped(scope, move || run_instance(i, Some(b)))
                    .expect("spawn")
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| panic!("a load thread panicked"))
            })
            .collect()
    });
    let t_conc = t1.elapsed();
    println!(
        "{INSTANCES} instances x {STEPS} steps: sequential {:.2} s, concurrent {:.2} s",
        t_seq.as_secs_f64(),
        t_conc.as_secs_f64()
    );

    let width = real_output_vrs().len() + bool_output_vrs().len();
    for (i, (a, b)) in sequential.iter().zip(&concurrent).enumerate() {
        assert_eq!(a.len(), b.len(), "instance {i}: trace lengths differ");
        if let Some(k) = a.iter().zip(b).position(|(x, y)| x != y) {
            let row = k / width;
            let col = k % width;
            panic!(
                "instance {i} ({:?}): output column {col} differs at communication point {row}: \
                 sequential {:e} vs concurrent {:e}",
                settings(i),
                f64::from_bits(a[k]),
                f64::from_bits(b[k])
            );
        }
    }
    // The instances must really differ (else a shared global state could go unnoticed).
    let distinct: std::collections::HashSet<&Vec<u64>> = sequential.iter().collect();
    assert_eq!(
        distinct.len(),
        INSTANCES,
        "some instances with different seeds/contact models gave identical traces"
    );
}

/// One short life: instantiate, initialise (contact model by `i`), `steps` steps, free.
fn short_life(i: usize, steps: usize) {
    let contact = CONTACTS[i % 3];
    let mut inst = initialized(
        "cycle",
        &[
            ("seed", Value::Int(i as i32 % 97 + 1)),
            (
                "contact_model",
                Value::Int(enum_value("contact_model", contact)),
            ),
        ],
    );
    for k in 0..steps {
        let s = inst.do_step(k as f64 * H, H, true);
        assert_eq!(
            s,
            Status::Ok,
            "cycle {i} ({contact}) step {k}: {:?}",
            inst.logs()
        );
    }
    let st = inst.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = inst
        .serialize_fmu_state(&st)
        .expect("fmi2SerializeFMUstate");
    assert!(!bytes.is_empty());
    assert_eq!(inst.free_fmu_state(st), Status::Ok);
    let logs = inst.free_instance();
    assert!(
        logs.iter().all(|r| r.status == Status::Ok),
        "cycle {i}: unexpected log records {logs:?}"
    );
}

const CYCLES: usize = 1000;
const CYCLE_WARMUP: usize = 100;
const CYCLE_STEPS: usize = 100;

#[test]
fn thousand_instantiate_simulate_free_cycles_do_not_grow_resident_memory() {
    let _g = serial();
    common::load();
    for i in 0..CYCLE_WARMUP {
        short_life(i, CYCLE_STEPS);
    }
    let before = rss_bytes();
    let t0 = Instant::now();
    for i in 0..CYCLES {
        short_life(i, CYCLE_STEPS);
    }
    let after = rss_bytes();
    let growth = after.saturating_sub(before);
    println!(
        "{CYCLES} cycles (instantiate, {CYCLE_STEPS} steps, get/serialise/free state, free) in {:.2} s: \
         VmRSS {:.2} MiB -> {:.2} MiB, growth {:.3} MiB (bound {:.1} MiB)",
        t0.elapsed().as_secs_f64(),
        mib(before),
        mib(after),
        mib(growth),
        mib(RSS_GROWTH_BOUND)
    );
    assert!(
        growth < RSS_GROWTH_BOUND,
        "VmRSS grew by {:.3} MiB over {CYCLES} cycles (bound {:.1} MiB)",
        mib(growth),
        mib(RSS_GROWTH_BOUND)
    );
}

/// `fmi2DoStep` calls measured (after `DO_STEP_WARMUP` more).
const DO_STEPS: usize = 1_000_000;
const DO_STEP_WARMUP: usize = 50_000;
/// Communication step of the million-step run, s (below h_max: one internal step per call).
const SMALL_H: f64 = 1e-4;

#[test]
fn a_million_do_steps_do_not_grow_resident_memory() {
    let _g = serial();
    common::load();
    // Every contact model; the hysteretic soil keeps a moving window of nodes, the model whose
    // memory could grow with the distance travelled.
    for contact in CONTACTS {
        million_steps(contact);
    }
}

fn million_steps(contact: &str) {
    let mut inst = initialized(
        &format!("million_{contact}"),
        &[(
            "contact_model",
            Value::Int(enum_value("contact_model", contact)),
        )],
    );
    let y1 = vr("y1");
    let mut k: usize = 0;
    let mut step = |inst: &mut Inst, n: usize| {
        for _ in 0..n {
            let t = k as f64 * SMALL_H;
            let s = inst.do_step(t, SMALL_H, true);
            assert_eq!(
                s,
                Status::Ok,
                "{contact}: fmi2DoStep({t}) #{k}: {:?}",
                inst.logs()
            );
            k += 1;
            if k.is_multiple_of(10_000) {
                let y = inst.get_real(&[y1]).expect("fmi2GetReal y1")[0];
                assert!(y.is_finite(), "{contact}: y1 = {y} after {k} steps");
            }
        }
    };
    step(&mut inst, DO_STEP_WARMUP);
    let before = rss_bytes();
    let t0 = Instant::now();
    step(&mut inst, DO_STEPS);
    let after = rss_bytes();
    let elapsed = t0.elapsed().as_secs_f64();
    let x = inst.get_real(&[vr("X")]).expect("fmi2GetReal X")[0];
    let growth = after.saturating_sub(before);
    println!(
        "{DO_STEPS} fmi2DoStep calls (h = {SMALL_H} s, {contact}, X = {x:.1} m) in {elapsed:.2} s \
         ({:.2} us/call): VmRSS {:.2} MiB -> {:.2} MiB, growth {:.3} MiB (bound {:.1} MiB)",
        elapsed * 1e6 / DO_STEPS as f64,
        mib(before),
        mib(after),
        mib(growth),
        mib(RSS_GROWTH_BOUND)
    );
    assert!(x > 100.0, "{contact}: the wheel travelled only {x} m");
    assert!(
        growth < RSS_GROWTH_BOUND,
        "{contact}: VmRSS grew by {:.3} MiB over {DO_STEPS} fmi2DoStep calls (bound {:.1} MiB)",
        mib(growth),
        mib(RSS_GROWTH_BOUND)
    );
}
