//! `paper`: the paper's studies on this project's model, run through the project's own
//! co-simulation and study engine, written to `results/paper/` as figures, `report.md` and
//! `summary.json` (`cargo xtask paper` builds the FMUs and runs it). The North Atlantic
//! operability assessment is `rampsim operability` (`cargo xtask operability`).
//!
//! usage: paper [--quick] [--fmu-dir DIR] [--out DIR]

mod frequency;
mod hydro;
mod regimes;
mod replays;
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

/// The repository's root (the studies and the FMUs are found from it).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn usage() -> ! {
    eprintln!("usage: paper [--quick] [--fmu-dir DIR] [--out DIR]");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // A signal stops the runs between steps (cosim::interrupt); the error path below says
    // what was kept.
    if let Err(e) = ctrlc::set_handler(|| cosim::interrupt::on_signal("paper")) {
        eprintln!(
            "paper: warning: no signal handler ({e}); an interrupt will end the runs abruptly"
        );
    }
    let r = {
        let (mut quick, mut fmu_dir, mut out) = (false, root().join("target/fmu"), None);
        let mut it = args.iter();
        while let Some(a) = it.next() {
            match a.as_str() {
                "--quick" => quick = true,
                "--fmu-dir" => fmu_dir = it.next().map(PathBuf::from).unwrap_or_else(|| usage()),
                "--out" => out = Some(it.next().map(PathBuf::from).unwrap_or_else(|| usage())),
                _ => usage(),
            }
        }
        let out = out.unwrap_or_else(|| {
            root().join(if quick { "target/paper-quick" } else { "results/paper" })
        });
        main_job(&fmu_dir, &out, Scale { quick })
    };
    if let Err(e) = r {
        if cosim::interrupt::requested() {
            eprintln!("paper: stopped by a signal");
            eprintln!("paper: the studies run in memory and write their report at the end: nothing of this run was written");
            std::process::exit(130);
        }
        eprintln!("paper: error: {e:#}");
        std::process::exit(1);
    }
}

/// The main job: every study, its checks printed; failed checks fail the full job.
fn main_job(fmu_dir: &Path, out: &Path, scale: Scale) -> Result<()> {
    let t0 = Instant::now();
    let o = run(fmu_dir, out, scale)?;
    for (s, ok) in &o.checks {
        eprintln!("paper: {} {s}", if *ok { "PASS" } else { "FAIL" });
    }
    eprintln!(
        "paper: wrote {} (report.md, summary.json, figures) in {:.0} s",
        o.dir.display(),
        t0.elapsed().as_secs_f64()
    );
    if !scale.quick && o.checks.iter().any(|c| !c.1) {
        anyhow::bail!("some checks of the studies failed (see {}/report.md)", o.dir.display());
    }
    Ok(())
}

/// Times a study and says so.
fn timed<T>(
    times: &mut Vec<(&'static str, f64)>,
    name: &'static str,
    f: impl FnOnce() -> Result<T>,
) -> Result<T> {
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
    eprintln!(
        "paper: regular-wave amplitude {:.3} m (open-loop joint pitch {:.2} deg)",
        sea.calibrated, sea.achieved_deg
    );
    let es = timed(&mut times, "extremum seeking", || {
        studies::extremum_seeking(&fmus, sea.calibrated, true, scale)
    })?;
    let es_half_hs = timed(&mut times, "extremum seeking at Hs/2", || {
        studies::extremum_seeking(&fmus, sea.half_hs, false, scale)
    })?;
    let passive =
        timed(&mut times, "passive absorbers", || studies::passive(&fmus, sea.calibrated, scale))?;
    let passive_half_hs = timed(&mut times, "passive absorbers at Hs/2", || {
        studies::passive(&fmus, sea.half_hs, scale)
    })?;
    let diagnosis = timed(&mut times, "PR roll and PRY yaw diagnosis", || {
        studies::diagnosis(&fmus, sea.calibrated, scale)
    })?;
    let fins = timed(&mut times, "fins", || studies::fins(&fmus, scale))?;
    let absorber = timed(&mut times, "absorber extremum seeking", || {
        studies::absorber_es(&fmus, sea.calibrated, scale)
    })?;
    let hydro = timed(&mut times, "hydrodynamic models", || {
        hydro::hydro_models(&fmus, sea.calibrated, &fins, scale)
    })?;
    let regimes = timed(
        &mut times,
        "regimes (continuation sweeps, long runs, calibration sensitivity)",
        || regimes::study(&fmus, sea.calibrated, scale),
    )?;
    regimes::figures(&regimes, out)?;
    let frequency =
        timed(&mut times, "time domain against frequency domain", || frequency::study(fmu_dir))?;
    frequency::figure(&frequency, out)?;
    hydro::hydro_figures(&hydro, out)?;
    studies::es_figures(&es, out, "", &regimes.es_starts)?;
    studies::es_figures(&es_half_hs, out, "_hs2", &[])?;
    studies::passive_figures(&passive, out)?;
    studies::fin_figures(&fins, out)?;
    studies::absorber_figures(&absorber, out)?;
    let replays = timed(&mut times, "replays", || {
        replays::write(&fmus, sea.calibrated, &es, &regimes, out, scale)
    })?;
    let all = report::Studies {
        sea,
        es,
        es_half_hs,
        passive,
        passive_half_hs,
        diagnosis,
        fins,
        absorber,
        hydro,
        frequency,
        regimes,
        replays,
        times,
    };
    let checks = report::checks(&all);
    report::write(out, &all, &checks, scale)?;
    Ok(Outcome { dir: out.to_path_buf(), checks })
}
