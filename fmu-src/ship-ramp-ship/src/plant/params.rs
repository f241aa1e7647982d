//! What defines the plant apart from its state: parameters, station keeping, the solver's
//! tolerances, and the inputs held over a communication step.

use crate::hull::HullParams;
use crate::joints::{JointCase, SpringDamper};
use crate::ramp::{Actuator, RampParams};
use serde::{Deserialize, Serialize};

fn yes() -> bool {
    true
}

/// How the wave loads of a many-component sea are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum WaveLoads {
    /// Every component at every right-hand side (`loads::excitation`).
    Exact,
    /// Terms expanded once per internal step about each hull's pose at its start
    /// (`loads::Expansion`); the exact evaluation wherever a pose leaves its bounds.
    Expanded,
}

/// Where each hull's wave loads are evaluated (a diagnostic, `hydro.wavePose`): the loads
/// depend on the hull's horizontal position (the phase of the sea there) and its yaw (the
/// relative heading), which makes them nonlinear in the motion; the rest poses keep only
/// the sea's own dependence, as the linear model has it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum WavePose {
    /// The hull's current position and yaw (the model).
    Current,
    /// The hull's rest position and yaw 0.
    Rest,
    /// The hull's rest position with its current yaw.
    RestPosition,
}

/// Which second-order (in the wave amplitude) hydrodynamic loads the plant has with
/// `hydro.model = 2` (`hydro.secondOrder`, docs/model.md §3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SecondOrder {
    /// The ones the model's nonlinear terms happen to make: wave loads at each hull's
    /// current pose ([`WavePose`]), applied in its body axes, and the added mass's
    /// Kirchhoff (Munk) terms. No wave drift.
    #[default]
    Incidental,
    /// The mean and slow wave drift from potential flow instead: the databases' mean drift
    /// forms evaluated for the coupled linear motions (`hydro::DriftForms`), with Newman's
    /// approximation for the difference frequencies; the first-order wave loads at each
    /// hull's rest pose in axes that do not turn with it, and no added-mass Kirchhoff
    /// terms, so that the drift is the only second-order wave load.
    Potential,
    /// As [`SecondOrder::Potential`] without the drift: what is left of second order in
    /// the plant's hydrodynamics (a diagnostic).
    FirstOrder,
}

impl SecondOrder {
    /// The first-order loads at the rest pose in non-turning axes, without Munk terms.
    pub fn consistent(self) -> bool {
        self != SecondOrder::Incidental
    }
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
        Tolerances {
            projection_residual: 1e-13,
            projection_iterations: 5,
            constraint_limit: 1e-6,
            fold_angle: 80f64.to_radians(),
            min_gap: 0.5,
        }
    }
}

/// Everything that defines the plant apart from its inputs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    pub case: JointCase,
    /// Pitch-roll joints with the cross turned: the roll pin fixed in the vessel (its x
    /// axis, level whatever the hinge pitch) and the pitch pin in the ramp (its y axis).
    /// The default (false) is the pitch pin in the vessel and the roll axis the ramp's own
    /// x axis, which tilts with the hinge pitch. A diagnostic switch (`joint.rollAxis`).
    pub roll_pin_in_vessel: bool,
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
    /// Where the hulls' wave loads are evaluated ([`WavePose`]).
    pub wave_pose: WavePose,
    /// The second-order wave loads ([`SecondOrder`]; with the databases only).
    #[serde(default)]
    pub second_order: SecondOrder,
    /// The vessels' own second-order rigid-body terms: the gyroscopic ω × Iω and the
    /// hydrostatic moment's component about the tilted hull's z axis. False leaves both out
    /// (a diagnostic of `cargo run --release -p ship-ramp-ship --bin second-order`; the
    /// rigid body's equations are then not exact).
    #[serde(default = "yes")]
    pub rigid_second_order: bool,
    /// Where the joints' roll springs would shorten the internal step (the light ramp
    /// rolling about its own axis is then the fastest mode), apply them as kicks of half
    /// a step around each RK4 step (see `Plant::roll_kick`) instead.
    pub split_roll: bool,
    pub tolerances: Tolerances,
    /// The T-Craft's fins, which turn the commanded fin torque into lift.
    pub fins: Fins,
}

