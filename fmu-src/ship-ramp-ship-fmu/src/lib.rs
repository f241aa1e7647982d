//! The ShipRampShip FMU's exported C functions.
use ship_ramp_ship::ShipRampShip;

fmi2_export::export_fmu!(ShipRampShip);
