//! The instance's logger: a copy of the master's callback, the instance name, and the log
//! categories enabled by fmi2SetDebugLogging.

use crate::types::{Status, fmi2CallbackLogger, fmi2ComponentEnvironment};
use model_description::table::LogCategory;
use std::ffi::CString;

/// Category of error messages (always logged).
pub const LOG_ERROR: &str = "logStatusError";
/// Category of warnings.
pub const LOG_WARNING: &str = "logStatusWarning";
/// Category of discards.
pub const LOG_DISCARD: &str = "logStatusDiscard";
/// Category of events (initialisation, contact, state changes).
pub const LOG_EVENTS: &str = "logEvents";
/// Category of FMI call traces.
pub const LOG_CALLS: &str = "logCalls";
/// Category that enables every other category.
pub const LOG_ALL: &str = "logAll";

/// Sends messages to the master's logger callback.
#[derive(Debug)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    /// The model's log categories (those of its model description), in order.
    categories: &'static [LogCategory],
    enabled: Vec<bool>,
    /// Whether any category is enabled (every FMI call asks [`Logger::is_enabled`]; with none,
    /// the usual case, no name is looked up).
    any_enabled: bool,
}

// The environment pointer is the master's, passed back unchanged; the instance may be moved to
// and used from another thread by the master (never concurrently), as FMI allows.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger for `instance_name` of a model with the log categories `categories`, every
    /// category on or off.
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        categories: &'static [LogCategory],
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            instance_name,
            categories,
            enabled: vec![logging_on; categories.len()],
            any_enabled: logging_on && !categories.is_empty(),
        }
    }

    /// The instance name, as given to fmi2Instantiate.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// Sets every category on or off.
    pub fn set_all(&mut self, on: bool) {
        self.enabled.iter_mut().for_each(|e| *e = on);
        self.any_enabled = self.enabled.contains(&true);
    }

    /// Sets one category on or off; an unknown name is an error naming it.
    pub fn set_category(&mut self, name: &str, on: bool) -> Result<(), String> {
        let i = self.category_index(name).ok_or_else(|| {
            let names: Vec<&str> = self.categories.iter().map(|c| c.name).collect();
            format!(
                "unknown log category '{name}' (declared: {})",
                names.join(", ")
            )
        })?;
        if name == LOG_ALL {
            self.set_all(on);
        } else {
            self.enabled[i] = on;
            self.any_enabled = self.enabled.contains(&true);
        }
        Ok(())
    }

    /// True if `category` is enabled (errors are always enabled).
    pub fn is_enabled(&self, category: &str) -> bool {
        category == LOG_ERROR
            || (self.any_enabled
                && self
                    .category_index(category)
                    .map(|i| self.enabled[i])
                    .unwrap_or(false))
    }

    /// Logs `message` under `category` with `status`, if the category is enabled.
    /// Messages with status fmi2Discard or worse are always delivered: they say why a call
    /// failed, and a master that did not enable logging still needs to know.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        if status < Status::Discard && !self.is_enabled(category) {
            return;
        }
        let Some(cb) = self.callback else { return };
        let msg = c_string_lossy(message);
        let cat = c_string_lossy(category);
        // SAFETY: the callback was supplied by the master for this purpose; the format is "%s"
        // with one NUL-terminated string argument, so no '%' in the message is interpreted.
        unsafe {
            cb(
                self.environment,
                self.instance_name.as_ptr(),
                status as i32,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }

    /// Logs an error (always delivered).
    pub fn error(&self, message: &str) {
        self.log(Status::Error, LOG_ERROR, message);
    }

    fn category_index(&self, name: &str) -> Option<usize> {
        self.categories.iter().position(|c| c.name == name)
    }
}

/// A C string of `s` with interior NULs replaced.
pub fn c_string_lossy(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}
