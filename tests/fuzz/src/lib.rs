//! The harness of the coverage-guided fuzz targets: an FMU instance driven through the exported C
//! functions of `lunar_rover` (linked in, so that libFuzzer sees the coverage of the whole
//! FMI layer and physics core), a real variadic logger that records every message, and the
//! oracles of the proptest suite (`tests/quarter_car_fuzz.rs`). A violated oracle panics, which libFuzzer reports as a crash with the
//! input that caused it.
//!
//! The oracles, after every call:
//! - the status is fmi2OK, fmi2Warning, fmi2Discard or fmi2Error, and no message reports a panic
//!   caught at the C boundary;
//! - fmi2Error comes with a log line;
//! - fmi2Discard comes with fmi2Terminated = true, and leaves the instance where the step
//!   started: fmi2LastSuccessfulTime is the communication point and the outputs are bit for bit
//!   those before the step;
//! - whenever a getter returns fmi2OK, and after every fmi2OK step, every value is finite.

#![feature(c_variadic)]
#![allow(clippy::missing_safety_doc)]

use fmi2::export::envelope::{SERIAL_VERSION, fnv1a64};
use fmi2::export::functions::*;
use fmi2::types::*;
use lunar_rover::fmu::quarter_car::LunarRoverQuarterCar as M;
use lunar_rover::model_description::quarter_car::TABLE;

/// Magic bytes that open a serialised FMU state of the quarter car.
const SERIAL_MAGIC: &[u8; 8] = TABLE.state_magic;
use lunar_rover::model_description::{self as md, BaseKind};
use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char, c_void};

/// One message of the FMU's logger.
#[derive(Clone, Debug)]
pub struct Record {
    /// The status the message was logged with (fmi2Status as i32).
    pub status: i32,
    /// The log category.
    pub category: String,
    /// The message.
    pub message: String,
}

/// The log of one instance (its component environment).
#[derive(Default)]
struct Log(RefCell<Vec<Record>>);

/// The message a caught panic logs (see `src/fmi2/src/export/functions/mod.rs`): never acceptable.
const PANIC_MARK: &str = "panic was caught";

unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The logger callback: printf-style, variadic; this FMU always logs with the format "%s".
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: i32,
    category: fmi2String,
    format: fmi2String,
    mut args: ...
) {
    let format = unsafe { text(format) };
    let message = if format == "%s" {
        let p: *const c_char = unsafe { args.next_arg() };
        unsafe { text(p) }
    } else {
        format
    };
    if env.is_null() {
        return;
    }
    let log = unsafe { &*(env as *const Log) };
    log.0.borrow_mut().push(Record {
        status,
        category: unsafe { text(category) },
        message,
    });
}

/// The value references of every variable of `kind`, in `<ModelVariables>` order.
pub fn vrs_of(kind: BaseKind) -> Vec<u32> {
    md::VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.base.kind() == kind)
        .filter_map(|(i, _)| md::value_reference(i))
        .collect()
}

/// The value reference of `name`.
pub fn vr(name: &str) -> u32 {
    let (i, _) = md::by_name(name).expect("a variable of the model");
    md::value_reference(i).expect("a value reference")
}

/// The name of the Real with value reference `r`.
pub fn real_name(r: u32) -> &'static str {
    md::find(BaseKind::Real, r).map_or("?", |(_, v)| v.name)
}

/// An instance of the FMU with its log.
pub struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
    /// FMU states handed out and not freed.
    pub states: Vec<fmi2FMUstate>,
}

impl Default for Fmu {
    fn default() -> Self {
        Fmu::new()
    }
}

