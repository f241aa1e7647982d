//! The harness's error type: every variant names what failed and where.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{path}: {msg}")]
    Archive { path: PathBuf, msg: String },
    #[error("modelDescription.xml{}: {msg}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    ModelDescription { line: Option<usize>, msg: String },
    #[error("{0}")]
    Library(String),
    #[error("instance \"{instance}\": {function} returned {status} at t = {time}{}", if message.is_empty() { String::new() } else { format!(": {message}") })]
    Fmi { instance: String, function: &'static str, status: &'static str, time: f64, message: String },
    #[error("{0}")]
    System(String),
    #[error("{0}")]
    Csv(String),
    #[error("{what}: {source}")]
    Io { what: String, source: std::io::Error },
    #[error("instance \"{instance}\": {variable} is {value} at t = {time}: a co-simulation exchanges finite numbers only (rampsim --allow-nonfinite records it and goes on)")]
    NonFinite { instance: String, variable: String, value: f64, time: f64 },
    #[error("interrupted at t = {time} after {steps} steps")]
    Interrupted { time: f64, steps: u64 },
}

pub type Result<T> = std::result::Result<T, Error>;

pub fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
    let what = what.into();
    move |source| Error::Io { what, source }
}
