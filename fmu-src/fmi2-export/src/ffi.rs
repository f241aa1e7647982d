//! The `extern "C"` surface, written once for every model: null checks, pointer-to-slice
//! conversion, the call-state check and the panic guard. [`crate::export_fmu!`] exports a
//! `#[no_mangle]` function per entry point that forwards to the generic one here.
#![allow(clippy::missing_safety_doc)]

use crate::instance::{Instance, Snapshot};
use crate::log::Logger;
use crate::model::Model;
use crate::state::{Call, CallState, Func};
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
#[doc(hidden)]
pub fn install_panic_hook() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if INSIDE.with(|c| c.get()) > 0 {
                let at = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                PANIC_AT.with(|p| *p.borrow_mut() = at);
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `f` marked as inside the FMU, catching any panic.
#[doc(hidden)]
pub fn guarded<T>(f: impl FnOnce() -> T) -> std::thread::Result<T> {
    // One look-up of the thread-local for both updates (in a shared library each costs a
    // call to the TLS resolver).
    INSIDE.with(|c| {
        c.set(c.get() + 1);
        let r = catch_unwind(AssertUnwindSafe(f));
        c.set(c.get().saturating_sub(1));
        r
    })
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
#[doc(hidden)]
pub unsafe fn str_arg(p: fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller passes a NUL-terminated string (FMI 2.0 §2.1.2).
    unsafe { CStr::from_ptr(p) }.to_str().ok().map(str::to_string)
}

/// A slice from a pointer and a length; a NULL pointer is fine when the length is zero.
#[doc(hidden)]
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees `n` readable elements at `p` (FMI 2.0 §2.1.7).
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A mutable slice from a pointer and a length, as [`slice`].
#[doc(hidden)]
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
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
#[doc(hidden)]
pub unsafe fn with_instance<M: Model>(
    c: fmi2Component,
    func: impl Call,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> c_int {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is a pointer this layer returned from fmi2Instantiate
    // and that has not been freed (the caller's duty under FMI 2.0).
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    let state = inst.state();
    if !func.allowed(state) {
        // In the error state, say how it was reached and how to leave it.
        let why = match state {
            CallState::Error => {
                " (an earlier call returned an error, which its log line explains; reset the instance or restore a saved FMU state to go on)"
            }
            CallState::Fatal => " (an earlier call returned a fatal error; only freeing the instance is allowed)",
            _ => "",
        };
        inst.logger.error(&format!(
            "{}: illegal call sequence: not allowed in state {:?}{why}",
            func.name(),
            state
        ));
        if state != CallState::Fatal {
            inst.sim.state = CallState::Error;
        }
        return ERROR;
    }
    inst.logger.call(func.name());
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
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.logger.fatal(&format!("{}: internal error (panic): {msg}", func.name()))
            }));
            inst.sim.state = CallState::Fatal;
            FATAL
        }
    }
}

