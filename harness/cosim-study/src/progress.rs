//! Progress of long work as lines, for where a bar cannot draw (a log file, a batch job,
//! a pipe): a line every so often with the count, the rate and the time left, and a
//! summary line at the end. The time left is estimated from finished items only, so it
//! says "unknown" until the first one finishes instead of growing while none does.
//!
//! The interval is 10 s, or `RAMPCRAFT_PROGRESS_SECONDS` where set (0: a line at every
//! update, for tests).
//!
//! With the feature `bar`, [`Bar`] is the programs' one progress display: a bar on a
//! terminal, these lines off one.

use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The interval between lines: 10 s, or `RAMPCRAFT_PROGRESS_SECONDS`.
pub fn interval() -> Duration {
    std::env::var("RAMPCRAFT_PROGRESS_SECONDS")
        .ok()
        .and_then(|s| s.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0)
        .map_or(Duration::from_secs(10), Duration::from_secs_f64)
}

/// Lines for one piece of work: `prefix: label: done/total units, …`.
pub struct ProgressLines {
    prefix: String,
    unit: String,
    t0: Instant,
    last: Mutex<Option<Instant>>,
    every: Duration,
}

impl ProgressLines {
    /// Lines for work named `prefix` (the program, `label` after it if not empty) counted
    /// in `unit` (plural), at the [`interval`].
    pub fn new(prefix: &str, label: &str, unit: &str) -> Self {
        let prefix =
            if label.is_empty() { prefix.to_string() } else { format!("{prefix}: {label}") };
        ProgressLines {
            prefix,
            unit: unit.to_string(),
            t0: Instant::now(),
            last: Mutex::new(None),
            every: interval(),
        }
    }

    /// The line due now for `done` of `total`, if one is: the first after one interval,
    /// then one per interval.
    pub fn tick(&self, done: usize, total: usize) -> Option<String> {
        let now = Instant::now();
        let mut last = self.last.lock().ok()?;
        let since = last.map_or(now - self.t0, |l| now - l);
        if since < self.every {
            return None;
        }
        *last = Some(now);
        Some(line(&self.prefix, &self.unit, done, total, (now - self.t0).as_secs_f64()))
    }

    /// The closing line: how many of how many, in how long.
    pub fn summary(&self, done: usize, total: usize) -> String {
        let el = self.t0.elapsed().as_secs_f64();
        let rate = if el > 0.0 {
            format!(", {} {}/s", sig(done as f64 / el), self.unit)
        } else {
            String::new()
        };
        format!("{}: {done} of {total} {} in {} s{rate}", self.prefix, self.unit, sig(el))
    }
}

/// A progress line: `prefix: done/total unit, elapsed, rate, time left`.
pub fn line(prefix: &str, unit: &str, done: usize, total: usize, elapsed_s: f64) -> String {
    let left = if done == 0 {
        "time left unknown (none finished yet)".to_string()
    } else {
        format!("about {} s left", sig(elapsed_s / done as f64 * total.saturating_sub(done) as f64))
    };
    let rate = if done > 0 && elapsed_s > 0.0 {
        format!(", {} {unit}/s", sig(done as f64 / elapsed_s))
    } else {
        String::new()
    };
    format!("{prefix}: {done}/{total} {unit}, {} s{rate}, {left}", sig(elapsed_s))
}

/// A number with about three significant figures, without a trailing ".0".
fn sig(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let a = x.abs();
    let d = if a >= 100.0 {
        0
    } else if a >= 10.0 {
        1
    } else if a >= 1.0 || a == 0.0 {
        2
    } else {
        // Three significant figures below 1 (0.00243, not 0).
        (2.0 - a.log10().floor()).min(12.0) as usize
    };
    let s = format!("{x:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Progress of `total` items: a bar on a terminal (indicatif), [`ProgressLines`] off one
/// (a log, a pipe), and a summary line there at the end; nothing when quiet.
#[cfg(feature = "bar")]
pub struct Bar {
    bar: Option<indicatif::ProgressBar>,
    lines: ProgressLines,
    quiet: bool,
    done: std::sync::atomic::AtomicUsize,
    total: std::sync::atomic::AtomicUsize,
}

#[cfg(feature = "bar")]
impl Bar {
    /// Progress of `total` items (`unit`, plural) of the work `label` of the program
    /// `prefix`; `quiet` shows nothing.
    pub fn new(prefix: &str, label: &str, unit: &str, total: usize, quiet: bool) -> Self {
        use std::io::IsTerminal;
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            let name =
                if label.is_empty() { prefix.to_string() } else { format!("{prefix}: {label}") };
            let style = format!(
                "{name} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed_precise}}, eta {{eta}}"
            );
            b.set_style(
                indicatif::ProgressStyle::with_template(&style)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        Bar {
            bar,
            lines: ProgressLines::new(prefix, label, unit),
            quiet,
            done: 0.into(),
            total: total.into(),
        }
    }

    /// `done` of `total` finished.
    pub fn set(&self, done: usize, total: usize) {
        use std::sync::atomic::Ordering;
        self.done.store(done, Ordering::Relaxed);
        self.total.store(total, Ordering::Relaxed);
        match &self.bar {
            Some(b) => {
                b.set_length(total as u64);
                b.set_position(done as u64);
            }
            None if !self.quiet => {
                if let Some(l) = self.lines.tick(done, total) {
                    eprintln!("{l}");
                }
            }
            None => {}
        }
    }

    /// One more finished.
    pub fn inc(&self) {
        use std::sync::atomic::Ordering;
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.set(done, self.total.load(Ordering::Relaxed));
    }

    /// Clears the bar, for a caller that closes with a summary of its own.
    pub fn clear(self) {
        if let Some(b) = self.bar {
            b.finish_and_clear();
        }
    }

    /// Clears the bar; off a terminal, says how many finished in how long (when any were
    /// to be done).
    pub fn finish(self) {
        use std::sync::atomic::Ordering;
        let (done, total) = (self.done.load(Ordering::Relaxed), self.total.load(Ordering::Relaxed));
        match self.bar {
            Some(b) => b.finish_and_clear(),
            None if !self.quiet && total > 0 => eprintln!("{}", self.lines.summary(done, total)),
            None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_gives_the_count_the_rate_and_the_time_left_from_finished_items_only() {
        assert_eq!(
            line("rampsim", "cells", 0, 40, 12.0),
            "rampsim: 0/40 cells, 12 s, time left unknown (none finished yet)"
        );
        assert_eq!(
            line("paper: fins", "runs", 10, 40, 25.0),
            "paper: fins: 10/40 runs, 25 s, 0.4 runs/s, about 75 s left"
        );
        assert_eq!(
            line("x", "steps", 3, 3, 1234.5),
            "x: 3/3 steps, 1234 s, 0.00243 steps/s, about 0 s left"
        );
    }

    #[test]
    fn lines_come_once_per_interval_and_the_summary_counts() {
        let p = ProgressLines {
            prefix: "t".into(),
            unit: "cells".into(),
            t0: Instant::now(),
            last: Mutex::new(None),
            every: Duration::ZERO,
        };
        assert!(p.tick(1, 2).is_some_and(|l| l.starts_with("t: 1/2 cells")));
        let slow = ProgressLines { every: Duration::from_secs(3600), ..p };
        assert!(slow.tick(1, 2).is_none(), "no line before the first interval");
        assert!(slow.summary(2, 2).starts_with("t: 2 of 2 cells in "));
    }
}
