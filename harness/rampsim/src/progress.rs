//! The progress of a run: the run loop's observer that shows a bar on stderr for runs that
//! take over a second when stderr is a terminal, and otherwise a line every 10 s with the
//! rate and the time left (`cosim_study::progress`).

use cosim::observer::Observer;
use cosim::Result;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A progress bar on stderr for runs that take over a second, when stderr is a terminal.
pub struct Progress {
    t0: Instant,
    bar: Option<indicatif::ProgressBar>,
    lines: Option<cosim_study::progress::ProgressLines>,
    last: (u64, u64),
}

impl Default for Progress {
    fn default() -> Self {
        let lines = (!std::io::stderr().is_terminal())
            .then(|| cosim_study::progress::ProgressLines::new("rampsim", "", "steps"));
        Progress { t0: Instant::now(), bar: None, lines, last: (0, 0) }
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
        self.last = (step, total);
        if let Some(l) = self.lines.as_ref().and_then(|l| l.tick(step as usize, total as usize)) {
            eprintln!("{l}, t = {time:.1} s");
        }
        if self.bar.is_none()
            && self.t0.elapsed() > Duration::from_secs(1)
            && std::io::stderr().is_terminal()
        {
            let b = indicatif::ProgressBar::new(total);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} steps, t = {msg} s, eta {eta}",
                )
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
        // Off a terminal, a closing line for runs long enough to have reported.
        if let Some(l) = &self.lines {
            if self.t0.elapsed() >= cosim_study::progress::interval() && self.last.1 > 0 {
                let done = if ok { self.last.1 } else { self.last.0 };
                eprintln!("{}", l.summary(done as usize, self.last.1 as usize));
            }
        }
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
