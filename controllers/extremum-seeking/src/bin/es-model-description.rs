//! Prints the ExtremumSeeking modelDescription.xml (used by `cargo xtask fmus`).
use fmi2_export::Model;

fn main() {
    print!("{}", extremum_seeking::ExtremumSeeking::info().model_description());
}