impl Fmu {
    /// fmi2Instantiate as Co-Simulation with this build's GUID (panics if it fails).
    pub fn new() -> Fmu {
        let log = Box::new(Log::default());
        let callbacks = fmi2CallbackFunctions {
            logger: Some(logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Log as *mut c_void,
        };
        let name = c"fuzz";
        let guid = CString::new(md::GUID).expect("GUID without NUL");
        let c = unsafe {
            fmi2Instantiate::<M>(
                name.as_ptr(),
                FMI2_COSIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", log.0.borrow());
        Fmu {
            c,
            log,
            states: Vec::new(),
        }
    }

    /// The raw component.
    pub fn raw(&self) -> fmi2Component {
        self.c
    }

    /// The messages logged since the last call, checked for caught panics.
    pub fn take_log(&self) -> Vec<Record> {
        let records = std::mem::take(&mut *self.log.0.borrow_mut());
        for r in &records {
            assert!(
                !r.message.contains(PANIC_MARK),
                "the FMU caught a panic: {r:?}"
            );
            assert_ne!(r.status, Status::Fatal as i32, "fatal log record {r:?}");
        }
        records
    }

    /// Checks the status of the call `what` just made (see the module documentation) and
    /// returns it; a Discard is checked by [`Fmu::do_step`].
    pub fn checked(&self, s: i32, what: &str) -> i32 {
        let log = self.take_log();
        assert!(
            [Status::Ok, Status::Warning, Status::Discard, Status::Error]
                .iter()
                .any(|k| *k as i32 == s),
            "{what} returned {s}"
        );
        if s == Status::Error as i32 {
            assert!(
                log.iter().any(|r| r.status == Status::Error as i32),
                "{what}: fmi2Error without a log line"
            );
        }
        s
    }

    /// fmi2GetReal of `vrs`: the status, and the values, all finite when it is OK or Warning.
    pub fn get_real(&self, vrs: &[u32], what: &str) -> (i32, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        let s = unsafe { fmi2GetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        let s = self.checked(s, what);
        if s <= Status::Warning as i32
            && let Some(i) = v.iter().position(|x| !x.is_finite())
        {
            panic!(
                "{what}: fmi2GetReal returned {s} with {} = {}",
                real_name(vrs[i]),
                v[i]
            );
        }
        (s, v)
    }

    /// Every Real of the model (parameters, inputs, outputs, calculated parameters, time).
    pub fn all_reals(&self, what: &str) -> (i32, Vec<f64>) {
        self.get_real(&vrs_of(BaseKind::Real), what)
    }

    /// The FMU's time (its last successful time), if readable.
    pub fn time(&self) -> Option<f64> {
        let mut t = 0.0;
        let s = unsafe { fmi2GetRealStatus::<M>(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        let _ = self.take_log();
        (s == Status::Ok as i32).then_some(t)
    }

    /// fmi2DoStep(t, h) with the step oracles: after OK every Real is finite; after Discard
    /// the instance is where the step started.
    pub fn do_step(&self, t: f64, h: f64) -> i32 {
        let what = format!("fmi2DoStep({t:e}, {h:e})");
        let now = self.time();
        let mut before = vec![0.0; vrs_of(BaseKind::Real).len()];
        let vrs = vrs_of(BaseKind::Real);
        let got = unsafe { fmi2GetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), before.as_mut_ptr()) };
        let _ = self.take_log();
        let s = unsafe { fmi2DoStep::<M>(self.c, t, h, FMI2_TRUE) };
        let s = self.checked(s, &what);
        if s == Status::Ok as i32 {
            let (g, _) = self.all_reals(&format!("{what} OK, then fmi2GetReal"));
            assert_eq!(
                g,
                Status::Ok as i32,
                "{what} OK, but the outputs are not readable"
            );
        }
        if s == Status::Discard as i32 {
            let mut term = 0;
            let st = unsafe { fmi2GetBooleanStatus::<M>(self.c, FMI2_TERMINATED, &mut term) };
            let _ = self.take_log();
            assert!(
                st == 0 && term == 1,
                "{what}: fmi2Discard without fmi2Terminated"
            );
            assert_eq!(
                self.time().map(f64::to_bits),
                now.map(f64::to_bits),
                "{what}: discarded, but fmi2LastSuccessfulTime moved"
            );
            let (g, after) = self.all_reals(&format!("{what} discarded, then fmi2GetReal"));
            if got == Status::Ok as i32 && g == Status::Ok as i32 {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&before),
                    bits(&after),
                    "{what}: discarded, but values changed"
                );
            }
        }
        s
    }

    /// fmi2DeSerializeFMUstate: the status and the state (registered for freeing).
    pub fn deserialize(&mut self, bytes: &[u8]) -> (i32, fmi2FMUstate) {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe {
            fmi2DeSerializeFMUstate::<M>(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut st,
            )
        };
        let s = self.checked(s, "fmi2DeSerializeFMUstate");
        if s == Status::Error as i32 {
            assert!(st.is_null(), "fmi2Error, but an FMU state was returned");
        } else {
            assert!(
                !st.is_null(),
                "fmi2DeSerializeFMUstate returned {s} without a state"
            );
            self.states.push(st);
        }
        (s, st)
    }

    /// fmi2GetFMUstate (registered for freeing).
    pub fn get_state(&mut self) -> i32 {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe { fmi2GetFMUstate::<M>(self.c, &mut st) };
        let s = self.checked(s, "fmi2GetFMUstate");
        if !st.is_null() {
            self.states.push(st);
        }
        s
    }

    /// fmi2SerializeFMUstate of the `i`-th state handed out (modulo their number), if there is
    /// one and it succeeds.
    pub fn serialize(&self, i: usize) -> Option<Vec<u8>> {
        let st = *self.states.get(i % self.states.len().max(1))?;
        let mut n = 0usize;
        let s = unsafe { fmi2SerializedFMUstateSize::<M>(self.c, st, &mut n) };
        if self.checked(s, "fmi2SerializedFMUstateSize") != Status::Ok as i32 {
            return None;
        }
        let mut buf = vec![0u8; n];
        let s =
            unsafe { fmi2SerializeFMUstate::<M>(self.c, st, buf.as_mut_ptr() as *mut c_char, n) };
        (self.checked(s, "fmi2SerializeFMUstate") == Status::Ok as i32).then_some(buf)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        for mut st in std::mem::take(&mut self.states) {
            let s = unsafe { fmi2FreeFMUstate::<M>(self.c, &mut st) };
            let _ = self.checked(s, "fmi2FreeFMUstate");
        }
        unsafe { fmi2FreeInstance::<M>(self.c) };
        let _ = self.take_log();
    }
}

/// The header of a serialised state of this build: magic, format version, GUID.
pub fn header() -> Vec<u8> {
    let mut h = SERIAL_MAGIC.to_vec();
    h.extend_from_slice(&SERIAL_VERSION.to_le_bytes());
    h.extend_from_slice(&(md::GUID.len() as u64).to_le_bytes());
    h.extend_from_slice(md::GUID.as_bytes());
    h
}

/// A buffer with this build's header, `payload`, its length and its checksum: what a tool that
/// edits or fabricates states would hand over.
pub fn sealed(payload: &[u8]) -> Vec<u8> {
    let mut out = header();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv1a64(payload).to_le_bytes());
    out
}

/// The payload of a buffer made by [`sealed`] (or by the FMU), if it has this build's header.
pub fn payload_of(bytes: &[u8]) -> Option<&[u8]> {
    let h = header();
    let rest = bytes.strip_prefix(h.as_slice())?;
    let len = u64::from_le_bytes(rest.get(..8)?.try_into().ok()?) as usize;
    rest.get(8..8 + len)
}

/// The oracle of the deserialisation target for one buffer: refused with a log line naming
/// the function, or accepted and usable (fmi2SetFMUstate works, every Real is finite, and the
/// run continues: initialisation where it had not happened, a step where it had).
pub fn check_buffer(bytes: &[u8]) {
    let mut fmu = Fmu::new();
    let (s, st) = fmu.deserialize(bytes);
    if s == Status::Error as i32 {
        return;
    }
    assert_eq!(s, Status::Ok as i32, "fmi2DeSerializeFMUstate returned {s}");
    let s = unsafe { fmi2SetFMUstate::<M>(fmu.raw(), st) };
    assert_eq!(
        fmu.checked(s, "fmi2SetFMUstate"),
        Status::Ok as i32,
        "an accepted state cannot be set"
    );
    let (g, _) = fmu.all_reals("restored, fmi2GetReal");
    let state = payload_of(bytes)
        .and_then(|p| p.get(..4))
        .map(|b| u32::from_le_bytes(b.try_into().unwrap()));
    use fmi2::export::state_machine::ModelState as S;
    match state {
        Some(b) if b == S::Instantiated as u32 || b == S::InitializationMode as u32 => {
            if b == S::Instantiated as u32 {
                let s = unsafe { fmi2EnterInitializationMode::<M>(fmu.raw()) };
                fmu.checked(s, "fmi2EnterInitializationMode");
            }
            let s = unsafe { fmi2ExitInitializationMode::<M>(fmu.raw()) };
            if fmu.checked(s, "fmi2ExitInitializationMode") == Status::Ok as i32
                && let Some(t) = fmu.time()
            {
                fmu.do_step(t, 1e-3);
            }
        }
        Some(b) if b == S::StepComplete as u32 => {
            assert_eq!(
                g,
                Status::Ok as i32,
                "outputs of a restored run not readable"
            );
            if let Some(t) = fmu.time() {
                fmu.do_step(t, 1e-3);
            }
        }
        _ => {
            let s = unsafe { fmi2Reset::<M>(fmu.raw()) };
            fmu.checked(s, "fmi2Reset");
        }
    }
}

/// Reads the fuzzer's bytes as the operands of a call sequence.
pub struct Bytes<'a> {
    data: &'a [u8],
}

impl<'a> Bytes<'a> {
    /// The reader of `data`.
    pub fn new(data: &'a [u8]) -> Bytes<'a> {
        Bytes { data }
    }

    /// Whether bytes are left.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The next byte (0 when none is left).
    pub fn u8(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }

    /// The next `N` bytes (zero-padded).
    pub fn array<const N: usize>(&mut self) -> [u8; N] {
        let mut a = [0u8; N];
        for b in &mut a {
            *b = self.u8();
        }
        a
    }
}

/// Real values that matter at the edges: non-finite, extreme, tiny, signed zeros.
pub const SPECIAL_REALS: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    -f64::MAX,
    1e300,
    -1e300,
    1e9,
    -1e9,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    0.0,
    -0.0,
    1.0,
    -1.0,
];

/// Communication step sizes, s.
pub const STEP_SIZES: [f64; 10] = [
    1e-300, 1e-12, 1e-6, 1e-4, 1e-3, 1.7e-3, 0.01, 0.1, 1.0, -1e-3,
];
