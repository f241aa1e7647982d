//! An FMU: its unpacked archive, its model description and its loaded binary.

use crate::archive::{extract, file_uri, TempDir, DEFAULT_MAX_UNPACKED};
use crate::error::{io, Error, Result};
use crate::fmi::{Instance, Library, Slave};
use crate::fmi1::{Instance1, Library1};
use crate::fmi3::{Instance3, Library3, TypeMap};
use crate::md::ModelDescription;
use std::path::{Path, PathBuf};

/// The platform folder this master loads FMI 2.0 binaries from.
pub const PLATFORM: &str = "linux64";
/// The platform folder of FMI 3.0 binaries (a platform tuple).
pub const PLATFORM3: &str = "x86_64-linux";

/// Which interface of an FMU an instance uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation: the FMU steps itself.
    CoSimulation,
    /// Model Exchange (FMI 2.0): rampsim integrates the FMU's equations with this solver.
    ModelExchange(crate::me::Solver),
}

/// The loaded binary of an FMU, by FMI version.
pub enum Binary {
    /// An FMI 1.0 Co-Simulation binary.
    Fmi1(Library1),
    /// An FMI 2.0 binary.
    Fmi2(Library),
    /// With the exact type of each variable, by value reference.
    Fmi3(Library3, TypeMap),
}

impl Binary {
    /// The version the binary reports (fmi2GetVersion, fmi3GetVersion).
    pub fn version(&self) -> String {
        match self {
            Binary::Fmi1(l) => l.version(),
            Binary::Fmi2(l) => l.version(),
            Binary::Fmi3(l, _) => l.version(),
        }
    }
}

/// An FMU ready to instantiate: its archive unpacked into a temporary folder (removed when it is dropped), its model description and binary.
pub struct Fmu {
    /// The `.fmu` archive it was loaded from.
    pub path: PathBuf,
    /// Its model description (FMI 1.0, 2.0 or 3.0, read into one type).
    pub md: ModelDescription,
    /// Its loaded binary for this platform.
    pub lib: Binary,
    dir: TempDir,
}

/// What an archive's binaries/ folder holds, for the message when this platform's binary
/// is missing: only platform folders that hold a shared library count.
fn binaries_held(root: &Path) -> String {
    let is_lib = |p: &Path| {
        p.is_file() && p.extension().is_some_and(|e| e == "so" || e == "dll" || e == "dylib")
    };
    let Ok(rd) = std::fs::read_dir(root.join("binaries")) else {
        return "the archive has no binaries folder".into();
    };
    let mut with_libs = Vec::new();
    let mut empty = Vec::new();
    for e in rd.filter_map(|e| e.ok()) {
        let name = e.file_name().to_string_lossy().into_owned();
        let has = std::fs::read_dir(e.path())
            .map(|d| d.filter_map(|f| f.ok()).any(|f| is_lib(&f.path())))
            .unwrap_or(false);
        if has {
            with_libs.push(name);
        } else {
            empty.push(name);
        }
    }
    with_libs.sort();
    empty.sort();
    let empty = if empty.is_empty() {
        String::new()
    } else {
        format!(" (binaries/{} hold no library)", empty.join("/, binaries/") + "/")
    };
    if with_libs.is_empty() {
        format!("the archive has no library for any platform{empty}")
    } else {
        format!("the archive has libraries for: {}{empty}", with_libs.join(", "))
    }
}

impl Fmu {
    /// Loads the FMU at `path` with the default cap on its unpacked size (1 GiB).
    pub fn load(path: &Path) -> Result<Self> {
        Self::load_with_limit(path, DEFAULT_MAX_UNPACKED)
    }

    /// Unpacks the FMU at `path` (at most `max_unpacked` bytes), reads its model description and loads this platform's binary.
    pub fn load_with_limit(path: &Path, max_unpacked: u64) -> Result<Self> {
        let dir = extract(path, max_unpacked)?;
        let md_path = dir.path().join("modelDescription.xml");
        if !md_path.exists() {
            return Err(Error::Archive {
                path: path.to_path_buf(),
                msg: "the archive has no modelDescription.xml at its root".into(),
            });
        }
        let text = crate::archive::read_text(
            &md_path,
            crate::archive::MAX_DESCRIPTION,
            "modelDescription.xml",
        )
        .map_err(io("reading modelDescription.xml"))?;
        let (md, types) = crate::md::parse_any(&text)?;
        let id = md.model_identifier()?.to_string();
        let platform = if types.is_some() { PLATFORM3 } else { PLATFORM };
        let bin = dir.path().join("binaries").join(platform).join(format!("{id}.so"));
        if !bin.exists() {
            return Err(Error::Archive {
                path: path.to_path_buf(),
                msg: format!(
                    "no binary for this platform: looked for binaries/{platform}/{id}.so; {}",
                    binaries_held(dir.path())
                ),
            });
        }
        let lib = match types {
            None if md.fmi_version.trim().starts_with('1') => {
                Binary::Fmi1(Library1::load(&bin, &id)?)
            }
            None => Binary::Fmi2(Library::load(&bin)?),
            Some(t) => Binary::Fmi3(Library3::load(&bin)?, t),
        };
        Ok(Fmu { path: path.to_path_buf(), md, lib, dir })
    }

    /// The folder the archive is unpacked in.
    pub fn unpacked(&self) -> &Path {
        self.dir.path()
    }

