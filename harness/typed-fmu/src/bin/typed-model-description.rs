//! Prints the Typed test FMU's modelDescription.xml.
use fmi2_export::Model;

fn main() {
    print!("{}", typed_fmu::Typed::info().model_description());
}
