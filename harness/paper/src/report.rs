//! The checks, the comparison with the paper (docs/model.md §8), `summary.json` and
//! `report.md` of the paper's studies.

use super::studies::{
    AbsorberEs, DiagRow, EsResult, FinsResult, PassiveRow, SeaChoice, CALIBRATION_TARGET_DEG, DEG,
    PENALTY, REGULAR_FIN_AMPLITUDE, SAELID_HS, TORQUE_REFERENCE, UNITY_POWER_HS,
};
use super::Scale;
use anyhow::Result;
use serde_json::json;
use std::fmt::Write as _;
use std::path::Path;

/// "matches" within this relative difference (issue: 25 %).
const MATCH_TOL: f64 = 0.25;

/// Everything the studies produced.
pub struct Studies {
    pub sea: SeaChoice,
    pub es: EsResult,
    pub es_half_hs: EsResult,
    pub passive: Vec<PassiveRow>,
    pub passive_half_hs: Vec<PassiveRow>,
    pub diagnosis: Vec<DiagRow>,
    pub fins: FinsResult,
    pub absorber: AbsorberEs,
    pub hydro: super::hydro::HydroStudy,
    pub frequency: super::frequency::FrequencyStudy,
    pub regimes: super::regimes::RegimesStudy,
    /// The 3-D replays of the runs the report discusses.
    pub replays: Vec<super::replays::ReplayRun>,
    pub times: Vec<(&'static str, f64)>,
}

impl Studies {
    fn row<'a>(rows: &'a [PassiveRow], case: &str, arr: &str) -> Option<&'a PassiveRow> {
        rows.iter().find(|r| r.case == case && r.absorbers == arr)
    }
    fn p(&self, case: &str, arr: &str) -> Option<&PassiveRow> {
        Self::row(&self.passive, case, arr)
    }
    fn h(&self, case: &str, arr: &str) -> Option<&PassiveRow> {
        Self::row(&self.passive_half_hs, case, arr)
    }
    fn diag(&self, case: &str) -> impl Iterator<Item = &DiagRow> {
        let c = case.to_string();
        self.diagnosis.iter().filter(move |d| d.case == c)
    }
}

pub fn checks(s: &Studies) -> Vec<(String, bool)> {
    let f = &s.fins;
    // The paper's claim is made in its own sea, the white-noise realisation; the LQR's wave
    // reading is exact in regular waves at ω₀. The spectrum's cut is reported, with why.
    let cut_max = 1.0 - f.white_noise[3] / f.white_noise[2];
    let cut_sigma = 1.0 - f.white_noise[1] / f.white_noise[0];
    let at_w0 = f
        .regular
        .iter()
        .find(|r| (r.0 - 0.714).abs() < 1e-9)
        .map(|r| 1.0 - r.2 / r.1)
        .unwrap_or(f64::NAN);
    let es = &s.es;
    let d = &es.dithered;
    let spectra: Vec<&super::frequency::Row> =
        s.frequency.rows.iter().filter(|r| r.sea != "Saelid white noise").collect();
    let passing = spectra.iter().filter(|r| r.c.failures().is_empty()).count();
    // The PR roll at the smallest amplitude against linear theory (the regimes' reference).
    let h = super::regimes::at(&s.regimes.pr_roll_linear[0], super::regimes::OMEGA);
    let small = s.regimes.pr_roll_small.first().map_or(f64::NAN, |(a, v)| v / (h * a));
    let mut c = vec![
        (
            format!(
                "the PR T-Craft joint roll at a = {:.2} m is the linear model's within 2 % (time / linear {small:.3})",
                s.regimes.pr_roll_small.first().map_or(f64::NAN, |x| x.0)
            ),
            (small - 1.0).abs() <= 0.02,
        ),
        (
            format!(
                "in small seas the time domain is the frequency domain (σ within 10 %, elevation per band within 5 %): {passing} of {} \
                    runs (PRY, 45°, \
                 JONSWAP and the Saelid spectrum, both hydrodynamic models)",
                spectra.len()
            ),
            passing == spectra.len(),
        ),
        (
            format!(
                "the calibrated amplitude {:.3} m gives an open-loop joint pitch of {:.2} deg (target {CALIBRATION_TARGET_DEG} deg, within 0.1 deg)",
                s.sea.calibrated, s.sea.achieved_deg
            ),
            (s.sea.achieved_deg - CALIBRATION_TARGET_DEG).abs() <= 0.1,
        ),
        (
            format!(
                "in the paper's white-noise sea, fins cut the seed-mean max |attach.dz| by {:.0} % over {} seeds (>= 70 \
                %)",
                100.0 * cut_max,
                f.seeds.len()
            ),
            cut_max >= 0.70,
        ),
        (format!("in the paper's white-noise sea, fins cut sigma of attach.dz by {:.0} % (>= 70 %)", 100.0 * cut_sigma), cut_sigma >= 0.70),
        (format!("in regular head waves at w0, fins cut sigma of attach.dz by {:.0} % (>= 70 %)", 100.0 * at_w0), at_w0 >= 0.70),
        (format!("peak fin torque {:.1} MN m over all seeds (<= 60 MN m)", f.peak_torque / 1e6), f.peak_torque <= 60e6 * (1.0 + 1e-9)),
        (
            format!(
                "dithered ES settles at R = {:.2} m, {:.0} mm from the cost map's interior minimum {:.2} m (<= 0.3 m)",
                d.final_r,
                1000.0 * (d.final_r - es.min.0).abs(),
                es.min.0
            ),
            (d.final_r - es.min.0).abs() <= 0.3,
        ),
        (
            format!(
                "dithered ES settles at heading {:.1} deg, {:.1} deg from the cost map's interior minimum {:.1} deg (<= 2 deg)",
                d.final_b_deg,
                (d.final_b_deg - es.min.1).abs(),
                es.min.1
            ),
            (d.final_b_deg - es.min.1).abs() <= 2.0,
        ),
        (
            format!(
                "ramp-pitch amplitude falls {:.1}x, {:.1} -> {:.1} deg (>= 2.5x)",
                es.amp_initial_deg / d.amp_final_deg,
                es.amp_initial_deg,
                d.amp_final_deg
            ),
            es.amp_initial_deg / d.amp_final_deg >= 2.5,
        ),
    ];
    if let Some(p) = &es.paper_loop {
        c.push((
            format!(
                "the paper's loop (mode 2) settles at R = {:.2} m, {:.2} m from the interior minimum (<= 0.5 m)",
                p.final_r,
                (p.final_r - es.min.0).abs()
            ),
            (p.final_r - es.min.0).abs() <= 0.5,
        ));
        c.push((
            format!(
                "the paper's loop (mode 2) settles at heading {:.1} deg, {:.1} deg from the interior minimum (<= 3 deg)",
                p.final_b_deg,
                (p.final_b_deg - es.min.1).abs()
            ),
            (p.final_b_deg - es.min.1).abs() <= 3.0,
        ));
    }
    let a = &s.absorber;
    c.push((
        format!(
            "absorber ES ends at a cost of {:.4} deg, {:+.1} % from the grid's best {:.4} deg (<= 10 %)",
            a.final_cost * DEG,
            100.0 * (a.final_cost / a.grid_best.2 - 1.0),
            a.grid_best.2 * DEG
        ),
        a.final_cost <= 1.1 * a.grid_best.2,
    ));
    c
}

/// One row of the comparison with the paper.
struct Cmp {
    quantity: String,
    paper: String,
    paper_value: f64,
    model: f64,
    unit: &'static str,
    verdict: String,
    cause: String,
}

