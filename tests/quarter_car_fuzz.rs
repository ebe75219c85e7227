//! Fuzzing the C ABI with proptest, through the packaged shared library.
//!
//! (a) `fmi2DeSerializeFMUstate` gets arbitrary bytes, a valid header followed by arbitrary
//!     bytes, truncations, bit flips and splices of valid serialised states, and valid states
//!     whose payload was altered and then resealed (length and checksum made consistent again,
//!     so the mutation reaches the field checks behind the checksum). It must never crash or
//!     panic; it returns fmi2OK only for a buffer the FMU can really use (fmi2SetFMUstate and the
//!     continuation of the restored state, e.g. fmi2DoStep, work and give finite values), and
//!     fmi2Error with a log line naming the function otherwise.
//! (b) Random sequences of fmi2SetReal/SetInteger/SetBoolean/GetReal/GetInteger/DoStep/
//!     GetFMUstate/SetFMUstate/Reset/EnterInitializationMode/ExitInitializationMode/Terminate
//!     (and SetupExperiment, serialise/deserialise) with valid and invalid value references and
//!     values (NaN, inf, huge, negative): every status is one of OK, Warning, Discard, Error, an
//!     Error always comes with a log line, no log line reports a caught panic, and outputs are
//!     finite whenever the call returned fmi2OK.
//!
//! The short run of the test suite uses 256 cases per property and a fixed seed (reproducible
//! verdict). A long run, with a seed of its own:
//!
//! ```text
//! PROPTEST_CASES=100000 PROPTEST_RNG_SEED=$RANDOM cargo test --release --test quarter_car_fuzz -- --nocapture
//! ```
//!
//! A failing case is shrunk and printed (nothing is persisted to disk); `FUZZ_TRACE=1` prints
//! every call of the sequence property with its status and log. Cases the fuzzers found are
//! kept as the `regression_*` tests at the end. `tests/valgrind.sh` also
//! runs a few cases of both properties under valgrind memcheck.

mod common;

use std::ffi::c_char;
use std::sync::OnceLock;

use common::model::{Base, model, vr};
use common::run::{Inst, Value, enum_value, initialized, instantiate};
use fmi2::export::envelope::fnv1a64;
use fmi2::export::state_machine::ModelState;
use fmi2::fmi2FMUstate;
use fmi2_importer::{FmuState, LogRecord, Status, StatusKind};
use lunar_rover::model_description::quarter_car::TABLE;

/// Magic bytes that open a serialised FMU state of the quarter car.
const SERIAL_MAGIC: &[u8; 8] = TABLE.state_magic;
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError};

/// Cases per property: `PROPTEST_CASES` or 256.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

/// Seed of the suite's short run when `PROPTEST_RNG_SEED` is not set: a fixed seed makes the
/// suite's verdict reproducible; long runs set their own seed.
const SUITE_SEED: u64 = 0x4c52_5143_4655_5a5a;

fn config() -> ProptestConfig {
    // `ProptestConfig::default()` reads the PROPTEST_* environment variables.
    let base = ProptestConfig::default();
    let rng_seed = if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        RngSeed::Fixed(SUITE_SEED)
    } else {
        base.rng_seed
    };
    ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        rng_seed,
        ..base
    }
}

/// The message a caught panic logs (see `src/fmi2/src/export/functions/mod.rs`): never acceptable.
const PANIC_MARK: &str = "panic was caught";

/// Fails the case if any record reports a caught panic or a fatal status.
fn no_panic(logs: &[LogRecord], during: &str) -> Result<(), TestCaseError> {
    for r in logs {
        prop_assert!(
            !r.message.contains(PANIC_MARK),
            "{during}: the FMU caught a panic: {r:?}"
        );
        prop_assert!(
            r.status != Status::Fatal,
            "{during}: fatal log record {r:?}"
        );
    }
    Ok(())
}

/// Fails the case unless `s` is OK, Warning, Discard or Error.
fn allowed_status(s: Status, during: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        matches!(
            s,
            Status::Ok | Status::Warning | Status::Discard | Status::Error
        ),
        "{during} returned {s}"
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// (a) fmi2DeSerializeFMUstate
// ---------------------------------------------------------------------------------------------

/// A valid serialised state and what it was taken from.
struct Sample {
    label: String,
    bytes: Vec<u8>,
}

/// Serialises the current state of `inst`.
fn serialise(inst: &mut Inst, label: &str) -> Sample {
    let st = inst
        .get_fmu_state()
        .unwrap_or_else(|s| panic!("{label}: fmi2GetFMUstate returned {s}"));
    let bytes = inst
        .serialize_fmu_state(&st)
        .unwrap_or_else(|s| panic!("{label}: fmi2SerializeFMUstate returned {s}"));
    assert_eq!(inst.free_fmu_state(st), Status::Ok);
    Sample {
        label: label.to_string(),
        bytes,
    }
}

const CONTACTS: [&str; 3] = ["rigid", "soil", "soil_hysteretic"];
const ROADS: [&str; 4] = ["ar1", "harmonic", "time_filter", "external"];

/// Valid serialised states: every contact model x road method after 0.3 s, and per contact model
/// one state in each of Instantiated, InitializationMode and Terminated.
fn corpus() -> &'static [Sample] {
    static CORPUS: OnceLock<Vec<Sample>> = OnceLock::new();
    CORPUS.get_or_init(|| {
        let mut out = Vec::new();
        for contact in CONTACTS {
            let cm = Value::Int(enum_value("contact_model", contact));
            for road in ROADS {
                let rm = Value::Int(enum_value("road_method", road));
                let mut inst = initialized("corpus", &[("contact_model", cm), ("road_method", rm)]);
                for k in 0..300 {
                    let s = inst.do_step(k as f64 * 1e-3, 1e-3, true);
                    assert_eq!(s, Status::Ok, "corpus {contact}/{road}: {:?}", inst.logs());
                }
                out.push(serialise(
                    &mut inst,
                    &format!("{contact}/{road}/stepComplete"),
                ));
                if road == "ar1" {
                    assert_eq!(inst.terminate(), Status::Ok);
                    out.push(serialise(&mut inst, &format!("{contact}/terminated")));
                }
            }
            let mut inst = instantiate("corpus");
            let Value::Int(cm) = cm else { unreachable!() };
            assert_eq!(inst.set_integer(&[vr("contact_model")], &[cm]), Status::Ok);
            assert_eq!(
                inst.setup_experiment(Some(1e-4), 0.0, Some(10.0)),
                Status::Ok
            );
            out.push(serialise(&mut inst, &format!("{contact}/instantiated")));
            assert_eq!(inst.enter_initialization_mode(), Status::Ok);
            out.push(serialise(
                &mut inst,
                &format!("{contact}/initializationMode"),
            ));
        }
        out
    })
}

/// The parts of a serialised state: header (magic, version, GUID length, GUID) and payload.
fn split(bytes: &[u8]) -> Option<(&[u8], &[u8])> {
    let glen_at = SERIAL_MAGIC.len() + 4;
    let glen = u64::from_le_bytes(bytes.get(glen_at..glen_at + 8)?.try_into().ok()?) as usize;
    let header_end = glen_at + 8 + glen;
    let plen_end = header_end + 8;
    let plen = u64::from_le_bytes(bytes.get(header_end..plen_end)?.try_into().ok()?) as usize;
    let payload = bytes.get(plen_end..plen_end + plen)?;
    Some((&bytes[..header_end], payload))
}

/// A buffer with `header`, a consistent payload length, `payload` and its checksum.
fn reseal(header: &[u8], payload: &[u8]) -> Vec<u8> {
    let mut out = header.to_vec();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv1a64(payload).to_le_bytes());
    out
}

/// 8-byte patterns written over payload fields.
fn special_words() -> Vec<u64> {
    let mut w: Vec<u64> = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        -f64::MAX,
        1e30,
        -1e30,
        1e6,
        -1.0,
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        5e-324,
    ]
    .iter()
    .map(|x| x.to_bits())
    .collect();
    w.extend([
        u64::MAX,
        i64::MIN as u64,
        i64::MAX as u64,
        0x0000_0000_ffff_ffff,
        1,
        2,
    ]);
    w
}