/// `fmi2GetTypesPlatform`: "default".
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: "2.0".
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate` for model `M`.
///
/// # Safety
/// The pointers are NULL or valid as FMI 2.0 defines them for this call.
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
        // SAFETY: the instance name is NULL or a NUL-terminated string.
        let name = unsafe { str_arg(instance_name) }.unwrap_or_default();
        let logger = Logger::new(cb.logger, cb.componentEnvironment, &name, logging_on != 0);
        let info = M::info();
        if name.is_empty() {
            logger.error("fmi2Instantiate: instanceName must be a non-empty string");
            return std::ptr::null_mut();
        }
        if fmu_type != fmi2Type::fmi2CoSimulation as c_int {
            logger.error(&format!(
                "fmi2Instantiate: {} supports Co-Simulation only (fmuType = {fmu_type})",
                info.model_identifier
            ));
            return std::ptr::null_mut();
        }
        // SAFETY: the GUID is NULL or a NUL-terminated string (FMI 2.0 §2.1.5).
        let given = unsafe { str_arg(guid) }.unwrap_or_default();
        if given != info.guid {
            logger.error(&format!(
                "fmi2Instantiate: GUID {given} does not match {} of this binary of {}",
                info.guid, info.model_identifier
            ));
            return std::ptr::null_mut();
        }
        // SAFETY: the resource location is NULL or a NUL-terminated string.
        let resources =
            unsafe { str_arg(resource_location) }.and_then(|u| match resource_path(&u) {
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

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is NULL or an instance of `M` from [`instantiate`], not yet freed.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = guarded(|| {
        // SAFETY: `c` came from fmi2Instantiate and is freed exactly once (caller's duty).
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    });
}

// Each entry point below turns its pointer arguments into slices (or checks them for
// NULL) in the smallest unsafe blocks, then runs a safe body through `with_instance`.
// The component itself is dereferenced only there: `with_instance`'s contract is that a
// non-null `c` came from fmi2Instantiate and was not freed, which FMI 2.0 §2.1.5 makes
// the caller's duty; every call below relies on it, as `instance_call` says once.

/// Calls `with_instance` for a component the host received from fmi2Instantiate.
macro_rules! instance_call {
    ($c:expr, $func:expr, $body:expr) => {{
        // The body is bound outside the unsafe block, so its own unsafe operations stay
        // in their own blocks.
        let body = $body;
        // SAFETY: `c` is NULL or an instance this layer created and has not freed (the
        // caller's duty, FMI 2.0 §2.1.5); `with_instance` checks NULL.
        unsafe { with_instance::<M>($c, $func, body) }
    }};
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `c` is an instance of `M`; `cats` is NULL or holds `n` valid strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    cats: *const fmi2String,
) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { set_debug_logging_as::<M>(c, Func::SetDebugLogging, on, n, cats) }
}

/// `fmi2SetDebugLogging` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn set_debug_logging_as<M: Model>(
    c: fmi2Component,
    func: impl Call,
    on: fmi2Boolean,
    n: usize,
    cats: *const fmi2String,
) -> c_int {
    // SAFETY: `cats` is NULL or holds `n` string pointers (FMI 2.0 §2.1.5).
    let cats = unsafe { slice(cats, n) };
    instance_call!(c, func, |i: &mut Instance<M>| {
        let Some(cats) = cats else {
            return i.fail("fmi2SetDebugLogging: categories is NULL");
        };
        if n == 0 {
            i.logger.set_debug(on != 0);
            return fmi2Status::fmi2OK;
        }
        let mut names = Vec::with_capacity(n);
        for &p in cats {
            // SAFETY: each category is NULL or a NUL-terminated string.
            match unsafe { str_arg(p) } {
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

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tol_defined: fmi2Boolean,
    tol: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> c_int {
    instance_call!(c, Func::SetupExperiment, |i: &mut Instance<M>| {
        i.setup_experiment(
            (tol_defined != 0).then_some(tol),
            start,
            (stop_defined != 0).then_some(stop),
        )
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> c_int {
    instance_call!(c, Func::EnterInitializationMode, |i: &mut Instance<M>| i
        .enter_initialization_mode())
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> c_int {
    instance_call!(c, Func::ExitInitializationMode, |i: &mut Instance<M>| i
        .exit_initialization_mode())
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { terminate_as::<M>(c, Func::Terminate) }
}

/// `fmi2Terminate` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn terminate_as<M: Model>(c: fmi2Component, func: impl Call) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| i.terminate())
}

/// `fmi2Reset`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> c_int {
    instance_call!(c, Func::Reset, |i: &mut Instance<M>| i.reset())
}

/// "fmiXxx: NULL array with nvr > 0" for a value function.
fn null_array(func: Func) -> String {
    format!("{}: NULL array with nvr > 0", func.c_name())
}

macro_rules! getter {
    ($fname:ident, $func:expr, $ty:ty, $vt:expr, $read:expr) => {
        /// An `fmi2Get<Type>` function (Real, Integer, Boolean): the values of `n` variables.
        ///
        /// # Safety
        /// `c` is NULL or an instance of `M`; `vr` and the values hold `n` elements (or are NULL with `n` = 0).
        pub unsafe fn $fname<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            out: *mut $ty,
        ) -> c_int {
            // SAFETY: `vr` and `out` are NULL or hold `n` elements, `out` writable (FMI 2.0 §2.1.7).
            let (vr, out) = unsafe { (slice(vr, n), slice_mut(out, n)) };
            instance_call!(c, $func, |i: &mut Instance<M>| {
                let (Some(vr), Some(out)) = (vr, out) else {
                    return i.fail(&null_array($func));
                };
                i.get(vr, out, $vt, $func.c_name(), $read)
            })
        }
    };
}

getter!(get_real, Func::GetReal, fmi2Real, VarType::Real, |v, s| v.reals[s]);
getter!(get_integer, Func::GetInteger, fmi2Integer, VarType::Integer, |v, s| v.ints[s]);
getter!(get_boolean, Func::GetBoolean, fmi2Boolean, VarType::Boolean, |v, s| v.bools[s]
    as fmi2Boolean);

/// `fmi2GetString`; the strings stay valid until the next call on the instance.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `vr` and `out` hold `n` elements.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    out: *mut fmi2String,
) -> c_int {
    // SAFETY: `vr` and `out` are NULL or hold `n` elements, `out` writable (FMI 2.0 §2.1.7).
    let (vr, out) = unsafe { (slice(vr, n), slice_mut(out, n)) };
    instance_call!(c, Func::GetString, |i: &mut Instance<M>| {
        let (Some(vr), Some(out)) = (vr, out) else {
            return i.fail(&null_array(Func::GetString));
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

macro_rules! setter {
    ($fname:ident, $func:expr, $ty:ty, $convert:expr) => {
        /// An `fmi2Set<Type>` function (Real, Integer, Boolean): the values of `n` variables,
        /// every one checked before any is stored.
        ///
        /// # Safety
        /// `c` is NULL or an instance of `M`; `vr` and the values hold `n` elements (or are NULL with `n` = 0).
        pub unsafe fn $fname<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            n: usize,
            v: *const $ty,
        ) -> c_int {
            // SAFETY: `vr` and `v` are NULL or hold `n` elements (FMI 2.0 §2.1.7).
            let (vr, v) = unsafe { (slice(vr, n), slice(v, n)) };
            instance_call!(c, $func, |i: &mut Instance<M>| {
                let (Some(vr), Some(v)) = (vr, v) else {
                    return i.fail(&null_array($func));
                };
                #[allow(clippy::redundant_closure_call)]
                let values = ($convert)(v);
                i.set(vr, &*values, $func.c_name())
            })
        }
    };
}

/// Values as the model stores them: Reals and Integers as passed (no copy per call),
/// Booleans converted.
#[doc(hidden)]
pub fn as_passed<T: Clone>(v: &[T]) -> std::borrow::Cow<'_, [T]> {
    std::borrow::Cow::Borrowed(v)
}

fn booleans(v: &[fmi2Boolean]) -> std::borrow::Cow<'static, [bool]> {
    std::borrow::Cow::Owned(v.iter().map(|&x| x != 0).collect())
}

setter!(set_real, Func::SetReal, fmi2Real, as_passed);
setter!(set_integer, Func::SetInteger, fmi2Integer, as_passed);
setter!(set_boolean, Func::SetBoolean, fmi2Boolean, booleans);

/// `fmi2SetString`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `vr` and `v` hold `n` elements.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    v: *const fmi2String,
) -> c_int {
    // SAFETY: `vr` and `v` are NULL or hold `n` elements (FMI 2.0 §2.1.7).
    let (vr, v) = unsafe { (slice(vr, n), slice(v, n)) };
    instance_call!(c, Func::SetString, |i: &mut Instance<M>| {
        let (Some(vr), Some(v)) = (vr, v) else {
            return i.fail(&null_array(Func::SetString));
        };
        let mut s = Vec::with_capacity(n);
        for &p in v {
            // SAFETY: each value is NULL or a NUL-terminated string.
            match unsafe { str_arg(p) } {
                Some(x) => s.push(x),
                None => return i.fail("fmi2SetString: NULL or non-UTF-8 string"),
            }
        }
        i.set_strings(vr, &s)
    })
}

/// Stores `snap` in `*state`: a new box when `*state` is NULL, else in the state it names.
///
/// # Safety
/// `state` is non-null and writable; `*state` is NULL or a state this layer handed out
/// for model `M` and not yet freed.
unsafe fn store_state<M: Model>(state: *mut fmi2FMUstate, snap: Snapshot<M>) {
    // SAFETY: `state` is non-null and readable (this function's contract).
    let current = unsafe { *state };
    if current.is_null() {
        // SAFETY: `state` is writable (this function's contract).
        unsafe { *state = Box::into_raw(Box::new(snap)) as fmi2FMUstate };
    } else {
        // SAFETY: a non-null state is one this layer handed out for `M` and not yet freed.
        unsafe { *(current as *mut Snapshot<M>) = snap };
    }
}

/// The snapshot behind a state handle.
///
/// # Safety
/// `state` is non-null and a state this layer handed out for model `M`, not yet freed.
unsafe fn snapshot_of<'a, M: Model>(state: fmi2FMUstate) -> &'a Snapshot<M> {
    // SAFETY: this function's contract.
    unsafe { &*(state as *const Snapshot<M>) }
}

/// `fmi2GetFMUstate`: a copy of the whole instance state.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` is NULL or valid for writing.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { get_fmu_state_as::<M>(c, Func::GetFMUstate, state) }
}

