//! `cargo xtask operability`: the operability of the ramp over a year of weather (see
//! `studies/operability-north-atlantic.toml` and the README): the study's cells run through
//! the studies engine, then per configuration and heading
//! operability = Σ over the sea states run of p(sea state) · mean over seeds of the
//! fraction of time usable, plus the probability of the calm sea states counted usable.
//! A cell whose plant diverged (the ramp folded over) counts as never usable.

use super::plots;
use anyhow::{bail, Context, Result};
use cosim::csv::NumberTable;
use cosim_study::Study;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

/// Per configuration, heading \[deg\] → operability in 0..1.
type ByHeading = BTreeMap<String, Vec<(f64, f64)>>;

pub fn run(root: &Path, study_path: &Path) -> Result<()> {
    let t0 = Instant::now();
    let out = root.join("results/operability");
    std::fs::create_dir_all(&out)?;
    let study = Study::read(study_path)?;
    let cells = out.join("cells.csv");
    // A table of another version of the study is not resumed.
    if cells.exists() && std::fs::read_to_string(&cells).ok().and_then(|t| t.lines().next().map(str::to_string)) != Some(study.header().join(",")) {
        std::fs::remove_file(&cells)?;
    }
    let jobs = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let bar = indicatif::ProgressBar::new(study.cells.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("operability: {bar:40} {pos}/{len} cells, eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let (ran, failed_now) = cosim_study::sweep(&study, &cells, jobs, None, &progress)?;
    bar.finish_and_clear();
    let sweep_s = t0.elapsed().as_secs_f64();
    eprintln!("operability: {ran} cells run ({failed_now} failed) in {sweep_s:.0} s on {jobs} threads");

    let op = study.file.operability.clone().context("the study has no [operability] table")?;
    let get_f = |k: &str| op.get(k).and_then(|v| v.as_float()).with_context(|| format!("[operability] {k} (a number)"));
    let metric = op.get("metric").and_then(|v| v.as_str()).context("[operability] metric")?.to_string();
    let table_path = study_path.parent().unwrap_or(Path::new(".")).join(op.get("table").and_then(|v| v.as_str()).context("[operability] table")?);
    let (usable_not_run, unusable_not_run) = (get_f("usable_not_run")?, get_f("unusable_not_run")?);
    let table = NumberTable::read(&table_path)?;
    let col = |n: &str| table.names.iter().position(|c| c == n).with_context(|| format!("{}: no column {n}", table_path.display()));
    let (c_ss, c_p, c_hs) = (col("sea_state")?, col("probability")?, col("wave.Hs")?);
    let seas: Vec<(f64, f64, f64)> = table.rows.iter().map(|r| (r[c_ss], r[c_p], r[c_hs])).collect();
    let total_p: f64 = seas.iter().map(|s| s.1).sum::<f64>() + usable_not_run + unusable_not_run;
    if (total_p - 1.0).abs() > 1e-3 {
        bail!("the probabilities add up to {total_p}, not 1 (the table's, usable_not_run and unusable_not_run)");
    }

    // The cells: configuration, Hs, heading, metric (NaN or an error: never usable).
    let text = std::fs::read_to_string(&cells)?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().context("an empty cells table")?.split(',').collect();
    let pos = |n: &str| header.iter().position(|h| *h == n).with_context(|| format!("no column {n} in {}", cells.display()));
    let (p_conf, p_hs, p_head, p_m, p_err) =
        (pos("configuration")?, pos("plant.wave.Hs")?, pos("plant.heading.initial")?, pos(&metric)?, pos("error")?);
    // (configuration, heading bits, Hs bits) → (sum of fractions, seeds, diverged seeds).
    let mut acc: BTreeMap<(String, u64, u64), (f64, usize, usize)> = BTreeMap::new();
    for l in lines {
        let f: Vec<&str> = l.splitn(header.len(), ',').collect();
        if f.len() < header.len() {
            continue;
        }
        let (hs, head): (f64, f64) = (f[p_hs].parse()?, f[p_head].parse()?);
        let x: f64 = f[p_m].parse().unwrap_or(f64::NAN);
        let failed = !f[p_err].is_empty() || !x.is_finite();
        let e = acc.entry((f[p_conf].to_string(), head.to_bits(), hs.to_bits())).or_insert((0.0, 0, 0));
        e.0 += if failed { 0.0 } else { x };
        e.1 += 1;
        e.2 += usize::from(failed);
    }
    let mut by: ByHeading = BTreeMap::new();
    let mut per_sea: BTreeMap<(String, u64), Vec<f64>> = BTreeMap::new();
    let mut diverged: BTreeMap<String, usize> = BTreeMap::new();
    let configs: Vec<String> = study.configurations.iter().map(|c| c.0.clone()).collect();
    let headings: Vec<f64> = {
        let mut h: Vec<f64> = acc.keys().map(|k| f64::from_bits(k.1)).collect();
        h.sort_by(f64::total_cmp);
        h.dedup();
        h
    };
    for c in &configs {
        for &h in &headings {
            let mut o = usable_not_run;
            for &(_, p, hs) in &seas {
                let Some(&(sum, n, d)) = acc.get(&(c.clone(), h.to_bits(), hs.to_bits())) else {
                    bail!("no cells for configuration {c}, heading {h}, Hs {hs}");
                };
                let frac = sum / n as f64;
                o += p * frac;
                *diverged.entry(c.clone()).or_default() += d;
                per_sea.entry((c.clone(), hs.to_bits())).or_default().push(frac);
            }
            by.entry(c.clone()).or_default().push((h.to_degrees(), o));
        }
    }

    // Every failed cell of the table (this run's and those resumed from).
    let failed: usize = diverged.values().sum();

    // Outputs.
    let mut csv = String::from("configuration,heading_deg,operability\n");
    for (c, v) in &by {
        for (h, o) in v {
            csv.push_str(&format!("{c},{},{o}\n", round6(*h)));
        }
    }
    std::fs::write(out.join("operability.csv"), csv)?;
    plots::init_font();
    let series: Vec<(&str, Vec<(f64, f64)>)> = configs.iter().map(|c| (c.as_str(), by[c].clone())).collect();
    plots::polar(
        &out.join("operability-polar.png"),
        "Yearly operability in the North Atlantic by wave heading",
        &series,
        "fraction of the year the ramp is usable",
    )?;
    let best = |c: &str| by[c].iter().copied().fold((f64::NAN, f64::NEG_INFINITY), |b, (h, o)| if o > b.1 { (h, o) } else { b });
    let mut json = serde_json::Map::new();
    let mut confs = serde_json::Map::new();
    for c in &configs {
        let (bh, bo) = best(c);
        let mut m = serde_json::Map::new();
        m.insert("best_heading_deg".into(), serde_json::json!(round6(bh)));
        m.insert("best_operability".into(), serde_json::json!(bo));
        let mut bh_map = serde_json::Map::new();
        for (h, o) in &by[c] {
            bh_map.insert(format!("{}", round6(*h)), serde_json::json!(o));
        }
        m.insert("by_heading".into(), serde_json::Value::Object(bh_map));
        m.insert("diverged_cells".into(), serde_json::json!(diverged.get(c).copied().unwrap_or(0)));
        confs.insert(c.clone(), serde_json::Value::Object(m));
    }
    json.insert("configurations".into(), serde_json::Value::Object(confs));
    json.insert("cells".into(), serde_json::json!(study.cells.len()));
    json.insert("failed_cells".into(), serde_json::json!(failed));
    json.insert("seconds".into(), serde_json::json!(t0.elapsed().as_secs_f64()));
    json.insert("study_hash_sha256".into(), serde_json::json!(study.hash));
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&serde_json::Value::Object(json))? + "\n")?;

    let mut md = String::from("# Operability of the ramp in the North Atlantic\n\n");
    md.push_str(&format!(
        "From `{}` ({} cells: {} configurations × {} sea states × {} headings × seeds, {} s each), run by `cargo xtask operability` ({:.0} s for \
            this run on {jobs} threads; cells already in `cells.csv` are not run again; {} cells diverged: the ramp folded over; they count as never usable).\n\n",
        study_path.strip_prefix(root).unwrap_or(study_path).display(),
        study.cells.len(),
        configs.len(),
        seas.len(),
        headings.len(),
        study.file.experiment.stop.unwrap_or(f64::NAN),
        t0.elapsed().as_secs_f64(),
        failed
    ));
    md.push_str("Operability = Σ p(sea state) × (fraction of the time every limit holds, mean over seeds), plus the calm sea states counted usable ");
    md.push_str(&format!(
        "({:.2} %); sea states not run above the table ({:.2} %) count as unusable. The limits and seas are in the study file.\n\n",
        100.0 * usable_not_run,
        100.0 * unusable_not_run
    ));
    md.push_str("| configuration | best heading [deg] | operability there | worst heading [deg] | operability there |\n|---|---|---|---|---|\n");
    for c in &configs {
        let (bh, bo) = best(c);
        let (wh, wo) = by[c].iter().copied().fold((f64::NAN, f64::INFINITY), |b, (h, o)| if o < b.1 { (h, o) } else { b });
        md.push_str(&format!("| {c} | {bh:.0} | {:.1} % | {wh:.0} | {:.1} % |\n", 100.0 * bo, 100.0 * wo));
    }
    md.push_str(
        "\n![operability by heading](operability-polar.png)\n\n## Fraction of the time usable, per sea state (mean over headings and \
        seeds)\n\n| configuration |",
    );
    for (ss, p, hs) in &seas {
        md.push_str(&format!(" SS {ss:.0} (Hs {hs} m, p {:.1} %) |", 100.0 * p));
    }
    md.push_str("\n|---|");
    for _ in &seas {
        md.push_str("---|");
    }
    md.push('\n');
    for c in &configs {
        md.push_str(&format!("| {c} |"));
        for (_, _, hs) in &seas {
            let v = &per_sea[&(c.clone(), hs.to_bits())];
            md.push_str(&format!(" {:.1} % |", 100.0 * v.iter().sum::<f64>() / v.len() as f64));
        }
        md.push('\n');
    }
    md.push_str("\n## By heading\n\n| heading [deg] |");
    for c in &configs {
        md.push_str(&format!(" {c} |"));
    }
    md.push_str("\n|---|");
    for _ in &configs {
        md.push_str("---|");
    }
    md.push('\n');
    for (i, h) in headings.iter().enumerate() {
        md.push_str(&format!("| {:.0} |", h.to_degrees()));
        for c in &configs {
            md.push_str(&format!(" {:.1} % |", 100.0 * by[c][i].1));
        }
        md.push('\n');
    }
    std::fs::write(out.join("report.md"), md)?;
    for c in &configs {
        let (bh, bo) = best(c);
        println!("operability: {c}: {:.1} % at {bh:.0} deg (best heading)", 100.0 * bo);
    }
    println!("operability: results in {} ({:.0} s)", out.display(), t0.elapsed().as_secs_f64());
    Ok(())
}

fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}
