//! The errors of importing and calling an FMU: every variant names what failed and where.

use std::path::PathBuf;

/// What went wrong with an FMU: its archive, its model description, its binary or a call.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The archive (an `.fmu` or `.ssp`) cannot be used.
    #[error("{path}: {msg}")]
    Archive {
        /// The archive's path as given.
        path: PathBuf,
        /// What is wrong with it.
        msg: String,
    },
    /// modelDescription.xml is malformed or not what this importer reads.
    #[error("modelDescription.xml{}: {msg}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    ModelDescription {
        /// The line of the XML the problem is on, when the parser knows it.
        line: Option<usize>,
        /// What is wrong.
        msg: String,
    },
    /// The binary cannot be loaded, lacks a function, or a value cannot be passed to it.
    #[error("{0}")]
    Library(String),
    /// An FMI call returned an error status (or NULL).
    #[error("instance \"{instance}\": {function} returned {status} at t = \
        {time}{}", if message.is_empty() { String::new() } else { format!(": {message}") })]
    Fmi {
        /// The name of the instance that was called.
        instance: String,
        /// The FMI function that failed, e.g. `fmi2DoStep`.
        function: &'static str,
        /// The status it returned (`fmi2Error`, `fmi3Fatal`, …), or `NULL` for a failed instantiation.
        status: &'static str,
        /// The instance's simulation time when the call failed \[s\].
        time: f64,
        /// The last error message the FMU logged, empty when it logged none.
        message: String,
    },
    /// Reading or writing a file.
    #[error("{what}: {source}")]
    Io {
        /// What was being read or written.
        what: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// A signal asked to stop while an archive was unpacked.
    #[error("interrupted while unpacking {0}")]
    Interrupted(PathBuf),
}

impl From<fmi_schema::Error> for Error {
    fn from(e: fmi_schema::Error) -> Self {
        Error::ModelDescription { line: e.line, msg: e.msg }
    }
}

/// A result with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// An I/O error with what was being done, for `map_err`.
pub fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
    let what = what.into();
    move |source| Error::Io { what, source }
}
