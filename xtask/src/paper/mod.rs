//! `cargo xtask paper`: the paper's three studies on this project's model, run through the
//! project's own master, written to `results/paper/` as figures, `report.md` and
//! `summary.json`.

mod plots;
mod sim;
mod studies;

use anyhow::Result;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How big the studies are: the full job, or a reduced one for the tests.
#[derive(Clone, Copy, Debug)]
pub struct Scale {
    pub quick: bool,
}

impl Scale {
    /// Simulated seconds: (full, quick).
    pub fn secs(&self, full: f64, quick: f64) -> f64 {
        if self.quick {
            quick
        } else {
            full
        }
    }
}

pub struct Outcome {
    pub dir: PathBuf,
    pub checks: Vec<(String, bool)>,
}

pub fn run(fmu_dir: &Path, out: &Path, scale: Scale) -> Result<Outcome> {
    std::fs::create_dir_all(out)?;
    plots::init_font();
    let fmus = sim::Fmus::load(fmu_dir)?;
    let t = Instant::now();
    let es = studies::extremum_seeking(&fmus, out, scale)?;
    let t_es = t.elapsed().as_secs_f64();
    eprintln!("paper: extremum seeking study took {t_es:.1} s");
    let t = Instant::now();
    let passive = studies::passive(&fmus, out, scale)?;
    let t_passive = t.elapsed().as_secs_f64();
    eprintln!("paper: passive absorber study took {t_passive:.1} s");
    let t = Instant::now();
    let fins = studies::fins(&fmus, out, scale)?;
    let t_fins = t.elapsed().as_secs_f64();
    eprintln!("paper: fin study took {t_fins:.1} s");
    let checks = studies::checks(&es, &fins);
    studies::write_report(out, &es, &passive, &fins, &checks, [t_es, t_passive, t_fins], scale)?;
    Ok(Outcome { dir: out.to_path_buf(), checks })
}
