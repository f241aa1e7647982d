//! The ExtremumSeeking FMU: the variable table (docs/interfaces.md) and the model hooks.

use crate::es::{Channel, Mode, Params, Seeker};
pub use crate::es::{FAST_PHASE, WORK_FAR_PHASE};
use fmi2_export::vars::Variable;
use fmi2_export::{
    BoolVar, Ctx, IntVar, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, Values,
    VarType,
};
use serde::{Deserialize, Serialize};

struct ChannelVars {
    initial: RealVar,
    min: RealVar,
    max: RealVar,
    gain: RealVar,
    dither_amplitude: RealVar,
    dither_frequency: RealVar,
    max_rate: RealVar,
    log_scale: BoolVar,
    output: RealVar,
    estimate: RealVar,
    gradient: RealVar,
}

/// The most work one fmi2DoStep may take, in updates of the search with dither phases
/// below [`FAST_PHASE`] (the costliest kind otherwise; `Seeker::work`): about 0.2 s on one
/// core (`es-work-bench` prints the figure).
pub const MAX_WORK: f64 = 2e6;

fmi2_export::declare_variables! {
    /// Every variable of the FMU, once, in value-reference order.
    struct Vars(b) {
        y: RealVar = b.real("y").input(0.0).range(-1e100, 1e100).desc("measured oscillating signal (ramp pitch) whose amplitude is minimised").add(),
        z: [RealVar; 2] = [
        b.real("z1").range(-1e100, 1e100)
            .input(0.0)
            .desc("first penalised signal (e.g. a joint spring torque): J gains the factor 1 + (amplitude(z1) + amplitude(z2)) / z.reference")
            .add(),
        b.real("z2").range(-1e100, 1e100).input(0.0).desc("second penalised signal").add(),
    ],
        ch: [ChannelVars; 2] = [
        channel(b, 1, &Params::default().channels[0], "parameter 1 (ramp length)", "m"),
        channel(b, 2, &Params::default().channels[1], "parameter 2 (wave heading)", "rad"),
    ],
        z_reference: RealVar = b
            .real("z.reference")
            .parameter(Params::default().z_reference)
            .min(0.0)
            .desc("reference of the penalty on the amplitudes of z1 and z2 (0 = no such term)")
            .add(),
        highpass: RealVar = b.real("highpass.frequency").parameter(Params::default().highpass_frequency).unit("rad/s").min(0.0)
            .desc("high-pass corner on the cost").add(),
        lowpass: RealVar = b
            .real("lowpass.frequency")
            .parameter(Params::default().lowpass_frequency)
            .unit("rad/s")
            .min(1e-9)
            .desc("low-pass corner on the demodulated signal (mode 1; mode 2 filters at each channel's own frequency)")
            .add(),
        amp_tau: RealVar = b
            .real("amplitude.timeConstant")
            .parameter(Params::default().amplitude_time_constant)
            .unit("s")
            .min(1e-6)
            .desc("time constant of the low-pass on y^2 in the amplitude detector")
            .add(),
        penalty: RealVar = b.real("penalty").parameter(Params::default().penalty).min(1e-6).desc("ramp penalty base P in J = amplitude * P^p1").add(),
        mode: IntVar = b.int("mode").parameter(1).range(1.0, 2.0).desc("1 = dithered ES (Ariyur & Krstic), 2 = the paper's loop without \
            dither").add(),
        delay: RealVar = b
            .real("start.delay")
            .parameter(Params::default().start_delay)
            .unit("s")
            .min(0.0)
            .desc("hold the initial values this long while the cost settles")
            .add(),
        log_cost: BoolVar = b.boolean("cost.log").parameter(Params::default().log_cost).desc("seek on ln J (same minimum, gains independent of the \
            scale of y)").add(),
        response_lag: RealVar = b
            .real("response.lag")
            .parameter(Params::default().response_lag)
            .unit("s")
            .min(0.0)
            .desc("time constant of the plant's response of the amplitude to p1; the penalty is delayed alike (0 = none)")
            .add(),
        max_dt: RealVar = b.real("solver.maxStep").parameter(Params::default().max_dt).unit("s").min(1e-6).desc("largest internal update \
            interval").add(),
        cost: RealVar = b.real("cost").output().desc("J = amplitude * penalty^p1").add(),
        amplitude: RealVar = b.real("amplitude").output().desc("sqrt(2 * lowpass(y^2))").add(),
    }
}

