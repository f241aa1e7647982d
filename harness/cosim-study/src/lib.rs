//! Studies: a system (or several configurations of systems) run once per cell of a sweep,
//! with metrics computed while each run streams, into one results table.
//!
//! A study file (TOML):
//!
//! ```toml
//! system = "../harness/systems/plant.toml"       # any format `rampsim run` reads
//! combine = "cross"                               # or "zip": how the sweeps combine
//! start = { "plant.jointCase" = 2 }               # start values of every configuration
//! [experiment]                                    # optional overrides of the system's
//! stop = 600.0
//! [[sweep]]                                       # one dimension
//! variables = ["plant.ramp.initialLength", "plant.cmd.rampLength"]   # all take each value
//! linspace = [2.0, 30.0, 8]                       # or values = [...], logspace = [a, b, n]
//! unit = "m"                                      # optional: the values' unit ("deg": a
//!                                                 # display unit, converted for the FMU)
//!                                                 # (10^a .. 10^b), seeds = n (1..=n),
//!                                                 # rows = [[...], ...] one value per
//!                                                 # variable, or table = "file.csv"
//! [[metric]]
//! name = "pitch"                                  # the column
//! kind = "amplitude"                              # amplitude | max_abs | rms | mean |
//!                                                 # percentile (p) | within (limits) | final
//!                                                 # | window_spread (windows: the spread
//!                                                 # of the half range over windows)
//!                                                 # | band_fraction (omega, band = [lo,
//!                                                 # hi] in multiples of omega)
//! variable = "plant.ramp.pitch"
//! settle = 200.0                                  # seconds left out at the start
//! ```
//!
//! Configurations (`[[configuration]]` with a name, a system and start values) are the
//! outermost dimension; a configuration's own start values win over the top-level ones.
//! Each cell is independent; a failed cell is a row with its error.

#![warn(missing_docs)]

pub mod progress;
pub mod regimes;

use cosim::error::{io, Error, Result};
use cosim::execution::Simulation;
use cosim::observer::Observer;
use cosim::plan::Plan;
use cosim::spec::{split_name, StartValue, SystemSpec};
use cosim::system::{load_fmus, load_system, Overrides};
use fmi_import::Fmu;
use serde::Deserialize;
use std::borrow::Borrow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A study file as written (see the crate's example).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// The one system every cell runs, relative to the study file (instead of `configuration` tables).
    #[serde(default)]
    pub system: Option<PathBuf>,
    /// Start values (`instance.variable`) of every configuration, set before each
    /// configuration's own (which win where both name a variable).
    #[serde(default)]
    pub start: BTreeMap<String, StartValue>,
    /// How the sweeps combine into cells (default: cross).
    #[serde(default)]
    pub combine: Combine,
    /// Values that replace the systems' own experiment.
    #[serde(default)]
    pub experiment: ExperimentOverride,
    /// The `[[configuration]]` tables: the outermost dimension, each with its own system.
    #[serde(default, rename = "configuration")]
    pub configurations: Vec<Configuration>,
    /// The `[[sweep]]` tables, one dimension each; crossed, the first varies slowest.
    #[serde(default, rename = "sweep")]
    pub sweeps: Vec<Sweep>,
    /// The `[[metric]]` tables: the results table's columns after the swept values.
    #[serde(default, rename = "metric")]
    pub metrics: Vec<Metric>,
    /// Settings of tools that read the table (the operability assessment); the sweep
    /// ignores them.
    #[serde(default)]
    pub operability: Option<toml::Table>,
}

/// How the sweeps' dimensions combine into cells.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Combine {
    /// Every combination of the sweeps' value sets, the first sweep varying slowest (the default).
    #[default]
    Cross,
    /// The i-th value set of every sweep together; all sweeps must have the same length.
    Zip,
}

/// The `[experiment]` table of a study file: values that replace the systems' own.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentOverride {
    /// The start time \[s\].
    pub start: Option<f64>,
    /// The stop time \[s\].
    pub stop: Option<f64>,
    /// The communication step size \[s\].
    pub step: Option<f64>,
}

/// A `[[configuration]]` table: a named system with start values of its own.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Configuration {
    /// The configuration's name, written in the table's `configuration` column.
    pub name: String,
    /// Its system file, relative to the study file.
    pub system: PathBuf,
    /// Start values by `instance.variable`; a value that names a file resolves against the study's folder.
    #[serde(default)]
    pub start: BTreeMap<String, StartValue>,
}

/// A `[[sweep]]` table: one dimension of the study, given by exactly one of its value sources.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// The swept start values as `instance.variable`, which take each value set together.
    pub variables: Vec<String>,
    /// The unit the values are given in (`deg`, say): the variable's own or one of its
    /// display units, converted as the model description defines it; the table keeps the
    /// values as given. Default: the variable's unit.
    #[serde(default)]
    pub unit: Option<String>,
    /// The values, as listed; every variable takes each.
    pub values: Option<Vec<f64>>,
    /// `[a, b, n]`: n values evenly spaced from a to b.
    pub linspace: Option<(f64, f64, usize)>,
    /// `[a, b, n]`: n values from 10^a to 10^b, evenly spaced in the exponent.
    pub logspace: Option<(f64, f64, usize)>,
    /// `n`: the values 1 to n (seeds of random inputs).
    pub seeds: Option<usize>,
    /// Value sets, one value per variable each.
    pub rows: Option<Vec<Vec<f64>>>,
    /// A CSV file with one column per variable (by name) and a row per value set.
    pub table: Option<PathBuf>,
}

/// A `[[metric]]` table: one column of the results table, computed while each run streams.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metric {
    /// The column's name: unique, not empty, without commas, quotes or line breaks.
    pub name: String,
    /// What is computed.
    pub kind: MetricKind,
    /// The recorded variable it reads, as `instance.variable` (every kind but `within`).
    #[serde(default)]
    pub variable: Option<String>,
    /// The time from the run's start whose samples are left out \[s\] (default 0).
    #[serde(default)]
    pub settle: f64,
    /// For `percentile`: in 0..=100, of |x|.
    #[serde(default)]
    pub p: Option<f64>,
    /// For `within`: every limit must hold at once.
    #[serde(default)]
    pub limits: Vec<Limit>,
    /// For `window_spread`: how many equal windows (at least 2).
    #[serde(default)]
    pub windows: Option<usize>,
    /// For `band_fraction`: the forcing frequency \[rad/s\] and the band in multiples of it.
    #[serde(default)]
    pub omega: Option<f64>,
    /// For `band_fraction`: the band `[lo, hi]` in multiples of `omega`, with 0 ≤ lo < hi.
    #[serde(default)]
    pub band: Option<[f64; 2]>,
}

/// What a metric computes from the samples after the settling time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MetricKind {
    /// √(2 mean(x²)): the amplitude of a sine with the samples' RMS (taken about zero, not the mean).
    Amplitude,
    /// The largest |x|.
    MaxAbs,
    /// The root mean square √(mean(x²)).
    Rms,
    /// The mean of x.
    Mean,
    /// The `p`-th percentile of |x|.
    Percentile,
    /// The fraction of samples at which every one of `limits` holds.
    Within,
    /// The value of the last sample of the run.
    Final,
    /// (max − min)/mean of the half range over `windows` windows ([`regimes::windows`]).
    WindowSpread,
    /// The fraction of the variance in `band` × `omega` ([`regimes::band_fractions`]).
    BandFraction,
}

