//! The `fmi3*` entry points, written once for every model on the export core's instance:
//! its null checks, slices, call-state table and panic guard, with FMI 3.0's signatures,
//! callbacks and names.
#![allow(clippy::missing_safety_doc)]

use crate::xml::TIME_VR;
use crate::{
    Fmi3Boolean, Fmi3InstanceEnvironment, Fmi3LogMessageCallback, Fmi3Status, Fmi3String,
    Fmi3ValueReference,
};
use fmi_export_core::calls::{
    self, as_passed, guarded, install_panic_hook, slice, slice_mut, str_arg, with_instance,
};
use fmi_export_core::fmi2_abi::fmi2Status;
use fmi_export_core::instance::Instance;
use fmi_export_core::log::{c_string, Logger, Sink};
use fmi_export_core::model::Model;
use fmi_export_core::state::Func3;
use fmi_export_core::vars::VarType;
use std::borrow::Cow;
use std::os::raw::{c_char, c_int, c_void};

const OK: fmi2Status = fmi2Status::fmi2OK;

/// The FMI 3.0 name of a function the shared instance names by its FMI 2.0 name, and the
/// FMI 3.0 names of the types: the instance's messages reach an FMI 3.0 importer in its
/// own terms.
const NAMES: [(&str, &str); 20] = [
    ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
    ("fmi2Instantiate", "fmi3InstantiateCoSimulation"),
    ("fmi2GetReal", "fmi3GetFloat64"),
    ("fmi2SetReal", "fmi3SetFloat64"),
    ("fmi2GetInteger", "fmi3GetInt32"),
    ("fmi2SetInteger", "fmi3SetInt32"),
    ("fmi2GetFMUstate", "fmi3GetFMUState"),
    ("fmi2SetFMUstate", "fmi3SetFMUState"),
    ("fmi2FreeFMUstate", "fmi3FreeFMUState"),
    ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
    ("fmi2SerializeFMUstate", "fmi3SerializeFMUState"),
    ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ("fmi2", "fmi3"),
    (" is Real \"", " is Float64 \""),
    (" is Integer \"", " is Int32 \""),
    (", not Real", ", not Float64"),
    (", not Integer", ", not Int32"),
    ("GUID", "instantiation token"),
    ("in state StepComplete", "in state StepMode"),
    ("in state StepFailed", "in state StepMode, after the model ended the run"),
];

/// A message of the shared instance in FMI 3.0's names.
pub fn fmi3_names(msg: &str) -> String {
    let mut m = msg.to_string();
    for (two, three) in NAMES {
        if m.contains(two) {
            m = m.replace(two, three);
        }
    }
    m
}

/// The environment pointer an FMI 3.0 logger is called with.
struct Env(Fmi3InstanceEnvironment);

// SAFETY: the environment pointer is never dereferenced by the FMU; it is only handed back
// to the environment's own callback, which the standard requires to accept calls from the
// thread the instance is used on.
unsafe impl Send for Env {}

impl Env {
    fn get(&self) -> Fmi3InstanceEnvironment {
        self.0
    }
}

/// A logger writing through FMI 3.0's `logMessage`, in FMI 3.0's names.
fn logger(log: Fmi3LogMessageCallback, env: Fmi3InstanceEnvironment, debug: bool) -> Logger {
    let sink = log.map(|cb| {
        let env = Env(env);
        Box::new(move |status: fmi2Status, category: &str, msg: &str| {
            let (cat, text) = (c_string(category), c_string(&fmi3_names(msg)));
            // SAFETY: both pointers are valid NUL-terminated strings that outlive the call
            // (FMI 3.0's logMessage takes the message itself, no format).
            unsafe { cb(env.get(), status as c_int, cat.as_ptr(), text.as_ptr()) }
        }) as Sink
    });
    // FMI 3.0: with logging off, only errors reach the importer.
    Logger::with_sink(sink, debug, false)
}

/// `fmi3GetVersion`: "3.0".
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// `fmi3SetDebugLogging`, as the FMI 2.0 call.
pub unsafe fn set_debug_logging<M: Model>(
    c: *mut c_void,
    on: Fmi3Boolean,
    n: usize,
    cats: *const Fmi3String,
) -> Fmi3Status {
    // SAFETY: the same arguments as fmi2SetDebugLogging takes (FMI 3.0 §2.2.4).
    unsafe {
        calls::set_debug_logging::<M>(c, Func3::SetDebugLogging, c_int::from(on != 0), n, cats)
    }
}

