//! The paper's constants and the one calibrated regular sea of every regular-wave study.

use crate::sim::{max_abs, plant_opts, Fmus, PaperStudy};
use crate::Scale;
use anyhow::Result;

pub const DEG: f64 = 180.0 / std::f64::consts::PI;
/// Ramp penalty P of the ES cost J = amplitude · P^R: this project's choice (docs/model.md §8:
/// it puts the optimum near 11.5 m if the amplitude falls as 1/R), the ES FMU's default.
pub const PENALTY: f64 = 1.09;
/// The legend of a cost map's marked minimum.
pub(crate) const COST_MAP_MINIMUM: &str = "cost-map minimum (paths: dot = start, square = end)";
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
pub(crate) fn open_loop_joint_pitch(
    fmus: &Fmus,
    study: &PaperStudy,
    a: f64,
    scale: Scale,
) -> Result<f64> {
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