/// A bound of a `within` metric; the bounds given must all hold.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    /// The recorded variable it bounds, as `instance.variable`.
    pub variable: String,
    /// The largest |x| allowed.
    pub max_abs: Option<f64>,
    /// The smallest x allowed.
    pub min: Option<f64>,
    /// The largest x allowed.
    pub max: Option<f64>,
}

impl Limit {
    fn holds(&self, x: f64) -> bool {
        self.max_abs.is_none_or(|m| x.abs() <= m) && self.min.is_none_or(|m| x >= m) && self.max.is_none_or(|m| x <= m)
    }
}

/// One cell: its index, configuration, and the start values of its swept variables.
#[derive(Debug, Clone)]
pub struct Cell {
    /// The cell's index: its row's `cell` column, counting with the configurations outermost.
    pub index: usize,
    /// The index of its configuration in [`Study::configurations`].
    pub configuration: usize,
    /// The swept values, one per variable of [`Study::swept`] (whose names are stored
    /// once for all cells).
    pub values: Vec<f64>,
}

/// A configuration's name, system file and extra start values.
pub type ConfigurationSpec = (String, PathBuf, Vec<(String, StartValue)>);

/// A study ready to run: its file, its configurations' systems, its cells.
pub struct Study {
    /// The study file's path.
    pub path: PathBuf,
    /// The study file as read (and as a caller of [`Study::read_with`] changed it).
    pub file: StudyFile,
    /// Per configuration: name, system path, extra start values.
    pub configurations: Vec<ConfigurationSpec>,
    /// The swept variables, in column order.
    pub swept: Vec<String>,
    /// Per swept variable, the unit its values are given in (None: the variable's own).
    pub swept_units: Vec<Option<String>>,
    /// Every cell, in index order.
    pub cells: Vec<Cell>,
    /// The SHA-256 of the study file and the files it names ([`study_hash`], provenance).
    pub hash: String,
}

fn bad(path: &Path, msg: impl std::fmt::Display) -> Error {
    Error::System(format!("{}: {msg}", path.display()))
}