/// "matches" within the quantity's tolerance: a heading within [`HEADING_TOL`] degrees, a
/// ramp length (the ES and cost-map rows) within [`LENGTH_TOL`] m, anything else within
/// [`MATCH_TOL`] of the paper's value.
fn verdict(quantity: &str, unit: &str, model: f64, paper: f64) -> &'static str {
    let ok = if unit == "deg" && quantity.contains("heading") {
        (model - paper).abs() <= HEADING_TOL
    } else if unit == "m" && quantity.contains("ramp length") {
        (model - paper).abs() <= LENGTH_TOL
    } else {
        paper != 0.0 && (model / paper - 1.0).abs() <= MATCH_TOL
    };
    if ok {
        "matches"
    } else {
        "differs"
    }
}

/// Tolerances of the verdicts that are not relative: a heading's, in degrees, and a ramp
/// length's, in metres.
const HEADING_TOL: f64 = 3.0;
const LENGTH_TOL: f64 = 0.5;

/// The interior minimum of an ES cost map recomputed with another penalty base (the
/// amplitude map is the cost over P^R).
fn minimum_with_penalty(es: &EsResult, penalty: f64) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64, f64)> = None;
    let z: Vec<Vec<f64>> = es
        .cost
        .iter()
        .zip(&es.grid_r)
        .map(|(row, r)| row.iter().map(|c| c / PENALTY.powf(*r) * penalty.powf(*r)).collect())
        .collect();
    for i in 1..z.len().saturating_sub(1) {
        for j in 1..z[i].len().saturating_sub(1) {
            let c = z[i][j];
            let lowest = (0..3).all(|a| (0..3).all(|b| !(z[i + a - 1][j + b - 1] < c)));
            if lowest && c.is_finite() && best.is_none_or(|b| c < b.2) {
                best = Some((es.grid_r[i], es.grid_b[j], c));
            }
        }
    }
    best.map(|b| (b.0, b.1))
}

/// A cause for an open-loop quantity of a joint case, from the runs that vary one suspect
/// at a time: those that bring the model within 25 % of the paper (or the closest), with a
/// link to the diagnosis section's table of every run. Head seas remove the roll and yaw excitation and locking the pitch
/// hinge removes the joint pitch itself: they are shown, but not offered as causes of
/// those quantities.
fn open_loop_cause(
    s: &Studies,
    case: &str,
    paper: f64,
    axis: usize,
    q: &dyn Fn(&PassiveRow) -> f64,
) -> String {
    let mut within = Vec::new();
    let mut closest: Option<(&str, f64)> = None;
    for d in s.diag(case) {
        let v = q(&d.row);
        let suspect = !d.id.ends_with("head-seas")
            && !d.id.ends_with("-perturbed")
            && (axis != 1 || !d.id.ends_with("tc-pitch-locked"));
        if !suspect {
            continue;
        }
        if verdict("joint angle", "deg", v, paper) == "matches" {
            within.push(format!("`{}`", d.id));
        }
        if closest.is_none_or(|(_, c)| (v / paper).ln().abs() < (c / paper).ln().abs()) {
            closest = Some((&d.id, v));
        }
    }
    let found = if !within.is_empty() {
        format!("within 25 % of the paper in {}", within.join(", "))
    } else if let Some((id, v)) = closest {
        format!("no single suspect brings it within 25 %; the closest is `{id}` ({v:.2})")
    } else {
        "no run varies a suspect".to_string()
    };
    format!("{found}; every run in [the diagnosis](#what-makes-the-pr-roll-and-the-pry-yaw-large) (`diag/{case}/*`)")
}

