//! What defines the plant apart from its state: parameters, station keeping, the solver's
//! tolerances, and the inputs held over a communication step.

use crate::hull::HullParams;
use crate::joints::{JointCase, SpringDamper};
use crate::ramp::{Actuator, RampParams};
use serde::{Deserialize, Serialize};

/// How the wave loads of a many-component sea are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum WaveLoads {
    /// Every component at every right-hand side (`loads::excitation`).
    Exact,
    /// Terms expanded once per internal step about each hull's pose at its start
    /// (`loads::Expansion`); the exact evaluation wherever a pose leaves its bounds.
    Expanded,
}

/// Station keeping of the T-Craft (docs/model.md §3): spring-dampers in surge, sway and yaw
/// that stand for a dynamic-positioning loop holding the craft at the ramp's length behind
/// the Sea Base. Each axis is set by its undamped natural period on the craft's own mass
/// (rigid body plus added mass) and a damping ratio: k = M ω², c = 2 ζ M ω with ω = 2π/T.
/// The hull's own drift damping (D = (M + A)/T_d) comes on top.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StationKeeping {
    pub enabled: bool,
    /// Undamped natural periods \[s\]: surge, sway, yaw.
    pub period: [f64; 3],
    /// Damping ratios: surge, sway, yaw.
    pub zeta: [f64; 3],
}

impl Default for StationKeeping {
    /// Off (the paper's free T-Craft); when on, 100 s periods and ζ = 0.7, the order of
    /// magnitude to which dynamic-positioning loops are tuned.
    fn default() -> Self {
        StationKeeping { enabled: false, period: [100.0; 3], zeta: [0.7; 3] }
    }
}

impl StationKeeping {
    /// (stiffness, damping) per axis for the masses (M + A) of surge, sway and yaw.
    pub fn coefficients(&self, mass: [f64; 3]) -> [(f64, f64); 3] {
        let mut out = [(0.0, 0.0); 3];
        if self.enabled {
            for a in 0..3 {
                let w = 2.0 * std::f64::consts::PI / self.period[a];
                out[a] = (mass[a] * w * w, 2.0 * self.zeta[a] * mass[a] * w);
            }
        }
        out
    }
}

/// The numerical tolerances of the constrained integrator, each with what goes wrong if
/// it is off.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// The projection stops when the largest position residual is below this \[m\]. Much
    /// larger and the drift of the joints accumulates into the energy; much smaller than
    /// the round-off of positions of order 100 m (about 1e-14 m) and it never stops early.
    pub projection_residual: f64,
    /// Newton corrections of the projection at most. One suffices after a regular step;
    /// more only matter after a large perturbation (`Plant::perturb`).
    pub projection_iterations: usize,
    /// A residual above this after the projection is divergence \[m\] (docs/model.md §6 asks
    /// for < 1e-6 m at all times).
    pub constraint_limit: f64,
    /// A relative angle of ramp to vessel above this (or above `PlantParams::max_angle`,
    /// whichever is larger) is a ramp folding over \[rad\]. Below about 60° a stiffly held
    /// ramp pitching in a high sea would be stopped though it is fine.
    pub fold_angle: f64,
    /// A gap between the Sea Base's stern and the T-Craft's bow below this is a crash \[m\].
    pub min_gap: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { projection_residual: 1e-13, projection_iterations: 5, constraint_limit: 1e-6, fold_angle: 80f64.to_radians(), min_gap: 0.5 }
    }
}

/// Everything that defines the plant apart from its inputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    pub case: JointCase,
    pub sea_base: HullParams,
    pub t_craft: HullParams,
    pub ramp: RampParams,
    pub ramp_actuator: Actuator,
    pub heading_actuator: Actuator,
    /// Ramp length at the start \[m\].
    pub initial_length: f64,
    /// Initial wave heading β \[rad\].
    pub initial_heading: f64,
    /// Period of the Sea Base's weak yaw spring \[s\].
    pub sb_yaw_period: f64,
    /// Hydrodynamic damping on (false for the energy checks).
    pub damping: bool,
    /// Gravity on the ramp on.
    pub ramp_gravity: bool,
    /// Largest internal step \[s\].
    pub max_step: f64,
    /// Drop the joint constraints (each vessel floats alone; for free-decay checks).
    pub detached: bool,
    /// Vessel roll or pitch, or a joint angle, beyond this is divergence \[rad\].
    pub max_angle: f64,
    /// Station keeping of the T-Craft (off by default).
    pub station_keeping: StationKeeping,
    /// Evaluation of a spectral sea's loads (regular and Saelid seas are always exact).
    pub wave_loads: WaveLoads,
    /// Where the joints' roll springs would shorten the internal step (the light ramp
    /// rolling about its own axis is then the fastest mode), apply them as kicks of half
    /// a step around each RK4 step (see `Plant::roll_kick`) instead.
    pub split_roll: bool,
    pub tolerances: Tolerances,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            case: JointCase::Pitch,
            sea_base: HullParams::sea_base(),
            t_craft: HullParams::t_craft(),
            ramp: RampParams::default(),
            ramp_actuator: Actuator { tau: 5.0, max_rate: 0.5, min: 2.0, max: 30.0 },
            heading_actuator: Actuator { tau: 20.0, max_rate: 0.5f64.to_radians(), min: -std::f64::consts::PI, max: std::f64::consts::PI },
            initial_length: 5.0,
            initial_heading: 45f64.to_radians(),
            sb_yaw_period: 300.0,
            damping: true,
            ramp_gravity: true,
            max_step: 0.1,
            detached: false,
            max_angle: 60f64.to_radians(),
            station_keeping: StationKeeping::default(),
            wave_loads: WaveLoads::Expanded,
            split_roll: true,
            tolerances: Tolerances::default(),
        }
    }
}

/// The plant's inputs, held over a communication step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Regular-wave amplitude \[m\] (for the other sea models, Hs/2 of the design sea
    /// scales their intensity).
    pub amplitude: f64,
    /// Regular-wave frequency [rad/s].
    pub omega: f64,
    /// Commanded ramp length \[m\].
    pub cmd_length: f64,
    /// Commanded wave heading \[rad\].
    pub cmd_heading: f64,
    /// Joint spring–dampers, indexed by vessel: [`super::SEA_BASE`], [`super::T_CRAFT`].
    pub joints: [SpringDamper; 2],
    /// Torque about the T-Craft's y axis [N m].
    pub fin_torque: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            amplitude: 0.94,
            omega: 0.714,
            cmd_length: 5.0,
            cmd_heading: 45f64.to_radians(),
            joints: [SpringDamper::default(); 2],
            fin_torque: 0.0,
        }
    }
}
