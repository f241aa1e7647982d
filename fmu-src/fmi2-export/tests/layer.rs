//! The export layer through its C surface, with a small test model: the call-state table,
//! value checks, FMU state, logging, panics and threads.

// Test helpers unwrap too: a panic there is the failure report.
#![allow(clippy::unwrap_used)]

use fmi2_export::ffi;
use fmi2_export::fmi2_abi::*;
use fmi2_export::state::{CallState, Func};
use fmi2_export::{
    BoolVar, Ctx, IntVar, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, StrVar,
    Values,
};
use serde::{Deserialize, Serialize};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::{c_char, c_int};
use std::sync::{Mutex, OnceLock};

struct Vars {
    u: RealVar,
    k: RealVar,
    gain: RealVar,
    n: IntVar,
    panic_now: BoolVar,
    stop_now: BoolVar,
    label: StrVar,
    x: RealVar,
    y: RealVar,
}

fn built() -> &'static (ModelInfo, Vars) {
    static B: OnceLock<(ModelInfo, Vars)> = OnceLock::new();
    B.get_or_init(|| {
        let mut b = ModelBuilder::new("LayerTest", "integrator test model", "2026-12-12T00:00:00Z");
        let v = Vars {
            u: b.real("u").input(1.0).desc("input").add(),
            k: b.real("k").parameter(2.0).range(0.0, 10.0).desc("fixed parameter").add(),
            gain: b.real("gain").parameter(1.0).tunable().desc("tunable parameter").add(),
            n: b.int("n").parameter(3).range(1.0, 5.0).add(),
            panic_now: b.boolean("panicNow").input(false).add(),
            stop_now: b.boolean("stopNow").input(false).add(),
            label: b.string("label").parameter("abc").add(),
            x: b.real("x").output().desc("integral of k * gain * u").add(),
            y: b.real("y").output().desc("x + u (direct feedthrough)").add(),
        };
        (b.finish(), v)
    })
}

#[derive(Clone, Serialize, Deserialize)]
struct Integrator {
    x: f64,
}

impl Model for Integrator {
    fn info() -> &'static ModelInfo {
        &built().0
    }
    fn new() -> Self {
        Integrator { x: 0.0 }
    }
    fn initialize(&mut self, _v: &Values, _t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
        self.x = 0.0;
        Ok(())
    }
    fn outputs(&self, v: &mut Values) {
        let b = &built().1;
        v.set_real(b.x, self.x);
        v.set_real(b.y, self.x + v.real(b.u));
    }
    fn step(&mut self, v: &Values, _t: f64, h: f64, _ctx: &Ctx) -> Result<StepOutcome, ModelError> {
        let b = &built().1;
        if v.boolean(b.panic_now) {
            panic!("injected panic for the test");
        }
        // Many small substeps with a nonlinear term, so that a wrong restore would show.
        for _ in 0..v.int(b.n) * 10 {
            self.x += h / (v.int(b.n) * 10) as f64
                * (v.real(b.k) * v.real(b.gain) * v.real(b.u) + 0.1 * self.x.sin());
        }
        assert!(!v.string(b.label).is_empty());
        if v.boolean(b.stop_now) {
            return Ok(StepOutcome::Terminate("stopNow is set".into()));
        }
        Ok(StepOutcome::Continue)
    }
}

// ---- logging through the C shim -------------------------------------------------------

struct Log {
    lines: Mutex<Vec<(c_int, String, String)>>,
}

unsafe extern "C" fn sink(
    ctx: *mut c_void,
    _inst: *const c_char,
    status: c_int,
    cat: *const c_char,
    msg: *const c_char,
) {
    let log = unsafe { &*(ctx as *const Log) };
    let cat = unsafe { CStr::from_ptr(cat) }.to_string_lossy().into_owned();
    let msg = unsafe { CStr::from_ptr(msg) }.to_string_lossy().into_owned();
    log.lines.lock().unwrap().push((status, cat, msg));
}

struct Env {
    log: Box<Log>,
    sink: Box<LogSink>,
    callbacks: Box<fmi2CallbackFunctions>,
}

