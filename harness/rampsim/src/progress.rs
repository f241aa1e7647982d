//! The progress bar of a run: the run loop's observer that shows one on stderr for runs
//! that take over a second, when stderr is a terminal.

use cosim::observer::Observer;
use cosim::Result;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A progress bar on stderr for runs that take over a second, when stderr is a terminal.
pub struct Progress {
    t0: Instant,
    bar: Option<indicatif::ProgressBar>,
}

impl Default for Progress {
    fn default() -> Self {
        Progress { t0: Instant::now(), bar: None }
    }
}

impl Observer for Progress {
    fn sample(&mut self, _step: u64, _time: f64, _values: &[f64]) -> Result<()> {
        Ok(())
    }
    fn progress(&mut self, step: u64, total: u64, time: f64) {
        if !step.is_multiple_of(256) {
            return;
        }
        if self.bar.is_none() && self.t0.elapsed() > Duration::from_secs(1) && std::io::stderr().is_terminal() {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} steps, t = {msg} s, eta {eta}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            self.bar = Some(b);
        }
        if let Some(b) = &self.bar {
            b.set_position(step);
            b.set_message(format!("{time:.1}"));
        }
    }
    fn finish(&mut self, ok: bool) -> Result<()> {
        if let Some(b) = self.bar.take() {
            if ok {
                b.finish_and_clear();
            } else {
                b.abandon();
            }
        }
        Ok(())
    }
}
