//! What an FMU logs, for both FMI versions: an error's message is kept for the error of the
//! call that fails (once); other messages are echoed to stderr with the instance's name.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

/// Where one instance's log messages go.
pub struct LogContext {
    /// The instance's name, which prefixes every echoed message.
    pub instance: String,
    /// Echo messages with status OK (debug output) to stderr.
    pub echo_info: bool,
    /// The text of the messages logged with status Error or Fatal since the last call
    /// ended, for the error of the failing call.
    last_error: Mutex<String>,
    /// Set when `last_error` holds a message: the calls read the lock only then.
    logged: AtomicBool,
}

impl LogContext {
    /// An empty log for the instance `instance`.
    pub fn new(instance: &str, echo_info: bool) -> Self {
        LogContext {
            instance: instance.to_string(),
            echo_info,
            last_error: Mutex::new(String::new()),
            logged: AtomicBool::new(false),
        }
    }

    /// One message from the FMU: kept when `error` (status Error or Fatal), echoed when
    /// its status `status` is not OK or when info is echoed.
    pub fn message(&self, error: bool, ok: bool, status: &str, category: &str, message: &str) {
        if error {
            if let Ok(mut l) = self.last_error.lock() {
                if !l.is_empty() {
                    l.push_str("; ");
                }
                l.push_str(message);
                self.logged.store(true, Ordering::Relaxed);
            }
        } else if !ok || self.echo_info {
            eprintln!("[{}] {status} {category}: {message}", self.instance);
        }
    }

    /// The errors logged since the last call ended, taken (the lock only when there are
    /// some: every get, set and step comes here).
    pub fn take(&self) -> String {
        if self.logged.swap(false, Ordering::Relaxed) {
            self.last_error.lock().map(|mut s| std::mem::take(&mut *s)).unwrap_or_default()
        } else {
            String::new()
        }
    }

    /// The end of a call that returned a status: `Ok` (with the errors it logged echoed,
    /// since nothing else reports them) unless `failed`, else the error naming the
    /// instance, the function, its status and the time.
    pub fn ended(
        &self,
        function: &'static str,
        failed: bool,
        status: &'static str,
        time: f64,
    ) -> Result<()> {
        let logged = self.take();
        if failed {
            return Err(Error::Fmi {
                instance: self.instance.clone(),
                function,
                status,
                time,
                message: logged,
            });
        }
        if !logged.is_empty() {
            eprintln!("[{}] {function}: {logged}", self.instance);
        }
        Ok(())
    }

    /// The end of an instantiation: a NULL instance is an error with what it logged.
    pub fn instantiated(&self, function: &'static str, null: bool) -> Result<()> {
        self.ended(function, null, "NULL", 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::LogContext;
    use crate::error::Error;

    #[test]
    fn an_error_logged_goes_into_the_failing_call_once() {
        let log = LogContext::new("plant", false);
        log.message(true, false, "fmi2Error", "logError", "wave.amplitude is NaN");
        log.message(true, false, "fmi2Error", "logError", "refused");
        match log.ended("fmi2SetReal", true, "fmi2Error", 1.5) {
            Err(Error::Fmi { instance, function, status, time, message }) => {
                assert_eq!(
                    (instance.as_str(), function, status, time),
                    ("plant", "fmi2SetReal", "fmi2Error", 1.5)
                );
                assert_eq!(message, "wave.amplitude is NaN; refused");
            }
            other => panic!("{other:?}"),
        }
        // Taken once: the next call starts clean.
        assert!(log.ended("fmi2DoStep", false, "fmi2OK", 1.5).is_ok());
        assert_eq!(log.take(), "");
    }

    #[test]
    fn a_null_instance_names_the_function_and_what_was_logged() {
        let log = LogContext::new("ctrl", false);
        log.message(true, false, "fmi3Error", "error", "token mismatch");
        let e = log.instantiated("fmi3InstantiateCoSimulation", true).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("fmi3InstantiateCoSimulation"), "{text}");
        assert!(text.contains("token mismatch"), "{text}");
        assert!(log.instantiated("fmi3InstantiateCoSimulation", false).is_ok());
    }
}