/// `fmi3InstantiateCoSimulation` for model `M`. The instantiation token is the GUID of
/// the FMI 2.0 description; event mode is refused (`hasEventMode` is false) and
/// intermediate variables are not provided.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    name: Fmi3String,
    token: Fmi3String,
    resources: Fmi3String,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _required: *const Fmi3ValueReference,
    n_required: usize,
    env: Fmi3InstanceEnvironment,
    log: Fmi3LogMessageCallback,
) -> *mut c_void {
    install_panic_hook();
    let r = guarded(|| {
        let logger = logger(log, env, logging_on != 0);
        // SAFETY: the instance name is NULL or a NUL-terminated string (FMI 3.0 §2.3.1).
        let name = unsafe { str_arg(name) }.unwrap_or_default();
        let info = M::info();
        if name.trim().is_empty() {
            logger.error("fmi3InstantiateCoSimulation: instanceName must hold a character other than white space");
            return std::ptr::null_mut();
        }
        // SAFETY: as the name.
        let given = unsafe { str_arg(token) }.unwrap_or_default();
        if given != info.guid {
            logger.error(&format!(
                "fmi3InstantiateCoSimulation: instantiationToken {given} does not match {} of this binary of {}",
                info.guid, info.model_identifier
            ));
            return std::ptr::null_mut();
        }
        if event_mode_used != 0 {
            logger.error(&format!(
                "fmi3InstantiateCoSimulation: {} has no event mode (hasEventMode is false): eventModeUsed must be false",
                info.model_identifier
            ));
            return std::ptr::null_mut();
        }
        if n_required > 0 {
            logger.warning("fmi3InstantiateCoSimulation: intermediate variables are not provided (providesIntermediateUpdate is false)");
        }
        // FMI 3.0 passes the resources folder as a path (ending in a separator), not a URI.
        // SAFETY: as the name.
        let resources =
            unsafe { str_arg(resources) }.filter(|p| !p.is_empty()).map(std::path::PathBuf::from);
        let inst = Box::new(Instance::<M>::new(logger, resources));
        Box::into_raw(inst) as *mut c_void
    });
    r.unwrap_or(std::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`: NULL, with a
/// log line.
pub unsafe fn instantiate_other<M: Model>(
    func: &str,
    _name: Fmi3String,
    env: Fmi3InstanceEnvironment,
    log: Fmi3LogMessageCallback,
) -> *mut c_void {
    let _ = guarded(|| {
        logger(log, env, false)
            .error(&format!("{func}: {} supports Co-Simulation only", M::info().model_identifier))
    });
    std::ptr::null_mut()
}

/// `fmi3EnterInitializationMode`: FMI 2.0's setup of the experiment and entry into
/// initialization mode in one call.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: *mut c_void,
    tol_defined: Fmi3Boolean,
    tol: f64,
    start: f64,
    stop_defined: Fmi3Boolean,
    stop: f64,
) -> Fmi3Status {
    let body = |i: &mut Instance<M>| {
        let s = i.setup_experiment(
            (tol_defined != 0).then_some(tol),
            start,
            (stop_defined != 0).then_some(stop),
        );
        if s != OK {
            return s;
        }
        i.enter_initialization_mode()
    };
    // SAFETY: `c` is NULL or an instance this layer created and has not freed (the
    // caller's duty, FMI 3.0 §2.3.1); `with_instance` checks NULL.
    unsafe { with_instance::<M>(c, Func3::EnterInitializationMode, body) }
}

/// `fmi3Terminate`: FMI 2.0's, in FMI 3.0's states (Step Mode only: not after an error,
/// which FMI 3.0 makes Terminated).
pub unsafe fn terminate<M: Model>(c: *mut c_void) -> Fmi3Status {
    // SAFETY: the same argument as fmi2Terminate takes.
    unsafe { calls::terminate::<M>(c, Func3::Terminate) }
}

/// `fmi3DoStep`: the step, then its flags. An FMU without events never needs event
/// handling nor returns early; `terminateSimulation` is set when the model ended the run,
/// and `lastSuccessfulTime` is the time the step reached.
pub unsafe fn do_step<M: Model>(
    c: *mut c_void,
    t: f64,
    h: f64,
    event_handling_needed: *mut Fmi3Boolean,
    terminate: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    let body = |i: &mut Instance<M>| {
        if event_handling_needed.is_null()
            || terminate.is_null()
            || early_return.is_null()
            || last_successful_time.is_null()
        {
            return i.fail("fmi3DoStep: an output argument is NULL");
        }
        let s = i.do_step(t, h);
        let ended = i.terminated_by_model();
        // SAFETY: checked non-null; the host passes writable flags and time (FMI 3.0 §4.2.1).
        unsafe {
            *event_handling_needed = 0;
            *early_return = 0;
            *terminate = Fmi3Boolean::from(ended);
            *last_successful_time = i.last_successful_time();
        }
        // A model that ends the run made a good step and asks to stop: FMI 3.0 says so with
        // terminateSimulation on fmi3OK (FMI 2.0 with fmi2Discard, whose outputs FMI 3.0
        // leaves undefined). The instance then refuses further steps and allows the rest.
        if s == fmi2Status::fmi2Discard && ended {
            OK
        } else {
            s
        }
    };
    // SAFETY: as in `enter_initialization_mode`.
    unsafe { with_instance::<M>(c, Func3::DoStep, body) }
}

/// Reads `n` value references and `nv` values: FMI 3.0's scalar variables take one value
/// each, so the two counts must agree.
unsafe fn arrays<'a, T>(
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut T,
    nv: usize,
) -> Result<(&'a [u32], &'a mut [T]), &'static str> {
    if n != nv {
        return Err("nValues differs from nValueReferences (the model has scalar variables only)");
    }
    // SAFETY: `vr` and `v` are NULL or hold `n` elements (FMI 3.0 §2.2.6).
    match unsafe { (slice(vr, n), slice_mut(v, n)) } {
        (Some(a), Some(b)) => Ok((a, b)),
        _ => Err("NULL array with nValueReferences > 0"),
    }
}

/// A getter of one of the model's types, `read` giving the value of a slot and `time`
/// the value of the independent variable where the type has it.
#[allow(clippy::too_many_arguments)]
unsafe fn get<M: Model, T: Copy>(
    c: *mut c_void,
    func: Func3,
    ty: VarType,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut T,
    nv: usize,
    read: impl Fn(&fmi_export_core::Values, usize) -> T,
    time: impl Fn(f64) -> Option<T>,
) -> Fmi3Status {
    // SAFETY: the host's arrays as FMI 3.0 defines them.
    let arrays = unsafe { arrays(vr, n, v, nv) };
    let name = func.c_name();
    let body = |i: &mut Instance<M>| {
        let (vr, out) = match arrays {
            Ok(a) => a,
            Err(e) => return i.fail(&format!("{name}: {e}")),
        };
        if !vr.contains(&TIME_VR) {
            return i.get(vr, out, ty, name, &read);
        }
        // The independent variable, which the table does not hold: the instance's time.
        for (r, o) in vr.iter().zip(out.iter_mut()) {
            let s = match time(i.sim.time) {
                Some(x) if *r == TIME_VR => {
                    *o = x;
                    OK
                }
                _ => i.get(std::slice::from_ref(r), std::slice::from_mut(o), ty, name, &read),
            };
            if s != OK {
                return s;
            }
        }
        OK
    };
    // SAFETY: as in `enter_initialization_mode`.
    unsafe { with_instance::<M>(c, func, body) }
}

/// A setter of one of the model's types: every reference and value checked before any is
/// stored, as FMI 2.0's. `convert` gives the values as the model stores them (Float64 and
/// Int32 as passed, without a copy per call; Booleans converted).
unsafe fn set<M: Model, T: Copy, U: fmi_export_core::instance::SetValue>(
    c: *mut c_void,
    func: Func3,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const T,
    nv: usize,
    convert: impl for<'a> Fn(&'a [T]) -> Cow<'a, [U]>,
) -> Fmi3Status {
    // SAFETY: the host's arrays as FMI 3.0 defines them (read only).
    let arrays = unsafe { arrays(vr, n, v as *mut T, nv) };
    let name = func.c_name();
    let body = |i: &mut Instance<M>| {
        let (vr, vals) = match arrays {
            Ok(a) => a,
            Err(e) => return i.fail(&format!("{name}: {e}")),
        };
        if vr.contains(&TIME_VR) {
            return i.fail(&format!("{name}: cannot set \"time\": it is the independent variable"));
        }
        i.set(vr, &convert(vals), name)
    };
    // SAFETY: as in `enter_initialization_mode`.
    unsafe { with_instance::<M>(c, func, body) }
}

/// FMI 3.0 Booleans as the model stores them: any non-zero byte is true.
fn booleans(v: &[Fmi3Boolean]) -> Cow<'_, [bool]> {
    Cow::Owned(v.iter().map(|&x| x != 0).collect())
}

/// `fmi3GetFloat64` (and `time`).
pub unsafe fn get_float64<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut f64,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: forwarded as received.
    unsafe {
        get::<M, f64>(c, Func3::GetFloat64, VarType::Real, vr, n, v, nv, |x, s| x.reals[s], Some)
    }
}
/// `fmi3SetFloat64`.
pub unsafe fn set_float64<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const f64,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: forwarded as received.
    unsafe { set::<M, f64, f64>(c, Func3::SetFloat64, vr, n, v, nv, as_passed) }
}
/// `fmi3GetInt32`.
pub unsafe fn get_int32<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut i32,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: forwarded as received.
    unsafe {
        get::<M, i32>(
            c,
            Func3::GetInt32,
            VarType::Integer,
            vr,
            n,
            v,
            nv,
            |x, s| x.ints[s],
            |_| None,
        )
    }
}
/// `fmi3SetInt32`.
pub unsafe fn set_int32<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const i32,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: forwarded as received.
    unsafe { set::<M, i32, i32>(c, Func3::SetInt32, vr, n, v, nv, as_passed) }
}
/// `fmi3GetBoolean`.
pub unsafe fn get_boolean<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut Fmi3Boolean,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: forwarded as received.
    unsafe {
        get::<M, u8>(
            c,
            Func3::GetBoolean,
            VarType::Boolean,
            vr,
            n,
            v,
            nv,
            |x, s| u8::from(x.bools[s]),
            |_| None,
        )
    }
}
/// `fmi3SetBoolean`: any non-zero byte is true.
pub unsafe fn set_boolean<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const Fmi3Boolean,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: forwarded as received.
    unsafe { set::<M, u8, bool>(c, Func3::SetBoolean, vr, n, v, nv, booleans) }
}

/// `fmi3GetString`; the strings stay valid until the next call on the instance.
pub unsafe fn get_string<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *mut Fmi3String,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: the host's arrays as FMI 3.0 defines them.
    let arrays = unsafe { arrays(vr, n, v, nv) };
    let body = |i: &mut Instance<M>| {
        let (vr, out) = match arrays {
            Ok(a) => a,
            Err(e) => return i.fail(&format!("fmi3GetString: {e}")),
        };
        match i.get_strings(vr) {
            Ok(ptrs) => {
                out.copy_from_slice(&ptrs);
                OK
            }
            Err(s) => s,
        }
    };
    // SAFETY: as in `enter_initialization_mode`.
    unsafe { with_instance::<M>(c, Func3::GetString, body) }
}

/// `fmi3SetString`.
pub unsafe fn set_string<M: Model>(
    c: *mut c_void,
    vr: *const Fmi3ValueReference,
    n: usize,
    v: *const Fmi3String,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: the host's arrays as FMI 3.0 defines them (read only).
    let arrays = unsafe { arrays(vr, n, v as *mut Fmi3String, nv) };
    let body = |i: &mut Instance<M>| {
        let (vr, vals) = match arrays {
            Ok(a) => a,
            Err(e) => return i.fail(&format!("fmi3SetString: {e}")),
        };
        let mut s = Vec::with_capacity(vals.len());
        for &p in vals.iter() {
            // SAFETY: each value is NULL or a NUL-terminated string.
            match unsafe { str_arg(p) } {
                Some(x) => s.push(x),
                None => return i.fail("fmi3SetString: NULL or non-UTF-8 string"),
            }
        }
        i.set_strings(vr, &s)
    };
    // SAFETY: as in `enter_initialization_mode`.
    unsafe { with_instance::<M>(c, Func3::SetString, body) }
}

/// A getter or setter of a type the model has no variable of: OK for no references, else
/// an error naming the first reference and what it is.
pub unsafe fn no_type<M: Model>(
    c: *mut c_void,
    func: &'static str,
    ty: &'static str,
    vr: *const Fmi3ValueReference,
    n: usize,
    nv: usize,
) -> Fmi3Status {
    // SAFETY: `vr` is NULL or holds `n` references.
    let vr = unsafe { slice(vr, n) };
    let body = |i: &mut Instance<M>| {
        let first = match vr {
            None => return i.fail(&format!("{func}: NULL array with nValueReferences > 0")),
            Some([]) if nv == 0 => return OK,
            Some([]) => return i.fail(&format!("{func}: nValues differs from nValueReferences")),
            Some([first, ..]) => *first,
        };
        let what = match i.info.variable(first) {
            Some(v) => format!("\"{}\", a {}", v.name, type_name(v.ty)),
            None if first == TIME_VR => "\"time\", a Float64".into(),
            None => "unknown".into(),
        };
        i.fail(&format!(
            "{func}: value reference {first} is {what}: the model has no {ty} variables"
        ))
    };
    let table = if func.starts_with("fmi3Get") { Func3::GetOther } else { Func3::SetOther };
    // SAFETY: as in `enter_initialization_mode`.
    unsafe { with_instance::<M>(c, table, body) }
}

/// `fmi3GetFMUState`: the FMI 2.0 layer's, in FMI 3.0's states (also after an error).
pub unsafe fn get_fmu_state<M: Model>(c: *mut c_void, s: *mut *mut c_void) -> Fmi3Status {
    // SAFETY: the same arguments as fmi2GetFMUstate takes.
    unsafe { calls::get_fmu_state::<M>(c, Func3::GetFMUState, s) }
}
/// `fmi3SetFMUState`: also after an error, which it rolls back.
pub unsafe fn set_fmu_state<M: Model>(c: *mut c_void, s: *mut c_void) -> Fmi3Status {
    // SAFETY: the same arguments as fmi2SetFMUstate takes.
    unsafe { calls::set_fmu_state::<M>(c, Func3::SetFMUState, s) }
}
/// `fmi3FreeFMUState`.
pub unsafe fn free_fmu_state<M: Model>(c: *mut c_void, s: *mut *mut c_void) -> Fmi3Status {
    // SAFETY: the same arguments as fmi2FreeFMUstate takes.
    unsafe { calls::free_fmu_state::<M>(c, Func3::FreeFMUState, s) }
}
/// `fmi3SerializedFMUStateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: *mut c_void,
    s: *mut c_void,
    n: *mut usize,
) -> Fmi3Status {
    // SAFETY: the same arguments as fmi2SerializedFMUstateSize takes.
    unsafe { calls::serialized_fmu_state_size::<M>(c, Func3::SerializedFMUStateSize, s, n) }
}
/// `fmi3SerializeFMUState`.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: *mut c_void,
    s: *mut c_void,
    b: *mut u8,
    n: usize,
) -> Fmi3Status {
    // SAFETY: the same arguments as fmi2SerializeFMUstate takes.
    unsafe { calls::serialize_fmu_state::<M>(c, Func3::SerializeFMUState, s, b as *mut _, n) }
}
/// `fmi3DeserializeFMUState`: the bytes checked as FMI 2.0's are.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: *mut c_void,
    b: *const u8,
    n: usize,
    s: *mut *mut c_void,
) -> Fmi3Status {
    // SAFETY: the same arguments as fmi2DeSerializeFMUstate takes.
    unsafe { calls::deserialize_fmu_state::<M>(c, Func3::DeserializeFMUState, b as *const _, n, s) }
}

/// A function FMI 3.0 defines that this FMU does not provide: fmi3Error, said in the log.
pub unsafe fn refuse<M: Model>(c: *mut c_void, func: &str, why: &str) -> Fmi3Status {
    // SAFETY: `c` is NULL or an instance this layer created and has not freed.
    unsafe { calls::refuse::<M>(c, func, why) }
}

/// A type's FMI 3.0 name.
fn type_name(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}
