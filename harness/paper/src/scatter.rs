//! The operability over a wave scatter diagram (a study whose `[operability]` names a
//! `scatter` table): every cell of the diagram (sea × heading × configuration) first
//! through the plant's linear model, time-domain runs of the study's cells only where that
//! screen is near a limit, plus a sample of the rest to measure how well the two agree
//! (docs/model.md §10).
//!
//! The screen: for a cell's configuration and heading, the linear model about rest
//! (`Plant::frequency_model`, the plant's own parameters from the cell's start values)
//! gives each criterion's transfer function; in the cell's JONSWAP sea its standard
//! deviation σ and zero up-crossing rate follow from the spectral moments. For a Gaussian
//! response the fraction of the time |x| stays within a limit L is erf(L / (σ√2)); the
//! screen takes the criteria as independent, so the fraction of the time all hold is the
//! product. Controllers in the loop (FinLqr) are not in the linear model: their
//! configurations are screened with the plant alone, and the report's agreement per
//! configuration says what that costs.

use crate::progress::Bar;
use anyhow::{bail, Context, Result};
use cosim::csv::NumberTable;
use cosim::spec::StartValue;
use cosim_study::{with_cell, Cell, Study};
use nalgebra::Complex;
use serde_json::json;
use ship_ramp_ship::fmu::{PlantStart, ShipRampShip};
use ship_ramp_ship::plant::frequency::{CRITERIA, OUTPUTS};
use ship_ramp_ship::plant::{SEA_BASE, T_CRAFT};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::time::Instant;

/// Where a criterion's transfer function comes from: an output of the linear model or one
/// of its criteria outputs, differentiated `order` times in time, times a joint's
/// spring–damper k + iωc where the criterion is that joint's torque.
#[derive(Clone, Debug)]
struct Source {
    criteria: bool,
    index: usize,
    order: u32,
    /// (vessel, axis) of a joint torque.
    spring: Option<(usize, usize)>,
}

/// One limit of the study's usable metric, as the screen evaluates it.
#[derive(Clone, Debug)]
struct Criterion {
    variable: String,
    limit: f64,
    source: Source,
}

fn source_of(variable: &str) -> Result<Source> {
    let v = variable.strip_prefix("plant.").with_context(|| {
        format!("the screen models the plant instance's variables only, not {variable}")
    })?;
    let out = |n: &str, order: u32| {
        OUTPUTS.iter().position(|o| *o == n).map(|index| Source {
            criteria: false,
            index,
            order,
            spring: None,
        })
    };
    let crit = |n: &str, order: u32, spring| {
        CRITERIA.iter().position(|o| *o == n).map(|index| Source {
            criteria: true,
            index,
            order,
            spring,
        })
    };
    let found = match v {
        "attach.dzRate" => out("attach.dz", 1),
        "attach.dzAcc" => out("attach.dz", 2),
        _ if v.starts_with("attach.") && v.ends_with(".zRate") => {
            crit(&v.replace(".zRate", ".z"), 1, None)
        }
        _ if v.starts_with("attach.") && v.ends_with(".zAcc") => {
            crit(&v.replace(".zAcc", ".z"), 2, None)
        }
        _ if v.starts_with("joint.") && v.ends_with(".torque") => {
            let angle = v.trim_end_matches(".torque");
            let vessel = if angle.starts_with("joint.tc.") { T_CRAFT } else { SEA_BASE };
            let axis =
                ["roll", "pitch", "yaw"].iter().position(|a| angle.ends_with(a)).unwrap_or(0);
            crit(angle, 0, Some((vessel, axis)))
        }
        _ => out(v, 0).or_else(|| crit(v, 0, None)),
    };
    found.with_context(|| {
        format!(
            "the screen has no linear model of {variable} (it models {} and {}, their rates, and joint torques)",
            OUTPUTS.join(", "),
            CRITERIA.join(", ")
        )
    })
}

/// What the study file's `[operability]` table says of a scatter assessment.
struct Settings {
    metric: String,
    criteria: Vec<String>,
    names: Vec<String>,
    usable_not_run: f64,
    unusable_not_run: f64,
    gamma: f64,
    /// Screened cells at or above this usable fraction are not run in the time domain.
    usable_above: f64,
    /// Nor those at or below this one.
    unusable_below: f64,
    /// Every so many cells of the diagram runs in the time domain whatever the screen
    /// says: the sample that measures the agreement.
    sample_every: usize,
    /// A band of the screen's usable fraction whose sample disagrees with the time domain
    /// by more than this (mean |difference|) has its cells run too,
    tolerance: f64,
    /// as far as this many time-domain runs in all allow (the most probable seas first).
    budget: usize,
}

fn settings(op: &toml::Table) -> Result<Settings> {
    use crate::operability::{number as f, strings};
    let screen = op
        .get("screen")
        .and_then(|v| v.as_table())
        .context("[operability] screen (a table: usable_above, unusable_below, sample_every)")?;
    let g = |k: &str| f(screen, k).context("in [operability] screen");
    let s = Settings {
        metric: op
            .get("metric")
            .and_then(|v| v.as_str())
            .context("[operability] metric")?
            .to_string(),
        criteria: strings(op, "criteria")?,
        names: strings(op, "criteria_names")?,
        usable_not_run: f(op, "usable_not_run")?,
        unusable_not_run: f(op, "unusable_not_run")?,
        gamma: f(op, "gamma")?,
        usable_above: g("usable_above")?,
        unusable_below: g("unusable_below")?,
        sample_every: g("sample_every")? as usize,
        tolerance: g("tolerance")?,
        budget: g("budget")? as usize,
    };
    if s.criteria.len() != s.names.len() {
        bail!(
            "[operability] criteria and criteria_names differ in length ({} and {})",
            s.criteria.len(),
            s.names.len()
        );
    }
    if !(0.0 <= s.unusable_below && s.unusable_below < s.usable_above && s.usable_above <= 1.0) {
        bail!(
            "[operability] screen: need 0 <= unusable_below < usable_above <= 1, got {} and {}",
            s.unusable_below,
            s.usable_above
        );
    }
    Ok(s)
}

/// One row of the scatter diagram.
#[derive(Clone, Copy, Debug)]
struct Sea {
    hs: f64,
    tp: f64,
    p: f64,
}

/// A cell of the diagram: configuration, heading (index), sea (index).
type Key = (usize, usize, usize);

/// A cell run both ways: its key, the screen's and the time domain's usable fraction, and
/// whether it is of the sample.
type Pair = (Key, f64, f64, bool);

/// The screen's answer for one cell of the diagram.
#[derive(Clone, Debug)]
struct Screened {
    usable: f64,
    /// Per criterion: σ, the expected largest |x| over the measured span, and the
    /// fraction of the time within its limit.
    sigma: Vec<f64>,
    expected_max: Vec<f64>,
    within: Vec<f64>,
}