/// The SHA-256 of a study's files as hex: the study file's bytes, then each file it
/// names (systems, sweep tables), each prefixed by its length so that no two sets of
/// files hash alike. Read as a stream: a system may be an `.ssp` with its FMUs.
pub fn study_hash(study_bytes: &[u8], files: &[PathBuf]) -> Result<String> {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    h.update((study_bytes.len() as u64).to_le_bytes());
    h.update(study_bytes);
    for f in files {
        // A regular file only, opened without blocking: a FIFO or a device named as a
        // system would otherwise hold the hash (and a Ctrl-C) for ever.
        let mut file = fmi_import::files::open_read(f, "file the study names").map_err(io(format!("hashing {}", f.display())))?;
        let len = file.metadata().map_err(io(format!("hashing {}", f.display())))?.len();
        h.update(len.to_le_bytes());
        std::io::copy(&mut file, &mut h).map_err(io(format!("hashing {}", f.display())))?;
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// The most cells a study may have.
pub const MAX_CELLS: usize = 10_000_000;

impl Sweep {
    /// The value sets of this dimension (one value per variable each).
    fn sets(&self, base: &Path, study: &Path) -> Result<Vec<Vec<f64>>> {
        let nv = self.variables.len();
        if nv == 0 {
            return Err(bad(study, "a sweep names no variables"));
        }
        let given = [
            self.values.is_some(),
            self.linspace.is_some(),
            self.logspace.is_some(),
            self.seeds.is_some(),
            self.rows.is_some(),
            self.table.is_some(),
        ];
        if given.iter().filter(|g| **g).count() != 1 {
            return Err(bad(
                study,
                format!("sweep of {}: give exactly one of values, linspace, logspace, seeds, rows, table", self.variables.join(", ")),
            ));
        }
        let count = |n: usize| {
            if n == 0 || n > MAX_CELLS {
                Err(bad(study, format!("sweep of {}: {n} points (1 to {MAX_CELLS})", self.variables.join(", "))))
            } else {
                Ok(n)
            }
        };
        let same = |xs: Vec<f64>| xs.into_iter().map(|x| vec![x; nv]).collect::<Vec<_>>();
        let space = |(a, b, n): (f64, f64, usize), log: bool| -> Result<Vec<f64>> {
            let n = count(n)?;
            Ok((0..n)
                .map(|i| {
                    let e = if n == 1 { a } else { a + (b - a) * i as f64 / (n - 1) as f64 };
                    if log {
                        10f64.powf(e)
                    } else {
                        e
                    }
                })
                .collect())
        };
        let sets = if let Some(v) = &self.values {
            count(v.len())?;
            same(v.clone())
        } else if let Some(l) = self.linspace {
            same(space(l, false)?)
        } else if let Some(l) = self.logspace {
            same(space(l, true)?)
        } else if let Some(n) = self.seeds {
            same((1..=count(n)?).map(|s| s as f64).collect())
        } else if let Some(rows) = &self.rows {
            count(rows.len())?;
            if let Some(r) = rows.iter().find(|r| r.len() != nv) {
                return Err(bad(study, format!("sweep of {}: the row {r:?} has {} values, not {nv}", self.variables.join(", "), r.len())));
            }
            rows.clone()
        } else {
            let p = self.table.as_ref().map(|t| base.join(t)).unwrap_or_default();
            let t = cosim::csv::NumberTable::read(&p)?;
            let cols: Vec<usize> = self
                .variables
                .iter()
                .map(|v| {
                    let short = v.split_once('.').map_or(v.as_str(), |x| x.1);
                    t.names
                        .iter()
                        .position(|n| n == v || n == short)
                        .ok_or_else(|| bad(&p, format!("no column \"{v}\" (columns: {})", t.names.join(", "))))
                })
                .collect::<Result<_>>()?;
            count(t.rows.len())?;
            t.rows.iter().map(|r| cols.iter().map(|&c| r[c]).collect()).collect()
        };
        if let Some(x) = sets.iter().flatten().find(|x| !x.is_finite()) {
            return Err(bad(study, format!("sweep of {}: {x} is not finite", self.variables.join(", "))));
        }
        Ok(sets)
    }
}

impl Study {
    /// Reads a study file: its configurations, its metrics checked and its cells laid out.
    pub fn read(path: &Path) -> Result<Self> {
        Self::read_with(path, |_| {})
    }

    /// Reads a study file and lets the caller change it (a reduced grid, say) before its
    /// cells are laid out.
    pub fn read_with(path: &Path, edit: impl FnOnce(&mut StudyFile)) -> Result<Self> {
        let bytes = fmi_import::archive::read_bytes(path, fmi_import::archive::MAX_DESCRIPTION, "study file")
            .map_err(io(format!("reading {}", path.display())))?;
        let text = String::from_utf8(bytes.clone()).map_err(|_| bad(path, "not UTF-8 text"))?;
        let mut file: StudyFile = toml::from_str(&text).map_err(|e| bad(path, e))?;
        edit(&mut file);
        let base = path.parent().unwrap_or(Path::new("."));
        let mut configurations = Vec::new();
        let common: Vec<(String, StartValue)> = file.start.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        for k in file.start.keys() {
            split_name(k).map_err(|e| bad(path, format!("start: {e}")))?;
        }
        match (&file.system, file.configurations.is_empty()) {
            (Some(s), true) => configurations.push((String::new(), base.join(s), common.clone())),
            (None, false) => {
                for c in &file.configurations {
                    if configurations.iter().any(|(n, _, _)| *n == c.name) {
                        return Err(bad(path, format!("configuration \"{}\" appears twice", c.name)));
                    }
                    let mut starts: Vec<(String, StartValue)> = common.iter().filter(|(k, _)| !c.start.contains_key(k)).cloned().collect();
                    starts.extend(c.start.iter().map(|(k, v)| (k.clone(), v.clone())));
                    configurations.push((c.name.clone(), base.join(&c.system), starts));
                }
            }
            _ => return Err(bad(path, "give either system = \"...\" or [[configuration]] tables")),
        }
        if file.metrics.is_empty() {
            return Err(bad(path, "the study has no [[metric]]"));
        }
        let mut names_seen = std::collections::HashSet::new();
        for m in &file.metrics {
            // The name is a column of the table: one that a CSV reader splits or a second
            // of one name would make the header lie.
            if m.name.is_empty() || m.name.contains([',', '"', '\n', '\r']) {
                return Err(bad(
                    path,
                    format!("metric name {:?} must be non-empty, without commas, quotes or line breaks (it is a column of the table)", m.name),
                ));
            }
            if !names_seen.insert(m.name.as_str()) {
                return Err(bad(path, format!("metric name \"{}\" is used twice", m.name)));
            }
            if ["cell", "configuration", "error"].contains(&m.name.as_str()) || file.sweeps.iter().any(|s| s.variables.contains(&m.name)) {
                return Err(bad(
                    path,
                    format!(
                        "metric name \"{}\" is already a column of the table (cell, configuration, the swept variables, error): choose another",
                        m.name
                    ),
                ));
            }
            let needs_var = m.kind != MetricKind::Within;
            if needs_var && m.variable.is_none() {
                return Err(bad(path, format!("metric \"{}\" ({:?}) needs a variable", m.name, m.kind)));
            }
            if m.kind == MetricKind::Within && m.limits.is_empty() {
                return Err(bad(path, format!("metric \"{}\" (within) needs limits", m.name)));
            }
            for l in &m.limits {
                let bounds = [l.max_abs, l.min, l.max];
                if bounds.iter().all(Option::is_none) {
                    return Err(bad(path, format!("metric \"{}\": the limit on {} sets none of max_abs, min, max", m.name, l.variable)));
                }
                if let Some(x) = bounds.into_iter().flatten().find(|x| x.is_nan()) {
                    return Err(bad(path, format!("metric \"{}\": the limit on {} is {x}", m.name, l.variable)));
                }
            }
            if m.kind == MetricKind::WindowSpread && !m.windows.is_some_and(|w| (2..=10_000).contains(&w)) {
                return Err(bad(path, format!("metric \"{}\" (window_spread) needs windows, 2 to 10000", m.name)));
            }
            if m.kind == MetricKind::BandFraction {
                let ok_omega = m.omega.is_some_and(|w| w > 0.0 && w.is_finite());
                let ok_band = m.band.is_some_and(|[lo, hi]| lo >= 0.0 && hi > lo && hi.is_finite());
                if !ok_omega || !ok_band {
                    return Err(bad(path, format!("metric \"{}\" (band_fraction) needs omega > 0 and band = [lo, hi] with 0 <= lo < hi", m.name)));
                }
            }
            if m.kind == MetricKind::Percentile && !m.p.is_some_and(|p| (0.0..=100.0).contains(&p)) {
                return Err(bad(path, format!("metric \"{}\" (percentile) needs p in 0..=100", m.name)));
            }
            if !(m.settle >= 0.0) || !m.settle.is_finite() {
                return Err(bad(path, format!("metric \"{}\": settle = {} must be a finite time of at least 0", m.name, m.settle)));
            }
        }
        let dims: Vec<Vec<Vec<f64>>> = file.sweeps.iter().map(|s| s.sets(base, path)).collect::<Result<_>>()?;
        let swept: Vec<String> = file.sweeps.iter().flat_map(|s| s.variables.clone()).collect();
        let swept_units: Vec<Option<String>> = file.sweeps.iter().flat_map(|s| s.variables.iter().map(|_| s.unit.clone())).collect();
        if let Some(u) = swept_units.iter().flatten().find(|u| u.trim().is_empty() || u.chars().any(|c| c.is_ascii_digit() || c == ',')) {
            return Err(bad(path, format!("sweep unit \"{u}\" is not a unit name")));
        }
        for (i, v) in swept.iter().enumerate() {
            split_name(v).map_err(|e| bad(path, e))?;
            if swept[..i].contains(v) {
                return Err(bad(path, format!("\"{v}\" is swept twice")));
            }
        }
        // Cells: configurations outermost, then the sweeps crossed (first slowest) or zipped.
        let combos: Vec<Vec<f64>> = match file.combine {
            Combine::Cross => {
                let total = dims.iter().try_fold(1usize, |n, d| n.checked_mul(d.len()).filter(|&n| n <= MAX_CELLS));
                if total.is_none() {
                    return Err(bad(path, format!("the sweeps make more than {MAX_CELLS} cells")));
                }
                dims.iter().fold(vec![vec![]], |acc, d| acc.iter().flat_map(|a| d.iter().map(move |s| [a.clone(), s.clone()].concat())).collect())
            }
            Combine::Zip => {
                let n = dims.first().map_or(1, Vec::len);
                if let Some(d) = dims.iter().find(|d| d.len() != n) {
                    return Err(bad(path, format!("zipped sweeps must have one length: {n} and {}", d.len())));
                }
                (0..n).map(|i| dims.iter().flat_map(|d| d[i].clone()).collect()).collect()
            }
        };
        if combos.len().saturating_mul(configurations.len()) > MAX_CELLS {
            return Err(bad(path, format!("the study has more than {MAX_CELLS} cells")));
        }
        let mut cells = Vec::with_capacity(combos.len() * configurations.len());
        let mut combos = combos;
        for c in 0..configurations.len() {
            if c + 1 < configurations.len() {
                for combo in &combos {
                    cells.push(Cell { index: cells.len(), configuration: c, values: combo.clone() });
                }
            } else {
                // The last configuration takes the combinations themselves.
                for combo in combos.drain(..) {
                    cells.push(Cell { index: cells.len(), configuration: c, values: combo });
                }
            }
        }
        let mut hashed: Vec<PathBuf> = configurations.iter().map(|(_, sys, _)| sys.clone()).collect();
        hashed.extend(file.sweeps.iter().filter_map(|s| s.table.as_ref().map(|t| base.join(t))));
        // Files the start values name (a hydrodynamic database, say): a changed one changes
        // the runs, so it changes the hash and a resume refuses the old rows. Which strings
        // name files is known only once the FMUs are read; any string that is the path of
        // an existing file counts here, which can only make a resume stricter.
        for (_, _, starts) in &configurations {
            for (_, v) in starts {
                if let StartValue::Text(t) = v {
                    let p = base.join(t.strip_prefix("file:").unwrap_or(t));
                    if !t.is_empty() && p.is_file() && !hashed.contains(&p) {
                        hashed.push(p);
                    }
                }
            }
        }
        let hash = study_hash(&bytes, &hashed)?;
        Ok(Study { path: path.to_path_buf(), hash, file, configurations, swept, swept_units, cells })
    }

    /// Sets a start value in every configuration (a caller's fixed input, such as the
    /// calibrated wave amplitude).
    pub fn set_start(&mut self, name: &str, value: StartValue) {
        for c in &mut self.configurations {
            c.2.retain(|(k, _)| k != name);
            c.2.push((name.to_string(), value.clone()));
        }
    }

    /// The results table's columns: cell, configuration, the swept variables, the
    /// metrics, error.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["cell".to_string(), "configuration".to_string()];
        h.extend(self.swept.iter().cloned());
        h.extend(self.file.metrics.iter().map(|m| m.name.clone()));
        h.push("error".into());
        h
    }
}

/// Streaming metrics of one run (an observer: nothing of the trajectory is kept but the
/// samples a percentile, a window spread or a band fraction needs).
pub struct Metrics<'a> {
    metrics: &'a [Metric],
    /// Per metric, the column of its variable (or of each limit's).
    cols: Vec<Vec<usize>>,
    sum: Vec<f64>,
    count: Vec<u64>,
    extreme: Vec<f64>,
    last: Vec<f64>,
    kept: Vec<Vec<f64>>,
    /// First and last sample time after settling (for `band_fraction`'s step).
    span: Vec<(f64, f64)>,
}

