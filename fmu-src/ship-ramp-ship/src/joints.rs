//! The joints between ramp and vessels: kinds, relative angles, and the spring–damper
//! torques on every free axis (docs/model.md §5).
//!
//! Relative angles are the ZYX Euler angles (yaw ψ, pitch θ, roll φ) of the ramp's
//! rotation relative to the vessel, R_rel = R_vesselᵀ R_ramp. A pitch joint keeps only θ,
//! pitch–roll keeps θ then φ (ψ = 0), a spherical joint all three. The torque is the
//! exact generalized force of V = ½ Σ k e² and of the dampers on ė, mapped to body axes,
//! so the springs conserve energy exactly.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum JointCase {
    /// Revolute about the vessel's y axis.
    Pitch,
    /// Universal: pitch about the vessel's y, then roll about the ramp's x.
    PitchRoll,
    /// Spherical.
    PitchRollYaw,
}

impl JointCase {
    pub fn from_index(i: i32) -> Option<Self> {
        match i {
            1 => Some(JointCase::Pitch),
            2 => Some(JointCase::PitchRoll),
            3 => Some(JointCase::PitchRollYaw),
            _ => None,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            JointCase::Pitch => "P",
            JointCase::PitchRoll => "PR",
            JointCase::PitchRollYaw => "PRY",
        }
    }
    /// Which of (roll, pitch, yaw) are free.
    pub fn free_axes(self) -> [bool; 3] {
        match self {
            JointCase::Pitch => [false, true, false],
            JointCase::PitchRoll => [true, true, false],
            JointCase::PitchRollYaw => [true, true, true],
        }
    }
    /// Orientation constraints per joint.
    pub fn orientation_constraints(self) -> usize {
        match self {
            JointCase::Pitch => 2,
            JointCase::PitchRoll => 1,
            JointCase::PitchRollYaw => 0,
        }
    }
}

/// ZYX Euler angles (φ, θ, ψ) of a rotation matrix \[rad\].
pub fn euler_zyx(r: &Matrix3<f64>) -> [f64; 3] {
    let roll = r[(2, 1)].atan2(r[(2, 2)]);
    let pitch = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    [roll, pitch, yaw]
}

/// Euler-angle rates (φ̇, θ̇, ψ̇) from a body angular velocity (ZYX).
pub fn euler_rates(angles: &[f64; 3], w: &Vector3<f64>) -> [f64; 3] {
    let (sf, cf) = angles[0].sin_cos();
    let (st, ct) = angles[1].sin_cos();
    let a = w.y * sf + w.z * cf;
    [w.x + a * st / ct, w.y * cf - w.z * sf, a / ct]
}

/// Maps generalized forces on (φ, θ, ψ) to a body-frame torque: τ = E⁻ᵀ g, where E maps
/// Euler rates to body angular velocity.
fn euler_force_to_torque(angles: &[f64; 3], g: &[f64; 3]) -> Vector3<f64> {
    let (sf, cf) = angles[0].sin_cos();
    let (st, ct) = angles[1].sin_cos();
    let x1 = g[0];
    let g3 = (g[2] + st * g[0]) / ct;
    Vector3::new(x1, cf * g[1] + sf * g3, -sf * g[1] + cf * g3)
}

/// Spring and damper constants per axis, in (roll, pitch, yaw) order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SpringDamper {
    pub k: [f64; 3],
    pub c: [f64; 3],
}

/// The paper's "minimum" springs on the free roll and yaw axes (Krstic et al. §4.1): T-Craft
/// roll 1e2, Sea Base roll 1e5, both yaw 1e6 N m/rad; per vessel [Sea Base, T-Craft], axes
/// (roll, pitch, yaw). A pitching ramp on free roll (and yaw) axes is pumped into spinning about
/// its long axis and folds over within a minute; these hold it upright, so the FMU starts
/// with them. Axes that a joint case locks ignore them.
pub const MINIMUM_SPRINGS: [SpringDamper; 2] = [
    SpringDamper { k: [1e5, 0.0, 1e6], c: [0.0; 3] },
    SpringDamper { k: [1e2, 0.0, 1e6], c: [0.0; 3] },
];