fn channel(
    b: &mut ModelBuilder,
    n: usize,
    c: &Channel,
    what: &str,
    unit: &'static str,
) -> ChannelVars {
    let p = format!("p{n}");
    ChannelVars {
        initial: b.real(&format!("{p}.initial")).parameter(c.initial).unit(unit).desc(&format!("initial value of {what}")).add(),
        min: b.real(&format!("{p}.min")).parameter(c.min).unit(unit).desc(&format!("lower bound of {what}")).add(),
        max: b.real(&format!("{p}.max")).parameter(c.max).unit(unit).desc(&format!("upper bound of {what}")).add(),
        gain: b
            .real(&format!("{p}.gain"))
            .parameter(c.gain)
            .tunable()
            .min(0.0)
            .desc(
                "integrator gain: the estimate moves at -gain times the cost \
            gradient",
            )
            .add(),
        dither_amplitude: b
            .real(&format!("{p}.ditherAmplitude"))
            .parameter(c.dither_amplitude)
            .unit(unit)
            .min(0.0)
            .desc(
                "dither amplitude (mode \
            1)",
            )
            .add(),
        dither_frequency: b
            .real(&format!("{p}.ditherFrequency"))
            .parameter(c.dither_frequency)
            .unit("rad/s")
            .min(1e-9)
            .desc(
                "dither (mode 1) or \
            demodulation (mode 2) frequency",
            )
            .add(),
        max_rate: b
            .real(&format!("{p}.maxRate"))
            .parameter(c.max_rate)
            .min(0.0)
            .desc(&format!(
                "largest rate of the estimate of {what} [its unit per \
            s]"
            ))
            .add(),
        log_scale: b
            .boolean(&format!("{p}.logScale"))
            .parameter(c.log_scale)
            .desc(&format!(
                "seek on log10 of {p}: initial, min, max, ditherAmplitude and maxRate in decades, {p} = 10^(estimate + dither), \
                {p}.estimate = 10^estimate"
            ))
            .add(),
        output: b.real(&p).output().unit(unit).desc(&format!("command for {what}: estimate plus dither, within bounds")).add(),
        estimate: b.real(&format!("{p}.estimate")).output().unit(unit).desc(&format!("current estimate of the optimal {what}")).add(),
        gradient: b.real(&format!("{p}.gradient")).output().desc("demodulated gradient estimate of the (log) cost").add(),
    }
}

fn build() -> (ModelInfo, Vars) {
    let mut b = ModelBuilder::new(
        "ExtremumSeeking",
        "Two-channel extremum seeking on the amplitude of an oscillating signal times a penalty on p1",
        "2026-12-12T00:00:00Z",
    );
    b.default_experiment(0.0, 6000.0, 0.1);
    let v = Vars::declare(&mut b);
    (b.finish(), v)
}

fmi2_export::variable_table!(Vars, build);

/// The FMU's state: the seeker, once initialized.
#[derive(Clone, Serialize, Deserialize)]
pub struct ExtremumSeeking {
    seeker: Option<Seeker>,
}

/// The checks a state's copy of the parameters gets: every number finite, the rate
/// limits and time constants not negative (as their variables declare), and the checks of
/// the set as a whole that initialization gives them.
fn restored_params(p: &Params) -> Result<(), String> {
    let channels = p.channels.iter().flat_map(|c| {
        [c.initial, c.min, c.max, c.gain, c.dither_amplitude, c.dither_frequency, c.max_rate]
    });
    let rest = [
        p.highpass_frequency,
        p.lowpass_frequency,
        p.amplitude_time_constant,
        p.penalty,
        p.start_delay,
        p.max_dt,
        p.response_lag,
        p.z_reference,
    ];
    if !channels.chain(rest).all(f64::is_finite) {
        return Err("a value is not finite".into());
    }
    let not_negative = p.channels.iter().flat_map(|c| [c.max_rate, c.dither_frequency]).chain([
        p.highpass_frequency,
        p.lowpass_frequency,
        p.amplitude_time_constant,
        p.start_delay,
        p.response_lag,
    ]);
    if not_negative.into_iter().any(|x| x < 0.0) {
        return Err("a rate limit, frequency, time constant or delay is negative".into());
    }
    p.check()
}

