//! The three studies of the paper (Krstic et al.): extremum seeking (§3), passive
//! absorbers (§4) and fins (§5), with their figures, report and summary.

use super::plots::{bars, heat_map, lines, Panel};
use super::sim::{amplitude, half_range, max_abs, mean, run, starts, Fmus, RunSpec, Series};
use super::Scale;
use anyhow::{Context, Result};
use serde_json::json;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

const DEG: f64 = 180.0 / std::f64::consts::PI;
/// Ramp penalty P of the ES cost J = amplitude · P^R (physics.md §8; the ES FMU's default).
const PENALTY: f64 = 1.09;

pub struct EsResult {
    pub grid_r: Vec<f64>,
    pub grid_b: Vec<f64>,
    pub cost: Vec<Vec<f64>>,
    /// Grid minimum and its refinement by a quadratic fit: (R, heading deg, cost).
    pub grid_min: (f64, f64, f64),
    pub min: (f64, f64, f64),
    pub final_r: f64,
    pub final_b_deg: f64,
    pub amp_initial_deg: f64,
    pub amp_final_deg: f64,
}

fn plant_regular(r: f64, beta: f64) -> Vec<(String, harness::system::StartValue)> {
    starts(&[("jointCase", 1.0), ("wave.model", 1.0), ("ramp.initialLength", r), ("cmd.rampLength", r), ("heading.initial", beta), ("cmd.heading", beta)])
}

/// Least-squares quadratic through the 3 × 3 neighbourhood of the grid minimum; its
/// stationary point when it is a minimum within one cell, else the grid point.
fn refine(xs: &[f64], ys: &[f64], z: &[Vec<f64>], i: usize, j: usize) -> (f64, f64, f64) {
    if i == 0 || j == 0 || i + 1 >= xs.len() || j + 1 >= ys.len() {
        return (xs[i], ys[j], z[i][j]);
    }
    let (dx, dy) = (xs[1] - xs[0], ys[1] - ys[0]);
    let mut ata = nalgebra::SMatrix::<f64, 6, 6>::zeros();
    let mut atb = nalgebra::SVector::<f64, 6>::zeros();
    for a in 0..3 {
        for b in 0..3 {
            let (u, v) = (a as f64 - 1.0, b as f64 - 1.0);
            let row = nalgebra::SVector::<f64, 6>::from([1.0, u, v, u * u, v * v, u * v]);
            ata += row * row.transpose();
            atb += row * z[i + a - 1][j + b - 1];
        }
    }
    let Some(c) = ata.lu().solve(&atb) else { return (xs[i], ys[j], z[i][j]) };
    let h = nalgebra::Matrix2::new(2.0 * c[3], c[5], c[5], 2.0 * c[4]);
    let g = nalgebra::Vector2::new(-c[1], -c[2]);
    match h.lu().solve(&g) {
        Some(s) if h.determinant() > 0.0 && h[(0, 0)] > 0.0 && s.x.abs() <= 1.0 && s.y.abs() <= 1.0 => {
            let val = c[0] + c[1] * s.x + c[2] * s.y + c[3] * s.x * s.x + c[4] * s.y * s.y + c[5] * s.x * s.y;
            (xs[i] + s.x * dx, ys[j] + s.y * dy, val)
        }
        _ => (xs[i], ys[j], z[i][j]),
    }
}

