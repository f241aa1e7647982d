//! The checks of the studies, each a sentence and whether it holds.

use super::inputs::*;
use crate::studies::{CALIBRATION_TARGET_DEG, DEG};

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
    let spectra: Vec<&crate::frequency::Row> =
        s.frequency.rows.iter().filter(|r| r.sea != "Saelid white noise").collect();
    let passing = spectra.iter().filter(|r| r.c.failures().is_empty()).count();
    // The PR roll at the smallest amplitude against linear theory (the regimes' reference).
    let h = crate::regimes::at(&s.regimes.pr_roll_linear[0], crate::regimes::OMEGA);
    let small = s.regimes.pr_roll_small.first().map_or(f64::NAN, |(a, v)| v / (h * a));
    // The hulls' interaction on the ends' relative heave (linear model, JONSWAP).
    let dz = |deg: f64| {
        s.frequency
            .interaction
            .iter()
            .find(|r| r.0 == "JONSWAP" && r.1 == deg)
            .map_or(f64::NAN, |r| r.2[0].1 / r.2[0].0)
    };
    let (lee, upwave) = (dz(180.0), dz(0.0));
    let mut c = vec![
        (
            format!(
                "the Sea Base shields the T-Craft in its lee: with the hulls' interaction σ(attach.dz) at 180° is {lee:.2} of the hulls alone \
                 (below 0.8), and at 0° {upwave:.2} (above 1: the Sea Base's stern reflects the waves back), linear model, JONSWAP"
            ),
            lee < 0.8 && upwave > 1.0,
        ),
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
        (format!("in regular following waves at w0, fins cut sigma of attach.dz by {:.0} % (>= 70 %)", 100.0 * at_w0), at_w0 >= 0.70),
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