    /// The `file://` URI of the unpacked `resources/` folder, as FMI 2.0's `fmuResourceLocation`.
    pub fn resource_uri(&self) -> String {
        file_uri(&self.dir.path().join("resources"))
    }

    /// Whether the FMU offers Co-Simulation and Model Exchange (FMI 2.0's or 3.0's, which
    /// rampsim runs), in that order.
    pub fn interfaces(&self) -> (bool, bool) {
        let me = !matches!(self.lib, Binary::Fmi1(_)) && self.md.model_exchange.is_some();
        (self.md.co_simulation.is_some(), me)
    }

    /// The interface an instance uses when none is asked for: Co-Simulation where the FMU
    /// has it, else Model Exchange with CVODE (Euler where rampsim is built without it).
    pub fn default_interface(&self) -> Interface {
        match self.interfaces() {
            (false, true) => Interface::ModelExchange(crate::me::Solver::default_solver()),
            _ => Interface::CoSimulation,
        }
    }

    /// An instance of the FMU (FMI 1.0, 2.0 or 3.0) behind the co-simulation's interface,
    /// through its default interface.
    pub fn instantiate(&self, name: &str, echo_info: bool) -> Result<Box<dyn Slave + Send + '_>> {
        self.instantiate_as(name, echo_info, self.default_interface())
    }

    /// An instance through the interface `interface`; Model Exchange is refused, naming
    /// what the FMU offers, where it has none.
    pub fn instantiate_as(
        &self,
        name: &str,
        echo_info: bool,
        interface: Interface,
    ) -> Result<Box<dyn Slave + Send + '_>> {
        let (cs, me) = self.interfaces();
        let offers = match (cs, me) {
            (true, true) => "Co-Simulation and Model Exchange",
            (true, false) => "Co-Simulation only",
            (false, true) => "Model Exchange only",
            (false, false) => "neither interface",
        };
        if let Interface::ModelExchange(solver) = interface {
            if let Binary::Fmi1(_) = &self.lib {
                return Err(Error::Library(format!(
                    "instance \"{name}\": rampsim runs Model Exchange for FMI 2.0 and 3.0 FMUs; this is FMI 1.0"
                )));
            }
            let ids = (self.md.co_simulation.as_ref(), self.md.model_exchange.as_ref());
            match ids {
                (_, None) => {
                    return Err(Error::Library(format!(
                        "instance \"{name}\": the FMU has no <ModelExchange> (it offers {offers})"
                    )))
                }
                (Some(c), Some(m)) if c.model_identifier != m.model_identifier => {
                    return Err(Error::Library(format!(
                        "instance \"{name}\": Model Exchange is in another binary ({}) than Co-Simulation ({}), which rampsim does not load",
                        m.model_identifier, c.model_identifier
                    )))
                }
                _ => {}
            }
            return Ok(Box::new(match &self.lib {
                Binary::Fmi3(lib, types) => crate::me::MeInstance::new3(
                    lib,
                    types,
                    &self.md,
                    name,
                    &self.dir.path().join("resources"),
                    echo_info,
                    solver,
                )?,
                Binary::Fmi2(lib) => crate::me::MeInstance::new(
                    lib,
                    &self.md,
                    name,
                    &self.resource_uri(),
                    echo_info,
                    solver,
                )?,
                Binary::Fmi1(_) => unreachable!("refused above"),
            }));
        }
        if !cs {
            return Err(Error::Library(format!(
                "instance \"{name}\": the FMU has no <CoSimulation> (it offers {offers}): run it as Model Exchange"
            )));
        }
        Ok(match &self.lib {
            Binary::Fmi1(lib) => Box::new(Instance1::new(
                lib,
                name,
                &self.md.guid,
                &file_uri(self.dir.path()),
                echo_info,
            )?),
            Binary::Fmi2(lib) => {
                Box::new(Instance::new(lib, name, &self.md.guid, &self.resource_uri(), echo_info)?)
            }
            Binary::Fmi3(lib, types) => Box::new(Instance3::new(
                lib,
                types,
                name,
                &self.md.guid,
                &self.dir.path().join("resources"),
                echo_info,
            )?),
        })
    }

    /// The range of an Integer variable's type, with its name for messages: 32 bits in
    /// FMI 2.0, the variable's own type in FMI 3.0.
    pub fn integer_range(&self, vr: u32) -> (i128, i128, String) {
        match &self.lib {
            Binary::Fmi3(_, types) => {
                match types.get(&vr).and_then(|(t, _)| t.range().map(|r| (r, *t))) {
                    Some(((lo, hi), t)) => (lo, hi, format!("{t:?}")),
                    None => (i64::MIN as i128, i64::MAX as i128, "an integer".into()),
                }
            }
            Binary::Fmi1(_) | Binary::Fmi2(_) => {
                (i32::MIN as i128, i32::MAX as i128, "an FMI Integer (32 bits)".into())
            }
        }
    }

    /// Whether a variable is an FMI 3.0 Float32 (a Real of FMI 2.0 is a double).
    pub fn is_float32(&self, vr: u32) -> bool {
        matches!(&self.lib, Binary::Fmi3(_, types) if types.get(&vr).is_some_and(|(t, _)| *t == crate::fmi3::Type3::Float32))
    }

    /// The major FMI version of the FMU: 1, 2 or 3.
    pub fn fmi_major(&self) -> u32 {
        match self.lib {
            Binary::Fmi1(_) => 1,
            Binary::Fmi2(_) => 2,
            Binary::Fmi3(..) => 3,
        }
    }
}
