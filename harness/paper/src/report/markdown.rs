//! `report.md`.

use super::comparison::*;
use super::inputs::*;
use super::template;
use crate::studies::{
    PassiveRow, DEG, REGULAR_FIN_AMPLITUDE, SAELID_HS, TORQUE_REFERENCE, UNITY_POWER_HS,
};
use crate::Scale;
use anyhow::Result;
use serde_json::json;

/// The values of the report's opening sections (`opening.md.j2`): the sea, the checks, the
/// comparison with the paper and the headline numbers in both seas.
fn opening(s: &Studies, checks: &[(String, bool)], cmp: &[Cmp], scale: Scale) -> serde_json::Value {
    let es = |e: &crate::studies::EsResult| {
        json!({"min_r": e.min.0, "min_b": e.min.1, "final_r": e.dithered.final_r,
               "final_b": e.dithered.final_b_deg, "amp_initial": e.amp_initial_deg,
               "amp_final": e.dithered.amp_final_deg})
    };
    let times: Vec<String> = s.times.iter().map(|(k, v)| format!("{k} {v:.0} s")).collect();
    let roll: Vec<serde_json::Value> = [("PR", "0.34 deg"), ("PRY", "2.93 deg")]
        .iter()
        .filter_map(|&(case, paper)| {
            let (p, q) = (s.p(case, "none")?, s.h(case, "none")?);
            Some(json!({"case": case, "calibrated": p.max_joint_deg[0][0],
                        "hs2": q.max_joint_deg[0][0], "paper": paper}))
        })
        .collect();
    let yaw = s.p("PRY", "none").zip(s.h("PRY", "none")).map(|(p, q)| {
        [p.max_joint_deg[0][2], p.max_joint_deg[1][2], q.max_joint_deg[0][2], q.max_joint_deg[1][2]]
    });
    json!({
        "quick": scale.quick,
        "times": times.join(", "),
        "sea": {"rule": s.sea.rule, "calibrated": s.sea.calibrated, "achieved_deg": s.sea.achieved_deg,
                "half_hs": s.sea.half_hs, "half_hs_deg": s.sea.half_hs_deg},
        "checks": checks.iter().map(|(t, ok)| json!({"verdict": if *ok { "PASS" } else { "FAIL" }, "text": t})).collect::<Vec<_>>(),
        "heading_tol": format!("{HEADING_TOL}"),
        "length_tol": format!("{LENGTH_TOL}"),
        "comparison": cmp.iter().map(|c| json!({"quantity": c.quantity, "paper": c.paper, "model": c.model,
                                                "unit": c.unit, "verdict": c.verdict, "cause": c.cause})).collect::<Vec<_>>(),
        "es": es(&s.es),
        "es_hs2": es(&s.es_half_hs),
        "roll": roll,
        "yaw": yaw,
    })
}

/// The values of the section on the causes of the PR roll and the PRY yaw (`diagnosis.md.j2`).
fn diagnosis(s: &Studies) -> Result<serde_json::Value> {
    let runs: Vec<serde_json::Value> = s
        .diagnosis
        .iter()
        .map(|d| {
            let j = &d.row.max_joint_deg;
            let note =
                d.row.stopped.as_deref().map(|x| format!(" (stopped: {x})")).unwrap_or_default();
            json!({"id": d.id, "what": d.what, "note": note, "tc_pitch": j[0][1], "tc_roll": j[0][0],
                   "sb_roll": j[1][0], "tc_yaw": j[0][2], "sb_yaw": j[1][2],
                   "tc_world_roll": d.row.tc_world_deg[0], "tc_world_yaw": d.row.tc_world_deg[1]})
        })
        .collect();
    Ok(json!({
        "runs": runs,
        "text": diagnosis_text(s)?,
        "replays": replay_links(s, &[("pr-large-roll", "the PR large roll in 3-D")]),
    }))
}

/// The values of the extremum seeking section (`es.md.j2`).
fn extremum_seeking(s: &Studies) -> serde_json::Value {
    let es = &s.es;
    json!({
        "grid_r": es.grid_r.len(),
        "grid_b": es.grid_b.len(),
        "dithered_r": es.dithered.final_r,
        "dithered_b": es.dithered.final_b_deg,
        "paper_loop": es.paper_loop.as_ref().map(|p| json!({"r": p.final_r, "b": p.final_b_deg})),
        "min_r": es.min.0,
        "min_b": es.min.1,
        "edge": (es.grid_min.2 < es.min.2)
            .then(|| json!({"cost": es.grid_min.2, "r": es.grid_min.0, "b": es.grid_min.1})),
        "replays": replay_links(s, &[("es-start", "the start point"), ("es-end", "the end point")]),
    })
}