/// What a joint reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Relative angles (roll, pitch, yaw) of the ramp to the vessel \[rad\].
    pub angles: [f64; 3],
    pub rates: [f64; 3],
    /// Spring–damper torques −k e − c ė per axis [N m] (zero on locked axes).
    pub torque: [f64; 3],
    /// Spring energy ½ Σ k e² \[J\].
    pub energy: f64,
}

/// Relative angles and rates, and the spring–damper torque on the ramp (ramp frame) and
/// on the vessel (vessel frame).
pub fn joint(
    case: JointCase,
    sd: &SpringDamper,
    r_vessel: &Matrix3<f64>,
    w_vessel: &Vector3<f64>,
    r_ramp: &Matrix3<f64>,
    w_ramp: &Vector3<f64>,
) -> (JointState, Vector3<f64>, Vector3<f64>) {
    let r_rel = r_vessel.transpose() * r_ramp;
    let angles = euler_zyx(&r_rel);
    let w_rel = w_ramp - r_rel.transpose() * w_vessel;
    let rates = euler_rates(&angles, &w_rel);
    let free = case.free_axes();
    let mut g = [0.0; 3];
    let mut energy = 0.0;
    for i in 0..3 {
        if free[i] {
            g[i] = -sd.k[i] * angles[i] - sd.c[i] * rates[i];
            energy += 0.5 * sd.k[i] * angles[i] * angles[i];
        }
    }
    let tau_ramp = euler_force_to_torque(&angles, &g);
    let tau_vessel = -(r_rel * tau_ramp);
    (JointState { angles, rates, torque: g, energy }, tau_ramp, tau_vessel)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn euler_angles_round_trip_and_rates_match_finite_differences() {
        let (roll, pitch, yaw) = (0.1, -0.2, 0.3);
        let r = Rotation3::from_euler_angles(roll, pitch, yaw).into_inner();
        let e = euler_zyx(&r);
        assert!(
            (e[0] - roll).abs() < 1e-12
                && (e[1] - pitch).abs() < 1e-12
                && (e[2] - yaw).abs() < 1e-12
        );
        let w = Vector3::new(0.3, -0.1, 0.2);
        let h = 1e-6;
        let r2 = r * Rotation3::from_scaled_axis(w * h).into_inner();
        let e2 = euler_zyx(&r2);
        let rates = euler_rates(&e, &w);
        for i in 0..3 {
            assert!(((e2[i] - e[i]) / h - rates[i]).abs() < 1e-5);
        }
    }

    #[test]
    fn spring_torque_is_the_gradient_of_its_energy() {
        let sd = SpringDamper { k: [3.0, 5.0, 7.0], c: [0.0; 3] };
        let rv = Rotation3::from_euler_angles(0.05, 0.1, -0.02).into_inner();
        let rr = Rotation3::from_euler_angles(0.2, -0.3, 0.25).into_inner();
        let z = Vector3::zeros();
        let (s, tau_r, _) = joint(JointCase::PitchRollYaw, &sd, &rv, &z, &rr, &z);
        // Power: −dV/dt = τ·ω for a small ramp rotation ω.
        let w = Vector3::new(0.2, 0.7, -0.4);
        let h = 1e-7;
        let rr2 = rr * Rotation3::from_scaled_axis(w * h).into_inner();
        let (s2, _, _) = joint(JointCase::PitchRollYaw, &sd, &rv, &z, &rr2, &z);
        let power = -(s2.energy - s.energy) / h;
        assert!((power - tau_r.dot(&w)).abs() < 1e-5, "{power} vs {}", tau_r.dot(&w));
    }
}
