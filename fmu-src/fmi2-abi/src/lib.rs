//! The FMI 2.0 C ABI: status codes, enums, the callback struct and the function-pointer
//! types of every `fmi2*` function (FMI 2.0.4 standard, `fmi2FunctionTypes.h` and
//! `fmi2TypesPlatform.h`, default platform). Shared by the export layer and the importer so
//! that both sides agree on one definition.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]
#![warn(missing_docs)]

use std::os::raw::{c_char, c_int, c_uint, c_void};

/// An FMU instance, as fmi2Instantiate returns it.
pub type fmi2Component = *mut c_void;
/// The importer's pointer that the FMU passes back to the callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// A saved FMU state, owned by the FMU.
pub type fmi2FMUstate = *mut c_void;
/// The handle of a variable (its valueReference).
pub type fmi2ValueReference = c_uint;
/// A Real value.
pub type fmi2Real = f64;
/// An Integer (and Enumeration) value.
pub type fmi2Integer = c_int;
/// A Boolean value: fmi2True or fmi2False.
pub type fmi2Boolean = c_int;
/// A character of a string.
pub type fmi2Char = c_char;
/// A NUL-terminated string.
pub type fmi2String = *const c_char;
/// A byte of a serialized FMU state.
pub type fmi2Byte = c_char;

/// The Boolean true.
pub const fmi2True: fmi2Boolean = 1;
/// The Boolean false.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Status`, passed by value as a C enum (an `int` on every supported platform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    /// The call succeeded.
    fmi2OK = 0,
    /// The call succeeded, with something to tell (logged).
    fmi2Warning = 1,
    /// The call was not carried out completely (a step ended early); the instance can go on.
    fmi2Discard = 2,
    /// The call failed; the instance can only be reset or freed.
    fmi2Error = 3,
    /// The FMU cannot go on, with any instance.
    fmi2Fatal = 4,
    /// An asynchronous step is still running (not used by this project).
    fmi2Pending = 5,
}

impl fmi2Status {
    /// Converts a raw C int (as returned through a function pointer) into a status.
    pub fn from_raw(v: c_int) -> Option<Self> {
        Some(match v {
            0 => Self::fmi2OK,
            1 => Self::fmi2Warning,
            2 => Self::fmi2Discard,
            3 => Self::fmi2Error,
            4 => Self::fmi2Fatal,
            5 => Self::fmi2Pending,
            _ => return None,
        })
    }
    /// The status's name as the standard spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::fmi2OK => "fmi2OK",
            Self::fmi2Warning => "fmi2Warning",
            Self::fmi2Discard => "fmi2Discard",
            Self::fmi2Error => "fmi2Error",
            Self::fmi2Fatal => "fmi2Fatal",
            Self::fmi2Pending => "fmi2Pending",
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
/// What kind of instance fmi2Instantiate makes.
pub enum fmi2Type {
    /// A Model Exchange instance.
    fmi2ModelExchange = 0,
    /// A Co-Simulation instance.
    fmi2CoSimulation = 1,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
/// What fmi2Get*Status reports.
pub enum fmi2StatusKind {
    /// The status of an asynchronous step.
    fmi2DoStepStatus = 0,
    /// What a pending step is doing.
    fmi2PendingStatus = 1,
    /// The time the last step reached.
    fmi2LastSuccessfulTime = 2,
    /// Whether the FMU asks to end the run.
    fmi2Terminated = 3,
}

/// The variadic logger: `(env, instanceName, status, category, message, ...)`.
/// The status travels as a C `int`.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, c_int, fmi2String, fmi2String, ...),
>;
/// The importer's `calloc`: zeroed memory for n items of a size.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// The importer's `free`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// Called when an asynchronous step finishes.
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, c_int)>;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
/// The callbacks the importer passes to fmi2Instantiate.
pub struct fmi2CallbackFunctions {
    /// Where the FMU logs (variadic, printf-style).
    pub logger: fmi2CallbackLogger,
    /// Memory for the FMU (may be NULL only where the FMU declares canNotUseMemoryManagementFunctions).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Frees what allocateMemory gave.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// For asynchronous steps; NULL here.
    pub stepFinished: fmi2StepFinished,
    /// Passed back as the first argument of every callback.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// Function-pointer types, one per FMI 2.0 Co-Simulation function (for importers).
/// The type of `fmi2GetTypesPlatform`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
/// The type of `fmi2GetVersion`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
/// The type of `fmi2SetDebugLogging`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetDebugLoggingTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> c_int;
/// The type of `fmi2Instantiate`, as fmi2FunctionTypes.h declares it.
pub type fmi2InstantiateTYPE = unsafe extern "C" fn(
    fmi2String,
    c_int,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
/// The type of `fmi2FreeInstance`, as fmi2FunctionTypes.h declares it.
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(fmi2Component);
/// The type of `fmi2SetupExperiment`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> c_int;
/// The type of `fmi2EnterInitializationMode`, as fmi2FunctionTypes.h declares it.
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
/// The type of `fmi2ExitInitializationMode`, as fmi2FunctionTypes.h declares it.
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
/// The type of `fmi2Terminate`, as fmi2FunctionTypes.h declares it.
pub type fmi2TerminateTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
/// The type of `fmi2Reset`, as fmi2FunctionTypes.h declares it.
pub type fmi2ResetTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
/// The type of `fmi2GetReal`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetRealTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> c_int;
/// The type of `fmi2GetInteger`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Integer,
) -> c_int;
/// The type of `fmi2GetBoolean`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Boolean,
) -> c_int;
/// The type of `fmi2GetString`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetStringTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> c_int;
/// The type of `fmi2SetReal`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetRealTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> c_int;
/// The type of `fmi2SetInteger`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
) -> c_int;
/// The type of `fmi2SetBoolean`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Boolean,
) -> c_int;
/// The type of `fmi2SetString`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetStringTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2String,
) -> c_int;
/// The type of `fmi2GetFMUstate`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int;
/// The type of `fmi2SetFMUstate`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> c_int;
/// The type of `fmi2FreeFMUstate`, as fmi2FunctionTypes.h declares it.
pub type fmi2FreeFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int;
/// The type of `fmi2SerializedFMUstateSize`, as fmi2FunctionTypes.h declares it.
pub type fmi2SerializedFMUstateSizeTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> c_int;
/// The type of `fmi2SerializeFMUstate`, as fmi2FunctionTypes.h declares it.
pub type fmi2SerializeFMUstateTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> c_int;
/// The type of `fmi2DeSerializeFMUstate`, as fmi2FunctionTypes.h declares it.
pub type fmi2DeSerializeFMUstateTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> c_int;
/// The type of `fmi2GetDirectionalDerivative`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetDirectionalDerivativeTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
    *mut fmi2Real,
) -> c_int;
/// The type of `fmi2SetRealInputDerivatives`, as fmi2FunctionTypes.h declares it.
pub type fmi2SetRealInputDerivativesTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *const fmi2Real,
) -> c_int;
/// The type of `fmi2GetRealOutputDerivatives`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetRealOutputDerivativesTYPE = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *mut fmi2Real,
) -> c_int;
/// The type of `fmi2DoStep`, as fmi2FunctionTypes.h declares it.
pub type fmi2DoStepTYPE =
    unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> c_int;