impl<'a> Metrics<'a> {
    /// For `metrics` over a run that records `names` (in this order).
    pub fn new(metrics: &'a [Metric], names: &[String]) -> Result<Self> {
        let col = |v: &str| names.iter().position(|n| n == v).ok_or_else(|| Error::System(format!("metric: \"{v}\" is not recorded")));
        let cols = metrics
            .iter()
            .map(|m| match m.kind {
                MetricKind::Within => m.limits.iter().map(|l| col(&l.variable)).collect::<Result<Vec<_>>>(),
                _ => Ok(vec![col(m.variable.as_deref().unwrap_or_default())?]),
            })
            .collect::<Result<_>>()?;
        let n = metrics.len();
        Ok(Metrics {
            metrics,
            cols,
            sum: vec![0.0; n],
            count: vec![0; n],
            extreme: vec![0.0; n],
            last: vec![f64::NAN; n],
            kept: vec![Vec::new(); n],
            span: vec![(0.0, 0.0); n],
        })
    }

    /// The variables the metrics read (to record).
    pub fn variables(metrics: &[Metric]) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for m in metrics {
            let names: Vec<&str> = match m.kind {
                MetricKind::Within => m.limits.iter().map(|l| l.variable.as_str()).collect(),
                _ => m.variable.as_deref().into_iter().collect(),
            };
            for n in names {
                if !v.iter().any(|x| x == n) {
                    v.push(n.to_string());
                }
            }
        }
        v
    }

    /// The metrics' values: NaN where no sample came after the settling time.
    pub fn values(&self) -> Vec<f64> {
        (0..self.metrics.len())
            .map(|i| {
                let n = self.count[i] as f64;
                if self.count[i] == 0 {
                    return f64::NAN;
                }
                match self.metrics[i].kind {
                    MetricKind::Amplitude => (2.0 * self.sum[i] / n).sqrt(),
                    MetricKind::Rms => (self.sum[i] / n).sqrt(),
                    MetricKind::Mean | MetricKind::Within => self.sum[i] / n,
                    MetricKind::MaxAbs => self.extreme[i],
                    MetricKind::Final => self.last[i],
                    MetricKind::Percentile => percentile(&self.kept[i], self.metrics[i].p.unwrap_or(50.0)),
                    MetricKind::WindowSpread => regimes::windows(&self.kept[i], self.metrics[i].windows.unwrap_or(2)).spread,
                    MetricKind::BandFraction => {
                        let m = &self.metrics[i];
                        let dt = (self.span[i].1 - self.span[i].0) / (n - 1.0).max(1.0);
                        let [lo, hi] = m.band.unwrap_or([0.0, 0.0]);
                        regimes::band_fractions(&self.kept[i], dt, m.omega.unwrap_or(f64::NAN), &[(lo, hi)])[0]
                    }
                }
            })
            .collect()
    }
}

/// The p-th percentile (0..=100) of |x| by linear interpolation between order statistics.
pub fn percentile(xs: &[f64], p: f64) -> f64 {
    if xs.is_empty() {
        return f64::NAN;
    }
    let mut v: Vec<f64> = xs.iter().map(|x| x.abs()).collect();
    v.sort_by(f64::total_cmp);
    let r = p / 100.0 * (v.len() - 1) as f64;
    let (lo, hi) = (r.floor() as usize, r.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (r - lo as f64)
}

impl Observer for Metrics<'_> {
    fn sample(&mut self, _step: u64, time: f64, values: &[f64]) -> Result<()> {
        for (i, m) in self.metrics.iter().enumerate() {
            let x = values[self.cols[i][0]];
            self.last[i] = x;
            // Times count from the run's start (see `Shifted`).
            if time < m.settle - 1e-9 * m.settle.max(1.0) {
                continue;
            }
            self.count[i] += 1;
            match m.kind {
                MetricKind::Amplitude | MetricKind::Rms => self.sum[i] += x * x,
                MetricKind::Mean => self.sum[i] += x,
                MetricKind::MaxAbs => self.extreme[i] = self.extreme[i].max(x.abs()),
                MetricKind::Final => {}
                MetricKind::Percentile | MetricKind::WindowSpread => self.kept[i].push(x),
                MetricKind::BandFraction => {
                    self.kept[i].push(x);
                    if self.count[i] == 1 {
                        self.span[i].0 = time;
                    }
                    self.span[i].1 = time;
                }
                MetricKind::Within => {
                    let ok = m.limits.iter().zip(&self.cols[i]).all(|(l, &c)| l.holds(values[c]));
                    self.sum[i] += f64::from(u8::from(ok));
                }
            }
        }
        Ok(())
    }
}

/// The FMUs and checked plans of every configuration, loaded once for all cells.
pub struct Prepared {
    /// Per configuration, its FMUs, loaded.
    pub fmus: Vec<Vec<Fmu>>,
    /// Per configuration, its system with the configuration's start values added.
    pub specs: Vec<SystemSpec>,
    /// Per configuration, the sorted GUIDs of its FMUs (provenance).
    pub guids: Vec<Vec<String>>,
    _dirs: Vec<Option<fmi_import::archive::TempDir>>,
}

impl Study {
    /// Loads every configuration's system and FMUs, adds its start values and checks the plan of its first cell.
    pub fn prepare(&self) -> Result<Prepared> {
        let e = &self.file.experiment;
        let over = Overrides { start: e.start, stop: e.stop, step: e.step, record: Metrics::variables(&self.file.metrics) };
        let (mut fmus, mut specs, mut guids, mut dirs) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (name, sys, starts) in &self.configurations {
            let what = if name.is_empty() { sys.display().to_string() } else { format!("configuration \"{name}\" ({})", sys.display()) };
            let mut loaded = load_system(sys, &over).map_err(|e| Error::System(format!("{what}: {e}")))?;
            let f = load_fmus(&mut loaded).map_err(|e| Error::System(format!("{what}: {e}")))?;
            for (k, v) in starts {
                let v = self.start_value(&loaded.spec, &f, k, v)?;
                add_start(&mut loaded.spec, k, v)?;
            }
            // Every swept variable must exist: check the first cell's plan now.
            if let Some(cell) = self.cells.iter().find(|c| self.configurations[c.configuration].1 == *sys) {
                let spec = with_cell(&loaded.spec, &self.swept, &self.swept_units, cell, &f)?;
                let refs: Vec<&Fmu> = f.iter().collect();
                let plan = Plan::new(&refs, &spec).map_err(|e| Error::System(format!("{what}: {e}")))?;
                // Metrics are numbers: a String variable has none to give.
                for (v, name) in &plan.record {
                    if v.ty == fmi_import::md::VarType::String {
                        return Err(Error::System(format!("{what}: a metric reads \"{name}\", a String variable: metrics need numbers")));
                    }
                }
            }
            let mut g: Vec<String> = f.iter().map(|x| x.md.guid.clone()).collect();
            g.sort();
            guids.push(g);
            fmus.push(f);
            specs.push(loaded.spec);
            dirs.push(loaded.dir);
        }
        Ok(Prepared { fmus, specs, guids, _dirs: dirs })
    }
}