fn comparison(s: &Studies) -> Vec<Cmp> {
    let mut rows = Vec::new();
    let mut push = |quantity: String,
                    paper: String,
                    paper_value: f64,
                    model: f64,
                    unit: &'static str,
                    verdict_override: Option<String>,
                    cause: String| {
        let v = verdict_override
            .unwrap_or_else(|| verdict(&quantity, unit, model, paper_value).to_string());
        // A matching row keeps only its regime: which state of a nonlinear response it is.
        let cause = match cause.find("regime (") {
            _ if v != "matches" || cause.starts_with("calibrated") => cause,
            Some(k) => cause[k..].to_string(),
            None => String::new(),
        };
        rows.push(Cmp { quantity, paper, paper_value, model, unit, verdict: v, cause });
    };
    let a = s.sea.calibrated;
    // Passive, open loop.
    for (case, e, end) in [
        ("P", 0, "TC"),
        ("P", 1, "SB"),
        ("PR", 0, "TC"),
        ("PR", 1, "SB"),
        ("PRY", 0, "TC"),
        ("PRY", 1, "SB"),
    ] {
        let Some(r) = s.p(case, "none") else { continue };
        let m = r.max_joint_deg[e][1];
        let (ov, cause) = if case == "P" {
            (
                Some("calibrated".to_string()),
                format!("calibrated: the amplitude a = {a:.3} m makes the mean of the two P joints' largest pitch 10 deg (`calibration`)"),
            )
        } else {
            (None, open_loop_cause(s, case, 10.0, 1, &|r| r.max_joint_deg[e][1]))
        };
        push(
            format!("open-loop joint pitch, {case}, {end}"),
            "about ±10 deg".into(),
            10.0,
            m,
            "deg",
            ov,
            cause,
        );
    }
    for (case, axis, e, end, paper) in [
        ("PR", 0, 0, "TC", 0.34),
        ("PR", 0, 1, "SB", 0.89),
        ("PRY", 0, 0, "TC", 2.93),
        ("PRY", 0, 1, "SB", 2.76),
        ("PRY", 2, 0, "TC", 1.14),
        ("PRY", 2, 1, "SB", 1.09),
    ] {
        let Some(r) = s.p(case, "none") else { continue };
        let name = ["roll", "pitch", "yaw"][axis];
        let mut cause = open_loop_cause(s, case, paper, axis, &|r| r.max_joint_deg[e][axis]);
        if (case, axis, end) == ("PR", 0, "TC") {
            // The PR roll is a state of a nonlinear response: which branch it is on.
            if let Some(c) = s.regimes.sweeps.iter().find(|c| c.name == "pr_tc_joint_roll") {
                cause.push_str(&format!(
                    "; regime (`regimes/pr_tc_joint_roll`, half range; the sweep table shows the window of large roll): {}",
                    super::regimes::branch_at(c, s.sea.calibrated)
                ));
            }
        }
        if (case, axis, end) == ("PR", 0, "SB") {
            // Where the model's and the paper-matching spring sit on the k sweep.
            let ks = &s.regimes.sb_roll_k;
            let at = |k: f64| ks.iter().find(|(x, _)| (x / k - 1.0).abs() < 1e-9).map(|p| p.1);
            if let (Some(peak), Some(v4), Some(v5)) =
                (ks.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1)), at(1e4), at(1e5))
            {
                // The ramp spinning about its own axis on the two roll springs (the T-Craft's 1e2
                // beside the swept one): its natural frequency at the peak.
                let i_x = ship_ramp_ship::ramp::RampParams::default().mass_inertia(5.0).1[0];
                let w_spin = ((peak.0 + 1e2) / i_x).sqrt();
                cause.push_str(&format!(
                    "; the roll-spring sweep (`regimes/sb_roll_k`) peaks at k = {:.1e} N m/rad ({:.1} deg), where the ramp's spin about its own axis \
                     (I = {i_x:.0} kg m2 on both roll springs) has its natural frequency at {w_spin:.3} rad/s, against the wave's 0.714; \
                     k = 1e4 gives \
                     {v4:.2} deg on that resonance's flank and the model's 1e5 gives {v5:.2} deg: matching the paper there would be a \
                     tuning, not a cause",
                    peak.0, peak.1
                ));
            }
        }
        push(
            format!("open-loop joint {name}, {case}, {end}"),
            format!("{paper} deg"),
            paper,
            r.max_joint_deg[e][axis],
            "deg",
            None,
            cause,
        );
    }
    // Mean delta heave.
    let statics = 4.0 * (16.0 - 6.0) / (3.0 * std::f64::consts::PI);
    let papers =
        [("none", [3.89, 4.01, 4.00]), ("tc", [3.03, 3.07, 3.07]), ("sb", [3.02, 3.07, 3.07])];
    for (arr, vals) in papers {
        for (k, case) in ["P", "PR", "PRY"].iter().enumerate() {
            let (Some(r), Some(r0)) = (s.p(case, arr), s.p(case, "none")) else { continue };
            let cause = format!(
                "the mean of tcraft.z - seabase.z is set by statics, 4(r_SB - r_TC)/(3 pi) = {statics:.3} m less the ramp weight's sinkage; spring \
                    torques average zero, so no absorber moves it (`passive/{case}/none` {:.3} m, `passive/{case}/{arr}` {:.3} m)",
                r0.delta_heave_mean, r.delta_heave_mean
            );
            push(
                format!("mean delta heave (CG to CG), {case}, absorber {arr}"),
                format!("{} m", vals[k]),
                vals[k],
                r.delta_heave_mean,
                "m",
                None,
                cause,
            );
        }
    }
    // Absorbers.
    for case in ["P", "PR", "PRY"] {
        for (e, arr, end) in [(0usize, "tc", "TC"), (1, "sb", "SB")] {
            let Some(r) = s.p(case, arr) else { continue };
            let m = r.max_joint_deg[e][1];
            let t = r.peak_torque[e][1];
            let hs = s.h(case, arr).map_or(f64::NAN, |h| h.max_joint_deg[e][1]);
            let cause = format!(
                "the joint angle is the torque the joint carries over K: {:.2} MN m / 5e8 = {:.3} deg (`passive/{case}/{arr}`); the paper's 0.10 deg \
                    needs {:.2} MN m, i.e. a {:.0}x smaller load on the ramp end; at a = Hs/2 it is {hs:.2} deg",
                t / 1e6,
                t / 5e8 * DEG,
                0.10 / DEG * 5e8 / 1e6,
                t / (0.10 / DEG * 5e8)
            );
            push(
                format!("joint pitch with absorber K = 5e8, {case}, {end}"),
                "about ±0.10 deg".into(),
                0.10,
                m,
                "deg",
                None,
                cause,
            );
        }
    }
    for (case, axis, e, end, arr, paper, k) in [
        ("PR", 0, 0, "TC", "tc", 0.21, "1e3"),
        ("PR", 0, 1, "SB", "sb", 0.59, "1e3"),
        ("PRY", 0, 0, "TC", "tc", 0.06, "1e6"),
        ("PRY", 0, 1, "SB", "sb", 0.10, "1e6"),
        ("PRY", 2, 0, "TC", "tc", 0.10, "1e8"),
        ("PRY", 2, 1, "SB", "sb", 0.22, "1e8"),
    ] {
        let Some(r) = s.p(case, arr) else { continue };
        let name = ["roll", "pitch", "yaw"][axis];
        let hs = s.h(case, arr).map_or(f64::NAN, |h| h.max_joint_deg[e][axis]);
        let none = s.p(case, "none").map_or(f64::NAN, |h| h.max_joint_deg[e][axis]);
        let cause = format!(
            "neither sea brings it within 25 % (`passive/{case}/{arr}`: {:.3} deg at a = {a:.3} m, {hs:.3} deg at a = Hs/2); the absorber changes it \
                from {none:.3} deg (`passive/{case}/none`), so the residual follows the open-loop {name} of the same joint, whose cause \
                is in its own row",
            r.max_joint_deg[e][axis]
        );
        push(
            format!("joint {name} with absorber K = {k}, {case}, {end}"),
            format!("about ±{paper} deg"),
            paper,
            r.max_joint_deg[e][axis],
            "deg",
            None,
            cause,
        );
    }
    // Ramp angles smallest with both absorbers.
    let mut smallest_both = 0;
    let mut smallest_sb_pitch = 0;
    for case in ["P", "PR", "PRY"] {
        for ax in 0..3 {
            let vals: Vec<(&str, f64)> = ["none", "tc", "sb", "both"]
                .iter()
                .filter_map(|arr| s.p(case, arr).map(|r| (*arr, r.max_ramp_deg[ax])))
                .collect();
            if let Some(best) = vals.iter().min_by(|x, y| x.1.total_cmp(&y.1)) {
                if best.0 == "both" {
                    smallest_both += 1;
                }
                if best.0 == "sb" && ax == 1 {
                    smallest_sb_pitch += 1;
                }
            }
        }
    }
    push(
        "ramp angles (roll, pitch, yaw x 3 cases) smallest with absorbers on both joints".into(),
        "mostly (of 9)".into(),
        5.0,
        smallest_both as f64,
        "of 9",
        Some(if smallest_both >= 5 { "matches".into() } else { "differs".into() }),
        format!(
            "the ramp pitch is smallest with the Sea Base absorber alone in {smallest_sb_pitch} of 3 cases: the ramp then follows the Sea Base, \
            which barely pitches, while both absorbers tie it to the T-Craft's pitch too (`passive/*/sb` against `passive/*/both`)"
        ),
    );
    if let (Some(n), Some(t)) = (s.p("P", "none"), s.p("P", "tc")) {
        push(
            "drop of the mean delta heave with an absorber, P".into(),
            "about 1 m".into(),
            0.9,
            n.delta_heave_mean - t.delta_heave_mean,
            "m",
            None,
            format!(
                "statics set the mean (see the mean delta heave rows): `passive/P/none` {:.3} m, `passive/P/tc` {:.3} m",
                n.delta_heave_mean, t.delta_heave_mean
            ),
        );
    }
    // Extremum seeking.
    let es = &s.es;
    let h = &s.es_half_hs;
    let pen = |p: f64| {
        minimum_with_penalty(es, p)
            .map_or("none".into(), |m| format!("{:.1} m, {:.1} deg", m.0, m.1))
    };
    let map_cause = format!(
        "the ramp penalty 1.09 is this project's choice (docs/model.md §8) and sets the length: on the same amplitude map the interior \
            minimum is at {} \
            with P = 1.08 and {} with P = 1.10 (`es/costmap`); at a = Hs/2 it is at {:.2} m, {:.1} deg (`es-hs2/costmap`)",
        pen(1.08),
        pen(1.10),
        h.min.0,
        h.min.1
    );
    push(
        "cost-map minimum, ramp length".into(),
        "just under 11.5 m".into(),
        11.5,
        es.min.0,
        "m",
        None,
        map_cause.clone(),
    );
    push(
        "cost-map minimum, heading".into(),
        "just under 28.5 deg".into(),
        28.5,
        es.min.1,
        "deg",
        None,
        map_cause,
    );
    let follow = |run: &str, r: f64, b: f64| {
        format!(
            "the seeker settles on this model's map minimum ({:.2} m, {:.1} deg, `es/costmap`): the difference is the map's (see the cost-map \
            rows); end point {r:.2} m, {b:.1} deg (`{run}`)",
            es.min.0, es.min.1
        )
    };
    let d = &es.dithered;
    push(
        "ES (dithered) final ramp length".into(),
        "just under 11.5 m".into(),
        11.5,
        d.final_r,
        "m",
        None,
        follow("es/dithered", d.final_r, d.final_b_deg),
    );
    push(
        "ES (dithered) final heading".into(),
        "28.5 deg".into(),
        28.5,
        d.final_b_deg,
        "deg",
        None,
        follow("es/dithered", d.final_r, d.final_b_deg),
    );
    if let Some(p) = &es.paper_loop {
        push(
            "ES (the paper's loop) final ramp length".into(),
            "just under 11.5 m".into(),
            11.5,
            p.final_r,
            "m",
            None,
            follow("es/paper-loop", p.final_r, p.final_b_deg),
        );
        push(
            "ES (the paper's loop) final heading".into(),
            "28.5 deg".into(),
            28.5,
            p.final_b_deg,
            "deg",
            None,
            follow("es/paper-loop", p.final_r, p.final_b_deg),
        );
    }
    push(
        "ramp-pitch amplitude at the ES start (5 m, 60 deg)".into(),
        "15 deg".into(),
        15.0,
        es.amp_initial_deg,
        "deg",
        None,
        format!(
            "at a = Hs/2 it is {:.1} deg (`es-hs2/open`); with T-Craft station keeping {:.1} deg (`es/open-station-keeping`); regime \
             (`regimes/es_start_ramp_pitch`, half range): {}",
            h.amp_initial_deg,
            es.amp_initial_sk_deg,
            s.regimes
                .sweeps
                .iter()
                .find(|c| c.name == "es_start_ramp_pitch")
                .map_or("not run".into(), |c| super::regimes::branch_at(c, s.sea.calibrated))
        ),
    );
    push(
        "ramp-pitch amplitude at the end of ES".into(),
        "just over 5 deg".into(),
        5.0,
        es.dithered.amp_final_deg,
        "deg",
        None,
        format!(
            "the reduction is close to the paper's: {:.2} -> {:.2} deg is {:.1}x (`es/open`, `es/dithered`), the paper's 15 -> 5 deg 3.0x; the end \
                value is lower as the start value is (see the row above); {:.2} deg at the map minimum (`es/costmap`), {:.2} deg at a = \
                Hs/2 (`es-hs2/dithered`)",
            es.amp_initial_deg,
            es.dithered.amp_final_deg,
            es.amp_initial_deg / es.dithered.amp_final_deg,
            es.min.2 / PENALTY.powf(es.min.0) * DEG,
            h.dithered.amp_final_deg
        ),
    );
    // Fins.
    let f = &s.fins;
    push(
        format!("open-loop max |attach.dz| (mean over {} seeds)", f.seeds.len()),
        "about 2.2 m".into(),
        2.2,
        f.mean_max_open,
        "m",
        None,
        format!(
            "the intensity of the Saelid sea: the paper's fit has Hs = {SAELID_HS} m; read as a Simulink noise power of 1 ('unity power', \
                docs/model.md \
                §4) its sea has Hs = {UNITY_POWER_HS} m, and the same seeds give a mean maximum of {:.2} m (`fins/unity-power`)",
            f.mean_max_open_unity_power
        ),
    );
    push(
        "peak fin torque".into(),
        "60 MN m".into(),
        60.0,
        f.peak_torque / 1e6,
        "MN m",
        Some("input".into()),
        "imposed by the LQR weight (Bryson's rule at 60 MN m) and the saturation: an input, not a result".into(),
    );
    push(
        "fin force at a 20 m lever".into(),
        "3 MN".into(),
        3.0,
        f.fin_force / 1e6,
        "MN",
        None,
        "follows the peak torque (`fins/*`)".into(),
    );
    push(
        "fin area (10 m/s, 1030 kg/m3, C_L = 1)".into(),
        "58 m2".into(),
        58.0,
        f.fin_area,
        "m2",
        None,
        "follows the peak force (`fins/*`); the paper's 58 m2 matches C_L = 1.0, not the 1.2 it quotes (48.5 m2)".into(),
    );
    rows
}

