//! Extremum seeking on the absorbers' spring constants (the paper's future work).

use super::es::*;
use super::sea::*;
use crate::sim::{amplitude, mean, par_map, plant_opts, Fmus, PaperStudy, Series};
use crate::Scale;
use anyhow::Result;
use plots::{heat_map, lines, Panel};
use std::path::Path;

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
pub(crate) fn absorber_cost(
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
