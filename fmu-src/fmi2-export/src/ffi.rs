//! The `extern "C"` surface, written once for every model: null checks, pointer-to-slice
//! conversion, the call-state check and the panic guard. [`crate::export_fmu!`] exports a
//! `#[no_mangle]` function per entry point that forwards to the generic one here.
#![allow(clippy::missing_safety_doc)]

use crate::instance::{Instance, Snapshot};
use crate::log::Logger;
use crate::model::Model;
use crate::state::{CallState, Func};
use crate::uri::resource_path;
use crate::vars::VarType;
use fmi2_abi::*;
use std::cell::{Cell, RefCell};
use std::ffi::CStr;
use std::os::raw::{c_char, c_int};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    /// Depth of calls into the FMU on this thread.
    static INSIDE: Cell<u32> = const { Cell::new(0) };
    /// Where the last panic inside the FMU happened.
    static PANIC_AT: RefCell<String> = const { RefCell::new(String::new()) };
}

/// A panic inside an FMU call must not print to stderr (an FMU talks only through the
/// logger): this hook keeps the location for the log line instead, and leaves panics
/// elsewhere to the previous hook. A cdylib carries its own copy of std, so this touches
/// only the FMU's own panics, never the host's.
fn install_panic_hook() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if INSIDE.with(|c| c.get()) > 0 {
                let at = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
                PANIC_AT.with(|p| *p.borrow_mut() = at);
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `f` marked as inside the FMU, catching any panic.
fn guarded<T>(f: impl FnOnce() -> T) -> std::thread::Result<T> {
    INSIDE.with(|c| c.set(c.get() + 1));
    let r = catch_unwind(AssertUnwindSafe(f));
    INSIDE.with(|c| c.set(c.get().saturating_sub(1)));
    r
}

const OK: c_int = fmi2Status::fmi2OK as c_int;
const ERROR: c_int = fmi2Status::fmi2Error as c_int;
const FATAL: c_int = fmi2Status::fmi2Fatal as c_int;

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// Reads a C string; `None` for NULL or invalid UTF-8.
unsafe fn str_arg(p: fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller passes a NUL-terminated string (FMI 2.0 §2.1.2).
    unsafe { CStr::from_ptr(p) }.to_str().ok().map(str::to_string)
}

/// A slice from a pointer and a length; a NULL pointer is fine when the length is zero.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees `n` readable elements at `p` (FMI 2.0 §2.1.7).
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees `n` writable elements at `p`.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// Runs `body` on the instance behind `c` after checking that `func` may be called in its
/// state. Any fmi2Error moves the instance to the error state and any fmi2Fatal or panic
/// to the fatal state.
unsafe fn with_instance<M: Model>(c: fmi2Component, func: Func, body: impl FnOnce(&mut Instance<M>) -> fmi2Status) -> c_int {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is a pointer this layer returned from fmi2Instantiate
    // and that has not been freed (the caller's duty under FMI 2.0).
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    let state = inst.state();
    if !func.allowed_in(state) {
        inst.logger.error(&format!("{}: illegal call sequence: not allowed in state {:?}", func.c_name(), state));
        if state != CallState::Fatal {
            inst.sim.state = CallState::Error;
        }
        return ERROR;
    }
    inst.logger.call(func.c_name());
    let r = guarded(|| body(&mut *inst));
    match r {
        Ok(s) => {
            match s {
                fmi2Status::fmi2Error => inst.sim.state = CallState::Error,
                fmi2Status::fmi2Fatal => inst.sim.state = CallState::Fatal,
                _ => {}
            }
            s as c_int
        }
        Err(p) => {
            let at = PANIC_AT.with(|a| std::mem::take(&mut *a.borrow_mut()));
            let msg = format!("{}{at}", panic_text(&*p));
            // The logger itself may have panicked; a second panic must not escape either.
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.fatal(&format!("{}: internal error (panic): {msg}", func.c_name()))));
            inst.sim.state = CallState::Fatal;
            FATAL
        }
    }
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: c_int,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    install_panic_hook();
    let r = guarded(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: checked non-null; the struct is valid for the call (FMI 2.0 §2.1.5), and
        // copied so the environment's copy may go away afterwards.
        let cb = unsafe { *functions };
        let name = unsafe { str_arg(instance_name) }.unwrap_or_default();
        let logger = Logger::new(cb.logger, cb.componentEnvironment, &name, logging_on != 0);
        let info = M::info();
        if name.is_empty() {
            logger.error("fmi2Instantiate: instanceName must be a non-empty string");
            return std::ptr::null_mut();
        }
        if fmu_type != fmi2Type::fmi2CoSimulation as c_int {
            logger.error(&format!("fmi2Instantiate: {} supports Co-Simulation only (fmuType = {fmu_type})", info.model_identifier));
            return std::ptr::null_mut();
        }
        let given = unsafe { str_arg(guid) }.unwrap_or_default();
        if given != info.guid {
            logger.error(&format!("fmi2Instantiate: GUID {given} does not match {} of this binary of {}", info.guid, info.model_identifier));
            return std::ptr::null_mut();
        }
        let resources = unsafe { str_arg(resource_location) }.and_then(|u| match resource_path(&u) {
            Ok(p) => Some(p),
            Err(e) => {
                logger.warning(&format!("fmi2Instantiate: resource location ignored: {e}"));
                None
            }
        });
        let inst = Box::new(Instance::<M>::new(logger, resources));
        Box::into_raw(inst) as fmi2Component
    });
    r.unwrap_or(std::ptr::null_mut())
}

pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = guarded(|| {
        // SAFETY: `c` came from fmi2Instantiate and is freed exactly once (caller's duty).
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    });
}

pub unsafe fn set_debug_logging<M: Model>(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SetDebugLogging, |i| {
            let Some(cats) = slice(cats, n) else {
                return i.fail("fmi2SetDebugLogging: categories is NULL");
            };
            if n == 0 {
                i.logger.set_debug(on != 0);
                return fmi2Status::fmi2OK;
            }
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                match str_arg(p) {
                    Some(s) => names.push(s),
                    None => return i.fail("fmi2SetDebugLogging: a category is NULL"),
                }
            }
            match i.logger.set_categories(on != 0, &names) {
                Ok(()) => fmi2Status::fmi2OK,
                Err(e) => i.fail(&format!("fmi2SetDebugLogging: {e}")),
            }
        })
    }
}

pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tol_defined: fmi2Boolean,
    tol: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SetupExperiment, |i| {
            i.setup_experiment((tol_defined != 0).then_some(tol), start, (stop_defined != 0).then_some(stop))
        })
    }
}

pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> c_int {
    unsafe { with_instance::<M>(c, Func::EnterInitializationMode, |i| i.enter_initialization_mode()) }
}

pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> c_int {
    unsafe { with_instance::<M>(c, Func::ExitInitializationMode, |i| i.exit_initialization_mode()) }
}

pub unsafe fn terminate<M: Model>(c: fmi2Component) -> c_int {
    unsafe { with_instance::<M>(c, Func::Terminate, |i| i.terminate()) }
}

pub unsafe fn reset<M: Model>(c: fmi2Component) -> c_int {
    unsafe { with_instance::<M>(c, Func::Reset, |i| i.reset()) }
}

macro_rules! getter {
    ($fname:ident, $func:expr, $cname:literal, $ty:ty, $vt:expr, $read:expr) => {
        pub unsafe fn $fname<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, out: *mut $ty) -> c_int {
            unsafe {
                with_instance::<M>(c, $func, |i| {
                    let (Some(vr), Some(out)) = (slice(vr, n), slice_mut(out, n)) else {
                        return i.fail(concat!($cname, ": NULL array with nvr > 0"));
                    };
                    i.get(vr, out, $vt, $cname, $read)
                })
            }
        }
    };
}

getter!(get_real, Func::GetReal, "fmi2GetReal", fmi2Real, VarType::Real, |v, s| v.reals[s]);
getter!(get_integer, Func::GetInteger, "fmi2GetInteger", fmi2Integer, VarType::Integer, |v, s| v.ints[s]);
getter!(get_boolean, Func::GetBoolean, "fmi2GetBoolean", fmi2Boolean, VarType::Boolean, |v, s| v.bools[s] as fmi2Boolean);

pub unsafe fn get_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, out: *mut fmi2String) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::GetString, |i| {
            let (Some(vr), Some(out)) = (slice(vr, n), slice_mut(out, n)) else {
                return i.fail("fmi2GetString: NULL array with nvr > 0");
            };
            match i.get_strings(vr) {
                Ok(ptrs) => {
                    out.copy_from_slice(&ptrs);
                    fmi2Status::fmi2OK
                }
                Err(s) => s,
            }
        })
    }
}

pub unsafe fn set_real<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SetReal, |i| {
            let (Some(vr), Some(v)) = (slice(vr, n), slice(v, n)) else {
                return i.fail("fmi2SetReal: NULL array with nvr > 0");
            };
            i.set(vr, v, "fmi2SetReal")
        })
    }
}

pub unsafe fn set_integer<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SetInteger, |i| {
            let (Some(vr), Some(v)) = (slice(vr, n), slice(v, n)) else {
                return i.fail("fmi2SetInteger: NULL array with nvr > 0");
            };
            i.set(vr, v, "fmi2SetInteger")
        })
    }
}

pub unsafe fn set_boolean<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SetBoolean, |i| {
            let (Some(vr), Some(v)) = (slice(vr, n), slice(v, n)) else {
                return i.fail("fmi2SetBoolean: NULL array with nvr > 0");
            };
            let b: Vec<bool> = v.iter().map(|&x| x != 0).collect();
            i.set(vr, &b, "fmi2SetBoolean")
        })
    }
}

pub unsafe fn set_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SetString, |i| {
            let (Some(vr), Some(v)) = (slice(vr, n), slice(v, n)) else {
                return i.fail("fmi2SetString: NULL array with nvr > 0");
            };
            let mut s = Vec::with_capacity(n);
            for &p in v {
                match str_arg(p) {
                    Some(x) => s.push(x),
                    None => return i.fail("fmi2SetString: NULL or non-UTF-8 string"),
                }
            }
            i.set_strings(vr, &s)
        })
    }
}

pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::GetFMUstate, |i| {
            if state.is_null() {
                return i.fail("fmi2GetFMUstate: FMUstate is NULL");
            }
            let snap = i.snapshot();
            if (*state).is_null() {
                *state = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
            } else {
                // SAFETY: a non-null state is one this layer handed out and not yet freed.
                *(*state as *mut Snapshot<M>) = snap;
            }
            fmi2Status::fmi2OK
        })
    }
}

pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SetFMUstate, |i| {
            if state.is_null() {
                return i.fail("fmi2SetFMUstate: FMUstate is NULL");
            }
            // SAFETY: a state this layer handed out for this model type.
            let snap = &*(state as *const Snapshot<M>);
            i.restore(snap);
            fmi2Status::fmi2OK
        })
    }
}

pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::FreeFMUstate, |_i| {
            if !state.is_null() && !(*state).is_null() {
                // SAFETY: freed once; the pointer is cleared as the standard asks.
                drop(Box::from_raw(*state as *mut Snapshot<M>));
                *state = std::ptr::null_mut();
            }
            fmi2Status::fmi2OK
        })
    }
}

pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SerializedFMUstateSize, |i| {
            if state.is_null() || size.is_null() {
                return i.fail("fmi2SerializedFMUstateSize: NULL argument");
            }
            let snap = &*(state as *const Snapshot<M>);
            match i.serialize(snap) {
                Ok(b) => {
                    *size = b.len();
                    fmi2Status::fmi2OK
                }
                Err(e) => i.fail(&e),
            }
        })
    }
}

pub unsafe fn serialize_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate, out: *mut fmi2Byte, size: usize) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::SerializeFMUstate, |i| {
            if state.is_null() || out.is_null() {
                return i.fail("fmi2SerializeFMUstate: NULL argument");
            }
            let snap = &*(state as *const Snapshot<M>);
            match i.serialize(snap) {
                Ok(b) if b.len() <= size => {
                    std::ptr::copy_nonoverlapping(b.as_ptr() as *const fmi2Byte, out, b.len());
                    fmi2Status::fmi2OK
                }
                Ok(b) => i.fail(&format!("fmi2SerializeFMUstate: buffer of {size} bytes is smaller than the {} needed", b.len())),
                Err(e) => i.fail(&e),
            }
        })
    }
}

pub unsafe fn deserialize_fmu_state<M: Model>(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::DeSerializeFMUstate, |i| {
            let (Some(b), false) = (slice(bytes as *const u8, size), state.is_null()) else {
                return i.fail("fmi2DeSerializeFMUstate: NULL argument");
            };
            match i.deserialize(b) {
                Ok(snap) => {
                    if (*state).is_null() {
                        *state = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
                    } else {
                        *(*state as *mut Snapshot<M>) = snap;
                    }
                    fmi2Status::fmi2OK
                }
                Err(e) => i.fail(&e),
            }
        })
    }
}

/// The answer of every optional function this layer does not provide.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, func: Func, why: &str) -> c_int {
    unsafe { with_instance::<M>(c, func, |i| i.fail(&format!("{}: not supported: {why}", func.c_name()))) }
}

pub unsafe fn do_step<M: Model>(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> c_int {
    unsafe { with_instance::<M>(c, Func::DoStep, |i| i.do_step(t, h)) }
}

pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: c_int, out: *mut c_int) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::GetStatus, |i| {
            if out.is_null() {
                return i.fail("fmi2GetStatus: value is NULL");
            }
            if kind == fmi2StatusKind::fmi2DoStepStatus as c_int {
                // Steps complete synchronously: there is never a step in progress to report.
                *out = OK;
                return fmi2Status::fmi2OK;
            }
            i.fail(&format!("fmi2GetStatus: status kind {kind} is not provided"))
        })
    }
}

pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: c_int, out: *mut fmi2Real) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::GetRealStatus, |i| {
            if out.is_null() {
                return i.fail("fmi2GetRealStatus: value is NULL");
            }
            if kind == fmi2StatusKind::fmi2LastSuccessfulTime as c_int {
                *out = i.last_successful_time();
                return fmi2Status::fmi2OK;
            }
            i.fail(&format!("fmi2GetRealStatus: status kind {kind} is not provided"))
        })
    }
}

pub unsafe fn get_boolean_status<M: Model>(c: fmi2Component, kind: c_int, out: *mut fmi2Boolean) -> c_int {
    unsafe {
        with_instance::<M>(c, Func::GetBooleanStatus, |i| {
            if out.is_null() {
                return i.fail("fmi2GetBooleanStatus: value is NULL");
            }
            if kind == fmi2StatusKind::fmi2Terminated as c_int {
                *out = i.terminated_by_model() as fmi2Boolean;
                return fmi2Status::fmi2OK;
            }
            i.fail(&format!("fmi2GetBooleanStatus: status kind {kind} is not provided"))
        })
    }
}