fn passive_json(r: &PassiveRow) -> serde_json::Value {
    let axes = |v: &[f64; 3]| json!({"roll": v[0], "pitch": v[1], "yaw": v[2]});
    json!({
        "joint_case": r.case,
        "absorbers": r.absorbers,
        "max_joint_deg": {"tc": axes(&r.max_joint_deg[0]), "sb": axes(&r.max_joint_deg[1])},
        "delta_heave_mean": r.delta_heave_mean,
        "delta_heave_amplitude": r.delta_heave_amplitude,
        "peak_torque": {"tc": axes(&r.peak_torque[0]), "sb": axes(&r.peak_torque[1])},
        "max_ramp_deg": axes(&r.max_ramp_deg),
        "tcraft_world_deg": {"roll": r.tc_world_deg[0], "yaw": r.tc_world_deg[1]},
        "stopped": r.stopped,
    })
}

fn es_json(es: &EsResult) -> serde_json::Value {
    let mut v = json!({
        "amplitude": es.amplitude,
        "costmap_min": {"ramp_length": es.min.0, "heading_deg": es.min.1, "cost": es.min.2},
        "costmap_grid_min": {"ramp_length": es.grid_min.0, "heading_deg": es.grid_min.1, "cost": es.grid_min.2},
        "costmap": {"ramp_length": es.grid_r, "heading_deg": es.grid_b, "cost": es.cost},
        "final": {"ramp_length": es.dithered.final_r, "heading_deg": es.dithered.final_b_deg},
        "pitch_amplitude_deg": {"initial": es.amp_initial_deg, "initial_station_keeping": es.amp_initial_sk_deg, "final": es.dithered.amp_final_deg},
    });
    if let Some(p) = &es.paper_loop {
        v["paper_loop"] = json!({"final": {"ramp_length": p.final_r, "heading_deg": p.final_b_deg}, "pitch_amplitude_deg_final": p.amp_final_deg});
    }
    v
}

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
        "frequency_check": super::frequency::json(&s.frequency),
        "regimes": super::regimes::json(&s.regimes).0,
        "calibration": {"sensitivity": super::regimes::json(&s.regimes).1},
        "comparison": cmp.iter().map(|c| json!({"quantity": c.quantity, "paper": c.paper, "paper_value": c.paper_value, "model": c.model,
            "unit": c.unit, "verdict": c.verdict, "cause": c.cause})).collect::<Vec<_>>(),
        "checks": checks.iter().map(|(t, ok)| json!({"check": t, "passed": ok})).collect::<Vec<_>>(),
        "seconds": s.times.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
    });
    // Both ES loops from every start, beside the ES study they extend (`/es/starts`).
    summary["es"]["starts"] = super::regimes::json(&s.regimes).0["es_starts"].clone();
    summary["replays"] = s
        .replays
        .iter()
        .map(|x| {
            (x.slug.to_string(), json!({"html": x.html, "still": x.still.as_ref().ok(), "at_s": x.at, "folded_at_s": x.folded_at, "title": x.title}))
        })
        .collect::<serde_json::Map<_, _>>()
        .into();
    std::fs::write(out.join("summary.json"), serde_json::to_string_pretty(&summary)?)?;
    std::fs::write(out.join("report.md"), markdown(s, checks, &cmp, scale))?;
    Ok(())
}