/// The frequency grid of the screen \[rad/s\] (log-spaced) and its trapezoid weights.
fn grid() -> (Vec<f64>, Vec<f64>) {
    let (lo, hi, n) = (0.12f64, 5.0f64, 400);
    let w: Vec<f64> = (0..n).map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64)).collect();
    let dw: Vec<f64> =
        (0..n).map(|i| (w[(i + 1).min(n - 1)] - w[i.saturating_sub(1)]) / 2.0).collect();
    (w, dw)
}

/// Per grid frequency and criterion, |H|² per metre² of wave amplitude.
fn gains(
    study: &Study,
    prep: &cosim_study::Prepared,
    cell: &Cell,
    criteria: &[Criterion],
) -> Result<Vec<Vec<f64>>> {
    let c = cell.configuration;
    let spec = with_cell(&prep.specs[c], &study.swept, &study.swept_units, cell, &prep.fmus[c])?;
    let fmus = &prep.fmus[c];
    let inst = spec
        .instances
        .iter()
        .find(|i| fmus[i.fmu].md.model_identifier().ok() == Some("ShipRampShip"))
        .with_context(|| {
            format!(
                "configuration {}: no ShipRampShip instance to screen",
                study.configurations[c].0
            )
        })?;
    let md = &fmus[inst.fmu].md;
    let mut starts = Vec::new();
    for (name, v) in &inst.start {
        let x = match cosim::units::plain_value(md, name, v).map_err(anyhow::Error::msg)? {
            cosim::units::Plain::Number(x) => PlantStart::Number(x),
            cosim::units::Plain::Text(t) => PlantStart::Text(t),
        };
        starts.push((name.as_str(), x));
    }
    let resources = fmus[inst.fmu].unpacked().join("resources");
    let (plant, inp) = ShipRampShip::plant_of(&starts, Some(&resources))
        .map_err(|e| anyhow::anyhow!("the screen's plant: {e}"))?;
    let lin = plant
        .frequency_model(&inp)
        .map_err(|e| anyhow::anyhow!("the screen's linear model: {e}"))?;
    let (w, _) = grid();
    w.iter()
        .map(|&om| {
            let (h, hc) = lin
                .transfers(om)
                .map_err(|e| anyhow::anyhow!("the linear model at {om} rad/s: {e}"))?;
            Ok(criteria
                .iter()
                .map(|k| {
                    let s = &k.source;
                    let mut z = if s.criteria { hc[s.index] } else { h[s.index] };
                    z *= Complex::new(0.0, om).powu(s.order);
                    if let Some((vessel, axis)) = s.spring {
                        let j = &inp.joints[vessel];
                        z *= Complex::new(j.k[axis], om * j.c[axis]);
                    }
                    z.norm_sqr()
                })
                .collect())
        })
        .collect()
}

/// The screen in one sea: JONSWAP(Hs, Tp, γ) over 0.5ωp to 3ωp (the band the plant's
/// spectrum covers), scaled so that 4√m0 = Hs there, with the gains of [`gains`].
fn screen(gain: &[Vec<f64>], sea: Sea, gamma: f64, criteria: &[Criterion], span: f64) -> Screened {
    let (w, dw) = grid();
    let wp = 2.0 * std::f64::consts::PI / sea.tp;
    let band = |om: f64| om >= 0.5 * wp && om <= 3.0 * wp;
    let shape: Vec<f64> = w
        .iter()
        .map(|&om| if band(om) { ship_ramp_ship::waves::jonswap_shape(om, wp, gamma) } else { 0.0 })
        .collect();
    let m0: f64 = shape.iter().zip(&dw).map(|(s, d)| s * d).sum();
    let scale = if m0 > 0.0 { (sea.hs / 4.0).powi(2) / m0 } else { 0.0 };
    let n = criteria.len();
    let (mut var, mut var2) = (vec![0.0; n], vec![0.0; n]);
    for g in 0..w.len() {
        if shape[g] == 0.0 {
            continue;
        }
        let s = shape[g] * scale * dw[g];
        for i in 0..n {
            var[i] += gain[g][i] * s;
            var2[i] += gain[g][i] * s * w[g] * w[g];
        }
    }
    let sigma: Vec<f64> = var.iter().map(|v| v.sqrt()).collect();
    let within: Vec<f64> = criteria
        .iter()
        .zip(&sigma)
        .map(|(k, s)| if *s > 0.0 { erf(k.limit / (s * std::f64::consts::SQRT_2)) } else { 1.0 })
        .collect();
    let expected_max = (0..n)
        .map(|i| {
            let nu = if var[i] > 0.0 {
                (var2[i] / var[i]).sqrt() / (2.0 * std::f64::consts::PI)
            } else {
                0.0
            };
            let x = (2.0 * (nu * span).max(1.0).ln()).sqrt();
            if x > 0.0 {
                sigma[i] * (x + 0.5772 / x)
            } else {
                sigma[i]
            }
        })
        .collect();
    Screened { usable: within.iter().product(), sigma, expected_max, within }
}

/// The error function, from the Chebyshev fit of erfc in Numerical Recipes: |error| < 1.2e-7.
fn erf(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.26551223
            + t * (1.00002368
                + t * (0.37409196
                    + t * (0.09678418
                        + t * (-0.18628806
                            + t * (0.27886807
                                + t * (-1.13520398
                                    + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277)))))))))
            .exp();
    if x >= 0.0 {
        1.0 - r
    } else {
        r - 1.0
    }
}

/// A time-domain cell's outcome.
#[derive(Clone, Debug)]
struct Run {
    usable: f64,
    failed: bool,
    fractions: Vec<f64>,
}