pub fn extremum_seeking(fmus: &Fmus, out: &Path, scale: Scale) -> Result<EsResult> {
    // Cost map over R = 5–20 m and heading 0–90°, every 0.5 m and 2.5°.
    let (grid_r, grid_b): (Vec<f64>, Vec<f64>) = if scale.quick {
        (vec![5.0, 10.0, 15.0, 20.0], vec![0.0, 30.0, 60.0, 90.0])
    } else {
        ((0..=30).map(|i| 5.0 + 0.5 * i as f64).collect(), (0..=36).map(|j| 2.5 * j as f64).collect())
    };
    let (settle, stop) = (scale.secs(200.0, 60.0), scale.secs(400.0, 120.0));
    let points: Vec<(usize, usize)> = (0..grid_r.len()).flat_map(|i| (0..grid_b.len()).map(move |j| (i, j))).collect();
    let cost = Mutex::new(vec![vec![f64::NAN; grid_b.len()]; grid_r.len()]);
    let next = AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let bar = indicatif::ProgressBar::new(points.len() as u64);
    bar.set_style(indicatif::ProgressStyle::with_template("paper: cost map {bar:40} {pos}/{len} points, eta {eta}").unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()));
    let failure: Mutex<Option<String>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= points.len() {
                    break;
                }
                let (i, j) = points[k];
                let spec = RunSpec {
                    instances: vec![("plant", &fmus.plant, plant_regular(grid_r[i], grid_b[j] / DEG))],
                    connections: vec![],
                    record: vec!["plant.ramp.pitch"],
                    stop,
                    step: 0.1,
                    order: None,
                    every: 1,
                };
                match run(&spec) {
                    Ok(sr) => {
                        let w = sr.window(settle, stop);
                        let c = if sr.stopped.is_none() { amplitude(&sr.col(0)[w]) * PENALTY.powf(grid_r[i]) } else { f64::NAN };
                        if let Ok(mut m) = cost.lock() {
                            m[i][j] = c;
                        }
                    }
                    Err(e) => {
                        if let Ok(mut f) = failure.lock() {
                            *f = Some(format!("{e:#}"));
                        }
                    }
                }
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    if let Some(f) = failure.into_inner().unwrap_or(None) {
        anyhow::bail!("cost map: {f}");
    }
    let cost = cost.into_inner().unwrap_or_default();
    let (mut bi, mut bj) = (0, 0);
    for i in 0..grid_r.len() {
        for j in 0..grid_b.len() {
            if cost[i][j] < cost[bi][bj] || !cost[bi][bj].is_finite() {
                (bi, bj) = (i, j);
            }
        }
    }
    let grid_min = (grid_r[bi], grid_b[bj], cost[bi][bj]);
    // The lowest interior local minimum (lower than its eight neighbours): the map may
    // fall lowest on its edge (beam seas), where no seeker inside the range settles.
    let mut interior: Option<(usize, usize)> = None;
    for i in 1..grid_r.len().saturating_sub(1) {
        for j in 1..grid_b.len().saturating_sub(1) {
            let c = cost[i][j];
            let lowest = (0..3).all(|a| (0..3).all(|b| !(cost[i + a - 1][j + b - 1] < c)));
            if lowest && c.is_finite() && interior.is_none_or(|(p, q)| c < cost[p][q]) {
                interior = Some((i, j));
            }
        }
    }
    let (mi, mj) = interior.unwrap_or((bi, bj));
    let min = refine(&grid_r, &grid_b, &cost, mi, mj);

    // The open loop at the start point (5 m, 60°) and the ES run from there.
    let open = run(&RunSpec {
        instances: vec![("plant", &fmus.plant, plant_regular(5.0, 60.0 / DEG))],
        connections: vec![],
        record: vec!["plant.ramp.pitch"],
        stop: scale.secs(800.0, 120.0),
        step: 0.1,
        order: None,
        every: 1,
    })?;
    let w = open.window(scale.secs(200.0, 60.0), f64::INFINITY);
    let amp_initial_deg = amplitude(&open.col(0)[w]) * DEG;
    let t_es = scale.secs(12000.0, 600.0);
    let es = run(&RunSpec {
        instances: vec![
            ("plant", &fmus.plant, plant_regular(5.0, 60.0 / DEG)),
            ("es", &fmus.es, starts(&[("p1.initial", 5.0), ("p2.initial", 60.0 / DEG)])),
        ],
        connections: vec![("plant.ramp.pitch", "es.y"), ("es.p1", "plant.cmd.rampLength"), ("es.p2", "plant.cmd.heading")],
        record: vec!["plant.ramp.pitch", "plant.ramp.length", "plant.heading", "es.amplitude", "es.cost"],
        stop: t_es,
        step: 0.1,
        order: None,
        every: 1,
    })?;
    if let Some(why) = &es.stopped {
        anyhow::bail!("the ES run stopped early: {why}");
    }
    let last = es.window(t_es - scale.secs(1000.0, 100.0), t_es);
    let final_r = mean(&es.col(1)[last.clone()]);
    let final_b_deg = mean(&es.col(2)[last.clone()]) * DEG;
    let amp_final_deg = amplitude(&es.col(0)[last]) * DEG;

    // Figures.
    let trail: Vec<(f64, f64)> = es.time.iter().enumerate().step_by(50).map(|(k, _)| (es.col(1)[k], es.col(2)[k] * DEG)).collect();
    heat_map(
        &out.join("es_costmap.png"),
        "ES cost J = amplitude(ramp pitch) x 1.09^R, regular sea state 4, pitch joints",
        &grid_r,
        &grid_b,
        &cost,
        "ramp length R [m]",
        "wave heading [deg]",
        "cost J [rad]",
        (min.0, min.1),
        &trail,
    )?;
    let t: Vec<f64> = es.time.clone();
    let rl = es.col(1).to_vec();
    let hd: Vec<f64> = es.col(2).iter().map(|v| v * DEG).collect();
    lines(
        &out.join("es_trajectory.png"),
        "time [s]",
        &[
            Panel { title: "Ramp length under extremum seeking", y_label: "ramp length [m]", lines: vec![("ramp length", &t, &rl)] },
            Panel { title: "Wave heading under extremum seeking", y_label: "heading [deg]", lines: vec![("heading", &t, &hd)] },
        ],
    )?;
    // 120 s of each, on one scale: without ES at the start point after its transient, and
    // at the end of the ES run.
    let win = 120.0;
    let ow = open.window(open.time.last().copied().unwrap_or(0.0) - win, f64::INFINITY);
    let to: Vec<f64> = open.time[ow.clone()].iter().map(|x| x - open.time[ow.start]).collect();
    let po: Vec<f64> = open.col(0)[ow].iter().map(|v| v * DEG).collect();
    let ew = es.window(t_es - win, t_es);
    let te: Vec<f64> = es.time[ew.clone()].iter().map(|x| x - es.time[ew.start]).collect();
    let pe: Vec<f64> = es.col(0)[ew].iter().map(|v| v * DEG).collect();
    lines(
        &out.join("es_pitch.png"),
        "time within the window [s]",
        &[Panel {
            title: "Ramp pitch without ES (R = 5 m, heading 60 deg) and at the end of the ES run",
            y_label: "ramp pitch [deg]",
            lines: vec![("without ES", &to, &po), ("with ES", &te, &pe)],
        }],
    )?;
    Ok(EsResult { grid_r, grid_b, cost, grid_min, min, final_r, final_b_deg, amp_initial_deg, amp_final_deg })
}

