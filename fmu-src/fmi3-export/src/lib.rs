//! The FMI 3.0 Co-Simulation export layer, beside the FMI 2.0 one (`fmi2-export`) and on
//! the same core (`fmi-export-core`): the same [`fmi_export_core::Model`] implementation, the same variable
//! table, the same instance (call-state checks, refusals of non-finite and out-of-range
//! values, bounded work, checked restored states) behind the `fmi3*` entry points.
//!
//! [`export_fmu3!`] exports every function of the FMI 3.0 C API for a model. The
//! Co-Simulation functions run the model; the Model Exchange and Scheduled Execution
//! instantiation functions return NULL, and the functions of clocks, events,
//! configuration mode, derivatives and arrays of another type than the model's answer
//! `fmi3Error` with a log line saying why. A model's shared library can carry both
//! versions' entry points: the FMI 2.0 and FMI 3.0 archives then hold the same binary,
//! and give the same results by construction.
//!
//! [`xml::model_description`] writes the FMI 3.0 modelDescription.xml from the table.

#![warn(missing_docs)]

pub mod ffi;
pub mod xml;

pub use fmi_export_core;

use std::os::raw::{c_char, c_int, c_void};

/// `fmi3Status`: the values of FMI 2.0's status, without `fmi2Pending`.
pub type Fmi3Status = c_int;
/// `fmi3Instance`.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
/// `fmi3String`.
pub type Fmi3String = *const c_char;
/// `fmi3Boolean` (C's `bool`), read as a byte so that a host's other non-zero values are
/// true rather than undefined.
pub type Fmi3Boolean = u8;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3LogMessageCallback`.
pub type Fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(
        env: Fmi3InstanceEnvironment,
        status: Fmi3Status,
        category: Fmi3String,
        message: Fmi3String,
    ),
>;

/// Exports the FMI 3.0 Co-Simulation C API for a model type (call it once, in the crate
/// that builds the FMU's cdylib, beside `fmi2_export::export_fmu!`).
#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        mod __fmi3_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use std::os::raw::{c_char, c_int, c_void};
            use $crate::ffi;
            use $crate::{Fmi3Boolean as B, Fmi3Byte, Fmi3FmuState, Fmi3Instance as I, Fmi3InstanceEnvironment, Fmi3LogMessageCallback};
            use $crate::{Fmi3Status as S, Fmi3String, Fmi3ValueReference as VR};
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                ffi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: I, on: B, n: usize, cats: *const Fmi3String) -> S {
                unsafe { ffi::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: Fmi3String,
                token: Fmi3String,
                resources: Fmi3String,
                _visible: B,
                logging: B,
                event_mode_used: B,
                _early_return_allowed: B,
                required: *const VR,
                n_required: usize,
                env: Fmi3InstanceEnvironment,
                log: Fmi3LogMessageCallback,
                _intermediate: *const c_void,
            ) -> I {
                unsafe { ffi::instantiate_co_simulation::<M>(name, token, resources, logging, event_mode_used, required, n_required, env, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: B,
                _logging: B,
                env: Fmi3InstanceEnvironment,
                log: Fmi3LogMessageCallback,
            ) -> I {
                unsafe { ffi::instantiate_other::<M>("fmi3InstantiateModelExchange", name, env, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                name: Fmi3String,
                _token: Fmi3String,
                _resources: Fmi3String,
                _visible: B,
                _logging: B,
                env: Fmi3InstanceEnvironment,
                log: Fmi3LogMessageCallback,
                _clock_update: *const c_void,
                _lock: *const c_void,
                _unlock: *const c_void,
            ) -> I {
                unsafe { ffi::instantiate_other::<M>("fmi3InstantiateScheduledExecution", name, env, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: I) {
                unsafe { $crate::fmi_export_core::calls::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(c: I, tol_defined: B, tol: f64, start: f64, stop_defined: B, stop: f64) -> S {
                unsafe { ffi::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: I) -> S {
                unsafe { $crate::fmi_export_core::calls::exit_initialization_mode::<M>(c, $crate::fmi_export_core::state::Func2::ExitInitializationMode) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: I) -> S {
                unsafe { ffi::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: I) -> S {
                unsafe { $crate::fmi_export_core::calls::reset::<M>(c, $crate::fmi_export_core::state::Func2::Reset) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: I,
                t: f64,
                h: f64,
                _no_set_prior: B,
                event_handling_needed: *mut B,
                terminate: *mut B,
                early_return: *mut B,
                last_successful_time: *mut f64,
            ) -> S {
                unsafe { ffi::do_step::<M>(c, t, h, event_handling_needed, terminate, early_return, last_successful_time) }
            }

            // The model's types: Float64, Int32, Boolean, String.
            $crate::__fmi3_typed!(fmi3GetFloat64, get_float64, fmi3SetFloat64, set_float64, f64);
            $crate::__fmi3_typed!(fmi3GetInt32, get_int32, fmi3SetInt32, set_int32, i32);
            $crate::__fmi3_typed!(fmi3GetBoolean, get_boolean, fmi3SetBoolean, set_boolean, B);
            $crate::__fmi3_typed!(fmi3GetString, get_string, fmi3SetString, set_string, Fmi3String);

            // Types the model has no variable of: any reference is refused by name.
            $crate::__fmi3_no_type!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
            $crate::__fmi3_no_type!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
            $crate::__fmi3_no_type!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
            $crate::__fmi3_no_type!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
            $crate::__fmi3_no_type!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
            $crate::__fmi3_no_type!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
            $crate::__fmi3_no_type!(fmi3GetInt64, fmi3SetInt64, i64, "Int64");
            $crate::__fmi3_no_type!(fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: I, vr: *const VR, n: usize, _sizes: *mut usize, _v: *mut *const u8, nv: usize) -> S {
                unsafe { ffi::no_type::<M>(c, "fmi3GetBinary", "Binary", vr, n, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: I, vr: *const VR, n: usize, _sizes: *const usize, _v: *const *const u8, nv: usize) -> S {
                unsafe { ffi::no_type::<M>(c, "fmi3SetBinary", "Binary", vr, n, nv) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(c: I, vr: *const VR, n: usize, _v: *mut B) -> S {
                unsafe { ffi::no_type::<M>(c, "fmi3GetClock", "Clock", vr, n, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(c: I, vr: *const VR, n: usize, _v: *const B) -> S {
                unsafe { ffi::no_type::<M>(c, "fmi3SetClock", "Clock", vr, n, n) }
            }

            // FMU state: the FMI 2.0 layer's handles and bytes, in FMI 3.0's states.
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: I, s: *mut Fmi3FmuState) -> S {
                unsafe { ffi::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: I, s: Fmi3FmuState) -> S {
                unsafe { ffi::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: I, s: *mut Fmi3FmuState) -> S {
                unsafe { ffi::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: I, s: Fmi3FmuState, n: *mut usize) -> S {
                unsafe { ffi::serialized_fmu_state_size::<M>(c, s, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: I, s: Fmi3FmuState, b: *mut Fmi3Byte, n: usize) -> S {
                unsafe { ffi::serialize_fmu_state::<M>(c, s, b, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: I, b: *const Fmi3Byte, n: usize, s: *mut Fmi3FmuState) -> S {
                unsafe { ffi::deserialize_fmu_state::<M>(c, b, n, s) }
            }

            // What a Co-Simulation FMU without events, clocks or derivatives does not provide.
            $crate::__fmi3_refused! {
                fmi3EnterEventMode() => "hasEventMode is false";
                fmi3EnterStepMode() => "hasEventMode is false: the FMU is in Step Mode after fmi3ExitInitializationMode";
                fmi3EnterConfigurationMode() => "the model has no structural parameters";
                fmi3ExitConfigurationMode() => "the model has no structural parameters";
                fmi3GetNumberOfVariableDependencies(_vr: VR, _n: *mut usize) => "the model description declares no dependencies";
                fmi3GetVariableDependencies(_dep: VR, _ei: *mut usize, _ind: *mut VR, _eii: *mut usize, _kinds: *mut c_int, _n: usize) => "the model description declares no dependencies";
                fmi3GetDirectionalDerivative(_u: *const VR, _nu: usize, _k: *const VR, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize) => "providesDirectionalDerivatives is false";
                fmi3GetAdjointDerivative(_u: *const VR, _nu: usize, _k: *const VR, _nk: usize, _seed: *const f64, _ns: usize, _sens: *mut f64, _nsens: usize) => "providesAdjointDerivatives is false";
                fmi3GetOutputDerivatives(_vr: *const VR, _n: usize, _o: *const i32, _v: *mut f64, _nv: usize) => "maxOutputDerivativeOrder is 0";
                fmi3GetIntervalDecimal(_vr: *const VR, _n: usize, _i: *mut f64, _q: *mut c_int) => "the model has no clocks";
                fmi3GetIntervalFraction(_vr: *const VR, _n: usize, _k: *mut u64, _r: *mut u64, _q: *mut c_int) => "the model has no clocks";
                fmi3GetShiftDecimal(_vr: *const VR, _n: usize, _s: *mut f64) => "the model has no clocks";
                fmi3GetShiftFraction(_vr: *const VR, _n: usize, _k: *mut u64, _r: *mut u64) => "the model has no clocks";
                fmi3SetIntervalDecimal(_vr: *const VR, _n: usize, _i: *const f64) => "the model has no clocks";
                fmi3SetIntervalFraction(_vr: *const VR, _n: usize, _k: *const u64, _r: *const u64) => "the model has no clocks";
                fmi3SetShiftDecimal(_vr: *const VR, _n: usize, _s: *const f64) => "the model has no clocks";
                fmi3SetShiftFraction(_vr: *const VR, _n: usize, _k: *const u64, _r: *const u64) => "the model has no clocks";
                fmi3EvaluateDiscreteStates() => "hasEventMode is false";
                fmi3UpdateDiscreteStates(_update: *mut B, _stop: *mut B, _nominals: *mut B, _values: *mut B, _defined: *mut B, _next: *mut f64) => "hasEventMode is false";
                fmi3EnterContinuousTimeMode() => "the FMU is Co-Simulation only";
                fmi3CompletedIntegratorStep(_p: B, _e: *mut B, _t: *mut B) => "the FMU is Co-Simulation only";
                fmi3SetTime(_t: f64) => "the FMU is Co-Simulation only";
                fmi3SetContinuousStates(_x: *const f64, _n: usize) => "the FMU is Co-Simulation only";
                fmi3GetContinuousStateDerivatives(_x: *mut f64, _n: usize) => "the FMU is Co-Simulation only";
                fmi3GetEventIndicators(_x: *mut f64, _n: usize) => "the FMU is Co-Simulation only";
                fmi3GetContinuousStates(_x: *mut f64, _n: usize) => "the FMU is Co-Simulation only";
                fmi3GetNominalsOfContinuousStates(_x: *mut f64, _n: usize) => "the FMU is Co-Simulation only";
                fmi3GetNumberOfEventIndicators(_n: *mut usize) => "the FMU is Co-Simulation only";
                fmi3GetNumberOfContinuousStates(_n: *mut usize) => "the FMU is Co-Simulation only";
                fmi3ActivateModelPartition(_clock: VR, _t: f64) => "the FMU is Co-Simulation only";
            }
        }
    };
}

/// Entry points that answer fmi3Error with a log line saying why (used by [`export_fmu3!`]):
/// each function's name, its arguments after the instance, and the reason.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_refused {
    ($($name:ident($($arg:ident: $ty:ty),*) => $why:literal;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(c: I, $($arg: $ty),*) -> S {
                unsafe { ffi::refuse::<M>(c, stringify!($name), $why) }
            }
        )*
    };
}

/// The getter and setter of one of the model's types, calling `ffi`'s (used by
/// [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_typed {
    ($get:ident, $ffi_get:ident, $set:ident, $ffi_set:ident, $ty:ty) => {
        #[no_mangle]
        pub unsafe extern "C" fn $get(c: I, vr: *const VR, n: usize, v: *mut $ty, nv: usize) -> S {
            unsafe { ffi::$ffi_get::<M>(c, vr, n, v, nv) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: I,
            vr: *const VR,
            n: usize,
            v: *const $ty,
            nv: usize,
        ) -> S {
            unsafe { ffi::$ffi_set::<M>(c, vr, n, v, nv) }
        }
    };
}

/// The getter and setter of a type the model has no variable of (used by [`export_fmu3!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_type {
    ($get:ident, $set:ident, $ty:ty, $name:literal) => {
        #[no_mangle]
        pub unsafe extern "C" fn $get(c: I, vr: *const VR, n: usize, _v: *mut $ty, nv: usize) -> S {
            unsafe { ffi::no_type::<M>(c, stringify!($get), $name, vr, n, nv) }
        }
        #[no_mangle]
        pub unsafe extern "C" fn $set(
            c: I,
            vr: *const VR,
            n: usize,
            _v: *const $ty,
            nv: usize,
        ) -> S {
            unsafe { ffi::no_type::<M>(c, stringify!($set), $name, vr, n, nv) }
        }
    };
}

/// The main of a model's description printer (used by `cargo xtask fmus`): the FMI 2.0
/// modelDescription.xml; with `--fmi3`, the FMI 3.0 one; with `--documentation`, the
/// FMU's documentation/index.html.
pub fn print_description(info: &fmi_export_core::ModelInfo) {
    let flag = |f: &str| std::env::args().any(|a| a == f);
    if flag("--documentation") {
        print!("{}", info.documentation());
    } else if flag("--fmi3") {
        print!("{}", xml::model_description(info));
    } else {
        print!("{}", info.model_description());
    }
}

/// Compares the committed model descriptions of both versions, `<dir>/<id>.xml` and
/// `<dir>/3.0/<id>.xml`, with those the table gives; `Err` names a stale one and how to
/// regenerate it.
pub fn check_committed(info: &fmi_export_core::ModelInfo, dir: &str) -> Result<(), String> {
    info.check_committed(dir)?;
    let path = std::path::Path::new(dir).join("3.0").join(format!("{}.xml", info.model_identifier));
    if std::fs::read_to_string(&path).unwrap_or_default() == xml::model_description(info) {
        Ok(())
    } else {
        Err(format!("{} is stale: run `cargo xtask model-descriptions`", path.display()))
    }
}