/// The T-Craft's fins as lifting surfaces: lift ½ρU²A C_Lα α at a lever about the
/// T-Craft's centre, so the torque for a fin angle α is k α with
/// k = ½ρU²A C_Lα L, up to the stall angle. The commanded torque is made where the angle
/// it needs is below stall, and the torque at stall otherwise; with no flow past the fins
/// (U = 0) they make none. Defaults: the paper's 10 m/s, 58.25 m² (60 MN m at 20 m with
/// C_L = 1, 1030 kg/m³), the thin-aerofoil lift slope 2π per rad and a 15° stall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fins {
    /// Flow speed past the fins U \[m/s\] (forward speed or current).
    pub flow_speed: f64,
    /// Fin area A \[m²\] (all fins).
    pub area: f64,
    /// Lever arm L of the fin force about the T-Craft's centre \[m\].
    pub lever: f64,
    /// Lift slope C_Lα \[1/rad\].
    pub lift_slope: f64,
    /// Stall angle \[rad\]: the fins make no more lift beyond it.
    pub stall_angle: f64,
}

impl Default for Fins {
    fn default() -> Self {
        Fins {
            flow_speed: 10.0,
            area: 58.25,
            lever: 20.0,
            lift_slope: 2.0 * std::f64::consts::PI,
            stall_angle: 15f64.to_radians(),
        }
    }
}

impl Fins {
    /// Torque per radian of fin angle in water of `density` \[N m/rad\].
    pub fn torque_per_rad(&self, density: f64) -> f64 {
        0.5 * density * self.flow_speed * self.flow_speed * self.area * self.lift_slope * self.lever
    }

    /// The torque the fins apply for `commanded` \[N m\], and the fin angle \[rad\]: the
    /// command itself (exactly) where its angle is below stall, the stall torque otherwise.
    pub fn apply(&self, commanded: f64, density: f64) -> (f64, f64) {
        let k = self.torque_per_rad(density);
        let most = k * self.stall_angle;
        if commanded.abs() <= most {
            (commanded, if k > 0.0 { commanded / k } else { 0.0 })
        } else {
            (most.copysign(commanded), self.stall_angle.copysign(commanded))
        }
    }
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            case: JointCase::Pitch,
            roll_pin_in_vessel: false,
            sea_base: HullParams::sea_base(),
            t_craft: HullParams::t_craft(),
            ramp: RampParams::default(),
            ramp_actuator: Actuator { tau: 5.0, max_rate: 0.5, min: 2.0, max: 30.0 },
            heading_actuator: Actuator {
                tau: 20.0,
                max_rate: 0.5f64.to_radians(),
                min: -std::f64::consts::PI,
                max: std::f64::consts::PI,
            },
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
            wave_pose: WavePose::Current,
            second_order: SecondOrder::Incidental,
            rigid_second_order: true,
            split_roll: true,
            tolerances: Tolerances::default(),
            fins: Fins::default(),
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
    /// The T-Craft's thruster loads at its centre of gravity, body axes: surge and sway
    /// force \[N\], yaw moment \[N m\].
    pub thrust: [f64; 3],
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
            thrust: [0.0; 3],
        }
    }
}

#[cfg(test)]
mod fin_tests {
    use super::Fins;

    #[test]
    fn fins_make_no_torque_without_flow_and_their_most_torque_goes_with_the_square_of_the_flow() {
        let rho = 1025.0;
        let at = |u: f64| Fins { flow_speed: u, ..Fins::default() };
        // No flow, no lift, whatever the command.
        assert_eq!(at(0.0).apply(5e7, rho), (0.0, 15f64.to_radians()));
        assert_eq!(at(0.0).apply(0.0, rho), (0.0, 0.0));
        // Below stall the command is made exactly (the paper's 60 MN m at 10 m/s).
        let (t, a) = at(10.0).apply(6e7, rho);
        assert_eq!(t, 6e7);
        assert!((a - 6e7 / at(10.0).torque_per_rad(rho)).abs() < 1e-15 && a < 15f64.to_radians());
        // At stall the torque goes as U².
        let most = |u: f64| at(u).apply(1e12, rho).0;
        for u in [2.0, 5.0, 20.0] {
            assert!((most(u) / most(10.0) - (u / 10.0f64).powi(2)).abs() < 1e-12, "{u}");
        }
        assert_eq!(at(10.0).apply(-1e12, rho).0, -most(10.0));
    }
}
