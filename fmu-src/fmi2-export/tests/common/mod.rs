//! The test model of the layer's C-surface tests (`call_states`, `values`,
//! `states_and_threads`), the logging environment and the helpers they share.

// Test helpers unwrap too: a panic there is the failure report. Each test binary uses
// some of the helpers.
#![allow(clippy::unwrap_used, dead_code)]

pub use fmi2_export::ffi;
pub use fmi2_export::fmi2_abi::*;
pub use fmi2_export::state::{CallState, Func2};
pub use fmi2_export::{
    BoolVar, Ctx, IntVar, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, StrVar,
    Values,
};
pub use serde::{Deserialize, Serialize};
pub use std::ffi::{c_void, CStr, CString};
pub use std::os::raw::{c_char, c_int};
pub use std::sync::{Mutex, OnceLock};

pub struct Vars {
    pub u: RealVar,
    pub k: RealVar,
    pub gain: RealVar,
    pub n: IntVar,
    pub panic_now: BoolVar,
    pub stop_now: BoolVar,
    pub label: StrVar,
    pub x: RealVar,
    pub y: RealVar,
    pub z: RealVar,
}

thread_local! {
    /// How often this thread's instances computed their on-demand output `z`.
    pub static ON_DEMAND_CALLS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

pub fn built() -> &'static (ModelInfo, Vars) {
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
            z: b.real("z").output().on_demand().desc("2 x / (u - 3), computed when read").add(),
        };
        (b.finish(), v)
    })
}

