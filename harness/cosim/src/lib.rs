//! Fixed-step co-simulation of FMUs (FMI 2.0 and 3.0, imported with `fmi-import`): the
//! system model, its formats (TOML system files, SSP, OSP) and the run.
//!
//! As a run flows: a [`spec::SystemSpec`] (from a TOML system file, an SSP or OSP system
//! structure, or built for one FMU) → [`plan::Plan::new`] checks it against the model
//! descriptions → an [`execution::Simulation`] instantiates and steps it with Jacobi or
//! Gauss–Seidel data exchange, owning the clock → its [`observer::Observer`]s (CSV,
//! in-memory series, progress) receive the samples.

#![warn(missing_docs)]

pub mod csv;
pub mod error;
pub mod execution;
mod loops;
pub mod observer;
pub mod osp;
pub mod osp_groups;
pub mod plan;
pub mod scenario;
pub mod spec;
pub mod ssp;
pub mod system;
pub mod units;
mod xml;

pub use error::{Error, Result};
pub use fmi_import::{interrupt, Fmu};