/// The values of the passive absorbers' section (`passive.md.j2`).
fn passive(s: &Studies) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = s
        .passive
        .iter()
        .map(|p| {
            let at_hs2 = s.h(p.case, p.absorbers).map_or("-".into(), |q| {
                format!("{:.2} / {:.2}", q.max_joint_deg[0][1], q.max_joint_deg[1][1])
            });
            json!({"case": p.case, "absorbers": p.absorbers, "tc_pitch": p.max_joint_deg[0][1],
                   "sb_pitch": p.max_joint_deg[1][1], "dh_mean": p.delta_heave_mean,
                   "dh_amplitude": p.delta_heave_amplitude, "ramp_pitch": p.max_ramp_deg[1],
                   "ramp_roll": p.max_ramp_deg[0], "ramp_yaw": p.max_ramp_deg[2], "at_hs2": at_hs2,
                   "stopped": p.stopped.clone().unwrap_or_default()})
        })
        .collect();
    json!({"amplitude": s.sea.calibrated, "rows": rows})
}

/// The values of the T-Craft station keeping section (`station_keeping.md.j2`) from ES in
/// the calibrated sea and at Hs/2.
fn station_keeping(
    es: &crate::studies::EsResult,
    hs2: &crate::studies::EsResult,
) -> serde_json::Value {
    let one = |e: &crate::studies::EsResult| {
        json!({"amp_initial": e.amp_initial_deg, "amp_initial_sk": e.amp_initial_sk_deg,
               "sk_change": 100.0 * (e.amp_initial_sk_deg / e.amp_initial_deg - 1.0)})
    };
    json!({"es": one(es), "hs2": one(hs2)})
}

/// The values of the section on extremum seeking on the absorbers (`absorber_es.md.j2`).
fn absorber_es(s: &Studies) -> Result<serde_json::Value> {
    let ab = &s.absorber;
    Ok(json!({
        "amplitude": s.sea.calibrated,
        "torque_reference_mn": TORQUE_REFERENCE / 1e6,
        "grid_n": ab.log_k.len(),
        "log_k_low": ab.log_k.first().copied().unwrap_or(0.0),
        "log_k_high": ab.log_k.last().copied().unwrap_or(0.0),
        "start_cost": ab.start_cost * DEG,
        "final_k_tc": ab.final_k.0,
        "final_k_sb": ab.final_k.1,
        "final_cost": ab.final_cost * DEG,
        "grid_k_tc": ab.grid_best.0,
        "grid_k_sb": ab.grid_best.1,
        "grid_cost": ab.grid_best.2 * DEG,
        "text": absorber_text(s)?,
    }))
}

/// The values of the fins' section (`fins.md.j2`).
fn fins(f: &crate::studies::FinsResult) -> serde_json::Value {
    let cut = |open: f64, closed: f64| 100.0 * (1.0 - closed / open);
    let wn = &f.white_noise;
    // The T-Craft's centre is 130 m behind the Sea Base's (100 + 10 + 20 m).
    let regular: Vec<serde_json::Value> = f
        .regular
        .iter()
        .map(|&(om, o, c)| {
            let dphi = (om * om - 0.714f64.powi(2)) / 9.81 * 130.0;
            json!({"om": om, "dphi": dphi, "o": o, "c": c, "cut": 100.0 * (1.0 - c / o)})
        })
        .collect();
    json!({
        "saelid_hs": format!("{SAELID_HS}"),
        "unity_power_hs": format!("{UNITY_POWER_HS}"),
        "regular_fin_amplitude": format!("{REGULAR_FIN_AMPLITUDE}"),
        "seeds": f.seeds.len(),
        "sigma_open": f.sigma_open,
        "sigma_closed": f.sigma_closed,
        "sigma_cut": cut(f.sigma_open, f.sigma_closed),
        "max_open": f.mean_max_open,
        "spread_open": f.spread_max_open,
        "max_closed": f.mean_max_closed,
        "spread_closed": f.spread_max_closed,
        "max_cut": cut(f.mean_max_open, f.mean_max_closed),
        "peak_torque_mn": f.peak_torque / 1e6,
        "fin_force_mn": f.fin_force / 1e6,
        "fin_area": f.fin_area,
        "open_max_low": f.seeds.iter().map(|x| x.max_open).fold(f64::INFINITY, f64::min),
        "open_max_high": f.seeds.iter().map(|x| x.max_open).fold(0.0, f64::max),
        "max_open_unity_power": f.mean_max_open_unity_power,
        "white_noise": {"sigma_open": wn[0], "sigma_closed": wn[1], "sigma_cut": cut(wn[0], wn[1]),
                        "max_open": wn[2], "max_closed": wn[3], "max_cut": cut(wn[2], wn[3])},
        "regular": regular,
    })
}