#[derive(Clone, Serialize, Deserialize)]
pub struct Integrator {
    pub x: f64,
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
    fn on_demand_outputs(&self, v: &mut Values) {
        let b = &built().1;
        ON_DEMAND_CALLS.with(|c| c.set(c.get() + 1));
        v.set_real(b.z, 2.0 * self.x / (v.real(b.u) - 3.0));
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

pub struct Log {
    pub lines: Mutex<Vec<(c_int, String, String)>>,
}

pub unsafe extern "C" fn sink(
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

pub struct Env {
    pub log: Box<Log>,
    pub sink: Box<LogSink>,
    pub callbacks: Box<fmi2CallbackFunctions>,
}

impl Env {
    pub fn new() -> Env {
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
    pub fn messages(&self) -> Vec<String> {
        self.log.lines.lock().unwrap().iter().map(|l| l.2.clone()).collect()
    }
    pub fn clear(&self) {
        self.log.lines.lock().unwrap().clear();
    }
    pub fn any(&self, needle: &str) -> bool {
        self.messages().iter().any(|m| m.contains(needle))
    }
}

pub type M = Integrator;

pub fn guid() -> CString {
    CString::new(M::info().guid.clone()).unwrap()
}

pub fn instantiate(env: &Env) -> fmi2Component {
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

pub const OK: c_int = 0;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;

pub fn vars() -> &'static Vars {
    &built().1
}
pub fn vr(name: &str) -> u32 {
    M::info().by_name(name).unwrap().vr
}

pub unsafe fn init(c: fmi2Component) {
    unsafe {
        assert_eq!(ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
        assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
    }
}

pub unsafe fn set_bool(c: fmi2Component, name: &str, v: bool) -> c_int {
    let r = [vr(name)];
    let b = [v as fmi2Boolean];
    unsafe { ffi::set_boolean::<M>(c, r.as_ptr(), 1, b.as_ptr()) }
}

pub unsafe fn get_real(c: fmi2Component, name: &str) -> f64 {
    let r = [vr(name)];
    let mut v = [f64::NAN];
    unsafe { assert_eq!(ffi::get_real::<M>(c, r.as_ptr(), 1, v.as_mut_ptr()), OK) };
    v[0]
}

/// Brings a fresh instance into state `s`.
pub unsafe fn into_state(env: &Env, s: CallState) -> fmi2Component {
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
pub unsafe fn call(f: Func2, c: fmi2Component) -> c_int {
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
            Func2::SetDebugLogging => ffi::set_debug_logging::<M>(c, 1, 0, std::ptr::null()),
            Func2::FreeInstance => {
                ffi::free_instance::<M>(c);
                OK
            }
            Func2::SetupExperiment => ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
            Func2::EnterInitializationMode => ffi::enter_initialization_mode::<M>(c),
            Func2::ExitInitializationMode => ffi::exit_initialization_mode::<M>(c),
            Func2::Terminate => ffi::terminate::<M>(c),
            Func2::Reset => ffi::reset::<M>(c),
            Func2::GetReal => ffi::get_real::<M>(c, vr_u.as_ptr(), 1, real.as_mut_ptr()),
            Func2::GetInteger => ffi::get_integer::<M>(c, vr_n.as_ptr(), 1, int.as_mut_ptr()),
            Func2::GetBoolean => ffi::get_boolean::<M>(c, vr_b.as_ptr(), 1, boo.as_mut_ptr()),
            Func2::GetString => ffi::get_string::<M>(c, vr_s.as_ptr(), 1, st.as_mut_ptr()),
            Func2::SetReal => ffi::set_real::<M>(c, vr_u.as_ptr(), 1, [0.5].as_ptr()),
            // n is a fixed parameter: settable before exitInitializationMode only, so use an
            // input for the state table and test parameters separately.
            Func2::SetInteger => ffi::set_integer::<M>(c, std::ptr::null(), 0, std::ptr::null()),
            Func2::SetBoolean => ffi::set_boolean::<M>(c, vr_b.as_ptr(), 1, [0].as_ptr()),
            Func2::SetString => ffi::set_string::<M>(c, std::ptr::null(), 0, std::ptr::null()),
            Func2::GetFMUstate => {
                let r = ffi::get_fmu_state::<M>(c, &mut state);
                if r == OK {
                    ffi::free_fmu_state::<M>(c, &mut state);
                }
                r
            }
            Func2::SetFMUstate
            | Func2::FreeFMUstate
            | Func2::SerializedFMUstateSize
            | Func2::SerializeFMUstate => {
                // Needs a state taken first; outside the allowed states the call is refused
                // before the pointer is looked at, so a dangling-free dummy suffices.
                let mut snap: fmi2FMUstate = std::ptr::null_mut();
                let allowed = f.allowed_in(CallState::Instantiated);
                let _ = allowed;
                let taken = ffi::get_fmu_state::<M>(c, &mut snap) == OK;
                let r = match f {
                    Func2::SetFMUstate => {
                        ffi::set_fmu_state::<M>(c, if taken { snap } else { 8 as fmi2FMUstate })
                    }
                    Func2::FreeFMUstate => {
                        ffi::free_fmu_state::<M>(c, if taken { &mut snap } else { &mut state })
                    }
                    Func2::SerializedFMUstateSize => ffi::serialized_fmu_state_size::<M>(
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
            Func2::DeSerializeFMUstate => {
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
            Func2::GetDirectionalDerivative => ffi::unsupported::<M>(c, f, "test"),
            Func2::SetRealInputDerivatives => ffi::unsupported::<M>(c, f, "test"),
            Func2::GetRealOutputDerivatives => ffi::unsupported::<M>(c, f, "test"),
            Func2::DoStep => ffi::do_step::<M>(c, 0.0, 0.1, 1),
            Func2::CancelStep => ffi::unsupported::<M>(c, f, "test"),
            Func2::GetStatus => ffi::get_status::<M>(c, 0, &mut status),
            Func2::GetRealStatus => ffi::get_real_status::<M>(c, 2, &mut real[0]),
            Func2::GetIntegerStatus => ffi::unsupported::<M>(c, f, "test"),
            Func2::GetBooleanStatus => ffi::get_boolean_status::<M>(c, 3, &mut boo[0]),
            Func2::GetStringStatus => ffi::unsupported::<M>(c, f, "test"),
        }
    }
}

/// Functions that answer fmi2Error by design even where they may be called.
pub fn always_unsupported(f: Func2) -> bool {
    matches!(
        f,
        Func2::GetDirectionalDerivative
            | Func2::SetRealInputDerivatives
            | Func2::GetRealOutputDerivatives
            | Func2::CancelStep
            | Func2::GetIntegerStatus
            | Func2::GetStringStatus
    )
}

pub unsafe fn run_steps(c: fmi2Component, t0: f64, n: usize) -> Vec<f64> {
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

pub unsafe fn set_reals(c: fmi2Component, names: &[&str], values: &[f64]) -> c_int {
    let r: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    unsafe { ffi::set_real::<M>(c, r.as_ptr(), r.len(), values.as_ptr()) }
}

pub unsafe fn try_get_real(c: fmi2Component, name: &str) -> (c_int, f64) {
    let r = [vr(name)];
    let mut v = [0.0f64];
    let s = unsafe { ffi::get_real::<M>(c, r.as_ptr(), 1, v.as_mut_ptr()) };
    (s, v[0])
}
