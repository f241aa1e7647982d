//! The FMI 2.0 C ABI: status codes, enums, the callback struct and the function-pointer
//! types of every `fmi2*` function (FMI 2.0.4 standard, `fmi2FunctionTypes.h` and
//! `fmi2TypesPlatform.h`, default platform). Shared by the export layer and the importer so
//! that both sides agree on one definition.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

pub mod schema;

use std::os::raw::{c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Status`, passed by value as a C enum (an `int` on every supported platform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum fmi2Status {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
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
pub enum fmi2Type {
    fmi2ModelExchange = 0,
    fmi2CoSimulation = 1,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum fmi2StatusKind {
    fmi2DoStepStatus = 0,
    fmi2PendingStatus = 1,
    fmi2LastSuccessfulTime = 2,
    fmi2Terminated = 3,
}

/// The variadic logger: `(env, instanceName, status, category, message, ...)`.
/// The status travels as a C `int`.
pub type fmi2CallbackLogger = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, c_int, fmi2String, fmi2String, ...)>;
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, c_int)>;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// Function-pointer types, one per FMI 2.0 Co-Simulation function (for importers).
pub type fmi2GetTypesPlatformTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2GetVersionTYPE = unsafe extern "C" fn() -> *const c_char;
pub type fmi2SetDebugLoggingTYPE = unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> c_int;
pub type fmi2InstantiateTYPE =
    unsafe extern "C" fn(fmi2String, c_int, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component;
pub type fmi2FreeInstanceTYPE = unsafe extern "C" fn(fmi2Component);
pub type fmi2SetupExperimentTYPE = unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> c_int;
pub type fmi2EnterInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
pub type fmi2ExitInitializationModeTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
pub type fmi2TerminateTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
pub type fmi2ResetTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
pub type fmi2GetRealTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> c_int;
pub type fmi2GetIntegerTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> c_int;
pub type fmi2GetBooleanTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> c_int;
pub type fmi2GetStringTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> c_int;
pub type fmi2SetRealTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> c_int;
pub type fmi2SetIntegerTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> c_int;
pub type fmi2SetBooleanTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> c_int;
pub type fmi2SetStringTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> c_int;
pub type fmi2GetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int;
pub type fmi2SetFMUstateTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> c_int;
pub type fmi2FreeFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int;
pub type fmi2SerializedFMUstateSizeTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> c_int;
pub type fmi2SerializeFMUstateTYPE = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> c_int;
pub type fmi2DeSerializeFMUstateTYPE = unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> c_int;
pub type fmi2GetDirectionalDerivativeTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2ValueReference, usize, *const fmi2Real, *mut fmi2Real) -> c_int;
pub type fmi2SetRealInputDerivativesTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *const fmi2Real) -> c_int;
pub type fmi2GetRealOutputDerivativesTYPE =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer, *mut fmi2Real) -> c_int;
pub type fmi2DoStepTYPE = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> c_int;
pub type fmi2CancelStepTYPE = unsafe extern "C" fn(fmi2Component) -> c_int;
pub type fmi2GetStatusTYPE = unsafe extern "C" fn(fmi2Component, c_int, *mut c_int) -> c_int;
pub type fmi2GetRealStatusTYPE = unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Real) -> c_int;
pub type fmi2GetIntegerStatusTYPE = unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Integer) -> c_int;
pub type fmi2GetBooleanStatusTYPE = unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2Boolean) -> c_int;
pub type fmi2GetStringStatusTYPE = unsafe extern "C" fn(fmi2Component, c_int, *mut fmi2String) -> c_int;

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
pub type LogSinkFn = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// What `componentEnvironment` must point to when [`fmi2_logger_shim`] is the logger.
#[repr(C)]
pub struct LogSink {
    pub sink: Option<LogSinkFn>,
    pub ctx: *mut c_void,
}

extern "C" {
    /// The C shim (csrc/logger_shim.c): a variadic FMI logger that formats its message
    /// and forwards it to the [`LogSink`] passed as component environment.
    pub fn fmi2_logger_shim(env: fmi2ComponentEnvironment, instance: fmi2String, status: c_int, category: fmi2String, format: fmi2String, ...);
}
