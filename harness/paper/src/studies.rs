//! The paper's studies (Krstic et al.): the calibrated sea, extremum seeking (§3), passive
//! absorbers (§4), the runs that isolate the causes of the PR roll and PRY yaw, fins (§5)
//! over several seeds, and extremum seeking on the absorbers (the paper's future work).

use super::sim::{
    amplitude, half_range, max_abs, mean, par_map, plant_opts, std_dev, Fmus, PaperStudy, RunOpts,
    Series,
};
use super::Scale;
use anyhow::{Context, Result};
use plots::{bars, heat_map, lines, Panel};
use std::path::Path;

pub const DEG: f64 = 180.0 / std::f64::consts::PI;
/// Ramp penalty P of the ES cost J = amplitude · P^R: this project's choice (docs/model.md §8:
/// it puts the optimum near 11.5 m if the amplitude falls as 1/R), the ES FMU's default.
pub const PENALTY: f64 = 1.09;
/// The legend of a cost map's marked minimum.
const COST_MAP_MINIMUM: &str = "cost-map minimum (paths: dot = start, square = end)";
/// The sea-state-4 significant wave height (docs/model.md §4) \[m\].
pub const HS: f64 = 1.88;
/// The paper's open-loop joint pitch (§4.3: "about ±10 degrees" at both joints), the one
/// number the regular-wave amplitude is calibrated on \[deg\].
pub const CALIBRATION_TARGET_DEG: f64 = 10.0;
/// The paper's white noise of "unity power" read as a Simulink noise power of 1 gives a
/// sea of Hs ≈ 1.14 m instead of our fit's 2.02 m (docs/model.md §4).
pub const UNITY_POWER_HS: f64 = 1.14;
pub const SAELID_HS: f64 = 2.02;

// ---------------------------------------------------------------------------------------
// The sea

/// The one regular-wave amplitude of every regular-wave study, and how it was chosen.
#[derive(Clone, Debug)]
pub struct SeaChoice {
    pub calibrated: f64,
    pub half_hs: f64,
    /// Mean of the two joints' largest pitch at the calibrated amplitude \[deg\].
    pub achieved_deg: f64,
    /// The same at a = Hs/2 \[deg\].
    pub half_hs_deg: f64,
    pub rule: String,
}

/// Mean of the largest |joint pitch| at both joints after the transient, in the
/// calibration study's one system (P joints, R = 5 m, heading 45°, no absorbers) \[deg\].
fn open_loop_joint_pitch(fmus: &Fmus, study: &PaperStudy, a: f64, scale: Scale) -> Result<f64> {
    let settle = scale.secs(200.0, 60.0);
    let s = study.run(fmus, study.only()?, plant_opts(a, &[]).quick_stop(scale, 120.0))?;
    if let Some(why) = &s.stopped {
        anyhow::bail!("calibration run at a = {a} m stopped: {why}");
    }
    let w = s.window(settle, s.stop);
    let [tc, sb] = s.cols(["plant.joint.tc.pitch", "plant.joint.sb.pitch"])?;
    Ok(0.5 * (max_abs(&tc[w.clone()]) + max_abs(&sb[w])) * DEG)
}

