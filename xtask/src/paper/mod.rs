//! `cargo xtask paper`: the paper's studies on this project's model, run through the
//! project's own master, written to `results/paper/` as figures, `report.md` and
//! `summary.json`.

mod hydro;
pub mod operability;
mod plots;
mod report;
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

/// Times a study and says so.
fn timed<T>(times: &mut Vec<(&'static str, f64)>, name: &'static str, f: impl FnOnce() -> Result<T>) -> Result<T> {
    let t = Instant::now();
    let r = f()?;
    let s = t.elapsed().as_secs_f64();
    eprintln!("paper: {name} took {s:.1} s");
    times.push((name, s));
    Ok(r)
}

pub fn run(fmu_dir: &Path, out: &Path, scale: Scale) -> Result<Outcome> {
    std::fs::create_dir_all(out)?;
    plots::init_font();
    let fmus = sim::Fmus::load(fmu_dir)?;
    let mut times = Vec::new();
    let sea = timed(&mut times, "sea calibration", || studies::calibrate(&fmus, scale))?;
    eprintln!("paper: regular-wave amplitude {:.3} m (open-loop joint pitch {:.2} deg)", sea.calibrated, sea.achieved_deg);
    let es = timed(&mut times, "extremum seeking", || studies::extremum_seeking(&fmus, sea.calibrated, true, scale))?;
    let es_half_hs = timed(&mut times, "extremum seeking at Hs/2", || studies::extremum_seeking(&fmus, sea.half_hs, false, scale))?;
    let passive = timed(&mut times, "passive absorbers", || studies::passive(&fmus, sea.calibrated, scale))?;
    let passive_half_hs = timed(&mut times, "passive absorbers at Hs/2", || studies::passive(&fmus, sea.half_hs, scale))?;
    let diagnosis = timed(&mut times, "PR roll and PRY yaw diagnosis", || studies::diagnosis(&fmus, sea.calibrated, scale))?;
    let fins = timed(&mut times, "fins", || studies::fins(&fmus, scale))?;
    let absorber = timed(&mut times, "absorber extremum seeking", || studies::absorber_es(&fmus, sea.calibrated, scale))?;
    let hydro = timed(&mut times, "hydrodynamic models", || hydro::hydro_models(&fmus, sea.calibrated, &fins, scale))?;
    hydro::hydro_figures(&hydro, out)?;
    studies::es_figures(&es, out, "")?;
    studies::es_figures(&es_half_hs, out, "_hs2")?;
    studies::passive_figures(&passive, out)?;
    studies::fin_figures(&fins, out)?;
    studies::absorber_figures(&absorber, out)?;
    let all = report::Studies { sea, es, es_half_hs, passive, passive_half_hs, diagnosis, fins, absorber, hydro, times };
    let checks = report::checks(&all);
    report::write(out, &all, &checks, scale)?;
    Ok(Outcome { dir: out.to_path_buf(), checks })
}
