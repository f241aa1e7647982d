//! Extremum seeking (§3): the cost map, both loops, their figures.

use super::sea::*;
use crate::sim::{amplitude, mean, plant_opts, Fmus, PaperStudy, RunOpts, Series};
use crate::Scale;
use anyhow::Result;
use plots::{heat_map, lines, Panel};
use std::path::Path;

/// Where an ES loop ends: R \[m\], heading \[deg\], ramp-pitch amplitude \[deg\].
pub type EsEnd = (f64, f64, f64);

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
pub(crate) fn refine(
    xs: &[f64],
    ys: &[f64],
    z: &[Vec<f64>],
    i: usize,
    j: usize,
) -> (f64, f64, f64) {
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
pub(crate) fn minima(z: &[Vec<f64>]) -> ((usize, usize), Option<(usize, usize)>) {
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

pub(crate) fn es_run(fmus: &Fmus, a: f64, configuration: &str, scale: Scale) -> Result<EsRun> {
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
pub(crate) fn moving_mean_path(time: &[f64], x: &[f64], y: &[f64], span: f64) -> Vec<(f64, f64)> {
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
pub(crate) fn cost_map(
    a: f64,
    grid_r: &[f64],
    grid_b: &[f64],
    scale: Scale,
) -> Result<Vec<Vec<f64>>> {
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
    let bar = cosim_study::progress::Bar::new(
        "paper",
        &format!("cost map (a = {a} m)"),
        "runs",
        study.cells.len(),
        false,
    );
    let jobs = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let prep = study.prepare()?;
    let cells: Vec<&cosim_study::Cell> = study.cells.iter().collect();
    let nb = grid_b.len();
    let mut cost = vec![vec![f64::NAN; nb]; grid_r.len()];
    let mut sink = |cell: &cosim_study::Cell, r: &cosim_study::CellResult| {
        let (i, j) = (cell.index / nb, cell.index % nb);
        // The last metric is the ramp pitch's amplitude.
        match r.as_ref().map(|m| m.last().copied().unwrap_or(f64::NAN)) {
            Ok(amp) if amp.is_finite() => {
                cost[i][j] = amp * PENALTY.powf(grid_r[i]);
                Ok(())
            }
            other => Err(cosim::error::Error::System(format!(
                "cost map at R = {} m, heading {} deg: {}",
                grid_r[i],
                grid_b[j],
                other.err().map_or("the amplitude is not finite", String::as_str)
            ))),
        }
    };
    let (done, total) =
        cosim_study::sweep_rows(&study, &prep, &cells, jobs, &|d, t| bar.set(d, t), &mut sink)?;
    bar.finish();
    if done < total {
        anyhow::bail!("cost map (a = {a} m): interrupted after {done} of {total} cells");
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
    starts: &[((f64, f64), [EsEnd; 2])],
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
