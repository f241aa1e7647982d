//! PdFin, the controller template in Rust: a PD law on the relative heave of the two
//! vessels, commanding the T-Craft's fin torque,
//!
//!   fin.torque = kp (z_tc - z_sb) + kd (z'_tc - z'_sb),  saturated at ±maxTorque,
//!
//! exported as an FMI 2.0 Co-Simulation FMU by `fmi2-export`: declare the variables once
//! (the model description, the getters and setters and their checks come from them), then
//! write `initialize`, `outputs` and `step`. Copy this crate to start a controller of your
//! own; `docs/controller.md` walks through it.

use fmi2_export::{Ctx, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, Values};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

struct Vars {
    tc_heave: RealVar,
    tc_heave_rate: RealVar,
    sb_heave: RealVar,
    sb_heave_rate: RealVar,
    kp: RealVar,
    kd: RealVar,
    max_torque: RealVar,
    torque: RealVar,
}

fn built() -> &'static (ModelInfo, Vars) {
    static B: OnceLock<(ModelInfo, Vars)> = OnceLock::new();
    B.get_or_init(|| {
        let mut b = ModelBuilder::new(
            "PdFin",
            "A PD fin-torque controller on the vessels' relative heave (the controller template)",
            "2026-12-24T00:00:00Z",
        );
        b.default_experiment(0.0, 600.0, 0.1);
        let v = Vars {
            tc_heave: b.real("tcraft.heave").input(0.0).unit("m").desc("T-Craft heave").add(),
            tc_heave_rate: b
                .real("tcraft.heaveRate")
                .input(0.0)
                .unit("m/s")
                .desc("T-Craft heave rate")
                .add(),
            sb_heave: b.real("seabase.heave").input(0.0).unit("m").desc("Sea Base heave").add(),
            sb_heave_rate: b
                .real("seabase.heaveRate")
                .input(0.0)
                .unit("m/s")
                .desc("Sea Base heave rate")
                .add(),
            kp: b.real("kp").parameter(2.0e7).unit("N").desc("proportional gain").add(),
            kd: b.real("kd").parameter(0.0).unit("N.s").desc("derivative gain").add(),
            max_torque: b
                .real("maxTorque")
                .parameter(6.0e7)
                .unit("N.m")
                .desc("saturation of the fin torque")
                .add(),
            torque: b.real("fin.torque").output().unit("N.m").desc("commanded fin torque").add(),
        };
        (b.finish(), v)
    })
}

/// The controller holds no state: the torque follows from the inputs of each step.
#[derive(Clone, Serialize, Deserialize)]
pub struct PdFin;

impl Model for PdFin {
    fn info() -> &'static ModelInfo {
        &built().0
    }
    fn new() -> Self {
        PdFin
    }
    fn initialize(&mut self, v: &Values, _t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
        let x = &built().1;
        if !(v.real(x.max_torque) > 0.0) {
            return Err(ModelError::error("maxTorque must be above 0".to_string()));
        }
        Ok(())
    }
    fn outputs(&self, v: &mut Values) {
        let x = &built().1;
        let dz = v.real(x.tc_heave) - v.real(x.sb_heave);
        let dzdot = v.real(x.tc_heave_rate) - v.real(x.sb_heave_rate);
        let m = v.real(x.max_torque);
        let torque = v.real(x.kp) * dz + v.real(x.kd) * dzdot;
        v.set_real(x.torque, torque.clamp(-m, m));
    }
    fn step(
        &mut self,
        _v: &Values,
        _t: f64,
        _h: f64,
        _ctx: &Ctx,
    ) -> Result<StepOutcome, ModelError> {
        Ok(StepOutcome::Continue)
    }
}

fmi2_export::export_fmu!(crate::PdFin);