impl Env {
    fn new() -> Env {
        let log = Box::new(Log { lines: Mutex::new(Vec::new()) });
        let sink = Box::new(LogSink { sink: Some(sink), ctx: &*log as *const Log as *mut c_void });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(fmi2_logger_shim),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*sink as *const LogSink as *mut c_void,
        });
        Env { log, sink, callbacks }
    }
    fn messages(&self) -> Vec<String> {
        self.log.lines.lock().unwrap().iter().map(|l| l.2.clone()).collect()
    }
    fn clear(&self) {
        self.log.lines.lock().unwrap().clear();
    }
    fn any(&self, needle: &str) -> bool {
        self.messages().iter().any(|m| m.contains(needle))
    }
}

type M = Integrator;

fn guid() -> CString {
    CString::new(M::info().guid.clone()).unwrap()
}

fn instantiate(env: &Env) -> fmi2Component {
    let _ = &env.sink;
    let name = CString::new("inst").unwrap();
    let res = CString::new("file:///tmp/res%20dir").unwrap();
    unsafe {
        ffi::instantiate::<M>(
            name.as_ptr(),
            fmi2Type::fmi2CoSimulation as c_int,
            guid().as_ptr(),
            res.as_ptr(),
            &*env.callbacks,
            0,
            0,
        )
    }
}

const OK: c_int = 0;
const DISCARD: c_int = 2;
const ERROR: c_int = 3;
const FATAL: c_int = 4;

fn vars() -> &'static Vars {
    &built().1
}
fn vr(name: &str) -> u32 {
    M::info().by_name(name).unwrap().vr
}

unsafe fn init(c: fmi2Component) {
    unsafe {
        assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
    }
}

unsafe fn set_bool(c: fmi2Component, name: &str, v: bool) -> c_int {
    let r = [vr(name)];
    let b = [v as fmi2Boolean];
    unsafe { ffi::set_boolean::<M>(c, r.as_ptr(), 1, b.as_ptr()) }
}

unsafe fn get_real(c: fmi2Component, name: &str) -> f64 {
    let r = [vr(name)];
    let mut v = [f64::NAN];
    unsafe { assert_eq!(ffi::get_real::<M>(c, r.as_ptr(), 1, v.as_mut_ptr()), OK) };
    v[0]
}

/// Brings a fresh instance into state `s`.
unsafe fn into_state(env: &Env, s: CallState) -> fmi2Component {
    let c = instantiate(env);
    assert!(!c.is_null());
    unsafe {
        match s {
            CallState::Instantiated => {}
            CallState::InitializationMode => {
                assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
            }
            CallState::StepComplete => init(c),
            CallState::StepFailed => {
                init(c);
                assert_eq!(set_bool(c, "stopNow", true), OK);
                assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), DISCARD);
            }
            CallState::Terminated => {
                init(c);
                assert_eq!(ffi::terminate::<M>(c), OK);
            }
            CallState::Error => {
                init(c);
                let r = [vr("u")];
                assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 1, [f64::NAN].as_ptr()), ERROR);
            }
            CallState::Fatal => {
                init(c);
                assert_eq!(set_bool(c, "panicNow", true), OK);
                assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), FATAL);
            }
        }
    }
    c
}

