//! A general FMI 2.0 Co-Simulation importer over `dlopen` (std + libc only).
//!
//! Used by the `packaging` binary and, through `#[path = "../packaging/src/importer.rs"] mod
//! importer;`, by the integration tests of the root crate, so this file must stay self-contained:
//! no `crate::` paths, no dependency beyond `std` and `libc`.
//!
//! [`FmuLibrary::load`] resolves every FMI 2.0 common and Co-Simulation function into
//! [`Fmi2Functions`]; [`Instance`] owns one FMU instance and wraps each function in a safe method
//! returning [`Status`] (functions without results) or `Result<T, Status>` (functions with
//! results: `Ok` for `fmi2OK` and `fmi2Warning`, `Err(status)` otherwise).
//!
//! # Logger ABI assumption (linux x86_64 System V only)
//!
//! `fmi2CallbackLogger` is a C variadic function, which stable Rust cannot define. The logger here
//! is a non-variadic `extern "C" fn(env, instance_name, status, category, message, arg0)`. On
//! x86_64 System V the first five arguments travel in `rdi, rsi, edx, rcx, r8` and the first
//! variadic pointer argument in `r9`, exactly where a sixth ordinary pointer argument lives, so an
//! FMU that calls `logger(env, name, status, cat, "%s", msg)` hands us `msg` as `arg0`. Formats
//! other than `"%s"` are recorded as the raw format string (with `%%` unescaped when it is the only
//! conversion). This assumption does not hold on other ABIs (e.g. aarch64 Apple, Windows x64
//! variadics) and the module refuses to compile there.

#![allow(non_camel_case_types, non_snake_case, dead_code)]

#[cfg(not(all(target_os = "linux", target_arch = "x86_64")))]
compile_error!("importer.rs: the logger ABI assumption holds only on linux x86_64 (System V)");

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::fmt;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// `fmi2Component`: opaque instance pointer.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: opaque pointer passed back to the callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: opaque FMU state pointer.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`: unsigned int.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`: double.
pub type fmi2Real = f64;
/// `fmi2Integer`: int.
pub type fmi2Integer = c_int;
/// `fmi2Boolean`: int (never Rust `bool`).
pub type fmi2Boolean = c_int;
/// `fmi2String`: NUL-terminated C string.
pub type fmi2String = *const c_char;
/// `fmi2Byte`: char.
pub type fmi2Byte = c_char;
/// `fmi2Status` as the C enum (int).
pub type fmi2Status = c_int;
/// `fmi2Type` as the C enum (int).
pub type fmi2Type = c_int;
/// `fmi2StatusKind` as the C enum (int).
pub type fmi2StatusKind = c_int;

/// `fmi2True`.
pub const FMI2_TRUE: fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: fmi2Boolean = 0;
/// `fmi2ModelExchange`.
pub const FMI2_MODEL_EXCHANGE: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const FMI2_CO_SIMULATION: fmi2Type = 1;

/// The logger as seen by this importer (see the module docs for the ABI assumption).
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);
/// `fmi2CallbackAllocateMemory`.
pub type fmi2CallbackAllocateMemory =
    unsafe extern "C" fn(libc::size_t, libc::size_t) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
/// `fmi2StepFinished`.
pub type fmi2StepFinished = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status);

/// `fmi2CallbackFunctions`, passed by pointer to `fmi2Instantiate`.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Logger callback (never NULL here).
    pub logger: Option<fmi2CallbackLogger>,
    /// calloc-like allocator.
    pub allocateMemory: Option<fmi2CallbackAllocateMemory>,
    /// free-like deallocator.
    pub freeMemory: Option<fmi2CallbackFreeMemory>,
    /// Asynchronous step notification (NULL: not used).
    pub stepFinished: Option<fmi2StepFinished>,
    /// Environment pointer handed back to the logger.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// Every FMI 2.0 common and Co-Simulation function of one loaded binary.
