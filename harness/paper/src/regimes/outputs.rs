//! The regimes' figures and their part of `summary.json`.

use super::text::*;
use super::types::*;
use crate::studies::DEG;
use anyhow::Result;
use cosim_study::regimes::STANDARD_BANDS;
use plots::{lines, Panel};
use serde_json::json;
use std::path::Path;

pub fn figures(r: &RegimesStudy, out: &Path) -> Result<()> {
    for c in r.sweeps.iter().chain([&r.loads_at_rest]) {
        let (ux, uy): (Vec<f64>, Vec<f64>) = c.up.iter().copied().unzip();
        let (dx, dy): (Vec<f64>, Vec<f64>) = c.down.iter().copied().unzip();
        let title = format!("{}: swept up then down, {} s per level", c.what, c.hold);
        lines(
            &out.join(format!("regime_{}.png", c.name)),
            "wave amplitude a [m]",
            &[Panel {
                title: &title,
                y_label: "half range [deg]",
                lines: vec![("sweep up", &ux, &uy), ("sweep down", &dx, &dy)],
            }],
        )?;
    }
    let f = &r.roll_frequency;
    let w: Vec<f64> = f.points.iter().map(|p| p.0).collect();
    let lin: Vec<f64> = f.points.iter().map(|p| p.2).collect();
    let small: Vec<f64> = f.points.iter().map(|p| p.1[0]).collect();
    let cal: Vec<f64> = f.points.iter().map(|p| p.1[1]).collect();
    let big: Vec<f64> = f.points.iter().map(|p| p.1[2]).collect();
    let (l0, l1, l2) = (
        format!("a = {:.2} m", f.amplitudes[0]),
        format!("a = {:.3} m (calibrated)", f.amplitudes[1]),
        format!("a = {:.2} m", f.amplitudes[2]),
    );
    lines(
        &out.join("pr_roll_frequency.png"),
        "wave frequency [rad/s]",
        &[Panel {
            title: "PR T-Craft joint roll per metre of wave amplitude",
            y_label: "half range per amplitude [deg/m]",
            lines: vec![
                ("linear model", &w, &lin),
                (&l0, &w, &small),
                (&l1, &w, &cal),
                (&l2, &w, &big),
            ],
        }],
    )?;
    Ok(())
}

