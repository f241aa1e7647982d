//! The operability over a wave scatter diagram (a study whose `[tool.operability]` names a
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

mod report;
mod runs;
mod screen;

use crate::settings::{self, settings};
use crate::tables::column;
use crate::{Job, Options, Outcome};
use anyhow::{bail, Context, Result};
use cosim::csv::NumberTable;
use cosim::spec::StartValue;
use cosim_study::Cell;
use report::{report, slug};
use runs::{key_of_index, mirror_asymmetry, read_runs, set_aside_other_versions, BANDS};
use screen::{extreme, gains, screen, source_of, Criterion, Key, Pair, Screened, Sea};
use serde_json::json;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::time::Instant;

/// A text as one CSV field: quoted (RFC 4180) where it holds a comma, a quote or a line
/// break, as a configuration's name may ("none, seakeeping model").
fn csv_field(t: &str) -> String {
    if t.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", t.replace('"', "\"\""))
    } else {
        t.to_string()
    }
}

/// The scatter assessment of a study.
pub(crate) fn run(job: Job, opts: &Options) -> Result<Outcome> {
    let Job { study_path, study, op, out } = job;
    let op = &op;
    let p = opts.progress;
    let t0 = Instant::now();
    let s = settings(op)?;
    let base = study_path.parent().unwrap_or(Path::new("."));
    let table_path = base.join(
        op.get("scatter")
            .and_then(|v| v.as_str())
            .context("[tool.operability] scatter (a file)")?,
    );
    let table = NumberTable::read(&table_path)?;
    let col = |n: &str| column(&table.names, &table_path, n);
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
            "[tool.operability] criteria lists {} metrics, the {} metric has {} limits: one metric per limit, in its order",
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
                bail!("configuration {name}: plant.wave.gamma is {v:?}, the screen's [tool.operability] gamma {}", s.gamma);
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
    p.start("operability screen", "models", first.len());
    let mut screened: BTreeMap<Key, Screened> = BTreeMap::new();
    for (k, ((cf, h), cell)) in first.iter().enumerate() {
        let g = gains(&study, &prep, cell, &criteria).with_context(|| {
            format!("screening {} at {:.0} deg", configs[*cf], heading_deg(headings[*h]))
        })?;
        for (si, sea) in seas.iter().enumerate() {
            screened.insert((*cf, *h, si), screen(&g, *sea, s.gamma, &criteria, span));
        }
        p.set(k + 1, first.len());
    }
    p.finish();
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
    let jobs = opts.jobs.max(1);
    let stage = |keys: &BTreeSet<Key>, what: &str| -> Result<(usize, usize)> {
        let indices: Vec<usize> =
            keys.iter().flat_map(|k| cells_of.get(k).cloned().unwrap_or_default()).collect();
        p.start(what, "cells", indices.len());
        let r = cosim_study::sweep(&study, &cells_csv, jobs, Some(&indices), &|d, t| p.set(d, t))?;
        p.finish();
        p.note(&format!("operability: {what}: {} cells run ({} failed)", r.0, r.1));
        Ok(r)
    };
    p.note(&format!(
        "operability: screened {} cells of the diagram in {screen_s:.1} s; a sample of {} ({} runs) goes to the time domain",
        screened.len(),
        sampled.len(),
        sampled.len() * seeds_per_cell
    ));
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
    p.note(&format!(
        "operability: {} cells of bands the sample finds off by more than {} go to the time domain ({} runs){}",
        second.len(),
        s.tolerance,
        second.len() * seeds_per_cell,
        if left_out > 0 { format!("; {left_out} more are left to the screen by the budget of {} runs", s.budget) } else { String::new() }
    ));
    stage(&second, "operability time domain")?;
    let run_keys: BTreeSet<Key> = sampled.union(&second).copied().collect();
    let indices: Vec<usize> =
        run_keys.iter().flat_map(|k| cells_of.get(k).cloned().unwrap_or_default()).collect();
    p.note(&format!(
        "operability: time domain done in {:.0} s on {jobs} threads",
        t0.elapsed().as_secs_f64() - screen_s
    ));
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
            let col = |n: &str| column(&t.names, &path, n);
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
    // Go/no-go for the operation: a cell is workable when the statistic of every
    // criterion's largest value over the operation is within its limit. The screen's from
    // its σ and ν; a time-domain run's from its own largest value over the run, carried
    // to the operation's duration by the ratio of the two durations' statistics (the
    // Gumbel scaling of a Gaussian narrow-band response with the screen's ν); a cell's
    // value is the fraction of its seeds workable, a fold-over never.
    let (op_s, stat) = (s.operation.seconds, s.operation.statistic);
    let worst = |ratios: &[f64]| {
        ratios.iter().enumerate().fold((0usize, f64::NEG_INFINITY), |b, (i, r)| {
            if *r > b.1 {
                (i, *r)
            } else {
                b
            }
        })
    };
    let screen_go = |x: &Screened| {
        let r: Vec<f64> = (0..criteria.len())
            .map(|i| extreme(x.sigma[i], x.nu[i], op_s, stat) / criteria[i].limit)
            .collect();
        worst(&r)
    };
    // (workable fraction, the limiting criterion where not workable, from the time domain,
    // the screen's own verdict, the variance of the fraction over seeds)
    let mut go: BTreeMap<Key, (f64, Option<usize>, bool, bool, f64)> = BTreeMap::new();
    // The time domain's largest values over the run against the screen's expected ones.
    let mut extreme_ratio: Vec<Vec<f64>> = vec![Vec::new(); configs.len()];
    for (k, x) in &screened {
        let (screen_lim, screen_worst) = screen_go(x);
        let td = runs.get(k).filter(|l| !l.is_empty() && s.maxima.is_some());
        let v = match td {
            Some(list) => {
                let mut ok = 0usize;
                let mut lims = vec![0.0; criteria.len() + 1];
                for (_, r) in list {
                    if r.failed {
                        lims[criteria.len()] += 1.0;
                        continue;
                    }
                    let ratios: Vec<f64> = (0..criteria.len())
                        .map(|i| {
                            let carried = extreme(1.0, x.nu[i], op_s, stat)
                                / extreme(1.0, x.nu[i], span, settings::Statistic::Expected);
                            r.maxima[i] * carried / criteria[i].limit
                        })
                        .collect();
                    for i in 0..criteria.len() {
                        if x.expected_max[i] > 0.0 && r.maxima[i].is_finite() {
                            extreme_ratio[k.0].push(r.maxima[i] / x.expected_max[i]);
                        }
                    }
                    let (i, w) = worst(&ratios);
                    if w <= 1.0 {
                        ok += 1;
                    } else {
                        lims[i] += 1.0;
                    }
                }
                let lim = (ok < list.len()).then(|| worst(&lims).0);
                let (w, var) = seed_fraction(ok, list.len());
                (w, lim, true, var)
            }
            None => (
                if screen_worst <= 1.0 { 1.0 } else { 0.0 },
                (screen_worst > 1.0).then_some(screen_lim),
                false,
                0.0,
            ),
        };
        go.insert(*k, (v.0, v.1, v.2, screen_worst <= 1.0, v.3));
    }
    // Seas steeper than a stated limit break, which the linear seas do not model: flagged
    // as their own category (Hs over the peak's deep-water wavelength g Tp²/2π).
    const STEEP: f64 = 1.0 / 15.0;
    let steep: Vec<bool> = seas
        .iter()
        .map(|x| x.hs / (9.81 * x.tp * x.tp / (2.0 * std::f64::consts::PI)) > STEEP)
        .collect();
    let mut go_by_heading: Vec<Vec<f64>> = vec![vec![s.usable_not_run; nh]; configs.len()];
    let mut go_steep = vec![0.0; configs.len()];
    let mut go_screen_only = vec![s.usable_not_run; configs.len()];
    let mut go_limited: Vec<Vec<f64>> = vec![vec![0.0; criteria.len() + 1]; configs.len()];
    let mut go_var = vec![0.0; configs.len()];
    let mut go_var_heading: Vec<Vec<f64>> = vec![vec![0.0; nh]; configs.len()];
    for ((cf, h, si), (w, lim, _, screen_ok, var)) in &go {
        let p = seas[*si].p;
        go_by_heading[*cf][*h] += p * w;
        go_var_heading[*cf][*h] += p * p * var;
        go_var[*cf] += (p * ph[*h]).powi(2) * var;
        go_screen_only[*cf] += p * ph[*h] * if *screen_ok { 1.0 } else { 0.0 };
        if let Some(l) = lim {
            go_limited[*cf][*l] += p * ph[*h] * (1.0 - w);
        }
        if steep[*si] {
            go_steep[*cf] += p * ph[*h] * w;
        }
    }
    // Fatigue of the joint moments, from the screen's σ and ν of each in each cell
    // (narrow-band, Rayleigh ranges, the study's S–N curve): per year if the ramp were
    // connected in every sea, and per year connected only where the go/no-go allows;
    // and the largest of one operation's damage over the workable cells.
    const YEAR_S: f64 = 365.25 * 86_400.0;
    let fatigue_json = |ci: usize| -> serde_json::Value {
        let Some(f) = &s.fatigue else { return serde_json::Value::Null };
        let mut per = serde_json::Map::new();
        for &i in &f.criteria {
            let (mut all, mut connected, mut worst_op) = (0.0, 0.0, 0.0f64);
            for ((cf, h, si), x) in &screened {
                if *cf != ci {
                    continue;
                }
                let sigma = crate::fatigue::stress_from_moment(x.sigma[i], f.section_modulus);
                let d = crate::fatigue::narrow_band_damage(sigma, x.nu[i], YEAR_S, &f.curve);
                let w = go[&(*cf, *h, *si)].0;
                let p = seas[*si].p * ph[*h];
                all += p * d;
                connected += p * w * d;
                if w > 0.0 {
                    worst_op = worst_op.max(d * op_s / YEAR_S);
                }
            }
            per.insert(
                s.names[i].clone(),
                json!({"damage_per_year_connected_always": all, "damage_per_year_connected_when_workable": connected,
                       "largest_damage_per_operation": worst_op}),
            );
        }
        json!({"curve": f.curve.name, "section_modulus_m3": f.section_modulus, "by_criterion": per,
               "method": "narrow-band (Rayleigh) damage from the screen's sigma and up-crossing rate, DNV-RP-C203 two-slope curve in air"})
    };
    // Waiting on weather: a sample is workable when its sea (the nearest of the diagram)
    // is workable at the configuration's best heading for it (the crew turns the vessels).
    let series = match &s.weather {
        None => None,
        Some(w) => Some(match (&w.series, w.synthetic) {
            (Some(f), _) => (crate::windows::Series::read(&base.join(f))?, false),
            (None, Some((years, tau, seed))) => {
                let steps = (years * 365.25 * 8.0).round() as usize;
                let (hs, tp, pr): (Vec<f64>, Vec<f64>, Vec<f64>) = (
                    seas.iter().map(|x| x.hs).collect(),
                    seas.iter().map(|x| x.tp).collect(),
                    seas.iter().map(|x| x.p).collect(),
                );
                let sr = crate::windows::synthetic(
                    &hs,
                    &tp,
                    &pr,
                    steps,
                    3.0,
                    tau,
                    crate::windows::Directions::Uniform,
                    seed,
                )?;
                sr.write(&out.join("weather-series.csv"))?;
                (sr, true)
            }
            _ => unreachable!("settings() takes one of series and synthetic"),
        }),
    };
    let weather_json = |ci: usize| -> serde_json::Value {
        let (Some(w), Some((sr, synthetic))) = (&s.weather, &series) else {
            return serde_json::Value::Null;
        };
        let best: Vec<f64> = (0..seas.len())
            .map(|si| (0..nh).map(|h| go[&(ci, h, si)].0).fold(0.0, f64::max))
            .collect();
        let hs_max = seas.iter().map(|x| x.hs).fold(0.0, f64::max);
        let hs_min = seas.iter().map(|x| x.hs).fold(f64::INFINITY, f64::min);
        let workable = |hs: f64, tp: f64, _dir: f64| {
            if hs < hs_min {
                return true;
            }
            if hs > hs_max * 1.05 {
                return false;
            }
            let near = seas
                .iter()
                .enumerate()
                .min_by(|a, b| {
                    let d = |x: &Sea| ((x.hs - hs) / 0.5).powi(2) + (x.tp - tp).powi(2);
                    d(a.1).total_cmp(&d(b.1))
                })
                .map(|(i, _)| i)
                .unwrap_or(0);
            best[near] >= 0.5
        };
        let mut j =
            crate::windows::summary(sr, &workable, op_s / 3600.0, w.contingency, w.deadline_h);
        j["series"] = json!(match (&w.series, synthetic) {
            (Some(f), _) => f.clone(),
            _ => "weather-series.csv (synthetic: a Markov chain on the scatter diagram; use a hindcast)".to_string(),
        });
        j
    };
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
        let go_all = go_by_heading[ci].iter().zip(&ph).map(|(o, p)| o * p).sum::<f64>();
        let go_total: f64 = go_limited[ci].iter().sum();
        let mut go_share = serde_json::Map::new();
        for (i, n) in s
            .names
            .iter()
            .chain(std::iter::once(&"diverged (the ramp folded over)".to_string()))
            .enumerate()
        {
            go_share.insert(
                n.clone(),
                json!(if go_total > 0.0 { go_limited[ci][i] / go_total } else { 0.0 }),
            );
        }
        let mut er = extreme_ratio[ci].clone();
        er.sort_by(f64::total_cmp);
        let q = |f: f64| er.get(((er.len() as f64 - 1.0) * f).round() as usize).copied();
        let go_no_go = json!({
            "operability": go_all,
            "ci95": 1.96 * go_var[ci].sqrt(),
            "by_heading_ci95": go_var_heading[ci].iter().map(|v| 1.96 * v.sqrt()).collect::<Vec<_>>(),
            "operability_screen": go_screen_only[ci],
            "by_heading": headings.iter().enumerate().map(|(h, x)| json!({"heading_deg": heading_deg(*x), "operability": go_by_heading[ci][h]})).collect::<Vec<_>>(),
            "limiting_criterion_share": go_share,
            "time_domain_cells": go.iter().filter(|(k, v)| k.0 == ci && v.2).count(),
            "workable_in_breaking_steep_seas": go_steep[ci],
            "time_domain_max_over_screen_expected_max": {"runs_and_criteria": er.len(), "median": q(0.5), "p05": q(0.05), "p95": q(0.95)},
        });
        confs.insert(
            c.clone(),
            json!({
                "go_no_go": go_no_go,
                "fatigue": fatigue_json(ci),
                "waiting_on_weather": weather_json(ci),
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
        "operation": {"duration_h": op_s / 3600.0, "statistic": match stat { settings::Statistic::Expected => "expected", settings::Statistic::MostProbable => "most-probable" },
            "time_domain_maxima": s.maxima.is_some()},
        "breaking_steep_seas": {"steepness_limit": STEEP, "seas": steep.iter().filter(|x| **x).count(),
            "probability": seas.iter().zip(&steep).filter(|(_, st)| **st).map(|(x, _)| x.p).sum::<f64>(),
            "note": "Hs / (g Tp^2 / 2 pi) above the limit: such seas break, which the linear seas do not model; their cells are computed as the others and counted here"},
        "scatter": {"file": opts.shown(&table_path).display().to_string(), "seas": seas.len(), "headings": nh,
            "heading_probabilities": ph,
            "gamma": s.gamma, "usable_not_run": s.usable_not_run, "unusable_not_run": s.unusable_not_run},
        "seconds": total_s,
        "study_hash_sha256": study.hash,
    });
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&summary)? + "\n")?;
    // One row per cell of the diagram: the screen's statistics and the value used.
    let mut t = String::from("configuration,heading_deg,hs,tp,probability,screen_usable");
    for k in &criteria {
        t.push_str(&format!(",sigma:{0},expected_max:{0},nu:{0}", k.variable));
    }
    t.push_str(",time_domain_runs,time_domain_usable,usable,limiting,workable,workable_limiting\n");
    for (k, x) in &screened {
        let (cf, h, si) = *k;
        let sea = seas[si];
        t.push_str(&format!(
            "{},{},{},{},{},{}",
            csv_field(&configs[cf]),
            heading_deg(headings[h]),
            sea.hs,
            sea.tp,
            sea.p,
            x.usable
        ));
        for i in 0..criteria.len() {
            t.push_str(&format!(",{},{},{}", x.sigma[i], x.expected_max[i], x.nu[i]));
        }
        let list = runs.get(k);
        let td = list
            .filter(|l| !l.is_empty())
            .map(|l| l.iter().map(|r| r.1.usable).sum::<f64>() / l.len() as f64);
        let (u, _, lim) = value[k];
        let lim_name = lim.map_or(String::new(), |l| {
            s.names.get(l).cloned().unwrap_or_else(|| "diverged".into())
        });
        let (w, glim, _, _, _) = go[k];
        let glim_name = glim.map_or(String::new(), |l| {
            s.names.get(l).cloned().unwrap_or_else(|| "diverged".into())
        });
        t.push_str(&format!(
            ",{},{},{u},{lim_name},{w},{glim_name}\n",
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
        opts.shown(study_path),
        &opts.command,
    );
    std::fs::write(out.join("report.md"), md)?;
    let mut headline: Vec<String> = configs
        .iter()
        .enumerate()
        .map(|(ci, c)| {
            let (bh, bo) = best[ci];
            let x = &summary["configurations"][c];
            format!(
                "operability: {c}: go/no-go for a {:.1} h operation {:.1} % over all headings; fraction of the time within the limits {:.1} % (±{:.2}), {:.1} % at the best heading {:.0} deg",
                op_s / 3600.0,
                100.0 * x["go_no_go"]["operability"].as_f64().unwrap_or(f64::NAN),
                100.0 * x["operability"].as_f64().unwrap_or(f64::NAN),
                100.0 * x["ci95"].as_f64().unwrap_or(f64::NAN),
                100.0 * bo,
                heading_deg(headings[bh])
            )
        })
        .collect();
    headline.push(format!(
        "operability: results in {} ({total_s:.0} s: screen {screen_s:.1} s)",
        out.display()
    ));
    Ok(Outcome { dir: out.to_path_buf(), summary, headline })
}

/// The fraction of `n` seeds that are workable (`ok` of them) and its variance as an
/// estimate of the cell's probability: each seed workable or not, the seeds' sample
/// variance n/(n − 1) w (1 − w) over n, as the usable fraction's (none from one seed).
fn seed_fraction(ok: usize, n: usize) -> (f64, f64) {
    let w = ok as f64 / n as f64;
    let var = if n > 1 { w * (1.0 - w) / (n as f64 - 1.0) } else { 0.0 };
    (w, var)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    #[test]
    fn a_configuration_name_with_a_comma_stays_one_csv_field() {
        assert_eq!(super::csv_field("none"), "none");
        let f = super::csv_field("none, seakeeping \"model\"");
        assert_eq!(f, "\"none, seakeeping \"\"model\"\"\"");
        let line = format!("{f},1\n");
        let mut r = csv::ReaderBuilder::new().has_headers(false).from_reader(line.as_bytes());
        let rec = r.records().next().unwrap().unwrap();
        assert_eq!((rec.len(), &rec[0]), (2, "none, seakeeping \"model\""));
    }
}

#[cfg(test)]
mod seed_tests {
    use super::seed_fraction;

    #[test]
    fn a_cells_workable_fraction_has_the_variance_of_its_seeds_mean() {
        // 1 of 2: the seeds 1 and 0 have sample variance 1/2, the mean's 1/4.
        assert_eq!(seed_fraction(1, 2), (0.5, 0.25));
        // 2 of 5: values 1, 1, 0, 0, 0; sample variance (2·0.36 + 3·0.16)/4 = 0.3, over 5.
        let (w, v) = seed_fraction(2, 5);
        assert!((w - 0.4).abs() < 1e-15 && (v - 0.06).abs() < 1e-15, "{v}");
        // All alike, or one seed: no spread to measure.
        assert_eq!(seed_fraction(5, 5), (1.0, 0.0));
        assert_eq!(seed_fraction(0, 3), (0.0, 0.0));
        assert_eq!(seed_fraction(1, 1), (1.0, 0.0));
    }
}