/// Bisection on the amplitude for the paper's ±10° open-loop joint pitch.
pub fn calibrate(fmus: &Fmus, scale: Scale) -> Result<SeaChoice> {
    let study = PaperStudy::read("calibration")?;
    let (mut lo, mut hi) = (0.02, HS / 2.0);
    let half_hs_deg = open_loop_joint_pitch(fmus, &study, hi, scale)?;
    if half_hs_deg < CALIBRATION_TARGET_DEG {
        anyhow::bail!("the open-loop joint pitch at a = Hs/2 is {half_hs_deg:.2} deg, below the {CALIBRATION_TARGET_DEG} deg to calibrate on");
    }
    while hi - lo > 5e-4 {
        let mid = 0.5 * (lo + hi);
        if open_loop_joint_pitch(fmus, &study, mid, scale)? < CALIBRATION_TARGET_DEG {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let calibrated = (0.5 * (lo + hi) * 1e3).round() / 1e3;
    let achieved_deg = open_loop_joint_pitch(fmus, &study, calibrated, scale)?;
    let rule = format!(
        "one regular-wave amplitude for every regular-wave study, calibrated on one number of the paper: the open-loop joint pitch of about ±10 deg \
            (§4.3) in the P case (R = 5 m, heading 45 deg, no absorbers), read as the mean of the two joints' largest |pitch| after the \
            transient = {CALIBRATION_TARGET_DEG} deg; every other number is a prediction"
    );
    Ok(SeaChoice { calibrated, half_hs: HS / 2.0, achieved_deg, half_hs_deg, rule })
}

// ---------------------------------------------------------------------------------------
// Extremum seeking (§3)

pub struct EsRun {
    pub final_r: f64,
    pub final_b_deg: f64,
    pub amp_final_deg: f64,
    pub trail: Vec<(f64, f64)>,
    pub series: Series,
}

pub struct EsResult {
    pub amplitude: f64,
    pub grid_r: Vec<f64>,
    pub grid_b: Vec<f64>,
    pub cost: Vec<Vec<f64>>,
    /// Grid minimum and the interior minimum refined by a quadratic fit: (R, heading deg, cost).
    pub grid_min: (f64, f64, f64),
    pub min: (f64, f64, f64),
    /// Ramp-pitch amplitude at the start point (5 m, 60°) without ES \[deg\]: free T-Craft,
    /// and with station keeping.
    pub amp_initial_deg: f64,
    pub amp_initial_sk_deg: f64,
    pub open: Series,
    pub dithered: EsRun,
    pub paper_loop: Option<EsRun>,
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
        Some(s)
            if h.determinant() > 0.0 && h[(0, 0)] > 0.0 && s.x.abs() <= 1.0 && s.y.abs() <= 1.0 =>
        {
            let val = c[0]
                + c[1] * s.x
                + c[2] * s.y
                + c[3] * s.x * s.x
                + c[4] * s.y * s.y
                + c[5] * s.x * s.y;
            (xs[i] + s.x * dx, ys[j] + s.y * dy, val)
        }
        _ => (xs[i], ys[j], z[i][j]),
    }
}

/// Grid minimum (any cell) and lowest interior local minimum (lower than its eight
/// neighbours) of a map; the map may fall lowest on its edge, where no seeker inside the
/// range settles.
fn minima(z: &[Vec<f64>]) -> ((usize, usize), Option<(usize, usize)>) {
    let (nx, ny) = (z.len(), z.first().map_or(0, Vec::len));
    let (mut bi, mut bj) = (0, 0);
    for i in 0..nx {
        for j in 0..ny {
            if z[i][j] < z[bi][bj] || !z[bi][bj].is_finite() {
                (bi, bj) = (i, j);
            }
        }
    }
    let mut interior: Option<(usize, usize)> = None;
    for i in 1..nx.saturating_sub(1) {
        for j in 1..ny.saturating_sub(1) {
            let c = z[i][j];
            let lowest = (0..3).all(|a| (0..3).all(|b| !(z[i + a - 1][j + b - 1] < c)));
            if lowest && c.is_finite() && interior.is_none_or(|(p, q)| c < z[p][q]) {
                interior = Some((i, j));
            }
        }
    }
    ((bi, bj), interior)
}

/// The extremum-seeking configurations of `studies/paper/extremum-seeking.toml`: the ES
/// FMU's own loop, and the paper's (mode 2; the file says why its settings are these).
pub const ES_DITHERED: &str = "dithered";
pub const ES_PAPER_LOOP: &str = "paper loop";

fn es_run(fmus: &Fmus, a: f64, configuration: &str, scale: Scale) -> Result<EsRun> {
    es_run_from(fmus, a, configuration, scale, (5.0, 60.0))
}

/// An ES run of `configuration` from ramp length `from.0` \[m\] and heading `from.1` \[deg\].
pub(crate) fn es_run_from(
    fmus: &Fmus,
    a: f64,
    configuration: &str,
    scale: Scale,
    from: (f64, f64),
) -> Result<EsRun> {
    let study = PaperStudy::read("extremum-seeking")?;
    let (r0, b0) = (from.0, from.1 / DEG);
    let opts = RunOpts::starts(&[
        ("plant.wave.amplitude", a),
        ("plant.ramp.initialLength", r0),
        ("plant.cmd.rampLength", r0),
        ("plant.heading.initial", b0),
        ("plant.cmd.heading", b0),
        ("es.p1.initial", r0),
        ("es.p2.initial", b0),
    ]);
    let s = study.run(fmus, study.cell(configuration)?, opts.quick_stop(scale, 600.0))?;
    if let Some(why) = &s.stopped {
        anyhow::bail!("the ES run stopped early: {why}");
    }
    let t_es = s.stop;
    let last = s.window(t_es - scale.secs(1000.0, 100.0), t_es);
    let [pitch, length, heading] =
        s.cols(["plant.ramp.pitch", "plant.ramp.length", "plant.heading"])?;
    let trail = moving_mean_path(&s.time, length, heading, scale.secs(1000.0, 100.0));
    Ok(EsRun {
        final_r: mean(&length[last.clone()]),
        final_b_deg: mean(&heading[last.clone()]) * DEG,
        amp_final_deg: amplitude(&pitch[last]) * DEG,
        trail,
        series: s,
    })
}

/// The path of columns (x, y·DEG) averaged over a sliding window of `span` seconds that
/// ends at each point (one excursion period of the slower channel: it draws where the
/// seeker is, not its excursions), from the start point on.
fn moving_mean_path(time: &[f64], x: &[f64], y: &[f64], span: f64) -> Vec<(f64, f64)> {
    let dt = if time.len() > 1 { time[1] - time[0] } else { 1.0 };
    let n = ((span / dt).round() as usize).max(1);
    let (mut sx, mut sy) = (0.0, 0.0);
    let mut out = Vec::new();
    for k in 0..time.len() {
        sx += x[k];
        sy += y[k];
        if k >= n {
            sx -= x[k - n];
            sy -= y[k - n];
        }
        let m = (k + 1).min(n) as f64;
        if k % 50 == 0 || k + 1 == time.len() {
            out.push((sx / m, sy / m * DEG));
        }
    }
    out
}

/// The cost map J = amplitude(ramp pitch) · P^R over the grid, through the studies engine
/// (`studies/paper/costmap.toml`, its grid replaced by this one and its times by the
/// quick ones where asked), in the regular sea of amplitude `a`.
fn cost_map(a: f64, grid_r: &[f64], grid_b: &[f64], scale: Scale) -> Result<Vec<Vec<f64>>> {
    let (settle, stop) = (scale.secs(200.0, 60.0), scale.secs(400.0, 120.0));
    let mut study = PaperStudy::read_with("costmap", |f| {
        f.experiment.stop = Some(stop);
        f.sweeps[0].linspace = None;
        f.sweeps[0].values = Some(grid_r.to_vec());
        f.sweeps[1].values = Some(grid_b.iter().map(|b| b / DEG).collect());
        f.metrics[0].settle = settle;
    })?
    .study;
    study.set_start("plant.wave.amplitude", cosim::spec::StartValue::Real(a));
    let out = std::env::temp_dir().join(format!(
        "paper-costmap-{}-{}.csv",
        std::process::id(),
        a.to_bits()
    ));
    let _ = std::fs::remove_file(&out);
    let bar =
        crate::progress::Bar::new(&format!("cost map (a = {a} m)"), "runs", study.cells.len());
    let jobs = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    cosim_study::sweep(&study, &out, jobs, None, &|d, t| bar.set(d, t))?;
    bar.finish();
    let text = std::fs::read_to_string(&out)?;
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(cosim_study::provenance_path(&out));
    let mut cost = vec![vec![f64::NAN; grid_b.len()]; grid_r.len()];
    let nb = grid_b.len();
    for l in text.lines().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        let (cell, amp, err): (usize, f64, &str) =
            (f[0].parse()?, f[f.len() - 2].parse().unwrap_or(f64::NAN), f[f.len() - 1]);
        let (i, j) = (cell / nb, cell % nb);
        if !err.is_empty() || !amp.is_finite() {
            anyhow::bail!("cost map at R = {} m, heading {} deg: {err}", grid_r[i], grid_b[j]);
        }
        cost[i][j] = amp * PENALTY.powf(grid_r[i]);
    }
    Ok(cost)
}