/// How a fuzzed buffer is made.
#[derive(Debug, Clone)]
enum Mutation {
    /// Arbitrary bytes.
    Raw(Vec<u8>),
    /// The valid header of sample `i`, then arbitrary bytes.
    HeaderThen(usize, Vec<u8>),
    /// Sample `i` unchanged (must be accepted and usable).
    Valid(usize),
    /// Sample `i` cut to `at` (modulo its length).
    Truncate(usize, usize),
    /// Sample `i` with the given bits flipped (positions modulo its bit length).
    Flip(usize, Vec<usize>),
    /// The start of sample `a` up to `cut_a`, then sample `b` from `cut_b`.
    Splice(usize, usize, usize, usize),
    /// Sample `i` with an 8-byte special pattern written at payload offset 8*word + 4*half,
    /// resealed.
    Field(usize, usize, bool, usize),
    /// Sample `i` with the FMI state field replaced by `bits`, resealed.
    State(usize, u32),
    /// Sample `i` with payload bytes replaced (position modulo length, value), resealed.
    Bytes(usize, Vec<(usize, u8)>),
    /// Sample `i` with its payload cut to `len` (modulo its length), resealed.
    ShortPayload(usize, usize),
    /// Sample `i` with bytes appended to its payload, resealed.
    LongPayload(usize, Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let idx = any::<usize>();
    let state_bits = prop_oneof![
        (0u32..9).prop_map(|b| 1u32 << b),
        Just(0u32),
        Just(3u32),
        Just(1u32 << 9),
        any::<u32>(),
    ];
    prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..600).prop_map(Mutation::Raw),
        1 => (idx, prop::collection::vec(any::<u8>(), 0..600))
            .prop_map(|(i, b)| Mutation::HeaderThen(i, b)),
        1 => idx.prop_map(Mutation::Valid),
        1 => (idx, any::<usize>()).prop_map(|(i, a)| Mutation::Truncate(i, a)),
        1 => (idx, prop::collection::vec(any::<usize>(), 1..8))
            .prop_map(|(i, p)| Mutation::Flip(i, p)),
        1 => (idx, any::<usize>(), any::<usize>(), any::<usize>())
            .prop_map(|(a, ca, b, cb)| Mutation::Splice(a, ca, b, cb)),
        3 => (idx, 0usize..4096, any::<bool>(), any::<usize>())
            .prop_map(|(i, w, h, v)| Mutation::Field(i, w, h, v)),
        1 => (idx, state_bits).prop_map(|(i, b)| Mutation::State(i, b)),
        2 => (idx, prop::collection::vec((any::<usize>(), any::<u8>()), 1..6))
            .prop_map(|(i, b)| Mutation::Bytes(i, b)),
        1 => (idx, any::<usize>()).prop_map(|(i, l)| Mutation::ShortPayload(i, l)),
        1 => (idx, prop::collection::vec(any::<u8>(), 1..64))
            .prop_map(|(i, b)| Mutation::LongPayload(i, b)),
    ]
}

/// The buffer of a mutation.
fn apply(m: &Mutation) -> Vec<u8> {
    let c = corpus();
    let pick = |i: usize| c[i % c.len()].bytes.as_slice();
    let parts = |i: usize| split(pick(i)).expect("corpus buffers parse");
    match m {
        Mutation::Raw(b) => b.clone(),
        Mutation::HeaderThen(i, b) => {
            let (h, _) = parts(*i);
            let mut out = h.to_vec();
            out.extend_from_slice(b);
            out
        }
        Mutation::Valid(i) => pick(*i).to_vec(),
        Mutation::Truncate(i, at) => {
            let b = pick(*i);
            b[..at % b.len()].to_vec()
        }
        Mutation::Flip(i, ps) => {
            let mut b = pick(*i).to_vec();
            let bits = b.len() * 8;
            for p in ps {
                let p = p % bits;
                b[p / 8] ^= 1 << (p % 8);
            }
            b
        }
        Mutation::Splice(a, ca, bi, cb) => {
            let (x, y) = (pick(*a), pick(*bi));
            let mut out = x[..ca % (x.len() + 1)].to_vec();
            out.extend_from_slice(&y[cb % (y.len() + 1)..]);
            out
        }
        Mutation::Field(i, w, half, v) => {
            let (h, p) = parts(*i);
            let mut p = p.to_vec();
            let words = special_words();
            let at = (w * 8 + if *half { 4 } else { 0 }) % (p.len() - 7);
            p[at..at + 8].copy_from_slice(&words[v % words.len()].to_le_bytes());
            reseal(h, &p)
        }
        Mutation::State(i, bits) => {
            let (h, p) = parts(*i);
            let mut p = p.to_vec();
            p[..4].copy_from_slice(&bits.to_le_bytes());
            reseal(h, &p)
        }
        Mutation::Bytes(i, changes) => {
            let (h, p) = parts(*i);
            let mut p = p.to_vec();
            let n = p.len();
            for (pos, val) in changes {
                p[pos % n] = *val;
            }
            reseal(h, &p)
        }
        Mutation::ShortPayload(i, len) => {
            let (h, p) = parts(*i);
            reseal(h, &p[..len % p.len()])
        }
        Mutation::LongPayload(i, extra) => {
            let (h, p) = parts(*i);
            let mut p = p.to_vec();
            p.extend_from_slice(extra);
            reseal(h, &p)
        }
    }
}

/// `fmi2DeSerializeFMUstate` with the raw status (the importer maps Warning to success).
fn deserialize_raw(inst: &mut Inst, bytes: &[u8]) -> (Status, fmi2FMUstate) {
    let mut st: fmi2FMUstate = std::ptr::null_mut();
    let f = inst.library().functions().fmi2DeSerializeFMUstate;
    // SAFETY: a live component, `bytes.len()` readable bytes, a valid out pointer.
    let s = unsafe {
        f(
            inst.raw(),
            bytes.as_ptr() as *const c_char,
            bytes.len(),
            &mut st,
        )
    };
    (Status::from_raw(s), st)
}

/// The fields at the start of a payload: FMI state bits, start time, stop time if defined.
struct Head {
    state: u32,
    start: f64,
    stop: Option<f64>,
}

fn head(payload: &[u8]) -> Option<Head> {
    let u32_at = |o: usize| -> Option<u32> {
        Some(u32::from_le_bytes(payload.get(o..o + 4)?.try_into().ok()?))
    };
    let f64_at = |o: usize| -> Option<f64> {
        Some(f64::from_le_bytes(payload.get(o..o + 8)?.try_into().ok()?))
    };
    // state u32, interface u32, start f64, stop defined u32, stop f64, fmi2Terminated u32.
    let state = u32_at(0)?;
    let start = f64_at(8)?;
    let has_stop = u32_at(16)? != 0;
    let stop = f64_at(20)?;
    Some(Head {
        state,
        start,
        stop: has_stop.then_some(stop),
    })
}

fn real_output_vrs() -> Vec<u32> {
    model().real_outputs().iter().map(|v| v.vr).collect()
}

fn real_param_vrs() -> Vec<u32> {
    model().real_parameters().iter().map(|v| v.vr).collect()
}

/// Fails unless every value is finite, naming the first that is not.
fn all_finite(values: &[f64], vrs: &[u32], what: &str) -> Result<(), TestCaseError> {
    if let Some(i) = values.iter().position(|x| !x.is_finite()) {
        let name = model()
            .vars
            .iter()
            .find(|v| v.base == Base::Real && v.vr == vrs[i])
            .map_or("?", |v| v.name.as_str());
        return Err(TestCaseError::fail(format!(
            "{what}: {name} = {} is not finite",
            values[i]
        )));
    }
    Ok(())
}

