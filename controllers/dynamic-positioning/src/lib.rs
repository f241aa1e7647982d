//! The DynamicPositioning FMU: [`design`] holds the wave filter and the per-axis PID and
//! designs them from a closed-loop bandwidth, [`fmu`] puts the law behind FMI.

pub mod design;
pub mod fmu;

pub use fmu::DynamicPositioning;

fmi2_export::export_fmu!(crate::fmu::DynamicPositioning);
// The same model behind the FMI 3.0 entry points (the FMI 3.0 archive holds this binary too).
fmi3_export::export_fmu3!(crate::fmu::DynamicPositioning);
