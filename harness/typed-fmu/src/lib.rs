//! Typed: one input and one output of every FMI 2.0 type, each output the input as it
//! was at the start of the last step, and a String output naming the step. For testing how
//! a master feeds and records variables of each type (interpolated continuous Reals,
//! held discrete Reals, Integers and Booleans, quoted Strings).

use fmi2_export::{
    BoolVar, Ctx, IntVar, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, StrVar,
    Values,
};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

struct Vars {
    uc: RealVar,
    ud: RealVar,
    ui: IntVar,
    ub: BoolVar,
    yc: RealVar,
    yd: RealVar,
    yi: IntVar,
    yb: BoolVar,
    label: StrVar,
}

fn built() -> &'static (ModelInfo, Vars) {
    static B: OnceLock<(ModelInfo, Vars)> = OnceLock::new();
    B.get_or_init(|| {
        let mut b = ModelBuilder::new(
            "Typed",
            "inputs and outputs of every type; test FMU for the master",
            "2026-12-13T00:00:00Z",
        );
        b.default_experiment(0.0, 10.0, 0.1);
        let v = Vars {
            uc: b.real("uc").input(0.0).desc("continuous Real input").add(),
            ud: b.real("ud").input(0.0).discrete().desc("discrete Real input").add(),
            ui: b.int("ui").input(0).desc("Integer input").add(),
            ub: b.boolean("ub").input(false).desc("Boolean input").add(),
            yc: b.real("yc").output().desc("uc at the start of the last step").add(),
            yd: b.real("yd").output().discrete().desc("ud at the start of the last step").add(),
            yi: b.int("yi").output().discrete().desc("ui at the start of the last step").add(),
            yb: b.boolean("yb").output().discrete().desc("ub at the start of the last step").add(),
            label: b.string("label").output().discrete().desc("\"step N, ub = true|false\"").add(),
        };
        (b.finish(), v)
    })
}

#[derive(Clone, Serialize, Deserialize)]
pub struct Typed {
    steps: i32,
    held: (f64, f64, i32, bool),
}

impl Model for Typed {
    fn info() -> &'static ModelInfo {
        &built().0
    }
    fn new() -> Self {
        Typed { steps: 0, held: (0.0, 0.0, 0, false) }
    }
    fn initialize(&mut self, v: &Values, _t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
        let x = &built().1;
        self.steps = 0;
        self.held = (v.real(x.uc), v.real(x.ud), v.int(x.ui), v.boolean(x.ub));
        Ok(())
    }
    fn outputs(&self, v: &mut Values) {
        let x = &built().1;
        v.set_real(x.yc, self.held.0);
        v.set_real(x.yd, self.held.1);
        v.set_int(x.yi, self.held.2);
        v.set_boolean(x.yb, self.held.3);
        v.set_string(x.label, &format!("step {}, ub = {}", self.steps, self.held.3));
    }
    fn step(
        &mut self,
        v: &Values,
        _t: f64,
        _h: f64,
        _ctx: &Ctx,
    ) -> Result<StepOutcome, ModelError> {
        let x = &built().1;
        self.held = (v.real(x.uc), v.real(x.ud), v.int(x.ui), v.boolean(x.ub));
        self.steps += 1;
        Ok(StepOutcome::Continue)
    }
}

fmi2_export::export_fmu!(crate::Typed);
