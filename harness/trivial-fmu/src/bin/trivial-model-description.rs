//! Prints the Trivial test FMU's modelDescription.xml.
use fmi2_export::Model;

fn main() {
    print!("{}", trivial_fmu::Trivial::info().model_description());
}