pub struct PassiveRow {
    pub case: &'static str,
    pub absorbers: &'static str,
    /// [tc, sb][roll, pitch, yaw] in degrees.
    pub max_joint_deg: [[f64; 3]; 2],
    pub peak_torque: [[f64; 3]; 2],
    pub delta_heave_mean: f64,
    pub delta_heave_amplitude: f64,
    pub max_ramp_deg: [f64; 3],
    pub stopped: Option<String>,
}

const ENDS: [&str; 2] = ["tc", "sb"];
const AXES: [&str; 3] = ["roll", "pitch", "yaw"];

pub fn passive(fmus: &Fmus, out: &Path, scale: Scale) -> Result<Vec<PassiveRow>> {
    // Paper §4: R = 5 m, heading 45°, damping 100 N m s/rad; springs pitch 5e8, PR roll
    // 1e3, PRY roll 1e6 and yaw 1e8 N m/rad. Joints without absorbers keep the minimum
    // springs the free ramp needs (physics.md §5: TC roll 1e2, SB roll 1e5, yaw 1e6).
    let (stop, settle) = (scale.secs(600.0, 60.0), scale.secs(200.0, 20.0));
    let mut rows = Vec::new();
    for (case, idx) in [("P", 1.0), ("PR", 2.0), ("PRY", 3.0)] {
        for (arr, on) in [("none", [false, false]), ("tc", [true, false]), ("sb", [false, true]), ("both", [true, true])] {
            let mut st = starts(&[("jointCase", idx), ("wave.model", 1.0), ("ramp.initialLength", 5.0), ("cmd.rampLength", 5.0), ("heading.initial", 45.0 / DEG), ("cmd.heading", 45.0 / DEG)]);
            for (e, end) in ENDS.iter().enumerate() {
                let min_roll = if e == 0 { 1e2 } else { 1e5 };
                let (kp, kr, ky, c) = match (case, on[e]) {
                    (_, false) => (0.0, if case == "P" { 0.0 } else { min_roll }, if case == "PRY" { 1e6 } else { 0.0 }, 0.0),
                    ("P", true) => (5e8, 0.0, 0.0, 100.0),
                    ("PR", true) => (5e8, 1e3f64.max(min_roll), 0.0, 100.0),
                    (_, true) => (5e8, 1e6, 1e8, 100.0),
                };
                for (axis, k) in [("pitch", kp), ("roll", kr), ("yaw", ky)] {
                    st.extend(starts(&[(&format!("joint.{end}.{axis}.k"), k), (&format!("joint.{end}.{axis}.c"), if k > 0.0 { c } else { 0.0 })]));
                }
            }
            let mut record: Vec<String> = Vec::new();
            for end in ENDS {
                for axis in AXES {
                    record.push(format!("plant.joint.{end}.{axis}"));
                }
            }
            for end in ENDS {
                for axis in AXES {
                    record.push(format!("plant.joint.{end}.{axis}.torque"));
                }
            }
            record.extend(["plant.deltaHeave".into(), "plant.ramp.roll".into(), "plant.ramp.pitch".into(), "plant.ramp.yaw".into()]);
            let rec: Vec<&str> = record.iter().map(String::as_str).collect();
            let s = run(&RunSpec { instances: vec![("plant", &fmus.plant, st)], connections: vec![], record: rec, stop, step: 0.1, order: None, every: 1 })
                .with_context(|| format!("passive study, {case} with absorbers {arr}"))?;
            let w = s.window(settle, stop);
            let w = if w.is_empty() { 0..s.time.len() } else { w };
            let m = |k: usize| max_abs(&s.col(k)[w.clone()]);
            let mut row = PassiveRow {
                case,
                absorbers: arr,
                max_joint_deg: [[0.0; 3]; 2],
                peak_torque: [[0.0; 3]; 2],
                delta_heave_mean: mean(&s.col(12)[w.clone()]),
                delta_heave_amplitude: half_range(&s.col(12)[w.clone()]),
                max_ramp_deg: [m(13) * DEG, m(14) * DEG, m(15) * DEG],
                stopped: s.stopped.clone(),
            };
            for e in 0..2 {
                for a in 0..3 {
                    row.max_joint_deg[e][a] = m(3 * e + a) * DEG;
                    row.peak_torque[e][a] = m(6 + 3 * e + a);
                }
            }
            rows.push(row);
        }
    }
    let groups: Vec<String> = rows.iter().map(|r| format!("{} {}", r.case, r.absorbers)).collect();
    let col = |f: &dyn Fn(&PassiveRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    bars(
        &out.join("passive_joint_pitch.png"),
        "Largest joint pitch angle, R = 5 m, heading 45 deg (absorbers: none, T-Craft, Sea Base, both)",
        &groups,
        &[("T-Craft joint", col(&|r| r.max_joint_deg[0][1])), ("Sea Base joint", col(&|r| r.max_joint_deg[1][1]))],
        "max |joint pitch| [deg]",
    )?;
    bars(
        &out.join("passive_joint_roll_yaw.png"),
        "Largest joint roll and yaw angles (PR and PRY cases)",
        &groups,
        &[
            ("T-Craft roll", col(&|r| r.max_joint_deg[0][0])),
            ("Sea Base roll", col(&|r| r.max_joint_deg[1][0])),
            ("T-Craft yaw", col(&|r| r.max_joint_deg[0][2])),
            ("Sea Base yaw", col(&|r| r.max_joint_deg[1][2])),
        ],
        "max |joint angle| [deg]",
    )?;
    bars(&out.join("passive_delta_heave.png"), "Oscillation amplitude of the heave difference tcraft.z - seabase.z", &groups, &[("delta heave amplitude", col(&|r| r.delta_heave_amplitude))], "amplitude [m]")?;
    bars(
        &out.join("passive_ramp_angles.png"),
        "Largest ramp angles in the world",
        &groups,
        &[("pitch", col(&|r| r.max_ramp_deg[1])), ("roll", col(&|r| r.max_ramp_deg[0])), ("yaw", col(&|r| r.max_ramp_deg[2]))],
        "max |ramp angle| [deg]",
    )?;
    Ok(rows)
}

pub struct FinsResult {
    pub max_dz_open: f64,
    pub max_dz_closed: f64,
    pub peak_torque: f64,
    pub fin_force: f64,
    pub fin_area: f64,
}

pub fn fins(fmus: &Fmus, out: &Path, scale: Scale) -> Result<FinsResult> {
    // Paper §5 on the full plant: Saelid sea state 4, pitch joints, head seas, R = 10 m.
    let stop = scale.secs(1800.0, 200.0);
    let meas = ["seabase.heave", "seabase.pitch", "seabase.heaveRate", "seabase.pitchRate", "tcraft.heave", "tcraft.pitch", "tcraft.heaveRate", "tcraft.pitchRate", "wave.elevation.sb", "wave.elevation.tc"];
    let conns: Vec<(String, String)> = meas.iter().map(|m| (format!("plant.{m}"), format!("lqr.{m}"))).chain(std::iter::once(("lqr.fin.torque".to_string(), "plant.fin.torque".to_string()))).collect();
    let mut res = Vec::new();
    for enabled in [false, true] {
        let plant = starts(&[("jointCase", 1.0), ("wave.model", 2.0), ("wave.seed", 1.0), ("ramp.initialLength", 10.0), ("cmd.rampLength", 10.0), ("heading.initial", 0.0), ("cmd.heading", 0.0)]);
        let mut lqr = starts(&[("ramp.length", 10.0)]);
        lqr.push(("enabled".into(), harness::system::StartValue::Bool(enabled)));
        let s = run(&RunSpec {
            instances: vec![("plant", &fmus.plant, plant), ("lqr", &fmus.lqr, lqr)],
            connections: conns.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect(),
            record: vec!["plant.attach.dz", "lqr.fin.torque", "lqr.fin.requiredArea"],
            stop,
            step: 0.1,
            order: Some(vec!["lqr", "plant"]),
            every: 1,
        })?;
        if let Some(why) = &s.stopped {
            anyhow::bail!("fin study (fins {}) stopped early: {why}", if enabled { "on" } else { "off" });
        }
        res.push(s);
    }
    let (open, closed): (&Series, &Series) = (&res[0], &res[1]);
    let peak = max_abs(closed.col(1));
    let r = FinsResult {
        max_dz_open: max_abs(open.col(0)),
        max_dz_closed: max_abs(closed.col(0)),
        peak_torque: peak,
        fin_force: peak / 20.0,
        fin_area: closed.col(2).last().copied().unwrap_or(f64::NAN),
    };
    let torque_mn: Vec<f64> = closed.col(1).iter().map(|v| v / 1e6).collect();
    // A 100 s detail around the largest open-loop excursion, where the waveforms show.
    let peak_at = open.col(0).iter().enumerate().fold((0, 0.0f64), |(k, m), (i, v)| if v.abs() > m { (i, v.abs()) } else { (k, m) }).0;
    let tp = open.time.get(peak_at).copied().unwrap_or(0.0);
    let dw = open.window(tp - 50.0, tp + 50.0);
    let cw = closed.window(tp - 50.0, tp + 50.0);
    lines(
        &out.join("fins_dz.png"),
        "time [s]",
        &[
            Panel { title: "Heave difference of the ramp ends attach.dz, Saelid sea state 4, head seas, R = 10 m", y_label: "attach.dz [m]", lines: vec![("fins off", &open.time, open.col(0)), ("fins on (LQR)", &closed.time, closed.col(0))] },
            Panel {
                title: "Detail around the largest excursion without fins",
                y_label: "attach.dz [m]",
                lines: vec![("fins off", &open.time[dw.clone()], &open.col(0)[dw]), ("fins on (LQR)", &closed.time[cw.clone()], &closed.col(0)[cw.clone()])],
            },
        ],
    )?;
    lines(
        &out.join("fins_torque.png"),
        "time [s]",
        &[
            Panel { title: "Fin torque of the LQR", y_label: "fin torque [MN m]", lines: vec![("fin.torque", &closed.time, &torque_mn)] },
            Panel { title: "Detail (the same 100 s)", y_label: "fin torque [MN m]", lines: vec![("fin.torque", &closed.time[cw.clone()], &torque_mn[cw])] },
        ],
    )?;
    Ok(r)
}

pub fn checks(es: &EsResult, f: &FinsResult) -> Vec<(String, bool)> {
    let cut = 1.0 - f.max_dz_closed / f.max_dz_open;
    vec![
        (format!("fins cut max |attach.dz| by {:.0} % (>= 70 %)", 100.0 * cut), cut >= 0.70),
        (format!("peak fin torque {:.1} MN m (<= 60 MN m)", f.peak_torque / 1e6), f.peak_torque <= 60e6 * (1.0 + 1e-9)),
        (format!("ES settles at R = {:.2} m, {:.0} mm from the cost map's interior minimum {:.2} m (<= 0.3 m)", es.final_r, 1000.0 * (es.final_r - es.min.0).abs(), es.min.0), (es.final_r - es.min.0).abs() <= 0.3),
        (format!("ES settles at heading {:.1} deg, {:.1} deg from the cost map's interior minimum {:.1} deg (<= 2 deg)", es.final_b_deg, (es.final_b_deg - es.min.1).abs(), es.min.1), (es.final_b_deg - es.min.1).abs() <= 2.0),
        (format!("ramp-pitch amplitude falls {:.1}x, {:.1} -> {:.1} deg (>= 2.5x)", es.amp_initial_deg / es.amp_final_deg, es.amp_initial_deg, es.amp_final_deg), es.amp_initial_deg / es.amp_final_deg >= 2.5),
    ]
}

fn row_json(r: &PassiveRow) -> serde_json::Value {
    let axes = |v: &[f64; 3]| json!({"roll": v[0], "pitch": v[1], "yaw": v[2]});
    json!({
        "joint_case": r.case,
        "absorbers": r.absorbers,
        "max_joint_deg": {"tc": axes(&r.max_joint_deg[0]), "sb": axes(&r.max_joint_deg[1])},
        "delta_heave_mean": r.delta_heave_mean,
        "delta_heave_amplitude": r.delta_heave_amplitude,
        "peak_torque": {"tc": axes(&r.peak_torque[0]), "sb": axes(&r.peak_torque[1])},
        "max_ramp_deg": axes(&r.max_ramp_deg),
        "stopped": r.stopped,
    })
}

pub fn write_report(out: &Path, es: &EsResult, passive: &[PassiveRow], f: &FinsResult, checks: &[(String, bool)], times: [f64; 3], scale: Scale) -> Result<()> {
    let summary = json!({
        "reduced": scale.quick,
        "es": {
            "costmap_min": {"ramp_length": es.min.0, "heading_deg": es.min.1, "cost": es.min.2},
            "costmap_grid_min": {"ramp_length": es.grid_min.0, "heading_deg": es.grid_min.1, "cost": es.grid_min.2},
            "costmap": {"ramp_length": es.grid_r, "heading_deg": es.grid_b, "cost": es.cost},
            "final": {"ramp_length": es.final_r, "heading_deg": es.final_b_deg},
            "pitch_amplitude_deg": {"initial": es.amp_initial_deg, "final": es.amp_final_deg},
        },
        "passive": passive.iter().map(row_json).collect::<Vec<_>>(),
        "fins": {"max_dz_open": f.max_dz_open, "max_dz_closed": f.max_dz_closed, "peak_torque": f.peak_torque, "fin_force": f.fin_force, "fin_area": f.fin_area},
        "checks": checks.iter().map(|(s, ok)| json!({"check": s, "passed": ok})).collect::<Vec<_>>(),
        "seconds": {"es": times[0], "passive": times[1], "fins": times[2]},
    });
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&summary)?)?;
    let mut r = String::new();
    let w = &mut r;
    let _ = writeln!(w, "# The paper's studies on the ship-ramp-ship model\n");
    if scale.quick {
        let _ = writeln!(w, "**Reduced run** (coarse grid, short runs): for the tests, not for reading.\n");
    }
    let _ = writeln!(w, "Krstic, Toubi, Doblack, Veksler, Basturk, *Optimization of Wave-Induced Motion of Ramp-Interconnected Craft for Cargo Transfer*, rebuilt on this project's FMUs (`ShipRampShip`, `ExtremumSeeking`, `FinLqr`) and master. Study times: ES {:.0} s, passive {:.0} s, fins {:.0} s.\n", times[0], times[1], times[2]);
    let _ = writeln!(w, "## Checks\n");
    for (s, ok) in checks {
        let _ = writeln!(w, "- {} {s}", if *ok { "PASS" } else { "FAIL" });
    }
    let _ = writeln!(w, "\n## Headline numbers next to the paper's\n");
    let _ = writeln!(w, "| quantity | this model | paper | note |\n|---|---|---|---|");
    let _ = writeln!(w, "| cost-map interior minimum, ramp length | {:.2} m | just under 11.5 m | the penalty 1.09^R is the paper's (physics.md §8); our amplitude falls a little faster than 1/R, which moves the optimum out a metre |", es.min.0);
    let _ = writeln!(w, "| cost-map interior minimum, heading | {:.1} deg | just under 28.5 deg | our hull and wave-load model differ from the paper's SimMechanics parameters, which are not published |", es.min.1);
    if (es.grid_min.0, es.grid_min.1) != (es.min.0, es.min.1) && (es.grid_min.2 < es.min.2) {
        let _ = writeln!(w, "| lowest cost on the map | {:.2} at {:.1} m, {:.0} deg | - | on the edge of the range: in beam seas both vessels meet each crest at once and the ramp pitches least (it rolls with the vessels instead, which the cost does not count); a seeker started at 60 deg settles in the interior valley, as the paper's does |", es.grid_min.2, es.grid_min.0, es.grid_min.1);
    }
    let _ = writeln!(w, "| ES final ramp length / heading | {:.2} m / {:.1} deg | 11.5 m / 28.5 deg | the seeker settles on our map's minimum |", es.final_r, es.final_b_deg);
    let _ = writeln!(w, "| ramp-pitch amplitude, start → end of ES | {:.1} → {:.1} deg | 15 → just over 5 deg | our vessels move more at 5 m and 60 deg: the T-Craft's heave and pitch are lightly damped and its bow swings about a metre |", es.amp_initial_deg, es.amp_final_deg);
    let _ = writeln!(w, "| open-loop max attach.dz (fins study) | {:.2} m | about 2.2 m | our Saelid sea has the paper's fit (σ = 0.6655, variance 0.255 m², Hs = 2.02 m), slightly above Hs = 1.88 m |", f.max_dz_open);
    let _ = writeln!(w, "| with fins (LQR) | {:.2} m | - | cut by {:.0} % |", f.max_dz_closed, 100.0 * (1.0 - f.max_dz_closed / f.max_dz_open));
    let _ = writeln!(w, "| peak fin torque | {:.1} MN m | 60 MN m | Bryson's rule with 60 MN m and saturation at 60 MN m |", f.peak_torque / 1e6);
    let _ = writeln!(w, "| fin force at 20 m | {:.2} MN | 3 MN | |", f.fin_force / 1e6);
    let _ = writeln!(w, "| fin area (10 m/s, 1030 kg/m³, C_L = 1) | {:.1} m² | 58 m² | the paper's 58 m² matches C_L = 1.0 |", f.fin_area);
    let _ = writeln!(w, "\n## Extremum seeking (paper §3)\n");
    let _ = writeln!(w, "Cost map over {} ramp lengths and {} headings, the minimum (refined by a quadratic fit) marked, the ES path from (5 m, 60 deg) drawn on it:\n\n![cost map](es_costmap.png)\n\n![trajectory](es_trajectory.png)\n\n![pitch](es_pitch.png)\n", es.grid_r.len(), es.grid_b.len());
    let _ = writeln!(w, "## Passive absorbers (paper §4)\n");
    let _ = writeln!(w, "R = 5 m, heading 45 deg, damping 100 N m s/rad, springs pitch 5e8, PR roll 1e3, PRY roll 1e6 and yaw 1e8 N m/rad; joints without absorbers keep the minimum springs the free ramp axes need.\n");
    let _ = writeln!(w, "| case | absorbers | max TC joint pitch [deg] | max SB joint pitch [deg] | delta heave mean [m] | delta heave amplitude [m] | max ramp pitch / roll / yaw [deg] | note |\n|---|---|---|---|---|---|---|---|");
    for p in passive {
        let _ = writeln!(
            w,
            "| {} | {} | {:.2} | {:.2} | {:.3} | {:.3} | {:.1} / {:.1} / {:.1} | {} |",
            p.case, p.absorbers, p.max_joint_deg[0][1], p.max_joint_deg[1][1], p.delta_heave_mean, p.delta_heave_amplitude, p.max_ramp_deg[1], p.max_ramp_deg[0], p.max_ramp_deg[2],
            p.stopped.clone().unwrap_or_default()
        );
    }
    let _ = writeln!(w, "\n![joint pitch](passive_joint_pitch.png)\n\n![joint roll and yaw](passive_joint_roll_yaw.png)\n\n![delta heave](passive_delta_heave.png)\n\n![ramp angles](passive_ramp_angles.png)\n");
    let _ = writeln!(w, "## Fins (paper §5)\n\n![attach.dz](fins_dz.png)\n\n![fin torque](fins_torque.png)\n");
    std::fs::write(out.join("report.md"), r)?;
    Ok(())
}