/// One fmi2DoStep from the restored time must succeed with finite outputs (unless the restored
/// state sits at its stop time, where no step is possible).
fn step_works(inst: &mut Inst, stop: Option<f64>, what: &str) -> Result<(), TestCaseError> {
    let t = inst
        .get_real(&[vr("time")])
        .map_err(|s| TestCaseError::fail(format!("{what}: get time returned {s}")))?[0];
    prop_assert!(t.is_finite(), "{what}: time = {t}");
    let mut h: f64 = 1e-3;
    if let Some(stop) = stop {
        prop_assert!(
            stop >= t - 1e-9 * t.abs().max(1.0),
            "{what}: accepted a state at t = {t} past its stopTime {stop}"
        );
        if stop - t < 1e-6 {
            return Ok(());
        }
        h = h.min(stop - t);
    }
    let vrs = real_output_vrs();
    let before = inst.get_real(&vrs);
    let s = inst.do_step(t, h, true);
    let logs = inst.take_logs();
    no_panic(&logs, what)?;
    if s == Status::Discard {
        // The physics may legitimately fail from a state the FMU could have been in: then the
        // standard's Discard protocol must hold (the log line is in category logStatusDiscard,
        // off unless enabled) and the instance must still be where the step started.
        discard_kept_the_state(inst, t, &vrs, before.ok(), what)?;
        return Ok(());
    }
    prop_assert_eq!(
        s,
        Status::Ok,
        "{}: fmi2DoStep({}, {}) after restoring an accepted state: {:?}",
        what,
        t,
        h,
        logs
    );
    let out = inst
        .get_real(&vrs)
        .map_err(|s| TestCaseError::fail(format!("{what}: get outputs returned {s}")))?;
    all_finite(&out, &vrs, &format!("{what}, outputs after a step"))
}

/// After fmi2Discard of a step from `t`: fmi2Terminated is set, fmi2LastSuccessfulTime and the
/// time are `t`, and the outputs are finite and bit for bit those `before` the step (when they
/// could be read then): a discarded step keeps the state from before it.
fn discard_kept_the_state(
    inst: &mut Inst,
    t: f64,
    vrs: &[u32],
    before: Option<Vec<f64>>,
    what: &str,
) -> Result<(), TestCaseError> {
    let term = inst.get_boolean_status(StatusKind::Terminated);
    prop_assert_eq!(
        term,
        Ok(true),
        "{}: fmi2Discard without fmi2Terminated",
        what
    );
    let last = inst.get_real_status(StatusKind::LastSuccessfulTime);
    prop_assert_eq!(
        last.map(f64::to_bits),
        Ok(t.to_bits()),
        "{}: fmi2Discard of a step from {}, fmi2LastSuccessfulTime {:?}",
        what,
        t,
        last
    );
    let after = inst
        .get_real(vrs)
        .map_err(|s| TestCaseError::fail(format!("{what}: outputs after a Discard: {s}")))?;
    all_finite(&after, vrs, &format!("{what}, outputs after a Discard"))?;
    if let Some(before) = before {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(
            bits(&before),
            bits(&after),
            "{}: the outputs changed in a discarded step",
            what
        );
    }
    no_panic(&inst.take_logs(), what)
}

/// What an accepted buffer must allow, by the FMI state it restores.
fn check_usable(inst: &mut Inst, head: &Head, what: &str) -> Result<(), TestCaseError> {
    const INST: u32 = ModelState::Instantiated as u32;
    const INIT: u32 = ModelState::InitializationMode as u32;
    const DONE: u32 = ModelState::StepComplete as u32;
    const FAILED: u32 = ModelState::StepFailed as u32;
    const CANCELED: u32 = ModelState::StepCanceled as u32;
    const TERMINATED: u32 = ModelState::Terminated as u32;
    const ERROR: u32 = ModelState::Error as u32;
    let pvrs = real_param_vrs();
    let ovrs = real_output_vrs();
    prop_assert!(
        head.start.is_finite(),
        "{what}: accepted startTime {}",
        head.start
    );
    match head.state {
        INST | INIT => {
            if head.state == INST {
                let s = inst.enter_initialization_mode();
                prop_assert_eq!(s, Status::Ok, "{}: fmi2EnterInitializationMode", what);
            }
            let p = inst
                .get_real(&pvrs)
                .map_err(|s| TestCaseError::fail(format!("{what}: get parameters: {s}")))?;
            all_finite(&p, &pvrs, &format!("{what}, parameters"))?;
            let s = inst.exit_initialization_mode();
            let logs = inst.take_logs();
            no_panic(&logs, what)?;
            match s {
                Status::Ok => step_works(inst, head.stop, what),
                Status::Error => {
                    // A combination of parameters that only initialisation rejects (as it would
                    // in the instance that saved the state).
                    prop_assert!(
                        logs.iter().any(|r| r.status == Status::Error
                            && r.message.contains("fmi2ExitInitializationMode")),
                        "{what}: ExitInitializationMode failed without a log line: {logs:?}"
                    );
                    Ok(())
                }
                other => Err(TestCaseError::fail(format!(
                    "{what}: fmi2ExitInitializationMode returned {other}: {logs:?}"
                ))),
            }
        }
        DONE => {
            let p = inst
                .get_real(&pvrs)
                .map_err(|s| TestCaseError::fail(format!("{what}: get parameters: {s}")))?;
            all_finite(&p, &pvrs, &format!("{what}, parameters"))?;
            let o = inst
                .get_real(&ovrs)
                .map_err(|s| TestCaseError::fail(format!("{what}: get outputs: {s}")))?;
            all_finite(&o, &ovrs, &format!("{what}, restored outputs"))?;
            step_works(inst, head.stop, what)
        }
        FAILED | CANCELED | TERMINATED | ERROR => {
            let o = inst
                .get_real(&ovrs)
                .map_err(|s| TestCaseError::fail(format!("{what}: get outputs: {s}")))?;
            all_finite(&o, &ovrs, &format!("{what}, restored outputs"))?;
            prop_assert_eq!(inst.reset(), Status::Ok, "{}: fmi2Reset", what);
            Ok(())
        }
        other => Err(TestCaseError::fail(format!(
            "{what}: accepted a buffer in FMI state bits {other:#x}, which fmi2GetFMUstate can \
             never produce (stepInProgress, fatal or no state)"
        ))),
    }
}

/// The oracle of property (a) for one buffer.
fn check_buffer(bytes: &[u8], what: &str) -> Result<(), TestCaseError> {
    let mut inst = instantiate("fuzz_deserialize");
    let (s, st) = deserialize_raw(&mut inst, bytes);
    let logs = inst.take_logs();
    no_panic(&logs, what)?;
    match s {
        Status::Error => {
            prop_assert!(
                st.is_null(),
                "{what}: fmi2Error but an FMU state was returned"
            );
            prop_assert!(
                logs.iter()
                    .any(|r| r.status == Status::Error
                        && r.message.contains("fmi2DeSerializeFMUstate")),
                "{what}: fmi2Error without a log line naming fmi2DeSerializeFMUstate: {logs:?}"
            );
        }
        Status::Ok => {
            prop_assert!(!st.is_null(), "{what}: fmi2OK but no FMU state");
            prop_assert!(
                logs.iter().all(|r| r.status == Status::Ok),
                "{what}: fmi2OK with log records {logs:?}"
            );
            let state = FmuState(st);
            let s = inst.set_fmu_state(&state);
            let logs = inst.take_logs();
            no_panic(&logs, what)?;
            prop_assert_eq!(
                s,
                Status::Ok,
                "{}: fmi2SetFMUstate of an accepted buffer: {:?}",
                what,
                logs
            );
            let (_, payload) = split(bytes).ok_or_else(|| {
                TestCaseError::fail(format!(
                    "{what}: accepted a buffer whose header does not parse"
                ))
            })?;
            let head = head(payload).ok_or_else(|| {
                TestCaseError::fail(format!(
                    "{what}: accepted a payload of {} bytes",
                    payload.len()
                ))
            })?;
            check_usable(&mut inst, &head, what)?;
            let _ = inst.free_fmu_state(state);
        }
        other => {
            return Err(TestCaseError::fail(format!(
                "{what}: fmi2DeSerializeFMUstate returned {other} (expected fmi2OK or fmi2Error)"
            )));
        }
    }
    let logs = inst.free_instance();
    no_panic(&logs, what)
}

