//! `rampsim sweep`: a study's cells on all cores, with a progress bar or line.

use anyhow::{bail, Context, Result};
use std::path::Path;

/// The most threads `--jobs` may ask for.
const MAX_JOBS: usize = 1024;

pub fn sweep(
    path: &Path,
    out: &Path,
    jobs: Option<usize>,
    cells: &[usize],
    quiet: bool,
) -> Result<()> {
    let study = cosim_study::Study::read(path)?;
    if let Some(&c) = cells.iter().find(|&&c| c >= study.cells.len()) {
        bail!("--cells: the study has {} cells, there is no cell {c}", study.cells.len());
    }
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    // More threads than cells or than a few per core only cost their start.
    let jobs = match jobs {
        Some(0) => bail!("--jobs 0: give at least one thread"),
        Some(j) if j > MAX_JOBS => {
            bail!("--jobs {j}: at most {MAX_JOBS} threads (this machine has {cores} cores)")
        }
        Some(j) => j,
        None => cores,
    }
    .min(study.cells.len().max(1));
    let t0 = std::time::Instant::now();
    // A bar on a terminal; without one (a log, a batch job), a line every 10 s.
    let bar = cosim_study::progress::Bar::new("rampsim", "", "cells", 0, quiet);
    let progress = |done: usize, total: usize| bar.set(done, total);
    let only = (!cells.is_empty()).then_some(cells);
    let (run, failed) = cosim_study::sweep(&study, out, jobs, only, &progress)
        .with_context(|| format!("sweeping {}", path.display()))?;
    bar.clear();
    if !quiet {
        eprintln!(
            "rampsim: {run} cells run ({failed} failed) of {} in {:.1} s on {jobs} threads; results in {}",
            study.cells.len(),
            t0.elapsed().as_secs_f64(),
            out.display()
        );
    }
    Ok(())
}

/// `--check`: the cells a results file holds, after the checks a resume makes.
pub fn check(path: &Path, out: &Path) -> Result<()> {
    let study = cosim_study::Study::read(path)?;
    // The writer's lock for the check's rewrite (the sort): a running sweep keeps it, and
    // a rename under it would leave that sweep appending to a file no longer in the folder.
    // A missing table is not created by a check.
    let _lock = if out.exists() { Some(cosim_study::lock_table(out)?) } else { None };
    let mut done: Vec<usize> = cosim_study::done_cells(&study, out)?.into_iter().collect();
    if out.exists() {
        cosim_study::sort_rows(out)?;
    }
    done.sort_unstable();
    let list: Vec<String> = done.iter().map(|c| c.to_string()).collect();
    println!("[{}]", list.join(","));
    Ok(())
}
