//! The master: loads FMU archives (untrusted input), reads their model descriptions,
//! calls their binaries through the FMI 2.0 C ABI, and runs systems of FMUs with
//! fixed-step Jacobi or Gauss–Seidel co-simulation. `rampsim` is its command line.
//!
//! As a run flows: a [`spec::SystemSpec`] (from a TOML system file, or built for one FMU)
//! → [`plan::Plan::new`] checks it against the model descriptions → an
//! [`execution::Simulation`] instantiates and steps it, owning the clock → its
//! [`observer::Observer`]s (CSV, in-memory series, progress bar) receive the samples.

pub mod archive;
pub mod csv;
pub mod error;
pub mod execution;
pub mod fmi;
pub mod fmi3;
pub mod fmu;
pub mod interrupt;
pub mod md;
pub mod md3;
pub mod observer;
pub mod osp;
pub mod plan;
pub mod spec;
pub mod ssp;
pub mod study;
pub mod system;

pub use error::{Error, Result};
pub use fmu::Fmu;