#[test]
fn every_valid_corpus_state_is_accepted_and_usable() {
    for (i, sample) in corpus().iter().enumerate() {
        let what = format!("corpus #{i} ({})", sample.label);
        check_buffer(&sample.bytes, &what).unwrap_or_else(|e| panic!("{e}"));
        // And the plain checks must refuse something: a one-byte-short buffer.
        let mut inst = instantiate("short");
        let (s, _) = deserialize_raw(&mut inst, &sample.bytes[..sample.bytes.len() - 1]);
        assert_eq!(s, Status::Error, "{what}: a truncated copy was accepted");
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn deserialize_never_crashes_and_accepts_only_usable_buffers(m in mutation()) {
        let bytes = apply(&m);
        check_buffer(&bytes, &format!("{m:?} ({} bytes)", bytes.len()))?;
    }
}

// ---------------------------------------------------------------------------------------------
// (b) random call sequences
// ---------------------------------------------------------------------------------------------

/// A value reference to use.
#[derive(Debug, Clone, Copy)]
enum VrPick {
    /// The i-th (modulo) value reference of the function's own base type.
    Own(usize),
    /// The i-th value reference of another base type.
    Other(usize),
    /// Any number.
    Any(u32),
}

/// A Real value to set.
#[derive(Debug, Clone, Copy)]
enum RealPick {
    /// One of a table of special values (NaN, inf, huge, negative, tiny).
    Special(usize),
    /// The variable's start value times one of a table of factors (plausible values).
    Scaled(usize),
    /// Any f64.
    Any(f64),
}

const SPECIAL_REALS: [f64; 14] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    -f64::MAX,
    1e300,
    -1e300,
    1e9,
    -1e9,
    -1.0,
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    5e-324,
];
const FACTORS: [f64; 9] = [0.0, 0.5, 0.9, 1.0, 1.1, 2.0, 10.0, -1.0, 1e3];
const STEP_SIZES: [f64; 13] = [
    1e-3,
    1e-3,
    1e-2,
    0.1,
    0.5,
    1e-7,
    0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e-300,
    2.0,
];

/// The communication point to pass.
#[derive(Debug, Clone, Copy)]
enum TPick {
    /// The FMU's time.
    Now,
    /// The FMU's time plus 1e-12 s (within the tolerance).
    NowPlusTiny,
    /// A wrong time.
    Wrong,
    /// NaN.
    Nan,
}

#[derive(Debug, Clone)]
enum Op {
    SetReal(Vec<(VrPick, RealPick)>),
    SetInteger(Vec<(VrPick, i32)>),
    SetBoolean(VrPick, bool),
    GetReal(Vec<VrPick>),
    GetInteger(Vec<VrPick>),
    DoStep(TPick, usize),
    GetState,
    SetState(usize),
    Serialize(usize),
    Reset,
    Setup(bool, bool),
    EnterInit,
    ExitInit,
    Terminate,
}

fn vr_pick() -> impl Strategy<Value = VrPick> {
    prop_oneof![
        6 => any::<usize>().prop_map(VrPick::Own),
        1 => any::<usize>().prop_map(VrPick::Other),
        1 => prop_oneof![0u32..200, Just(u32::MAX)].prop_map(VrPick::Any),
    ]
}

fn real_pick() -> impl Strategy<Value = RealPick> {
    prop_oneof![
        2 => (0..SPECIAL_REALS.len()).prop_map(RealPick::Special),
        4 => (0..FACTORS.len()).prop_map(RealPick::Scaled),
        1 => any::<f64>().prop_map(RealPick::Any),
    ]
}