/// Cost map, the open loop at the start point (with and without station keeping) and the
/// ES runs, in the regular sea of amplitude `a`.
pub fn extremum_seeking(
    fmus: &Fmus,
    a: f64,
    with_paper_loop: bool,
    scale: Scale,
) -> Result<EsResult> {
    // Cost map over R = 5–20 m and heading 0–90°, every 0.5 m and 2.5°.
    let (grid_r, grid_b): (Vec<f64>, Vec<f64>) = if scale.quick {
        (vec![5.0, 10.0, 15.0, 20.0], vec![0.0, 30.0, 60.0, 90.0])
    } else {
        (
            (0..=30).map(|i| 5.0 + 0.5 * i as f64).collect(),
            (0..=36).map(|j| 2.5 * j as f64).collect(),
        )
    };
    let cost = cost_map(a, &grid_r, &grid_b, scale)?;
    let ((bi, bj), interior) = minima(&cost);
    let grid_min = (grid_r[bi], grid_b[bj], cost[bi][bj]);
    let (mi, mj) = interior.unwrap_or((bi, bj));
    let min = refine(&grid_r, &grid_b, &cost, mi, mj);

    let start = PaperStudy::read("es-start")?;
    let start_amp = |configuration: &str| -> Result<(f64, Series)> {
        let s = start.run(
            fmus,
            start.cell(configuration)?,
            plant_opts(a, &[]).quick_stop(scale, 120.0),
        )?;
        let w = s.window(scale.secs(200.0, 60.0), f64::INFINITY);
        Ok((amplitude(&s.col("plant.ramp.pitch")?[w]) * DEG, s))
    };
    let (amp_initial_deg, open) = start_amp("free")?;
    let (amp_initial_sk_deg, _) = start_amp("station keeping")?;
    let dithered = es_run(fmus, a, ES_DITHERED, scale)?;
    let paper_loop =
        if with_paper_loop { Some(es_run(fmus, a, ES_PAPER_LOOP, scale)?) } else { None };
    Ok(EsResult {
        amplitude: a,
        grid_r,
        grid_b,
        cost,
        grid_min,
        min,
        amp_initial_deg,
        amp_initial_sk_deg,
        open,
        dithered,
        paper_loop,
    })
}

