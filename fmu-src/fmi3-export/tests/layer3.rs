//! The FMI 3.0 layer's own rules, called as an importer calls them: start values read
//! before initialization, an error rolled back to a saved state, a model that ends the run
//! reported with terminateSimulation on fmi3OK, and logging off meaning only errors.

use fmi3_export::ffi;
use fmi_export_core::calls;
use fmi_export_core::state::Func2;
use fmi_export_core::{
    Ctx, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, Values,
};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_void};
use std::sync::OnceLock;

struct Vars {
    u: RealVar,
    k: RealVar,
    stop_at: RealVar,
    y: RealVar,
}

fn built() -> &'static (ModelInfo, Vars) {
    static B: OnceLock<(ModelInfo, Vars)> = OnceLock::new();
    B.get_or_init(|| {
        let mut b =
            ModelBuilder::new("Gain3", "y = k u, ending the run at stopAt", "2026-12-23T00:00:00Z");
        let v = Vars {
            u: b.real("u").input(0.0).add(),
            k: b.real("k").parameter(2.0).add(),
            stop_at: b.real("stopAt").parameter(1.0).add(),
            y: b.real("y").output().add(),
        };
        (b.finish(), v)
    })
}

#[derive(Clone, Serialize, Deserialize)]
struct Gain {
    t: f64,
}

impl Model for Gain {
    fn info() -> &'static ModelInfo {
        &built().0
    }
    fn new() -> Self {
        Gain { t: 0.0 }
    }
    fn initialize(&mut self, _v: &Values, t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
        self.t = t0;
        Ok(())
    }
    fn outputs(&self, v: &mut Values) {
        let x = &built().1;
        v.set_real(x.y, v.real(x.k) * v.real(x.u));
    }
    fn step(&mut self, v: &Values, t: f64, h: f64, _ctx: &Ctx) -> Result<StepOutcome, ModelError> {
        self.t = t + h;
        if self.t >= v.real(built().1.stop_at) - 1e-9 {
            return Ok(StepOutcome::Terminate("stopAt reached".into()));
        }
        Ok(StepOutcome::Continue)
    }
}

type M = Gain;
const OK: c_int = 0;
const ERROR: c_int = 3;

/// The importer's side: the lines logged to it.
struct Env {
    lines: RefCell<Vec<String>>,
}

unsafe extern "C" fn log(
    env: *mut c_void,
    _status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment is the test's `Env`, the message a NUL-terminated string.
    let (env, msg) = unsafe { (&*(env as *const Env), CStr::from_ptr(message)) };
    env.lines.borrow_mut().push(msg.to_string_lossy().into_owned());
}

fn instance(env: &Env, logging: bool, required: &[u32]) -> *mut c_void {
    let (name, token) =
        (c"g".to_owned(), CString::new(M::info().guid.clone()).expect("a GUID holds no NUL"));
    // SAFETY: valid strings, a valid array of `required.len()` references, our callback.
    unsafe {
        ffi::instantiate_co_simulation::<M>(
            name.as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            u8::from(logging),
            0,
            required.as_ptr(),
            required.len(),
            env as *const Env as *mut c_void,
            Some(log),
        )
    }
}

fn get(c: *mut c_void, vr: u32) -> (c_int, f64) {
    let mut x = f64::NAN;
    // SAFETY: one reference and one value.
    let s = unsafe { ffi::get_float64::<M>(c, &vr, 1, &mut x, 1) };
    (s, x)
}

fn set(c: *mut c_void, vr: u32, x: f64) -> c_int {
    // SAFETY: one reference and one value.
    unsafe { ffi::set_float64::<M>(c, &vr, 1, &x, 1) }
}

