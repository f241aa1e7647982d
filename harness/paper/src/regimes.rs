//! The regimes of the report's nonlinear headlines (docs/model.md §9), with the study
//! engine's regime tools (`cosim_study::regimes`): continuation sweeps of the wave
//! amplitude up and back down in one run (the state carried from level to level), the
//! branches and jumps they find; finite-time Lyapunov estimates, window statistics and
//! the response's power by band for the PR roll; and the headlines at 0.9× and 1.1× the
//! calibrated amplitude.

use crate::sim::par_map;
use crate::sim::{half_range, plant_opts, Fmus, PaperStudy, RunOpts, Series};
use crate::studies::{
    es_run_from, passive_run, ARRANGEMENTS, CASES, DEG, ES_DITHERED, ES_PAPER_LOOP,
};
use crate::Scale;
use anyhow::{Context, Result};
use cosim::csv::InputTable;
use cosim_study::regimes::{
    band_fractions, branches, continuation_table, efold_time, windows, Branches, Windows,
    STANDARD_BANDS,
};
use plots::{lines, Panel};
use serde_json::json;
use std::path::Path;

/// Response of `quantity` in each hold of a sweep of the wave amplitude up then down.
pub struct Continuation {
    pub name: &'static str,
    pub what: &'static str,
    pub up: Vec<(f64, f64)>,
    pub down: Vec<(f64, f64)>,
    pub found: Branches,
    pub hold: f64,
}

/// A long run's regime at one amplitude.
#[derive(Clone, Debug)]
pub struct Chaos {
    pub amplitude: f64,
    pub efold_s: Option<f64>,
    pub windows: Windows,
    /// Fractions of the variance in [`STANDARD_BANDS`].
    pub bands: Vec<f64>,
    pub span: f64,
}

pub struct RegimesStudy {
    pub sweeps: Vec<Continuation>,
    /// The PR T-Craft joint roll at the calibrated amplitude and at 0.6 m.
    pub pr_roll: Vec<Chaos>,
    /// Per sweep (by index), the long runs of its quantity at the calibrated amplitude
    /// (the PR sweep's is `pr_roll[0]`).
    pub sweep_long: Vec<Chaos>,
    /// Headline, unit, and its value at 0.9, 1.0 and 1.1 times the calibrated amplitude.
    pub sensitivity: Vec<(&'static str, &'static str, [f64; 3])>,
    pub calibrated: f64,
    /// Both ES loops from each start (R \[m\], heading \[deg\]): the dithered loop's and the
    /// paper's end (R, heading, ramp-pitch amplitude \[deg\]) over the last 1000 s.
    pub es_starts: Vec<((f64, f64), [EsEnd; 2])>,
    /// PR with the joints' cross turned (`joint.rollAxis = 2`: the roll pin level in the
    /// vessel, no longer tilting with the hinge pitch), everything else as the PR sweep's
    /// runs: per amplitude, the T-Craft joint roll's half range over the run's second half
    /// \[deg\], or the time the ramp folded over \[s\].
    pub cross_turned: Vec<(f64, CrossTurned)>,
    /// PR in head seas seeded by a 1e-6 rad heading, per amplitude ([`TiltAlone`]).
    pub tilt_alone: Vec<TiltAlone>,
    /// The PR T-Craft joint roll per metre of wave amplitude in the linear model, (ω,
    /// deg/m): with the minimum roll spring, and with a roll spring of [`STIFF_TC_ROLL`].
    pub pr_roll_linear: [Vec<(f64, f64)>; 2],
    /// PR at small amplitudes (the PR sweep's plant): (a \[m\], the T-Craft joint roll's
    /// amplitude over the second half \[deg\]), to hold against the linear model.
    pub pr_roll_small: Vec<(f64, f64)>,
    /// PR, the Sea Base joint's roll spring k swept (N m/rad): its largest joint roll \[deg\].
    pub sb_roll_k: Vec<(f64, f64)>,
    /// P with `hydro.model = 2` at a = 0.9 m (only the 45° state exists there): the ramp
    /// pitch half range \[deg\] with viscous pitch damping ζ on one vessel alone: (which,
    /// ζ, value).
    pub bem_damping: Vec<(&'static str, f64, f64)>,
    /// The PR sweep again with each hull's wave loads evaluated at its rest pose
    /// (`hydro.wavePose = 2`): the loads' dependence on the motion removed, nothing else.
    pub loads_at_rest: Continuation,
    /// The PR T-Craft joint roll per metre of wave amplitude against the wave frequency,
    /// at a small and at the calibrated amplitude, with the linear model's.
    pub roll_frequency: RollFrequency,
}

/// The PR T-Craft joint roll per metre of amplitude over a scan of the wave frequency
/// (separate runs from rest, the rest as the long runs).
#[derive(Clone, Debug)]
pub struct RollFrequency {
    /// The amplitudes scanned \[m\]: a small one, the calibrated one and one past the
    /// window.
    pub amplitudes: [f64; 3],
    /// Per frequency (rad/s): the half range over the run's second half per metre of
    /// amplitude \[deg/m\] at each amplitude (NaN where the run stopped early), and the
    /// linear model's amplitude per metre.
    pub points: Vec<(f64, [f64; 3], f64)>,
    pub span: f64,
}

impl RollFrequency {
    /// The frequency of the largest response per metre at amplitude `k` (0 or 1), and it.
    pub fn peak(&self, k: usize) -> (f64, f64) {
        self.points.iter().filter(|p| p.1[k].is_finite()).fold(
            (f64::NAN, f64::NEG_INFINITY),
            |m, p| if p.1[k] > m.1 { (p.0, p.1[k]) } else { m },
        )
    }

    /// The linear model's peak nearest 0.79 rad/s (the resonance the roll scan straddles).
    pub fn resonance(&self) -> f64 {
        let lin: Vec<(f64, f64)> = self.points.iter().map(|p| (p.0, p.2)).collect();
        crate::frequency::peaks(&lin)
            .iter()
            .map(|p| p.0)
            .min_by(|a, b| (a - 0.79).abs().total_cmp(&(b - 0.79).abs()))
            .unwrap_or(f64::NAN)
    }