fn markdown(s: &Studies, checks: &[(String, bool)], cmp: &[Cmp], scale: Scale) -> String {
    let mut r = String::new();
    let w = &mut r;
    let a = s.sea.calibrated;
    let _ = writeln!(w, "# The paper's studies on the ship-ramp-ship model\n");
    if scale.quick {
        let _ = writeln!(w, "**Reduced run** (coarse grids, short runs, few seeds): for the tests, not for reading.\n");
    }
    let times: Vec<String> = s.times.iter().map(|(k, v)| format!("{k} {v:.0} s")).collect();
    let _ = writeln!(
        w,
        "Krstic, Toubi, Doblack, Veksler, Basturk, *Optimization of Wave-Induced Motion of Ramp-Interconnected Craft for Cargo \
        Transfer*, rebuilt on this project's FMUs (`ShipRampShip`, `ExtremumSeeking`, `FinLqr`) and master. Study times: {}.\n",
        times.join(", ")
    );
    let _ = writeln!(w, "## The sea\n");
    let _ = writeln!(
        w,
        "The paper never states its regular-wave amplitude, and the response is not linear in it. Rule: {}. The bisection gives **a = {a:.3} m** \
            ({:.2} deg; a = Hs/2 = {:.2} m gives {:.2} deg). The regular-wave studies below (extremum seeking, passive absorbers, \
            absorber ES, the diagnosis) all use it; the headline numbers at a = Hs/2 stand beside them. The fin study uses the paper's \
            Saelid sea, whose intensity the paper does state.\n",
        s.sea.rule, s.sea.achieved_deg, s.sea.half_hs, s.sea.half_hs_deg
    );
    let _ = writeln!(w, "## Checks\n");
    for (t, ok) in checks {
        let _ = writeln!(w, "- {} {t}", if *ok { "PASS" } else { "FAIL" });
    }
    let _ = writeln!(w, "\n## Comparison with the paper (docs/model.md §8)\n");
    let _ = writeln!(
        w,
        "Verdict \"matches\": a heading within {HEADING_TOL} deg, a ramp length within {LENGTH_TOL} m, any other quantity \
        within 25 % of the paper's value; each \"differs\" names the run that shows its cause (run names: `passive/CASE/ABSORBERS` \
        in the calibrated sea, `diag/CASE/...` below, `es/...`, `fins/...`). Numbers are the largest |angle| after the transient unless \
        the row says otherwise.\n"
    );
    let _ = writeln!(w, "| quantity | paper | model | verdict | cause |\n|---|---|---|---|---|");
    for c in cmp {
        let _ = writeln!(
            w,
            "| {} | {} | {:.3} {} | {} | {} |",
            c.quantity, c.paper, c.model, c.unit, c.verdict, c.cause
        );
    }
    let es = &s.es;
    let h = &s.es_half_hs;
    let _ = writeln!(w, "\n## Headline numbers in both seas\n");
    let _ = writeln!(
        w,
        "| quantity | a = {a:.3} m (calibrated) | a = Hs/2 = {:.2} m | paper |\n|---|---|---|---|",
        s.sea.half_hs
    );
    let _ = writeln!(
        w,
        "| open-loop joint pitch, P (mean of both joints) | {:.2} deg | {:.2} deg | about ±10 deg |",
        s.sea.achieved_deg, s.sea.half_hs_deg
    );
    let _ = writeln!(
        w,
        "| cost-map interior minimum | {:.2} m, {:.1} deg | {:.2} m, {:.1} deg | just under 11.5 m, 28.5 deg |",
        es.min.0, es.min.1, h.min.0, h.min.1
    );
    let _ = writeln!(
        w,
        "| dithered ES end point | {:.2} m, {:.1} deg | {:.2} m, {:.1} deg | 11.5 m, 28.5 deg |",
        es.dithered.final_r, es.dithered.final_b_deg, h.dithered.final_r, h.dithered.final_b_deg
    );
    let _ = writeln!(
        w,
        "| ramp-pitch amplitude at the ES start (5 m, 60 deg) | {:.1} deg | {:.1} deg | 15 deg |",
        es.amp_initial_deg, h.amp_initial_deg
    );
    let _ = writeln!(
        w,
        "| ramp-pitch amplitude at the end of ES | {:.1} deg | {:.1} deg | just over 5 deg |",
        es.dithered.amp_final_deg, h.dithered.amp_final_deg
    );
    for (case, e) in [("PR", 0usize), ("PRY", 0)] {
        if let (Some(p), Some(q)) = (s.p(case, "none"), s.h(case, "none")) {
            let _ = writeln!(
                w,
                "| open-loop TC joint roll, {case} | {:.2} deg | {:.2} deg | {} |",
                p.max_joint_deg[e][0],
                q.max_joint_deg[e][0],
                if case == "PR" { "0.34 deg" } else { "2.93 deg" }
            );
        }
    }
    if let (Some(p), Some(q)) = (s.p("PRY", "none"), s.h("PRY", "none")) {
        let _ = writeln!(
            w,
            "| open-loop joint yaw, PRY, TC / SB | {:.2} / {:.2} deg | {:.2} / {:.2} deg | 1.14 / 1.09 deg |",
            p.max_joint_deg[0][2], p.max_joint_deg[1][2], q.max_joint_deg[0][2], q.max_joint_deg[1][2]
        );
    }

    let _ = writeln!(w, "\n## T-Craft station keeping\n");
    let _ = writeln!(
        w,
        "The paper's T-Craft is held only by the ramp (§4.1 grounds the Sea Base alone). The plant offers station keeping (`tcraft.stationKeeping`: \
            surge, sway and yaw spring-dampers with 100 s periods and damping ratio 0.7, as dynamic-positioning loops are tuned); it is \
            off in every study above, where the paper's free T-Craft is meant, and on only in the runs named here. At the ES start point \
            (5 m, 60 deg) the ramp-pitch amplitude is {:.2} deg with the free T-Craft and {:.2} deg with station keeping ({:+.1} %, \
            `es/open` and `es/open-station-keeping`); at a = Hs/2, {:.1} and {:.1} deg ({:+.1} %). A loop with a 100 s period is far \
            slower than the 8.8 s waves: it holds the craft's slow drift and yaw, not its motion at the wave frequency, which sets the \
            ramp pitch. Where it does matter is the PRY yaw and, in part, the PR roll (`diag/*/station-keeping` below).\n",
        es.amp_initial_deg,
        es.amp_initial_sk_deg,
        100.0 * (es.amp_initial_sk_deg / es.amp_initial_deg - 1.0),
        h.amp_initial_deg,
        h.amp_initial_sk_deg,
        100.0 * (h.amp_initial_sk_deg / h.amp_initial_deg - 1.0)
    );

    let _ = writeln!(w, "## What makes the PR roll and the PRY yaw large\n");
    let _ = writeln!(
        w,
        "Open loop (no absorbers, minimum springs), R = 5 m, 45 deg; one suspect varied at a time, the rest held. Angles are the \
        largest |.| after the transient, in deg; \"TC world\" is the T-Craft's own roll and yaw.\n"
    );
    let _ = writeln!(
        w,
        "| run | what is varied | TC joint pitch | TC joint roll | SB joint roll | TC joint yaw | SB joint yaw | TC world roll | TC \
        world yaw |\n|---|---|---|---|---|---|---|---|---|"
    );
    for d in &s.diagnosis {
        let j = &d.row.max_joint_deg;
        let note = d.row.stopped.as_deref().map(|x| format!(" (stopped: {x})")).unwrap_or_default();
        let _ = writeln!(
            w,
            "| `{}` | {}{note} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            d.id,
            d.what,
            j[0][1],
            j[0][0],
            j[1][0],
            j[0][2],
            j[1][2],
            d.row.tc_world_deg[0],
            d.row.tc_world_deg[1]
        );
    }
    let _ = writeln!(w, "\n{}\n", diagnosis_text(s));
    let _ = writeln!(w, "{}", replay_links(s, &[("pr-large-roll", "the PR large roll in 3-D")]));

    let _ = writeln!(w, "## Extremum seeking (paper §3)\n");
    let _ = writeln!(
        w,
        "Cost map over {} ramp lengths and {} headings in the calibrated sea, the interior minimum (refined by a quadratic fit) marked, both \
            seekers' paths from (5 m, 60 deg) drawn on it, each ending in a square: the dithered ES (Ariyur & Krstic) and the paper's \
            loop (mode 2: no added dither; the cost's level, demodulated and lagged 90 deg by the second-order filter, is what moves the \
            estimate, see `controllers/extremum-seeking/src/es.rs`).\n",
        es.grid_r.len(),
        es.grid_b.len()
    );
    if let Some(p) = &es.paper_loop {
        let _ = writeln!(
            w,
            "End points: dithered {:.2} m, {:.1} deg; paper's loop {:.2} m, {:.1} deg; map minimum {:.2} m, {:.1} deg.\n",
            es.dithered.final_r, es.dithered.final_b_deg, p.final_r, p.final_b_deg, es.min.0, es.min.1
        );
    }
    if es.grid_min.2 < es.min.2 {
        let _ = writeln!(
            w,
            "The lowest cost on the map, {:.3} at {:.1} m and {:.0} deg, is on its edge: in beam seas both vessels meet each crest \
            at once and the ramp pitches least (it rolls with the vessels instead, which the cost does not count); a seeker started at 60 \
            deg settles in the interior valley, as the paper's does.\n",
            es.grid_min.2, es.grid_min.0, es.grid_min.1
        );
    }
    let _ = writeln!(
        w,
        "![cost map](es_costmap.png)\n\n![trajectory](es_trajectory.png)\n\n![pitch](es_pitch.png)\n\nThe same map at a = Hs/2, with \
        its dithered ES path:\n\n![cost map at Hs/2](es_costmap_hs2.png)\n"
    );
    let _ = writeln!(
        w,
        "{}",
        replay_links(s, &[("es-start", "the start point"), ("es-end", "the end point")])
    );

    let _ = writeln!(w, "## Passive absorbers (paper §4)\n");
    let _ = writeln!(
        w,
        "R = 5 m, heading 45 deg, a = {a:.3} m, damping 100 N m s/rad, springs pitch 5e8, PR roll 1e3, PRY roll 1e6 and yaw 1e8 N \
        m/rad; joints without absorbers keep the minimum springs the free ramp axes need.\n"
    );
    let _ = writeln!(
        w,
        "| case | absorbers | max TC joint pitch [deg] | max SB joint pitch [deg] | delta heave mean [m] | delta heave amplitude [m] \
        | max ramp pitch / roll / yaw [deg] | at Hs/2: TC / SB joint pitch [deg] | note |\n|---|---|---|---|---|---|---|---|---|"
    );
    for p in &s.passive {
        let hh = s.h(p.case, p.absorbers).map_or("-".into(), |q| {
            format!("{:.2} / {:.2}", q.max_joint_deg[0][1], q.max_joint_deg[1][1])
        });
        let _ = writeln!(
            w,
            "| {} | {} | {:.2} | {:.2} | {:.3} | {:.3} | {:.2} / {:.2} / {:.2} | {hh} | {} |",
            p.case,
            p.absorbers,
            p.max_joint_deg[0][1],
            p.max_joint_deg[1][1],
            p.delta_heave_mean,
            p.delta_heave_amplitude,
            p.max_ramp_deg[1],
            p.max_ramp_deg[0],
            p.max_ramp_deg[2],
            p.stopped.clone().unwrap_or_default()
        );
    }
    let _ = writeln!(
        w,
        "\n![joint pitch](passive_joint_pitch.png)\n\n![joint roll and yaw](passive_joint_roll_yaw.png)\n\n![delta \
        heave](passive_delta_heave.png)\n\n![ramp angles](passive_ramp_angles.png)\n"
    );

    let ab = &s.absorber;
    let _ = writeln!(w, "## Extremum seeking on the absorbers (the paper's future work)\n");
    let _ = writeln!(
        w,
        "PRY joints (minimum roll and yaw springs), R = 5 m, 45 deg, a = {a:.3} m, dampers 100 N m s/rad. The ExtremumSeeking FMU tunes log10 of \
            both joints' pitch spring constants (`p1.logScale`, `p2.logScale`, from 1e7 N m/rad, dithered by 0.2 decades) to minimise J = \
            A(ramp pitch) x (1 + (A(T_tc) + A(T_sb)) / {:.0} MN m), the torques entering as `z1`, `z2`. A grid of {} x {} fixed runs of \
            the same cost over 1e{:.0}..1e{:.0} N m/rad checks the end point.\n",
        TORQUE_REFERENCE / 1e6,
        ab.log_k.len(),
        ab.log_k.len(),
        ab.log_k.first().copied().unwrap_or(0.0),
        ab.log_k.last().copied().unwrap_or(0.0)
    );
    let _ = writeln!(
        w,
        "| | k_tc [N m/rad] | k_sb [N m/rad] | cost [deg] |\n|---|---|---|---|\n| start | 1e7 | 1e7 | {:.4} |\n| ES end point | {:.3e} | {:.3e} | \
            {:.4} |\n| grid best | {:.3e} | {:.3e} | {:.4} |\n",
        ab.start_cost * DEG,
        ab.final_k.0,
        ab.final_k.1,
        ab.final_cost * DEG,
        ab.grid_best.0,
        ab.grid_best.1,
        ab.grid_best.2 * DEG
    );
    let _ = writeln!(w, "{}\n", absorber_text(s));
    let _ = writeln!(w, "![absorber cost map](absorber_es_costmap.png)\n\n![absorber ES](absorber_es_trajectory.png)\n");

    let f = &s.fins;
    let _ = writeln!(w, "## Fins (paper §5)\n");
    let _ = writeln!(
        w,
        "Saelid sea state 4 (the paper's fit, Hs = {SAELID_HS} m) as the filter's spectrum in 64 components (`wave.saelid.realisation = 1`, \
            docs/model.md §4), head seas, P joints, R = 10 m, 1800 s, {} seeds; sigma after the first 200 s (the vessels' start), maxima over the \
            whole record.\n",
        f.seeds.len()
    );
    let _ = writeln!(w, "| | fins off | fins on | cut |\n|---|---|---|---|");
    let _ = writeln!(
        w,
        "| sigma of attach.dz (seed mean) | {:.3} m | {:.3} m | {:.0} % |",
        f.sigma_open,
        f.sigma_closed,
        100.0 * (1.0 - f.sigma_closed / f.sigma_open)
    );
    let _ = writeln!(
        w,
        "| max over the record, mean ± spread over seeds | {:.2} ± {:.2} m | {:.2} ± {:.2} m | {:.0} % |",
        f.mean_max_open,
        f.spread_max_open,
        f.mean_max_closed,
        f.spread_max_closed,
        100.0 * (1.0 - f.mean_max_closed / f.mean_max_open)
    );
    let _ = writeln!(
        w,
        "\nPeak fin torque {:.1} MN m, fin force {:.2} MN at 20 m, required area {:.1} m² (C_L = 1). A maximum of a random sea is a \
        statistic: the open-loop maximum ranges over {:.2}..{:.2} m across the seeds. The paper's white noise has \"unity power\"; if that means a \
            Simulink noise power of 1, its sea had Hs ≈ {UNITY_POWER_HS} m, and the same seeds in a sea scaled to it give a mean maximum \
            of {:.2} m (`fins/unity-power`), against the paper's 2.2 m.\n",
        f.peak_torque / 1e6,
        f.fin_force / 1e6,
        f.fin_area,
        f.seeds.iter().map(|x| x.max_open).fold(f64::INFINITY, f64::min),
        f.seeds.iter().map(|x| x.max_open).fold(0.0, f64::max),
        f.mean_max_open_unity_power
    );
    let _ = writeln!(
        w,
        "The paper drives its filter with white noise; as one sea component at ω₀ (`wave.saelid.realisation = 2`, the realisation of earlier \
            versions) the same seeds give σ {:.3} m → {:.3} m ({:.0} % cut) and a mean maximum {:.2} m → {:.2} m ({:.0} % cut) \
            (`fins/white-noise`). Only the \
            spectrum meets the frequency-domain checks (section \"Time domain against frequency domain\"), at every heading.\n\n\
            Why the cut depends on the sea: the LQR rebuilds its two wave states from the elevations at the two vessels as if the sea were one \
            component at ω₀ (the filter's own narrow-band field). The white-noise realisation is such a sea, so the reading is exact there; a sea \
            with the filter's spectrum has components at other frequencies, whose phase delay between the vessels (130 m apart, k x of 6.8 rad \
            at ω₀) is not ω₀'s. The same LQR in regular head waves of {REGULAR_FIN_AMPLITUDE} m, the frequency varied and the rest held \
            (`fins/regular`, σ of attach.dz over the second half of the run):\n",
        f.white_noise[0],
        f.white_noise[1],
        100.0 * (1.0 - f.white_noise[1] / f.white_noise[0]),
        f.white_noise[2],
        f.white_noise[3],
        100.0 * (1.0 - f.white_noise[3] / f.white_noise[2])
    );
    let _ = writeln!(w, "| ω [rad/s] | phase delay between the vessels minus ω₀'s [rad] | fins off | fins on | cut |\n|---|---|---|---|---|");
    // The T-Craft's centre is 130 m behind the Sea Base's (100 + 10 + 20 m).
    for (om, o, c) in &f.regular {
        let dphi = (om * om - 0.714f64.powi(2)) / 9.81 * 130.0;
        let _ = writeln!(
            w,
            "| {om:.3} | {dphi:+.2} | {o:.3} m | {c:.3} m | {:.0} % |",
            100.0 * (1.0 - c / o)
        );
    }
    let _ = writeln!(
        w,
        "\nThe cut is the paper's where the phase delay is ω₀'s, and comes back where it differs by about a full turn (2π = 6.28 rad); in \
         between, the fins act on a wrong reading of the sea. A spectrum spreads its energy over such frequencies, so the cut falls to {:.0} %. \
         A reading of the wave states that allows for the spread is not part of this study.\n",
        100.0 * (1.0 - f.sigma_closed / f.sigma_open)
    );
    let _ = writeln!(w, "![attach.dz](fins_dz.png)\n\n![fin torque](fins_torque.png)\n\n![per seed](fins_seeds.png)\n");
    r.push_str(&hydro_text(&s.hydro));
    r.push_str(&super::frequency::text(&s.frequency));
    r.push_str(&super::regimes::text(&s.regimes));
    r.push_str(&replay_links(
        s,
        &[("pr-large-roll", "the PR large roll"), ("fold-over", "a fold-over")],
    ));
    r.push_str(&replays_text(&s.replays));
    r
}

