//! Streaming metrics of a run, computed while it runs.

use crate::*;
use cosim::error::{Error, Result};
use cosim::observer::Observer;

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
        let col = |v: &str| {
            names
                .iter()
                .position(|n| n == v)
                .ok_or_else(|| Error::System(format!("metric: \"{v}\" is not recorded")))
        };
        let cols = metrics
            .iter()
            .map(|m| match m.kind {
                MetricKind::Within => {
                    m.limits.iter().map(|l| col(&l.variable)).collect::<Result<Vec<_>>>()
                }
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
                    MetricKind::Percentile => {
                        percentile(&self.kept[i], self.metrics[i].p.unwrap_or(50.0))
                    }
                    MetricKind::WindowSpread => {
                        regimes::windows(&self.kept[i], self.metrics[i].windows.unwrap_or(2)).spread
                    }
                    MetricKind::BandFraction => {
                        let m = &self.metrics[i];
                        let dt = (self.span[i].1 - self.span[i].0) / (n - 1.0).max(1.0);
                        let [lo, hi] = m.band.unwrap_or([0.0, 0.0]);
                        regimes::band_fractions(
                            &self.kept[i],
                            dt,
                            m.omega.unwrap_or(f64::NAN),
                            &[(lo, hi)],
                        )[0]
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
