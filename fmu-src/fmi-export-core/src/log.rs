//! Logging through the environment's callback only, filtered by category.

use crate::vars::LOG_CATEGORIES;
use fmi2_abi::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use std::ffi::CString;
use std::os::raw::c_int;

/// The log category `logStatusError`.
pub const CAT_ERROR: usize = 0;
/// The log category `logStatusFatal`.
pub const CAT_FATAL: usize = 1;
/// The log category `logStatusWarning`.
pub const CAT_WARNING: usize = 2;
/// The log category `logEvents`.
pub const CAT_EVENTS: usize = 3;
/// The log category `logCalls`.
pub const CAT_CALLS: usize = 4;

/// Where a logger's lines go: the status, the category's name and the message.
pub type Sink = Box<dyn Fn(fmi2Status, &str, &str) + Send>;

/// The importer's logger for one instance, with the categories switched on.
pub struct Logger {
    sink: Option<Sink>,
    enabled: [bool; LOG_CATEGORIES.len()],
    /// Whether warnings pass with debug logging off (FMI 2.0); FMI 3.0 passes only errors.
    warnings_always: bool,
}

/// The environment pointer an FMI 2.0 logger is called with.
struct Env(fmi2ComponentEnvironment);

// SAFETY: the environment pointer is never dereferenced by the FMU; it is only handed back
// to the environment's own logger, which the standard requires to accept calls from the
// thread the instance is used on.
unsafe impl Send for Env {}

impl Env {
    fn get(&self) -> fmi2ComponentEnvironment {
        self.0
    }
}

/// A C string of `s` (interior NULs, which cannot cross a C string, replaced rather than
/// dropping the line).
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}

impl Logger {
    /// A logger for `instance_name` through an FMI 2.0 callback; `debug` switches on every
    /// category.
    pub fn new(
        callback: fmi2CallbackLogger,
        env: fmi2ComponentEnvironment,
        instance_name: &str,
        debug: bool,
    ) -> Self {
        let sink = callback.map(|cb| {
            let (env, name) = (Env(env), c_string(instance_name));
            Box::new(move |status: fmi2Status, category: &str, msg: &str| {
                let (cat, text) = (c_string(category), c_string(msg));
                // SAFETY: every pointer passed is a valid NUL-terminated string that
                // outlives the call; the message goes in as the argument of a "%s" format,
                // never as the format.
                unsafe {
                    cb(
                        env.get(),
                        name.as_ptr(),
                        status as c_int,
                        cat.as_ptr(),
                        c"%s".as_ptr(),
                        text.as_ptr(),
                    )
                }
            }) as Sink
        });
        Self::with_sink(sink, debug, true)
    }

    /// A logger whose messages (all categories, warnings included) are collected in the
    /// returned list: for tests of what a model logs.
    pub fn capturing() -> (Self, std::sync::Arc<std::sync::Mutex<Vec<String>>>) {
        let lines = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let to = std::sync::Arc::clone(&lines);
        let sink: Sink = Box::new(move |_, _, m: &str| {
            if let Ok(mut l) = to.lock() {
                l.push(m.to_string());
            }
        });
        (Logger::with_sink(Some(sink), false, true), lines)
    }

    /// A logger that writes through `sink` (another version's callback); `debug` switches
    /// on every category, and `warnings_always` lets warnings through without it.
    pub fn with_sink(sink: Option<Sink>, debug: bool, warnings_always: bool) -> Self {
        let mut l = Logger { sink, enabled: [false; LOG_CATEGORIES.len()], warnings_always };
        l.set_debug(debug);
        l
    }

    /// Switches the debug categories (events, calls). Status messages (errors, fatal
    /// errors, warnings) are passed on regardless; only a warning can be silenced, by name.
    pub fn set_debug(&mut self, on: bool) {
        for (i, e) in self.enabled.iter_mut().enumerate() {
            *e = on
                || i == CAT_ERROR
                || i == CAT_FATAL
                || (i == CAT_WARNING && self.warnings_always);
        }
    }

    /// Enables or disables named categories; `Err` names an unknown one.
    pub fn set_categories(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        let mut idx = Vec::with_capacity(names.len());
        for n in names {
            match LOG_CATEGORIES.iter().position(|c| c.name == n) {
                Some(i) => idx.push(i),
                None => return Err(format!("unknown log category \"{n}\"")),
            }
        }
        for i in idx {
            self.enabled[i] = on || i == CAT_ERROR || i == CAT_FATAL;
        }
        Ok(())
    }

    /// Whether a category is switched on.
    pub fn is_enabled(&self, category: usize) -> bool {
        self.enabled[category]
    }

    /// Logs a message in a category, if it is on and the importer gave a logger.
    pub fn log(&self, status: fmi2Status, category: usize, msg: &str) {
        if !self.enabled[category] {
            return;
        }
        if let Some(sink) = &self.sink {
            sink(status, LOG_CATEGORIES[category].name, msg);
        }
    }

    /// Logs an error.
    pub fn error(&self, msg: &str) {
        self.log(fmi2Status::fmi2Error, CAT_ERROR, msg);
    }
    /// Logs a fatal error.
    pub fn fatal(&self, msg: &str) {
        self.log(fmi2Status::fmi2Fatal, CAT_FATAL, msg);
    }
    /// Logs a warning.
    pub fn warning(&self, msg: &str) {
        self.log(fmi2Status::fmi2Warning, CAT_WARNING, msg);
    }
    /// Logs an event (with debug logging on).
    pub fn event(&self, msg: &str) {
        self.log(fmi2Status::fmi2OK, CAT_EVENTS, msg);
    }
    /// Logs a call (with debug logging on).
    pub fn call(&self, msg: &str) {
        if self.enabled[CAT_CALLS] {
            self.log(fmi2Status::fmi2OK, CAT_CALLS, msg);
        }
    }
}