fn params(v: &Values) -> Params {
    let x = vars();
    let ch = |c: &ChannelVars| Channel {
        initial: v.real(c.initial),
        min: v.real(c.min),
        max: v.real(c.max),
        gain: v.real(c.gain),
        dither_amplitude: v.real(c.dither_amplitude),
        dither_frequency: v.real(c.dither_frequency),
        max_rate: v.real(c.max_rate),
        log_scale: v.boolean(c.log_scale),
    };
    Params {
        channels: [ch(&x.ch[0]), ch(&x.ch[1])],
        highpass_frequency: v.real(x.highpass),
        lowpass_frequency: v.real(x.lowpass),
        amplitude_time_constant: v.real(x.amp_tau),
        penalty: v.real(x.penalty),
        mode: if v.int(x.mode) == 2 { Mode::PaperLoop } else { Mode::Dithered },
        start_delay: v.real(x.delay),
        log_cost: v.boolean(x.log_cost),
        max_dt: v.real(x.max_dt),
        response_lag: v.real(x.response_lag),
        z_reference: v.real(x.z_reference),
    }
}

impl Model for ExtremumSeeking {
    fn info() -> &'static ModelInfo {
        &built().0
    }

    fn new() -> Self {
        ExtremumSeeking { seeker: None }
    }

    fn initialize(&mut self, v: &Values, t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
        let p = params(v);
        p.check().map_err(ModelError::error)?;
        self.seeker = Some(Seeker::new(p, t0));
        Ok(())
    }

    fn outputs(&self, v: &mut Values) {
        let Some(s) = &self.seeker else { return };
        let x = vars();
        for k in 0..2 {
            v.set_real(x.ch[k].output, s.command(k));
            v.set_real(x.ch[k].estimate, s.estimate_value(k));
            v.set_real(x.ch[k].gradient, s.gradient[k]);
        }
        v.set_real(x.cost, s.cost());
        v.set_real(x.amplitude, s.amplitude());
    }

    fn check_real(var: &Variable, value: f64) -> Result<(), String> {
        let x = vars();
        let divisors = [x.z_reference, x.ch[0].dither_amplitude, x.ch[1].dither_amplitude];
        if var.ty == VarType::Real && divisors.iter().any(|d| d.0 == var.slot) {
            return crate::es::divisor(&var.name, value);
        }
        Ok(())
    }

    fn check_state(&self) -> Result<(), String> {
        match &self.seeker {
            Some(s) => match s.non_finite() {
                Some(what) => Err(format!("the seeker's {what} is not finite")),
                None if !s.t.is_finite() || !(s.p.max_dt > 0.0) => {
                    Err("the seeker's time or update interval is not finite".into())
                }
                // The parameters a state carries pass the checks initialization gives
                // them (bounds in order, the initial point inside them, ...): a state
                // with p1.min above p1.max made the next step panic in clamp.
                None => restored_params(&s.p).map_err(|e| format!("the seeker's parameters: {e}")),
            },
            None => Ok(()),
        }
    }

    fn step(&mut self, v: &Values, _t: f64, h: f64, _ctx: &Ctx) -> Result<StepOutcome, ModelError> {
        let s = self.seeker.as_mut().ok_or_else(|| ModelError::error("not initialized"))?;
        // Tunable gains take effect between steps.
        let x = vars();
        for k in 0..2 {
            s.p.channels[k].gain = v.real(x.ch[k].gain);
        }
        let (n, work) = (s.updates(h), s.work(h));
        if !(work <= MAX_WORK) {
            return Err(ModelError::error(format!(
                "a step of {h} s needs {n:.3e} updates of solver.maxStep = {} s, {work:.3e} units of work, more than the {MAX_WORK:e} one \
                    call may take: take shorter communication steps",
                s.p.max_dt
            )));
        }
        s.step_with(v.real(x.y), [v.real(x.z[0]), v.real(x.z[1])], h);
        if let Some(what) = s.non_finite() {
            return Err(ModelError::error(format!(
                "the seeker's {what} is no longer finite at t = {}",
                s.t
            )));
        }
        Ok(StepOutcome::Continue)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::instance::Instance;
    use fmi2_export::log::Logger;
    use std::sync::{Arc, Mutex};

    /// An instance whose log lines land in the returned list.
    fn instance() -> (Instance<ExtremumSeeking>, Arc<Mutex<Vec<String>>>) {
        let (logger, lines) = Logger::capturing();
        (Instance::new(logger, None), lines)
    }

    fn vr(name: &str) -> u32 {
        ExtremumSeeking::info().by_name(name).expect("a variable of the FMU").vr
    }

    #[test]
    fn a_divisor_between_zero_and_the_smallest_one_is_refused_by_the_setter() {
        // Regression: z.reference = 5e-324 with a huge z2 overflowed the cost to inf · 0.
        for name in ["z.reference", "p1.ditherAmplitude", "p2.ditherAmplitude"] {
            let (mut inst, lines) = instance();
            let before = inst.sim.values.clone();
            assert_eq!(
                inst.set(&[vr(name)], &[5e-324], "fmi2SetReal"),
                fmi2_export::fmi2_abi::fmi2Status::fmi2Error
            );
            let log = lines.lock().expect("the log's lock").clone();
            assert!(
                log.iter().any(|l| l.contains(&format!("fmi2SetReal: {name} = 5e-324 refused"))
                    && l.contains("overflow")),
                "{log:?}"
            );
            assert!(inst.sim.values == before, "nothing of a refused call is applied");
            // 0 switches the term off (z.reference) and 1e-100 is accepted.
            let (mut inst, _) = instance();
            assert_eq!(
                inst.set(&[vr(name)], &[SMALLEST], "fmi2SetReal"),
                fmi2_export::fmi2_abi::fmi2Status::fmi2OK
            );
        }
        let (mut inst, _) = instance();
        assert_eq!(
            inst.set(&[vr("z.reference")], &[0.0], "fmi2SetReal"),
            fmi2_export::fmi2_abi::fmi2Status::fmi2OK
        );
        let p = Params { z_reference: 5e-324, ..Params::default() };
        assert!(p.check().is_err_and(|e| e.contains("z.reference")));
    }

    const SMALLEST: f64 = crate::es::SMALLEST_DIVISOR;

    /// An initialized instance with `sets` applied before initialization.
    fn initialized(sets: &[(&str, f64)]) -> (Instance<ExtremumSeeking>, Arc<Mutex<Vec<String>>>) {
        let (mut inst, lines) = instance();
        for &(name, x) in sets {
            assert_eq!(
                inst.set(&[vr(name)], &[x], "fmi2SetReal"),
                fmi2_export::fmi2_abi::fmi2Status::fmi2OK,
                "{name}"
            );
        }
        inst.setup_experiment(None, 0.0, None);
        inst.enter_initialization_mode();
        assert_eq!(inst.exit_initialization_mode(), fmi2_export::fmi2_abi::fmi2Status::fmi2OK);
        (inst, lines)
    }

    #[test]
    fn a_step_is_bounded_by_its_work_and_refused_before_it_runs() {
        // Regression: h = 1e6 (1e7 updates of 0.1 s) ran for about a second of CPU.
        let (mut inst, lines) = initialized(&[]);
        assert_eq!(inst.do_step(0.0, 1e6), fmi2_export::fmi2_abi::fmi2Status::fmi2Error);
        let log = lines.lock().expect("the log's lock").clone();
        assert!(
            log.iter().any(|l| l.contains("1.000e7 updates") && l.contains("units of work")),
            "{log:?}"
        );
        assert_eq!(inst.sim.time, 0.0, "nothing of the refused step is taken");
        // The bound counts updates: the largest step takes MAX_WORK of them...
        let s = inst.sim.model.seeker.as_ref().expect("initialized");
        let h = MAX_WORK * s.p.max_dt;
        assert_eq!(s.work(h), MAX_WORK);
        assert!(s.work(h * 1.001) > MAX_WORK);
        // ...and fewer where the dither phases pass the sine's fast argument reduction.
        let (inst, _) = initialized(&[("p1.ditherFrequency", 1e9)]);
        let s = inst.sim.model.seeker.as_ref().expect("initialized");
        assert_eq!(s.work(h), MAX_WORK * WORK_FAR_PHASE);
        assert_eq!(s.work(1e-3), 1.0, "within the start delay no phase has begun");
        let (inst, _) = initialized(&[("p1.ditherFrequency", 1.0), ("start.delay", 0.0)]);
        let s = inst.sim.model.seeker.as_ref().expect("initialized");
        assert_eq!(s.work(1e3), s.updates(1e3), "phases of 1e3 rad are fast");
    }

    #[test]
    fn filters_decaying_to_zero_do_not_stall_at_subnormal_numbers() {
        // x·(1 − α) rounds back to x at the smallest subnormal numbers: a decaying filter
        // stalled there, and every update after it was many times slower.
        let mut s = Seeker::new(Params { start_delay: 0.0, ..Params::default() }, 0.0);
        s.step(1e-150, 10.0);
        for _ in 0..2000 {
            s.step(0.0, 10.0);
        }
        assert_eq!(
            s.amplitude(),
            0.0,
            "the squared amplitude decays to zero, not to a subnormal number"
        );
        s.step_with(1e-160, [1e-160, 0.0], 1.0);
        assert_eq!(
            (s.amplitude(), s.z_amplitude(0)),
            (0.0, 0.0),
            "a square below the smallest normal number counts as zero"
        );
        // A bound of a subnormal value still holds: the estimate is flushed before its clamp.
        let mut p = Params { start_delay: 0.0, ..Params::default() };
        p.channels[1].min = 1e-310;
        p.channels[1].initial = 1e-310;
        p.channels[1].gain = 0.0;
        let mut s = Seeker::new(p, 0.0);
        for _ in 0..100 {
            s.step(0.1, 1.0);
            assert!(s.estimate[1] >= 1e-310, "estimate {} below its bound", s.estimate[1]);
        }
    }

    #[test]
    fn the_smallest_divisor_keeps_the_cost_finite_at_the_largest_signals() {
        let mut p =
            Params { z_reference: SMALLEST, start_delay: 0.0, penalty: 1.0, ..Params::default() };
        p.channels[0].dither_amplitude = SMALLEST;
        p.check().expect("the smallest divisors are accepted");
        let mut s = Seeker::new(p, 0.0);
        for _ in 0..100 {
            s.step_with(1e100, [1e100, -1e100], 1.0);
        }
        assert!(s.non_finite().is_none() && s.cost().is_finite(), "cost {}", s.cost());
    }

    #[test]
    fn a_penalty_that_overflows_at_a_bound_of_p1_is_refused_at_initialization() {
        let p = Params { penalty: 1e300, ..Params::default() };
        assert!(p.check().is_err_and(|e| e.contains("penalty^p1") && e.contains("p1.min")));
    }

    /// `cargo xtask model-descriptions` regenerates the committed file.
    #[test]
    fn committed_model_description_is_current() {
        fmi3_export::check_committed(
            ExtremumSeeking::info(),
            concat!(env!("CARGO_MANIFEST_DIR"), "/../../modelDescription"),
        )
        .unwrap();
    }

    #[test]
    fn interface_names_are_present() {
        let info = ExtremumSeeking::info();
        for n in [
            "y",
            "p1",
            "p2",
            "cost",
            "amplitude",
            "p1.initial",
            "p1.min",
            "p1.max",
            "p1.gain",
            "p1.ditherAmplitude",
            "p1.ditherFrequency",
            "p1.maxRate",
            "p2.initial",
            "p2.min",
            "p2.max",
            "p2.gain",
            "p2.ditherAmplitude",
            "p2.ditherFrequency",
            "p2.maxRate",
            "highpass.frequency",
            "amplitude.timeConstant",
            "penalty",
            "mode",
            "start.delay",
        ] {
            assert!(info.by_name(n).is_some(), "missing variable {n}");
        }
    }
}