pub fn run(
    root: &Path,
    study_path: &Path,
    study: Study,
    op: &toml::Table,
    out: &Path,
) -> Result<()> {
    let t0 = Instant::now();
    let s = settings(op)?;
    let base = study_path.parent().unwrap_or(Path::new("."));
    let table_path = base.join(
        op.get("scatter").and_then(|v| v.as_str()).context("[operability] scatter (a file)")?,
    );
    let table = NumberTable::read(&table_path)?;
    let col = |n: &str| {
        table
            .names
            .iter()
            .position(|c| c == n)
            .with_context(|| format!("{}: no column {n}", table_path.display()))
    };
    let (c_hs, c_tp, c_p) = (col("wave.Hs")?, col("wave.Tp")?, col("probability")?);
    let seas: Vec<Sea> =
        table.rows.iter().map(|r| Sea { hs: r[c_hs], tp: r[c_tp], p: r[c_p] }).collect();
    if let Some((i, x)) = seas
        .iter()
        .enumerate()
        .find(|(_, x)| !(x.hs > 0.0 && x.tp > 0.0 && x.p >= 0.0 && x.p.is_finite()))
    {
        bail!(
            "{} row {}: Hs {}, Tp {}, probability {}: need Hs > 0, Tp > 0 and a probability >= 0",
            table_path.display(),
            i + 2,
            x.hs,
            x.tp,
            x.p
        );
    }
    let total_p: f64 =
        seas.iter().map(|x| x.p).sum::<f64>() + s.usable_not_run + s.unusable_not_run;
    if (total_p - 1.0).abs() > 1e-3 {
        bail!("the probabilities add up to {total_p}, not 1 (the scatter table's, usable_not_run and unusable_not_run)");
    }
    // The criteria: the usable metric's limits, in the order of `criteria`.
    let usable = study
        .file
        .metrics
        .iter()
        .find(|m| m.name == s.metric)
        .with_context(|| format!("no metric {} in the study", s.metric))?;
    let criteria: Vec<Criterion> = usable
        .limits
        .iter()
        .map(|l| {
            let limit = l.max_abs.with_context(|| {
                format!("the screen needs max_abs limits; {} has none", l.variable)
            })?;
            Ok(Criterion { variable: l.variable.clone(), limit, source: source_of(&l.variable)? })
        })
        .collect::<Result<_>>()?;
    if criteria.len() != s.criteria.len() {
        bail!(
            "[operability] criteria lists {} metrics, the {} metric has {} limits: one metric per limit, in its order",
            s.criteria.len(),
            s.metric,
            criteria.len()
        );
    }
    let settle = usable.settle;
    let span = study.file.experiment.stop.unwrap_or(1800.0) - settle;
    // Each cell's place in the diagram.
    let pos = |n: &str| {
        study.swept.iter().position(|x| x == n).with_context(|| format!("the study sweeps no {n}"))
    };
    let (i_hs, i_tp, i_head, i_seed) = (
        pos("plant.wave.Hs")?,
        pos("plant.wave.Tp")?,
        pos("plant.heading.initial")?,
        pos("plant.wave.seed")?,
    );
    let sea_of: BTreeMap<(u64, u64), usize> =
        seas.iter().enumerate().map(|(i, x)| ((x.hs.to_bits(), x.tp.to_bits()), i)).collect();
    let mut headings: Vec<f64> = study.cells.iter().map(|c| c.values[i_head]).collect();
    headings.sort_by(f64::total_cmp);
    headings.dedup();
    let heading_deg = |h: f64| {
        if study.swept_units[i_head].as_deref() == Some("deg") {
            h
        } else {
            h.to_degrees()
        }
    };
    let key_of = |c: &Cell| -> Result<Key> {
        let sea = sea_of.get(&(c.values[i_hs].to_bits(), c.values[i_tp].to_bits())).with_context(
            || format!("cell {}: its sea is not a row of the scatter table", c.index),
        )?;
        let h =
            headings.iter().position(|x| x.to_bits() == c.values[i_head].to_bits()).unwrap_or(0);
        Ok((c.configuration, h, *sea))
    };
    let configs: Vec<String> = study.configurations.iter().map(|c| c.0.clone()).collect();
    for (name, _, starts) in &study.configurations {
        for (k, v) in starts {
            if k == "plant.wave.gamma"
                && !matches!(v, StartValue::Real(x) if (*x - s.gamma).abs() < 1e-12)
            {
                bail!("configuration {name}: plant.wave.gamma is {v:?}, the screen's [operability] gamma {}", s.gamma);
            }
        }
    }

    // The screen: one linear model per configuration and heading.
    let prep = study.prepare()?;
    let mut first: BTreeMap<(usize, usize), &Cell> = BTreeMap::new();
    for c in &study.cells {
        let (cf, h, _) = key_of(c)?;
        first.entry((cf, h)).or_insert(c);
    }
    let bar = Bar::new("operability screen", "models", first.len());
    let mut screened: BTreeMap<Key, Screened> = BTreeMap::new();
    for (k, ((cf, h), cell)) in first.iter().enumerate() {
        let g = gains(&study, &prep, cell, &criteria).with_context(|| {
            format!("screening {} at {:.0} deg", configs[*cf], heading_deg(headings[*h]))
        })?;
        for (si, sea) in seas.iter().enumerate() {
            screened.insert((*cf, *h, si), screen(&g, *sea, s.gamma, &criteria, span));
        }
        bar.set(k + 1, first.len());
    }
    bar.finish();
    // A configuration with an instance besides the plant has a controller the screen leaves out.
    let has_controller: Vec<bool> = prep.specs.iter().map(|sp| sp.instances.len() > 1).collect();
    drop(prep);
    let screen_s = t0.elapsed().as_secs_f64();

    // The time domain, in two stages. First a sample: every `sample_every`-th cell of the
    // diagram (in key order), whatever the screen says. Then, per configuration and band
    // of the screen's usable fraction whose sample disagrees by more than the tolerance,
    // the band's other cells, the most probable seas first, as far as the budget of runs
    // allows.
    let seeds_per_cell = study.cells.len() / screened.len().max(1);
    let key_of_cell = key_of_index(&study, &key_of)?;
    let mut cells_of: BTreeMap<Key, Vec<usize>> = BTreeMap::new();
    for (index, k) in &key_of_cell {
        cells_of.entry(*k).or_default().push(*index);
    }
    let sampled: BTreeSet<Key> = screened
        .keys()
        .enumerate()
        .filter(|(i, _)| s.sample_every > 0 && i % s.sample_every == 0)
        .map(|(_, k)| *k)
        .collect();
    let cells_csv = out.join("cells.csv");
    set_aside_other_versions(&cells_csv, &study)?;
    let jobs = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let stage = |keys: &BTreeSet<Key>, what: &str| -> Result<(usize, usize)> {
        let indices: Vec<usize> =
            keys.iter().flat_map(|k| cells_of.get(k).cloned().unwrap_or_default()).collect();
        let bar = Bar::new(what, "cells", indices.len());
        let r =
            cosim_study::sweep(&study, &cells_csv, jobs, Some(&indices), &|d, t| bar.set(d, t))?;
        bar.finish();
        Ok(r)
    };
    eprintln!(
        "operability: screened {} cells of the diagram in {screen_s:.1} s; a sample of {} ({} runs) goes to the time domain",
        screened.len(),
        sampled.len(),
        sampled.len() * seeds_per_cell
    );
    stage(&sampled, "operability sample")?;
    let runs1 = read_runs(&cells_csv, &s, &key_of_cell, &sampled, &study, i_seed)?;
    let band_of = |u: f64| BANDS.iter().position(|&(lo, hi)| u >= lo && u <= hi).unwrap_or(0);
    // Per configuration and band: the sample's mean |screen − time domain|.
    // Also the sum and sum of squares of (time domain − screen), for the correction below.
    let mut band_err: BTreeMap<(usize, usize), (usize, f64, f64, f64)> = BTreeMap::new();
    for (k, list) in &runs1 {
        let td = list.iter().map(|r| r.1.usable).sum::<f64>() / list.len() as f64;
        let e = band_err.entry((k.0, band_of(screened[k].usable))).or_default();
        let d = td - screened[k].usable;
        e.0 += 1;
        e.1 += d.abs();
        e.2 += d;
        e.3 += d * d;
    }
    // Per configuration and band with at least 3 sampled cells: the mean difference (the
    // screen's bias there) and its standard error.
    let bias_of = |cf: usize, b: usize| -> Option<(f64, f64)> {
        let &(n, _, sum, sq) = band_err.get(&(cf, b))?;
        if n < 3 {
            return None;
        }
        let m = sum / n as f64;
        let var = ((sq - n as f64 * m * m) / (n as f64 - 1.0)).max(0.0);
        Some((m, (var / n as f64).sqrt()))
    };
    let err_of =
        |cf: usize, b: usize| band_err.get(&(cf, b)).map_or(f64::INFINITY, |e| e.1 / e.0 as f64);
    let mut wanted: Vec<(f64, Key)> = screened
        .iter()
        .filter(|(k, x)| {
            !sampled.contains(k)
                && x.usable > s.unusable_below
                && x.usable < s.usable_above
                && err_of(k.0, band_of(x.usable)) > s.tolerance
        })
        .map(|(k, _)| (seas[k.2].p, *k))
        .collect();
    wanted.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let room = s.budget.saturating_sub(sampled.len() * seeds_per_cell) / seeds_per_cell.max(1);
    let left_out = wanted.len().saturating_sub(room);
    let second: BTreeSet<Key> = wanted.iter().take(room).map(|w| w.1).collect();
    eprintln!(
        "operability: {} cells of bands the sample finds off by more than {} go to the time domain ({} runs){}",
        second.len(),
        s.tolerance,
        second.len() * seeds_per_cell,
        if left_out > 0 { format!("; {left_out} more are left to the screen by the budget of {} runs", s.budget) } else { String::new() }
    );
    stage(&second, "operability time domain")?;
    let run_keys: BTreeSet<Key> = sampled.union(&second).copied().collect();
    let indices: Vec<usize> =
        run_keys.iter().flat_map(|k| cells_of.get(k).cloned().unwrap_or_default()).collect();
    eprintln!(
        "operability: time domain done in {:.0} s on {jobs} threads",
        t0.elapsed().as_secs_f64() - screen_s
    );
    let runs = read_runs(&cells_csv, &s, &key_of_cell, &run_keys, &study, i_seed)?;

    // Per cell of the diagram: the time domain's mean over seeds where it ran, else the
    // screen; the variance of that mean over seeds.
    let nh = headings.len();
    // The heading distribution: uniform, or the `headings` table's (heading_deg,
    // probability), which must give every heading of the study and add up to 1.
    let ph: Vec<f64> = match op.get("headings").and_then(|v| v.as_str()) {
        None => vec![1.0 / nh as f64; nh],
        Some(f) => {
            let path = base.join(f);
            let t = NumberTable::read(&path)?;
            let col = |n: &str| {
                t.names
                    .iter()
                    .position(|c| c == n)
                    .with_context(|| format!("{}: no column {n}", path.display()))
            };
            let (ch, cp) = (col("heading_deg")?, col("probability")?);
            let ph = headings
                .iter()
                .map(|h| {
                    let d = heading_deg(*h);
                    t.rows.iter().find(|r| (r[ch] - d).abs() < 1e-6).map(|r| r[cp]).with_context(
                        || format!("{}: no row for the heading {d} deg", path.display()),
                    )
                })
                .collect::<Result<Vec<f64>>>()?;
            let sum: f64 = ph.iter().sum();
            if (sum - 1.0).abs() > 1e-6 || ph.iter().any(|p| !(*p >= 0.0)) {
                bail!(
                    "{}: the headings' probabilities add up to {sum}, not 1, or one is negative",
                    path.display()
                );
            }
            ph
        }
    };
    let mut value: BTreeMap<Key, (f64, f64, Option<usize>)> = BTreeMap::new();
    for (k, x) in &screened {
        let (u, var, lim) = match runs.get(k) {
            Some(list) if !list.is_empty() => {
                let n = list.len() as f64;
                let mean = list.iter().map(|r| r.1.usable).sum::<f64>() / n;
                let var = if list.len() > 1 {
                    list.iter().map(|r| (r.1.usable - mean).powi(2)).sum::<f64>() / (n - 1.0) / n
                } else {
                    0.0
                };
                // The limiting criterion: a fold-over, else the one holding least of the time.
                let lim = if list.iter().any(|r| r.1.failed) {
                    Some(criteria.len())
                } else if mean < 1.0 {
                    let avg: Vec<f64> = (0..criteria.len())
                        .map(|i| list.iter().map(|r| r.1.fractions[i]).sum::<f64>() / n)
                        .collect();
                    avg.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i)
                } else {
                    None
                };
                (mean, var, lim)
            }
            _ => {
                let lim = if x.usable < 1.0 - 1e-12 {
                    x.within.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i)
                } else {
                    None
                };
                // The screen corrected by its band's bias in the sample (a difference
                // estimator over the systematic sample); uncorrected where the band has
                // fewer than 3 sampled cells.
                let u = bias_of(k.0, band_of(x.usable))
                    .map_or(x.usable, |(m, _)| (x.usable + m).clamp(0.0, 1.0));
                (u, 0.0, lim)
            }
        };
        value.insert(*k, (u, var, lim));
    }
    // The operability with the screen's values uncorrected, for comparison.
    let mut uncorrected = vec![s.usable_not_run; configs.len()];
    for (k, x) in &screened {
        let u = if runs.get(k).is_some_and(|l| !l.is_empty()) { value[k].0 } else { x.usable };
        uncorrected[k.0] += seas[k.2].p * ph[k.1] * u;
    }
    // Operability per configuration and heading, and over the uniform heading distribution.
    let mut by_heading: Vec<Vec<f64>> = vec![vec![s.usable_not_run; nh]; configs.len()];
    let mut var_total = vec![0.0; configs.len()];
    let mut var_heading: Vec<Vec<f64>> = vec![vec![0.0; nh]; configs.len()];
    let mut limited: Vec<Vec<f64>> = vec![vec![0.0; criteria.len() + 1]; configs.len()];
    for ((cf, h, si), (u, var, lim)) in &value {
        let p = seas[*si].p;
        by_heading[*cf][*h] += p * u;
        var_heading[*cf][*h] += p * p * var;
        var_total[*cf] += (p * ph[*h]).powi(2) * var;
        if let Some(l) = lim {
            limited[*cf][*l] += p * ph[*h] * (1.0 - u);
        }
    }
    // Agreement on the cells run both ways.
    let mut agree_rows = Vec::new();
    for (k, list) in &runs {
        if list.is_empty() {
            continue;
        }
        let td = list.iter().map(|r| r.1.usable).sum::<f64>() / list.len() as f64;
        let sc = screened[k].usable;
        agree_rows.push((*k, sc, td, sampled.contains(k)));
    }
    let agreement_of = |rows: &[&Pair]| {
        let n = rows.len();
        let mae = if n > 0 {
            rows.iter().map(|r| (r.1 - r.2).abs()).sum::<f64>() / n as f64
        } else {
            f64::NAN
        };
        let max = rows.iter().map(|r| (r.1 - r.2).abs()).fold(0.0f64, f64::max);
        let bias =
            if n > 0 { rows.iter().map(|r| r.1 - r.2).sum::<f64>() / n as f64 } else { f64::NAN };
        json!({"cells": n, "mean_abs_difference": mae, "max_abs_difference": max, "mean_screen_minus_time_domain": bias})
    };
    // Per configuration: the sample's agreement in each band of the screen's value, the
    // second stage's, and an estimate of the error the screened cells leave in the
    // operability (each screened cell's probability times its band's mean |difference|).
    let mut agreement = serde_json::Map::new();
    let mut screen_error = vec![0.0f64; configs.len()];
    let mut unmeasured = vec![0.0f64; configs.len()];
    let mut band_mass: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    for (k, x) in &screened {
        if runs.get(k).is_some_and(|l| !l.is_empty()) {
            continue;
        }
        let w = seas[k.2].p * ph[k.1];
        match bias_of(k.0, band_of(x.usable)) {
            Some(_) => *band_mass.entry((k.0, band_of(x.usable))).or_default() += w,
            None => unmeasured[k.0] += w,
        }
    }
    // The corrected screen's 95 % error: per band, its mass of screened cells times 1.96
    // standard errors of the band's mean bias, added over the bands (as if independent, in
    // quadrature).
    for (&(cf, b), &w) in &band_mass {
        if let Some((_, se)) = bias_of(cf, b) {
            screen_error[cf] += (1.96 * se * w).powi(2);
        }
    }
    for e in &mut screen_error {
        *e = e.sqrt();
    }
    for (ci, c) in configs.iter().enumerate() {
        let all: Vec<&Pair> = agree_rows.iter().filter(|r| r.0 .0 == ci).collect();
        let bands: Vec<serde_json::Value> = BANDS
            .iter()
            .enumerate()
            .map(|(b, (lo, hi))| {
                let samp: Vec<&Pair> = all.iter().copied().filter(|r| r.3 && band_of(r.1) == b).collect();
                let sec: Vec<&Pair> = all.iter().copied().filter(|r| !r.3 && band_of(r.1) == b).collect();
                let bias = bias_of(ci, b);
                json!({"screen_usable": [lo, hi], "sample": agreement_of(&samp), "second_stage": agreement_of(&sec),
                       "correction": bias.map(|x| x.0), "correction_standard_error": bias.map(|x| x.1)})
            })
            .collect();
        // A sampled cell the screen puts outside the band [unusable_below, usable_above]
        // whose time domain falls on the other side.
        let wrong = all
            .iter()
            .filter(|r| {
                r.3 && ((r.1 >= s.usable_above && r.2 < s.usable_above)
                    || (r.1 <= s.unusable_below && r.2 > s.unusable_below))
            })
            .count();
        agreement.insert(
            c.clone(),
            json!({"by_band": bands, "sampled_outside_on_the_wrong_side": wrong,
                   "screen_error95": screen_error[ci], "probability_screened_without_a_measured_band": unmeasured[ci]}),
        );
    }
    // Diverged cells.
    let mut div_conf = vec![0usize; configs.len()];
    let mut div_sea: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    let mut div_head: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    let mut run_cells = 0usize;
    for ((cf, h, si), list) in &runs {
        run_cells += list.len();
        let d = list.iter().filter(|r| r.1.failed).count();
        div_conf[*cf] += d;
        if d > 0 {
            *div_sea.entry((*cf, *si)).or_default() += d;
            *div_head.entry((*cf, *h)).or_default() += d;
        }
    }

    // Outputs: summary.json, the cell table, figures, report.
    let total_s = t0.elapsed().as_secs_f64();
    let mut confs = serde_json::Map::new();
    let mut best = Vec::new();
    for (ci, c) in configs.iter().enumerate() {
        let op_all = by_heading[ci].iter().zip(&ph).map(|(o, p)| o * p).sum::<f64>();
        let (bh, bo) = by_heading[ci]
            .iter()
            .enumerate()
            .fold((0usize, f64::NEG_INFINITY), |b, (h, o)| if *o > b.1 { (h, *o) } else { b });
        best.push((bh, bo));
        let total_lim: f64 = limited[ci].iter().sum();
        let mut share = serde_json::Map::new();
        for (i, n) in s
            .names
            .iter()
            .chain(std::iter::once(&"diverged (the ramp folded over)".to_string()))
            .enumerate()
        {
            share.insert(
                n.clone(),
                json!(if total_lim > 0.0 { limited[ci][i] / total_lim } else { 0.0 }),
            );
        }
        confs.insert(
            c.clone(),
            json!({
                "operability": op_all,
                "ci95": 1.96 * var_total[ci].sqrt(),
                "screen_error95": screen_error[ci],
                "operability_screen_uncorrected": uncorrected[ci],
                "best_heading_deg": heading_deg(headings[bh]),
                "best_heading_operability": bo,
                "best_heading_ci95": 1.96 * var_heading[ci][bh].sqrt(),
                "limiting_criterion_share": share,
                "by_heading": headings.iter().enumerate().map(|(h, x)| json!({"heading_deg": heading_deg(*x), "operability": by_heading[ci][h]})).collect::<Vec<_>>(),
                "screened_by_the_plant_alone": has_controller[ci],
                "mirror_asymmetry_max": mirror_asymmetry(&headings.iter().map(|x| heading_deg(*x)).collect::<Vec<_>>(), &by_heading[ci]),
            }),
        );
    }
    let diverged = json!({
        "total": div_conf.iter().sum::<usize>(),
        "time_domain_cells": run_cells,
        "by_configuration": configs.iter().zip(&div_conf).map(|(c, d)| (c.clone(), json!(d))).collect::<serde_json::Map<_, _>>(),
        "by_sea": div_sea.iter().map(|((cf, si), d)| json!({"configuration": configs[*cf], "hs": seas[*si].hs, "tp": seas[*si].tp, "cells": d})).collect::<Vec<_>>(),
        "by_heading": div_head.iter().map(|((cf, h), d)| json!({"configuration": configs[*cf], "heading_deg": heading_deg(headings[*h]), "cells": d})).collect::<Vec<_>>(),
    });
    let summary = json!({
        "configurations": confs,
        "diverged": diverged,
        "screen": {
            "cells": screened.len(),
            "time_domain_cells": run_keys.len(),
            "time_domain_runs": indices.len(),
            "sample_cells": sampled.len(),
            "second_stage_cells": second.len(),
            "left_to_the_screen_by_the_budget": left_out,
            "tolerance": s.tolerance,
            "budget_runs": s.budget,
            "usable_above": s.usable_above,
            "unusable_below": s.unusable_below,
            "sample_every": s.sample_every,
            "agreement": agreement,
            "seconds": screen_s,
        },
        "scatter": {"file": table_path.strip_prefix(root).unwrap_or(&table_path).display().to_string(), "seas": seas.len(), "headings": nh,
            "heading_probabilities": ph,
            "gamma": s.gamma, "usable_not_run": s.usable_not_run, "unusable_not_run": s.unusable_not_run},
        "seconds": total_s,
        "study_hash_sha256": study.hash,
    });
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&summary)? + "\n")?;
    // One row per cell of the diagram: the screen's statistics and the value used.
    let mut t = String::from("configuration,heading_deg,hs,tp,probability,screen_usable");
    for k in &criteria {
        t.push_str(&format!(",sigma:{0},expected_max:{0}", k.variable));
    }
    t.push_str(",time_domain_runs,time_domain_usable,usable,limiting\n");
    for (k, x) in &screened {
        let (cf, h, si) = *k;
        let sea = seas[si];
        t.push_str(&format!(
            "{},{},{},{},{},{}",
            configs[cf],
            heading_deg(headings[h]),
            sea.hs,
            sea.tp,
            sea.p,
            x.usable
        ));
        for i in 0..criteria.len() {
            t.push_str(&format!(",{},{}", x.sigma[i], x.expected_max[i]));
        }
        let list = runs.get(k);
        let td = list
            .filter(|l| !l.is_empty())
            .map(|l| l.iter().map(|r| r.1.usable).sum::<f64>() / l.len() as f64);
        let (u, _, lim) = value[k];
        let lim_name = lim.map_or(String::new(), |l| {
            s.names.get(l).cloned().unwrap_or_else(|| "diverged".into())
        });
        t.push_str(&format!(
            ",{},{},{u},{lim_name}\n",
            list.map_or(0, Vec::len),
            td.map_or(String::new(), |x| x.to_string())
        ));
    }
    std::fs::write(out.join("diagram.csv"), t)?;
    plots::init_font();
    let series: Vec<(&str, Vec<(f64, f64)>)> = configs
        .iter()
        .enumerate()
        .map(|(ci, c)| {
            (
                c.as_str(),
                headings
                    .iter()
                    .enumerate()
                    .map(|(h, x)| (heading_deg(*x), by_heading[ci][h]))
                    .collect(),
            )
        })
        .collect();
    plots::polar(
        &out.join("operability-polar.png"),
        "Operability over the North Atlantic scatter diagram, by wave heading",
        &series,
        "fraction of the year usable",
    )?;
    // Per configuration, at its best heading: the limiting criterion of each sea.
    let mut tps: Vec<f64> = seas.iter().map(|x| x.tp).collect();
    tps.sort_by(f64::total_cmp);
    tps.dedup();
    let mut hss: Vec<f64> = seas.iter().map(|x| x.hs).collect();
    hss.sort_by(f64::total_cmp);
    hss.dedup();
    // The criteria, then a fold-over; "usable all the time" takes the maps' grey (index 11).
    let mut names: Vec<&str> = s.names.iter().map(String::as_str).collect();
    names.push("diverged");
    if names.len() > 11 {
        bail!(
            "the limiting-criterion maps have colours for 10 criteria, the study has {}",
            s.names.len()
        );
    }
    names.resize(11, "");
    names.push("usable all the time");
    for (ci, c) in configs.iter().enumerate() {
        let (bh, _) = best[ci];
        let mut cats = vec![vec![None; tps.len()]; hss.len()];
        for (si, sea) in seas.iter().enumerate() {
            let (j, i) = (
                hss.iter().position(|x| *x == sea.hs).unwrap_or(0),
                tps.iter().position(|x| *x == sea.tp).unwrap_or(0),
            );
            let (u, _, lim) = value[&(ci, bh, si)];
            cats[j][i] = Some(lim.unwrap_or(if u >= 1.0 - 1e-12 { names.len() - 1 } else { 0 }));
        }
        plots::categories(
            &out.join(format!("limiting-{}.png", slug(c))),
            &format!(
                "{c}: what limits the ramp in each sea, at its best heading {:.0}°",
                heading_deg(headings[bh])
            ),
            &tps,
            &hss,
            &cats,
            &names,
            "peak period Tp [s]",
            "significant wave height Hs [m]",
        )?;
    }
    let md = report(
        &s,
        &configs,
        &summary,
        &criteria,
        total_s,
        screen_s,
        jobs,
        study_path.strip_prefix(root).unwrap_or(study_path),
    );
    std::fs::write(out.join("report.md"), md)?;
    for (ci, c) in configs.iter().enumerate() {
        let (bh, bo) = best[ci];
        println!(
            "operability: {c}: {:.1} % over all headings (±{:.2}), {:.1} % at the best heading {:.0} deg",
            100.0 * summary["configurations"][c]["operability"].as_f64().unwrap_or(f64::NAN),
            100.0 * summary["configurations"][c]["ci95"].as_f64().unwrap_or(f64::NAN),
            100.0 * bo,
            heading_deg(headings[bh])
        );
    }
    println!("operability: results in {} ({total_s:.0} s: screen {screen_s:.1} s)", out.display());
    Ok(())
}

