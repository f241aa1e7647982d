//! `rampsim operability` (this program, which rampsim runs in its place): the operability
//! assessment of a study (the `operability` crate, which links the plant's linear model for
//! its screen) into a folder, with a progress line every 10 s per stage.

// The shared front; rampsim's own dispatch to the tools is not used here.
#[allow(dead_code)]
#[path = "../front.rs"]
mod front;

use clap::Parser;

use anyhow::{bail, Context, Result};
use cosim_study::progress::Bar;
use std::path::Path;
use std::sync::Mutex;

/// The stages' progress: a bar each on a terminal, lines off one (none with `--quiet`).
struct Stages {
    quiet: bool,
    stage: Mutex<Option<Bar>>,
}

impl Stages {
    fn stage(&self) -> std::sync::MutexGuard<'_, Option<Bar>> {
        self.stage.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl operability::Progress for Stages {
    fn start(&self, label: &str, unit: &str, total: usize) {
        *self.stage() = Some(Bar::new("rampsim", label, unit, total, self.quiet));
    }
    fn set(&self, done: usize, total: usize) {
        if let Some(b) = self.stage().as_ref() {
            b.set(done, total);
        }
    }
    fn finish(&self) {
        if let Some(b) = self.stage().take() {
            b.finish();
        }
    }
    fn note(&self, line: &str) {
        if !self.quiet {
            eprintln!("rampsim: {line}");
        }
    }
}

fn operability(study: &Path, out: &Path, jobs: Option<usize>, quiet: bool) -> Result<()> {
    if out.exists() && !out.is_dir() {
        bail!("--output-dir {}: not a folder", out.display());
    }
    let progress = Stages { quiet, stage: Mutex::new(None) };
    // Paths in the report relative to where the command runs, where they are inside it.
    let base = std::env::current_dir().unwrap_or_else(|_| Path::new(".").to_path_buf());
    let mut opts = operability::Options { progress: &progress, base, ..Default::default() };
    match jobs {
        Some(0) => bail!("--jobs 0: give at least one thread"),
        Some(j) => opts.jobs = j,
        None => {}
    }
    let o = operability::assess(study, out, &opts)
        .with_context(|| format!("assessing {}", study.display()))?;
    for line in &o.headline {
        println!("{line}");
    }
    Ok(())
}

/// The command line: `rampsim operability`'s.
#[derive(Parser)]
#[command(name = "rampsim operability", bin_name = "rampsim operability", version)]
struct Cli {
    #[command(flatten)]
    a: front::OperabilityArgs,
}

fn main() {
    let Cli { a } = Cli::parse();
    front::start("rampsim");
    front::finish("rampsim", operability(&a.study, &a.output_dir, a.jobs, a.quiet));
}
