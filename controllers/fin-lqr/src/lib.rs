//! The FinLqr FMU: [`riccati`] solves the CARE, [`design`] builds the fin LQR from the
//! control plant model, [`fmu`] puts it behind FMI.

pub mod design;
pub mod fmu;
pub mod riccati;

pub use fmu::FinLqr;

fmi2_export::export_fmu!(crate::fmu::FinLqr);