/// `fmi2GetFMUstate` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn get_fmu_state_as<M: Model>(
    c: fmi2Component,
    func: impl Call,
    state: *mut fmi2FMUstate,
) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| {
        if state.is_null() {
            return i.fail("fmi2GetFMUstate: FMUstate is NULL");
        }
        let snap = i.snapshot();
        // SAFETY: checked non-null; the host passes a writable handle that is NULL or one
        // this layer handed out (FMI 2.0 §2.1.8).
        unsafe { store_state(state, snap) };
        fmi2Status::fmi2OK
    })
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` is NULL or a state of `M`.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { set_fmu_state_as::<M>(c, Func::SetFMUstate, state) }
}

/// `fmi2SetFMUstate` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn set_fmu_state_as<M: Model>(
    c: fmi2Component,
    func: impl Call,
    state: fmi2FMUstate,
) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| {
        if state.is_null() {
            return i.fail("fmi2SetFMUstate: FMUstate is NULL");
        }
        // SAFETY: checked non-null; a state this layer handed out for this model type.
        let snap = unsafe { snapshot_of::<M>(state) };
        i.restore(snap);
        fmi2Status::fmi2OK
    })
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` is NULL or points to a state of `M` (or NULL).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { free_fmu_state_as::<M>(c, Func::FreeFMUstate, state) }
}

