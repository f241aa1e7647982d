//! The FMI 2.0 `extern "C"` surface, written once for every model on the shared C side
//! (`fmi_export_core::calls`): FMI 2.0's own entry points (instantiation, the setup of
//! the experiment, the typed getters and setters, the step and the status functions), and
//! those whose work both versions share, checked against FMI 2.0's call-state table.
//! [`crate::export_fmu!`] exports a `#[no_mangle]` function per entry point that forwards
//! to the generic one here.
#![allow(clippy::missing_safety_doc)]

use fmi2_abi::*;
use fmi_export_core::calls;
use fmi_export_core::instance::Instance;
use fmi_export_core::instance_call;
use fmi_export_core::log::Logger;
use fmi_export_core::model::Model;
use fmi_export_core::state::Func2;
use fmi_export_core::uri::resource_path;
use fmi_export_core::vars::VarType;
use std::os::raw::{c_char, c_int};

pub use fmi_export_core::calls::{
    as_passed, free_instance, guarded, install_panic_hook, refuse, slice, slice_mut, str_arg,
    with_instance,
};

const OK: c_int = fmi2Status::fmi2OK as c_int;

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
    unsafe { calls::set_debug_logging::<M>(c, Func2::SetDebugLogging, on, n, cats) }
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
    instance_call!(c, Func2::SetupExperiment, |i: &mut Instance<M>| {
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
    instance_call!(c, Func2::EnterInitializationMode, |i: &mut Instance<M>| i
        .enter_initialization_mode())
}

/// `fmi2ExitInitializationMode`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { calls::exit_initialization_mode::<M>(c, Func2::ExitInitializationMode) }
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { calls::terminate::<M>(c, Func2::Terminate) }
}

/// `fmi2Reset`.
///
/// # Safety
/// `c` is NULL or an instance of `M`.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { calls::reset::<M>(c, Func2::Reset) }
}

/// "fmiXxx: NULL array with nvr > 0" for a value function.
fn null_array(func: Func2) -> String {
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

getter!(get_real, Func2::GetReal, fmi2Real, VarType::Real, |v, s| v.reals[s]);
getter!(get_integer, Func2::GetInteger, fmi2Integer, VarType::Integer, |v, s| v.ints[s]);
getter!(get_boolean, Func2::GetBoolean, fmi2Boolean, VarType::Boolean, |v, s| v.bools[s]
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
    instance_call!(c, Func2::GetString, |i: &mut Instance<M>| {
        let (Some(vr), Some(out)) = (vr, out) else {
            return i.fail(&null_array(Func2::GetString));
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

fn booleans(v: &[fmi2Boolean]) -> std::borrow::Cow<'static, [bool]> {
    std::borrow::Cow::Owned(v.iter().map(|&x| x != 0).collect())
}

setter!(set_real, Func2::SetReal, fmi2Real, as_passed);
setter!(set_integer, Func2::SetInteger, fmi2Integer, as_passed);
setter!(set_boolean, Func2::SetBoolean, fmi2Boolean, booleans);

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
    instance_call!(c, Func2::SetString, |i: &mut Instance<M>| {
        let (Some(vr), Some(v)) = (vr, v) else {
            return i.fail(&null_array(Func2::SetString));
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

/// `fmi2GetFMUstate`: a copy of the whole instance state.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` is NULL or valid for writing.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { calls::get_fmu_state::<M>(c, Func2::GetFMUstate, state) }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` is NULL or a state of `M`.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { calls::set_fmu_state::<M>(c, Func2::SetFMUstate, state) }
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// `c` is NULL or an instance of `M`; `state` is NULL or points to a state of `M` (or NULL).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> c_int {
    // SAFETY: forwarded as received.
    unsafe { calls::free_fmu_state::<M>(c, Func2::FreeFMUstate, state) }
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
    unsafe { calls::serialized_fmu_state_size::<M>(c, Func2::SerializedFMUstateSize, state, size) }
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
    unsafe { calls::serialize_fmu_state::<M>(c, Func2::SerializeFMUstate, state, out, size) }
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
    unsafe { calls::deserialize_fmu_state::<M>(c, Func2::DeSerializeFMUstate, bytes, size, state) }
}

/// The answer of every optional function this layer does not provide.
pub unsafe fn unsupported<M: Model>(c: fmi2Component, func: Func2, why: &str) -> c_int {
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
    instance_call!(c, Func2::DoStep, |i: &mut Instance<M>| i.do_step(t, h))
}

/// Writes a status value through the host's pointer, or fails when it is NULL.
///
/// # Safety
/// `out` is NULL or writable.
unsafe fn put_status<M: Model, T>(
    i: &mut Instance<M>,
    func: Func2,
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
    instance_call!(c, Func2::GetStatus, |i: &mut Instance<M>| {
        if kind == fmi2StatusKind::fmi2DoStepStatus as c_int {
            // Steps complete synchronously: there is never a step in progress to report.
            // SAFETY: the host passes NULL or a writable status.
            return unsafe { put_status(i, Func2::GetStatus, out, OK) };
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
    instance_call!(c, Func2::GetRealStatus, |i: &mut Instance<M>| {
        if kind == fmi2StatusKind::fmi2LastSuccessfulTime as c_int {
            let t = i.last_successful_time();
            // SAFETY: the host passes NULL or a writable value.
            return unsafe { put_status(i, Func2::GetRealStatus, out, t) };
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
    instance_call!(c, Func2::GetBooleanStatus, |i: &mut Instance<M>| {
        if kind == fmi2StatusKind::fmi2Terminated as c_int {
            let b = i.terminated_by_model() as fmi2Boolean;
            // SAFETY: the host passes NULL or a writable value.
            return unsafe { put_status(i, Func2::GetBooleanStatus, out, b) };
        }
        if out.is_null() {
            return i.fail("fmi2GetBooleanStatus: value is NULL");
        }
        i.fail(&format!("fmi2GetBooleanStatus: status kind {kind} is not provided"))
    })
}