impl Study {
    /// A cell's system as the sweep runs it, for a caller that runs the cell itself and
    /// has loaded the FMUs already (once for many studies, say): `fmu` gives the loaded
    /// FMU for each FMU path the system names. The system keeps its own record list (the
    /// sweep records only what its metrics read); the study's experiment replaces the
    /// system's. Returns the system and the FMUs its instances index.
    pub fn cell_system<'f>(&self, cell: &Cell, fmu: &dyn Fn(&Path) -> Option<&'f Fmu>) -> Result<(SystemSpec, Vec<&'f Fmu>)> {
        let (name, sys, starts) =
            self.configurations.get(cell.configuration).ok_or_else(|| bad(&self.path, format!("cell {} has no configuration", cell.index)))?;
        let e = &self.file.experiment;
        let over = Overrides { start: e.start, stop: e.stop, step: e.step, record: vec![] };
        let what = if name.is_empty() { sys.display().to_string() } else { format!("configuration \"{name}\" ({})", sys.display()) };
        let mut loaded = load_system(sys, &over).map_err(|e| Error::System(format!("{what}: {e}")))?;
        let fmus = loaded
            .fmus
            .iter()
            .map(|p| fmu(p).ok_or_else(|| Error::System(format!("{what}: no loaded FMU was given for {}", p.display()))))
            .collect::<Result<Vec<&Fmu>>>()?;
        for (k, v) in starts {
            let v = self.start_value(&loaded.spec, &fmus, k, v)?;
            add_start(&mut loaded.spec, k, v)?;
        }
        Ok((with_cell(&loaded.spec, &self.swept, &self.swept_units, cell, &fmus)?, fmus))
    }

    /// A configuration's start value as the FMU gets it: one that names a file (a String
    /// of declared type `File`) resolves against the study's folder.
    fn start_value(&self, spec: &SystemSpec, fmus: &[impl Borrow<Fmu>], name: &str, v: &StartValue) -> Result<StartValue> {
        match v {
            StartValue::Text(t) if names_file(spec, fmus, name) => {
                let base = self.path.parent().unwrap_or(Path::new("."));
                let resolved = cosim::ssp::resolve_file_value(t, base, None).map_err(|e| bad(&self.path, format!("{name} = {e}")))?;
                Ok(StartValue::Text(resolved))
            }
            _ => Ok(v.clone()),
        }
    }
}

/// Whether `instance.variable` is a String that names a file.
fn names_file(spec: &SystemSpec, fmus: &[impl Borrow<Fmu>], name: &str) -> bool {
    let Ok((inst, var)) = split_name(name) else { return false };
    spec.instances.iter().find(|d| d.name == inst).and_then(|d| fmus[d.fmu].borrow().md.variable(&var)).is_some_and(|x| x.names_file())
}

fn add_start(spec: &mut SystemSpec, name: &str, v: StartValue) -> Result<()> {
    let (inst, var) = split_name(name)?;
    let d = spec
        .instances
        .iter_mut()
        .find(|d| d.name == inst)
        .ok_or_else(|| Error::System(format!("\"{name}\": the system has no instance \"{inst}\"")))?;
    d.start.retain(|(k, _)| *k != var);
    d.start.push((var, v));
    Ok(())
}

/// The system of a cell: its configuration's with the swept start values (whole
/// numbers for Integer and Boolean variables, such as seeds and joint cases).
/// A value given in a unit goes to the plan as text (`45.0deg`), which converts it
/// where it looks the variable up, as a start value with a unit in any file.
pub fn with_cell(spec: &SystemSpec, swept: &[String], units: &[Option<String>], cell: &Cell, fmus: &[impl Borrow<Fmu>]) -> Result<SystemSpec> {
    let mut s = spec.clone();
    for (k, (name, x)) in swept.iter().zip(&cell.values).enumerate() {
        let v = match units.get(k).cloned().flatten() {
            Some(u) => StartValue::Text(format!("{x:?}{u}")),
            None => StartValue::Real(*x),
        };
        add_start(&mut s, name, v)?;
    }
    for inst in &mut s.instances {
        type_whole_numbers(inst, &fmus[inst.fmu].borrow().md);
    }
    Ok(s)
}

/// Start values given as numbers take their variable's type from the model description:
/// a whole number for an Integer or Boolean variable becomes an integer (0 and 1 are
/// Boolean values); the plan checks the rest.
pub fn type_whole_numbers(inst: &mut cosim::spec::InstanceSpec, md: &fmi_import::md::ModelDescription) {
    for (k, v) in &mut inst.start {
        if let (Some(var), StartValue::Real(x)) = (md.variable(k), &*v) {
            if var.var_type() != fmi_import::md::VarType::Real && x.fract() == 0.0 && x.abs() < 9.0e15 {
                *v = StartValue::Int(*x as i128);
            }
        }
    }
}

/// Runs one cell: its metrics, or the error that ended it.
pub fn run_cell(study: &Study, prep: &Prepared, cell: &Cell) -> std::result::Result<Vec<f64>, String> {
    let c = cell.configuration;
    let spec = with_cell(&prep.specs[c], &study.swept, &study.swept_units, cell, &prep.fmus[c]).map_err(|e| e.to_string())?;
    let refs: Vec<&Fmu> = prep.fmus[c].iter().collect();
    let plan = Plan::new(&refs, &spec).map_err(|e| e.to_string())?;
    let names: Vec<String> = plan.record.iter().map(|r| r.1.clone()).collect();
    let mut m = Metrics::new(&study.file.metrics, &names).map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(&refs, &plan, false).map_err(|e| e.to_string())?;
    let start = plan.start;
    let mut shifted = Shifted { inner: &mut m, start };
    sim.run(&mut [&mut shifted]).map_err(|e| e.to_string())?;
    Ok(m.values())
}

/// Passes samples to the metrics with times counted from the run's start.
struct Shifted<'a, 'b> {
    inner: &'a mut Metrics<'b>,
    start: f64,
}

impl Observer for Shifted<'_, '_> {
    fn sample(&mut self, step: u64, time: f64, values: &[f64]) -> Result<()> {
        self.inner.sample(step, time - self.start, values)
    }
}

/// A results row: the cell's index, configuration and swept values, then its metrics or
/// an error (metrics NaN), formatted as `rampsim sweep` writes it.
pub fn format_row(study: &Study, cell: &Cell, result: &std::result::Result<Vec<f64>, String>) -> String {
    let mut b = zmij::Buffer::new();
    let mut s = format!("{},{}", cell.index, quote(&study.configurations[cell.configuration].0));
    for x in &cell.values {
        s.push(',');
        s.push_str(b.format(*x));
    }
    match result {
        Ok(v) => {
            for x in v {
                s.push(',');
                s.push_str(b.format(*x));
            }
            s.push(',');
        }
        Err(e) => {
            for _ in &study.file.metrics {
                s.push_str(",NaN");
            }
            s.push(',');
            s.push_str(&quote(e));
        }
    }
    s
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
    } else {
        s.to_string()
    }
}