/// A line linking the replays `which` (slug, text) where the report has them; empty when
/// it has none of them.
fn replay_links(s: &Studies, which: &[(&str, &str)]) -> String {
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

/// The section of the replays, each with its still.
fn replays_text(replays: &[super::replays::ReplayRun]) -> String {
    let mut r = String::from(
        "\n## Replays\n\nEach run below is written as a CSV of every output and replayed in 3-D (`rampsim replay`): one HTML file that \
         opens offline, with the hulls, the ramp, the joints and the run's own sea. A link opens the replay paused at the moment its \
         still shows (the largest value after the transient, or the last frame before a fold-over).\n\n",
    );
    for x in replays {
        let _ = writeln!(
            r,
            "- **{}**: {} at t = {:.1} s{}.",
            x.title,
            x.link("replay"),
            x.at,
            x.folded_at
                .map(|t| format!("; the plant stops the run at t = {t:.2} s"))
                .unwrap_or_default()
        );
        let _ = match &x.still {
            Ok(png) => writeln!(r, "\n  ![{}]({png})\n", x.slug),
            Err(why) => writeln!(r, "  No still: {why}.\n"),
        };
    }
    r
}

fn hydro_json(h: &super::hydro::HydroStudy) -> serde_json::Value {
    let res = |r: &Result<f64, String>| match r {
        Ok(x) => json!(x),
        Err(e) => json!({"stopped": e}),
    };
    let fin = |r: &Result<(f64, f64), String>| match r {
        Ok((o, c)) => json!({"sigma_dz_open": o, "sigma_dz_closed": c}),
        Err(e) => json!({"stopped": e}),
    };
    let rao = |m: usize| {
        json!({"sea_base": {"heave": h.rao[m][0][0], "pitch_deg": h.rao[m][0][1]}, "t_craft": {"heave": h.rao[m][1][0],
        "pitch_deg": h.rao[m][1][1]}})
    };
    json!({
        "omega": h.omegas,
        "rao_head_seas": {"model_1": rao(0), "model_2": rao(1)},
        "start_point_ramp_pitch_deg": {"model_1": res(&h.start_amp_deg[0]), "model_2": res(&h.start_amp_deg[1])},
        "fins": {"seeds": h.seeds, "model_1": fin(&h.fin_sigma[0]), "model_2": fin(&h.fin_sigma[1])},
    })
}

/// The section on the two hydrodynamic models.
fn hydro_text(h: &super::hydro::HydroStudy) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "## Seakeeping hydrodynamics (`hydro.model = 2`)
"
    );
    let _ = writeln!(
        t,
        "The paper's hydrodynamics (constant added mass A33 = m, damping ratios ζ = 0.2 in heave and pitch, Froude–Krylov \
        loads) against added mass, radiation memory and excitation with diffraction from Capytaine databases of the same hulls \
        (`fmu-src/ship-ramp-ship/hydro/`). Each vessel alone (`ramp.detached`) in a {RAO_A} m regular head sea:
",
        RAO_A = 0.1
    );
    let _ = writeln!(
        t,
        "![RAOs of both hulls with each model](hydro_rao.png)
"
    );
    let peak = |v: &[f64]| {
        let (i, x) = v
            .iter()
            .enumerate()
            .fold((0, 0.0f64), |acc, (i, &x)| if x > acc.1 { (i, x) } else { acc });
        (h.omegas[i], x)
    };
    for (v, name) in [(1usize, "T-Craft"), (0, "Sea Base")] {
        let (w1, p1) = peak(&h.rao[0][v][1]);
        let (w2, p2) = peak(&h.rao[1][v][1]);
        let _ = writeln!(
            t,
            "- {name} pitch peaks at {p1:.2} deg/m near {w1:.2} rad/s with the paper's model and at {p2:.2} deg/m near {w2:.2} rad/s \
            with the database's."
        );
    }
    let fmt = |r: &Result<f64, String>| match r {
        Ok(x) => format!("{x:.1} deg"),
        Err(e) => format!("stopped: {e}"),
    };
    let fins = |r: &Result<(f64, f64), String>| match r {
        Ok((o, c)) => format!("{o:.3} m → {c:.3} m ({:.0} % cut)", 100.0 * (1.0 - c / o)),
        Err(e) => format!("stopped: {e}"),
    };
    let _ = writeln!(
        t,
        "
| | hydro.model = 1 (paper) | hydro.model = 2 (database) |
|---|---|---|"
    );
    let _ = writeln!(
        t,
        "| ramp-pitch amplitude at the ES start point (5 m, 60 deg, calibrated sea, free T-Craft) | {} | {} |",
        fmt(&h.start_amp_deg[0]),
        fmt(&h.start_amp_deg[1])
    );
    let _ = writeln!(
        t,
        "| fin study: σ of attach.dz, fins off → on ({} seeds, the LQR designed on the paper's model) | {} | {} |
",
        h.seeds,
        fins(&h.fin_sigma[0]),
        fins(&h.fin_sigma[1])
    );
    t
}

