//! The DynamicPositioning FMU: variables of docs/interfaces.md; the law is designed at
//! initialization from the parameters.

use crate::design::{Controller, Design, Params, WaveFilter, AXES, MAX_SUBSTEPS};
use fmi2_export::{
    BoolVar, Ctx, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, Values,
};
use serde::{Deserialize, Serialize};

/// One axis's gains as calculated parameters.
struct GainVars {
    kp: RealVar,
    ki: RealVar,
    kd: RealVar,
}

/// The units of surge, sway and yaw: (position, thrust).
const UNITS: [(&str, &str); 3] = [("m", "N"), ("m", "N"), ("rad", "N.m")];

fmi2_export::declare_variables! {
    /// Every variable of the FMU, once, in value-reference order.
    struct Vars(b) {
        measured: [RealVar; 3] = [
            b.real("tcraft.surge").input(0.0).unit("m").range(-1e6, 1e6)
                .desc("the T-Craft's deviation from its station along world x (the plant's tcraft.surge)").add(),
            b.real("tcraft.sway").input(0.0).unit("m").range(-1e6, 1e6)
                .desc("the T-Craft's deviation from its station along world y (the plant's tcraft.sway)").add(),
            b.real("tcraft.yaw").input(0.0).unit("rad").range(-4.0, 4.0)
                .desc("the T-Craft's yaw (the plant's tcraft.yaw); its station is yaw 0").add(),
        ],
        enabled: BoolVar = b.boolean("enabled").input(true)
            .desc("thrust on; off, the thrust is 0 and the integrals are held at 0 while the filter follows the measurement").add(),
        bandwidth: RealVar = b.real("dp.bandwidth").parameter(Params::default().bandwidth).unit("rad/s").range(1e-3, 1.0)
            .desc("closed-loop bandwidth: the frequency at which the loop's sensitivity on the design mass, wave filter included, is -3 dB").add(),
        damping: RealVar = b.real("dp.dampingRatio").parameter(Params::default().damping).range(0.3, 2.0)
            .desc("damping ratio of the PID's pole pair").add(),
        integral_ratio: RealVar = b.real("dp.integralRatio").parameter(Params::default().integral_ratio).range(0.0, 0.5)
            .desc("the PID's integral pole at this fraction of its natural frequency (0 = no integral action)").add(),
        anti_windup: BoolVar = b.boolean("dp.antiWindup").parameter(true)
            .desc("stop the integral where it would drive a saturated thrust further out, and hold its term within the limit").add(),
        mass: [RealVar; 3] = {
            let m = Params::default().mass;
            [
                b.real("dp.mass.surge").parameter(m[0]).unit("kg").range(1e3, 1e10)
                    .desc("the T-Craft's mass with added mass in surge, for the design (default: the plant's T-Craft, hydro.model = 1)").add(),
                b.real("dp.mass.sway").parameter(m[1]).unit("kg").range(1e3, 1e10)
                    .desc("the T-Craft's mass with added mass in sway, for the design").add(),
                b.real("dp.mass.yaw").parameter(m[2]).unit("kg.m2").range(1e3, 1e14)
                    .desc("the T-Craft's yaw inertia with added inertia, for the design").add(),
            ]
        },
        limits: [RealVar; 3] = {
            let l = Params::default().limits;
            [
                b.real("thrust.max.surge").parameter(l[0]).unit("N").range(1.0, 1e9)
                    .desc("largest surge thrust").add(),
                b.real("thrust.max.sway").parameter(l[1]).unit("N").range(1.0, 1e9)
                    .desc("largest sway thrust").add(),
                b.real("thrust.max.yaw").parameter(l[2]).unit("N.m").range(1.0, 1e11)
                    .desc("largest yaw moment").add(),
            ]
        },
        filter: [RealVar; 4] = {
            let f = WaveFilter::default();
            [
                b.real("filter.frequency").parameter(f.frequency).unit("rad/s").range(0.05, 10.0)
                    .desc("centre of the wave filter's notch: the wave peak (the plant's design sea: 0.714)").add(),
                b.real("filter.notchDepth").parameter(f.depth).range(1e-3, 1.0)
                    .desc("the notch's gain at filter.frequency (1 = no notch)").add(),
                b.real("filter.notchWidth").parameter(f.width).range(0.05, 5.0)
                    .desc("damping ratio of the notch's poles: its width").add(),
                b.real("filter.lowpassFrequency").parameter(f.lowpass).unit("rad/s").range(0.01, 100.0)
                    .desc("corner of the wave filter's second-order Butterworth low-pass").add(),
            ]
        },
        omega_n: RealVar = b.real("dp.naturalFrequency").calculated_parameter().unit("rad/s")
            .desc("natural frequency of the PID's pole pair that gives the loop dp.bandwidth").add(),
        gains: [GainVars; 3] = [0, 1, 2].map(|i| {
            let (a, (pos, force)) = (AXES[i], UNITS[i]);
            GainVars {
                kp: b.real(&format!("dp.{a}.kp")).calculated_parameter().desc(&format!("proportional gain in {a} [{force}/{pos}]")).add(),
                ki: b.real(&format!("dp.{a}.ki")).calculated_parameter().desc(&format!("integral gain in {a} [{force}/({pos} s)]")).add(),
                kd: b.real(&format!("dp.{a}.kd")).calculated_parameter().desc(&format!("derivative gain in {a} [{force} s/{pos}]")).add(),
            }
        }),
        thrust: [RealVar; 3] = [
            b.real("tcraft.thrust.surge").output().unit("N").desc("thrust along the T-Craft's x axis, saturated at thrust.max.surge").add(),
            b.real("tcraft.thrust.sway").output().unit("N").desc("thrust along the T-Craft's y axis, saturated at thrust.max.sway").add(),
            b.real("tcraft.thrust.yaw").output().unit("N.m").desc("moment about the T-Craft's z axis, saturated at thrust.max.yaw").add(),
        ],
        demand: [RealVar; 3] = [
            b.real("thrust.demand.surge").output().unit("N").desc("the PID's surge thrust before saturation").add(),
            b.real("thrust.demand.sway").output().unit("N").desc("the PID's sway thrust before saturation").add(),
            b.real("thrust.demand.yaw").output().unit("N.m").desc("the PID's yaw moment before saturation").add(),
        ],
        saturated: BoolVar = b.boolean("thrust.saturated").output().desc("some axis's demand is beyond its limit").add(),
    }
}