/// The number of fields of a CSV row, with quoted fields (which may hold commas).
fn csv_fields(line: &str) -> usize {
    let (mut n, mut quoted) = (1, false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => n += 1,
            _ => {}
        }
    }
    n
}

/// The study hash a provenance file names, if it is JSON that names one.
pub fn provenance_hash(text: &str) -> Option<String> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    v.get("study_hash_sha256")?.as_str().map(str::to_string)
}

/// The cells already in a results file, for resuming, after checking that the file is this
/// study's: its header, the study hash its provenance names (a file from another version
/// of the study is refused, not trusted), and every complete row (a number of fields that
/// fits the header, the index of a cell of the study, named once). A last line cut off by
/// an interrupted write has no end of line: it is run again.
pub fn done_cells(study: &Study, path: &Path) -> Result<std::collections::HashSet<usize>> {
    let mut done = std::collections::HashSet::new();
    let text = match fmi_import::archive::read_text(path, fmi_import::archive::MAX_RESULTS, "results table") {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(done),
        Err(e) => return Err(io(format!("reading {}", path.display()))(e)),
    };
    let header = study.header().join(",");
    let mut lines = text.lines();
    if lines.next() != Some(header.as_str()) {
        return Err(bad(path, "exists with other columns than this study's: remove it or choose another --output-file"));
    }
    let complete = if text.ends_with('\n') { &text[..] } else { &text[..text.rfind('\n').map_or(0, |i| i + 1)] };
    let rows = complete.lines().skip(1).count();
    if rows > 0 {
        let prov = provenance_path(path);
        let written_by = fmi_import::archive::read_text(&prov, fmi_import::archive::MAX_DESCRIPTION, "provenance file").ok();
        match written_by.as_deref().map(provenance_hash) {
            Some(Some(h)) if h == study.hash => {}
            Some(Some(h)) => {
                return Err(bad(
                    path,
                    format!(
                        "holds results of another version of the study (its provenance names study hash {h}, the study now hashes to {}): \
                            its rows would not be this study's; remove it or choose another --output-file",
                        study.hash
                    ),
                ))
            }
            _ => {
                return Err(bad(
                    path,
                    format!(
                        "has rows but no provenance ({}) naming the study that wrote them: remove it or choose another \
                        --output-file",
                        prov.display()
                    ),
                ))
            }
        }
    }
    let fields = study.header().len();
    for (k, l) in complete.lines().enumerate().skip(1) {
        let line = k + 1;
        let cell = l.split(',').next().and_then(|c| c.parse::<usize>().ok());
        let Some(cell) = cell.filter(|_| csv_fields(l) == fields) else {
            return Err(bad(
                path,
                format!("line {line} is not a row of this study's table ({fields} fields, the cell's index first): repair or remove it"),
            ));
        };
        if cell >= study.cells.len() {
            return Err(bad(path, format!("line {line} is a row of cell {cell}, but the study has {} cells", study.cells.len())));
        }
        if !done.insert(cell) {
            return Err(bad(path, format!("line {line} repeats cell {cell}")));
        }
    }
    Ok(done)
}