/// Calls `f` with valid arguments; returns its status (free returns OK).
unsafe fn call(f: Func, c: fmi2Component) -> c_int {
    let vr_u = [vr("u")];
    let vr_n = [vr("n")];
    let vr_b = [vr("stopNow")];
    let vr_s = [vr("label")];
    let mut real = [0.0f64];
    let mut int = [0 as fmi2Integer];
    let mut boo = [0 as fmi2Boolean];
    let mut st: [fmi2String; 1] = [std::ptr::null()];
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut buf = vec![0 as fmi2Byte; 1 << 16];
    let mut status: c_int = 0;
    unsafe {
        match f {
            Func::SetDebugLogging => ffi::set_debug_logging::<M>(c, 1, 0, std::ptr::null()),
            Func::FreeInstance => {
                ffi::free_instance::<M>(c);
                OK
            }
            Func::SetupExperiment => ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
            Func::EnterInitializationMode => ffi::enter_initialization_mode::<M>(c),
            Func::ExitInitializationMode => ffi::exit_initialization_mode::<M>(c),
            Func::Terminate => ffi::terminate::<M>(c),
            Func::Reset => ffi::reset::<M>(c),
            Func::GetReal => ffi::get_real::<M>(c, vr_u.as_ptr(), 1, real.as_mut_ptr()),
            Func::GetInteger => ffi::get_integer::<M>(c, vr_n.as_ptr(), 1, int.as_mut_ptr()),
            Func::GetBoolean => ffi::get_boolean::<M>(c, vr_b.as_ptr(), 1, boo.as_mut_ptr()),
            Func::GetString => ffi::get_string::<M>(c, vr_s.as_ptr(), 1, st.as_mut_ptr()),
            Func::SetReal => ffi::set_real::<M>(c, vr_u.as_ptr(), 1, [0.5].as_ptr()),
            // n is a fixed parameter: settable before exitInitializationMode only, so use an
            // input for the state table and test parameters separately.
            Func::SetInteger => ffi::set_integer::<M>(c, std::ptr::null(), 0, std::ptr::null()),
            Func::SetBoolean => ffi::set_boolean::<M>(c, vr_b.as_ptr(), 1, [0].as_ptr()),
            Func::SetString => ffi::set_string::<M>(c, std::ptr::null(), 0, std::ptr::null()),
            Func::GetFMUstate => {
                let r = ffi::get_fmu_state::<M>(c, &mut state);
                if r == OK {
                    ffi::free_fmu_state::<M>(c, &mut state);
                }
                r
            }
            Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate => {
                // Needs a state taken first; outside the allowed states the call is refused
                // before the pointer is looked at, so a dangling-free dummy suffices.
                let mut snap: fmi2FMUstate = std::ptr::null_mut();
                let allowed = f.allowed_in(CallState::Instantiated);
                let _ = allowed;
                let taken = ffi::get_fmu_state::<M>(c, &mut snap) == OK;
                let r = match f {
                    Func::SetFMUstate => {
                        ffi::set_fmu_state::<M>(c, if taken { snap } else { 8 as fmi2FMUstate })
                    }
                    Func::FreeFMUstate => {
                        ffi::free_fmu_state::<M>(c, if taken { &mut snap } else { &mut state })
                    }
                    Func::SerializedFMUstateSize => ffi::serialized_fmu_state_size::<M>(
                        c,
                        if taken { snap } else { 8 as fmi2FMUstate },
                        &mut size,
                    ),
                    _ => ffi::serialize_fmu_state::<M>(
                        c,
                        if taken { snap } else { 8 as fmi2FMUstate },
                        buf.as_mut_ptr(),
                        buf.len(),
                    ),
                };
                if taken && !snap.is_null() {
                    // Free with the same rules; if the state no longer allows it, leak (test only).
                    let _ = ffi::free_fmu_state::<M>(c, &mut snap);
                }
                r
            }
            Func::DeSerializeFMUstate => {
                let mut snap: fmi2FMUstate = std::ptr::null_mut();
                let taken = ffi::get_fmu_state::<M>(c, &mut snap) == OK;
                let mut n = 0usize;
                if taken {
                    ffi::serialized_fmu_state_size::<M>(c, snap, &mut n);
                    ffi::serialize_fmu_state::<M>(c, snap, buf.as_mut_ptr(), n);
                    ffi::free_fmu_state::<M>(c, &mut snap);
                }
                ffi::deserialize_fmu_state::<M>(c, buf.as_ptr(), n.max(1), &mut state)
            }
            Func::GetDirectionalDerivative => ffi::unsupported::<M>(c, f, "test"),
            Func::SetRealInputDerivatives => ffi::unsupported::<M>(c, f, "test"),
            Func::GetRealOutputDerivatives => ffi::unsupported::<M>(c, f, "test"),
            Func::DoStep => ffi::do_step::<M>(c, 0.0, 0.1, 1),
            Func::CancelStep => ffi::unsupported::<M>(c, f, "test"),
            Func::GetStatus => ffi::get_status::<M>(c, 0, &mut status),
            Func::GetRealStatus => ffi::get_real_status::<M>(c, 2, &mut real[0]),
            Func::GetIntegerStatus => ffi::unsupported::<M>(c, f, "test"),
            Func::GetBooleanStatus => ffi::get_boolean_status::<M>(c, 3, &mut boo[0]),
            Func::GetStringStatus => ffi::unsupported::<M>(c, f, "test"),
        }
    }
}

/// Functions that answer fmi2Error by design even where they may be called.
fn always_unsupported(f: Func) -> bool {
    matches!(
        f,
        Func::GetDirectionalDerivative
            | Func::SetRealInputDerivatives
            | Func::GetRealOutputDerivatives
            | Func::CancelStep
            | Func::GetIntegerStatus
            | Func::GetStringStatus
    )
}