#[derive(Clone, Copy)]
pub struct Fmi2Functions {
    /// `const char* fmi2GetTypesPlatform(void)`.
    pub fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char,
    /// `const char* fmi2GetVersion(void)`.
    pub fmi2GetVersion: unsafe extern "C" fn() -> *const c_char,
    /// `fmi2SetDebugLogging(c, loggingOn, nCategories, categories[])`.
    pub fmi2SetDebugLogging: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        libc::size_t,
        *const fmi2String,
    ) -> fmi2Status,
    /// `fmi2Instantiate(name, type, guid, resourceLocation, callbacks*, visible, loggingOn)`.
    pub fmi2Instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    /// `fmi2FreeInstance(c)`.
    pub fmi2FreeInstance: unsafe extern "C" fn(fmi2Component),
    /// `fmi2SetupExperiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`.
    pub fmi2SetupExperiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    /// `fmi2EnterInitializationMode(c)`.
    pub fmi2EnterInitializationMode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2ExitInitializationMode(c)`.
    pub fmi2ExitInitializationMode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2Terminate(c)`.
    pub fmi2Terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2Reset(c)`.
    pub fmi2Reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2GetReal(c, vr[], nvr, value[])`.
    pub fmi2GetReal: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *mut fmi2Real,
    ) -> fmi2Status,
    /// `fmi2GetInteger(c, vr[], nvr, value[])`.
    pub fmi2GetInteger: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *mut fmi2Integer,
    ) -> fmi2Status,
    /// `fmi2GetBoolean(c, vr[], nvr, value[])`.
    pub fmi2GetBoolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *mut fmi2Boolean,
    ) -> fmi2Status,
    /// `fmi2GetString(c, vr[], nvr, value[])`.
    pub fmi2GetString: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *mut fmi2String,
    ) -> fmi2Status,
    /// `fmi2SetReal(c, vr[], nvr, value[])`.
    pub fmi2SetReal: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2Real,
    ) -> fmi2Status,
    /// `fmi2SetInteger(c, vr[], nvr, value[])`.
    pub fmi2SetInteger: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2Integer,
    ) -> fmi2Status,
    /// `fmi2SetBoolean(c, vr[], nvr, value[])`.
    pub fmi2SetBoolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2Boolean,
    ) -> fmi2Status,
    /// `fmi2SetString(c, vr[], nvr, value[])`.
    pub fmi2SetString: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2String,
    ) -> fmi2Status,
    /// `fmi2GetFMUstate(c, FMUstate*)`.
    pub fmi2GetFMUstate: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    /// `fmi2SetFMUstate(c, FMUstate)`.
    pub fmi2SetFMUstate: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    /// `fmi2FreeFMUstate(c, FMUstate*)`.
    pub fmi2FreeFMUstate: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    /// `fmi2SerializedFMUstateSize(c, FMUstate, size*)`.
    pub fmi2SerializedFMUstateSize:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut libc::size_t) -> fmi2Status,
    /// `fmi2SerializeFMUstate(c, FMUstate, bytes[], size)`.
    pub fmi2SerializeFMUstate: unsafe extern "C" fn(
        fmi2Component,
        fmi2FMUstate,
        *mut fmi2Byte,
        libc::size_t,
    ) -> fmi2Status,
    /// `fmi2DeSerializeFMUstate(c, bytes[], size, FMUstate*)`.
    pub fmi2DeSerializeFMUstate: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2Byte,
        libc::size_t,
        *mut fmi2FMUstate,
    ) -> fmi2Status,
    /// `fmi2GetDirectionalDerivative(c, vUnknown[], nUnknown, vKnown[], nKnown, dvKnown[], dvUnknown[])`.
    pub fmi2GetDirectionalDerivative: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status,
    /// `fmi2SetRealInputDerivatives(c, vr[], nvr, order[], value[])`.
    pub fmi2SetRealInputDerivatives: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status,
    /// `fmi2GetRealOutputDerivatives(c, vr[], nvr, order[], value[])`.
    pub fmi2GetRealOutputDerivatives: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        libc::size_t,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> fmi2Status,
    /// `fmi2DoStep(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)`.
    pub fmi2DoStep:
        unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    /// `fmi2CancelStep(c)`.
    pub fmi2CancelStep: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    /// `fmi2GetStatus(c, kind, status*)`.
    pub fmi2GetStatus:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status,
    /// `fmi2GetRealStatus(c, kind, value*)`.
    pub fmi2GetRealStatus:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status,
    /// `fmi2GetIntegerStatus(c, kind, value*)`.
    pub fmi2GetIntegerStatus:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status,
    /// `fmi2GetBooleanStatus(c, kind, value*)`.
    pub fmi2GetBooleanStatus:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status,
    /// `fmi2GetStringStatus(c, kind, value*)`.
    pub fmi2GetStringStatus:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status,
}

/// The names of every function in [`Fmi2Functions`], in declaration order.
pub const FMI2_FUNCTION_NAMES: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The status returned by an FMI function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// `fmi2OK` (0).
    Ok,
    /// `fmi2Warning` (1).
    Warning,
    /// `fmi2Discard` (2).
    Discard,
    /// `fmi2Error` (3).
    Error,
    /// `fmi2Fatal` (4).
    Fatal,
    /// `fmi2Pending` (5).
    Pending,
    /// Any other integer: a broken FMU.
    Unknown(i32),
}

