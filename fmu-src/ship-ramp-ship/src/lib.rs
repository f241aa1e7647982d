//! The ship–ramp–ship plant of docs/model.md: half-cylinder hulls in waves joined by a ramp,
//! as plain physics modules, the control plant model for the fin LQR, and the
//! `ShipRampShip` FMU model (exported by the `ship-ramp-ship-fmu` crate).

pub mod control_model;
pub mod fmu;
pub mod hull;
pub mod hydro;
pub mod joints;
pub mod loads;
pub mod pair;
pub mod plant;
pub mod ramp;
pub mod trig;
pub mod vessel_vars;
pub mod waves;

pub use fmu::ShipRampShip;