#[test]
fn every_function_in_every_state_answers_as_the_table_says() {
    let mut checked = 0;
    for f in Func::ALL {
        for s in CallState::ALL {
            let env = Env::new();
            let c = unsafe { into_state(&env, s) };
            env.clear();
            let r = unsafe { call(f, c) };
            let illegal = env.any("illegal call sequence");
            if f.allowed_in(s) {
                assert!(
                    !illegal,
                    "{} in {s:?} was refused as illegal: {:?}",
                    f.c_name(),
                    env.messages()
                );
                if !always_unsupported(f) {
                    assert!(
                        r == OK || r == DISCARD,
                        "{} in {s:?} returned {r}: {:?}",
                        f.c_name(),
                        env.messages()
                    );
                } else {
                    assert_eq!(r, ERROR, "{} is unsupported", f.c_name());
                    assert!(env.any("not supported"), "{}: {:?}", f.c_name(), env.messages());
                }
            } else {
                assert_eq!(r, ERROR, "{} in {s:?} should be refused", f.c_name());
                assert!(
                    illegal,
                    "{} in {s:?}: no 'illegal call sequence' log: {:?}",
                    f.c_name(),
                    env.messages()
                );
            }
            if f != Func::FreeInstance {
                unsafe { ffi::free_instance::<M>(c) };
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 31 * 7);
}

#[test]
fn an_error_leaves_reset_and_free() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::Error) };
    unsafe {
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), ERROR);
        assert_eq!(ffi::reset::<M>(c), OK);
        init(c);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn wrong_guid_returns_null_with_a_log_line() {
    let env = Env::new();
    let name = CString::new("x").unwrap();
    let bad = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let c = unsafe {
        ffi::instantiate::<M>(
            name.as_ptr(),
            1,
            bad.as_ptr(),
            std::ptr::null(),
            &*env.callbacks,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(env.any("GUID"), "{:?}", env.messages());
}

#[test]
fn model_exchange_and_empty_names_are_refused() {
    let env = Env::new();
    let name = CString::new("x").unwrap();
    let empty = CString::new("").unwrap();
    unsafe {
        assert!(ffi::instantiate::<M>(
            name.as_ptr(),
            0,
            guid().as_ptr(),
            std::ptr::null(),
            &*env.callbacks,
            0,
            0
        )
        .is_null());
        assert!(ffi::instantiate::<M>(
            empty.as_ptr(),
            1,
            guid().as_ptr(),
            std::ptr::null(),
            &*env.callbacks,
            0,
            0
        )
        .is_null());
    }
}

#[test]
fn nan_and_infinite_inputs_are_refused_naming_the_variable_and_nothing_is_applied() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let env = Env::new();
        let c = unsafe { into_state(&env, CallState::InitializationMode) };
        let r = [vr("gain"), vr("u")];
        let v = [7.0, bad];
        unsafe {
            assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 2, v.as_ptr()), ERROR);
            assert!(env.any("\"u\"") || env.any("u = "), "{:?}", env.messages());
            assert!(
                env.messages().iter().any(|m| m.contains("u = ") && m.contains("not finite")),
                "{:?}",
                env.messages()
            );
            // The batch is refused whole: gain keeps its start value.
            assert_eq!(ffi::reset::<M>(c), OK);
            ffi::free_instance::<M>(c);
        }
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    let r = [vr("gain"), vr("u")];
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 2, [7.0, f64::NAN].as_ptr()), ERROR);
        // After the error only reset is left; outputs were not touched by the refused batch.
        assert_eq!(ffi::reset::<M>(c), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(get_real(c, "gain"), 1.0);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn out_of_range_parameters_and_fixed_parameters_after_init_are_refused() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    let r = [vr("k")];
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 1, [11.0].as_ptr()), ERROR);
        assert!(env.any("k = 11 is above its maximum 10"), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 1, [3.0].as_ptr()), ERROR);
        assert!(env.any("cannot set \"k\""), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
    // A tunable parameter may change between steps; an output never.
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::set_real::<M>(c, [vr("gain")].as_ptr(), 1, [3.0].as_ptr()), OK);
        assert_eq!(ffi::set_real::<M>(c, [vr("x")].as_ptr(), 1, [3.0].as_ptr()), ERROR);
        ffi::free_instance::<M>(c);
    }
    // Wrong type and unknown value reference.
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::set_integer::<M>(c, [vr("u")].as_ptr(), 1, [3].as_ptr()), ERROR);
        assert!(env.any("not Integer"), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::get_real::<M>(c, [9999].as_ptr(), 1, [0.0].as_mut_ptr()), ERROR);
        assert!(env.any("unknown value reference 9999"), "{:?}", env.messages());
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn zero_length_calls_with_null_arrays_are_ok() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(ffi::get_real::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        assert_eq!(ffi::set_real::<M>(c, std::ptr::null(), 0, std::ptr::null()), OK);
        assert_eq!(ffi::get_integer::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        assert_eq!(ffi::get_boolean::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        assert_eq!(ffi::get_string::<M>(c, std::ptr::null(), 0, std::ptr::null_mut()), OK);
        // A null array with a non-zero count is an error, not a crash.
        assert_eq!(ffi::get_real::<M>(c, std::ptr::null(), 1, std::ptr::null_mut()), ERROR);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn an_injected_panic_gives_fatal_and_a_log_message() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        assert_eq!(set_bool(c, "panicNow", true), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), FATAL);
        assert!(env.any("injected panic for the test"), "{:?}", env.messages());
        // The log line says where; nothing went to stderr (the FMU's panic hook).
        assert!(
            env.messages()
                .iter()
                .any(|m| m.contains("injected panic for the test at ") && m.contains("layer.rs:")),
            "{:?}",
            env.messages()
        );
        // Only free is left.
        assert_eq!(ffi::reset::<M>(c), ERROR);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn do_step_checks_the_communication_point_the_step_size_and_the_stop_time() {
    for (t, h, needle) in [
        (0.5, 0.1, "does not match"),
        (0.0, 0.0, "must be positive"),
        (0.0, -1.0, "must be positive"),
        (0.0, 2.0, "passes the stop time"),
    ] {
        let env = Env::new();
        let c = instantiate(&env);
        unsafe {
            assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 1, 1.0), OK);
            assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::do_step::<M>(c, t, h, 1), ERROR, "{needle}");
            assert!(env.any(needle), "{:?}", env.messages());
            ffi::free_instance::<M>(c);
        }
    }
    // Ten steps of 0.1 end exactly on the stop time 1.0.
    let env = Env::new();
    let c = instantiate(&env);
    unsafe {
        assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 1, 1.0), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(ffi::do_step::<M>(c, t, 0.1, 1), OK);
            t += 0.1;
        }
        let mut last = 0.0;
        assert_eq!(ffi::get_real_status::<M>(c, 2, &mut last), OK);
        assert_eq!(last, 1.0, "the clock is origin + n*h, not a running sum");
        ffi::free_instance::<M>(c);
    }
}

