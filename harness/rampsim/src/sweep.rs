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
    use std::io::IsTerminal;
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
    let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} cells, eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    // Without a terminal (a log, a batch job), a line every 10 s instead of a bar.
    let lines = cosim_study::progress::ProgressLines::new("rampsim", "", "cells");
    let progress = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        } else if !quiet {
            if let Some(l) = lines.tick(done, total) {
                eprintln!("{l}");
            }
        }
    };
    let only = (!cells.is_empty()).then_some(cells);
    let (run, failed) = cosim_study::sweep(&study, out, jobs, only, &progress)
        .with_context(|| format!("sweeping {}", path.display()))?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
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
