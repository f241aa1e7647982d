//! System files: FMU instances, their start values and connections, in TOML.
//!
//! ```toml
//! [experiment]
//! start = 0.0
//! stop = 600.0
//! step = 0.1
//! algorithm = "jacobi"          # or "gauss-seidel", with order = ["plant", "lqr"]
//!
//! [[instance]]
//! name = "plant"
//! fmu = "../../target/fmu/ShipRampShip.fmu"   # relative to this file
//! start = { "jointCase" = 1, "ramp.initialLength" = 10.0 }
//!
//! [[connection]]
//! from = "plant.tcraft.heave"
//! to = "lqr.tcraft.heave"
//! factor = 1.0                  # optional: to = factor * from + offset
//! offset = 0.0
//!
//! record = ["plant.attach.dz", "lqr.fin.torque"]   # default: every output
//! ```
//! Connections may also be written as strings: `connections = ["a.y -> b.u"]`.

use crate::error::{io, Error, Result};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Every FMU sees the others' outputs of the previous communication point.
    #[default]
    Jacobi,
    /// FMUs step in the declared order, each seeing the outputs of those before it.
    GaussSeidel,
}

impl Algorithm {
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Jacobi => "jacobi",
            Algorithm::GaussSeidel => "gauss-seidel",
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum StartValue {
    Bool(bool),
    Int(i64),
    Real(f64),
    Text(String),
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    #[serde(default)]
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    #[serde(default)]
    pub algorithm: Algorithm,
    #[serde(default)]
    pub order: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InstanceSpec {
    pub name: String,
    pub fmu: PathBuf,
    #[serde(default)]
    pub start: BTreeMap<String, StartValue>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionTable {
    pub from: String,
    pub to: String,
    #[serde(default)]
    pub factor: Option<f64>,
    #[serde(default)]
    pub offset: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum ConnectionSpec {
    Arrow(String),
    Table(ConnectionTable),
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemFile {
    pub experiment: Experiment,
    #[serde(rename = "instance", default)]
    pub instances: Vec<InstanceSpec>,
    #[serde(rename = "connection", default)]
    pub connection_tables: Vec<ConnectionTable>,
    #[serde(default)]
    pub connections: Vec<ConnectionSpec>,
    #[serde(default)]
    pub record: Vec<String>,
}

/// One connection, normalised.
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub from: (String, String),
    pub to: (String, String),
    pub factor: f64,
    pub offset: f64,
}

/// Splits `instance.variable` at the first dot.
pub fn split_name(s: &str) -> Result<(String, String)> {
    let s = s.trim();
    match s.split_once('.') {
        Some((i, v)) if !i.is_empty() && !v.is_empty() => Ok((i.to_string(), v.to_string())),
        _ => Err(Error::System(format!("\"{s}\" is not of the form instance.variable"))),
    }
}

impl SystemFile {
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(io(format!("reading {}", path.display())))?;
        let mut sys: SystemFile = toml::from_str(&text).map_err(|e| Error::System(format!("{}: {e}", path.display())))?;
        let base = path.parent().unwrap_or(Path::new("."));
        for i in &mut sys.instances {
            if i.fmu.is_relative() {
                i.fmu = base.join(&i.fmu);
            }
        }
        Ok(sys)
    }

    pub fn connections(&self) -> Result<Vec<Connection>> {
        let mut out = Vec::new();
        for t in &self.connection_tables {
            out.push(Connection {
                from: split_name(&t.from)?,
                to: split_name(&t.to)?,
                factor: t.factor.unwrap_or(1.0),
                offset: t.offset.unwrap_or(0.0),
            });
        }
        for c in &self.connections {
            match c {
                ConnectionSpec::Arrow(s) => {
                    let (a, b) = s.split_once("->").ok_or_else(|| Error::System(format!("connection \"{s}\" is not of the form a.x -> b.y")))?;
                    out.push(Connection { from: split_name(a)?, to: split_name(b)?, factor: 1.0, offset: 0.0 });
                }
                ConnectionSpec::Table(t) => out.push(Connection {
                    from: split_name(&t.from)?,
                    to: split_name(&t.to)?,
                    factor: t.factor.unwrap_or(1.0),
                    offset: t.offset.unwrap_or(0.0),
                }),
            }
        }
        Ok(out)
    }
}

/// Edit distance, for did-you-mean suggestions.
pub fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + (ca != *cb) as usize).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// " (did you mean \"x\"?)" for the closest candidate, if it is close.
pub fn did_you_mean<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> String {
    let best = candidates.map(|c| (levenshtein(name, c), c)).min();
    match best {
        Some((d, c)) if d <= (name.len() / 3).max(2) => format!(" (did you mean \"{c}\"?)"),
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_come_from_close_names() {
        assert_eq!(levenshtein("ramp.pitch", "ramp.pitch"), 0);
        assert_eq!(did_you_mean("ramp.ptich", ["ramp.pitch", "ramp.roll"].into_iter()), " (did you mean \"ramp.pitch\"?)");
        assert_eq!(did_you_mean("xyz", ["ramp.pitch"].into_iter()), "");
    }

    #[test]
    fn both_connection_forms_parse() {
        let s: SystemFile = toml::from_str(
            r#"
            connections = ["a.y -> b.u", { from = "b.y", to = "a.u", factor = 2.0 }]
            [experiment]
            stop = 1.0
            step = 0.1
            [[instance]]
            name = "a"
            fmu = "a.fmu"
            [[connection]]
            from = "a.z"
            to = "b.w"
            offset = 1.5
            "#,
        )
        .unwrap();
        let c = s.connections().unwrap();
        assert_eq!(c.len(), 3);
        assert_eq!(c[0].offset, 1.5);
        assert_eq!(c[2].factor, 2.0);
        assert_eq!(c[1].from, ("a".into(), "y".into()));
    }
}
