//! The co-simulation's error type: an FMU's own errors (from `fmi-import`) and those of
//! systems, tables and runs; every variant names what failed and where.

/// What went wrong in a system or a run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An FMU's archive, model description, binary or call.
    #[error(transparent)]
    Import(#[from] fmi_import::Error),
    /// A system that does not check out against its FMUs, or a file that describes one.
    #[error("{0}")]
    System(String),
    /// A CSV table (an input file, a sweep's results).
    #[error("{0}")]
    Csv(String),
    /// Reading or writing a file.
    #[error("{what}: {source}")]
    Io {
        /// What was being read or written.
        what: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An FMU gave a NaN or infinite output.
    #[error(
        "instance \"{instance}\": {variable} is {value} at t = {time}: a co-simulation exchanges finite numbers only (rampsim --allow-nonfinite \
        records it and goes on)"
    )]
    NonFinite {
        /// The instance that gave it.
        instance: String,
        /// The variable's name within the instance.
        variable: String,
        /// The value read (NaN or ±infinity).
        value: f64,
        /// The simulation time it was read at \[s\].
        time: f64,
    },
    /// A signal asked the run to stop.
    #[error("interrupted at t = {time} after {steps} steps")]
    Interrupted {
        /// The simulation time the run had reached \[s\].
        time: f64,
        /// The steps it had completed.
        steps: u64,
    },
}

/// A result with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// An I/O error with what was being done, for `map_err`.
pub fn io(what: impl Into<String>) -> impl FnOnce(std::io::Error) -> Error {
    let what = what.into();
    move |source| Error::Io { what, source }
}
