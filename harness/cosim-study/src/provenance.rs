//! Where a table's rows came from: the provenance file beside it and `--describe`.

use crate::*;
use cosim::error::{io, Error, Result};
use std::path::{Path, PathBuf};

/// The study hash a provenance file names, if it is JSON that names one.
pub fn provenance_hash(text: &str) -> Option<String> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    v.get("study_hash_sha256")?.as_str().map(str::to_string)
}

/// The cells already in a results file, for resuming, after checking that the file is this
/// What a distributed engine needs to know of a study, as JSON: the table's header, the
/// number of cells, and the provenance.
pub fn describe(study: &Study) -> Result<String> {
    let prep = study.prepare()?;
    let guids: serde_json::Map<String, serde_json::Value> = study
        .configurations
        .iter()
        .enumerate()
        .map(|(i, (n, _, _))| (n.clone(), serde_json::json!(prep.guids[i])))
        .collect();
    let d = serde_json::json!({
        "header": study.header().join(","),
        "cells": study.cells.len(),
        "study_hash_sha256": study.hash,
        "rampsim_version": env!("CARGO_PKG_VERSION"),
        "fmu_guids": guids,
    });
    Ok(d.to_string())
}

/// `OUT.provenance.json` beside the table: the study file's hash, each configuration's
/// FMU GUIDs, rampsim's version (written by serde_json, so any name or path is escaped).
pub(crate) fn write_provenance(study: &Study, prep: &Prepared, out: &Path) -> Result<()> {
    let configurations: serde_json::Map<String, serde_json::Value> = study
        .configurations
        .iter()
        .enumerate()
        .map(|(i, (name, sys, _))| (name.clone(), serde_json::json!({ "system": sys.display().to_string(), "fmu_guids": prep.guids[i] })))
        .collect();
    let p = serde_json::json!({
        "study": study.path.display().to_string(),
        "study_hash_sha256": study.hash,
        "rampsim_version": env!("CARGO_PKG_VERSION"),
        "cells": study.cells.len(),
        "configurations": configurations,
    });
    let text = serde_json::to_string_pretty(&p)
        .map_err(|e| Error::System(format!("writing the provenance: {e}")))?
        + "\n";
    let path = provenance_path(out);
    fmi_import::files::write(&path, text, "provenance file")
        .map_err(io(format!("writing {}", path.display())))
}

/// The provenance file of the results table `out`: `OUT.provenance.json` beside it.
pub fn provenance_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".provenance.json");
    PathBuf::from(p)
}