fn init(c: *mut c_void) {
    // SAFETY: an instance of M.
    unsafe {
        assert_eq!(ffi::enter_initialization_mode::<M>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(calls::exit_initialization_mode::<M>(c, Func2::ExitInitializationMode), OK);
    }
}

/// (status, terminateSimulation, lastSuccessfulTime) of one step.
fn step(c: *mut c_void, t: f64, h: f64) -> (c_int, bool, f64) {
    let (mut event, mut stop, mut early, mut last) = (1u8, 0u8, 1u8, f64::NAN);
    // SAFETY: an instance of M and writable flags.
    let s = unsafe { ffi::do_step::<M>(c, t, h, &mut event, &mut stop, &mut early, &mut last) };
    if s == OK {
        assert_eq!((event, early), (0, 0));
    }
    (s, stop != 0, last)
}

/// The value reference of a variable.
fn vr(name: &str) -> u32 {
    M::info().by_name(name).expect("a variable of the test model").vr
}

fn free(c: *mut c_void) {
    // SAFETY: an instance of M, freed once.
    unsafe { calls::free_instance::<M>(c) }
}

#[test]
fn start_values_and_the_time_are_read_before_initialization() {
    let env = Env { lines: RefCell::new(vec![]) };
    let c = instance(&env, false, &[]);
    assert!(!c.is_null());
    let k = vr("k");
    assert_eq!(get(c, k), (OK, 2.0));
    assert_eq!(set(c, k, 3.0), OK);
    assert_eq!(get(c, k), (OK, 3.0));
    assert_eq!(get(c, fmi3_export::xml::TIME_VR), (OK, 0.0));
    init(c);
    assert_eq!(get(c, vr("y")), (OK, 0.0));
    free(c);
}

#[test]
fn an_error_is_rolled_back_to_a_saved_state() {
    let env = Env { lines: RefCell::new(vec![]) };
    let c = instance(&env, false, &[]);
    assert_eq!(set(c, vr("stopAt"), 100.0), OK);
    init(c);
    assert_eq!(set(c, vr("u"), 1.5), OK);
    assert_eq!(step(c, 0.0, 0.1).0, OK);
    let mut saved: *mut c_void = std::ptr::null_mut();
    // SAFETY: an instance of M and a writable handle.
    assert_eq!(unsafe { ffi::get_fmu_state::<M>(c, &mut saved) }, OK);
    assert_eq!(set(c, vr("u"), f64::NAN), ERROR);
    assert!(
        env.lines.borrow().iter().any(|l| l.contains("fmi3SetFloat64") && l.contains("not finite")),
        "{:?}",
        env.lines.borrow()
    );
    // After the error: values may be read (for debugging) and the saved state restored.
    assert_eq!(get(c, vr("y")), (OK, 3.0));
    assert_eq!(step(c, 0.1, 0.1).0, ERROR, "no step in the error state");
    // SAFETY: the state this instance handed out.
    assert_eq!(unsafe { ffi::set_fmu_state::<M>(c, saved) }, OK);
    let (s, stop, last) = step(c, 0.1, 0.1);
    assert_eq!((s, stop), (OK, false));
    assert!((last - 0.2).abs() < 1e-12);
    // SAFETY: the state this instance handed out, freed once.
    assert_eq!(unsafe { ffi::free_fmu_state::<M>(c, &mut saved) }, OK);
    free(c);
}

#[test]
fn a_model_that_ends_the_run_says_so_with_terminate_simulation_on_ok() {
    let env = Env { lines: RefCell::new(vec![]) };
    let c = instance(&env, false, &[]);
    init(c);
    let mut t = 0.0;
    let mut ended = None;
    for _ in 0..20 {
        let (s, stop, last) = step(c, t, 0.25);
        assert_eq!(s, OK, "{:?}", env.lines.borrow());
        t = last;
        if stop {
            ended = Some(last);
            break;
        }
    }
    assert_eq!(ended, Some(1.0), "the model ends the run at stopAt = 1 s");
    let mut saved: *mut c_void = std::ptr::null_mut();
    // SAFETY: an instance of M and a writable handle.
    assert_eq!(unsafe { ffi::get_fmu_state::<M>(c, &mut saved) }, OK);
    assert_eq!(step(c, t, 0.25).0, ERROR, "no step after the end");
    assert!(
        env.lines
            .borrow()
            .iter()
            .any(|l| l.contains("fmi3DoStep") && l.contains("after the model ended the run")),
        "{:?}",
        env.lines.borrow()
    );
    // The refused step is an error, after which fmi3Terminate is not allowed; back in the
    // state after the end, it is.
    // SAFETY: an instance of M.
    assert_eq!(unsafe { ffi::terminate::<M>(c) }, ERROR);
    // SAFETY: the state this instance handed out.
    assert_eq!(unsafe { ffi::set_fmu_state::<M>(c, saved) }, OK);
    // SAFETY: an instance of M.
    assert_eq!(unsafe { ffi::terminate::<M>(c) }, OK);
    // SAFETY: the state this instance handed out, freed once.
    assert_eq!(unsafe { ffi::free_fmu_state::<M>(c, &mut saved) }, OK);
    free(c);
}

#[test]
fn with_logging_off_only_errors_reach_the_importer() {
    for logging in [false, true] {
        let env = Env { lines: RefCell::new(vec![]) };
        // Required intermediate variables, which the FMU does not provide: a warning.
        let c = instance(&env, logging, &[0]);
        assert!(!c.is_null());
        let warned = env.lines.borrow().iter().any(|l| l.contains("intermediate variables"));
        assert_eq!(warned, logging, "{:?}", env.lines.borrow());
        assert_eq!(set(c, vr("k"), f64::INFINITY), ERROR);
        assert!(
            env.lines.borrow().iter().any(|l| l.contains("not finite")),
            "an error is always logged"
        );
        free(c);
    }
}

#[test]
fn after_an_error_fmi3_terminate_is_refused_and_no_getter_returns_a_non_finite_value() {
    // k · u overflows: computing y fails, which FMI 3.0 makes Terminated. fmi3Terminate is
    // a call of the Initialized super state (not of Terminated), and a getter must not
    // pass the infinity on with fmi3OK.
    let env = Env { lines: RefCell::new(vec![]) };
    let c = instance(&env, false, &[]);
    assert_eq!(set(c, vr("stopAt"), 100.0), OK);
    init(c);
    assert_eq!(set(c, vr("k"), 1e308), ERROR, "a fixed parameter after initialization");
    // SAFETY: an instance of M.
    assert_eq!(unsafe { calls::reset::<M>(c, Func2::Reset) }, OK);
    assert_eq!(set(c, vr("k"), 1e308), OK);
    assert_eq!(set(c, vr("u"), 1e308), OK);
    // SAFETY: an instance of M.
    assert_eq!(unsafe { ffi::enter_initialization_mode::<M>(c, 0, 0.0, 0.0, 0, 0.0) }, OK);
    // SAFETY: an instance of M.
    assert_eq!(
        unsafe { calls::exit_initialization_mode::<M>(c, Func2::ExitInitializationMode) },
        ERROR
    );
    env.lines.borrow_mut().clear();
    // SAFETY: an instance of M.
    assert_eq!(unsafe { ffi::terminate::<M>(c) }, ERROR);
    assert!(
        env.lines.borrow().iter().any(|l| l.contains("fmi3Terminate: illegal call sequence")),
        "{:?}",
        env.lines.borrow()
    );
    assert_eq!(get(c, vr("y")).0, ERROR);
    assert!(
        env.lines.borrow().iter().any(|l| l.contains("fmi3GetFloat64: y = inf is not finite")),
        "{:?}",
        env.lines.borrow()
    );
    // Finite values are read for debugging, and reset starts over.
    assert_eq!(get(c, vr("u")), (OK, 1e308));
    // SAFETY: an instance of M.
    assert_eq!(unsafe { calls::reset::<M>(c, Func2::Reset) }, OK);
    init(c);
    assert_eq!(get(c, vr("y")), (OK, 0.0));
    free(c);
}