pub(crate) fn markdown(
    s: &Studies,
    checks: &[(String, bool)],
    cmp: &[Cmp],
    scale: Scale,
) -> Result<String> {
    // The sections written from templates, in the report's order.
    let sections = [
        ("opening.md.j2", opening(s, checks, cmp, scale)),
        ("station_keeping.md.j2", station_keeping(&s.es, &s.es_half_hs)),
        ("diagnosis.md.j2", diagnosis(s)?),
        ("es.md.j2", extremum_seeking(s)),
        ("passive.md.j2", passive(s)),
        ("absorber_es.md.j2", absorber_es(s)?),
        ("fins.md.j2", fins(&s.fins)),
    ];
    let mut r = String::new();
    for (name, values) in &sections {
        r.push_str(&template::render(name, values)?);
    }
    r.push_str(&hydro_text(&s.hydro)?);
    r.push_str(&crate::frequency::text(&s.frequency));
    r.push_str(&crate::frequency::interaction_text(&s.frequency));
    r.push_str(&crate::regimes::text(&s.regimes));
    r.push_str(&replay_links(
        s,
        &[("pr-large-roll", "the PR large roll"), ("fold-over", "a fold-over")],
    ));
    r.push_str(&replays_text(&s.replays)?);
    Ok(r)
}

/// A line linking the replays `which` (slug, text) where the report has them; empty when
/// it has none of them.
pub(crate) fn replay_links(s: &Studies, which: &[(&str, &str)]) -> String {
    let links: Vec<String> = which
        .iter()
        .filter_map(|(slug, text)| s.replays.iter().find(|r| r.slug == *slug).map(|r| r.link(text)))
        .collect();
    if links.is_empty() {
        return String::new();
    }
    format!(
        "\nWatch {} (3-D replays; the section \"Replays\" has their stills).\n\n",
        links.join(" and ")
    )
}

/// The section of the replays, each with its still (`replays.md.j2`).
pub(crate) fn replays_text(replays: &[crate::replays::ReplayRun]) -> Result<String> {
    let replays: Vec<serde_json::Value> = replays
        .iter()
        .map(|x| {
            let folded = x
                .folded_at
                .map(|t| format!("; the plant stops the run at t = {t:.2} s"))
                .unwrap_or_default();
            json!({"title": x.title, "link": x.link("replay"), "at": x.at, "folded": folded,
                   "slug": x.slug, "still": x.still.as_ref().ok(), "why": x.still.as_ref().err()})
        })
        .collect();
    template::render("replays.md.j2", &json!({ "replays": replays }))
}

/// The section on the two hydrodynamic models (`hydro.md.j2`).
pub(crate) fn hydro_text(h: &crate::hydro::HydroStudy) -> Result<String> {
    let peak = |v: &[f64]| {
        let (i, x) = v
            .iter()
            .enumerate()
            .fold((0, 0.0f64), |acc, (i, &x)| if x > acc.1 { (i, x) } else { acc });
        (h.omegas[i], x)
    };
    let vessels: Vec<serde_json::Value> = [(1usize, "T-Craft"), (0, "Sea Base")]
        .iter()
        .map(|&(v, name)| {
            let (w1, p1) = peak(&h.rao[0][v][1]);
            let (w2, p2) = peak(&h.rao[1][v][1]);
            json!({"name": name, "paper_peak": p1, "paper_omega": w1, "database_peak": p2,
                   "database_omega": w2})
        })
        .collect();
    let amplitude = |r: &Result<f64, String>| match r {
        Ok(x) => format!("{x:.1} deg"),
        Err(e) => format!("stopped: {e}"),
    };
    let fins = |r: &Result<(f64, f64), String>| match r {
        Ok((o, c)) => format!("{o:.3} m → {c:.3} m ({:.0} % cut)", 100.0 * (1.0 - c / o)),
        Err(e) => format!("stopped: {e}"),
    };
    template::render(
        "hydro.md.j2",
        &json!({
            "vessels": vessels,
            "start_amp": [amplitude(&h.start_amp_deg[0]), amplitude(&h.start_amp_deg[1])],
            "seeds": h.seeds,
            "fins": [fins(&h.fin_sigma[0]), fins(&h.fin_sigma[1])],
        }),
    )
}