pub fn json(r: &RegimesStudy) -> (serde_json::Value, serde_json::Value) {
    let mut regimes = serde_json::Map::new();
    for (k, c) in r.sweeps.iter().enumerate() {
        let long = r.sweep_long.get(k);
        let br: Vec<serde_json::Value> = c
            .found
            .branches
            .iter()
            .map(|b| {
                let (lo, hi) = b.levels();
                json!({"sweep": b.sweep, "amplitude_range": [lo, hi], "values_deg": b.points.iter().map(|p| p.1).collect::<Vec<_>>()})
            })
            .collect();
        let jumps: Vec<serde_json::Value> = c
            .found
            .jumps
            .iter()
            .map(|j| {
                json!({"sweep": j.sweep, "from_amplitude": j.from_level, "to_amplitude": j.to_level,
                "from_deg": j.from_value, "to_deg": j.to_value})
            })
            .collect();
        regimes.insert(
            c.name.to_string(),
            json!({
                "what": c.what,
                "branches": br,
                "jumps": jumps,
                "coexisting": c.found.coexisting.iter().map(|x| json!({"amplitude": x.0, "up_deg": x.1, "down_deg": x.2})).collect::<Vec<_>>(),
                "at_calibration": branch_at(c, r.calibrated),
                "transient": long.map(|l| l.windows.transient),
                "window_spread": long.map(|l| l.windows.spread),
                "lyapunov_efold_s": long.and_then(|l| l.efold_s),
                "long_run_s": long.map(|l| l.span),
            }),
        );
    }
    let roll: Vec<serde_json::Value> = r
        .pr_roll
        .iter()
        .map(|c| {
            json!({
                "amplitude": c.amplitude,
                "run_s": c.span,
                "lyapunov_efold_s": c.efold_s,
                "window_half_ranges_deg": c.windows.half_ranges.iter().map(|x| x * DEG).collect::<Vec<_>>(),
                "window_spread": c.windows.spread,
                "transient": c.windows.transient,
                "band_fractions": STANDARD_BANDS.iter().zip(&c.bands).map(|(b, x)| (b.0.to_string(), json!(x))).collect::<serde_json::Map<_, _>>(),
            })
        })
        .collect();
    regimes.insert("pr_tc_joint_roll_long_runs".into(), json!(roll));
    let sens = json!({
        "calibrated_amplitude": r.calibrated,
        "factors": [0.9, 1.0, 1.1],
        "headlines": r.sensitivity.iter().map(|(n, u, v)| json!({"headline": n, "unit": u, "values": v})).collect::<Vec<_>>(),
    });
    let starts: Vec<serde_json::Value> = r
        .es_starts
        .iter()
        .map(|((r0, b0), [d, p])| {
            json!({"start": {"r": r0, "heading_deg": b0},
                   "dithered": {"r": d.0, "heading_deg": d.1, "ramp_pitch_amplitude_deg": d.2},
                   "paper_loop": {"r": p.0, "heading_deg": p.1, "ramp_pitch_amplitude_deg": p.2}})
        })
        .collect();
    regimes.insert("es_starts".into(), json!(starts));
    regimes.insert(
        "pr_cross_turned".into(),
        json!(r
            .cross_turned
            .iter()
            .map(|(a, c)| match c {
                CrossTurned::Bounded { roll_deg, yaw_deg } =>
                    json!({"amplitude": a, "tc_joint_roll_half_range_deg": roll_deg, "max_tc_joint_yaw_deg": yaw_deg}),
                CrossTurned::FoldedAt(t) => json!({"amplitude": a, "folds_over_at_s": t}),
            })
            .collect::<Vec<_>>()),
    );
    regimes.insert(
        "pr_roll_linear".into(),
        json!({
            "omega": OMEGA,
            "deg_per_m_at_omega": at(&r.pr_roll_linear[0], OMEGA),
            "peaks": crate::frequency::peaks(&r.pr_roll_linear[0]).iter().map(|p| json!({"omega": p.0, "deg_per_m": p.1})).collect::<Vec<_>>(),
            "stiff_tc_roll_k": STIFF_TC_ROLL,
            "peaks_stiff": crate::frequency::peaks(&r.pr_roll_linear[1]).iter().map(|p| json!({"omega": p.0, "deg_per_m": p.1})).collect::<Vec<_>>(),
            "response": r.pr_roll_linear[0].iter().map(|p| [p.0, p.1]).collect::<Vec<_>>(),
            "time_domain_small": r.pr_roll_small.iter().map(|(a, v)| json!({"amplitude": a, "tc_joint_roll_amplitude_deg": v,
                "over_linear": v / (at(&r.pr_roll_linear[0], OMEGA) * a)})).collect::<Vec<_>>(),
        }),
    );
    regimes.insert(
        "pr_tilt_alone".into(),
        json!(r
            .tilt_alone
            .iter()
            .map(|x| json!({"amplitude": x.amplitude, "seed_heading_rad": TILT_SEED_RAD, "run_s": x.span,
                "tc_joint_pitch_half_range_deg": x.pitch_deg, "tc_joint_roll_max_first_third_deg": x.early_deg,
                "tc_joint_roll_max_last_third_deg": x.late_deg, "growth": x.growth(), "stopped": x.stopped}))
            .collect::<Vec<_>>()),
    );
    let c = &r.loads_at_rest;
    regimes.insert(
        "pr_loads_at_rest".into(),
        json!({"what": c.what, "wave_pose": 2, "hold_s": c.hold, "up_deg": c.up, "down_deg": c.down,
            "jumps": c.found.jumps.len(), "coexisting": c.found.coexisting.len()}),
    );
    let f = &r.roll_frequency;
    let peaks: Vec<serde_json::Value> = (0..3)
        .map(|k| {
            let (p, b) = (f.peak(k), f.band(k));
            json!({"amplitude": f.amplitudes[k], "omega": p.0, "deg_per_m": p.1, "half_power_band": [b.0, b.1]})
        })
        .collect();
    regimes.insert(
        "pr_roll_frequency".into(),
        json!({"amplitudes": f.amplitudes, "run_s": f.span, "peaks": peaks,
            "points": f.points.iter().map(|(w, v, l)| json!({"omega": w, "deg_per_m": v, "linear_deg_per_m": l})).collect::<Vec<_>>()}),
    );
    regimes.insert(
        "sb_roll_k".into(),
        json!(r
            .sb_roll_k
            .iter()
            .map(|(k, v)| json!({"k": k, "max_sb_joint_roll_deg": v}))
            .collect::<Vec<_>>()),
    );
    regimes.insert(
        "bem_damping".into(),
        json!(r
            .bem_damping
            .iter()
            .map(|(w, z, v)| json!({"damped": w, "zeta_pitch": z, "ramp_pitch_half_range_deg": v}))
            .collect::<Vec<_>>()),
    );
    (serde_json::Value::Object(regimes), sens)
}
