//! Prints the ShipRampShip modelDescription.xml (or, with `--documentation`, its documentation/index.html; used by `cargo xtask fmus`).
use fmi2_export::Model;

fn main() {
    let info = ship_ramp_ship::ShipRampShip::info();
    // `--documentation`: the FMU's documentation/index.html instead.
    if std::env::args().any(|a| a == "--documentation") {
        print!("{}", info.documentation());
    } else {
        print!("{}", info.model_description());
    }
}
