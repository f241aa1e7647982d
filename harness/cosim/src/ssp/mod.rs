//! SSP 1.0 (the Modelica Association's System Structure and Parameterization): a system
//! as `SystemStructure.ssd` with its FMUs and `.ssv` parameter sets, alone or packed in a
//! `.ssp` archive. Reading gives the same [`SystemSpec`] a TOML system file gives;
//! writing packs a system with its FMUs into an archive that libcosim and rampsim run.
//!
//! Supported: FMU components (Co-Simulation) in a system and in systems nested in it
//! (flattened: a component `c` of a nested system `s` becomes the instance `s/c`),
//! connections between components and through systems' own connectors with optional
//! linear transformations (composed along the way), parameter bindings (inline or from
//! `.ssv` files; on components and on systems, where a name is one of the system's
//! connectors or `element.connector`) of Real, Integer, Boolean, String and Enumeration
//! values, parameter mappings (inline or `.ssm`, with linear transformations), the
//! default experiment, and the OSP fixed-step annotation for the step size. Anything else
//! (signal dictionaries, binding prefixes, other transformations) is an error that names
//! the element and its line.
//!
//! The reader (`read`) and the writer (`write`) are modules of their own; the XML helpers
//! they share with the OSP format are in `crate::xml`.

use crate::spec::SystemSpec;
use fmi_import::archive::TempDir;
use std::path::PathBuf;

mod params;
mod read;
#[cfg(test)]
mod tests;
mod write;

pub use crate::xml::{esc, num};
pub use read::{read_archive, read_ssd, resolve_file_value};
pub use write::{
    pack_files, resource_name, ssd_text, start_element, typed_value, write_archive, Described,
};

/// The XML namespace of SSP 1.0 system structure descriptions (`.ssd`).
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// The XML namespace of SSP 1.0's common elements (annotations, linear transformations, connector types).
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// The XML namespace of SSP 1.0 parameter values (`.ssv`).
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// The XML namespace of SSP 1.0 parameter mappings (`.ssm`).
pub const NS_SSM: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping";
/// The XML namespace of the Open Simulation Platform's SSP annotations (the fixed-step algorithm's step size).
pub const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// The annotation type rampsim reads and writes: the recorded variables and the data
/// exchange, which the SSP standard leaves to tools.
pub const RAMPSIM_ANNOTATION: &str = "org.rampcraft.rampsim";
/// The XML namespace of the elements inside rampsim's annotation (`rampsim:Run`).
pub const NS_RAMPSIM: &str = "https://github.com/rampcraft/rampsim/ssp-annotation";
/// A system read from a file: the FMU of each instance (indexed by its `fmu`), the
/// system, and the folder an archive was unpacked into (kept while the system is used).
pub struct Loaded {
    /// The FMU files the instances use, each listed once.
    pub fmus: Vec<PathBuf>,
    /// The system as the file describes it.
    pub spec: SystemSpec,
    /// The experiment's step and stop time, if the file gives them (a caller's own
    /// values override them).
    pub step: Option<f64>,
    /// The experiment's stop time \[s\], if the file gives one.
    pub stop: Option<f64>,
    /// The temporary folder a `.ssp` archive was unpacked into, removed when this is dropped; `None` for a plain file.
    pub dir: Option<TempDir>,
    /// The folder the file's relative paths resolve against (the file's own; in an
    /// archive, the archive's root, which they may not leave).
    pub base: PathBuf,
    /// The connectors an SSP file declares for its components, checked against the FMUs'
    /// variables when they are loaded.
    pub connectors: Vec<DeclaredConnector>,
    /// What the file does that its standard allows but a user may not mean (a later
    /// binding overriding an earlier one, a name that matches nothing), for the caller to
    /// show.
    pub warnings: Vec<String>,
    /// Whether start values that name no variable of their FMU are dropped with a warning
    /// when the FMUs are loaded (SSP ignores parameter-set names that match nothing)
    /// rather than refused.
    pub ignore_unknown_starts: bool,
    /// An OSP file's variable-group connections, made connections when the FMUs (whose
    /// model names find their OspModelDescription files) are loaded.
    pub group_connections: Vec<crate::osp_groups::GroupConnection>,
}

/// A component's connector as an SSP file declares it.
#[derive(Debug, Clone)]
pub struct DeclaredConnector {
    /// The instance it belongs to (a nested system's component as `system/component`).
    pub instance: String,
    /// The connector's name, which names a variable of the FMU.
    pub name: String,
    /// `input`, `output`, `parameter`, `calculatedParameter`, ...
    pub kind: String,
    /// The type element: `Real`, `Integer`, `Boolean`, `String`, `Enumeration` (or empty).
    pub ty: String,
    /// Where it is declared ("FILE, line N"), for messages.
    pub at: String,
}

/// The index of an FMU in a system's list, adding it the first time.
pub(crate) fn fmu_index(fmus: &mut Vec<PathBuf>, source: PathBuf) -> usize {
    match fmus.iter().position(|f| *f == source) {
        Some(i) => i,
        None => {
            fmus.push(source);
            fmus.len() - 1
        }
    }
}

/// The separator of nested system names in flattened instance names ("sub/comp"): a dot
/// would be read as the start of a variable name.
pub const NESTED: char = '/';
