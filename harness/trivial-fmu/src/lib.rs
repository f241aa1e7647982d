//! Trivial: y = u and a step counter, with `failAt` (fmi2Error from that time on) and
//! `stopAt` (the FMU ends the run with fmi2Discard). For testing and timing the master.

use fmi2_export::{
    Ctx, IntVar, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, Values,
};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

struct Vars {
    u: RealVar,
    fail_at: RealVar,
    stop_at: RealVar,
    y: RealVar,
    t: RealVar,
    steps: IntVar,
}

fn built() -> &'static (ModelInfo, Vars) {
    static B: OnceLock<(ModelInfo, Vars)> = OnceLock::new();
    B.get_or_init(|| {
        let mut b =
            ModelBuilder::new("Trivial", "y = u; test FMU for the master", "2026-12-12T00:00:00Z");
        b.default_experiment(0.0, 10.0, 0.1);
        let v = Vars {
            u: b.real("u").input(0.0).desc("input").add(),
            fail_at: b
                .real("failAt")
                .parameter(f64::MAX)
                .unit("s")
                .desc("from this time on every step fails with fmi2Error")
                .add(),
            stop_at: b
                .real("stopAt")
                .parameter(f64::MAX)
                .unit("s")
                .desc("at this time the FMU ends the run (fmi2Discard)")
                .add(),
            y: b.real("y").output().desc("y = u").add(),
            t: b.real("clock")
                .output()
                .unit("s")
                .desc("the time at the end of the last step")
                .add(),
            steps: b.int("steps").output().discrete().desc("steps taken").add(),
        };
        (b.finish(), v)
    })
}

#[derive(Clone, Serialize, Deserialize)]
pub struct Trivial {
    steps: i32,
    t: f64,
}

impl Model for Trivial {
    fn info() -> &'static ModelInfo {
        &built().0
    }
    fn new() -> Self {
        Trivial { steps: 0, t: 0.0 }
    }
    fn initialize(&mut self, _v: &Values, t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
        self.steps = 0;
        self.t = t0;
        Ok(())
    }
    fn outputs(&self, v: &mut Values) {
        let x = &built().1;
        v.set_real(x.y, v.real(x.u));
        v.set_int(x.steps, self.steps);
        v.set_real(x.t, self.t);
    }
    fn step(&mut self, v: &Values, t: f64, h: f64, _ctx: &Ctx) -> Result<StepOutcome, ModelError> {
        let x = &built().1;
        if t + h > v.real(x.fail_at) {
            return Err(ModelError::error(format!("failAt = {} reached", v.real(x.fail_at))));
        }
        self.steps += 1;
        self.t = t + h;
        if t + h >= v.real(x.stop_at) {
            return Ok(StepOutcome::Terminate(format!("stopAt = {} reached", v.real(x.stop_at))));
        }
        Ok(StepOutcome::Continue)
    }
}

fmi2_export::export_fmu!(crate::Trivial);