    /// At amplitude `k`, the mean of the response over the linear model's on the side
    /// below [`Self::resonance`] and on the side above it (each within 0.1 rad/s).
    pub fn sides(&self, k: usize) -> (f64, f64) {
        let wr = self.resonance();
        let mean = |keep: &dyn Fn(f64) -> bool| {
            let r: Vec<f64> = self
                .points
                .iter()
                .filter(|p| keep(p.0) && p.1[k].is_finite())
                .map(|p| p.1[k] / p.2)
                .collect();
            r.iter().sum::<f64>() / r.len() as f64
        };
        (mean(&|w| w < wr && w >= wr - 0.1), mean(&|w| w > wr && w <= wr + 0.1))
    }

    /// The half-power band of the response at amplitude `k`: the run of frequencies about
    /// the peak where the response per metre is at least half the peak's, (lowest, highest).
    pub fn band(&self, k: usize) -> (f64, f64) {
        let (w, v) = self.peak(k);
        let Some(i) = self.points.iter().position(|p| p.0 == w) else {
            return (f64::NAN, f64::NAN);
        };
        let keep = |j: usize| self.points[j].1[k] >= v / 2.0;
        let (mut lo, mut hi) = (i, i);
        while lo > 0 && keep(lo - 1) {
            lo -= 1;
        }
        while hi + 1 < self.points.len() && keep(hi + 1) {
            hi += 1;
        }
        (self.points[lo].0, self.points[hi].0)
    }
}

/// The frequencies of the roll scan \[rad/s\]: 0.60 to 0.90 and the wave's own.
pub fn roll_scan_omegas() -> Vec<f64> {
    let mut w: Vec<f64> = (0..16).map(|i| 0.60 + 0.02 * i as f64).chain([OMEGA]).collect();
    w.sort_by(f64::total_cmp);
    w
}

/// PR in head seas seeded by a heading of 1e-6 rad at one amplitude: the sea forces no
/// joint roll (to first order in the seed), so the roll can grow out of the seed only
/// through its coupling with the pitch, the roll axis tilting with the hinge pitch every
/// cycle; the run keeps that coupling alone.
#[derive(Clone, Debug)]
pub struct TiltAlone {
    pub amplitude: f64,
    /// The largest T-Craft joint roll over the first and the last third of the run \[deg\].
    pub early_deg: f64,
    pub late_deg: f64,
    /// The T-Craft joint pitch's half range over the last third \[deg\].
    pub pitch_deg: f64,
    pub span: f64,
    /// Why the run stopped early, if it did.
    pub stopped: Option<String>,
}

impl TiltAlone {
    /// late / early: about 1 where the seed's forced roll just persists, far above 1 where
    /// the pitch pumps the roll up.
    pub fn growth(&self) -> f64 {
        self.late_deg / self.early_deg
    }
}

/// The T-Craft joint roll spring of the linear model's second response \[N m/rad\]: if a
/// peak were the joint's own roll mode, this spring would move it.
pub const STIFF_TC_ROLL: f64 = 1e5;

/// The regular sea's frequency \[rad/s\] (the plant's default `wave.frequency`).
pub const OMEGA: f64 = 0.714;

/// A response (ω, value) on an ascending grid, interpolated linearly at `w`.
pub fn at(r: &[(f64, f64)], w: f64) -> f64 {
    let k = r.partition_point(|p| p.0 < w).clamp(1, r.len().saturating_sub(1).max(1));
    match (r.get(k - 1), r.get(k)) {
        (Some(a), Some(b)) if b.0 > a.0 => a.1 + (b.1 - a.1) * (w - a.0) / (b.0 - a.0),
        (Some(a), _) => a.1,
        _ => f64::NAN,
    }
}

/// The seed of the head-sea runs: a heading of 1e-6 rad.
pub const TILT_SEED_RAD: f64 = 1e-6;

fn tilt_alone(fmus: &Fmus, a: f64, span: f64) -> Result<TiltAlone> {
    let opts = plant_opts(a, &[("heading.initial", TILT_SEED_RAD), ("cmd.heading", TILT_SEED_RAD)])
        .stop_at(span);
    let s = regimes_run(fmus, "PR", opts)?;
    let (roll, pitch) = (s.col("plant.joint.tc.roll")?, s.col("plant.joint.tc.pitch")?);
    let (early, late) = (s.window(0.0, span / 3.0), s.window(2.0 * span / 3.0, span));
    let peak = |w: std::ops::Range<usize>| roll[w].iter().fold(0.0f64, |m, v| m.max(v.abs())) * DEG;
    Ok(TiltAlone {
        amplitude: a,
        early_deg: peak(early),
        late_deg: peak(late.clone()),
        pitch_deg: half_range(&pitch[late]) * DEG,
        span,
        stopped: s.stopped.clone(),
    })
}

/// The outcome of a run with the PR joints' cross turned.
#[derive(Clone, Debug)]
pub enum CrossTurned {
    /// The T-Craft joint roll's half range over the second half \[deg\] and the largest
    /// joint yaw the turned cross lets through \[deg\].
    Bounded { roll_deg: f64, yaw_deg: f64 },
    /// The ramp folded over at this time \[s\].
    FoldedAt(f64),
}

/// Where an ES loop ends: R \[m\], heading \[deg\], ramp-pitch amplitude \[deg\].
pub type EsEnd = (f64, f64, f64);

/// Starts of the ES loops over the map (the paper's (5 m, 60°) first).
pub const ES_STARTS: [(f64, f64); 8] = [
    (5.0, 60.0),
    (5.0, 10.0),
    (5.0, 75.0),
    (12.0, 10.0),
    (12.0, 75.0),
    (20.0, 10.0),
    (20.0, 35.0),
    (20.0, 60.0),
];

/// A jump is a change of more than this fraction of the larger value between neighbouring
/// levels (and two states at one level differ by as much).
const JUMP: f64 = 0.3;

/// What a sweep runs: its name in the summary, what it measures, the configuration of
/// `studies/paper/regimes.toml`, and the variable whose half range it reports.
struct SweepDef<'a> {
    name: &'static str,
    what: &'static str,
    configuration: &'a str,
    quantity: &'a str,
}