/// The type of `fmi2CancelStep`, as fmi2FunctionTypes.h declares it.
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
/// The type of `fmi2GetStatus`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetStatusTYPE = unsafe extern "C" fn(fmi2Component, c_int, *mut c_int) -> c_int;
/// The type of `fmi2GetRealStatus`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetRealStatusTYPE = unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Real) -> c_int;
/// The type of `fmi2GetIntegerStatus`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetIntegerStatusTYPE =
    unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Integer) -> c_int;
/// The type of `fmi2GetBooleanStatus`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetBooleanStatusTYPE =
    unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Boolean) -> c_int;
/// The type of `fmi2GetStringStatus`, as fmi2FunctionTypes.h declares it.
pub type fmi2GetStringStatusTYPE =
    unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2String) -> c_int;

/// The names of all 34 functions a Co-Simulation FMU must export (25 common + 9 CS).
pub const CO_SIMULATION_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Receiver of formatted log messages: `(ctx, instanceName, status, category, message)`.
pub type LogSinkFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// What `componentEnvironment` must point to when [`fmi2_logger_shim`] is the logger.
#[repr(C)]
pub struct LogSink {
    /// The function that receives each formatted message (NULL: messages are dropped).
    pub sink: Option<LogSinkFn>,
    /// Passed to the sink with each message.
    pub ctx: *mut c_void,
}

extern "C" {
    /// The C shim (csrc/logger_shim.c): a variadic FMI logger that formats its message
    /// and forwards it to the [`LogSink`] passed as component environment.
    pub fn fmi2_logger_shim(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: c_int,
        category: fmi2String,
        format: fmi2String,
        ...
    );

    /// The same shim for FMI 1.0, whose logger gets the calling component and no
    /// environment: each message goes to the sink set with [`fmi1_set_sink`].
    pub fn fmi1_logger_shim(
        component: *mut c_void,
        instance: fmi2String,
        status: c_int,
        category: fmi2String,
        format: fmi2String,
        ...
    );

    /// Sets the function [`fmi1_logger_shim`] hands each formatted message to (the
    /// component, the instance name, the status, the category and the message).
    pub fn fmi1_set_sink(sink: LogSinkFn);
}
