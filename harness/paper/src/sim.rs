//! Running the project's FMUs through the harness library (the project's own master).

use anyhow::{Context, Result};
use cosim::execution::Simulation;
use cosim::observer::TimeSeries;
use cosim::plan::Plan;
use cosim::spec::{Algorithm, Connection, ExperimentSpec, StartValue, SystemSpec};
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
        let load = |n: &str| Fmu::load(&dir.join(format!("{n}.fmu"))).with_context(|| format!("loading {n}.fmu"));
        Ok(Fmus { plant: load("ShipRampShip")?, es: load("ExtremumSeeking")?, lqr: load("FinLqr")? })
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

/// An instance of a run: its name, FMU and start values.
pub type InstanceSpec<'a> = (&'a str, &'a Fmu, Vec<(String, StartValue)>);

/// What to run.
pub struct RunSpec<'a> {
    pub instances: Vec<InstanceSpec<'a>>,
    pub connections: Vec<(&'a str, &'a str)>,
    pub record: Vec<&'a str>,
    pub stop: f64,
    pub step: f64,
    pub order: Option<Vec<&'a str>>,
    /// Keep every `every`-th step (not the initial point).
    pub every: usize,
    /// Inputs of the first instance from a table (time, then one column per input).
    pub input: Option<cosim::csv::InputTable>,
}

/// Runs through the harness's one run loop. An FMU's error is an error here too; an FMU
/// ending the run itself leaves `stopped` set.
pub fn run(spec: &RunSpec) -> Result<Series> {
    let fmus: Vec<&Fmu> = spec.instances.iter().map(|i| i.1).collect();
    let instances = spec
        .instances
        .iter()
        .enumerate()
        .map(|(k, (n, fmu, s))| {
            let mut inst = cosim::spec::InstanceSpec { name: n.to_string(), fmu: k, start: s.clone() };
            cosim_study::type_whole_numbers(&mut inst, &fmu.md);
            inst
        })
        .collect();
    let connections = spec.connections.iter().map(|(a, b)| Connection::between(a, b)).collect::<cosim::Result<Vec<_>>>()?;
    let (algorithm, order): (Algorithm, Vec<String>) = match &spec.order {
        Some(o) => (Algorithm::GaussSeidel, o.iter().map(|s| s.to_string()).collect()),
        None => (Algorithm::Jacobi, vec![]),
    };
    let system = SystemSpec {
        instances,
        connections,
        record: spec.record.iter().map(|s| s.to_string()).collect(),
        experiment: ExperimentSpec { start: 0.0, stop: spec.stop, step: spec.step, algorithm, order },
        input_table: spec.input.clone(),
    };
    let plan = Plan::new(&fmus, &system)?;
    let mut sim = Simulation::new(&fmus, &plan, false)?;
    let mut data = TimeSeries::new(spec.every as u64, false);
    let summary = sim.run(&mut [&mut data])?;
    let time = std::mem::take(&mut data.time);
    Ok(Series { data, time, stopped: summary.ended_early })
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
    let bar = indicatif::ProgressBar::new(items.len() as u64);
    let style = format!("paper: {label} {{bar:40}} {{pos}}/{{len}} runs, eta {{eta}}");
    bar.set_style(indicatif::ProgressStyle::with_template(&style).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
    // rayon keeps the order of the items in the results.
    let out = items
        .par_iter()
        .map(|item| {
            let r = f(item);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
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
    let (lo, hi) = y.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    (hi - lo) / 2.0
}
