//! Prints the ShipRampShip modelDescription.xml (used by `cargo xtask fmus`).
use fmi2_export::Model;

fn main() {
    print!("{}", ship_ramp_ship::ShipRampShip::info().model_description());
}