/// Puts the rows of a results file in cell order (a resume after `--cells` appends earlier
/// cells after later ones), through a temporary file renamed over it.
pub fn sort_rows(path: &Path) -> Result<()> {
    let text =
        fmi_import::archive::read_text(path, fmi_import::archive::MAX_RESULTS, "results table").map_err(io(format!("reading {}", path.display())))?;
    let mut lines = text.lines();
    let Some(header) = lines.next() else { return Ok(()) };
    let key = |l: &str| l.split(',').next().and_then(|c| c.parse::<usize>().ok()).unwrap_or(usize::MAX);
    let mut rows: Vec<&str> = lines.collect();
    if rows.windows(2).all(|w| key(w[0]) <= key(w[1])) {
        return Ok(());
    }
    rows.sort_by_key(|l| key(l));
    let mut out = String::with_capacity(text.len());
    out.push_str(header);
    out.push('\n');
    for r in rows {
        out.push_str(r);
        out.push('\n');
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".sorting");
    let tmp = PathBuf::from(tmp);
    fmi_import::files::write(&tmp, out, "results table").map_err(io(format!("writing {}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(io(format!("renaming {} to {}", tmp.display(), path.display())))
}

/// Takes the writer's lock of a results table (created if missing), which goes with the
/// returned file and with the process however it ends: every writer and every rewrite of
/// the table (a resume, `--check`'s sort) holds it, so that no rename replaces the file
/// under a sweep that appends to it.
pub fn lock_table(out: &Path) -> Result<std::fs::File> {
    let lock = fmi_import::files::append(out, "results table").map_err(io(format!("opening {}", out.display())))?;
    if lock.try_lock().is_err() {
        return Err(bad(out, "another sweep is writing this file: wait for it or choose another --output-file"));
    }
    Ok(lock)
}

/// Runs the cells not yet in `out` on `jobs` threads, appending rows in cell order as they
/// complete in order; `progress` is told of each finished cell. Returns (run, failed).
pub fn sweep(
    study: &Study,
    out: &Path,
    jobs: usize,
    cells_only: Option<&[usize]>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(usize, usize)> {
    use std::io::Write;
    let prep = study.prepare()?;
    let header = study.header().join(",");
    // One writer at a time: the table stays locked while this sweep writes it (the lock
    // goes with the process, however it ends).
    let lock = lock_table(out)?;
    let fresh = lock.metadata().map(|m| m.len() == 0).unwrap_or(false);
    let done = if fresh { Default::default() } else { done_cells(study, out)? };
    if !fresh {
        let first = fmi_import::archive::read_text(out, fmi_import::archive::MAX_RESULTS, "results table")
            .map_err(io(format!("reading {}", out.display())))?;
        // Drop a cut-off last line before appending.
        if !first.ends_with('\n') {
            let keep = first.rfind('\n').map_or(0, |i| i + 1);
            fmi_import::files::write(out, &first[..keep], "results table").map_err(io(format!("writing {}", out.display())))?;
        }
    }
    let todo: Vec<&Cell> = study.cells.iter().filter(|c| !done.contains(&c.index) && cells_only.is_none_or(|o| o.contains(&c.index))).collect();
    let mut file = fmi_import::files::append(out, "results table").map_err(io(format!("opening {}", out.display())))?;
    if fresh {
        writeln!(file, "{header}").map_err(io(format!("writing {}", out.display())))?;
        write_provenance(study, &prep, out)?;
    }
    let total = todo.len();
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().map_err(|e| Error::System(format!("starting {jobs} threads: {e}")))?;
    let (tx, rx) = std::sync::mpsc::channel::<(usize, String, bool)>();
    let mut failed = 0;
    let mut written = 0;
    let result = std::thread::scope(|s| -> Result<()> {
        let prep = &prep;
        let todo = &todo;
        s.spawn(move || {
            pool.install(|| {
                use rayon::prelude::*;
                todo.par_iter().enumerate().for_each_with(tx, |tx, (k, cell)| {
                    if cosim::interrupt::requested() {
                        return;
                    }
                    let r = run_cell(study, prep, cell);
                    // A cell cut short by the interrupt is no result: it is not written,
                    // and a resume runs it again.
                    if r.is_err() && cosim::interrupt::requested() {
                        return;
                    }
                    let _ = tx.send((k, format_row(study, cell, &r), r.is_err()));
                });
            });
        });
        // Rows go out in cell order: a finished cell waits for those before it.
        let mut pending: BTreeMap<usize, (String, bool)> = BTreeMap::new();
        let mut next = 0;
        for (k, row, err) in rx {
            pending.insert(k, (row, err));
            while let Some((row, err)) = pending.remove(&next) {
                writeln!(file, "{row}").map_err(io(format!("writing {}", out.display())))?;
                file.flush().map_err(io(format!("writing {}", out.display())))?;
                failed += usize::from(err);
                written += 1;
                next += 1;
                progress(written, total);
            }
        }
        Ok(())
    });
    result?;
    if cosim::interrupt::requested() && written < total {
        return Err(Error::SweepInterrupted { cells: written, total });
    }
    drop(file);
    sort_rows(out)?;
    drop(lock);
    Ok((written, failed))
}

/// A self-contained copy of a study for machines that share no folder with this one: a
/// zip of `study.toml` (its systems renamed to the archives beside it, its tables
/// inlined as rows) and `system-<i>.ssp` per configuration (the system with its FMUs).
/// Running the copy gives the same rows as the original.
pub fn bundle(study: &Study, out: &Path) -> Result<()> {
    use std::io::Write;
    let text = fmi_import::archive::read_text(&study.path, fmi_import::archive::MAX_DESCRIPTION, "study file")
        .map_err(io(format!("reading {}", study.path.display())))?;
    let mut doc: toml::Table = toml::from_str(&text).map_err(|e| bad(&study.path, e))?;
    let base = study.path.parent().unwrap_or(Path::new("."));
    if doc.contains_key("system") {
        doc.insert("system".into(), toml::Value::String("system-0.ssp".into()));
    }
    // Per configuration, its start values that name files: they travel inside its system
    // archive (resolved against the study, packed with the system), not in the study.
    let mut file_starts: Vec<Vec<(String, StartValue)>> = vec![vec![]; study.configurations.len()];
    let mut loaded_systems = Vec::new();
    for (i, (_, sys, starts)) in study.configurations.iter().enumerate() {
        let mut loaded = load_system(sys, &Overrides::default())?;
        let fmus = load_fmus(&mut loaded)?;
        for (k, v) in starts {
            if matches!(v, StartValue::Text(_)) && names_file(&loaded.spec, &fmus, k) {
                let resolved = study.start_value(&loaded.spec, &fmus, k, v)?;
                add_start(&mut loaded.spec, k, resolved)?;
                file_starts[i].push((k.clone(), v.clone()));
            }
        }
        loaded_systems.push((loaded, fmus));
    }
    if let Some(toml::Value::Array(cs)) = doc.get_mut("configuration") {
        for (i, c) in cs.iter_mut().enumerate() {
            if let Some(t) = c.as_table_mut() {
                t.insert("system".into(), toml::Value::String(format!("system-{i}.ssp")));
                if let Some(toml::Value::Table(st)) = t.get_mut("start") {
                    for (k, _) in &file_starts[i] {
                        st.remove(k);
                    }
                }
            }
        }
    }
    if let Some(toml::Value::Array(sw)) = doc.get_mut("sweep") {
        for (s, def) in sw.iter_mut().zip(&study.file.sweeps) {
            if let (Some(t), true) = (s.as_table_mut(), def.table.is_some()) {
                let sets = def.sets(base, &study.path)?;
                t.remove("table");
                let rows = sets.into_iter().map(|r| toml::Value::Array(r.into_iter().map(toml::Value::Float).collect())).collect();
                t.insert("rows".into(), toml::Value::Array(rows));
            }
        }
    }
    let tmp = std::env::temp_dir().join(format!("rampsim-bundle-{}-{}", std::process::id(), study.hash));
    std::fs::create_dir_all(&tmp).map_err(io(format!("creating {}", tmp.display())))?;
    let mut archives = Vec::new();
    for (i, (loaded, fmus)) in loaded_systems.iter().enumerate() {
        let d = cosim::ssp::Described { spec: &loaded.spec, fmus: &loaded.fmus, mds: fmus.iter().map(|f| &f.md).collect() };
        let p = tmp.join(format!("system-{i}.ssp"));
        cosim::ssp::write_archive(&p, &format!("system-{i}"), &d)?;
        archives.push(p);
    }
    let body = toml::to_string(&doc).map_err(|e| Error::System(format!("writing the bundled study: {e}")))?;
    let write = || -> std::io::Result<()> {
        let mut z = zip::ZipWriter::new(fmi_import::files::create(out, "bundle")?);
        let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
        z.start_file("study.toml", opts)?;
        z.write_all(body.as_bytes())?;
        for (i, p) in archives.iter().enumerate() {
            z.start_file(format!("system-{i}.ssp"), opts)?;
            std::io::copy(&mut fmi_import::files::open_read(p, "system archive")?, &mut z)?;
        }
        z.finish()?;
        Ok(())
    };
    let r = write().map_err(io(format!("writing {}", out.display())));
    let _ = std::fs::remove_dir_all(&tmp);
    r
}

/// What a distributed engine needs to know of a study, as JSON: the table's header, the
/// number of cells, and the provenance.
pub fn describe(study: &Study) -> Result<String> {
    let prep = study.prepare()?;
    let guids: serde_json::Map<String, serde_json::Value> =
        study.configurations.iter().enumerate().map(|(i, (n, _, _))| (n.clone(), serde_json::json!(prep.guids[i]))).collect();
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
fn write_provenance(study: &Study, prep: &Prepared, out: &Path) -> Result<()> {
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
    let text = serde_json::to_string_pretty(&p).map_err(|e| Error::System(format!("writing the provenance: {e}")))? + "\n";
    let path = provenance_path(out);
    fmi_import::files::write(&path, text, "provenance file").map_err(io(format!("writing {}", path.display())))
}

/// The provenance file of the results table `out`: `OUT.provenance.json` beside it.
pub fn provenance_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".provenance.json");
    PathBuf::from(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_study_hash_is_sha256_and_covers_every_named_file() {
        let d = std::env::temp_dir().join(format!("study-hash-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("mkdir");
        let table = d.join("table.csv");
        std::fs::write(&table, "hs\n1\n").expect("write");
        let a = study_hash(b"study", std::slice::from_ref(&table)).expect("hash");
        assert_eq!(a.len(), 64);
        std::fs::write(&table, "hs\n2\n").expect("write");
        let b = study_hash(b"study", std::slice::from_ref(&table)).expect("hash");
        assert_ne!(a, b, "editing a sweep table must change the hash");
        // Where one file ends and the next begins is part of the hash.
        assert_ne!(study_hash(b"ab", &[]).expect("hash"), study_hash(b"a", &[]).expect("hash"));
        let missing = d.join("gone.csv");
        let e = study_hash(b"study", &[missing]).unwrap_err().to_string();
        assert!(e.contains("gone.csv"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_file_a_start_value_names_is_in_the_hash_and_header_names_are_not_metrics() {
        let d = std::env::temp_dir().join(format!("study-db-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("mkdir");
        std::fs::write(d.join("sys.toml"), "").expect("write");
        std::fs::write(d.join("db.json"), "{\"name\": \"a\"}").expect("write");
        let study = d.join("study.toml");
        let metric = "[[metric]]\nname = \"m\"\nkind = \"final\"\nvariable = \"plant.ramp.pitch\"\n";
        std::fs::write(&study, format!("system = \"sys.toml\"\nstart = {{ \"plant.hydro.tcraft.database\" = \"db.json\" }}\n{metric}"))
            .expect("write");
        let a = Study::read(&study).expect("read").hash;
        std::fs::write(d.join("db.json"), "{\"name\": \"b\"}").expect("write");
        let b = Study::read(&study).expect("read").hash;
        assert_ne!(a, b, "a changed database must change the study's hash, so that a resume refuses the old rows");
        for name in ["cell", "configuration", "error", "plant.wave.amplitude"] {
            let body = format!(
                "system = \"sys.toml\"\n[[sweep]]\nvariables = [\"plant.wave.amplitude\"]\nvalues = [0.1]\n{}",
                metric.replace("name = \"m\"", &format!("name = \"{name}\""))
            );
            std::fs::write(&study, body).expect("write");
            let e = Study::read(&study).err().expect("refused").to_string();
            assert!(e.contains(&format!("metric name \"{name}\" is already a column of the table")), "{e}");
        }
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn top_level_start_values_reach_every_configuration_and_its_own_win() {
        let d = std::env::temp_dir().join(format!("study-start-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("mkdir");
        std::fs::write(d.join("sys.toml"), "").expect("write");
        let study = d.join("study.toml");
        let body = r#"start = { "plant.jointCase" = 2, "plant.wave.amplitude" = 0.3 }
[[configuration]]
name = "a"
system = "sys.toml"
[[configuration]]
name = "b"
system = "sys.toml"
start = { "plant.jointCase" = 3 }
[[metric]]
name = "m"
kind = "final"
variable = "plant.ramp.pitch"
"#;
        std::fs::write(&study, body).expect("write");
        let s = Study::read(&study).expect("read");
        let get = |c: usize, k: &str| s.configurations[c].2.iter().filter(|(n, _)| n == k).map(|(_, v)| v.clone()).collect::<Vec<_>>();
        assert!(matches!(get(0, "plant.jointCase").as_slice(), [StartValue::Int(2)]));
        assert!(matches!(get(1, "plant.jointCase").as_slice(), [StartValue::Int(3)]), "the configuration's own value wins, set once");
        assert!(matches!(get(1, "plant.wave.amplitude").as_slice(), [StartValue::Real(x)] if *x == 0.3));
        std::fs::write(&study, body.replace("\"plant.wave.amplitude\"", "\"amplitude\"")).expect("write");
        let e = Study::read(&study).err().expect("a start value without an instance is refused").to_string();
        assert!(e.contains("start") && e.contains("amplitude"), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }

    fn metric(kind: MetricKind, settle: f64) -> Metric {
        Metric {
            name: "m".into(),
            kind,
            variable: Some("x".into()),
            settle,
            p: Some(90.0),
            limits: vec![],
            windows: Some(4),
            omega: Some(0.7),
            band: Some([0.75, 1.5]),
        }
    }

    /// Streams x(t) = a sin(ω t) + b sampled every h up to `t_end` into the metrics.
    fn stream(ms: &[Metric], a: f64, b: f64, t_end: f64) -> Vec<f64> {
        let names = vec!["x".to_string(), "y".to_string()];
        let mut m = Metrics::new(ms, &names).unwrap();
        let (w, h) = (0.7, 0.01);
        let n = (t_end / h).round() as u64;
        for i in 0..=n {
            let t = i as f64 * h;
            let x = a * (w * t).sin() + b;
            m.sample(i, t, &[x, (w * t).cos()]).unwrap();
        }
        m.values()
    }

    #[test]
    fn metrics_of_a_sine_match_the_closed_forms() {
        // Over whole periods: amplitude a, RMS a/√2, mean b, max |x| a, final value.
        let period = 2.0 * std::f64::consts::PI / 0.7;
        let t_end = 50.0 * period;
        let ms = [
            metric(MetricKind::Amplitude, 0.0),
            metric(MetricKind::Rms, 0.0),
            metric(MetricKind::MaxAbs, 0.0),
            metric(MetricKind::Mean, 0.0),
            metric(MetricKind::Final, 0.0),
            metric(MetricKind::Percentile, 0.0),
        ];
        let v = stream(&ms, 2.0, 0.0, t_end);
        assert!((v[0] - 2.0).abs() < 1e-3, "amplitude {}", v[0]);
        assert!((v[1] - 2.0 / 2f64.sqrt()).abs() < 1e-3, "rms {}", v[1]);
        assert!((v[2] - 2.0).abs() < 1e-4, "max {}", v[2]);
        assert!(v[3].abs() < 1e-3, "mean {}", v[3]);
        let t_last = (t_end / 0.01).round() * 0.01;
        assert!((v[4] - 2.0 * (0.7 * t_last).sin()).abs() < 1e-9, "final {}", v[4]);
        // |a sin| exceeds a sin(π/2 · 0.9) a tenth of the time: its 90th percentile.
        assert!((v[5] - 2.0 * (std::f64::consts::FRAC_PI_2 * 0.9).sin()).abs() < 2e-3, "p90 {}", v[5]);
        // A mean offset: the mean metric finds it.
        assert!((stream(&[metric(MetricKind::Mean, 0.0)], 1.0, 0.25, t_end)[0] - 0.25).abs() < 1e-3);
        // A steady sine: its windows agree and all its power is at ω (the band 0.75–1.5 ω).
        let r = stream(&[metric(MetricKind::WindowSpread, 0.0), metric(MetricKind::BandFraction, 0.0)], 2.0, 0.0, t_end);
        assert!(r[0] < 1e-3, "window spread {}", r[0]);
        assert!((r[1] - 1.0).abs() < 0.01, "band fraction {}", r[1]);
    }

    #[test]
    fn fraction_within_limits_of_a_known_signal() {
        // |sin| ≤ 0.5 for a third of the time; cos ≥ 0 for half; both hold for a sixth.
        let period = 2.0 * std::f64::consts::PI / 0.7;
        let t_end = 40.0 * period;
        let lim = |v: &str, max_abs: Option<f64>, min: Option<f64>| Limit { variable: v.into(), max_abs, min, max: None };
        let within = |limits: Vec<Limit>| Metric {
            name: "w".into(),
            kind: MetricKind::Within,
            variable: None,
            settle: 0.0,
            p: None,
            limits,
            windows: None,
            omega: None,
            band: None,
        };
        let one = stream(&[within(vec![lim("x", Some(0.5), None)])], 1.0, 0.0, t_end)[0];
        assert!((one - 1.0 / 3.0).abs() < 2e-3, "{one}");
        let both = stream(&[within(vec![lim("x", Some(0.5), None), lim("y", None, Some(0.0))])], 1.0, 0.0, t_end)[0];
        assert!((both - 1.0 / 6.0).abs() < 2e-3, "{both}");
    }

    #[test]
    fn the_settling_time_is_left_out() {
        // x = 5 before t = 10, then a unit sine: the max after settling is 1.
        let names = vec!["x".to_string()];
        let ms = [metric(MetricKind::MaxAbs, 10.0)];
        let mut m = Metrics::new(&ms, &names).unwrap();
        for i in 0..=2000 {
            let t = i as f64 * 0.01;
            m.sample(i, t, &[if t < 10.0 { 5.0 } else { (t - 10.0).sin() }]).unwrap();
        }
        assert!((m.values()[0] - 1.0).abs() < 1e-3);
        assert!(percentile(&[], 50.0).is_nan());
    }
}