pub(crate) fn find<'a>(s: &'a Studies, id: &str) -> Option<&'a PassiveRow> {
    s.diagnosis.iter().find(|d| d.id == id).map(|d| &d.row)
}

/// The causes of the PR roll and the PRY yaw, in words computed from the diagnosis runs
/// (`diagnosis_text.md.j2`).
pub(crate) fn diagnosis_text(s: &Studies) -> Result<String> {
    let a = s.sea.calibrated;
    let cal = |case: &str| format!("diag/{case}/a={a}");
    let roll = match (
        find(s, &cal("PR")),
        find(s, "diag/PR/a=0.1"),
        find(s, "diag/PR/a=0.2"),
        find(s, "diag/PR/tc-pitch-locked"),
        find(s, "diag/PR/station-keeping"),
        find(s, "diag/P/a=0.2"),
    ) {
        (Some(pr), Some(pr1), Some(pr2), Some(lock), Some(sk), Some(p2)) => json!({
            "tc_world": pr.tc_world_deg[0], "joint": pr.max_joint_deg[0][0],
            "ramp": pr.max_ramp_deg[0], "at_01": pr1.max_joint_deg[0][0],
            "at_02": pr2.max_joint_deg[0][0], "locked": lock.max_joint_deg[0][0],
            "pr_pitch_02": pr2.max_joint_deg[0][1], "p_pitch_02": p2.max_joint_deg[0][1],
            "station_keeping": sk.max_joint_deg[0][0],
        }),
        _ => serde_json::Value::Null,
    };
    let perturbed =
        |x: f64| (find(s, &format!("diag/PR/a={x}")), find(s, &format!("diag/PR/a={x}-perturbed")));
    let repro = match (perturbed(a), perturbed(0.6)) {
        ((Some(c0), Some(c1)), (Some(h0), Some(h1))) => json!({
            "tc_cal": c0.max_joint_deg[0][0], "tc_cal_perturbed": c1.max_joint_deg[0][0],
            "sb_cal": c0.max_joint_deg[1][0], "sb_cal_perturbed": c1.max_joint_deg[1][0],
            "tc_06": h0.max_joint_deg[0][0], "tc_06_perturbed": h1.max_joint_deg[0][0],
            "sb_06": h0.max_joint_deg[1][0], "sb_06_perturbed": h1.max_joint_deg[1][0],
        }),
        _ => serde_json::Value::Null,
    };
    let yaw = match (
        find(s, &cal("PRY")),
        find(s, "diag/PRY/station-keeping"),
        find(s, "diag/PRY/following-seas"),
    ) {
        (Some(pry), Some(sk), Some(head)) => json!({
            "tc_world": pry.tc_world_deg[1], "tc": pry.max_joint_deg[0][2],
            "sb": pry.max_joint_deg[1][2], "tc_sk": sk.max_joint_deg[0][2],
            "sb_sk": sk.max_joint_deg[1][2], "tc_head": head.max_joint_deg[0][2],
            "sb_head": head.max_joint_deg[1][2],
            "tc_change": 100.0 * (sk.max_joint_deg[0][2] / 1.14 - 1.0),
            "sb_change": 100.0 * (sk.max_joint_deg[1][2] / 1.09 - 1.0),
        }),
        _ => serde_json::Value::Null,
    };
    template::render(
        "diagnosis_text.md.j2",
        &json!({"amplitude": a, "roll": roll, "repro": repro, "yaw": yaw}),
    )
}

/// Where the absorbers' ES ends against the grid's best (`absorber_text.md.j2`).
pub(crate) fn absorber_text(s: &Studies) -> Result<String> {
    let ab = &s.absorber;
    let n = ab.log_k.len();
    let (bi, bj) = (ab.grid_best.0.log10(), ab.grid_best.1.log10());
    let on_edge = |x: f64| (x - ab.log_k[0]).abs() < 1e-9 || (x - ab.log_k[n - 1]).abs() < 1e-9;
    let sb_stiff = s.passive.iter().find(|r| r.case == "PRY" && r.absorbers == "sb");
    template::render(
        "absorber_text.md.j2",
        &json!({
            "change": 100.0 * (ab.final_cost / ab.grid_best.2 - 1.0),
            "on_edge": on_edge(bi) || on_edge(bj),
            "k_tc": ab.grid_best.0,
            "k_sb": ab.grid_best.1,
            "sb_stiff": sb_stiff.map_or(String::new(), |r| {
                format!(
                    " ({:.2} MN m with K = 5e8 at the Sea Base, `passive/PRY/sb`)",
                    r.peak_torque[1][1] / 1e6
                )
            }),
        }),
    )
}
