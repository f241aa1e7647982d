//! Prints the FinLqr modelDescription.xml (used by `cargo xtask fmus`).
use fmi2_export::Model;

fn main() {
    print!("{}", fin_lqr::FinLqr::info().model_description());
}
