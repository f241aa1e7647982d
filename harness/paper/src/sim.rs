//! Running the project's FMUs through the harness library (the project's own master).

use anyhow::{Context, Result};
use cosim::execution::Simulation;
use cosim::observer::TimeSeries;
use cosim::plan::Plan;
use cosim::spec::StartValue;
use cosim::Fmu;
use std::path::Path;

/// The three FMUs of the project, loaded once and shared by every run and thread.
pub struct Fmus {
    pub plant: Fmu,
    pub es: Fmu,
    pub lqr: Fmu,
}

impl Fmus {
    pub fn load(dir: &Path) -> Result<Self> {
        let load = |n: &str| {
            Fmu::load(&dir.join(format!("{n}.fmu"))).with_context(|| format!("loading {n}.fmu"))
        };
        Ok(Fmus {
            plant: load("ShipRampShip")?,
            es: load("ExtremumSeeking")?,
            lqr: load("FinLqr")?,
        })
    }
}

/// Start values as numbers; `run` types them by each FMU's model description (whole
/// numbers for Integer parameters, 0 and 1 for Boolean ones).
pub fn starts(list: &[(&str, f64)]) -> Vec<(String, StartValue)> {
    list.iter().map(|(k, v)| (k.to_string(), StartValue::Real(*v))).collect()
}

/// Recorded columns of a run, read by name.
pub struct Series {
    data: TimeSeries,
    pub time: Vec<f64>,
    /// Set when an FMU ended the run itself (fmi2Discard).
    pub stopped: Option<String>,
    /// The stop time the run was given \[s\].
    pub stop: f64,
}

impl Series {
    /// The columns of recorded variables, by the names they were recorded under.
    pub fn cols<const N: usize>(&self, names: [&str; N]) -> Result<[&[f64]; N]> {
        let mut out: [&[f64]; N] = [&[]; N];
        for (o, n) in out.iter_mut().zip(names) {
            *o = self.data.col(n)?;
        }
        Ok(out)
    }
    /// One column by name.
    pub fn col(&self, name: &str) -> Result<&[f64]> {
        Ok(self.data.col(name)?)
    }
    /// Indices of samples with time in [t0, t1].
    pub fn window(&self, t0: f64, t1: f64) -> std::ops::Range<usize> {
        let a = self.time.partition_point(|&t| t < t0);
        let b = self.time.partition_point(|&t| t <= t1);
        a..b
    }
}

/// A paper study: `studies/paper/NAME.toml`, read by the study engine. Its cells are the
/// study's runs; `rampsim sweep` runs the same file and tabulates its metrics.
pub struct PaperStudy {
    pub study: cosim_study::Study,
}

/// How to run a cell beyond what its study file says.
#[derive(Default)]
pub struct RunOpts {
    /// Start values (`instance.variable`) that replace the cell's.
    pub starts: Vec<(String, StartValue)>,
    /// A stop time in place of the study's (the quick job's shorter runs).
    pub stop: Option<f64>,
    /// Keep every `every`-th step (not the initial point); 0 and 1 keep every step.
    pub every: usize,
    /// Inputs of the first instance from a table (time, then one column per input).
    pub input: Option<cosim::csv::InputTable>,
}

impl RunOpts {
    /// Start values as numbers; the run types them by each FMU's model description (whole
    /// numbers for Integer parameters, 0 and 1 for Boolean ones).
    pub fn starts(list: &[(&str, f64)]) -> Self {
        RunOpts { starts: starts(list), ..Default::default() }
    }
    /// With `stop` as the stop time in place of the study's.
    pub fn stop_at(mut self, stop: f64) -> Self {
        self.stop = Some(stop);
        self
    }
    /// With `quick` as the stop time in the quick job; the study's own otherwise.
    pub fn quick_stop(mut self, scale: crate::Scale, quick: f64) -> Self {
        if scale.quick {
            self.stop = Some(quick);
        }
        self
    }
    /// Keeping every `every`-th step.
    pub fn every(mut self, every: usize) -> Self {
        self.every = every;
        self
    }
    /// With the inputs of the first instance from a table.
    pub fn input(mut self, input: cosim::csv::InputTable) -> Self {
        self.input = Some(input);
        self
    }
}

