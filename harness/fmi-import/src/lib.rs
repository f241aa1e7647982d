//! FMU import: an FMU archive unpacked with limits (untrusted input), its model
//! description read (FMI 1.0, 2.0 and 3.0 into one type), its binary checked and loaded,
//! and instances called through the C ABI behind one [`fmi::Slave`] interface whatever
//! their FMI version. Every status becomes a `Result` naming the instance, the function
//! and the time.

#![warn(missing_docs)]

pub mod archive;
#[cfg(cvode)]
mod cvode;
pub mod error;
pub mod files;
pub mod fmi;
pub mod fmi1;
pub mod fmi3;
pub mod fmu;
pub mod interrupt;
pub mod log;
pub mod md;
pub mod md3;
pub mod me;
pub mod remote;

pub use error::{Error, Result};
pub use fmu::Fmu;