unsafe fn run_steps(c: fmi2Component, t0: f64, n: usize) -> Vec<f64> {
    let mut out = Vec::new();
    for i in 0..n {
        let t = t0 + i as f64 * 0.1;
        let r = [vr("u")];
        unsafe {
            assert_eq!(ffi::set_real::<M>(c, r.as_ptr(), 1, [(t * 0.3).cos()].as_ptr()), OK);
            assert_eq!(ffi::do_step::<M>(c, t, 0.1, 1), OK);
            out.push(get_real(c, "x"));
            out.push(get_real(c, "y"));
        }
    }
    out
}

#[test]
fn fmu_state_round_trip_continues_bit_identically() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepComplete) };
    unsafe {
        run_steps(c, 0.0, 7);
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut s), OK);
        let first = run_steps(c, 0.7, 20);
        assert_eq!(ffi::set_fmu_state::<M>(c, s), OK);
        let again = run_steps(c, 0.7, 20);
        assert_eq!(first, again);

        // Through bytes, into a second instance.
        let mut n = 0usize;
        assert_eq!(ffi::serialized_fmu_state_size::<M>(c, s, &mut n), OK);
        let mut buf = vec![0 as fmi2Byte; n];
        assert_eq!(ffi::serialize_fmu_state::<M>(c, s, buf.as_mut_ptr(), n), OK);
        let env2 = Env::new();
        let c2 = instantiate(&env2);
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::deserialize_fmu_state::<M>(c2, buf.as_ptr(), n, &mut s2), OK);
        assert_eq!(ffi::set_fmu_state::<M>(c2, s2), OK);
        let third = run_steps(c2, 0.7, 20);
        assert_eq!(first, third);
        // Corrupt bytes are refused, not trusted.
        buf[3] ^= 0x7f;
        assert_eq!(ffi::deserialize_fmu_state::<M>(c2, buf.as_ptr(), n, &mut s2), ERROR);
        ffi::free_fmu_state::<M>(c, &mut s);
        assert!(s.is_null());
        ffi::free_instance::<M>(c);
        ffi::free_instance::<M>(c2);
    }
}

