//! The entry functions of the coverage-guided fuzz targets (`fuzz/`, cargo-fuzz on the
//! nightly toolchain), one per target, each calling the same public function the product
//! calls on a user's file or an FMU host's call. The fuzz targets call them, and so does
//! this crate's test (`tests/corpus.rs`), which replays every file of
//! `fuzz/corpus/<target>/` and `fuzz/regressions/<target>/` on the stable toolchain.
//!
//! A reader's error is a handled input; only a panic (or an abort) is a finding. The call
//! sequence targets ([`fmi2_calls`], [`fmi3_calls`]) also assert the FMU's invariants and
//! panic when one fails.

use std::path::{Path, PathBuf};

mod calls;
mod driver;
pub mod fmi2;
pub mod fmi3;

pub use fmi2::fmi2_calls;
pub use fmi3::fmi3_calls;

/// A target's entry: the fuzz input in, a panic out when it finds something.
pub type Entry = fn(&[u8]);

/// Every target: its name (the folder of its corpus and of its regressions) and its entry.
pub const TARGETS: &[(&str, Entry)] = &[
    ("model_description_fmi2", model_description_fmi2),
    ("model_description_fmi3", model_description_fmi3),
    ("ssd", ssd),
    ("ssv", ssv),
    ("ssm", ssm),
    ("osp", osp),
    ("system_toml", system_toml),
    ("study", study),
    ("csv", csv),
    ("hydro", hydro),
    ("fmi2_calls", fmi2_calls),
    ("fmi3_calls", fmi3_calls),
];

/// The entry of the target called `name`.
pub fn target(name: &str) -> Option<Entry> {
    TARGETS.iter().find(|(n, _)| *n == name).map(|(_, f)| *f)
}

/// A model description as rampsim reads one from an FMU (any version, by its
/// fmiVersion): `fmi_import::md::parse_any`.
pub fn model_description_fmi2(data: &[u8]) {
    let _ = fmi_import::md::parse_any(&String::from_utf8_lossy(data));
}

/// An FMI 3.0 model description through the FMI 3.0 reader whatever its fmiVersion says
/// (`fmi_import::md3::from_document`, which `parse_any` calls for FMI 3.0).
pub fn model_description_fmi3(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(doc) = fmi_import::md::document(&text) {
        let _ = fmi_import::md3::from_document(&doc);
    }
}

/// An SSP `SystemStructure.ssd` (`cosim::ssp::read_ssd`).
pub fn ssd(data: &[u8]) {
    let p = scratch_file("ssd", "SystemStructure.ssd", data);
    let _ = cosim::ssp::read_ssd(&p);
}

/// The `.ssd` of the `.ssv` and `.ssm` targets: a parameter binding from `p.ssv`, and an
/// inline set mapped through `m.ssm`.
const SSD_WITH_FILES: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" name="s" version="1.0">
  <ssd:System name="root">
    <ssd:Elements>
      <ssd:Component name="a" source="a.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="p.ssv"/>
          <ssd:ParameterBinding>
            <ssd:ParameterValues><ssv:ParameterSet version="1.0" name="q"><ssv:Parameters>
              <ssv:Parameter name="k"><ssv:Real value="3"/></ssv:Parameter>
              <ssv:Parameter name="n"><ssv:Integer value="2"/></ssv:Parameter>
              <ssv:Parameter name="on"><ssv:Boolean value="true"/></ssv:Parameter>
              <ssv:Parameter name="s"><ssv:String value="x"/></ssv:Parameter>
            </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues>
            <ssd:ParameterMapping source="m.ssm"/>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
</ssd:SystemStructureDescription>
"#;

/// A parameter set file (`.ssv`), read through an `.ssd` that binds it.
pub fn ssv(data: &[u8]) {
    let p = scratch_file("ssv", "SystemStructure.ssd", SSD_WITH_FILES.as_bytes());
    let _ = scratch_file("ssv", "m.ssm", MINIMAL_SSM.as_bytes());
    let _ = scratch_file("ssv", "p.ssv", data);
    let _ = cosim::ssp::read_ssd(&p);
}

