//! Progress of the paper's long steps: a bar on a terminal, lines with the rate and the
//! time left in a log (`cosim_study::progress`), and a summary line there at the end.

use cosim_study::progress::ProgressLines;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};

pub struct Bar {
    bar: Option<indicatif::ProgressBar>,
    lines: ProgressLines,
    done: AtomicUsize,
    total: AtomicUsize,
}

impl Bar {
    /// Progress of `total` items (`unit`, plural) of the step `label`.
    pub fn new(label: &str, unit: &str, total: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            let style = format!("paper: {label} {{bar:40}} {{pos}}/{{len}} {unit}, eta {{eta}}");
            b.set_style(
                indicatif::ProgressStyle::with_template(&style)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Bar {
            bar,
            lines: ProgressLines::new("paper", label, unit),
            done: AtomicUsize::new(0),
            total: AtomicUsize::new(total),
        }
    }

    /// `done` of `total` finished.
    pub fn set(&self, done: usize, total: usize) {
        self.done.store(done, Ordering::Relaxed);
        self.total.store(total, Ordering::Relaxed);
        match &self.bar {
            Some(b) => {
                b.set_length(total as u64);
                b.set_position(done as u64);
            }
            None => {
                if let Some(l) = self.lines.tick(done, total) {
                    eprintln!("{l}");
                }
            }
        }
    }

    /// One more finished.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.set(done, self.total.load(Ordering::Relaxed));
    }

    /// Clears the bar; off a terminal, says how many finished in how long.
    pub fn finish(self) {
        match self.bar {
            Some(b) => b.finish_and_clear(),
            None => eprintln!(
                "{}",
                self.lines
                    .summary(self.done.load(Ordering::Relaxed), self.total.load(Ordering::Relaxed))
            ),
        }
    }
}