/// Run options setting the plant's wave amplitude `a` and `extra` start values of the
/// plant (named without the instance).
pub fn plant_opts(a: f64, extra: &[(&str, f64)]) -> RunOpts {
    let mut st = vec![("plant.wave.amplitude".to_string(), StartValue::Real(a))];
    st.extend(extra.iter().map(|(k, v)| (format!("plant.{k}"), StartValue::Real(*v))));
    RunOpts { starts: st, ..Default::default() }
}

impl PaperStudy {
    /// Reads `studies/paper/NAME.toml`.
    pub fn read(name: &str) -> Result<Self> {
        Self::read_with(name, |_| {})
    }

    /// Reads `studies/paper/NAME.toml` and changes it (the quick job's smaller grids) before
    /// its cells are laid out.
    pub fn read_with(name: &str, edit: impl FnOnce(&mut cosim_study::StudyFile)) -> Result<Self> {
        let path = crate::root().join("studies/paper").join(format!("{name}.toml"));
        let study = cosim_study::Study::read_with(&path, edit)
            .with_context(|| format!("reading the paper study {}", path.display()))?;
        Ok(PaperStudy { study })
    }

    /// The cells of configuration `name`, in order.
    pub fn cells_of(&self, name: &str) -> Result<Vec<&cosim_study::Cell>> {
        let c = self.study.configurations.iter().position(|c| c.0 == name);
        let c = c.with_context(|| {
            format!("{} has no configuration \"{name}\"", self.study.path.display())
        })?;
        Ok(self.study.cells.iter().filter(|x| x.configuration == c).collect())
    }

    /// The first cell of configuration `name` (the one cell of a study without sweeps).
    pub fn cell(&self, name: &str) -> Result<&cosim_study::Cell> {
        self.cells_of(name)?.first().copied().with_context(|| {
            format!("{}: configuration \"{name}\" has no cells", self.study.path.display())
        })
    }

    /// The one cell of a study that has one system and no sweeps.
    pub fn only(&self) -> Result<&cosim_study::Cell> {
        self.study
            .cells
            .first()
            .with_context(|| format!("{} has no cells", self.study.path.display()))
    }

    /// A start value a configuration's table sets as a number (`plant.wave.amplitude`, say).
    pub fn start_of(&self, cell: &cosim_study::Cell, name: &str) -> Result<f64> {
        let (conf, _, starts) = &self.study.configurations[cell.configuration];
        match starts.iter().find(|(k, _)| k == name).map(|(_, v)| v) {
            Some(StartValue::Real(x)) => Ok(*x),
            Some(StartValue::Int(i)) => Ok(*i as f64),
            _ => anyhow::bail!(
                "{}: configuration \"{conf}\" sets no number {name}",
                self.study.path.display()
            ),
        }
    }