const MINIMAL_SSM: &str = r#"<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" version="1.0"/>"#;

const MINIMAL_SSV: &str = r#"<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="p"><ssv:Parameters/></ssv:ParameterSet>"#;

/// A parameter mapping file (`.ssm`), read through an `.ssd` that maps a set with it.
pub fn ssm(data: &[u8]) {
    let p = scratch_file("ssm", "SystemStructure.ssd", SSD_WITH_FILES.as_bytes());
    let _ = scratch_file("ssm", "p.ssv", MINIMAL_SSV.as_bytes());
    let _ = scratch_file("ssm", "m.ssm", data);
    let _ = cosim::ssp::read_ssd(&p);
}

/// An OSP system structure (`cosim::osp::read`).
pub fn osp(data: &[u8]) {
    let p = scratch_file("osp", "OspSystemStructure.xml", data);
    let _ = cosim::osp::read(&p);
}

/// A TOML system file (`cosim::system::load_system`, as `rampsim run` reads one).
pub fn system_toml(data: &[u8]) {
    let p = scratch_file("system_toml", "system.toml", data);
    let _ = cosim::system::load_system(&p, &cosim::system::Overrides::default());
}

/// A study file (`cosim_study::Study::read`), beside copies of the project's system files
/// where the shipped studies name them (`../harness/systems/`, `systems/`).
pub fn study(data: &[u8]) {
    const SYSTEMS: [(&str, &str); 4] = [
        ("plant.toml", include_str!("../../systems/plant.toml")),
        ("plant-es.toml", include_str!("../../systems/plant-es.toml")),
        ("plant-fins.toml", include_str!("../../systems/plant-fins.toml")),
        (
            "plant-absorber-es.toml",
            include_str!("../../../studies/paper/systems/plant-absorber-es.toml"),
        ),
    ];
    static LAID_OUT: std::sync::Once = std::sync::Once::new();
    LAID_OUT.call_once(|| {
        for (name, text) in SYSTEMS {
            let _ = scratch_file("study", &format!("harness/systems/{name}"), text.as_bytes());
            let _ = scratch_file("study", &format!("studies/systems/{name}"), text.as_bytes());
        }
    });
    let p = scratch_file("study", "studies/study.toml", data);
    let _ = cosim_study::Study::read(&p);
}

/// A CSV table: as a text table, a table of numbers (a study's value sets) and an input
/// file (`cosim::csv`).
pub fn csv(data: &[u8]) {
    let p = scratch_file("csv", "table.csv", data);
    let _ = cosim::csv::TextTable::read(&p);
    let _ = cosim::csv::NumberTable::read(&p);
    let _ = cosim::csv::InputTable::read(&p);
}

/// A hydrodynamic database (`ship_ramp_ship::hydro::HydroDb::parse`, what `load` calls on
/// the file's text), and on success the queries the plant makes of it.
pub fn hydro(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(db) = ship_ramp_ship::hydro::HydroDb::parse(text) {
        let _ = db.check();
        let _ = db.excitation(0.7, 0.3);
        let _ = db.at(1e9, -7.0);
        let x = vec![0.1; db.states()];
        let _ = db.radiation_force(&x);
        let mut rates = vec![0.0; db.states()];
        db.radiation_rates(&x, &[0.1; 6], &mut rates);
        let _ = db.stored_energy(&x);
    }
}

/// This process's scratch folder (one per process, left to the system's temporary folder).
fn scratch() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::Builder::new()
            .prefix("fuzz-entry-")
            .tempdir()
            .map(|d| d.keep())
            .unwrap_or_else(|_| std::env::temp_dir());
        dir
    })
}

/// Writes `data` to `<scratch>/<target>/<name>` and returns that path (a failed write
/// leaves the previous content, which the reader then reads).
fn scratch_file(target: &str, name: &str, data: &[u8]) -> PathBuf {
    let p = scratch().join(target).join(name);
    if let Some(parent) = p.parent() {
        let _ = std::fs::create_dir_all(parent);
    }
    let _ = std::fs::write(&p, data);
    p
}