/// The cost map with both ES paths, and (when given) where both loops end from other
/// starts (`regimes::RegimesStudy::es_starts`).
pub fn es_figures(
    es: &EsResult,
    out: &Path,
    suffix: &str,
    starts: &[((f64, f64), [crate::regimes::EsEnd; 2])],
) -> Result<()> {
    let mut trails = vec![("dithered ES (mode 1), mean over 1000 s", es.dithered.trail.as_slice())];
    if let Some(p) = &es.paper_loop {
        trails.push(("the paper's loop (mode 2), mean over 1000 s", p.trail.as_slice()));
    }
    // The paper's start (5 m, 60 deg) is the drawn path; the others as start-to-end arrows.
    let others =
        starts.iter().filter(|(p, _)| (p.0 - 5.0).abs() > 1e-9 || (p.1 - 60.0).abs() > 1e-9);
    let (dithered_ends, paper_ends): (Vec<_>, Vec<_>) =
        others.map(|(p, [d, q])| ((*p, (d.0, d.1)), (*p, (q.0, q.1)))).unzip();
    heat_map(
        &out.join(format!("es_costmap{suffix}.png")),
        &format!(
            "ES cost J = amplitude(ramp pitch) x 1.09^R, regular wave a = {:.3} m, pitch joints",
            es.amplitude
        ),
        &es.grid_r,
        &es.grid_b,
        &es.cost.iter().map(|col| col.iter().map(|v| v * DEG).collect()).collect::<Vec<Vec<f64>>>(),
        "ramp length R [m]",
        "wave heading [deg]",
        "cost J [deg]",
        ((es.min.0, es.min.1), COST_MAP_MINIMUM),
        &trails,
        &[
            ("dithered ES from other starts: ring = start, triangle = end", &dithered_ends),
            ("the paper's loop from other starts", &paper_ends),
        ],
    )?;
    if !suffix.is_empty() {
        return Ok(());
    }
    let d = &es.dithered.series;
    let rl = d.col("plant.ramp.length")?.to_vec();
    let hd: Vec<f64> = d.col("plant.heading")?.iter().map(|v| v * DEG).collect();
    let (mut rl_lines, mut hd_lines) = (
        vec![("dithered (mode 1)", d.time.as_slice(), rl.as_slice())],
        vec![("dithered (mode 1)", d.time.as_slice(), hd.as_slice())],
    );
    let (prl, phd): (Vec<f64>, Vec<f64>) = match &es.paper_loop {
        Some(p) => (
            p.series.col("plant.ramp.length")?.to_vec(),
            p.series.col("plant.heading")?.iter().map(|v| v * DEG).collect(),
        ),
        None => (vec![], vec![]),
    };
    if let Some(p) = &es.paper_loop {
        rl_lines.push(("paper's loop (mode 2)", p.series.time.as_slice(), prl.as_slice()));
        hd_lines.push(("paper's loop (mode 2)", p.series.time.as_slice(), phd.as_slice()));
    }
    lines(
        &out.join("es_trajectory.png"),
        "time [s]",
        &[
            Panel {
                title: "Ramp length under extremum seeking",
                y_label: "ramp length [m]",
                lines: rl_lines,
            },
            Panel {
                title: "Wave heading under extremum seeking",
                y_label: "heading [deg]",
                lines: hd_lines,
            },
        ],
    )?;
    // 120 s of each, on one scale: without ES at the start point after its transient, and
    // at the end of the ES run.
    let win = 120.0;
    let open = &es.open;
    let ow = open.window(open.time.last().copied().unwrap_or(0.0) - win, f64::INFINITY);
    let to: Vec<f64> = open.time[ow.clone()].iter().map(|x| x - open.time[ow.start]).collect();
    let po: Vec<f64> = open.col("plant.ramp.pitch")?[ow].iter().map(|v| v * DEG).collect();
    let t_end = d.time.last().copied().unwrap_or(0.0);
    let ew = d.window(t_end - win, t_end);
    let te: Vec<f64> = d.time[ew.clone()].iter().map(|x| x - d.time[ew.start]).collect();
    let pe: Vec<f64> = d.col("plant.ramp.pitch")?[ew].iter().map(|v| v * DEG).collect();
    lines(
        &out.join("es_pitch.png"),
        "time within the window [s]",
        &[Panel {
            title: "Ramp pitch without ES (R = 5 m, heading 60 deg) and at the end of the ES run",
            y_label: "ramp pitch [deg]",
            lines: vec![("without ES", &to, &po), ("with ES (mode 1)", &te, &pe)],
        }],
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Passive absorbers (§4)

pub struct PassiveRow {
    pub case: &'static str,
    pub absorbers: &'static str,
    /// [tc, sb][roll, pitch, yaw] in degrees.
    pub max_joint_deg: [[f64; 3]; 2],
    pub peak_torque: [[f64; 3]; 2],
    pub delta_heave_mean: f64,
    pub delta_heave_amplitude: f64,
    pub max_ramp_deg: [f64; 3],
    /// The T-Craft's own roll and yaw in the world, largest |.| \[deg\].
    pub tc_world_deg: [f64; 2],
    pub stopped: Option<String>,
}

const ENDS: [&str; 2] = ["tc", "sb"];
const AXES: [&str; 3] = ["roll", "pitch", "yaw"];
pub const CASES: [(&str, f64); 3] = [("P", 1.0), ("PR", 2.0), ("PRY", 3.0)];
pub const ARRANGEMENTS: [(&str, [bool; 2]); 4] = [
    ("none", [false, false]),
    ("tc", [true, false]),
    ("sb", [false, true]),
    ("both", [true, true]),
];

/// The columns a passive run reads, in the order [`passive_run`] indexes them.
fn passive_record() -> Vec<String> {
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
    record.extend(
        [
            "plant.deltaHeave",
            "plant.ramp.roll",
            "plant.ramp.pitch",
            "plant.ramp.yaw",
            "plant.tcraft.roll",
            "plant.tcraft.yaw",
        ]
        .map(String::from),
    );
    record
}

/// One passive run: the configuration "CASE ARRANGEMENT" of `studies/paper/passive.toml`
/// (R = 5 m, heading 45°) in the regular sea `a`, with `extra` start values of the plant.
pub(crate) fn passive_run(
    fmus: &Fmus,
    case: (&'static str, f64),
    arr: (&'static str, [bool; 2]),
    a: f64,
    extra: &[(&str, f64)],
    scale: Scale,
) -> Result<PassiveRow> {
    let settle = scale.secs(200.0, 20.0);
    let study = PaperStudy::read("passive")?;
    let record = passive_record();
    let cell = study.cell(&format!("{} {}", case.0, arr.0))?;
    let s = study
        .run(fmus, cell, plant_opts(a, extra).quick_stop(scale, 60.0))
        .with_context(|| format!("passive study, {} with absorbers {}", case.0, arr.0))?;
    let w = s.window(settle, s.stop);
    let w = if w.is_empty() { 0..s.time.len() } else { w };
    let cols: Vec<&[f64]> = record.iter().map(|n| s.col(n)).collect::<Result<_>>()?;
    let m = |k: usize| max_abs(&cols[k][w.clone()]);
    let mut row = PassiveRow {
        case: case.0,
        absorbers: arr.0,
        max_joint_deg: [[0.0; 3]; 2],
        peak_torque: [[0.0; 3]; 2],
        delta_heave_mean: mean(&cols[12][w.clone()]),
        delta_heave_amplitude: half_range(&cols[12][w.clone()]),
        max_ramp_deg: [m(13) * DEG, m(14) * DEG, m(15) * DEG],
        tc_world_deg: [m(16) * DEG, m(17) * DEG],
        stopped: s.stopped.clone(),
    };
    for e in 0..2 {
        for ax in 0..3 {
            row.max_joint_deg[e][ax] = m(3 * e + ax) * DEG;
            row.peak_torque[e][ax] = m(6 + 3 * e + ax);
        }
    }
    Ok(row)
}

/// The 12 runs of §4 (3 joint cases × 4 absorber arrangements) in the regular sea `a`.
pub fn passive(fmus: &Fmus, a: f64, scale: Scale) -> Result<Vec<PassiveRow>> {
    let items: Vec<_> =
        CASES.iter().flat_map(|&c| ARRANGEMENTS.iter().map(move |&r| (c, r))).collect();
    par_map(&items, &format!("passive (a = {a} m)"), |&(c, r)| {
        passive_run(fmus, c, r, a, &[], scale)
    })
    .into_iter()
    .collect()
}

pub fn passive_figures(rows: &[PassiveRow], out: &Path) -> Result<()> {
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
    bars(
        &out.join("passive_delta_heave.png"),
        "Oscillation amplitude of the heave difference tcraft.z - seabase.z",
        &groups,
        &[("delta heave amplitude", col(&|r| r.delta_heave_amplitude))],
        "amplitude [m]",
    )?;
    bars(
        &out.join("passive_ramp_angles.png"),
        "Largest ramp angles in the world",
        &groups,
        &[
            ("pitch", col(&|r| r.max_ramp_deg[1])),
            ("roll", col(&|r| r.max_ramp_deg[0])),
            ("yaw", col(&|r| r.max_ramp_deg[2])),
        ],
        "max |ramp angle| [deg]",
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Runs that isolate the causes of the PR roll and the PRY yaw

/// One run of the diagnosis: open loop (no absorbers, minimum springs), R = 5 m, 45°.
pub struct DiagRow {
    pub id: String,
    pub what: String,
    pub case: &'static str,
    pub amplitude: f64,
    pub row: PassiveRow,
}

/// A diagnosis run to do: id, what is varied, joint case, amplitude, extra start values.
type DiagItem = (String, String, (&'static str, f64), f64, Vec<(&'static str, f64)>);

/// Varies one suspected cause at a time, the rest held: the amplitude; the T-Craft's
/// station keeping (holds its surge, sway and yaw); its pitch about the bow hinge (a
/// 5e8 N m/rad spring locks it); head seas (no roll or yaw excitation); a softer Sea Base
/// roll spring.
pub fn diagnosis(fmus: &Fmus, a_cal: f64, scale: Scale) -> Result<Vec<DiagRow>> {
    let mut items: Vec<DiagItem> = Vec::new();
    for case in [CASES[0], CASES[1], CASES[2]] {
        for a in [0.1, 0.2, a_cal, 0.6, HS / 2.0] {
            items.push((
                format!("diag/{}/a={a}", case.0),
                format!("amplitude {a} m"),
                case,
                a,
                vec![],
            ));
        }
    }
    for case in [CASES[1], CASES[2]] {
        items.push((
            format!("diag/{}/station-keeping", case.0),
            "T-Craft station keeping on".into(),
            case,
            a_cal,
            vec![("tcraft.stationKeeping", 1.0)],
        ));
        items.push((
            format!("diag/{}/tc-pitch-locked", case.0),
            "T-Craft pitch hinge locked (k = 5e8)".into(),
            case,
            a_cal,
            vec![("joint.tc.pitch.k", 5e8), ("joint.tc.pitch.c", 100.0)],
        ));
        items.push((
            format!("diag/{}/head-seas", case.0),
            "head seas (heading 0)".into(),
            case,
            a_cal,
            vec![("heading.initial", 0.0), ("cmd.heading", 0.0)],
        ));
        items.push((
            format!("diag/{}/sb-roll-1e4", case.0),
            "Sea Base roll spring 1e4 instead of 1e5".into(),
            case,
            a_cal,
            vec![("joint.sb.roll.k", 1e4)],
        ));
    }
    // The same runs with the amplitude changed by one part in 1e12: how far a rounding-level
    // change moves the maxima (the PR response at larger seas is chaotic).
    for a in [a_cal, 0.6] {
        let perturbed = a * (1.0 + 1e-12);
        items.push((
            format!("diag/PR/a={a}-perturbed"),
            format!("amplitude {a} m x (1 + 1e-12)"),
            CASES[1],
            perturbed,
            vec![],
        ));
    }
    let rows = par_map(&items, "diagnosis", |(id, what, case, a, extra)| -> Result<DiagRow> {
        let row = passive_run(fmus, *case, ARRANGEMENTS[0], *a, extra, scale)?;
        Ok(DiagRow { id: id.clone(), what: what.clone(), case: case.0, amplitude: *a, row })
    });
    rows.into_iter().collect()
}

// ---------------------------------------------------------------------------------------
// Fins (§5)

pub struct SeedRow {
    pub seed: u64,
    pub sigma_open: f64,
    pub sigma_closed: f64,
    pub max_open: f64,
    pub max_closed: f64,
    pub peak_torque: f64,
    pub fin_area: f64,
}

pub struct FinsResult {
    pub seeds: Vec<SeedRow>,
    pub sigma_open: f64,
    pub sigma_closed: f64,
    pub mean_max_open: f64,
    pub spread_max_open: f64,
    pub mean_max_closed: f64,
    pub spread_max_closed: f64,
    pub peak_torque: f64,
    pub fin_force: f64,
    pub fin_area: f64,
    /// Mean open-loop maximum over the same seeds with the sea scaled to the "unity power"
    /// reading, Hs ≈ 1.14 m \[m\].
    pub mean_max_open_unity_power: f64,
    /// The same seeds in the paper's white-noise realisation of the Saelid sea
    /// (`wave.saelid.realisation = 2`), seed means: σ open, σ closed, max open, max closed \[m\].
    pub white_noise: [f64; 4],
    /// Regular head waves of [`REGULAR_FIN_AMPLITUDE`] at each frequency of
    /// `studies/paper/fins-regular.toml`: (ω, σ of attach.dz fins off, fins on) over the
    /// second half of the run.
    pub regular: Vec<(f64, f64, f64)>,
    /// The first seed's runs, for the figures.
    pub open: Series,
    pub closed: Series,
}

/// The amplitude of the regular-wave fin runs of `studies/paper/fins-regular.toml` \[m\].
pub const REGULAR_FIN_AMPLITUDE: f64 = 0.5;

/// One cell of a fin study (`studies/paper/fins.toml` or `fins-regular.toml`); an FMU
/// ending the run early is an error.
pub fn fin_run(
    fmus: &Fmus,
    study: &PaperStudy,
    cell: &cosim_study::Cell,
    opts: RunOpts,
) -> Result<Series> {
    let s = study.run(fmus, cell, opts)?;
    if let Some(why) = &s.stopped {
        let conf = &study.study.configurations[cell.configuration].0;
        anyhow::bail!("fin study ({conf}, {:?}) stopped early: {why}", cell.values);
    }
    Ok(s)
}

/// `studies/paper/fins.toml`, with 2 seeds in the quick job.
pub fn fin_study(scale: Scale) -> Result<PaperStudy> {
    PaperStudy::read_with("fins", |f| {
        if scale.quick {
            f.sweeps[0].seeds = Some(2);
        }
    })
}

pub fn fins(fmus: &Fmus, scale: Scale) -> Result<FinsResult> {
    // The Saelid filter takes a while to excite fully (§5.3): σ is taken after 200 s.
    let settle = scale.secs(200.0, 50.0);
    let study = fin_study(scale)?;
    // Per seed: off, on, off in the "unity power" sea, and off and on in the paper's
    // white-noise realisation of the same Saelid sea (wave.saelid.realisation = 2).
    let confs = ["off", "on", "off, unity power", "off, white noise", "on, white noise"];
    let by_conf: Vec<Vec<&cosim_study::Cell>> =
        confs.iter().map(|c| study.cells_of(c)).collect::<Result<_>>()?;
    let n_seeds = by_conf[0].len();
    let items: Vec<&cosim_study::Cell> =
        (0..n_seeds).flat_map(|i| by_conf.iter().map(move |c| c[i])).collect();
    let runs: Vec<Series> = par_map(&items, "fins", |cell| {
        fin_run(fmus, &study, cell, RunOpts::default().quick_stop(scale, 200.0))
    })
    .into_iter()
    .collect::<Result<_>>()?;
    let stop = runs.first().map_or(0.0, |r| r.stop);
    let mut seeds = Vec::new();
    let mut unity = Vec::new();
    let mut white_noise = Vec::new();
    for (i, chunk) in runs.chunks(5).enumerate() {
        let [wo_dz] = chunk[3].cols(["plant.attach.dz"])?;
        let [wc_dz] = chunk[4].cols(["plant.attach.dz"])?;
        let (a, b) = (chunk[3].window(settle, stop), chunk[4].window(settle, stop));
        white_noise.push([std_dev(&wo_dz[a]), std_dev(&wc_dz[b]), max_abs(wo_dz), max_abs(wc_dz)]);
        let [o_dz] = chunk[0].cols(["plant.attach.dz"])?;
        let [c_dz, c_torque, c_area] =
            chunk[1].cols(["plant.attach.dz", "lqr.fin.torque", "lqr.fin.requiredArea"])?;
        let [u_dz] = chunk[2].cols(["plant.attach.dz"])?;
        let (o, c) = (&chunk[0], &chunk[1]);
        let (wo, wc) = (o.window(settle, stop), c.window(settle, stop));
        seeds.push(SeedRow {
            seed: i as u64 + 1,
            sigma_open: std_dev(&o_dz[wo]),
            sigma_closed: std_dev(&c_dz[wc]),
            max_open: max_abs(o_dz),
            max_closed: max_abs(c_dz),
            peak_torque: max_abs(c_torque),
            fin_area: c_area.last().copied().unwrap_or(f64::NAN),
        });
        unity.push(max_abs(u_dz));
    }
    let pick = |f: &dyn Fn(&SeedRow) -> f64| seeds.iter().map(f).collect::<Vec<f64>>();
    let peak = pick(&|s| s.peak_torque).into_iter().fold(0.0, f64::max);
    // Why the cut depends on the sea: the LQR rebuilds its wave states from the elevations
    // at the two vessels as if the sea were one component at ω₀. In regular waves of other
    // frequencies (the same amplitude, so the same linear range) that reading is wrong.
    let reg_study = PaperStudy::read("fins-regular")?;
    let (off, on) = (reg_study.cells_of("off")?, reg_study.cells_of("on")?);
    let freq: Vec<&cosim_study::Cell> = off.iter().zip(&on).flat_map(|(a, b)| [*a, *b]).collect();
    let reg: Vec<Series> = par_map(&freq, "fins in regular waves", |cell| {
        fin_run(fmus, &reg_study, cell, RunOpts::default().quick_stop(scale, 150.0))
    })
    .into_iter()
    .collect::<Result<_>>()?;
    let mut regular = Vec::new();
    for (cells, pair) in freq.chunks(2).zip(reg.chunks(2)) {
        let [o] = pair[0].cols(["plant.attach.dz"])?;
        let [c] = pair[1].cols(["plant.attach.dz"])?;
        let regular_stop = pair[0].stop;
        let (a, b) = (
            pair[0].window(regular_stop / 2.0, regular_stop),
            pair[1].window(regular_stop / 2.0, regular_stop),
        );
        regular.push((cells[0].values[0], std_dev(&o[a]), std_dev(&c[b])));
    }
    let mut it = runs.into_iter();
    let (open, closed) = (it.next().context("no fin run")?, it.next().context("no fin run")?);
    let r = FinsResult {
        sigma_open: mean(&pick(&|s| s.sigma_open)),
        sigma_closed: mean(&pick(&|s| s.sigma_closed)),
        mean_max_open: mean(&pick(&|s| s.max_open)),
        spread_max_open: std_dev(&pick(&|s| s.max_open)),
        mean_max_closed: mean(&pick(&|s| s.max_closed)),
        spread_max_closed: std_dev(&pick(&|s| s.max_closed)),
        peak_torque: peak,
        fin_force: peak / 20.0,
        fin_area: pick(&|s| s.fin_area).into_iter().fold(0.0, f64::max),
        mean_max_open_unity_power: mean(&unity),
        regular,
        white_noise: std::array::from_fn(|k| {
            mean(&white_noise.iter().map(|r| r[k]).collect::<Vec<f64>>())
        }),
        seeds,
        open,
        closed,
    };
    Ok(r)
}

pub fn fin_figures(f: &FinsResult, out: &Path) -> Result<()> {
    let (open, closed) = (&f.open, &f.closed);
    let [open_dz] = open.cols(["plant.attach.dz"])?;
    let [closed_dz, closed_torque] = closed.cols(["plant.attach.dz", "lqr.fin.torque"])?;
    let torque_mn: Vec<f64> = closed_torque.iter().map(|v| v / 1e6).collect();
    // A 100 s detail around the largest open-loop excursion, where the waveforms show.
    let peak_at = open_dz
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |(k, m), (i, v)| if v.abs() > m { (i, v.abs()) } else { (k, m) })
        .0;
    let tp = open.time.get(peak_at).copied().unwrap_or(0.0);
    let dw = open.window(tp - 50.0, tp + 50.0);
    let cw = closed.window(tp - 50.0, tp + 50.0);
    lines(
        &out.join("fins_dz.png"),
        "time [s]",
        &[
            Panel {
                title: "Heave difference of the ramp ends attach.dz, Saelid sea state 4 (seed 1), head seas, R = 10 m",
                y_label: "attach.dz [m]",
                lines: vec![("fins off", &open.time, open_dz), ("fins on (LQR)", &closed.time, closed_dz)],
            },
            Panel {
                title: "Detail around the largest excursion without fins",
                y_label: "attach.dz [m]",
                lines: vec![("fins off", &open.time[dw.clone()], &open_dz[dw]), ("fins on (LQR)", &closed.time[cw.clone()], &closed_dz[cw.clone()])],
            },
        ],
    )?;
    lines(
        &out.join("fins_torque.png"),
        "time [s]",
        &[
            Panel {
                title: "Fin torque of the LQR (seed 1)",
                y_label: "fin torque [MN m]",
                lines: vec![("fin.torque", &closed.time, &torque_mn)],
            },
            Panel {
                title: "Detail (the same 100 s)",
                y_label: "fin torque [MN m]",
                lines: vec![("fin.torque", &closed.time[cw.clone()], &torque_mn[cw])],
            },
        ],
    )?;
    let groups: Vec<String> = f.seeds.iter().map(|s| format!("seed {}", s.seed)).collect();
    bars(
        &out.join("fins_seeds.png"),
        "Largest |attach.dz| over 1800 s per seed, fins off and on",
        &groups,
        &[
            ("fins off", f.seeds.iter().map(|s| s.max_open).collect()),
            ("fins on", f.seeds.iter().map(|s| s.max_closed).collect()),
        ],
        "max |attach.dz| [m]",
    )?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Extremum seeking on the absorbers (the paper's future work)

/// Reference of the torque penalty: J = A(ramp pitch) · (1 + (A(T_tc) + A(T_sb)) / T_ref).
pub const TORQUE_REFERENCE: f64 = 1e6;
/// log10 of the pitch spring constants the seeker and the grid span [log10 N m/rad].
pub const LOG_K_RANGE: (f64, f64) = (4.0, 9.0);

pub struct AbsorberEs {
    pub log_k: Vec<f64>,
    /// Cost over (log10 k_tc, log10 k_sb).
    pub cost: Vec<Vec<f64>>,
    pub grid_best: (f64, f64, f64),
    /// ES end point (k_tc, k_sb) [N m/rad] and the cost of a fixed run there.
    pub final_k: (f64, f64),
    pub final_cost: f64,
    pub start_cost: f64,
    pub series: Series,
    pub amplitude: f64,
}

/// The cost of a fixed spring pair, as the ES FMU forms it at steady state.
/// A cell of `studies/paper/absorber-grid.toml` (PRY, R = 5 m, heading 45°) with the
/// springs `k_tc` and `k_sb` (None: the cell's own).
fn absorber_cost(
    fmus: &Fmus,
    grid: &PaperStudy,
    cell: &cosim_study::Cell,
    a: f64,
    k: Option<(f64, f64)>,
    scale: Scale,
) -> Result<f64> {
    let settle = scale.secs(200.0, 60.0);
    let extra: Vec<(&str, f64)> = k.map_or(vec![], |(k_tc, k_sb)| {
        vec![("joint.tc.pitch.k", k_tc), ("joint.sb.pitch.k", k_sb)]
    });
    let s = grid.run(fmus, cell, plant_opts(a, &extra).quick_stop(scale, 120.0))?;
    if s.stopped.is_some() {
        return Ok(f64::NAN);
    }
    let w = s.window(settle, s.stop);
    let [pitch, t_tc, t_sb] =
        s.cols(["plant.ramp.pitch", "plant.joint.tc.pitch.torque", "plant.joint.sb.pitch.torque"])?;
    Ok(amplitude(&pitch[w.clone()])
        * (1.0 + (amplitude(&t_tc[w.clone()]) + amplitude(&t_sb[w])) / TORQUE_REFERENCE))
}

pub fn absorber_es(fmus: &Fmus, a: f64, scale: Scale) -> Result<AbsorberEs> {
    // The grid of the study file; 3 x 3 over the same span in the quick job.
    let grid = PaperStudy::read_with("absorber-grid", |f| {
        if scale.quick {
            let n = 3;
            let ks: Vec<f64> = (0..n)
                .map(|i| {
                    10f64.powf(
                        LOG_K_RANGE.0 + (LOG_K_RANGE.1 - LOG_K_RANGE.0) * i as f64 / (n - 1) as f64,
                    )
                })
                .collect();
            f.sweeps[0].values = Some(ks.clone());
            f.sweeps[1].values = Some(ks);
        }
    })?;
    let cells = &grid.study.cells;
    let n = grid.study.file.sweeps[0].values.as_ref().map_or(0, Vec::len);
    if n < 2
        || cells.len() != n * n
        || grid.study.file.sweeps[1].values.as_ref().map_or(0, Vec::len) != n
    {
        anyhow::bail!(
            "{}: the absorber grid needs two sweeps of one length (at least 2) crossed",
            grid.study.path.display()
        );
    }
    // The first sweep (T-Craft) varies slowest: cell i·n + j is (k_tc[i], k_sb[j]).
    let ks: Vec<f64> = cells.iter().take(n * n).step_by(n).map(|c| c.values[0]).collect();
    let log_k: Vec<f64> = (0..n)
        .map(|i| LOG_K_RANGE.0 + (LOG_K_RANGE.1 - LOG_K_RANGE.0) * i as f64 / (n - 1) as f64)
        .collect();
    if ks.iter().zip(&log_k).any(|(k, l)| (k.log10() - l).abs() > 1e-9) {
        anyhow::bail!(
            "{}: the grid is not {n} values evenly spaced in decades over 1e4-1e9",
            grid.study.path.display()
        );
    }
    let costs =
        par_map(cells, "absorber grid", |cell| absorber_cost(fmus, &grid, cell, a, None, scale));
    let mut cost = vec![vec![f64::NAN; n]; n];
    for (cell, c) in cells.iter().zip(costs) {
        cost[cell.index / n][cell.index % n] = c?;
    }
    let ((bi, bj), _) = minima(&cost);
    let grid_best = (ks[bi], ks[bj], cost[bi][bj]);
    // Dithered ES on ln J in decades of k (`studies/paper/systems/plant-absorber-es.toml`).
    let es_study = PaperStudy::read("absorber-es")?;
    let s = es_study.run(
        fmus,
        es_study.only()?,
        plant_opts(a, &[]).quick_stop(scale, 600.0).every(10),
    )?;
    if let Some(why) = &s.stopped {
        anyhow::bail!("the absorber ES run stopped early: {why}");
    }
    let t_es = s.stop;
    let last = s.window(t_es - scale.secs(1000.0, 100.0), t_es);
    let [k_tc, k_sb] = s.cols(["es.p1.estimate", "es.p2.estimate"])?;
    let lk = |c: &[f64]| mean(&c[last.clone()].iter().map(|k| k.log10()).collect::<Vec<_>>());
    let final_k = (10f64.powf(lk(k_tc)), 10f64.powf(lk(k_sb)));
    let start = 7.0;
    let final_cost = absorber_cost(fmus, &grid, &cells[0], a, Some(final_k), scale)?;
    let start_cost = absorber_cost(
        fmus,
        &grid,
        &cells[0],
        a,
        Some((10f64.powf(start), 10f64.powf(start))),
        scale,
    )?;
    Ok(AbsorberEs {
        log_k,
        cost,
        grid_best,
        final_k,
        final_cost,
        start_cost,
        series: s,
        amplitude: a,
    })
}

pub fn absorber_figures(r: &AbsorberEs, out: &Path) -> Result<()> {
    let [k_tc, k_sb, cost] = r.series.cols(["es.p1.estimate", "es.p2.estimate", "es.cost"])?;
    let trail: Vec<(f64, f64)> =
        (0..r.series.time.len()).step_by(10).map(|k| (k_tc[k].log10(), k_sb[k].log10())).collect();
    heat_map(
        &out.join("absorber_es_costmap.png"),
        &format!(
            "Absorber cost A(pitch) x (1 + (A(T_tc) + A(T_sb)) / 1 MN m), PRY, a = {:.3} m",
            r.amplitude
        ),
        &r.log_k,
        &r.log_k,
        &r.cost.iter().map(|col| col.iter().map(|v| v * DEG).collect()).collect::<Vec<Vec<f64>>>(),
        "log10 T-Craft joint pitch spring [N m/rad]",
        "log10 Sea Base joint pitch spring [N m/rad]",
        "cost [deg]",
        ((r.grid_best.0.log10(), r.grid_best.1.log10()), COST_MAP_MINIMUM),
        &[("extremum seeking on the springs", trail.as_slice())],
        &[],
    )?;
    let t = &r.series.time;
    let k1: Vec<f64> = k_tc.iter().map(|k| k.log10()).collect();
    let k2: Vec<f64> = k_sb.iter().map(|k| k.log10()).collect();
    let c: Vec<f64> = cost.iter().map(|v| v * DEG).collect();
    lines(
        &out.join("absorber_es_trajectory.png"),
        "time [s]",
        &[
            Panel {
                title: "Pitch spring constants under extremum seeking",
                y_label: "log10 k [N m/rad]",
                lines: vec![("T-Craft joint", t, &k1), ("Sea Base joint", t, &k2)],
            },
            Panel {
                title: "Cost seen by the seeker",
                y_label: "J [deg]",
                lines: vec![("cost", t, &c)],
            },
        ],
    )?;
    Ok(())
}
