//! 3-D replays of the runs the report discusses (the extremum-seeking study's start and
//! end points, the PR large roll, a fold-over), written beside the report with a still of
//! each from the browser (Debian's headless Chromium, where it is installed).

use crate::regimes::{CrossTurned, RegimesStudy};
use crate::sim::{Fmus, PaperStudy, RunOpts};
use crate::studies::EsResult;
use crate::Scale;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The folder of the replays, inside the report's.
pub const DIR: &str = "replays";

/// One replay: its file (relative to the report), the moment its still and the report's
/// link show, and what happened.
pub struct ReplayRun {
    pub slug: &'static str,
    pub title: String,
    /// `replays/<slug>.html`.
    pub html: String,
    /// `replays/<slug>.png`, or why there is none.
    pub still: Result<String, String>,
    /// The moment shown \[s\].
    pub at: f64,
    pub folded_at: Option<f64>,
}

impl ReplayRun {
    /// A Markdown link to the replay, opened paused at its moment, close to the ramp.
    pub fn link(&self, text: &str) -> String {
        format!("[{text}]({}#t={:.1}&view=ramp)", self.html, self.at)
    }
}

/// What one replay runs: a cell of a paper study with its options, and how to choose the
/// moment to show from the recorded run.
struct Plan<'a> {
    slug: &'static str,
    title: String,
    study: &'a str,
    configuration: &'a str,
    opts: RunOpts,
    moment: Moment,
}

enum Moment {
    /// Where |column| is largest after `after` seconds.
    LargestAfter(&'static str, f64),
    /// The last frame (a fold-over).
    Last,
}

/// Writes the replays into `out/replays` and returns them. A replay that cannot be written
/// (the 3-D library missing, say) is an error; a still that cannot be taken is said in
/// its `still`.
pub fn write(
    fmus: &Fmus,
    a_cal: f64,
    es: &EsResult,
    regimes: &RegimesStudy,
    out: &Path,
    scale: Scale,
) -> Result<Vec<ReplayRun>> {
    let dir = out.join(DIR);
    std::fs::create_dir_all(&dir)?;
    let span = scale.secs(600.0, 60.0);
    let settle = span / 2.0;
    let at = |r: f64, b_deg: f64| {
        let b = b_deg.to_radians();
        crate::sim::plant_opts(
            a_cal,
            &[
                ("ramp.initialLength", r),
                ("cmd.rampLength", r),
                ("heading.initial", b),
                ("cmd.heading", b),
            ],
        )
        .stop_at(span)
    };
    let mut plans = vec![
        Plan {
            slug: "es-start",
            title: "the extremum-seeking study's start point (P, 5 m, 60 deg, free T-Craft), without ES".into(),
            study: "es-start",
            configuration: "free",
            opts: at(5.0, 60.0),
            moment: Moment::LargestAfter("ramp.pitch", settle),
        },
        Plan {
            slug: "es-end",
            title: format!("the dithered ES's end point ({:.2} m, {:.1} deg), held there without ES", es.dithered.final_r, es.dithered.final_b_deg),
            study: "es-start",
            configuration: "free",
            opts: at(es.dithered.final_r, es.dithered.final_b_deg),
            moment: Moment::LargestAfter("ramp.pitch", settle),
        },
        Plan {
            slug: "pr-large-roll",
            title: format!("the PR large roll: pitch-roll joints in the calibrated sea (a = {a_cal:.3} m, 45 deg)"),
            study: "regimes",
            configuration: "PR",
            opts: crate::sim::plant_opts(a_cal, &[]).stop_at(span),
            moment: Moment::LargestAfter("joint.tc.roll", settle),
        },
    ];
    // The first amplitude at which the PR ramp with its cross turned folds over.
    if let Some((a, t)) = regimes.cross_turned.iter().find_map(|(a, c)| {
        if let CrossTurned::FoldedAt(t) = c {
            Some((*a, *t))
        } else {
            None
        }
    }) {
        plans.push(Plan {
            slug: "fold-over",
            title: format!("a fold-over: PR with the joint's cross turned (joint.rollAxis = 2) at a = {a:.3} m, folding at t = {t:.1} s"),
            study: "regimes",
            configuration: "PR cross turned",
            opts: crate::sim::plant_opts(a, &[]).stop_at(t + 10.0),
            moment: Moment::Last,
        });
    }
    let chromium = which("chromium");
    let mut done = Vec::new();
    for p in plans {
        let study = PaperStudy::read(p.study)?;
        let csv = dir.join(format!("{}.csv", p.slug));
        let run = study
            .write_csv(fmus, study.cell(p.configuration)?, p.opts, &csv)
            .with_context(|| format!("the replay run {}", p.slug))?;
        let folded_at = run.failed.as_deref().and_then(crate::regimes::folded_at);
        if let (Some(why), None) = (&run.failed, folded_at) {
            anyhow::bail!("the replay run {} ended early: {why}", p.slug);
        }
        let html = dir.join(format!("{}.html", p.slug));
        replay::write(
            &replay::Replay { table: &csv, start_values: &run.plant_starts, folded_at },
            &html,
        )
        .with_context(|| format!("the replay of {}", p.slug))?;
        let table = cosim::csv::TextTable::read(&csv)?;
        let time = table.numbers("time").context("the replay run has no time")?;
        let at = match p.moment {
            Moment::Last => time.last().copied().unwrap_or(0.0),
            Moment::LargestAfter(name, after) => {
                let y = table
                    .numbers(name)
                    .or_else(|| table.numbers(&format!("plant.{name}")))
                    .with_context(|| format!("the replay run records no {name}"))?;
                let best = time
                    .iter()
                    .zip(&y)
                    .filter(|(t, _)| **t >= after)
                    .fold((0.0, -1.0), |b, (t, v)| if v.abs() > b.1 { (*t, v.abs()) } else { b });
                best.0
            }
        };
        let png = dir.join(format!("{}.png", p.slug));
        let still = match &chromium {
            Some(c) => still(c, &html, at, &png).map(|_| format!("{DIR}/{}.png", p.slug)),
            None => {
                Err("Chromium is not installed (cargo xtask paper and cargo xtask test install it)"
                    .into())
            }
        };
        if let Err(why) = &still {
            eprintln!("paper: no still of the replay {}: {why}", p.slug);
        }
        done.push(ReplayRun {
            slug: p.slug,
            title: p.title,
            html: format!("{DIR}/{}.html", p.slug),
            still,
            at,
            folded_at,
        });
    }
    Ok(done)
}

fn which(program: &str) -> Option<PathBuf> {
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths).map(|d| d.join(program)).find(|p| p.is_file())
    })
}

/// A still of the replay `html` at time `t`: headless Chromium's screenshot of the page
/// opened paused there close to the ramp (software WebGL, no network), within two minutes.
fn still(chromium: &Path, html: &Path, t: f64, png: &Path) -> Result<(), String> {
    let url = format!(
        "file://{}#t={t:.3}&view=ramp",
        std::fs::canonicalize(html).map_err(|e| e.to_string())?.display()
    );
    let _ = std::fs::remove_file(png);
    let out = Command::new("timeout")
        .arg("120")
        .arg(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--virtual-time-budget=4000",
        ])
        .args(["--no-proxy-server", "--window-size=1100,650"])
        .arg(format!("--screenshot={}", png.display()))
        .arg(url)
        .output()
        .map_err(|e| format!("running {}: {e}", chromium.display()))?;
    match std::fs::metadata(png) {
        Ok(m) if m.len() > 0 => Ok(()),
        _ => Err(format!(
            "Chromium wrote no picture: {}",
            String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("")
        )),
    }
}
