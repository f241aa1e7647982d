//! Prints the PdFin template's modelDescription.xml.
use fmi2_export::Model;

fn main() {
    let info = pd_fin::PdFin::info();
    // `--documentation`: the FMU's documentation/index.html instead.
    if std::env::args().any(|a| a == "--documentation") {
        print!("{}", info.documentation());
    } else {
        print!("{}", info.model_description());
    }
}