fn build() -> (ModelInfo, Vars) {
    let mut b = ModelBuilder::new(
        "DynamicPositioning",
        "Dynamic positioning of the T-Craft: a wave filter and a PID per axis (surge, sway, yaw) designed from a closed-loop bandwidth, \
         saturated at the thrust limits with anti-windup",
        "2026-12-12T00:00:00Z",
    );
    b.default_experiment(0.0, 600.0, 0.1);
    let v = Vars::declare(&mut b);
    (b.finish(), v)
}

fmi2_export::variable_table!(Vars, build);

/// The design parameters from the FMU's values.
pub fn params(v: &Values) -> Params {
    let x = vars();
    let f = x.filter.map(|h| v.real(h));
    Params {
        bandwidth: v.real(x.bandwidth),
        damping: v.real(x.damping),
        integral_ratio: v.real(x.integral_ratio),
        mass: x.mass.map(|h| v.real(h)),
        limits: x.limits.map(|h| v.real(h)),
        filter: WaveFilter { frequency: f[0], depth: f[1], width: f[2], lowpass: f[3] },
        anti_windup: v.boolean(x.anti_windup),
    }
}

fn measured(v: &Values) -> [f64; 3] {
    vars().measured.map(|h| v.real(h))
}

/// The FMU's state: the controller, once initialized.
#[derive(Clone, Serialize, Deserialize)]
pub struct DynamicPositioning {
    pub controller: Option<Controller>,
}

/// The parameters a restored state carries, each through the checks its variable's setter
/// gives it (finite, within the declared range), by the variable's name.
fn check_params(p: &Params) -> Result<(), String> {
    let info = DynamicPositioning::info();
    let named = [
        ("dp.bandwidth", p.bandwidth),
        ("dp.dampingRatio", p.damping),
        ("dp.integralRatio", p.integral_ratio),
        ("dp.mass.surge", p.mass[0]),
        ("dp.mass.sway", p.mass[1]),
        ("dp.mass.yaw", p.mass[2]),
        ("thrust.max.surge", p.limits[0]),
        ("thrust.max.sway", p.limits[1]),
        ("thrust.max.yaw", p.limits[2]),
        ("filter.frequency", p.filter.frequency),
        ("filter.notchDepth", p.filter.depth),
        ("filter.notchWidth", p.filter.width),
        ("filter.lowpassFrequency", p.filter.lowpass),
    ];
    for (name, x) in named {
        if !x.is_finite() {
            return Err(format!("{name} = {x} is not finite"));
        }
        info.by_name(name).ok_or_else(|| format!("no variable {name}"))?.check_range(x)?;
    }
    Ok(())
}