    /// The system of one cell with `opts` applied (its start values, stop time and input
    /// table), and the FMUs it runs.
    fn system<'f>(
        &self,
        fmus: &'f Fmus,
        cell: &cosim_study::Cell,
        opts: RunOpts,
    ) -> Result<(cosim::spec::SystemSpec, Vec<&'f Fmu>)> {
        let pick = |p: &Path| -> Option<&'f Fmu> {
            match p.file_name()?.to_str()? {
                "ShipRampShip.fmu" => Some(&fmus.plant),
                "ExtremumSeeking.fmu" => Some(&fmus.es),
                "FinLqr.fmu" => Some(&fmus.lqr),
                _ => None,
            }
        };
        let (mut system, refs) = self.study.cell_system(cell, &pick)?;
        for (k, v) in opts.starts {
            let (inst, var) = cosim::spec::split_name(&k)?;
            let d = system
                .instances
                .iter_mut()
                .find(|d| d.name == inst)
                .with_context(|| format!("no instance \"{inst}\" for {k}"))?;
            d.start.retain(|(n, _)| *n != var);
            d.start.push((var, v));
            cosim_study::type_whole_numbers(d, &refs[d.fmu].md);
        }
        if let Some(stop) = opts.stop {
            system.experiment.stop = stop;
        }
        system.input_table = opts.input;
        Ok((system, refs))
    }

    /// Runs one cell through the harness's one run loop with the FMUs loaded once. An
    /// FMU's error is an error here too; an FMU ending the run itself leaves `stopped` set.
    pub fn run(&self, fmus: &Fmus, cell: &cosim_study::Cell, opts: RunOpts) -> Result<Series> {
        let every = opts.every;
        let (system, refs) = self.system(fmus, cell, opts)?;
        let plan = Plan::new(&refs, &system)?;
        let mut sim = Simulation::new(&refs, &plan, false)?;
        let mut data = TimeSeries::new(every.max(1) as u64, false);
        let summary = sim.run(&mut [&mut data])?;
        let time = std::mem::take(&mut data.time);
        Ok(Series { data, time, stopped: summary.ended_early, stop: plan.stop })
    }

    /// Runs one cell recording every output into the CSV `path`, as `rampsim run` writes it.
    /// An FMU's error ends the run with the rows so far kept, and is returned.
    pub fn write_csv(
        &self,
        fmus: &Fmus,
        cell: &cosim_study::Cell,
        opts: RunOpts,
        path: &Path,
    ) -> Result<CsvRun> {
        let (mut system, refs) = self.system(fmus, cell, opts)?;
        system.record.clear();
        let plant = system
            .instances
            .iter()
            .find(|d| refs[d.fmu].md.model_identifier().ok() == Some("ShipRampShip"));
        let plant_starts = plant
            .map(|d| d.start.iter().map(|(n, v)| format!("{n}={}", start_text(v))).collect())
            .unwrap_or_default();
        let plan = Plan::new(&refs, &system)?;
        let mut sim = Simulation::new(&refs, &plan, false)?;
        let header: Vec<String> = plan.record.iter().map(|r| r.1.clone()).collect();
        let mut csv = cosim::csv::CsvWriter::create(Some(path), &header)?;
        let failed = match sim.run(&mut [&mut csv]) {
            Ok(s) => s.ended_early,
            Err(e) => Some(format!("{e:#}")),
        };
        Ok(CsvRun { plant_starts, failed })
    }
}

/// A run written as a CSV: the plant's start values (`NAME=VALUE`, as `--start-value`
/// takes them) and why the run ended early, if it did.
pub struct CsvRun {
    pub plant_starts: Vec<String>,
    pub failed: Option<String>,
}

/// A start value as its text on a command line.
fn start_text(v: &StartValue) -> String {
    match v {
        StartValue::Bool(b) => b.to_string(),
        StartValue::Int(i) => i.to_string(),
        StartValue::Real(x) => x.to_string(),
        StartValue::Text(t) => t.clone(),
    }
}

/// sqrt(2 · mean(y²)): the ES FMU's amplitude detector at steady state.
pub fn amplitude(y: &[f64]) -> f64 {
    if y.is_empty() {
        return f64::NAN;
    }
    (2.0 * y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt()
}

/// Population standard deviation.
pub fn std_dev(y: &[f64]) -> f64 {
    let m = mean(y);
    (y.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / y.len().max(1) as f64).sqrt()
}

/// Runs `f` on every item on all cores, in order of the items, with a progress bar.
pub fn par_map<T: Sync, R: Send>(items: &[T], label: &str, f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    use rayon::prelude::*;
    let bar = cosim_study::progress::Bar::new("paper", label, "runs", items.len(), false);
    // rayon keeps the order of the items in the results.
    let out = items
        .par_iter()
        .map(|item| {
            let r = f(item);
            bar.inc();
            r
        })
        .collect();
    bar.finish();
    out
}

pub fn max_abs(y: &[f64]) -> f64 {
    y.iter().fold(0.0, |m, v| m.max(v.abs()))
}

pub fn mean(y: &[f64]) -> f64 {
    y.iter().sum::<f64>() / y.len().max(1) as f64
}

/// (max − min)/2.
pub fn half_range(y: &[f64]) -> f64 {
    let (lo, hi) =
        y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    (hi - lo) / 2.0
}