fn find<'a>(s: &'a Studies, id: &str) -> Option<&'a PassiveRow> {
    s.diagnosis.iter().find(|d| d.id == id).map(|d| &d.row)
}

/// The causes of the PR roll and the PRY yaw, in words computed from the diagnosis runs.
fn diagnosis_text(s: &Studies) -> String {
    let a = s.sea.calibrated;
    let mut t = String::new();
    let cal = |case: &str| format!("diag/{case}/a={a}");
    if let (Some(pr), Some(pr1), Some(pr2), Some(lock), Some(sk), Some(p2)) = (
        find(s, &cal("PR")),
        find(s, "diag/PR/a=0.1"),
        find(s, "diag/PR/a=0.2"),
        find(s, "diag/PR/tc-pitch-locked"),
        find(s, "diag/PR/station-keeping"),
        find(s, "diag/P/a=0.2"),
    ) {
        let _ = write!(
            t,
            "**PR T-Craft joint roll.** It is the T-Craft rolling, not the ramp: its world roll {:.2} deg nearly equals the joint roll {:.2} deg, \
                while the ramp's own roll stays at {:.2} deg. It grows much faster than the sea: {:.2} deg at a = 0.1 m, {:.2} deg at 0.2 \
                m, {:.2} deg at {a:.3} m. Locking the T-Craft's pitch about the bow hinge (`diag/PR/tc-pitch-locked`) cuts it to {:.2} \
                deg, and at 0.2 m the PR joint pitch still equals the P case's ({:.2} against {:.2} deg) while at the calibrated sea it \
                is half as large again: the roll needs the hinge pitch, and it is not a linear response (no scaling of the paper's 0.34 \
                deg applies). It does not grow with the sea either: [the regimes section](#regimes-of-the-nonlinear-headlines) finds a \
                window of large roll on slow amplitude sweeps and coexisting states in it, and a run with the roll axis held level \
                (`regimes/pr_cross_turned`) that does not remove it. The sweep with the wave loads at the hulls' rest poses \
                (`regimes/pr_loads_at_rest`) keeps the window, so it is made in the mechanics, and the roll against the wave frequency \
                (`regimes/pr_roll_frequency`) shows the resonance near 0.78 rad/s softening onto the wave as the sea grows. Station \
                keeping lowers it to {:.2} deg. ",
            pr.tc_world_deg[0],
            pr.max_joint_deg[0][0],
            pr.max_ramp_deg[0],
            pr1.max_joint_deg[0][0],
            pr2.max_joint_deg[0][0],
            pr.max_joint_deg[0][0],
            lock.max_joint_deg[0][0],
            pr2.max_joint_deg[0][1],
            p2.max_joint_deg[0][1],
            sk.max_joint_deg[0][0]
        );
    }
    let perturbed =
        |x: f64| (find(s, &format!("diag/PR/a={x}")), find(s, &format!("diag/PR/a={x}-perturbed")));
    if let ((Some(c0), Some(c1)), (Some(h0), Some(h1))) = (perturbed(a), perturbed(0.6)) {
        let _ = write!(
            t,
            "\n\n**How reproducible the PR maxima are.** The same runs with the amplitude changed by one part in 1e12 (`diag/PR/*-perturbed`): at a \
                = {a:.3} m the T-Craft joint roll goes from {:.3} to {:.3} deg and the Sea Base joint roll from {:.3} to {:.3} deg; at \
                0.6 m from {:.3} to {:.3} and from {:.3} to {:.3} deg. Where these differ by more than rounding the response is chaotic \
                (the regimes section measures how fast runs part), and its maxima over 400 s are statistics of the run, not properties of \
                the sea: compare them in size, not in digits.",
            c0.max_joint_deg[0][0],
            c1.max_joint_deg[0][0],
            c0.max_joint_deg[1][0],
            c1.max_joint_deg[1][0],
            h0.max_joint_deg[0][0],
            h1.max_joint_deg[0][0],
            h0.max_joint_deg[1][0],
            h1.max_joint_deg[1][0]
        );
    }
    if let (Some(pry), Some(sk), Some(head)) =
        (find(s, &cal("PRY")), find(s, "diag/PRY/station-keeping"), find(s, "diag/PRY/head-seas"))
    {
        let _ = write!(
            t,
            "\n\n**PRY joint yaw.** The T-Craft yaws: its world yaw reaches {:.2} deg, held only by the ramp's yaw springs (1e6 N m/rad on a 40 m \
                craft of 2.3e6 kg). With station keeping (`diag/PRY/station-keeping`, a yaw spring-damper on the T-Craft as its thrusters \
                would give) the joint yaw falls from {:.2} / {:.2} deg (TC / SB) to {:.2} / {:.2} deg against the paper's 1.14 / 1.09 \
                deg; in head seas (`diag/PRY/head-seas`, no yaw excitation) it is {:.2} / {:.2} deg. The T-Craft's free yaw accounts for \
                the difference: restrained, the model's joint yaw is {:+.0} / {:+.0} % from the paper's. The paper does not say how its \
                T-Craft was held in yaw.",
            pry.tc_world_deg[1],
            pry.max_joint_deg[0][2],
            pry.max_joint_deg[1][2],
            sk.max_joint_deg[0][2],
            sk.max_joint_deg[1][2],
            head.max_joint_deg[0][2],
            head.max_joint_deg[1][2],
            100.0 * (sk.max_joint_deg[0][2] / 1.14 - 1.0),
            100.0 * (sk.max_joint_deg[1][2] / 1.09 - 1.0)
        );
    }
    t
}