impl Model for DynamicPositioning {
    fn info() -> &'static ModelInfo {
        &built().0
    }

    fn new() -> Self {
        DynamicPositioning { controller: None }
    }

    fn initialize(&mut self, v: &Values, _t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
        let d = Design::new(params(v)).map_err(ModelError::error)?;
        self.controller = Some(Controller::new(d, measured(v)));
        Ok(())
    }

    fn outputs(&self, v: &mut Values) {
        let Some(c) = &self.controller else { return };
        let x = vars();
        v.set_real(x.omega_n, c.design.omega_n);
        for (a, g) in x.gains.iter().enumerate() {
            v.set_real(g.kp, c.design.gains[a].kp);
            v.set_real(g.ki, c.design.gains[a].ki);
            v.set_real(g.kd, c.design.gains[a].kd);
        }
        let (mut thrust, mut saturated) = c.thrust();
        if !v.boolean(x.enabled) {
            (thrust, saturated) = ([0.0; 3], false);
        }
        let demand = c.demand();
        for a in 0..3 {
            v.set_real(x.thrust[a], thrust[a]);
            v.set_real(x.demand[a], demand[a]);
        }
        v.set_boolean(x.saturated, saturated);
    }

    fn check_state(&self) -> Result<(), String> {
        let Some(c) = &self.controller else { return Ok(()) };
        let finite = c.filter.iter().flatten().chain(&c.integral).all(|x| x.is_finite());
        if !finite {
            return Err("the controller's filter or integral state is not finite".into());
        }
        check_params(&c.design.params).map_err(|e| format!("the controller's design: {e}"))?;
        // The gains are those its parameters design (the design is deterministic).
        let again =
            Design::new(c.design.params).map_err(|e| format!("the controller's design: {e}"))?;
        if again != c.design {
            return Err("the controller's gains are not the design of its parameters".into());
        }
        if c.design.params.anti_windup {
            for (a, axis) in AXES.iter().enumerate() {
                let term = (c.design.gains[a].ki * c.integral[a]).abs();
                let limit = c.design.params.limits[a];
                if term > limit * (1.0 + 1e-12) {
                    return Err(format!(
                        "the {axis} integral term {term} is beyond thrust.max.{axis} = {limit}"
                    ));
                }
            }
        }
        Ok(())
    }

    fn step(&mut self, v: &Values, _t: f64, h: f64, _ctx: &Ctx) -> Result<StepOutcome, ModelError> {
        let c = self.controller.as_mut().ok_or_else(|| ModelError::error("not initialized"))?;
        let n = Controller::substeps(h);
        if !(n <= MAX_SUBSTEPS) {
            return Err(ModelError::error(format!(
                "a step of {h} s needs {n:.3e} internal steps, more than the {MAX_SUBSTEPS:e} one call may take: take shorter \
                    communication steps"
            )));
        }
        c.step(measured(v), h);
        if !v.boolean(vars().enabled) {
            c.integral = [0.0; 3];
        }
        Ok(StepOutcome::Continue)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::fmi2_abi::fmi2Status;
    use fmi2_export::instance::Instance;
    use fmi2_export::log::Logger;
    use std::sync::{Arc, Mutex};

    /// An instance whose log lines land in the returned list.
    fn instance() -> (Instance<DynamicPositioning>, Arc<Mutex<Vec<String>>>) {
        let (logger, lines) = Logger::capturing();
        (Instance::new(logger, None), lines)
    }

    fn vr(name: &str) -> u32 {
        DynamicPositioning::info().by_name(name).expect("a variable of the FMU").vr
    }

    fn initialized() -> Instance<DynamicPositioning> {
        let (mut inst, _) = instance();
        inst.setup_experiment(None, 0.0, None);
        inst.enter_initialization_mode();
        assert_eq!(inst.exit_initialization_mode(), fmi2Status::fmi2OK);
        inst
    }

    #[test]
    fn committed_model_description_is_current() {
        fmi3_export::check_committed(
            DynamicPositioning::info(),
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../modelDescription"),
        )
        .unwrap();
    }

    #[test]
    fn interface_names_are_present() {
        let info = DynamicPositioning::info();
        for n in [
            "tcraft.surge",
            "tcraft.sway",
            "tcraft.yaw",
            "tcraft.thrust.surge",
            "tcraft.thrust.sway",
            "tcraft.thrust.yaw",
            "thrust.saturated",
            "enabled",
            "dp.bandwidth",
            "dp.dampingRatio",
            "dp.mass.surge",
            "dp.mass.sway",
            "dp.mass.yaw",
            "thrust.max.surge",
            "thrust.max.sway",
            "thrust.max.yaw",
            "filter.frequency",
            "filter.lowpassFrequency",
        ] {
            assert!(info.by_name(n).is_some(), "missing {n}");
        }
    }

    #[test]
    fn every_parameter_refuses_nan_and_values_beyond_its_range_by_name() {
        let info = DynamicPositioning::info();
        for var in info.variables.iter().filter(|v| {
            v.ty == fmi2_export::VarType::Real
                && matches!(
                    v.causality,
                    fmi2_export::Causality::Parameter | fmi2_export::Causality::Input
                )
        }) {
            assert!(var.min.is_some() && var.max.is_some(), "{} has no range", var.name);
            for bad in [f64::NAN, var.max.unwrap_or(0.0) * 2.0 + 1.0] {
                let (mut inst, lines) = instance();
                let before = inst.sim.values.clone();
                assert_eq!(inst.set(&[var.vr], &[bad], "fmi2SetReal"), fmi2Status::fmi2Error);
                let log = lines.lock().expect("the log's lock").clone();
                assert!(log.iter().any(|l| l.contains(&format!("{} = ", var.name))), "{log:?}");
                assert!(inst.sim.values == before, "nothing of a refused call is applied");
            }
        }
    }

    #[test]
    fn parameters_that_make_no_stable_loop_fail_initialization_by_name() {
        let (mut inst, lines) = instance();
        assert_eq!(inst.set(&[vr("dp.bandwidth")], &[0.5], "fmi2SetReal"), fmi2Status::fmi2OK);
        inst.setup_experiment(None, 0.0, None);
        inst.enter_initialization_mode();
        assert_eq!(inst.exit_initialization_mode(), fmi2Status::fmi2Error);
        let log = lines.lock().expect("the log's lock").clone();
        assert!(log.iter().any(|l| l.contains("dp.bandwidth = 0.5")), "{log:?}");
    }

    #[test]
    fn a_saved_state_restores_and_a_damaged_one_is_refused_by_what_is_wrong() {
        let mut inst = initialized();
        assert_eq!(inst.set(&[vr("tcraft.sway")], &[20.0], "fmi2SetReal"), fmi2Status::fmi2OK);
        for k in 0..100 {
            assert_eq!(inst.do_step(k as f64, 1.0), fmi2Status::fmi2OK);
        }
        let snap = inst.snapshot();
        let bytes = inst.serialize(&snap).expect("serializes");
        let back = inst.deserialize(&bytes).expect("its own state restores");
        assert!(back.sim.model.controller == inst.sim.model.controller);
        // Tampered states, serialized and read back, are refused naming the fault.
        type Damage = fn(&mut Controller);
        let cases: [(&str, Damage); 4] = [
            ("not finite", |c| c.filter[1][2] = f64::NAN),
            ("dp.bandwidth", |c| c.design.params.bandwidth = 5.0),
            ("not the design", |c| c.design.gains[0].kp *= 2.0),
            ("integral term", |c| c.integral[1] = 1e30),
        ];
        for (what, damage) in cases {
            let mut bad = inst.snapshot();
            damage(bad.sim.model.controller.as_mut().expect("initialized"));
            let bytes = inst.serialize(&bad).expect("serializes");
            let err = inst.deserialize(&bytes).err().expect("refused");
            assert!(err.contains(what), "{what}: {err}");
        }
    }

    #[test]
    fn the_outputs_come_from_the_state_and_saturate() {
        let mut inst = initialized();
        // A large sway offset: the demand exceeds the limit; the output is the limit.
        assert_eq!(inst.set(&[vr("tcraft.sway")], &[1e3], "fmi2SetReal"), fmi2Status::fmi2OK);
        assert_eq!(inst.do_step(0.0, 100.0), fmi2Status::fmi2OK);
        let mut out = [0.0; 2];
        let get = |inst: &mut Instance<DynamicPositioning>, out: &mut [f64; 2]| {
            inst.get(
                &[vr("tcraft.thrust.sway"), vr("thrust.demand.sway")],
                out,
                fmi2_export::VarType::Real,
                "fmi2GetReal",
                |v, slot| v.reals[slot],
            )
        };
        assert_eq!(get(&mut inst, &mut out), fmi2Status::fmi2OK);
        assert_eq!(out[0], -Params::default().limits[1]);
        assert!(out[1] < out[0], "{out:?}");
    }
}
