//! A logger of our own for raw `fmi2Instantiate` calls (NULL or empty names, wrong GUIDs,
//! NULL componentEnvironment as fmpy passes it). Same ABI assumption as the importer (x86_64
//! System V: the `%s` argument arrives where a sixth pointer argument would).

use std::ffi::{CStr, c_char, c_void};
use std::sync::Mutex;

use super::importer::{
    LogRecord, Status, fmi2CallbackFunctions, fmi2ComponentEnvironment, fmi2Status,
};

/// Records of one capture (passed as `componentEnvironment`).
#[derive(Debug, Default)]
pub struct Capture {
    records: Mutex<Vec<LogRecord>>,
}

/// Records of logger calls that came with a NULL `componentEnvironment`.
static NULL_ENV: Mutex<Vec<LogRecord>> = Mutex::new(Vec::new());

impl Capture {
    /// Removes and returns the records so far.
    pub fn take(&self) -> Vec<LogRecord> {
        match self.records.lock() {
            Ok(mut g) => std::mem::take(&mut *g),
            Err(p) => std::mem::take(&mut *p.into_inner()),
        }
    }

    fn push(&self, rec: LogRecord) {
        match self.records.lock() {
            Ok(mut g) => g.push(rec),
            Err(p) => p.into_inner().push(rec),
        }
    }

    /// Callbacks (calloc/free, no stepFinished) whose logger records into `self`.
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        callbacks_with_env(self as *const Capture as *mut c_void)
    }
}

/// Callbacks whose logger records into `env` (a `Capture`) or, for NULL, the NULL-env list.
pub fn callbacks_with_env(env: fmi2ComponentEnvironment) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(capture_logger),
        allocateMemory: Some(calloc_cb),
        freeMemory: Some(free_cb),
        stepFinished: None,
        componentEnvironment: env,
    }
}

/// Removes and returns the records of NULL-environment logger calls from instance `name`.
pub fn take_null_env(name: &str) -> Vec<LogRecord> {
    let mut g = match NULL_ENV.lock() {
        Ok(g) => g,
        Err(p) => p.into_inner(),
    };
    let (mine, rest): (Vec<LogRecord>, Vec<LogRecord>) =
        g.drain(..).partition(|r| r.instance == name);
    *g = rest;
    mine
}

/// # Safety
/// `p` is NULL or a NUL-terminated string.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: guaranteed by the caller.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

unsafe extern "C" fn capture_logger(
    env: fmi2ComponentEnvironment,
    instance: *const c_char,
    status: fmi2Status,
    category: *const c_char,
    format: *const c_char,
    arg0: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the FMU passes NUL-terminated strings or NULL.
        let (instance, category, format) =
            unsafe { (text(instance), text(category), text(format)) };
        let message = if format == "%s" {
            // SAFETY: with "%s" the first variadic argument is a C string.
            unsafe { text(arg0) }
        } else {
            format.replace("%%", "%")
        };
        let rec = LogRecord {
            instance,
            status: Status::from_raw(status),
            category,
            message,
            format,
        };
        if env.is_null() {
            match NULL_ENV.lock() {
                Ok(mut g) => g.push(rec),
                Err(p) => p.into_inner().push(rec),
            }
        } else {
            // SAFETY: env is a `Capture` that outlives the instance (see the callers).
            unsafe { &*(env as *const Capture) }.push(rec);
        }
    });
}

unsafe extern "C" fn calloc_cb(n: libc::size_t, size: libc::size_t) -> *mut c_void {
    // SAFETY: calloc accepts any sizes.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn free_cb(p: *mut c_void) {
    // SAFETY: the FMU frees what calloc_cb returned, or NULL.
    unsafe { libc::free(p) }
}