fn int_value() -> impl Strategy<Value = i32> {
    prop_oneof![
        6 => -1i32..11,
        1 => Just(i32::MIN),
        1 => Just(i32::MAX),
        1 => any::<i32>(),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    let t = prop_oneof![
        6 => Just(TPick::Now),
        1 => Just(TPick::NowPlusTiny),
        1 => Just(TPick::Wrong),
        1 => Just(TPick::Nan),
    ];
    prop_oneof![
        5 => prop::collection::vec((vr_pick(), real_pick()), 1..4).prop_map(Op::SetReal),
        2 => prop::collection::vec((vr_pick(), int_value()), 1..3).prop_map(Op::SetInteger),
        1 => (vr_pick(), any::<bool>()).prop_map(|(v, b)| Op::SetBoolean(v, b)),
        2 => prop::collection::vec(vr_pick(), 1..6).prop_map(Op::GetReal),
        1 => prop::collection::vec(vr_pick(), 1..4).prop_map(Op::GetInteger),
        8 => (t, 0..STEP_SIZES.len()).prop_map(|(t, h)| Op::DoStep(t, h)),
        1 => Just(Op::GetState),
        1 => any::<usize>().prop_map(Op::SetState),
        1 => any::<usize>().prop_map(Op::Serialize),
        1 => Just(Op::Reset),
        1 => (any::<bool>(), any::<bool>()).prop_map(|(a, b)| Op::Setup(a, b)),
        2 => Just(Op::EnterInit),
        2 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
    ]
}

/// Value references of each base type, in `<ModelVariables>` order.
fn vrs_of(base: Base) -> Vec<u32> {
    model()
        .vars
        .iter()
        .filter(|v| v.base == base)
        .map(|v| v.vr)
        .collect()
}

fn resolve(p: VrPick, own: Base) -> u32 {
    match p {
        VrPick::Own(i) => {
            let v = vrs_of(own);
            v[i % v.len()]
        }
        VrPick::Other(i) => {
            let others: Vec<u32> = [Base::Real, Base::Integer, Base::Boolean]
                .into_iter()
                .filter(|b| *b != own)
                .flat_map(vrs_of)
                .collect();
            others[i % others.len()]
        }
        VrPick::Any(v) => v,
    }
}

/// `vrs` with the variable names of `base`, for messages.
fn names(vrs: &[u32], base: Base) -> String {
    let n: Vec<String> = vrs
        .iter()
        .map(|r| {
            model()
                .vars
                .iter()
                .find(|v| v.base == base && v.vr == *r)
                .map_or_else(|| format!("{r}(unknown)"), |v| format!("{r}({})", v.name))
        })
        .collect();
    format!("[{}]", n.join(", "))
}

fn real_value(p: RealPick, vr: u32) -> f64 {
    match p {
        RealPick::Special(i) => SPECIAL_REALS[i],
        RealPick::Scaled(i) => {
            let start = model()
                .vars
                .iter()
                .find(|v| v.base == Base::Real && v.vr == vr)
                .and_then(|v| v.start_f64())
                .unwrap_or(1.0);
            start * FACTORS[i]
        }
        RealPick::Any(x) => x,
    }
}

/// Status of a getter result.
fn status_of<T>(r: &Result<T, Status>) -> Status {
    match r {
        Ok(_) => Status::Ok,
        Err(s) => *s,
    }
}

/// The oracle of every call of both sequence properties: an allowed status, no caught panic
/// in `logs`, and a log line for fmi2Error.
fn call_logged(s: Status, logs: &[LogRecord], what: &str) -> Result<(), TestCaseError> {
    allowed_status(s, what)?;
    no_panic(logs, what)?;
    if s == Status::Error {
        prop_assert!(
            logs.iter().any(|r| r.status == Status::Error),
            "{what}: fmi2Error without a log line"
        );
    }
    Ok(())
}

/// The sequence runner: the instance, its FMU states, and the oracle after every call.
struct Runner {
    inst: Inst,
    states: Vec<FmuState>,
    /// Print every call, its status and its log records to stderr (`FUZZ_TRACE=1`).
    trace: bool,
}

impl Runner {
    /// Checks the status and the log of the call just made.
    fn after(&mut self, s: Status, what: &str) -> Result<(), TestCaseError> {
        let logs = self.inst.take_logs();
        if self.trace {
            eprintln!("{what} -> {s}");
            for r in &logs {
                eprintln!("    [{}] {}", r.status, r.message);
            }
        }
        call_logged(s, &logs, what)?;
        if s == Status::Discard {
            let term = self.inst.get_boolean_status(StatusKind::Terminated);
            prop_assert_eq!(
                term,
                Ok(true),
                "{}: fmi2Discard without fmi2Terminated = true",
                what
            );
            no_panic(&self.inst.take_logs(), what)?;
        }
        Ok(())
    }

    fn now(&mut self) -> Result<f64, TestCaseError> {
        let r = self.inst.get_real(&[vr("time")]);
        let logs = self.inst.take_logs();
        no_panic(&logs, "get time")?;
        Ok(r.map(|v| v[0]).unwrap_or(0.0))
    }

    fn run(&mut self, op: &Op) -> Result<(), TestCaseError> {
        let what = format!("{op:?}");
        match op {
            Op::SetReal(items) => {
                let vrs: Vec<u32> = items.iter().map(|(v, _)| resolve(*v, Base::Real)).collect();
                let vals: Vec<f64> = items
                    .iter()
                    .zip(&vrs)
                    .map(|((_, p), vr)| real_value(*p, *vr))
                    .collect();
                let s = self.inst.set_real(&vrs, &vals);
                self.after(
                    s,
                    &format!("fmi2SetReal({}, {vals:?})", names(&vrs, Base::Real)),
                )
            }
            Op::SetInteger(items) => {
                let vrs: Vec<u32> = items
                    .iter()
                    .map(|(v, _)| resolve(*v, Base::Integer))
                    .collect();
                let vals: Vec<i32> = items.iter().map(|(_, x)| *x).collect();
                let s = self.inst.set_integer(&vrs, &vals);
                self.after(
                    s,
                    &format!("fmi2SetInteger({}, {vals:?})", names(&vrs, Base::Integer)),
                )
            }
            Op::SetBoolean(v, b) => {
                let r = resolve(*v, Base::Boolean);
                let s = self.inst.set_boolean(&[r], &[*b]);
                self.after(s, &what)
            }
            Op::GetReal(picks) => {
                let vrs: Vec<u32> = picks.iter().map(|v| resolve(*v, Base::Real)).collect();
                let raw = self.get_real_raw(&vrs);
                let s = raw.0;
                self.after(s, &what)?;
                if s == Status::Ok {
                    all_finite(
                        &raw.1,
                        &vrs,
                        &format!("fmi2GetReal({}) OK", names(&vrs, Base::Real)),
                    )?;
                }
                Ok(())
            }
            Op::GetInteger(picks) => {
                let vrs: Vec<u32> = picks.iter().map(|v| resolve(*v, Base::Integer)).collect();
                let r = self.inst.get_integer(&vrs);
                self.after(status_of(&r), &what)
            }
            Op::DoStep(t, h) => {
                let now = self.now()?;
                let t = match t {
                    TPick::Now => now,
                    TPick::NowPlusTiny => now + 1e-12,
                    TPick::Wrong => now + 0.5,
                    TPick::Nan => f64::NAN,
                };
                let h = STEP_SIZES[*h];
                let vrs = real_output_vrs();
                let (gs, before) = self.get_real_raw(&vrs);
                let _ = self.inst.take_logs();
                let s = self.inst.do_step(t, h, false);
                self.after(s, &format!("fmi2DoStep({t}, {h})"))?;
                if s == Status::Discard {
                    discard_kept_the_state(
                        &mut self.inst,
                        now,
                        &vrs,
                        (gs == Status::Ok).then_some(before),
                        &format!("fmi2DoStep({t}, {h})"),
                    )?;
                }
                if s == Status::Ok {
                    let vrs = real_output_vrs();
                    let (gs, out) = self.get_real_raw(&vrs);
                    self.after(gs, "fmi2GetReal(outputs) after an OK step")?;
                    prop_assert_eq!(gs, Status::Ok, "outputs not readable after an OK step");
                    all_finite(
                        &out,
                        &vrs,
                        &format!("outputs after fmi2DoStep({t}, {h}) OK"),
                    )?;
                }
                Ok(())
            }
            Op::GetState => {
                let r = self.inst.get_fmu_state();
                let s = status_of(&r);
                if let Ok(st) = r {
                    self.states.push(st);
                }
                self.after(s, &what)
            }
            Op::SetState(i) => {
                if self.states.is_empty() {
                    return Ok(());
                }
                let n = self.states.len();
                let s = self.inst.set_fmu_state(&self.states[i % n]);
                self.after(s, &what)
            }
            Op::Serialize(i) => {
                if self.states.is_empty() {
                    return Ok(());
                }
                let n = self.states.len();
                let r = self.inst.serialize_fmu_state(&self.states[i % n]);
                let s = status_of(&r);
                self.after(s, &format!("{what}: serialise"))?;
                if let Ok(bytes) = r {
                    let r = self.inst.deserialize_fmu_state(&bytes);
                    let s = status_of(&r);
                    let logs = self.inst.logs();
                    self.after(s, &format!("{what}: deserialise"))?;
                    prop_assert_eq!(
                        s,
                        Status::Ok,
                        "a state serialised by this instance was refused: {:?}",
                        logs
                    );
                    if let Ok(st) = r {
                        self.states.push(st);
                    }
                }
                Ok(())
            }
            Op::Reset => {
                let s = self.inst.reset();
                self.after(s, &what)
            }
            Op::Setup(tol, stop) => {
                let s = self
                    .inst
                    .setup_experiment(tol.then_some(1e-4), 0.0, stop.then_some(10.0));
                self.after(s, &what)
            }
            Op::EnterInit => {
                let s = self.inst.enter_initialization_mode();
                self.after(s, &what)
            }
            Op::ExitInit => {
                let s = self.inst.exit_initialization_mode();
                self.after(s, &what)
            }
            Op::Terminate => {
                let s = self.inst.terminate();
                self.after(s, &what)
            }
        }
    }

    /// fmi2GetReal with the raw status and the values.
    fn get_real_raw(&mut self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        let f = self.inst.library().functions().fmi2GetReal;
        // SAFETY: a live component, arrays of vrs.len() elements.
        let s = unsafe { f(self.inst.raw(), vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (Status::from_raw(s), v)
    }

    fn finish(mut self) -> Result<(), TestCaseError> {
        for st in std::mem::take(&mut self.states) {
            let s = self.inst.free_fmu_state(st);
            allowed_status(s, "fmi2FreeFMUstate")?;
        }
        let logs = self.inst.free_instance();
        no_panic(&logs, "free")
    }
}

/// How a sequence starts: fresh, or initialised with a contact model and road method.
fn prelude() -> impl Strategy<Value = Option<(usize, usize)>> {
    prop_oneof![
        1 => Just(None),
        3 => (0..CONTACTS.len(), 0..ROADS.len()).prop_map(Some),
    ]
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_call_sequences_never_crash_and_keep_outputs_finite(
        start in prelude(),
        ops in prop::collection::vec(op(), 1..40),
    ) {
        let inst = match start {
            None => instantiate("fuzz_sequence"),
            Some((c, r)) => initialized(
                "fuzz_sequence",
                &[
                    ("contact_model", Value::Int(enum_value("contact_model", CONTACTS[c]))),
                    ("road_method", Value::Int(enum_value("road_method", ROADS[r]))),
                ],
            ),
        };
        let mut runner = Runner { inst, states: Vec::new(), trace: std::env::var_os("FUZZ_TRACE").is_some() };
        for op in &ops {
            runner.run(op)?;
        }
        runner.finish()?;
    }
}

/// The sequence property can fail: an instance whose log reports a caught panic, or a
/// non-finite output after an OK step, is flagged (checked on records made up here).
#[test]
fn the_oracle_flags_panics_and_non_finite_values() {
    let rec = LogRecord {
        instance: "x".into(),
        status: Status::Error,
        category: "logStatusError".into(),
        message: format!("fmi2DoStep: internal error (a {PANIC_MARK}); the instance ..."),
        format: "%s".into(),
    };
    assert!(no_panic(&[rec], "test").is_err());
    assert!(all_finite(&[1.0, f64::NAN], &[vr("y1"), vr("y2")], "test").is_err());
    assert!(all_finite(&[1.0, 2.0], &[vr("y1"), vr("y2")], "test").is_ok());
    assert!(allowed_status(Status::Fatal, "test").is_err());
    assert!(allowed_status(Status::Discard, "test").is_ok());
}

/// Replays one call sequence through the oracle of property (b).
fn replay(start: Option<(&str, &str)>, ops: &[Op]) {
    let inst = match start {
        None => instantiate("regression"),
        Some((c, r)) => initialized(
            "regression",
            &[
                ("contact_model", Value::Int(enum_value("contact_model", c))),
                ("road_method", Value::Int(enum_value("road_method", r))),
            ],
        ),
    };
    let mut runner = Runner {
        inst,
        states: Vec::new(),
        trace: std::env::var_os("FUZZ_TRACE").is_some(),
    };
    let mut result = Ok(());
    for op in ops {
        result = runner.run(op);
        if result.is_err() {
            break;
        }
    }
    if result.is_ok() {
        result = runner.finish();
    }
    if let Err(e) = result {
        panic!("{e}");
    }
}

fn set_real(name: &str, x: f64) -> Op {
    Op::SetReal(vec![(VrPick::Any(vr(name)), RealPick::Any(x))])
}

fn get_real(name: &str) -> Op {
    Op::GetReal(vec![VrPick::Any(vr(name))])
}

/// Found by (b): the tunable k set to a tiny positive value during the run is accepted, then
/// fmi2GetReal returns zeta_mode1 = -inf with fmi2OK.
#[test]
fn regression_tiny_tunable_k_gives_finite_modal_outputs() {
    replay(
        Some(("rigid", "ar1")),
        &[
            set_real("k", 1e-50),
            get_real("zeta_mode1"),
            get_real("f_mode1"),
        ],
    );
}

/// Found by (b): c_s = f64::MAX is accepted before initialisation, then fmi2GetReal returns
/// f_mode2 = inf with fmi2OK in initialisation mode.
#[test]
fn regression_huge_soil_damping_gives_finite_modal_outputs() {
    replay(
        None,
        &[
            set_real("c_s", f64::MAX),
            Op::EnterInit,
            get_real("f_mode2"),
            get_real("zeta_mode1"),
        ],
    );
}

/// Found by (b): k = 1e300 is accepted before initialisation, then fmi2GetReal returns
/// f_mode1 = NaN with fmi2OK in initialisation mode.
#[test]
fn regression_huge_k_gives_finite_modal_outputs() {
    replay(
        None,
        &[set_real("k", 1e300), Op::EnterInit, get_real("f_mode1")],
    );
}

/// Found by (b): a state saved while F_ext lifts the rover (300 N > the 267 N corner weight)
/// is serialised by the instance and then refused by fmi2DeSerializeFMUstate ("static
/// equilibrium: F_ext = 300 N lifts the vehicle").
#[test]
fn regression_state_saved_with_lifting_f_ext_deserialises() {
    replay(
        Some(("soil", "ar1")),
        &[
            Op::DoStep(TPick::Now, 0),
            set_real("F_ext", 300.0),
            Op::GetState,
            Op::Serialize(0),
        ],
    );
}

// ---------------------------------------------------------------------------------------------
// Regressions: the findings of fresh seeds (PROPTEST_RNG_SEED=4242, 917, 31337), through the C API.
// ---------------------------------------------------------------------------------------------

/// Serialises an instance of `settings` after `t` s of 1 ms steps (experiment 0..`stop`), with
/// the value of output `name` at that moment.
fn state_after(settings: &[(&str, Value)], stop: f64, t: f64, name: &str) -> (Vec<u8>, f64) {
    let mut inst = instantiate("regression");
    for (n, v) in settings {
        assert_eq!(common::run::set(&mut inst, n, *v), Status::Ok, "{n}");
    }
    assert_eq!(inst.setup_experiment(None, 0.0, Some(stop)), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let n = (t / 1e-3).round() as usize;
    for k in 0..n {
        assert_eq!(inst.do_step(k as f64 * 1e-3, 1e-3, true), Status::Ok);
    }
    let value = inst.get_real(&[vr(name)]).expect("readable")[0];
    (serialise(&mut inst, "state_after").bytes, value)
}

/// `bytes` with the first 8-byte field of its payload equal to `old` set to `new`, resealed.
fn patched(bytes: &[u8], old: f64, new: f64) -> Vec<u8> {
    let (header, payload) = split(bytes).expect("parses");
    let at = payload
        .windows(8)
        .position(|w| w == old.to_le_bytes())
        .unwrap_or_else(|| panic!("{old} is not in the payload"));
    let mut p = payload.to_vec();
    p[at..at + 8].copy_from_slice(&new.to_le_bytes());
    reseal(header, &p)
}

/// fmi2DeSerializeFMUstate must refuse `bytes` with a log line containing `why`, and leave the
/// instance as it was (it keeps running with the same outputs).
fn refused(bytes: &[u8], why: &str) {
    let mut inst = initialized("refused", &[]);
    assert_eq!(inst.do_step(0.0, 0.01, true), Status::Ok);
    let vrs = real_output_vrs();
    let before = inst.get_real(&vrs).expect("outputs");
    let (s, st) = deserialize_raw(&mut inst, bytes);
    let logs = inst.take_logs();
    assert_eq!(s, Status::Error, "accepted; log: {logs:?}");
    assert!(st.is_null());
    assert!(
        logs.iter()
            .any(|r| r.message.contains("fmi2DeSerializeFMUstate") && r.message.contains(why)),
        "no log line with '{why}': {logs:?}"
    );
    assert_eq!(inst.get_real(&vrs).expect("outputs"), before);
    assert_eq!(inst.do_step(0.01, 0.01, true), Status::Ok);
}

/// Found by (a) with seed 4242: a valid buffer whose sprung-mass position was overwritten by
/// f64::MAX and resealed was accepted, and the restored instance returned a2 = inf with fmi2OK.
#[test]
fn regression_resealed_state_with_an_extreme_position_is_refused() {
    let (bytes, y1) = state_after(&[], 10.0, 0.3, "y1");
    refused(&patched(&bytes, y1, f64::MAX), "rejected buffer");
    // The very buffer the fuzzer shrank to.
    let m = Mutation::Field(774868649324382473, 1266, false, 8145280313651486098);
    check_buffer(&apply(&m), "seed 4242 finding").unwrap_or_else(|e| panic!("{e}"));
}

/// Found by (a): a resealed state whose time lies past the stopTime of its experiment was
/// accepted.
#[test]
fn regression_resealed_state_past_its_stop_time_is_refused() {
    // (Times no parameter shares, so that the patch finds the right field.) A time past the
    // stop time in the same grid interval, so that only the stop time rule is broken.
    let (bytes, t) = state_after(&[], 0.3375, 0.337, "time");
    refused(&patched(&bytes, t, 0.3379), "past the stopTime 0.3375 s");
    // A stop time moved before the time.
    refused(&patched(&bytes, 0.3375, 0.2), "past the stopTime 0.2 s");
    // A time far past it breaks the history of the running RMS too.
    refused(&patched(&bytes, t, 0.75), "rejected buffer");
}

/// Found by (b) with seed 4242: fmi2SetReal n00 = 5e-324 (inside the declared [0, 0.1] then),
/// initialisation and fmi2DoStep(0, 1e-300) returned fmi2OK, then y1, y2, a1, a2, d, q and z
/// were NaN. The road's stationary height grows as n00^(-1/2): n00 is now declared and
/// validated from 1e-4 cycle/m, and a value below is refused with a message naming it.
#[test]
fn regression_subnormal_road_cut_off_is_refused_with_its_range() {
    let mut inst = instantiate("n00");
    assert_eq!(inst.set_real(&[vr("n00")], &[5e-324]), Status::Error);
    let logs = inst.take_logs();
    assert!(
        logs.iter().any(|r| r.message.contains("n00 = 5e-324")
            && r.message
                .contains("outside its declared range [0.0001, 0.05]")),
        "{logs:?}"
    );
    // The issue's call sequence, replayed through the oracle of property (b).
    replay(
        None,
        &[
            set_real("n00", 5e-324),
            Op::EnterInit,
            Op::ExitInit,
            Op::DoStep(
                TPick::Now,
                STEP_SIZES.iter().position(|h| *h == 1e-300).unwrap(),
            ),
        ],
    );
    // The smallest cut-off accepted runs, with finite outputs.
    let mut inst = initialized("n00", &[("n00", Value::Real(1e-4))]);
    assert_eq!(inst.do_step(0.0, 1e-300, true), Status::Ok);
    assert_eq!(inst.do_step(1e-300, 0.1, true), Status::Ok);
    let out = inst.get_real(&real_output_vrs()).expect("outputs");
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
}

/// A state that passes every check of a restored state but whose next step overflows (the
/// sprung mass moving at 1e200 m/s, a speed no run reaches but no rule of a restored state
/// forbids): the step is discarded, the instance keeps the restored state at its
/// communication point, and a master can restore an earlier state and go on.
#[test]
fn regression_a_step_that_overflows_is_discarded_and_keeps_the_state() {
    let t = 0.3;
    let (bytes, v1) = state_after(&[], 10.0, t, "v1");
    let fast = patched(&bytes, v1, 1e200);
    let mut inst = initialized("overflow", &[]);
    assert_eq!(
        inst.set_debug_logging(true, &["logStatusDiscard"]),
        Status::Ok
    );
    let saved = inst.get_fmu_state().expect("a state to go back to");
    let st = inst.deserialize_fmu_state(&fast).expect("accepted");
    assert_eq!(inst.set_fmu_state(&st), Status::Ok);
    let vrs = real_output_vrs();
    let before = inst.get_real(&vrs).expect("outputs");
    assert!(before.iter().all(|v| v.is_finite()));
    assert_eq!(
        inst.get_real(&[vr("time"), vr("v1")]).expect("time"),
        [t, 1e200]
    );
    let _ = inst.take_logs();
    assert_eq!(inst.do_step(t, 0.05, true), Status::Discard);
    let logs = inst.take_logs();
    assert!(
        logs.iter().any(|r| r
            .message
            .contains("= inf is not a finite number after the internal step from t = 0.3 s")
            && r.message.contains("keeps its state at t = 0.3 s")),
        "{logs:?}"
    );
    assert_eq!(inst.get_boolean_status(StatusKind::Terminated), Ok(true));
    assert_eq!(inst.get_real_status(StatusKind::LastSuccessfulTime), Ok(t));
    assert_eq!(inst.get_real(&vrs).expect("outputs"), before);
    // Back to the earlier state, the run goes on.
    assert_eq!(inst.set_fmu_state(&saved), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.05, true), Status::Ok);
    for st in [saved, st] {
        assert_eq!(inst.free_fmu_state(st), Status::Ok);
    }
}

/// A resealed state that claims fmi2Terminated (only a discarded step sets it) in stepComplete
/// would let a master step a run the FMU had declared over: refused.
#[test]
fn regression_resealed_state_terminated_while_running_is_refused() {
    let (bytes, _) = state_after(&[], 10.0, 0.3, "time");
    let (header, payload) = split(&bytes).expect("parses");
    let head = head(payload).expect("head");
    assert_eq!(head.state, ModelState::StepComplete as u32);
    let mut p = payload.to_vec();
    // state u32, interface u32, start f64, stop defined u32, stop f64, then fmi2Terminated
    // as u32.
    assert_eq!(p[28..32], 0u32.to_le_bytes());
    p[28..32].copy_from_slice(&1u32.to_le_bytes());
    refused(
        &reseal(header, &p),
        "fmi2Terminated set in state stepComplete",
    );
}

/// Found by the 1e6-case campaign (seed 107528153414794): hysteretic soil at ten times the
/// default speed (27.8 m/s, in range), then one 2 s step. The soil window's undo record took a
/// slice from before the window's first node and the step panicked; it must complete (or be
/// refused with a message), never panic.
#[test]
fn regression_fast_hysteretic_long_step_does_not_panic() {
    let mut inst = initialized(
        "fast_hysteretic",
        &[(
            "contact_model",
            Value::Int(enum_value("contact_model", "soil_hysteretic")),
        )],
    );
    assert_eq!(
        inst.set_real(&[vr("v")], &[2.7777777777777777 * 10.0]),
        Status::Ok
    );
    assert_eq!(inst.do_step(0.0, 1e-3, true), Status::Ok);
    let s = inst.do_step(1e-3, 2.0, true);
    let logs = inst.take_logs();
    no_panic(&logs, "2 s step").expect("no panic");
    assert_eq!(s, Status::Ok, "{logs:?}");
    let out = inst.get_real(&real_output_vrs()).expect("outputs");
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
}

// ---------------------------------------------------------------------------------------------
// (c) Model Exchange call sequences
// ---------------------------------------------------------------------------------------------

/// One Model Exchange call of a random sequence.
#[derive(Debug, Clone)]
enum MeOp {
    /// fmi2SetTime to the current time plus `ME_TIME_STEPS[i]` (or NaN, or before the start).
    SetTime(usize),
    /// fmi2SetContinuousStates: the current states, each scaled by a factor or replaced by a
    /// special value.
    SetStates(Vec<(usize, RealPick)>),
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominals,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetReal(Vec<(VrPick, RealPick)>),
    GetReal(Vec<VrPick>),
    /// fmi2GetDirectionalDerivative of every derivative along state `i`.
    Directional(usize),
    GetState,
    SetState(usize),
    Serialize(usize),
    Reset,
    Setup,
    EnterInit,
    ExitInit,
    Terminate,
}

/// Time increments of [`MeOp::SetTime`], s (NaN and a time before the start included).
const ME_TIME_STEPS: [f64; 7] = [0.0, 1e-6, 1e-4, 1e-2, 1.0, f64::NAN, -10.0];

fn me_op() -> impl Strategy<Value = MeOp> {
    prop_oneof![
        4 => (0..ME_TIME_STEPS.len()).prop_map(MeOp::SetTime),
        4 => prop::collection::vec((any::<usize>(), real_pick()), 0..4).prop_map(MeOp::SetStates),
        4 => Just(MeOp::GetDerivatives),
        3 => Just(MeOp::GetEventIndicators),
        1 => Just(MeOp::GetContinuousStates),
        1 => Just(MeOp::GetNominals),
        2 => Just(MeOp::EnterEventMode),
        2 => Just(MeOp::NewDiscreteStates),
        2 => Just(MeOp::EnterContinuousTimeMode),
        2 => Just(MeOp::CompletedIntegratorStep),
        2 => prop::collection::vec((vr_pick(), real_pick()), 1..3).prop_map(MeOp::SetReal),
        2 => prop::collection::vec(vr_pick(), 1..6).prop_map(MeOp::GetReal),
        1 => any::<usize>().prop_map(MeOp::Directional),
        1 => Just(MeOp::GetState),
        1 => any::<usize>().prop_map(MeOp::SetState),
        1 => any::<usize>().prop_map(MeOp::Serialize),
        1 => Just(MeOp::Reset),
        1 => Just(MeOp::Setup),
        1 => Just(MeOp::EnterInit),
        1 => Just(MeOp::ExitInit),
        1 => Just(MeOp::Terminate),
    ]
}

/// The Model Exchange sequence runner: the oracle after every call (never a crash, a caught
/// panic or fmi2Fatal; fmi2Error with a log line; no fmi2OK with a non-finite derivative,
/// indicator, state, nominal, output or directional derivative; a state this instance
/// serialised deserialises).
struct MeRunner {
    inst: Inst,
    states: Vec<FmuState>,
    nx: usize,
    ni: usize,
    /// The time last set (or the start).
    t: f64,
    /// The states last read or set.
    x: Vec<f64>,
}

impl MeRunner {
    fn check(&mut self, s: Status, what: &str) -> Result<(), TestCaseError> {
        let logs = self.inst.take_logs();
        call_logged(s, &logs, what)
    }

    fn check_values(
        &mut self,
        r: Result<Vec<f64>, Status>,
        what: &str,
    ) -> Result<(), TestCaseError> {
        self.check(status_of(&r), what)?;
        if let Ok(v) = r {
            prop_assert!(
                v.iter().all(|x| x.is_finite()),
                "{what} returned fmi2OK with a non-finite value: {v:?}"
            );
        }
        Ok(())
    }

    fn run(&mut self, op: &MeOp) -> Result<(), TestCaseError> {
        let what = format!("{op:?}");
        let (nx, ni) = (self.nx, self.ni);
        match op {
            MeOp::SetTime(i) => {
                let t = self.t + ME_TIME_STEPS[*i];
                let s = self.inst.set_time(t);
                if s == Status::Ok {
                    self.t = t;
                }
                self.check(s, &what)
            }
            MeOp::SetStates(changes) => {
                let mut x = if self.x.len() == nx {
                    self.x.clone()
                } else {
                    vec![0.0; nx]
                };
                for (i, p) in changes {
                    let k = i % nx;
                    x[k] = match p {
                        RealPick::Special(j) => SPECIAL_REALS[*j],
                        RealPick::Scaled(j) => x[k] * FACTORS[*j],
                        RealPick::Any(v) => *v,
                    };
                }
                let s = self.inst.set_continuous_states(&x);
                if s == Status::Ok {
                    self.x = x;
                }
                self.check(s, &what)
            }
            MeOp::GetDerivatives => {
                let r = self.inst.get_derivatives(nx);
                self.check_values(r, &what)
            }
            MeOp::GetEventIndicators => {
                let r = self.inst.get_event_indicators(ni);
                self.check_values(r, &what)
            }
            MeOp::GetContinuousStates => {
                let r = self.inst.get_continuous_states(nx);
                if let Ok(x) = &r {
                    self.x = x.clone();
                }
                self.check_values(r, &what)
            }
            MeOp::GetNominals => {
                let r = self.inst.get_nominals_of_continuous_states(nx);
                if let Ok(v) = &r {
                    prop_assert!(v.iter().all(|x| *x > 0.0), "{what}: nominal <= 0: {v:?}");
                }
                self.check_values(r, &what)
            }
            MeOp::EnterEventMode => {
                let s = self.inst.enter_event_mode();
                self.check(s, &what)
            }
            MeOp::NewDiscreteStates => {
                let r = self.inst.new_discrete_states();
                let s = status_of(&r);
                self.check(s, &what)
            }
            MeOp::EnterContinuousTimeMode => {
                let s = self.inst.enter_continuous_time_mode();
                self.check(s, &what)
            }
            MeOp::CompletedIntegratorStep => {
                let r = self.inst.completed_integrator_step(true);
                let s = status_of(&r);
                self.check(s, &what)
            }
            MeOp::SetReal(items) => {
                let vrs: Vec<u32> = items.iter().map(|(v, _)| resolve(*v, Base::Real)).collect();
                let vals: Vec<f64> = items
                    .iter()
                    .zip(&vrs)
                    .map(|((_, p), vr)| real_value(*p, *vr))
                    .collect();
                let s = self.inst.set_real(&vrs, &vals);
                self.check(
                    s,
                    &format!("fmi2SetReal({}, {vals:?})", names(&vrs, Base::Real)),
                )
            }
            MeOp::GetReal(picks) => {
                let vrs: Vec<u32> = picks.iter().map(|v| resolve(*v, Base::Real)).collect();
                let r = self.inst.get_real(&vrs);
                self.check_values(r, &format!("fmi2GetReal({})", names(&vrs, Base::Real)))
            }
            MeOp::Directional(i) => {
                let lay = common::me::layout();
                let known = lay.state_vrs()[i % nx];
                let r =
                    self.inst
                        .get_directional_derivative(&lay.derivative_vrs(), &[known], &[1.0]);
                self.check_values(r, &what)
            }
            MeOp::GetState => {
                let r = self.inst.get_fmu_state();
                let s = status_of(&r);
                if let Ok(st) = r {
                    self.states.push(st);
                }
                self.check(s, &what)
            }
            MeOp::SetState(i) => {
                if self.states.is_empty() {
                    return Ok(());
                }
                let n = self.states.len();
                let s = self.inst.set_fmu_state(&self.states[i % n]);
                self.check(s, &what)
            }
            MeOp::Serialize(i) => {
                if self.states.is_empty() {
                    return Ok(());
                }
                let n = self.states.len();
                let r = self.inst.serialize_fmu_state(&self.states[i % n]);
                let s = status_of(&r);
                self.check(s, &format!("{what}: serialise"))?;
                if let Ok(bytes) = r {
                    let r = self.inst.deserialize_fmu_state(&bytes);
                    let logs = self.inst.logs();
                    let s = status_of(&r);
                    self.check(s, &format!("{what}: deserialise"))?;
                    prop_assert_eq!(
                        s,
                        Status::Ok,
                        "an ME state serialised by this instance was refused: {:?}",
                        logs
                    );
                    if let Ok(st) = r {
                        self.states.push(st);
                    }
                }
                Ok(())
            }
            MeOp::Reset => {
                let s = self.inst.reset();
                self.t = 0.0;
                self.check(s, &what)
            }
            MeOp::Setup => {
                let s = self.inst.setup_experiment(None, 0.0, Some(10.0));
                self.check(s, &what)
            }
            MeOp::EnterInit => {
                let s = self.inst.enter_initialization_mode();
                self.check(s, &what)
            }
            MeOp::ExitInit => {
                let s = self.inst.exit_initialization_mode();
                self.check(s, &what)
            }
            MeOp::Terminate => {
                let s = self.inst.terminate();
                self.check(s, &what)
            }
        }
    }

    fn finish(mut self) -> Result<(), TestCaseError> {
        for st in std::mem::take(&mut self.states) {
            let s = self.inst.free_fmu_state(st);
            allowed_status(s, "fmi2FreeFMUstate")?;
        }
        let logs = self.inst.free_instance();
        no_panic(&logs, "free")
    }
}

/// Contact models and roads a Model Exchange sequence starts from (the refused ones too).
const ME_CONTACTS: [&str; 3] = ["rigid", "soil", "soil_hysteretic"];
const ME_ROADS: [&str; 3] = ["ar1", "harmonic", "external"];

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_model_exchange_sequences_never_crash_and_keep_values_finite(
        start in (0..ME_CONTACTS.len(), 0..ME_ROADS.len(), any::<bool>()),
        ops in prop::collection::vec(me_op(), 1..40),
    ) {
        let lay = common::me::layout();
        let mut inst = common::me::instantiate_me("fuzz_me").expect("instantiates");
        let (c, r, run) = start;
        for (name, item) in [("contact_model", ME_CONTACTS[c]), ("road_method", ME_ROADS[r])] {
            let s = inst.set_integer(&[vr(name)], &[enum_value(name, item)]);
            prop_assert_eq!(s, Status::Ok);
        }
        if run {
            // Into continuous-time mode (when the configuration is accepted).
            let _ = inst.setup_experiment(None, 0.0, Some(10.0));
            let _ = inst.enter_initialization_mode();
            if inst.exit_initialization_mode() == Status::Ok {
                let _ = inst.new_discrete_states();
                let _ = inst.enter_continuous_time_mode();
            }
            let _ = inst.take_logs();
        }
        let x = inst.get_continuous_states(lay.nx).unwrap_or_default();
        let _ = inst.take_logs();
        let mut runner = MeRunner { inst, states: Vec::new(), nx: lay.nx, ni: lay.ni, t: 0.0, x };
        for op in &ops {
            runner.run(op)?;
        }
        runner.finish()?;
    }
}

/// Found by the Model Exchange sequence property (seeds 1, 2, 3, 4242 at 20,000 cases, on its
/// first run): a solver may set a finite state whose outputs overflow (y1 = f64::MAX); the FMU
/// refuses to evaluate there (fmi2Discard), and an FMU state taken there must still round-trip
/// through serialisation (the deserialiser required finite outputs and refused its own buffer).
#[test]
fn regression_me_state_with_overflowing_outputs_round_trips() {
    let lay = common::me::layout();
    let mut inst = common::me::instantiate_me("regression_me_overflow").expect("instantiates");
    assert_eq!(inst.setup_experiment(None, 0.0, Some(10.0)), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst.new_discrete_states().expect("event iteration");
    assert_eq!(inst.enter_continuous_time_mode(), Status::Ok);
    let mut x = inst.get_continuous_states(lay.nx).expect("states");
    x[lay.state_index("y1")] = f64::MAX;
    assert_eq!(inst.set_continuous_states(&x), Status::Ok);
    assert_eq!(inst.get_derivatives(lay.nx), Err(Status::Discard));
    assert_eq!(inst.get_real(&[vr("a1")]), Err(Status::Error));
    let st = inst.get_fmu_state().expect("state");
    let bytes = inst.serialize_fmu_state(&st).expect("serialises");
    let restored = inst.deserialize_fmu_state(&bytes);
    let logs = inst.take_logs();
    let restored = restored.unwrap_or_else(|s| panic!("refused its own state: {s} {logs:?}"));
    assert_eq!(inst.set_fmu_state(&restored), Status::Ok);
    assert_eq!(inst.get_derivatives(lay.nx), Err(Status::Discard));
    // Back to a sane state, everything answers again.
    x[lay.state_index("y1")] = x[lay.state_index("y2")];
    assert_eq!(inst.set_continuous_states(&x), Status::Ok);
    assert!(inst.get_derivatives(lay.nx).is_ok());
    assert_eq!(inst.free_fmu_state(st), Status::Ok);
    assert_eq!(inst.free_fmu_state(restored), Status::Ok);
}