/// `fmi2FreeFMUstate` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn free_fmu_state_as<M: Model>(
    c: fmi2Component,
    func: impl Call,
    state: *mut fmi2FMUstate,
) -> c_int {
    instance_call!(c, func, |_i: &mut Instance<M>| {
        if state.is_null() {
            return fmi2Status::fmi2OK;
        }
        // SAFETY: checked non-null; the host passes a readable, writable handle.
        let current = unsafe { *state };
        if !current.is_null() {
            // SAFETY: a state this layer handed out, freed once: the handle is cleared as
            // the standard asks.
            unsafe {
                drop(Box::from_raw(current as *mut Snapshot<M>));
                *state = std::ptr::null_mut();
            }
        }
        fmi2Status::fmi2OK
    })
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` a state of `M`; `size` NULL or valid for writing.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { serialized_fmu_state_size_as::<M>(c, Func::SerializedFMUstateSize, state, size) }
}

/// `fmi2SerializedFMUstateSize` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn serialized_fmu_state_size_as<M: Model>(
    c: fmi2Component,
    func: impl Call,
    state: fmi2FMUstate,
    size: *mut usize,
) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| {
        if state.is_null() || size.is_null() {
            return i.fail("fmi2SerializedFMUstateSize: NULL argument");
        }
        // SAFETY: checked non-null; a state this layer handed out for this model type.
        let snap = unsafe { snapshot_of::<M>(state) };
        match i.serialize(snap) {
            Ok(b) => {
                // SAFETY: checked non-null; the host passes a writable size.
                unsafe { *size = b.len() };
                fmi2Status::fmi2OK
            }
            Err(e) => i.fail(&e),
        }
    })
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` a state of `M`; `out` NULL or valid for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { serialize_fmu_state_as::<M>(c, Func::SerializeFMUstate, state, out, size) }
}

/// `fmi2SerializeFMUstate` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn serialize_fmu_state_as<M: Model>(
    c: fmi2Component,
    func: impl Call,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> c_int {
    // SAFETY: `out` is NULL or holds `size` writable bytes (FMI 2.0 §2.1.8).
    let buffer = unsafe { slice_mut(out as *mut u8, size) };
    instance_call!(c, func, |i: &mut Instance<M>| {
        let (Some(buffer), false) = (buffer, state.is_null() || out.is_null()) else {
            return i.fail("fmi2SerializeFMUstate: NULL argument");
        };
        // SAFETY: checked non-null; a state this layer handed out for this model type.
        let snap = unsafe { snapshot_of::<M>(state) };
        match i.serialize(snap) {
            Ok(b) if b.len() <= size => {
                buffer[..b.len()].copy_from_slice(&b);
                fmi2Status::fmi2OK
            }
            Ok(b) => i.fail(&format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes is smaller than the {} needed",
                b.len()
            )),
            Err(e) => i.fail(&e),
        }
    })
}

/// `fmi2DeSerializeFMUstate`: the bytes are checked (checksum, values) before a state is made.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `bytes` NULL or valid for `size` bytes; `state` NULL or valid for writing.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { deserialize_fmu_state_as::<M>(c, Func::DeSerializeFMUstate, bytes, size, state) }
}

