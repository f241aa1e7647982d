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
            let have: Vec<String> = std::fs::read_dir(dir.path().join("binaries"))
                .map(|rd| rd.filter_map(|e| e.ok()).map(|e| e.file_name().to_string_lossy().into_owned()).collect())
                .unwrap_or_default();
            return Err(Error::Archive {
                path: path.to_path_buf(),
                msg: format!(
                    "no binary for this platform: looked for binaries/{PLATFORM}/{id}.so; the archive has {}",
                    if have.is_empty() { "no binaries folder".to_string() } else { format!("binaries for: {}", have.join(", ")) }
                ),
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
