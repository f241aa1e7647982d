//! Prints the DynamicPositioning modelDescription.xml (with `--fmi3`, its FMI 3.0 one;
//! with `--documentation`, its documentation/index.html; used by `cargo xtask fmus`).
use fmi2_export::Model;

fn main() {
    fmi3_export::print_description(dynamic_positioning::DynamicPositioning::info());
}
