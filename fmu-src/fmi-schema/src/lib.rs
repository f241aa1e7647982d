//! FMI model descriptions (`modelDescription.xml`) as Rust types, one per version, each
//! read and written by the same code: [`fmi2`] for FMI 2.0 (re-exported at the crate's
//! root, where the exporter and the importer have always found it) and [`fmi3`] for FMI
//! 3.0. The exporters fill a description from their variable table and write it; the
//! importer reads an FMU's description into the type of its version. A file written here
//! reads back to the value it was written from and writes back to the same bytes.
//!
//! Reading parses the text once (with `roxmltree`) and walks the tree; every error names
//! the line and, where there is one, the variable.
#![warn(missing_docs)]

mod enums;
pub mod fmi1;
pub mod fmi2;
pub mod fmi3;

pub use enums::{Causality, Causality3, Element3, Initial, VarType, Variability};
pub use fmi2::*;

/// A model description that cannot be read: the line (when known) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// The 1-based line of the element at fault.
    pub line: Option<usize>,
    /// What is wrong, naming the variable or attribute.
    pub msg: String,
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "modelDescription.xml, line {l}: {}", self.msg),
            None => write!(f, "modelDescription.xml: {}", self.msg),
        }
    }
}

impl std::error::Error for Error {}

/// A result with [`Error`].
pub type Result<T> = std::result::Result<T, Error>;