/// A cell table of another version of the study (another header, or a provenance naming
/// another study hash) is not resumed: it is moved aside, with its provenance, under a
/// name with that version's hash, and kept.
fn set_aside_other_versions(cells_csv: &Path, study: &Study) -> Result<()> {
    if !cells_csv.exists() {
        return Ok(());
    }
    let prov = cosim_study::provenance_path(cells_csv);
    let header_ok =
        std::fs::read_to_string(cells_csv).ok().and_then(|t| t.lines().next().map(str::to_string))
            == Some(study.header().join(","));
    let hash = std::fs::read_to_string(&prov).ok().and_then(|t| cosim_study::provenance_hash(&t));
    if header_ok && hash.as_deref() == Some(study.hash.as_str()) {
        return Ok(());
    }
    let tag: String = hash.as_deref().unwrap_or("unknown").chars().take(12).collect();
    let moved = cells_csv.with_file_name(format!("cells-{tag}.csv"));
    std::fs::rename(cells_csv, &moved)?;
    if prov.exists() {
        std::fs::rename(&prov, cosim_study::provenance_path(&moved))?;
    }
    eprintln!(
        "operability: {} holds another version of the study's cells: kept as {}",
        cells_csv.display(),
        moved.display()
    );
    Ok(())
}

/// The bands of the screen's usable fraction the agreement is measured in.
const BANDS: [(f64, f64); 5] = [(0.0, 0.01), (0.01, 0.5), (0.5, 0.9), (0.9, 0.99), (0.99, 1.0)];