#[test]
fn two_instances_on_two_threads_equal_one_alone() {
    fn one_run() -> Vec<f64> {
        let env = Env::new();
        let c = unsafe { into_state(&env, CallState::StepComplete) };
        let r = unsafe { run_steps(c, 0.0, 500) };
        unsafe { ffi::free_instance::<M>(c) };
        r
    }
    let alone = one_run();
    let a = std::thread::spawn(one_run);
    let b = std::thread::spawn(one_run);
    assert_eq!(a.join().unwrap(), alone);
    assert_eq!(b.join().unwrap(), alone);
}

#[test]
fn strings_are_copied_in_and_out() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    let r = [vr("label")];
    unsafe {
        {
            let s = CString::new("hello").unwrap();
            assert_eq!(ffi::set_string::<M>(c, r.as_ptr(), 1, [s.as_ptr()].as_ptr()), OK);
        } // the caller's string is gone now
        let mut out: [fmi2String; 1] = [std::ptr::null()];
        assert_eq!(ffi::get_string::<M>(c, r.as_ptr(), 1, out.as_mut_ptr()), OK);
        assert_eq!(CStr::from_ptr(out[0]).to_str().unwrap(), "hello");
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn debug_logging_categories_are_checked() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::Instantiated) };
    let good = CString::new("logEvents").unwrap();
    let bad = CString::new("logNothing").unwrap();
    unsafe {
        assert_eq!(ffi::set_debug_logging::<M>(c, 1, 1, [good.as_ptr()].as_ptr()), OK);
        assert_eq!(ffi::set_debug_logging::<M>(c, 1, 1, [bad.as_ptr()].as_ptr()), ERROR);
        assert!(env.any("unknown log category \"logNothing\""));
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn outputs_follow_inputs_in_initialization_mode_and_between_steps() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::InitializationMode) };
    unsafe {
        assert_eq!(get_real(c, "y"), 1.0); // x = 0, u = 1 (its start value)
        assert_eq!(ffi::set_real::<M>(c, [vr("u")].as_ptr(), 1, [4.0].as_ptr()), OK);
        assert_eq!(get_real(c, "y"), 4.0);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn the_model_ending_the_run_is_reported_through_discard_and_terminated() {
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::StepFailed) };
    let mut term = 0;
    let mut last = -1.0;
    unsafe {
        assert_eq!(
            ffi::get_boolean_status::<M>(c, fmi2StatusKind::fmi2Terminated as c_int, &mut term),
            OK
        );
        assert_eq!(
            ffi::get_real_status::<M>(
                c,
                fmi2StatusKind::fmi2LastSuccessfulTime as c_int,
                &mut last
            ),
            OK
        );
        assert_eq!(term, 1);
        assert_eq!(last, 0.1);
        assert_eq!(ffi::terminate::<M>(c), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn the_guid_follows_the_variables() {
    let info = M::info();
    let xml = info.model_description();
    assert!(xml.contains(&info.guid));
    let mut b = ModelBuilder::new("LayerTest", "integrator test model", "2026-12-12T00:00:00Z");
    b.real("u").input(1.0).desc("input").add();
    let other = b.finish();
    assert_ne!(other.guid, info.guid);
    let mut b = ModelBuilder::new("LayerTest", "integrator test model", "2026-12-12T00:00:00Z");
    b.real("u").input(1.0).desc("input").add();
    assert_eq!(b.finish().guid, other.guid, "the GUID is a function of the description");
    let _ = (
        vars().u,
        vars().k,
        vars().gain,
        vars().n,
        vars().panic_now,
        vars().stop_now,
        vars().label,
        vars().x,
        vars().y,
    );
}

unsafe fn set_reals(c: fmi2Component, names: &[&str], values: &[f64]) -> c_int {
    let r: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    unsafe { ffi::set_real::<M>(c, r.as_ptr(), r.len(), values.as_ptr()) }
}

unsafe fn try_get_real(c: fmi2Component, name: &str) -> (c_int, f64) {
    let r = [vr(name)];
    let mut v = [0.0f64];
    let s = unsafe { ffi::get_real::<M>(c, r.as_ptr(), 1, v.as_mut_ptr()) };
    (s, v[0])
}

#[test]
fn the_error_state_allows_what_fmi2_allows_there() {
    // FMI 2.0.4 §4.2.4, the error column of the Co-Simulation table: the getters and
    // fmi2GetFMUstate (for debugging), the other FMU-state functions, debug logging, reset
    // and free; not fmi2Terminate, the setters, fmi2DoStep nor the status functions.
    let allowed = [
        Func::SetDebugLogging,
        Func::FreeInstance,
        Func::Reset,
        Func::GetReal,
        Func::GetInteger,
        Func::GetBoolean,
        Func::GetString,
        Func::GetFMUstate,
        Func::SetFMUstate,
        Func::FreeFMUstate,
        Func::SerializedFMUstateSize,
        Func::SerializeFMUstate,
        Func::DeSerializeFMUstate,
        Func::GetDirectionalDerivative,
        Func::GetRealOutputDerivatives,
    ];
    for f in Func::ALL {
        assert_eq!(
            f.allowed_in(CallState::Error),
            allowed.contains(&f),
            "{} after an error",
            f.c_name()
        );
    }
    let env = Env::new();
    let c = unsafe { into_state(&env, CallState::Error) };
    env.clear();
    unsafe {
        assert_eq!(ffi::terminate::<M>(c), ERROR);
        assert!(env.any("fmi2Terminate: illegal call sequence"), "{:?}", env.messages());
        // Values for debugging, and a state taken there that restores the error state.
        assert_eq!(try_get_real(c, "u"), (OK, 1.0));
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut state), OK);
        let mut n = 0usize;
        assert_eq!(ffi::serialized_fmu_state_size::<M>(c, state, &mut n), OK);
        let mut buf = vec![0u8; n];
        assert_eq!(
            ffi::serialize_fmu_state::<M>(c, state, buf.as_mut_ptr() as *mut fmi2Byte, n),
            OK
        );
        let mut back: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            ffi::deserialize_fmu_state::<M>(c, buf.as_ptr() as *const fmi2Byte, n, &mut back),
            OK,
            "{:?}",
            env.messages()
        );
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut back), OK);
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut state), OK);
        assert_eq!(ffi::set_debug_logging::<M>(c, 1, 0, std::ptr::null()), OK);
        assert_eq!(ffi::reset::<M>(c), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn a_saved_state_rolls_an_error_back() {
    let env = Env::new();
    let c = instantiate(&env);
    unsafe {
        init(c);
        let mut saved: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(ffi::get_fmu_state::<M>(c, &mut saved), OK);
        assert_eq!(set_reals(c, &["u"], &[f64::NAN]), ERROR);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), ERROR);
        assert_eq!(ffi::set_fmu_state::<M>(c, saved), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), OK);
        assert_eq!(ffi::free_fmu_state::<M>(c, &mut saved), OK);
        ffi::free_instance::<M>(c);
    }
}