/// A run of a configuration of `studies/paper/regimes.toml` (R = 5 m, heading 45°).
fn regimes_run(fmus: &Fmus, configuration: &str, opts: RunOpts) -> Result<Series> {
    let study = PaperStudy::read("regimes")?;
    study.run(fmus, study.cell(configuration)?, opts)
}

fn sweep(fmus: &Fmus, d: &SweepDef, levels: &[f64], hold: f64) -> Result<Continuation> {
    let SweepDef { name, what, configuration, quantity } = *d;
    let (seq, rows) = continuation_table(levels, hold);
    let input = InputTable {
        names: vec!["wave.amplitude".into()],
        time: rows.iter().map(|r| r.0).collect(),
        columns: vec![rows.iter().map(|r| r.1).collect()],
    };
    let stop = hold * seq.len() as f64;
    let opts = plant_opts(levels[0], &[]).input(input).stop_at(stop);
    let s: Series = regimes_run(fmus, configuration, opts)
        .with_context(|| format!("continuation sweep {name}"))?;
    if let Some(why) = &s.stopped {
        anyhow::bail!("continuation sweep {name} stopped early: {why}");
    }
    let y = s.col(quantity)?;
    // The second half of each hold: the first is the change and its transient.
    let vals: Vec<(f64, f64)> = seq
        .iter()
        .enumerate()
        .map(|(i, &l)| {
            let w = s.window(hold * i as f64 + hold / 2.0, hold * (i + 1) as f64);
            (l, half_range(&y[w]) * DEG)
        })
        .collect();
    let up = vals[..levels.len()].to_vec();
    let down = vals[levels.len() - 1..].to_vec();
    let found = branches(&up, &down, JUMP);
    Ok(Continuation { name, what, up, down, found, hold })
}

fn chaos(fmus: &Fmus, a: f64, span: f64) -> Result<Chaos> {
    long_run(fmus, "PR", "plant.joint.tc.roll", a, span)
}

/// Two long runs 1e-9 rad apart in heading of a joint case at amplitude `a`: the
/// e-folding time of their separation, the windows of the first after 200 s and its
/// power by band of ω0.
fn long_run(fmus: &Fmus, configuration: &str, q: &str, a: f64, span: f64) -> Result<Chaos> {
    let go = |beta: f64| -> Result<Series> {
        let opts = plant_opts(a, &[("heading.initial", beta), ("cmd.heading", beta)]).stop_at(span);
        let s = regimes_run(fmus, configuration, opts)?;
        match &s.stopped {
            Some(why) => anyhow::bail!("{q} at a = {a} m ({configuration}) stopped early: {why}"),
            None => Ok(s),
        }
    };
    let (a1, a2) = (go(45.0 / DEG)?, go(45.0 / DEG + 1e-9)?);
    let (x, y) = (a1.col(q)?, a2.col(q)?);
    let settle = (200.0 / 0.1) as usize;
    let bands: Vec<(f64, f64)> = STANDARD_BANDS.iter().map(|b| b.1).collect();
    Ok(Chaos {
        amplitude: a,
        efold_s: efold_time(x, y, 0.1),
        windows: windows(&x[settle.min(x.len())..], 6),
        bands: band_fractions(&x[settle.min(x.len())..], 0.1, 0.714, &bands),
        span,
    })
}

/// The time a run's error says the ramp folded over, if it says so.
pub fn folded_at(msg: &str) -> Option<f64> {
    let at = msg.find("folds over").and_then(|i| msg[i..].find("at t = ").map(|j| i + j + 7))?;
    msg[at..].split_whitespace().next().and_then(|x| x.parse::<f64>().ok())
}

/// PR at amplitude `a` with the cross turned, as [`chaos`]'s runs otherwise.
fn cross_turned(fmus: &Fmus, a: f64, span: f64) -> Result<CrossTurned> {
    let (roll, yaw) = ("plant.joint.tc.roll", "plant.joint.tc.yaw");
    let opts = plant_opts(a, &[]).stop_at(span);
    let r = regimes_run(fmus, "PR cross turned", opts);
    // The plant refuses a step in which the ramp folds over, and says when.
    let s = match r {
        Ok(s) => s,
        Err(e) => {
            return match folded_at(&format!("{e:#}")) {
                Some(t) => Ok(CrossTurned::FoldedAt(t)),
                None => Err(e.context(format!("PR with the cross turned at a = {a} m"))),
            };
        }
    };
    if s.stopped.is_some() {
        anyhow::bail!("PR with the cross turned at a = {a} m stopped early: {:?}", s.stopped);
    }
    let w = s.window(span / 2.0, f64::INFINITY);
    let yaw_max = s.col(yaw)?.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    Ok(CrossTurned::Bounded {
        roll_deg: half_range(&s.col(roll)?[w]) * DEG,
        yaw_deg: yaw_max * DEG,
    })
}

