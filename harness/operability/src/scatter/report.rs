//! The scatter assessment's report.md, from its summary.

use super::screen::Criterion;
use crate::settings::Settings;
use std::path::Path;

/// A configuration's name as a file name: letters and digits, the rest as single dashes.
pub(super) fn slug(name: &str) -> String {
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
pub(super) fn limit_text(k: &Criterion) -> String {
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
pub(super) fn report(
    s: &Settings,
    configs: &[String],
    sm: &serde_json::Value,
    criteria: &[Criterion],
    total_s: f64,
    screen_s: f64,
    jobs: usize,
    study: &Path,
    command: &str,
) -> String {
    let scr = &sm["screen"];
    let mut md =
        String::from("# Operability of the ramp over the North Atlantic scatter diagram\n\n");
    md.push_str(&format!(
        "From `{}` (`{}`): {} seas of the scatter diagram (`{}`) × {} headings × {} configurations = {} cells, \
         each first through the plant's linear model (the screen, {:.1} s). Then the time domain, in two stages: a sample of every {}th \
         cell whatever the screen says ({} cells), which measures the screen's error per band of its value; then, in the bands between \
         {} and {} whose sample is off by more than {}, the other cells, the most probable seas first, within a budget of {} runs ({} \
         cells; {} left to the screen by the budget). {} runs of the study's seeds, {:.0} s in all on {jobs} threads.\n\n",
        study.display(),
        command,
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
    let opn = &sm["operation"];
    md.push_str(&format!(
        "\n## Go/no-go for an operation of {:.1} h\n\nA crew decides whether to start: a cell (sea and heading) is workable when the {} \
         largest value of every criterion over the operation's {:.1} h stays within its limit. The screen's from each criterion's σ and \
         zero up-crossing rate (the Gaussian narrow-band maxima of Cartwright and Longuet-Higgins); {}. The operability is the probability \
         of the workable cells; the fraction of the time within the limits (above) answers another question. The interval over seeds is \
         1.96 standard errors of the time-domain cells' workable fractions (each seed workable or not), weighted as the operability; the \
         screened cells add none.\n\n| configuration | go/no-go operability | 95 % interval over seeds | the screen's alone | time-domain \
         cells | time domain's largest over the run / screen's expected (median, 5–95 %) |\n|---|---|---|---|---|---|\n",
        opn["duration_h"].as_f64().unwrap_or(f64::NAN),
        if opn["statistic"] == "expected" { "expected (mean)" } else { "most probable" },
        opn["duration_h"].as_f64().unwrap_or(f64::NAN),
        if opn["time_domain_maxima"].as_bool() == Some(true) {
            "where a cell ran in the time domain, each seed's own largest value over the run, carried to the operation's duration by the ratio \
             of the two durations' maxima, and the cell's value the fraction of its seeds workable"
        } else {
            "the study names no maxima metrics, so the time domain does not enter"
        }
    ));
    for c in configs {
        let g = &sm["configurations"][c]["go_no_go"];
        let r = &g["time_domain_max_over_screen_expected_max"];
        let f = |v: &serde_json::Value| v.as_f64().map_or("–".to_string(), |x| format!("{x:.2}"));
        md.push_str(&format!(
            "| {c} | {:.1} % | ±{:.1} points | {:.1} % | {} | {} ({}–{}) |\n",
            100.0 * g["operability"].as_f64().unwrap_or(f64::NAN),
            100.0 * g["ci95"].as_f64().unwrap_or(f64::NAN),
            100.0 * g["operability_screen"].as_f64().unwrap_or(f64::NAN),
            g["time_domain_cells"],
            f(&r["median"]),
            f(&r["p05"]),
            f(&r["p95"])
        ));
    }
    if sm["configurations"][configs[0].as_str()]["fatigue"].is_object() {
        let f0 = &sm["configurations"][configs[0].as_str()]["fatigue"];
        md.push_str(&format!(
            "\n## Fatigue of the joints\n\nEach joint moment's damage from the screen's σ and up-crossing rate in every cell (narrow-band: \
             Rayleigh ranges of the stress M / W, W = {} m³, on the DNV-RP-C203 curve {} in air, Miner's sum), per year of the scatter \
             diagram: with the ramp connected in every sea, and connected only in the cells the go/no-go allows; and the largest damage \
             of one operation in a workable cell.\n\n| configuration | criterion | damage per year, always connected | per year, \
             connected when workable | largest per operation |\n|---|---|---|---|---|\n",
            f0["section_modulus_m3"], f0["curve"].as_str().unwrap_or("")
        ));
        for c in configs {
            if let Some(by) = sm["configurations"][c]["fatigue"]["by_criterion"].as_object() {
                for (n, x) in by {
                    let g = |k: &str| x[k].as_f64().map_or("–".into(), |v| format!("{v:.3e}"));
                    md.push_str(&format!(
                        "| {c} | {n} | {} | {} | {} |\n",
                        g("damage_per_year_connected_always"),
                        g("damage_per_year_connected_when_workable"),
                        g("largest_damage_per_operation")
                    ));
                }
            }
        }
    }
    if sm["configurations"][configs[0].as_str()]["waiting_on_weather"].is_object() {
        let w0 = &sm["configurations"][configs[0].as_str()]["waiting_on_weather"];
        md.push_str(&format!(
            "\n## Waiting on weather\n\nOver the series {} ({} samples every {} h): a sample is workable when its sea (the nearest of \
             the diagram) is workable at the configuration's best heading for it; the operation needs a window of {} h (its {} h times a \
             contingency of {}). From each moment the operation is ready, the wait until a long-enough window starts, and whether it is \
             done within {} h. A synthetic series only shows the method: give a hindcast of the site (`weather = {{ series = \
             \"hindcast.csv\" }}`, columns time_h, hs, tp, dir_deg).\n\n| configuration | workable samples | windows | expected wait [h] \
             | done within the deadline |\n|---|---|---|---|---|\n",
            w0["series"].as_str().unwrap_or(""),
            w0["samples"],
            w0["step_h"],
            w0["reference_period_h"],
            w0["duration_h"],
            w0["contingency"],
            w0["deadline_h"]
        ));
        for c in configs {
            let w = &sm["configurations"][c]["waiting_on_weather"];
            md.push_str(&format!(
                "| {c} | {:.1} % | {} | {} | {:.1} % |\n",
                100.0 * w["fraction_workable"].as_f64().unwrap_or(f64::NAN),
                w["windows"],
                w["expected_wait_h"].as_f64().map_or("none".into(), |x| format!("{x:.1}")),
                100.0 * w["p_within_deadline"].as_f64().unwrap_or(f64::NAN)
            ));
        }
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
