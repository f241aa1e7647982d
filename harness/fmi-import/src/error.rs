//! The errors of importing and calling an FMU: every variant names what failed and where.

use std::path::PathBuf;

/// What went wrong with an FMU: its archive, its model description, its binary or a call.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The archive (an `.fmu` or `.ssp`) cannot be used.
    #[error("{path}: {msg}")]
    Archive { path: PathBuf, msg: String },
    /// modelDescription.xml is malformed or not what this importer reads.
    #[error("modelDescription.xml{}: {msg}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    ModelDescription { line: Option<usize>, msg: String },
    /// The binary cannot be loaded, lacks a function, or a value cannot be passed to it.
    #[error("{0}")]
    Library(String),
    /// An FMI call returned an error status (or NULL).
    #[error("instance \"{instance}\": {function} returned {status} at t = {time}{}", if message.is_empty() { String::new() } else { format!(": {message}") })]
    Fmi { instance: String, function: &'static str, status: &'static str, time: f64, message: String },
    /// Reading or writing a file.
    #[error("{what}: {source}")]
    Io { what: String, source: std::io::Error },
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