fn absorber_text(s: &Studies) -> String {
    let ab = &s.absorber;
    let n = ab.log_k.len();
    let (bi, bj) = (ab.grid_best.0.log10(), ab.grid_best.1.log10());
    let on_edge = |x: f64| (x - ab.log_k[0]).abs() < 1e-9 || (x - ab.log_k[n - 1]).abs() < 1e-9;
    let mut t = format!(
        "The ES end point's cost is {:+.1} % from the grid's best (a fixed 600 s run at the end point, the same cost as the grid). ",
        100.0 * (ab.final_cost / ab.grid_best.2 - 1.0)
    );
    if on_edge(bi) || on_edge(bj) {
        let sb_stiff = s.passive.iter().find(|r| r.case == "PRY" && r.absorbers == "sb");
        let _ = write!(
            t,
            "The best lies on the edge of the range (k_tc = {:.0e}, k_sb = {:.0e}): a stiff Sea Base joint makes the ramp a cantilever of the Sea \
                Base, which barely pitches, and the torque it takes saturates at what carries the T-Craft's bow over the ramp length{}, \
                while the ramp pitch keeps falling as the spring stiffens. A penalty on the torque alone cannot stop that; the seeker \
                runs to the bound, as the grid says it should.",
            ab.grid_best.0,
            ab.grid_best.1,
            sb_stiff.map_or(String::new(), |r| format!(" ({:.2} MN m with K = 5e8 at the Sea Base, `passive/PRY/sb`)", r.peak_torque[1][1] / 1e6))
        );
    } else {
        let _ = write!(
            t,
            "The best is inside the range, at k_tc = {:.2e} and k_sb = {:.2e} N m/rad.",
            ab.grid_best.0, ab.grid_best.1
        );
    }
    t
}