/// `fmi2DeSerializeFMUstate` checked as `func` of another version's table.
#[doc(hidden)]
pub unsafe fn deserialize_fmu_state_as<M: Model>(
    c: fmi2Component,
    func: impl Call,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> c_int {
    // SAFETY: `bytes` is NULL or holds `size` bytes (FMI 2.0 §2.1.8).
    let bytes = unsafe { slice(bytes as *const u8, size) };
    instance_call!(c, func, |i: &mut Instance<M>| {
        let (Some(b), false) = (bytes, state.is_null()) else {
            return i.fail("fmi2DeSerializeFMUstate: NULL argument");
        };
        match i.deserialize(b) {
            Ok(snap) => {
                // SAFETY: checked non-null; the host passes a writable handle that is NULL
                // or one this layer handed out.
                unsafe { store_state(state, snap) };
                fmi2Status::fmi2OK
            }
            Err(e) => i.fail(&e),
        }
    })
}

/// The answer of a function of another version's interface that this layer does not
/// provide, named `name`: an error in any state but Fatal, which moves the instance to
/// the error state.
#[doc(hidden)]
pub unsafe fn refuse<M: Model>(c: fmi2Component, name: &str, why: &str) -> c_int {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is a pointer this layer returned and that has not been
    // freed (the caller's duty).
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if inst.state() != CallState::Fatal {
        inst.logger.error(&format!("{name}: not supported: {why}"));
        inst.sim.state = CallState::Error;
    }
    ERROR
}

/// The answer of every optional function this layer does not provide.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, func: Func, why: &str) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| i
        .fail(&format!("{}: not supported: {why}", func.c_name())))
}

/// `fmi2DoStep`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> c_int {
    instance_call!(c, Func::DoStep, |i: &mut Instance<M>| i.do_step(t, h))
}

/// Writes a status value through the host's pointer, or fails when it is NULL.
///
/// # Safety
/// `out` is NULL or writable.
unsafe fn put_status<M: Model, T>(
    i: &mut Instance<M>,
    func: Func,
    out: *mut T,
    value: T,
) -> fmi2Status {
    if out.is_null() {
        return i.fail(&format!("{}: value is NULL", func.c_name()));
    }
    // SAFETY: checked non-null; writable by this function's contract.
    unsafe { *out = value };
    fmi2Status::fmi2OK
}

/// `fmi2GetStatus`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `out` NULL or valid for writing.
pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: c_int, out: *mut c_int) -> c_int {
    instance_call!(c, Func::GetStatus, |i: &mut Instance<M>| {
        if kind == fmi2StatusKind::fmi2DoStepStatus as c_int {
            // Steps complete synchronously: there is never a step in progress to report.
            // SAFETY: the host passes NULL or a writable status.
            return unsafe { put_status(i, Func::GetStatus, out, OK) };
        }
        if out.is_null() {
            return i.fail("fmi2GetStatus: value is NULL");
        }
        i.fail(&format!("fmi2GetStatus: status kind {kind} is not provided"))
    })
}

/// `fmi2GetRealStatus` (the last successful time).
///
/// # Safety
/// `c` is NULL or an instance of `M`; `out` NULL or valid for writing.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: c_int,
    out: *mut fmi2Real,
) -> c_int {
    instance_call!(c, Func::GetRealStatus, |i: &mut Instance<M>| {
        if kind == fmi2StatusKind::fmi2LastSuccessfulTime as c_int {
            let t = i.last_successful_time();
            // SAFETY: the host passes NULL or a writable value.
            return unsafe { put_status(i, Func::GetRealStatus, out, t) };
        }
        if out.is_null() {
            return i.fail("fmi2GetRealStatus: value is NULL");
        }
        i.fail(&format!("fmi2GetRealStatus: status kind {kind} is not provided"))
    })
}

/// `fmi2GetBooleanStatus` (whether the model ended the run).
///
/// # Safety
/// `c` is NULL or an instance of `M`; `out` NULL or valid for writing.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: c_int,
    out: *mut fmi2Boolean,
) -> c_int {
    instance_call!(c, Func::GetBooleanStatus, |i: &mut Instance<M>| {
        if kind == fmi2StatusKind::fmi2Terminated as c_int {
            let b = i.terminated_by_model() as fmi2Boolean;
            // SAFETY: the host passes NULL or a writable value.
            return unsafe { put_status(i, Func::GetBooleanStatus, out, b) };
        }
        if out.is_null() {
            return i.fail("fmi2GetBooleanStatus: value is NULL");
        }
        i.fail(&format!("fmi2GetBooleanStatus: status kind {kind} is not provided"))
    })
}