/// Each cell index's place in the diagram.
fn key_of_index(
    study: &Study,
    key_of: &dyn Fn(&Cell) -> Result<Key>,
) -> Result<BTreeMap<usize, Key>> {
    study.cells.iter().map(|c| Ok((c.index, key_of(c)?))).collect()
}

/// The runs of `keys` in the cell table, per key: (seed, outcome).
fn read_runs(
    cells_csv: &Path,
    s: &Settings,
    key_of_cell: &BTreeMap<usize, Key>,
    keys: &BTreeSet<Key>,
    study: &Study,
    i_seed: usize,
) -> Result<BTreeMap<Key, Vec<(f64, Run)>>> {
    let mut reader = csv::ReaderBuilder::new()
        .from_path(cells_csv)
        .with_context(|| format!("reading {}", cells_csv.display()))?;
    let header: Vec<String> = reader.headers()?.iter().map(str::to_string).collect();
    let hpos = |n: &str| {
        header
            .iter()
            .position(|h| h == n)
            .with_context(|| format!("no column {n} in {}", cells_csv.display()))
    };
    let (p_cell, p_m, p_err) = (hpos("cell")?, hpos(&s.metric)?, hpos("error")?);
    let p_crit: Vec<usize> = s.criteria.iter().map(|c| hpos(c)).collect::<Result<_>>()?;
    let seed_of: BTreeMap<usize, f64> =
        study.cells.iter().map(|c| (c.index, c.values[i_seed])).collect();
    let mut runs: BTreeMap<Key, Vec<(f64, Run)>> = BTreeMap::new();
    for rec in reader.records() {
        let f = rec?;
        let num = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(f64::NAN);
        let index = num(p_cell) as usize;
        let Some(k) = key_of_cell.get(&index) else { continue };
        if !keys.contains(k) {
            continue;
        }
        let x = num(p_m);
        let failed = !f.get(p_err).unwrap_or("").is_empty() || !x.is_finite();
        let fractions = p_crit.iter().map(|&i| num(i)).collect();
        runs.entry(*k).or_default().push((
            seed_of[&index],
            Run { usable: if failed { 0.0 } else { x }, failed, fractions },
        ));
    }
    Ok(runs)
}

