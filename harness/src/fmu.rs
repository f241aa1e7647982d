//! An FMU: its unpacked archive, its model description and its loaded binary.

use crate::archive::{extract, file_uri, TempDir, DEFAULT_MAX_UNPACKED};
use crate::error::{io, Error, Result};
use crate::fmi::{Instance, Library};
use crate::md::ModelDescription;
use std::path::{Path, PathBuf};

/// The platform folder this master loads binaries from.
pub const PLATFORM: &str = "linux64";

pub struct Fmu {
    pub path: PathBuf,
    pub md: ModelDescription,
    pub lib: Library,
    dir: TempDir,
}

/// What an archive's binaries/ folder holds, for the message when this platform's binary
/// is missing: only platform folders that hold a shared library count.
fn binaries_held(root: &Path) -> String {
    let is_lib = |p: &Path| p.is_file() && p.extension().is_some_and(|e| e == "so" || e == "dll" || e == "dylib");
    let Ok(rd) = std::fs::read_dir(root.join("binaries")) else {
        return "the archive has no binaries folder".into();
    };
    let mut with_libs = Vec::new();
    let mut empty = Vec::new();
    for e in rd.filter_map(|e| e.ok()) {
        let name = e.file_name().to_string_lossy().into_owned();
        let has = std::fs::read_dir(e.path()).map(|d| d.filter_map(|f| f.ok()).any(|f| is_lib(&f.path()))).unwrap_or(false);
        if has {
            with_libs.push(name);
        } else {
            empty.push(name);
        }
    }
    with_libs.sort();
    empty.sort();
    let empty = if empty.is_empty() { String::new() } else { format!(" (binaries/{} hold no library)", empty.join("/, binaries/") + "/") };
    if with_libs.is_empty() {
        format!("the archive has no library for any platform{empty}")
    } else {
        format!("the archive has libraries for: {}{empty}", with_libs.join(", "))
    }
}

impl Fmu {
    pub fn load(path: &Path) -> Result<Self> {
        Self::load_with_limit(path, DEFAULT_MAX_UNPACKED)
    }

    pub fn load_with_limit(path: &Path, max_unpacked: u64) -> Result<Self> {
        let dir = extract(path, max_unpacked)?;
        let md_path = dir.path().join("modelDescription.xml");
        if !md_path.exists() {
            return Err(Error::Archive { path: path.to_path_buf(), msg: "the archive has no modelDescription.xml at its root".into() });
        }
        let text = std::fs::read_to_string(&md_path).map_err(io("reading modelDescription.xml"))?;
        let md = ModelDescription::parse(&text)?;
        let id = md.model_identifier()?.to_string();
        let bin = dir.path().join("binaries").join(PLATFORM).join(format!("{id}.so"));
        if !bin.exists() {
            return Err(Error::Archive {
                path: path.to_path_buf(),
                msg: format!("no binary for this platform: looked for binaries/{PLATFORM}/{id}.so; {}", binaries_held(dir.path())),
            });
        }
        let lib = Library::load(&bin)?;
        Ok(Fmu { path: path.to_path_buf(), md, lib, dir })
    }

    pub fn unpacked(&self) -> &Path {
        self.dir.path()
    }

    pub fn resource_uri(&self) -> String {
        file_uri(&self.dir.path().join("resources"))
    }

    pub fn instantiate(&self, name: &str, echo_info: bool) -> Result<Instance<'_>> {
        Instance::new(&self.lib, name, &self.md.guid, &self.resource_uri(), echo_info)
    }
}
