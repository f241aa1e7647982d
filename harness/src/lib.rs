//! The master: loads FMU archives (untrusted input), reads their model descriptions,
//! calls their binaries through the FMI 2.0 C ABI, and runs systems of FMUs with
//! fixed-step Jacobi or Gauss–Seidel co-simulation. `rampsim` is its command line.

pub mod archive;
pub mod csv;
pub mod error;
pub mod fmi;
pub mod fmu;
pub mod master;
pub mod md;
pub mod system;

pub use error::{Error, Result};
pub use fmu::Fmu;
