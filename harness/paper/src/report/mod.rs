//! The checks, the comparison with the paper (docs/model.md §8), `summary.json` and
//! `report.md` of the paper's studies.

mod checks;
mod comparison;
mod inputs;
mod json;
mod markdown;
mod template;

pub use checks::checks;
pub use inputs::Studies;

use crate::studies::TORQUE_REFERENCE;
use crate::Scale;
use anyhow::Result;
use comparison::comparison;
use json::*;
use markdown::markdown;
use serde_json::json;
use std::path::Path;

pub fn write(out: &Path, s: &Studies, checks: &[(String, bool)], scale: Scale) -> Result<()> {
    let cmp = comparison(s);
    let f = &s.fins;
    let a = &s.absorber;
    let mut summary = json!({
        "reduced": scale.quick,
        "sea": {
            "regular_amplitude": s.sea.calibrated,
            "amplitude_rule": s.sea.rule,
            "half_hs_amplitude": s.sea.half_hs,
            "calibration_joint_pitch_deg": s.sea.achieved_deg,
            "half_hs_joint_pitch_deg": s.sea.half_hs_deg,
        },
        "es": es_json(&s.es),
        "es_half_hs": es_json(&s.es_half_hs),
        "passive": s.passive.iter().map(passive_json).collect::<Vec<_>>(),
        "passive_half_hs": s.passive_half_hs.iter().map(passive_json).collect::<Vec<_>>(),
        "diagnosis": s.diagnosis.iter().map(|d| json!({"id": d.id, "what": d.what, "amplitude": d.amplitude, "run": passive_json(&d.row)}))
            .collect::<Vec<_>>(),
        "fins": {
            "seeds": f.seeds.len(),
            "sigma_dz_open": f.sigma_open,
            "sigma_dz_closed": f.sigma_closed,
            "max_dz_open": f.mean_max_open,
            "max_dz_closed": f.mean_max_closed,
            "max_dz_open_spread": f.spread_max_open,
            "max_dz_closed_spread": f.spread_max_closed,
            "max_dz_open_unity_power": f.mean_max_open_unity_power,
            "regular_head_waves": f.regular.iter().map(|r| json!({"omega": r.0, "sigma_dz_open": r.1, "sigma_dz_closed": r.2})).collect::<Vec<_>>(),
            "white_noise_realisation": {"sigma_dz_open": f.white_noise[0], "sigma_dz_closed": f.white_noise[1],
                "max_dz_open": f.white_noise[2], "max_dz_closed": f.white_noise[3]},
            "per_seed": f.seeds.iter().map(|r| json!({"seed": r.seed, "sigma_open": r.sigma_open, "sigma_closed": r.sigma_closed,
                "max_open": r.max_open, "max_closed": r.max_closed, "peak_torque": r.peak_torque})).collect::<Vec<_>>(),
            "peak_torque": f.peak_torque,
            "fin_force": f.fin_force,
            "fin_area": f.fin_area,
        },
        "absorber_es": {
            "final_k_tc": a.final_k.0,
            "final_k_sb": a.final_k.1,
            "final_cost": a.final_cost,
            "grid_best_k_tc": a.grid_best.0,
            "grid_best_k_sb": a.grid_best.1,
            "grid_best_cost": a.grid_best.2,
            "start_cost": a.start_cost,
            "torque_reference": TORQUE_REFERENCE,
            "grid": {"log10_k": a.log_k, "cost": a.cost},
        },
        "hydro_models": hydro_json(&s.hydro),
        "frequency_check": crate::frequency::json(&s.frequency),
        "interaction": crate::frequency::interaction_json(&s.frequency),
        "regimes": crate::regimes::json(&s.regimes).0,
        "calibration": {"sensitivity": crate::regimes::json(&s.regimes).1},
        "comparison": cmp.iter().map(|c| json!({"quantity": c.quantity, "paper": c.paper, "paper_value": c.paper_value, "model": c.model,
            "unit": c.unit, "verdict": c.verdict, "cause": c.cause})).collect::<Vec<_>>(),
        "checks": checks.iter().map(|(t, ok)| json!({"check": t, "passed": ok})).collect::<Vec<_>>(),
        "seconds": s.times.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
    });
    // Both ES loops from every start, beside the ES study they extend (`/es/starts`).
    summary["es"]["starts"] = crate::regimes::json(&s.regimes).0["es_starts"].clone();
    summary["replays"] = s
        .replays
        .iter()
        .map(|x| {
            (x.slug.to_string(), json!({"html": x.html, "still": x.still.as_ref().ok(), "at_s": x.at, "folded_at_s": x.folded_at, "title": x.title}))
        })
        .collect::<serde_json::Map<_, _>>()
        .into();
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&summary)?)?;
    std::fs::write(out.join("report.md"), markdown(s, checks, &cmp, scale)?)?;
    Ok(())
}