#[test]
fn no_getter_returns_a_non_finite_value_with_ok_after_the_step_that_made_it() {
    // gain · u overflows: the step's outputs are not finite, and the step fails. Neither
    // fmi2Terminate nor a getter may then pass the NaN on with fmi2OK.
    let env = Env::new();
    let c = instantiate(&env);
    unsafe {
        init(c);
        assert_eq!(set_reals(c, &["gain", "u"], &[1e308, 1e308]), OK);
        assert_eq!(ffi::do_step::<M>(c, 0.0, 0.1, 1), ERROR);
        assert!(env.any("x = NaN is not finite"), "{:?}", env.messages());
        env.clear();
        assert_eq!(ffi::terminate::<M>(c), ERROR, "fmi2Terminate is not allowed after an error");
        let (s, _) = try_get_real(c, "x");
        assert_eq!(s, ERROR);
        assert!(env.any("fmi2GetReal: x = NaN is not finite"), "{:?}", env.messages());
        // A finite value is still read, for debugging.
        assert_eq!(try_get_real(c, "u"), (OK, 1e308));
        // Reset starts over from the start values.
        assert_eq!(ffi::reset::<M>(c), OK);
        init(c);
        assert_eq!(try_get_real(c, "x"), (OK, 0.0));
        ffi::free_instance::<M>(c);
    }
}