pub fn study(fmus: &Fmus, a_cal: f64, scale: Scale) -> Result<RegimesStudy> {
    let hold = scale.secs(400.0, 60.0);
    let pr_levels: Vec<f64> = (0..15).map(|i| 0.25 + 0.025 * i as f64).collect();
    let p_levels: Vec<f64> = (0..14).map(|i| 0.35 + 0.05 * i as f64).collect();
    let sweeps = vec![
        sweep(
            fmus,
            &SweepDef {
                name: "pr_tc_joint_roll",
                what: "PR T-Craft joint roll, half range [deg]",
                configuration: "PR",
                quantity: "plant.joint.tc.roll",
            },
            &pr_levels,
            hold,
        )?,
        sweep(
            fmus,
            &SweepDef {
                name: "p_ramp_pitch_hydro1",
                what: "P ramp pitch, half range [deg], hydro.model 1",
                configuration: "P",
                quantity: "plant.ramp.pitch",
            },
            &p_levels,
            hold,
        )?,
        sweep(
            fmus,
            &SweepDef {
                name: "p_ramp_pitch_hydro2",
                what: "P ramp pitch, half range [deg], hydro.model 2",
                configuration: "P seakeeping",
                quantity: "plant.ramp.pitch",
            },
            &p_levels,
            hold,
        )?,
        sweep(
            fmus,
            &SweepDef {
                name: "es_start_ramp_pitch",
                what: "P ramp pitch at the ES start (R = 5 m, heading 60 deg), half range [deg]",
                configuration: "P at the ES start",
                quantity: "plant.ramp.pitch",
            },
            &p_levels,
            hold,
        )?,
    ];
    let loads_at_rest = sweep(
        fmus,
        &SweepDef {
            name: "pr_loads_at_rest",
            what: "PR T-Craft joint roll, half range [deg], wave loads at the hulls' rest poses",
            configuration: "PR loads at rest",
            quantity: "plant.joint.tc.roll",
        },
        &pr_levels,
        hold,
    )?;
    let roll_frequency = roll_frequency(fmus, [0.1, a_cal, 0.5], scale.secs(1200.0, 300.0))?;
    let span = scale.secs(6000.0, 600.0);
    let pr_roll = vec![chaos(fmus, a_cal, span)?, chaos(fmus, 0.6, span)?];
    let sweep_long = vec![
        pr_roll[0].clone(),
        long_run(fmus, "P", "plant.ramp.pitch", a_cal, span)?,
        long_run(fmus, "P seakeeping", "plant.ramp.pitch", a_cal, span)?,
        long_run(fmus, "P at the ES start", "plant.ramp.pitch", a_cal, span)?,
    ];
    let turned_span = scale.secs(1200.0, 300.0);
    let cross_turned = [0.05, 0.1, 0.2, 0.3, a_cal, 0.55]
        .iter()
        .map(|&a| cross_turned(fmus, a, turned_span).map(|c| (a, c)))
        .collect::<Result<Vec<_>>>()?;
    let pr_roll_linear = [
        crate::frequency::pr_roll_response(None)?,
        crate::frequency::pr_roll_response(Some(STIFF_TC_ROLL))?,
    ];
    let small_span = scale.secs(1200.0, 400.0);
    let pr_roll_small = par_map(
        &[0.01, 0.02, 0.05, 0.1, 0.2],
        "PR at small amplitudes",
        |&a| -> Result<(f64, f64)> {
            let opts = plant_opts(a, &[]).stop_at(small_span);
            let s = regimes_run(fmus, "PR", opts)?;
            if let Some(why) = &s.stopped {
                anyhow::bail!("PR at a = {a} m stopped early: {why}");
            }
            let w = s.window(small_span / 2.0, small_span);
            Ok((a, crate::sim::amplitude(&s.col("plant.joint.tc.roll")?[w]) * DEG))
        },
    )
    .into_iter()
    .collect::<Result<Vec<_>>>()?;
    let tilt_span = scale.secs(1500.0, 300.0);
    let tilt_levels = [0.1, 0.2, 0.3, a_cal, 0.5];
    let tilt_alone =
        par_map(&tilt_levels, "PR in head seas, seeded", |&a| tilt_alone(fmus, a, tilt_span))
            .into_iter()
            .collect::<Result<Vec<_>>>()?;
    let mut sensitivity = Vec::new();
    let factors = [0.9, 1.0, 1.1];
    let mut rows = Vec::new();
    for (case, pick) in [(CASES[0], 0usize), (CASES[1], 1), (CASES[2], 2)] {
        let mut v = [0.0; 3];
        for (k, f) in factors.iter().enumerate() {
            let r = passive_run(fmus, case, ARRANGEMENTS[0], a_cal * f, &[], scale)?;
            v[k] = match pick {
                0 => (r.max_joint_deg[0][1] + r.max_joint_deg[1][1]) / 2.0,
                1 => r.max_joint_deg[0][0],
                _ => r.max_joint_deg[0][2],
            };
        }
        rows.push(v);
    }
    sensitivity.push((
        "P open-loop joint pitch (mean of the two joints' largest), the calibration's own quantity",
        "deg",
        rows[0],
    ));
    sensitivity.push(("PR T-Craft joint roll, largest", "deg", rows[1]));
    sensitivity.push(("PRY T-Craft joint yaw, largest", "deg", rows[2]));
    let items: Vec<((f64, f64), bool)> =
        ES_STARTS.iter().flat_map(|&p| [(p, false), (p, true)]).collect();
    let ends: Vec<(f64, f64, f64)> =
        par_map(&items, "ES from 8 starts", |&(from, paper)| -> Result<(f64, f64, f64)> {
            let r = es_run_from(
                fmus,
                a_cal,
                if paper { ES_PAPER_LOOP } else { ES_DITHERED },
                scale,
                from,
            )?;
            Ok((r.final_r, r.final_b_deg, r.amp_final_deg))
        })
        .into_iter()
        .collect::<Result<_>>()?;
    let es_starts =
        ES_STARTS.iter().enumerate().map(|(i, &p)| (p, [ends[2 * i], ends[2 * i + 1]])).collect();
    // The Sea Base roll of the PR case against its roll spring: the ramp spinning about
    // its own axis meets the wave frequency on the way.
    let ks = [1e3, 3e3, 1e4, 1.5e4, 2e4, 3e4, 1e5, 1e6];
    let sb_roll_k = par_map(&ks, "PR Sea Base roll spring sweep", |&k| -> Result<(f64, f64)> {
        let r =
            passive_run(fmus, CASES[1], ARRANGEMENTS[0], a_cal, &[("joint.sb.roll.k", k)], scale)?;
        Ok((k, r.max_joint_deg[1][0]))
    })
    .into_iter()
    .collect::<Result<_>>()?;
    // What holds the seakeeping model's 45° ramp pitch: viscous pitch damping on one
    // vessel alone, the rest held (the Sea Base's radiation pitch resonance sits at
    // 0.70 rad/s, on the wave).
    let items: Vec<(&'static str, f64)> = [("none", 0.0)]
        .into_iter()
        .chain([0.05, 0.1, 0.2].into_iter().flat_map(|z| [("seabase", z), ("tcraft", z)]))
        .collect();
    let stop = scale.secs(600.0, 100.0);
    let bem_damping = par_map(
        &items,
        "seakeeping 45 deg state, damping one vessel",
        |&(who, z)| -> Result<(&'static str, f64, f64)> {
            let var = format!("{who}.viscous.zetaPitch");
            let mut extra: Vec<(&str, f64)> = vec![];
            if who != "none" {
                extra.push((var.as_str(), z));
            }
            // The amplitude rises from 0.5 m to 0.9 m over the first third (a start from rest
            // at 0.9 m throws the ramp over), then holds.
            let input = InputTable {
                names: vec!["wave.amplitude".into()],
                time: vec![0.0, stop / 3.0, stop],
                columns: vec![vec![0.5, 0.9, 0.9]],
            };
            let opts = plant_opts(0.5, &extra).input(input).stop_at(stop);
            let r = regimes_run(fmus, "P seakeeping", opts);
            // A fold-over is an outcome of the run, shown as such (NaN).
            let s = match r {
                Ok(s) if s.stopped.is_none() => s,
                _ => return Ok((who, z, f64::NAN)),
            };
            let w = s.window(2.0 * stop / 3.0, stop);
            Ok((who, z, half_range(&s.col("plant.ramp.pitch")?[w]) * DEG))
        },
    )
    .into_iter()
    .collect::<Result<_>>()?;
    Ok(RegimesStudy {
        sweeps,
        pr_roll,
        sweep_long,
        cross_turned,
        tilt_alone,
        pr_roll_linear,
        pr_roll_small,
        sensitivity,
        calibrated: a_cal,
        es_starts,
        sb_roll_k,
        bem_damping,
        loads_at_rest,
        roll_frequency,
    })
}

/// The PR T-Craft joint roll per metre over [`roll_scan_omegas`] at two amplitudes, each
/// run from rest for `span`, measured over its second half.
fn roll_frequency(fmus: &Fmus, amplitudes: [f64; 3], span: f64) -> Result<RollFrequency> {
    let omegas = roll_scan_omegas();
    let items: Vec<(f64, f64)> = omegas.iter().flat_map(|&w| amplitudes.map(|a| (w, a))).collect();
    let vals = par_map(&items, "PR roll against the wave frequency", |&(w, a)| -> Result<f64> {
        let s = regimes_run(fmus, "PR", plant_opts(a, &[("wave.frequency", w)]).stop_at(span))?;
        if s.stopped.is_some() {
            return Ok(f64::NAN);
        }
        let win = s.window(span / 2.0, span);
        Ok(half_range(&s.col("plant.joint.tc.roll")?[win]) * DEG / a)
    })
    .into_iter()
    .collect::<Result<Vec<f64>>>()?;
    let linear = crate::frequency::pr_roll_response(None)?;
    let points = omegas
        .iter()
        .enumerate()
        .map(|(i, &w)| (w, [vals[3 * i], vals[3 * i + 1], vals[3 * i + 2]], at(&linear, w)))
        .collect();
    Ok(RollFrequency { amplitudes, points, span })
}

/// The two runs that locate the PR large roll's nonlinearity: the sweep with the loads at
/// rest, and the roll's resonance against frequency at a small and the calibrated sea.
fn mechanism_text(r: &RegimesStudy, model: &Continuation) -> String {
    let c = &r.loads_at_rest;
    let pairs: Vec<(f64, f64, f64)> =
        model.up.iter().zip(&c.up).map(|(m, x)| (m.0, m.1, x.1)).collect();
    let diff = |p: &(f64, f64, f64)| (p.2 - p.1).abs() / p.1.abs().max(1e-9);
    let worst = pairs.iter().copied().max_by(|p, q| diff(p).total_cmp(&diff(q)));
    let window = |v: &[(f64, f64)]| {
        v.iter().fold((0.0, 0.0), |m: (f64, f64), p| if p.1 > m.1 { *p } else { m })
    };
    let (wm, wr) = (window(&model.up), window(&c.up));
    let first_up = |x: &Continuation| {
        x.found.jumps.iter().find(|j| j.sweep == "up").map(|j| (j.from_level, j.to_level))
    };
    let (jm, jr) = (first_up(model), first_up(c));
    let same_jump = jm.is_some() && jm == jr;
    let same_peak = (wr.1 - wm.1).abs() <= 0.1 * wm.1;
    let mut t = format!(
        "\n### Where the PR large roll's nonlinearity is\n\nThe wave loads on each hull depend on its horizontal position (the \
         phase of the sea there) and its yaw (the relative heading): a nonlinearity of the loads. `hydro.wavePose = 2` evaluates them at \
         each hull's rest pose, as the linear model does, and leaves everything else. The PR sweep run so (`regimes/pr_loads_at_rest`): \
         the first jump up is {}, against {} with the model's loads; the largest half range on the sweep up is {:.2} deg at a = {:.3} m, \
         against {:.2} deg at {:.3} m. {}{}\n\n| a [m] | sweep up, model | sweep up, loads at rest |\n|---|---|---|\n",
        jr.map_or("none".into(), |j| format!("from {:.3} to {:.3} m", j.0, j.1)),
        jm.map_or("none".into(), |j| format!("from {:.3} to {:.3} m", j.0, j.1)),
        wr.1,
        wr.0,
        wm.1,
        wm.0,
        if same_jump && same_peak {
            "The window opens at the same level and peaks within 10 % of the same roll without the loads' dependence on the motion, so \
             that dependence does not make it: the nonlinearity that does is in the mechanics (the bodies' large rotations, with the \
             restoring and loads they turn, and the joints' geometry). "
        } else {
            "Without the loads' dependence on the motion the window moves or changes height, so that dependence takes part in it. "
        },
        worst.map_or(String::new(), |w| format!("Level by level the sweeps differ by at most {:.0} % (at a = {:.3} m).", 100.0 * diff(&w), w.0)),
    );
    for (a, m, x) in &pairs {
        t.push_str(&format!("| {a:.3} | {m:.2} | {x:.2} |\n"));
    }
    t.push_str("\n![PR sweep with the loads at rest](regime_pr_loads_at_rest.png)\n");
    let f = &r.roll_frequency;
    let wr = f.resonance();
    let at_wave =
        |k: usize| f.points.iter().find(|p| p.0 == OMEGA).map_or(f64::NAN, |p| p.1[k] / p.2);
    let sides: Vec<(f64, f64)> = (0..3).map(|k| f.sides(k)).collect();
    let per: Vec<String> = (0..3)
        .map(|k| {
            format!(
                "a = {:.3} m: {:.2} below, {:.2} above, {:.2} at the wave",
                f.amplitudes[k],
                sides[k].0,
                sides[k].1,
                at_wave(k)
            )
        })
        .collect();
    let softens = sides[0].0 < 1.2 && sides[1].0 > 1.5 && sides[1].1 < 1.0;
    t.push_str(&format!(
        "\nThe roll against the wave frequency (separate runs from rest, {:.0} s each, the second half measured; `regimes/pr_roll_frequency`). \
         The linear model's resonance nearest the wave is at {wr:.2} rad/s. The mean of the roll over the linear roll on the side below it \
         (within 0.1 rad/s) and on the side above, and at the wave: {}.{}\n\n| ω [rad/s] | linear [deg/m] | a = {:.2} m | a = {:.3} m | \
         a = {:.2} m |\n|---|---|---|---|---|\n",
        f.span,
        per.join("; "),
        if softens {
            format!(
                " The small sea is the linear response on both sides. At the calibrated sea the roll is amplified below the resonance and \
                 reduced above it: the resonance leans to lower frequencies with amplitude (it softens) and so reaches the wave below it, \
                 where the roll is {:.1} times the linear one. A resonance that bends onto the forcing frequency is what makes a jump up on a \
                 slow amplitude sweep and two coexisting states at its foot. At a = {:.2} m the amplification below the resonance is \
                 smaller ({:.2}); why it falls back there these runs do not show. Which of the bodies' rotation terms and the joints' \
                 geometry softens the resonance the plant offers no switch to separate.",
                at_wave(1),
                f.amplitudes[2],
                sides[2].0
            )
        } else {
            " The roll is not amplified below the resonance and reduced above it: no softening shows in these runs.".to_string()
        },
        f.amplitudes[0],
        f.amplitudes[1],
        f.amplitudes[2]
    ));
    for (w, v, l) in &f.points {
        let cell = |x: f64| if x.is_finite() { format!("{x:.2}") } else { "stopped".into() };
        t.push_str(&format!(
            "| {w:.3} | {l:.2} | {} | {} | {} |\n",
            cell(v[0]),
            cell(v[1]),
            cell(v[2])
        ));
    }
    t.push_str("\n![PR roll against the wave frequency](pr_roll_frequency.png)\n");
    t
}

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

/// Which branch of a sweep holds the value nearest `x` at level `a` (for the report's rows).
pub fn branch_at(c: &Continuation, a: f64) -> String {
    let near = |pts: &[(f64, f64)]| {
        pts.iter().min_by(|p, q| (p.0 - a).abs().total_cmp(&(q.0 - a).abs())).copied()
    };
    match (near(&c.up), near(&c.down)) {
        (Some(u), Some(d)) if (u.1 - d.1).abs() > JUMP * u.1.abs().max(d.1.abs()) => {
            format!("two states coexist near a = {:.3} m: {:.1} deg (sweep up) and {:.1} deg (sweep down)", u.0, u.1, d.1)
        }
        (Some(u), _) => format!("one state near a = {:.3} m: {:.1} deg", u.0, u.1),
        _ => String::new(),
    }
}

/// The PR sweep against linear theory: the small-amplitude runs and the sweep's half range
/// over the linear model's amplitude at each level.
fn linear_text(r: &RegimesStudy, c: &Continuation) -> String {
    let [soft, stiff] = &r.pr_roll_linear;
    let h = at(soft, OMEGA);
    let fmt = |p: &[(f64, f64)]| {
        p.iter()
            .map(|x| format!("{:.2} rad/s ({:.2} deg/m)", x.0, x.1))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (ps, pk) = (crate::frequency::peaks(soft), crate::frequency::peaks(stiff));
    let same = ps.len() == pk.len() && ps.iter().zip(&pk).all(|(a, b)| (a.0 - b.0).abs() <= 0.015);
    let over: Vec<(f64, f64)> = r.pr_roll_small.iter().map(|(a, v)| (*a, v / (h * a))).collect();
    let small: Vec<String> = over.iter().map(|(a, x)| format!("{a:.2} m: {x:.3}")).collect();
    let ratios: Vec<String> =
        c.up.iter().map(|(a, v)| format!("{a:.3} m: {:.1}", v / (h * a))).collect();
    let agrees = over.first().is_some_and(|x| (x.1 - 1.0).abs() <= 0.02);
    let departs = over.last().is_some_and(|x| x.1 > 1.1);
    let mut t = format!(
        "Linear theory (the plant's frequency-domain model about rest, the same plant: `regimes/pr_roll_linear`) gives the T-Craft \
         joint roll {h:.2} deg per metre of wave amplitude at ω = {OMEGA} rad/s, with peaks at {}. With a T-Craft roll spring of \
         {STIFF_TC_ROLL:e} N m/rad the peaks are at {}: {}.\n\n",
        fmt(&ps),
        fmt(&pk),
        if same {
            "they do not move with the spring, so none of them is the joint's own roll mode (which the spring would stiffen); what \
             sets them (the hulls' roll forcing or their own modes) these runs do not separate"
        } else {
            "they move with the spring, so at least one is the joint's own roll mode"
        },
    );
    t.push_str(&format!(
        "The T-Craft joint roll's amplitude over the second half of a run, over the linear amplitude: {} (`regimes/pr_roll_small`). \
         {}{}\n\nThe sweep up's half range over the linear amplitude, level by level: {}. Near 1 the roll is the linear forced response; \
         inside the window it is a state linear theory does not have.\n\n",
        small.join(", "),
        if agrees {
            "At the smallest amplitude the time domain is the linear model (within 2 %)"
        } else {
            "The time domain and the linear model differ even at the smallest amplitude"
        },
        if departs { "; the roll departs from linear theory as the sea grows." } else { "." },
        ratios.join(", ")
    ));
    t
}

/// The head-sea runs that keep the tilt alone, and what they say.
fn tilt_text(r: &RegimesStudy) -> String {
    let mut t = format!(
        "\n### The PR roll with the tilt alone\n\nPR in head seas with the heading seeded at {TILT_SEED_RAD:e} rad, everything else as the \
         long runs above: the sea then forces no joint roll or yaw (to first order in the seed), while the joint still pitches (the \
         table's third column), so the roll axis tilts with the hinge pitch every cycle as in the oblique sea. The roll can leave the seed's level only \
         through that coupling: if the tilting axis pumped the roll (a parametric resonance of the roll-yaw mode), the roll would grow \
         from the seed. The largest T-Craft joint roll over the first and the last third of each run (`regimes/pr_tilt_alone`):\n\n\
         | a [m] | run [s] | T-Craft joint pitch, half range [deg] | roll, first third [deg] | roll, last third [deg] | last / first |\n\
         |---|---|---|---|---|---|\n"
    );
    for x in &r.tilt_alone {
        match &x.stopped {
            Some(why) => t.push_str(&format!(
                "| {:.3} | {:.0} | — | — | — | stopped: {why} |\n",
                x.amplitude, x.span
            )),
            None => t.push_str(&format!(
                "| {:.3} | {:.0} | {:.2} | {:.2e} | {:.2e} | {:.2} |\n",
                x.amplitude,
                x.span,
                x.pitch_deg,
                x.early_deg,
                x.late_deg,
                x.growth()
            )),
        }
    }
    let grown: Vec<String> = r
        .tilt_alone
        .iter()
        .filter(|x| x.stopped.is_none() && x.growth() > 10.0)
        .map(|x| format!("{:.3}", x.amplitude))
        .collect();
    let ran = r.tilt_alone.iter().filter(|x| x.stopped.is_none()).count();
    t.push_str(&if grown.is_empty() && ran == r.tilt_alone.len() {
        format!(
            "\nThe roll stays at the seed's level at every amplitude (it grows less than tenfold over each run) while the joint \
             pitches: the tilting roll axis alone does not excite the roll within these runs. The large-roll state at 45 deg therefore needs \
             the oblique sea's direct roll forcing; the tilt can at most shape that forced response, which these runs cannot separate \
             from the rest of the joint's geometry. The suspect as stated, the tilt sweeping the roll-yaw mode across ω, is not a \
             self-excited mechanism in this model ({ran} runs).\n"
        )
    } else {
        format!(
            "\nThe roll grows out of the seed at a = {} m ({} of {} runs ran to the end): there the pitch pumps the roll through the \
             tilting axis, with no roll forcing from the sea.\n",
            if grown.is_empty() { "none".to_string() } else { grown.join(", ") },
            ran,
            r.tilt_alone.len()
        )
    });
    t
}

pub fn text(r: &RegimesStudy) -> String {
    let mut t = String::from("## Regimes of the nonlinear headlines\n\n");
    t.push_str(
        "Each sweep ramps the wave amplitude up level by level and back down in one run, so each level starts from the state the last one \
         left; the value is the half range over the second half of each hold. A change of more than 30 % between neighbouring levels is a \
         jump; up and down values more than 30 % apart at one level are two coexisting states (`cosim_study::regimes`).\n\n",
    );
    for (k, c) in r.sweeps.iter().enumerate() {
        t.push_str(&format!("### {}\n\n", c.what));
        t.push_str("| a [m] | sweep up | sweep down |\n|---|---|---|\n");
        for (u, d) in c.up.iter().zip(c.down.iter().rev()) {
            t.push_str(&format!("| {:.3} | {:.2} | {:.2} |\n", u.0, u.1, d.1));
        }
        let jumps: Vec<String> = c
            .found
            .jumps
            .iter()
            .map(|j| {
                format!(
                    "{} {:.3} → {:.3} m: {:.1} → {:.1} deg",
                    j.sweep, j.from_level, j.to_level, j.from_value, j.to_value
                )
            })
            .collect();
        if let Some(l) = r.sweep_long.get(k) {
            t.push_str(&format!(
                "\nA long run at the calibrated a ({:.0} s, two runs 1e-9 rad apart in heading): e-folding {}; half ranges of six windows \
                    after 200 s \
                 spread by {:.2} of their mean, so {}.\n",
                l.span,
                l.efold_s.map_or("none (the runs do not part)".into(), |x| format!("{x:.1} s")),
                l.windows.spread,
                if l.windows.transient { "a transient or not stationary" } else { "stationary over the run" }
            ));
        }
        t.push_str(&format!(
            "\n{} branches; jumps: {}; coexisting states at {} level(s). At the calibrated a = {:.3} m: {}.\n\n![{}](regime_{}.png)\n\n",
            c.found.branches.len(),
            if jumps.is_empty() { "none".to_string() } else { jumps.join("; ") },
            c.found.coexisting.len(),
            r.calibrated,
            branch_at(c, r.calibrated),
            c.name,
            c.name
        ));
        if c.name == "pr_tc_joint_roll" {
            t.push_str(&linear_text(r, c));
            t.push_str(&mechanism_text(r, c));
        }
    }
    t.push_str("### The PR T-Craft joint roll over a long run\n\n");
    t.push_str(
        "Two runs 1e-9 rad apart in heading: the e-folding time of their separation (finite-time Lyapunov estimate; none: they do \
        not part); the half range in six equal windows after 200 s and their spread (over 20 %: a transient or not stationary); the \
        roll's power by band of the wave frequency ω = 0.714 rad/s.\n\n",
    );
    t.push_str(
        "| a [m] | run [s] | e-folding [s] | window half ranges [deg] | spread | transient | power below 0.3ω / ω/2 / ω / 2ω / \
        above |\n|---|---|---|---|---|---|---|\n",
    );
    for c in &r.pr_roll {
        let hr: Vec<String> =
            c.windows.half_ranges.iter().map(|x| format!("{:.1}", x * DEG)).collect();
        let b: Vec<String> = c.bands.iter().map(|x| format!("{:.0} %", 100.0 * x)).collect();
        t.push_str(&format!(
            "| {:.3} | {:.0} | {} | {} | {:.2} | {} | {} |\n",
            c.amplitude,
            c.span,
            c.efold_s.map_or("none".into(), |x| format!("{x:.1}")),
            hr.join(", "),
            c.windows.spread,
            if c.windows.transient { "yes" } else { "no" },
            b.join(" / ")
        ));
    }
    t.push_str(
        "\n### The PR roll with the joints' cross turned\n\nThe suspect for the large-roll window is the tilt of the universal joint's \
         roll axis with the hinge pitch (the roll axis is the ramp's own x axis, so it tilts by the joint pitch every wave cycle). These runs \
         hold it level: `joint.rollAxis = 2` turns the cross of both Hooke joints, the roll pin fixed in the vessel (its x axis) and the pitch \
         pin in the ramp, with everything else as the long runs above (PR, R = 5 m, 45 deg, the minimum springs). The two joints agree \
         at the level state (each locks the relative yaw rate there) and differ at second order: with the cross turned a joint yaw of the \
         order of roll × pitch appears (the last column). `regimes/pr_cross_turned`.\n\n| a [m] | T-Craft joint roll, half range over the \
         second half | largest T-Craft joint yaw |\n|---|---|---|\n",
    );
    for (a, c) in &r.cross_turned {
        match c {
            CrossTurned::Bounded { roll_deg, yaw_deg } => {
                t.push_str(&format!("| {a:.3} | {roll_deg:.2} deg | {yaw_deg:.2} deg |\n"))
            }
            CrossTurned::FoldedAt(at) => {
                t.push_str(&format!("| {a:.3} | the ramp folds over at t = {at:.1} s | — |\n"))
            }
        }
    }
    let folds: Vec<f64> = r
        .cross_turned
        .iter()
        .filter(|(_, c)| matches!(c, CrossTurned::FoldedAt(_)))
        .map(|(a, _)| *a)
        .collect();
    t.push_str(&if folds.is_empty() {
        "\nWith the roll axis held level the roll stays bounded at every amplitude run.\n".to_string()
    } else {
        format!(
            "\nHolding the roll axis level does not remove the large roll: the ramp folds over at a = {} m (compare the PR sweep \
             above, with the tilting axis, at the same amplitudes). The run does not support the suspect: without the tilt the roll is larger, \
             not smaller. Nor does it isolate the tilt, since turning the cross also lets that yaw through; the runs below keep the tilt \
             alone.\n",
            folds.iter().map(|a| format!("{a:.3}")).collect::<Vec<_>>().join(", ")
        )
    });
    t.push_str(&tilt_text(r));
    t.push_str(&format!(
        "\n### The calibration's sensitivity\n\nThe headlines at 0.9, 1.0 and 1.1 times the calibrated a = {:.3} m (600 s runs, after 200 \
            s):\n\n| headline | 0.9 a | a | 1.1 a |\n|---|---|---|---|\n",
        r.calibrated
    ));
    for (name, unit, v) in &r.sensitivity {
        t.push_str(&format!(
            "| {name} | {:.2} {unit} | {:.2} {unit} | {:.2} {unit} |\n",
            v[0], v[1], v[2]
        ));
    }
    t.push_str(
        "\n### Both ES loops from eight starts\n\nThe dithered loop and the paper's loop (mode 2) from starts over the cost map, each run as the \
         ES study's, the end the mean over the last 1000 s (`es/starts`):\n\n| start R, heading | dithered: R, heading, ramp pitch | \
         paper's loop: R, heading, ramp pitch |\n|---|---|---|\n",
    );
    for ((r0, b0), [d, p]) in &r.es_starts {
        t.push_str(&format!(
            "| {r0:.0} m, {b0:.0} deg | {:.2} m, {:.1} deg, {:.2} deg | {:.2} m, {:.1} deg, {:.2} deg |\n",
            d.0, d.1, d.2, p.0, p.1, p.2
        ));
    }
    t.push_str(
        "\n### The PR Sea Base roll against its roll spring\n\nPR, the Sea Base joint's roll spring swept, the rest held \
        (`regimes/sb_roll_k`):\n\n| k [N m/rad] | largest Sea Base joint roll [deg] |\n|---|---|\n",
    );
    for (k, v) in &r.sb_roll_k {
        t.push_str(&format!("| {k:.1e} | {v:.2} |\n"));
    }
    t.push_str(
        "\n### What holds the seakeeping model's 45° ramp pitch\n\nP with `hydro.model = 2` at a = 0.9 m, where the sweep finds only the upper \
         state (the amplitude raised from 0.5 m over the first 200 s, then held); viscous pitch damping (`*.viscous.zetaPitch`) on one vessel \
         alone, the rest held; the ramp pitch's half range over the last 200 s of 600 s (`regimes/bem_damping`):\n\n| damped vessel | ζ | \
         ramp pitch [deg] |\n|---|---|---|\n",
    );
    for (who, z, v) in &r.bem_damping {
        let v = if v.is_finite() { format!("{v:.1}") } else { "the ramp folds over".into() };
        t.push_str(&format!("| {who} | {z:.2} | {v} |\n"));
    }
    t.push('\n');
    t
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
