//! The C side both versions' entry points share, written once for every model: null
//! checks, pointer-to-slice conversion, the call-state check and the panic guard around
//! the instance, and the functions whose work is the same in FMI 2.0 and FMI 3.0 (debug
//! logging, terminate, FMU states), each checked as the function of the caller's
//! call-state table (`state::Func2` or `state::Func3`). FMI 3.0's status, instance and
//! state handles have FMI 2.0's values and layout, so the FMI 2.0 C types serve both.
#![allow(clippy::missing_safety_doc)]

use crate::instance::{Instance, Snapshot};
use crate::model::Model;
use crate::state::{Call, CallState};
use fmi2_abi::*;
use std::cell::{Cell, RefCell};
use std::ffi::CStr;
use std::os::raw::c_int;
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
pub unsafe fn str_arg(p: fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller passes a NUL-terminated string (FMI 2.0 §2.1.2).
    unsafe { CStr::from_ptr(p) }.to_str().ok().map(str::to_string)
}

/// A slice from a pointer and a length; a NULL pointer is fine when the length is zero.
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

/// A mutable slice from a pointer and a length, as [`slice()`].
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

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is NULL or an instance of `M` from an instantiate function, not yet freed.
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

/// Calls `with_instance` for a component the host received from fmi2Instantiate (or
/// fmi3InstantiateCoSimulation), for the model `M` in scope.
#[macro_export]
macro_rules! instance_call {
    ($c:expr, $func:expr, $body:expr) => {{
        // The arguments are bound outside the unsafe block, so their own unsafe operations
        // stay in their own blocks.
        let (c, func, body) = ($c, $func, $body);
        // SAFETY: `c` is NULL or an instance this layer created and has not freed (the
        // caller's duty, FMI 2.0 §2.1.5); `with_instance` checks NULL.
        unsafe { $crate::calls::with_instance::<M>(c, func, body) }
    }};
}

/// `fmi2SetDebugLogging` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn set_debug_logging<M: Model>(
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

/// `fmi2ExitInitializationMode` (or its FMI 3.0 counterpart), checked as `func` of the
/// caller's table.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component, func: impl Call) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| i.exit_initialization_mode())
}

/// `fmi2Reset` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn reset<M: Model>(c: fmi2Component, func: impl Call) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| i.reset())
}

/// `fmi2Terminate` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn terminate<M: Model>(c: fmi2Component, func: impl Call) -> c_int {
    instance_call!(c, func, |i: &mut Instance<M>| i.terminate())
}

/// Values as the model stores them: Reals and Integers as passed (no copy per call),
/// Booleans converted.
pub fn as_passed<T: Clone>(v: &[T]) -> std::borrow::Cow<'_, [T]> {
    std::borrow::Cow::Borrowed(v)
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

/// `fmi2GetFMUstate` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn get_fmu_state<M: Model>(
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

/// `fmi2SetFMUstate` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn set_fmu_state<M: Model>(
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

/// `fmi2FreeFMUstate` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn free_fmu_state<M: Model>(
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

/// `fmi2SerializedFMUstateSize` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn serialized_fmu_state_size<M: Model>(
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

/// `fmi2SerializeFMUstate` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn serialize_fmu_state<M: Model>(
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

/// `fmi2DeSerializeFMUstate` (or its FMI 3.0 counterpart), checked as `func` of the caller's table.
pub unsafe fn deserialize_fmu_state<M: Model>(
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