impl Status {
    /// Converts the C enum value.
    pub fn from_raw(raw: fmi2Status) -> Status {
        match raw {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Unknown(other),
        }
    }

    /// The C enum value.
    pub fn to_raw(self) -> fmi2Status {
        match self {
            Status::Ok => 0,
            Status::Warning => 1,
            Status::Discard => 2,
            Status::Error => 3,
            Status::Fatal => 4,
            Status::Pending => 5,
            Status::Unknown(v) => v,
        }
    }

    /// True for `fmi2OK` and `fmi2Warning`.
    pub fn is_ok(self) -> bool {
        matches!(self, Status::Ok | Status::Warning)
    }

    /// `Ok(())` for `fmi2OK`/`fmi2Warning`, `Err(self)` otherwise (for `?`).
    pub fn check(self) -> Result<(), Status> {
        if self.is_ok() { Ok(()) } else { Err(self) }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Ok => write!(f, "fmi2OK"),
            Status::Warning => write!(f, "fmi2Warning"),
            Status::Discard => write!(f, "fmi2Discard"),
            Status::Error => write!(f, "fmi2Error"),
            Status::Fatal => write!(f, "fmi2Fatal"),
            Status::Pending => write!(f, "fmi2Pending"),
            Status::Unknown(v) => write!(f, "invalid fmi2Status {v}"),
        }
    }
}

impl std::error::Error for Status {}

/// `fmi2StatusKind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    /// `fmi2DoStepStatus` (0).
    DoStepStatus,
    /// `fmi2PendingStatus` (1).
    PendingStatus,
    /// `fmi2LastSuccessfulTime` (2).
    LastSuccessfulTime,
    /// `fmi2Terminated` (3).
    Terminated,
}

impl StatusKind {
    /// The C enum value.
    pub fn to_raw(self) -> fmi2StatusKind {
        match self {
            StatusKind::DoStepStatus => 0,
            StatusKind::PendingStatus => 1,
            StatusKind::LastSuccessfulTime => 2,
            StatusKind::Terminated => 3,
        }
    }
}

/// A loaded FMU shared library (`dlopen` handle plus resolved functions).
pub struct FmuLibrary {
    handle: *mut c_void,
    functions: Fmi2Functions,
    path: std::path::PathBuf,
}

// SAFETY: the dlopen handle and the function pointers are process-global, immutable addresses;
// dlsym/dlclose are thread-safe. Per-instance thread rules are enforced by `Instance` (!Sync).
unsafe impl Send for FmuLibrary {}
// SAFETY: see above; `FmuLibrary` exposes no interior mutability.
unsafe impl Sync for FmuLibrary {}