/// The largest difference of the operability between headings that mirror each other
/// about the wave axis (β and −β; the plant is symmetric about its x–z plane, so the two
/// should agree up to the seeds): NaN where no heading has its mirror.
fn mirror_asymmetry(deg: &[f64], op: &[f64]) -> f64 {
    let mut worst = f64::NAN;
    for (i, d) in deg.iter().enumerate() {
        if let Some(j) = deg.iter().position(|e| (e + d).abs() < 1e-6 && d.abs() > 1e-6) {
            let x = (op[i] - op[j]).abs();
            worst = if worst.is_nan() { x } else { worst.max(x) };
        }
    }
    worst
}

/// A configuration's name as a file name: letters and digits, the rest as single dashes.
fn slug(name: &str) -> String {
    let mut out = String::new();
    for ch in name.chars() {
        if ch.is_ascii_alphanumeric() {
            out.push(ch.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}

/// A criterion's limit in the unit a reader expects.
fn limit_text(k: &Criterion) -> String {
    let v = &k.variable;
    if v.ends_with(".torque") {
        format!("{:.1} MN m", k.limit / 1e6)
    } else if v.ends_with(".pitch") || v.ends_with(".roll") || v.ends_with(".yaw") {
        format!("{:.1} deg", k.limit.to_degrees())
    } else if v.ends_with("Acc") {
        format!("{} m/s² ({:.2} g)", k.limit, k.limit / 9.80665)
    } else if v.ends_with("Rate") {
        format!("{} m/s", k.limit)
    } else {
        format!("{}", k.limit)
    }
}

#[allow(clippy::too_many_arguments)]
fn report(
    s: &Settings,
    configs: &[String],
    sm: &serde_json::Value,
    criteria: &[Criterion],
    total_s: f64,
    screen_s: f64,
    jobs: usize,
    study: &Path,
) -> String {
    let scr = &sm["screen"];
    let mut md =
        String::from("# Operability of the ramp over the North Atlantic scatter diagram\n\n");
    md.push_str(&format!(
        "From `{}` (`cargo xtask operability`): {} seas of the scatter diagram (`{}`) × {} headings × {} configurations = {} cells, \
         each first through the plant's linear model (the screen, {:.1} s). Then the time domain, in two stages: a sample of every {}th \
         cell whatever the screen says ({} cells), which measures the screen's error per band of its value; then, in the bands between \
         {} and {} whose sample is off by more than {}, the other cells, the most probable seas first, within a budget of {} runs ({} \
         cells; {} left to the screen by the budget). {} runs of the study's seeds, {:.0} s in all on {jobs} threads.\n\n",
        study.display(),
        sm["scatter"]["seas"],
        sm["scatter"]["file"].as_str().unwrap_or(""),
        sm["scatter"]["headings"],
        configs.len(),
        scr["cells"],
        screen_s,
        s.sample_every,
        scr["sample_cells"],
        s.unusable_below,
        s.usable_above,
        s.tolerance,
        s.budget,
        scr["second_stage_cells"],
        scr["left_to_the_screen_by_the_budget"],
        scr["time_domain_runs"],
        total_s
    ));
    md.push_str(
        "Operability = Σ over headings and seas of p(heading) p(sea) × the fraction of the time every limit holds: the time domain's mean \
         over seeds where the cell ran, elsewhere the screen's value corrected by the mean difference (time domain − screen) the sample \
         finds in its configuration and band (a difference estimator; uncorrected in a band with fewer than 3 sampled cells). Calm seas \
         count as usable and those above the table as not. The interval over seeds is 1.96 standard errors of the time-domain cells' \
         means; the corrected screen's error is 1.96 standard errors of each band's correction times the band's probability, added in \
         quadrature over the bands; the screen uncorrected is beside them.\n\n| configuration | operability (all headings) | 95 % \
         interval over seeds | the corrected screen's 95 % error | screen uncorrected | best heading [deg] | operability there |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for c in configs {
        let x = &sm["configurations"][c];
        md.push_str(&format!(
            "| {c} | {:.1} % | ±{:.2} points | ±{:.2} points | {:.1} % | {:.0} | {:.1} % (±{:.2}) |\n",
            100.0 * x["operability"].as_f64().unwrap_or(f64::NAN),
            100.0 * x["ci95"].as_f64().unwrap_or(f64::NAN),
            100.0 * x["screen_error95"].as_f64().unwrap_or(f64::NAN),
            100.0 * x["operability_screen_uncorrected"].as_f64().unwrap_or(f64::NAN),
            x["best_heading_deg"].as_f64().unwrap_or(f64::NAN),
            100.0 * x["best_heading_operability"].as_f64().unwrap_or(f64::NAN),
            100.0 * x["best_heading_ci95"].as_f64().unwrap_or(f64::NAN)
        ));
    }
    let asym: Vec<String> = configs
        .iter()
        .map(|c| {
            format!(
                "{c} {:.2}",
                100.0
                    * sm["configurations"][c.as_str()]["mirror_asymmetry_max"]
                        .as_f64()
                        .unwrap_or(f64::NAN)
            )
        })
        .collect();
    md.push_str(&format!(
        "\nHeadings that mirror each other about the wave axis (β and −β) differ by at most (points): {}. The plant is symmetric about its \
         centre plane, so this is what the seeds and the screen's sampling leave; no symmetry is assumed in the sums.\n",
        asym.join(", ")
    ));
    let wide: Vec<&String> = configs
        .iter()
        .filter(|c| {
            !(sm["configurations"][c.as_str()]["ci95"].as_f64().unwrap_or(f64::INFINITY) <= 0.01)
        })
        .collect();
    md.push_str(&if wide.is_empty() {
        "\nWith the study's seeds every configuration's 95 % interval over seeds is within ±1 point.\n".to_string()
    } else {
        format!(
            "\nThe 95 % interval over seeds is wider than ±1 point for {}: more seeds per cell (the study's `plant.wave.seed` sweep) narrow it.\n",
            wide.iter().map(|c| c.as_str()).collect::<Vec<_>>().join(", ")
        )
    });
    md.push_str("\n![operability by heading](operability-polar.png)\n\n## The criteria\n\n| criterion | variable | limit |\n|---|---|---|\n");
    for (n, k) in s.names.iter().zip(criteria) {
        md.push_str(&format!("| {n} | `{}` | {} |\n", k.variable, limit_text(k)));
    }
    md.push_str("\n## What limits the ramp\n\nThe unusable time by the criterion that limits each cell (a fold-over counts as diverged):\n\n| configuration |");
    for n in &s.names {
        md.push_str(&format!(" {n} |"));
    }
    md.push_str(" diverged |\n|---|");
    for _ in 0..=s.names.len() {
        md.push_str("---|");
    }
    md.push('\n');
    for c in configs {
        md.push_str(&format!("| {c} |"));
        let sh = &sm["configurations"][c]["limiting_criterion_share"];
        for n in
            s.names.iter().chain(std::iter::once(&"diverged (the ramp folded over)".to_string()))
        {
            md.push_str(&format!(" {:.1} % |", 100.0 * sh[n].as_f64().unwrap_or(0.0)));
        }
        md.push('\n');
    }
    md.push('\n');
    for c in configs {
        md.push_str(&format!("![{c}: limiting criterion per sea](limiting-{}.png)\n\n", slug(c)));
    }
    md.push_str(
        "## The screen against the time domain\n\nThe usable fraction, screen minus time domain (mean over seeds), by band of the screen's \
         value: the sample (every cell of the band equally likely to be in it) and the second stage's cells; cells, mean |Δ|, mean Δ.\n\n\
         | configuration | band of the screen |  sample | second stage |\n|---|---|---|---|\n",
    );
    for c in configs {
        let a = &scr["agreement"][c];
        let controller =
            sm["configurations"][c]["screened_by_the_plant_alone"].as_bool() == Some(true);
        for b in a["by_band"].as_array().into_iter().flatten() {
            let f = |x: &serde_json::Value| {
                if x["cells"].as_u64() == Some(0) {
                    "—".to_string()
                } else {
                    format!(
                        "{}, {:.3}, {:+.3}",
                        x["cells"],
                        x["mean_abs_difference"].as_f64().unwrap_or(f64::NAN),
                        x["mean_screen_minus_time_domain"].as_f64().unwrap_or(f64::NAN)
                    )
                }
            };
            md.push_str(&format!(
                "| {c}{} | {} to {} | {} | {} |\n",
                if controller { " (screened without its controller)" } else { "" },
                b["screen_usable"][0],
                b["screen_usable"][1],
                f(&b["sample"]),
                f(&b["second_stage"])
            ));
        }
    }
    md.push_str("\nSampled cells the screen puts outside its band whose time domain falls on the other side of it: ");
    let wrong: Vec<String> = configs
        .iter()
        .map(|c| format!("{c} {}", scr["agreement"][c]["sampled_outside_on_the_wrong_side"]))
        .collect();
    md.push_str(&wrong.join(", "));
    md.push_str(".\n");
    md.push_str(&format!(
        "\nDiverged (the ramp folded over) in {} of {} time-domain runs; `summary.json` `/diverged` breaks them down by configuration, sea and \
         heading. `diagram.csv` lists every cell: the screen's σ and expected largest value of each criterion over the run, the time \
         domain's value where it ran, and the criterion that limits it.\n\n## What the assessment leaves out\n\nLong-crested seas (no \
         spreading), one JONSWAP shape (γ = {}) per cell, the hulls' hydrodynamic interaction, mean drift, current and wind. The screen \
         is linear about rest and takes the criteria as independent; a configuration with a controller is screened without it. Both are \
         measured against the time domain above rather than assumed.\n",
        sm["diverged"]["total"], sm["diverged"]["time_domain_cells"], s.gamma
    ));
    md
}

#[cfg(test)]
mod tests {
    #[test]
    fn erf_matches_known_values() {
        for (x, want) in [
            (0.0, 0.0),
            (0.5, 0.5204998778130465),
            (1.0, 0.8427007929497149),
            (2.0, 0.9953222650189527),
            (-1.0, -0.8427007929497149),
        ] {
            assert!((super::erf(x) - want).abs() < 2e-7, "erf({x})");
        }
    }

    #[test]
    fn every_criterion_of_the_study_has_a_source_and_an_unknown_one_is_named() {
        for v in [
            "plant.ramp.pitch",
            "plant.ramp.roll",
            "plant.attach.dzRate",
            "plant.attach.tc.zAcc",
            "plant.attach.sb.zRate",
            "plant.joint.sb.pitch.torque",
        ] {
            super::source_of(v).unwrap();
        }
        let e = super::source_of("plant.energy").unwrap_err().to_string();
        assert!(e.contains("plant.energy"), "{e}");
    }
}
