//! The paper's idealised hydrodynamics (`hydro.model = 1`) against the seakeeping model
//! from the boundary-element databases (`hydro.model = 2`): RAOs of both hulls alone, the
//! ramp-pitch amplitude at the extremum seeker's start point, and the fin study's σ.

use super::plots::{lines, Panel};
use super::sim::{amplitude, mean, par_map, std_dev, Fmus};
use super::studies::{fin_run, plant, single, FinsResult, DEG};
use super::Scale;
use anyhow::Result;
use std::path::Path;

/// Per hydrodynamic model (1, 2).
pub struct HydroStudy {
    pub omegas: Vec<f64>,
    /// [model][vessel: Sea Base, T-Craft][heave m/m, pitch deg/m] per frequency.
    pub rao: [[[Vec<f64>; 2]; 2]; 2],
    /// Ramp-pitch amplitude at the ES start point (5 m, 60°), free T-Craft \[deg\], or why
    /// the run stopped.
    pub start_amp_deg: [Result<f64, String>; 2],
    /// Fin study σ of attach.dz, (fins off, fins on), seed mean \[m\], or why a run stopped.
    pub fin_sigma: [Result<(f64, f64), String>; 2],
    pub seeds: u64,
}

const RAO_AMPLITUDE: f64 = 0.1;

pub fn hydro_models(fmus: &Fmus, a: f64, fins: &FinsResult, scale: Scale) -> Result<HydroStudy> {
    let omegas: Vec<f64> = if scale.quick { vec![0.5, 0.714, 1.0] } else { (0..=24).map(|i| 0.3 + 0.05 * i as f64).collect() };
    let (stop, settle) = (scale.secs(600.0, 200.0), scale.secs(400.0, 120.0));
    // Head seas, each vessel alone (ramp.detached); the Sea Base is held in surge and sway.
    let items: Vec<(usize, f64)> = [1usize, 2].iter().flat_map(|&m| omegas.iter().map(move |&w| (m, w))).collect();
    let record = ["plant.seabase.heave", "plant.seabase.pitch", "plant.tcraft.heave", "plant.tcraft.pitch"];
    let runs = par_map(&items, "RAOs", |&(m, w)| -> Result<[f64; 4]> {
        let st = plant(1.0, RAO_AMPLITUDE, 5.0, 0.0, &[("ramp.detached", 1.0), ("hydro.model", m as f64), ("wave.frequency", w)]);
        let s = single(fmus, st, &record, stop)?;
        if let Some(why) = &s.stopped {
            anyhow::bail!("RAO run (hydro.model {m}, {w} rad/s) stopped: {why}");
        }
        let win = s.window(settle, f64::INFINITY);
        let mut out = [0.0; 4];
        for (o, name) in out.iter_mut().zip(record) {
            *o = amplitude(&s.col(name)?[win.clone()]) / RAO_AMPLITUDE;
        }
        Ok(out)
    });
    let mut rao: [[[Vec<f64>; 2]; 2]; 2] = Default::default();
    for ((m, _), r) in items.iter().zip(runs) {
        let r = r?;
        for v in 0..2 {
            rao[m - 1][v][0].push(r[2 * v]);
            rao[m - 1][v][1].push(r[2 * v + 1] * DEG);
        }
    }
    let open_stop = scale.secs(800.0, 120.0);
    let start_amp = |m: f64| -> Result<Result<f64, String>> {
        let s = single(fmus, plant(1.0, a, 5.0, 60.0 / DEG, &[("hydro.model", m)]), &["plant.ramp.pitch"], open_stop)?;
        Ok(match &s.stopped {
            Some(why) => Err(why.clone()),
            None => Ok(amplitude(&s.col("plant.ramp.pitch")?[s.window(scale.secs(200.0, 60.0), f64::INFINITY)]) * DEG),
        })
    };
    let start_amp_deg = [start_amp(1.0)?, start_amp(2.0)?];
    // The fin study's seeds with the database hydrodynamics; the paper model's σ of the
    // same seeds comes from the fin study itself.
    let seeds = fins.seeds.len() as u64;
    let (fin_stop, fin_settle) = (scale.secs(1800.0, 200.0), scale.secs(200.0, 50.0));
    let fin_items: Vec<(u64, bool)> = (1..=seeds).flat_map(|s| [(s, false), (s, true)]).collect();
    let fin_runs = par_map(&fin_items, "fins, hydro.model 2", |&(seed, on)| fin_run(fmus, seed, on, 1.0, fin_stop, &[("hydro.model", 2.0)]));
    let mut sig = [Vec::new(), Vec::new()];
    let mut failed = None;
    for ((_, on), r) in fin_items.iter().zip(fin_runs) {
        match r.and_then(|s| Ok(std_dev(&s.col("plant.attach.dz")?[s.window(fin_settle, fin_stop)]))) {
            Ok(x) => sig[usize::from(*on)].push(x),
            Err(e) => failed = Some(e.to_string()),
        }
    }
    let fin_sigma = [
        Ok((fins.sigma_open, fins.sigma_closed)),
        match failed {
            Some(e) => Err(e),
            None => Ok((mean(&sig[0]), mean(&sig[1]))),
        },
    ];
    Ok(HydroStudy { omegas, rao, start_amp_deg, fin_sigma, seeds })
}

pub fn hydro_figures(h: &HydroStudy, out: &Path) -> Result<()> {
    let titles = [["Sea Base heave", "Sea Base pitch"], ["T-Craft heave", "T-Craft pitch"]];
    let units = ["m per m of wave", "deg per m of wave"];
    let mut panels = Vec::new();
    for (v, names) in titles.iter().enumerate() {
        for (k, (title, unit)) in names.iter().zip(units).enumerate() {
            panels.push(Panel {
                title,
                y_label: unit,
                lines: vec![
                    ("hydro.model 1 (paper)", &h.omegas[..], &h.rao[0][v][k][..]),
                    ("hydro.model 2 (Capytaine)", &h.omegas[..], &h.rao[1][v][k][..]),
                ],
            });
        }
    }
    lines(&out.join("hydro_rao.png"), "wave frequency [rad/s] (head seas, each vessel alone)", &panels)
}
