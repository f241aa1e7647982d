//! Observers of an execution, as libcosim has them: each is told the recorded columns,
//! then every sample and the progress, and is finished when the run ends (also when it
//! fails, so what was written stays). An in-memory time series is the one here; the CSV
//! writer (`crate::csv`) is one too.

use crate::error::{Error, Result};

/// What a recorded column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnKind {
    /// A Real.
    Number,
    /// An Integer or Boolean: a whole number.
    Whole,
    /// A String (its value in a sample is NaN; the text comes by `sample_texts`).
    Text,
}

/// What receives a run's output: told the recorded columns, then given every sample and the progress, and finished at the end.
pub trait Observer {
    /// The names of the recorded columns, once before the first sample.
    fn columns(&mut self, _names: &[String]) -> Result<()> {
        Ok(())
    }
    /// What each recorded column holds, once before the first sample.
    fn column_kinds(&mut self, _kinds: &[ColumnKind]) {}
    /// The texts of the String columns (empty for the others), just before each sample
    /// whose value of a String column is NaN; only for plans that record Strings.
    fn sample_texts(&mut self, _texts: &[String]) {}
    /// The recorded values at `time`, after `step` communication steps (0: the initial
    /// point).
    fn sample(&mut self, step: u64, time: f64, values: &[f64]) -> Result<()>;
    /// Progress after `step` of `total` steps.
    fn progress(&mut self, _step: u64, _total: u64, _time: f64) {}
    /// The run is over (normally or not); flush what is held.
    fn finish(&mut self, _ok: bool) -> Result<()> {
        Ok(())
    }
}

/// Recorded columns in memory, read by name.
#[derive(Debug, Clone, Default)]
pub struct TimeSeries {
    every: u64,
    initial: bool,
    names: Vec<String>,
    /// The kept samples' times \[s\].
    pub time: Vec<f64>,
    columns: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// Keeps the sample after every `every`-th step, and the initial point if `initial`.
    pub fn new(every: u64, initial: bool) -> Self {
        TimeSeries { every: every.max(1), initial, ..Default::default() }
    }

    /// The column of a recorded variable, by the name it was recorded under.
    pub fn col(&self, name: &str) -> Result<&[f64]> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| Error::System(format!("\"{name}\" was not recorded")))?;
        Ok(&self.columns[i])
    }

    /// Indices of the samples with time in [t0, t1].
    pub fn window(&self, t0: f64, t1: f64) -> std::ops::Range<usize> {
        let a = self.time.partition_point(|&t| t < t0);
        let b = self.time.partition_point(|&t| t <= t1);
        a..b
    }
}

impl Observer for TimeSeries {
    fn columns(&mut self, names: &[String]) -> Result<()> {
        self.names = names.to_vec();
        self.columns = vec![Vec::new(); names.len()];
        Ok(())
    }
    fn sample(&mut self, step: u64, time: f64, values: &[f64]) -> Result<()> {
        let keep = if step == 0 { self.initial } else { step.is_multiple_of(self.every) };
        if keep {
            self.time.push(time);
            for (c, v) in self.columns.iter_mut().zip(values) {
                c.push(*v);
            }
        }
        Ok(())
    }
}