/// Returns the current `dlerror()` text, or `fallback`.
fn dl_error(fallback: &str) -> String {
    // SAFETY: dlerror returns NULL or a valid NUL-terminated string owned by libc.
    let p = unsafe { libc::dlerror() };
    if p.is_null() {
        fallback.to_string()
    } else {
        // SAFETY: non-NULL, NUL-terminated (see above).
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

impl FmuLibrary {
    /// Loads the shared library at `path` (`RTLD_NOW | RTLD_LOCAL`) and resolves every FMI 2.0
    /// common and Co-Simulation function; the error names every missing symbol.
    pub fn load(path: &Path) -> Result<FmuLibrary, String> {
        let cpath = CString::new(path.as_os_str().as_encoded_bytes())
            .map_err(|_| format!("library path {} contains a NUL byte", path.display()))?;
        // SAFETY: cpath is a valid C string; dlopen runs the library's initialisers.
        let handle = unsafe { libc::dlopen(cpath.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            return Err(format!(
                "dlopen({}) failed: {}",
                path.display(),
                dl_error("unknown error")
            ));
        }
        let mut missing = Vec::new();
        let mut addrs: Vec<*mut c_void> = Vec::with_capacity(FMI2_FUNCTION_NAMES.len());
        for name in FMI2_FUNCTION_NAMES.iter() {
            let cname = CString::new(*name).map_err(|_| "symbol name contains NUL".to_string())?;
            // SAFETY: valid handle and C string.
            let sym = unsafe { libc::dlsym(handle, cname.as_ptr()) };
            if sym.is_null() {
                missing.push(*name);
            }
            addrs.push(sym);
        }
        if !missing.is_empty() {
            // SAFETY: handle came from dlopen and nothing references the library yet.
            unsafe { libc::dlclose(handle) };
            return Err(format!(
                "{} does not export: {}",
                path.display(),
                missing.join(", ")
            ));
        }
        // SAFETY: every address is a non-NULL function exported under the FMI 2.0 name; the FMI
        // standard fixes its C signature, which the field types reproduce.
        let functions = unsafe { functions_from_addresses(&addrs) };
        Ok(FmuLibrary {
            handle,
            functions,
            path: path.to_path_buf(),
        })
    }

    /// The resolved function pointers, for tests that call the C API directly (NULLs, misuse).
    pub fn functions(&self) -> &Fmi2Functions {
        &self.functions
    }

    /// The path the library was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `fmi2GetVersion()` as a Rust string ("2.0" for a correct FMU).
    pub fn get_version(&self) -> String {
        // SAFETY: FMI requires a static NUL-terminated string.
        unsafe { cstr_to_string((self.functions.fmi2GetVersion)()) }
    }

    /// `fmi2GetTypesPlatform()` as a Rust string ("default" for a correct FMU).
    pub fn get_types_platform(&self) -> String {
        // SAFETY: FMI requires a static NUL-terminated string.
        unsafe { cstr_to_string((self.functions.fmi2GetTypesPlatform)()) }
    }
}

impl Drop for FmuLibrary {
    fn drop(&mut self) {
        // SAFETY: handle came from dlopen; every Instance borrows the library, so none is alive.
        unsafe { libc::dlclose(self.handle) };
    }
}

/// Reinterprets a symbol address as the function pointer type `F` (pointer-sized, checked at
/// compile time).
///
/// # Safety
/// `p` is the non-NULL address of a function whose C signature is `F`.
unsafe fn fn_from_address<F: Copy>(p: *mut c_void) -> F {
    const { assert!(std::mem::size_of::<F>() == std::mem::size_of::<*mut c_void>()) };
    // SAFETY: same size (checked above); validity guaranteed by the caller.
    unsafe { std::mem::transmute_copy::<*mut c_void, F>(&p) }
}

/// Builds [`Fmi2Functions`] from addresses in [`FMI2_FUNCTION_NAMES`] order.
///
/// # Safety
/// `a` holds 34 non-NULL addresses of functions with the FMI 2.0 signatures, in that order.
unsafe fn functions_from_addresses(a: &[*mut c_void]) -> Fmi2Functions {
    macro_rules! f {
        ($i:expr) => {
            // SAFETY: guaranteed by the caller (non-NULL function address of the right signature).
            unsafe { fn_from_address(a[$i]) }
        };
    }
    Fmi2Functions {
        fmi2GetTypesPlatform: f!(0),
        fmi2GetVersion: f!(1),
        fmi2SetDebugLogging: f!(2),
        fmi2Instantiate: f!(3),
        fmi2FreeInstance: f!(4),
        fmi2SetupExperiment: f!(5),
        fmi2EnterInitializationMode: f!(6),
        fmi2ExitInitializationMode: f!(7),
        fmi2Terminate: f!(8),
        fmi2Reset: f!(9),
        fmi2GetReal: f!(10),
        fmi2GetInteger: f!(11),
        fmi2GetBoolean: f!(12),
        fmi2GetString: f!(13),
        fmi2SetReal: f!(14),
        fmi2SetInteger: f!(15),
        fmi2SetBoolean: f!(16),
        fmi2SetString: f!(17),
        fmi2GetFMUstate: f!(18),
        fmi2SetFMUstate: f!(19),
        fmi2FreeFMUstate: f!(20),
        fmi2SerializedFMUstateSize: f!(21),
        fmi2SerializeFMUstate: f!(22),
        fmi2DeSerializeFMUstate: f!(23),
        fmi2GetDirectionalDerivative: f!(24),
        fmi2SetRealInputDerivatives: f!(25),
        fmi2GetRealOutputDerivatives: f!(26),
        fmi2DoStep: f!(27),
        fmi2CancelStep: f!(28),
        fmi2GetStatus: f!(29),
        fmi2GetRealStatus: f!(30),
        fmi2GetIntegerStatus: f!(31),
        fmi2GetBooleanStatus: f!(32),
        fmi2GetStringStatus: f!(33),
    }
}

/// Copies a C string (NULL gives "").
///
/// # Safety
/// `p` is NULL or a valid NUL-terminated string.
unsafe fn cstr_to_string(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// One message received through the logger callback.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogRecord {
    /// `instanceName` argument.
    pub instance: String,
    /// `status` argument.
    pub status: Status,
    /// `category` argument.
    pub category: String,
    /// The message: the `%s` argument for format `"%s"`, else the format (with `%%` -> `%` when
    /// it contains no other conversion).
    pub message: String,
    /// The raw format string as passed by the FMU.
    pub format: String,
}

/// Collects the log records of one instance; passed as `componentEnvironment`.
#[derive(Debug, Default)]
pub struct LogSink {
    records: Mutex<Vec<LogRecord>>,
    echo: AtomicBool,
}

impl LogSink {
    /// A snapshot of all records so far.
    pub fn records(&self) -> Vec<LogRecord> {
        match self.records.lock() {
            Ok(g) => g.clone(),
            Err(p) => p.into_inner().clone(),
        }
    }

    /// Removes and returns all records so far.
    pub fn take(&self) -> Vec<LogRecord> {
        match self.records.lock() {
            Ok(mut g) => std::mem::take(&mut *g),
            Err(p) => std::mem::take(&mut *p.into_inner()),
        }
    }

    /// Also print every record to stderr when `on`.
    pub fn set_echo(&self, on: bool) {
        self.echo.store(on, Ordering::Relaxed);
    }

    fn push(&self, rec: LogRecord) {
        if self.echo.load(Ordering::Relaxed) {
            eprintln!(
                "[{}] {} {}: {}",
                rec.status, rec.instance, rec.category, rec.message
            );
        }
        match self.records.lock() {
            Ok(mut g) => g.push(rec),
            Err(p) => p.into_inner().push(rec),
        }
    }
}

/// Renders a printf format with at most the first `%s` argument (see module docs).
fn render_message(format: &str, arg0: Option<String>) -> String {
    if format == "%s" {
        return arg0.unwrap_or_default();
    }
    let unescaped = format.replace("%%", "");
    if !unescaped.contains('%') {
        return format.replace("%%", "%");
    }
    format.to_string()
}

/// The logger callback handed to every instance (ABI: see the module docs).
unsafe extern "C" fn sink_logger(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    arg0: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the FMU passes NUL-terminated strings or NULL.
        let instance = unsafe { cstr_to_string(instance_name) };
        // SAFETY: as above.
        let category = unsafe { cstr_to_string(category) };
        // SAFETY: as above.
        let format = unsafe { cstr_to_string(message) };
        // Only read arg0 when the format says it is a string pointer.
        let arg = if format == "%s" && !arg0.is_null() {
            // SAFETY: with format "%s" the first variadic argument is a C string (module docs).
            Some(unsafe { cstr_to_string(arg0) })
        } else {
            None
        };
        let rec = LogRecord {
            instance,
            status: Status::from_raw(status),
            category,
            message: render_message(&format, arg),
            format,
        };
        if env.is_null() {
            eprintln!(
                "[{}] {} {}: {} (logger called with NULL environment)",
                rec.status, rec.instance, rec.category, rec.message
            );
        } else {
            // SAFETY: env is the `LogSink` that `Instance` boxed and keeps alive until after
            // fmi2FreeInstance returns.
            let sink = unsafe { &*(env as *const LogSink) };
            sink.push(rec);
        }
    });
}

/// `allocateMemory` = calloc.
unsafe extern "C" fn alloc_calloc(n: libc::size_t, size: libc::size_t) -> *mut c_void {
    // SAFETY: calloc accepts any sizes and returns NULL on failure.
    unsafe { libc::calloc(n, size) }
}

/// `freeMemory` = free.
unsafe extern "C" fn free_free(p: *mut c_void) {
    // SAFETY: the FMU frees only what allocateMemory returned (or NULL).
    unsafe { libc::free(p) }
}

/// Why `fmi2Instantiate` failed, with the log records it produced.
#[derive(Debug, Clone)]
pub struct InstantiateError {
    /// What went wrong.
    pub reason: String,
    /// Log records emitted during the failed call.
    pub logs: Vec<LogRecord>,
}

impl fmt::Display for InstantiateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.reason)?;
        for r in &self.logs {
            write!(f, "\n  [{}] {}: {}", r.status, r.category, r.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for InstantiateError {}

/// An opaque FMU state obtained from `fmi2GetFMUstate` or `fmi2DeSerializeFMUstate`; free it
/// with [`Instance::free_fmu_state`].
#[derive(Debug)]
pub struct FmuState(pub fmi2FMUstate);

/// One FMU instance: owns the component, its callbacks and its [`LogSink`].
pub struct Instance<'a> {
    lib: &'a FmuLibrary,
    component: fmi2Component,
    freed: bool,
    // Kept alive (boxed: stable address) until after fmi2FreeInstance: the FMU may keep pointers.
    callbacks: Box<fmi2CallbackFunctions>,
    sink: Box<LogSink>,
}

// SAFETY: an FMI instance may be used from any thread as long as one thread at a time calls it;
// `Instance` is !Sync and every call takes `&self`/`&mut self` on the owning thread.
unsafe impl Send for Instance<'_> {}

/// Converts `&str` to `CString` with an error naming the argument.
fn c_string(what: &str, s: &str) -> Result<CString, String> {
    CString::new(s).map_err(|_| format!("{what} {s:?} contains a NUL byte"))
}

/// Rust `bool` to `fmi2Boolean`.
fn fb(b: bool) -> fmi2Boolean {
    if b { FMI2_TRUE } else { FMI2_FALSE }
}

impl<'a> Instance<'a> {
    /// `fmi2Instantiate` as Co-Simulation.
    pub fn instantiate(
        lib: &'a FmuLibrary,
        name: &str,
        guid: &str,
        resource_uri: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance<'a>, InstantiateError> {
        Self::instantiate_type(
            lib,
            name,
            FMI2_CO_SIMULATION,
            guid,
            resource_uri,
            visible,
            logging_on,
        )
    }

    /// `fmi2Instantiate` with an explicit `fmi2Type` (to test that Model Exchange is refused).
    pub fn instantiate_type(
        lib: &'a FmuLibrary,
        name: &str,
        fmu_type: fmi2Type,
        guid: &str,
        resource_uri: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<Instance<'a>, InstantiateError> {
        let err = |reason: String| InstantiateError {
            reason,
            logs: Vec::new(),
        };
        let cname = c_string("instance name", name).map_err(err)?;
        let cguid = c_string("GUID", guid).map_err(err)?;
        let curi = c_string("resource URI", resource_uri).map_err(err)?;
        let sink = Box::new(LogSink::default());
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(sink_logger),
            allocateMemory: Some(alloc_calloc),
            freeMemory: Some(free_free),
            stepFinished: None,
            componentEnvironment: &*sink as *const LogSink as *mut c_void,
        });
        // SAFETY: all strings are valid for the call; callbacks points to a live struct.
        let component = unsafe {
            (lib.functions.fmi2Instantiate)(
                cname.as_ptr(),
                fmu_type,
                cguid.as_ptr(),
                curi.as_ptr(),
                &*callbacks,
                fb(visible),
                fb(logging_on),
            )
        };
        if component.is_null() {
            return Err(InstantiateError {
                reason: format!(
                    "fmi2Instantiate({name:?}, guid {guid:?}, {resource_uri:?}) returned NULL"
                ),
                logs: sink.take(),
            });
        }
        Ok(Instance {
            lib,
            component,
            freed: false,
            callbacks,
            sink,
        })
    }

    /// The raw component pointer (for tests that call [`FmuLibrary::functions`] directly).
    pub fn raw(&self) -> *mut c_void {
        self.component
    }

    /// The library this instance came from.
    pub fn library(&self) -> &'a FmuLibrary {
        self.lib
    }

    /// The log sink (e.g. to enable echo to stderr).
    pub fn log_sink(&self) -> &LogSink {
        &self.sink
    }

    /// A snapshot of the log records received so far.
    pub fn logs(&self) -> Vec<LogRecord> {
        self.sink.records()
    }

    /// Removes and returns the log records received so far.
    pub fn take_logs(&self) -> Vec<LogRecord> {
        self.sink.take()
    }

    fn f(&self) -> &Fmi2Functions {
        &self.lib.functions
    }

    /// `fmi2SetDebugLogging(on, categories)`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let owned: Result<Vec<CString>, String> =
            categories.iter().map(|c| c_string("category", c)).collect();
        let Ok(owned) = owned else {
            return Status::Error;
        };
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: ptrs holds owned.len() valid strings alive for the call.
        Status::from_raw(unsafe {
            (self.f().fmi2SetDebugLogging)(self.component, fb(on), ptrs.len(), ptrs.as_ptr())
        })
    }

    /// `fmi2SetupExperiment`; `None` means "not defined".
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        // SAFETY: plain values.
        Status::from_raw(unsafe {
            (self.f().fmi2SetupExperiment)(
                self.component,
                fb(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                fb(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2EnterInitializationMode)(self.component) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2ExitInitializationMode)(self.component) })
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint)`; t and h in s.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Status {
        // SAFETY: plain values.
        Status::from_raw(unsafe { (self.f().fmi2DoStep)(self.component, t, h, fb(no_set_prior)) })
    }

    /// `fmi2CancelStep`.
    pub fn cancel_step(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2CancelStep)(self.component) })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2Terminate)(self.component) })
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Status {
        // SAFETY: valid component.
        Status::from_raw(unsafe { (self.f().fmi2Reset)(self.component) })
    }

    /// `fmi2FreeInstance` now, returning the log records emitted up to and during the call
    /// (consumes the instance, so it cannot be used after being freed).
    pub fn free_instance(mut self) -> Vec<LogRecord> {
        self.free_component();
        self.sink.take()
    }

    /// Frees the component once.
    fn free_component(&mut self) {
        if !self.freed {
            self.freed = true;
            // SAFETY: valid component, freed exactly once.
            unsafe { (self.f().fmi2FreeInstance)(self.component) };
        }
    }

    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, Status> {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetReal)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetInteger` (also Enumerations).
    pub fn get_integer(&self, vrs: &[u32]) -> Result<Vec<i32>, Status> {
        let mut v = vec![0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetInteger)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetBoolean`; any non-zero `fmi2Boolean` is `true`.
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, Status> {
        let mut v: Vec<fmi2Boolean> = vec![0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetBoolean)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s)
            .check()
            .map(|_| v.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2GetString` (copied before returning).
    pub fn get_string(&self, vrs: &[u32]) -> Result<Vec<String>, Status> {
        let mut v: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetString)(self.component, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        Status::from_raw(s).check()?;
        // SAFETY: the FMU returned NULL or valid strings, valid until its next call.
        Ok(v.into_iter()
            .map(|p| unsafe { cstr_to_string(p) })
            .collect())
    }

    /// `fmi2SetReal`; `Status::Error` without calling the FMU when the lengths differ.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetReal)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetInteger` (also Enumerations); `Status::Error` when the lengths differ.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetInteger)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2SetBoolean`; `Status::Error` when the lengths differ.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        let raw: Vec<fmi2Boolean> = values.iter().map(|&b| fb(b)).collect();
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetBoolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        })
    }

    /// `fmi2SetString`; `Status::Error` when the lengths differ or a value contains NUL.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        let owned: Result<Vec<CString>, String> =
            values.iter().map(|v| c_string("string value", v)).collect();
        let Ok(owned) = owned else {
            return Status::Error;
        };
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays have vrs.len() elements, strings alive for the call.
        Status::from_raw(unsafe {
            (self.f().fmi2SetString)(self.component, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        })
    }

    /// `fmi2SetRealInputDerivatives`; `Status::Error` when the lengths differ.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        if vrs.len() != values.len() || vrs.len() != orders.len() {
            return Status::Error;
        }
        // SAFETY: all arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.f().fmi2SetRealInputDerivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        })
    }

    /// `fmi2GetRealOutputDerivatives`; `Err(Status::Error)` when the lengths differ.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
    ) -> Result<Vec<f64>, Status> {
        if vrs.len() != orders.len() {
            return Err(Status::Error);
        }
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: all arrays have vrs.len() elements.
        let s = unsafe {
            (self.f().fmi2GetRealOutputDerivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                v.as_mut_ptr(),
            )
        };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetDirectionalDerivative`; `Err(Status::Error)` when the known lengths differ.
    pub fn get_directional_derivative(
        &self,
        unknown: &[u32],
        known: &[u32],
        dv_known: &[f64],
    ) -> Result<Vec<f64>, Status> {
        if known.len() != dv_known.len() {
            return Err(Status::Error);
        }
        let mut v = vec![0.0; unknown.len()];
        // SAFETY: array lengths match the counts passed.
        let s = unsafe {
            (self.f().fmi2GetDirectionalDerivative)(
                self.component,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                dv_known.as_ptr(),
                v.as_mut_ptr(),
            )
        };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, Status> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: st is a valid out pointer initialised to NULL (new state).
        let s = unsafe { (self.f().fmi2GetFMUstate)(self.component, &mut st) };
        Status::from_raw(s).check().map(|_| FmuState(st))
    }

    /// `fmi2GetFMUstate` overwriting an existing state.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Status {
        // SAFETY: state.0 came from this FMU.
        Status::from_raw(unsafe { (self.f().fmi2GetFMUstate)(self.component, &mut state.0) })
    }

    /// `fmi2SetFMUstate`.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Status {
        // SAFETY: state.0 came from this FMU.
        Status::from_raw(unsafe { (self.f().fmi2SetFMUstate)(self.component, state.0) })
    }

    /// `fmi2FreeFMUstate` (consumes the state).
    pub fn free_fmu_state(&mut self, state: FmuState) -> Status {
        let mut p = state.0;
        // SAFETY: p came from this FMU and is freed once.
        Status::from_raw(unsafe { (self.f().fmi2FreeFMUstate)(self.component, &mut p) })
    }

    /// `fmi2SerializedFMUstateSize`, bytes.
    pub fn serialized_fmu_state_size(&self, state: &FmuState) -> Result<usize, Status> {
        let mut n: libc::size_t = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2SerializedFMUstateSize)(self.component, state.0, &mut n) };
        Status::from_raw(s).check().map(|_| n)
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`.
    pub fn serialize_fmu_state(&self, state: &FmuState) -> Result<Vec<u8>, Status> {
        let n = self.serialized_fmu_state_size(state)?;
        let mut buf = vec![0u8; n];
        // SAFETY: buf has n bytes.
        let s = unsafe {
            (self.f().fmi2SerializeFMUstate)(
                self.component,
                state.0,
                buf.as_mut_ptr() as *mut fmi2Byte,
                n,
            )
        };
        Status::from_raw(s).check().map(|_| buf)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Status> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: bytes has bytes.len() bytes; st is a valid out pointer.
        let s = unsafe {
            (self.f().fmi2DeSerializeFMUstate)(
                self.component,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut st,
            )
        };
        Status::from_raw(s).check().map(|_| FmuState(st))
    }

    /// `fmi2GetStatus`.
    pub fn get_status(&self, kind: StatusKind) -> Result<Status, Status> {
        let mut v: fmi2Status = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| Status::from_raw(v))
    }

    /// `fmi2GetRealStatus` (e.g. `LastSuccessfulTime`, s).
    pub fn get_real_status(&self, kind: StatusKind) -> Result<f64, Status> {
        let mut v = 0.0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetRealStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetIntegerStatus`.
    pub fn get_integer_status(&self, kind: StatusKind) -> Result<i32, Status> {
        let mut v = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetIntegerStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| v)
    }

    /// `fmi2GetBooleanStatus` (e.g. `Terminated`).
    pub fn get_boolean_status(&self, kind: StatusKind) -> Result<bool, Status> {
        let mut v: fmi2Boolean = 0;
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetBooleanStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check().map(|_| v != 0)
    }

    /// `fmi2GetStringStatus` (copied).
    pub fn get_string_status(&self, kind: StatusKind) -> Result<String, Status> {
        let mut v: fmi2String = std::ptr::null();
        // SAFETY: valid out pointer.
        let s = unsafe { (self.f().fmi2GetStringStatus)(self.component, kind.to_raw(), &mut v) };
        Status::from_raw(s).check()?;
        // SAFETY: NULL or a valid string.
        Ok(unsafe { cstr_to_string(v) })
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        self.free_component();
        // `callbacks` and `sink` drop after this, once the FMU no longer references them.
    }
}

#[cfg(test)]
mod importer_tests {
    use super::*;

    #[test]
    fn status_round_trips_through_raw() {
        for raw in -1..7 {
            assert_eq!(Status::from_raw(raw).to_raw(), raw);
        }
        assert!(Status::Warning.is_ok());
        assert_eq!(Status::Discard.check(), Err(Status::Discard));
    }

    #[test]
    fn render_message_handles_formats() {
        assert_eq!(
            render_message("%s", Some("hello 100%".into())),
            "hello 100%"
        );
        assert_eq!(render_message("plain", None), "plain");
        assert_eq!(render_message("50%% done", None), "50% done");
        assert_eq!(render_message("value %d", None), "value %d");
    }

    #[test]
    fn logger_records_into_sink() {
        let sink = LogSink::default();
        let name = CString::new("inst").unwrap();
        let cat = CString::new("logAll").unwrap();
        let fmt_s = CString::new("%s").unwrap();
        let msg = CString::new("a message").unwrap();
        // SAFETY: calling our own callback with valid strings and the sink as environment.
        unsafe {
            sink_logger(
                &sink as *const LogSink as *mut c_void,
                name.as_ptr(),
                1,
                cat.as_ptr(),
                fmt_s.as_ptr(),
                msg.as_ptr(),
            );
        }
        let recs = sink.take();
        assert_eq!(recs.len(), 1);
        assert_eq!(recs[0].message, "a message");
        assert_eq!(recs[0].status, Status::Warning);
        assert_eq!(recs[0].category, "logAll");
        assert!(sink.records().is_empty());
    }

    #[test]
    fn load_reports_missing_symbols() {
        // libm is an ELF shared object that exports no FMI function.
        let err = FmuLibrary::load(Path::new("libm.so.6"))
            .err()
            .unwrap_or_default();
        assert!(err.contains("fmi2DoStep"), "{err}");
    }
}
