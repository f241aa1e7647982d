//! The FMI 2.0 Co-Simulation export layer shared by every FMU of the project: the ABI of
//! FMI 2.0 on the version-neutral core (`fmi-export-core`, re-exported here under the
//! names models have always used).
//!
//! A model implements the safe [`Model`] trait and declares its variables once with a
//! [`ModelBuilder`]; [`export_fmu!`] then exports all 34 `fmi2*` functions for it. The
//! layer checks the call sequence from one table ([`state`]), refuses bad values before
//! anything is applied, saves FMU states as plain data, logs only through the callback,
//! and never lets a panic cross the C boundary.
//!
//! A minimal FMU, y = k u, whose crate is built as a `cdylib`:
//!
//! ```
//! use fmi2_export::{Ctx, Model, ModelBuilder, ModelError, ModelInfo, RealVar, StepOutcome, Values};
//! use serde::{Deserialize, Serialize};
//! use std::sync::OnceLock;
//!
//! struct Vars {
//!     u: RealVar,
//!     k: RealVar,
//!     y: RealVar,
//! }
//!
//! fn built() -> &'static (ModelInfo, Vars) {
//!     static B: OnceLock<(ModelInfo, Vars)> = OnceLock::new();
//!     B.get_or_init(|| {
//!         let mut b = ModelBuilder::new("Gain", "y = k u", "2026-01-01T00:00:00Z");
//!         let v = Vars {
//!             u: b.real("u").input(0.0).add(),
//!             k: b.real("k").parameter(2.0).desc("gain").add(),
//!             y: b.real("y").output().add(),
//!         };
//!         (b.finish(), v)
//!     })
//! }
//!
//! #[derive(Clone, Serialize, Deserialize)]
//! pub struct Gain;
//!
//! impl Model for Gain {
//!     fn info() -> &'static ModelInfo {
//!         &built().0
//!     }
//!     fn new() -> Self {
//!         Gain
//!     }
//!     fn initialize(&mut self, _v: &Values, _t0: f64, _ctx: &Ctx) -> Result<(), ModelError> {
//!         Ok(())
//!     }
//!     fn outputs(&self, v: &mut Values) {
//!         let x = &built().1;
//!         v.set_real(x.y, v.real(x.k) * v.real(x.u));
//!     }
//!     fn step(&mut self, _v: &Values, _t: f64, _h: f64, _ctx: &Ctx) -> Result<StepOutcome, ModelError> {
//!         Ok(StepOutcome::Continue)
//!     }
//! }
//!
//! // The 34 fmi2* entry points of the shared library.
//! fmi2_export::export_fmu!(crate::Gain);
//!
//! fn main() {
//!     // Its modelDescription.xml, with a GUID that is a hash of the description.
//!     let info = Gain::info();
//!     let xml = fmi2_export::xml::model_description(info, &fmi2_export::xml::guid_of(info));
//!     assert!(xml.contains(r#"name="k""#) && xml.contains(r#"causality="parameter""#));
//! }
//! ```

#![warn(missing_docs)]

pub mod ffi;

pub use fmi2_abi;
pub use fmi_export_core;
/// The FMI 2.0 model description of a table and its GUID.
pub use fmi_export_core::fmi2_xml as xml;
pub use fmi_export_core::{builder, instance, log, model, state, uri, vars};
pub use fmi_export_core::{declare_variables, variable_table};
pub use fmi_export_core::{
    BoolVar, Causality, Ctx, IntVar, Model, ModelBuilder, ModelError, ModelInfo, RealVar,
    StepOutcome, StrVar, Values, VarType,
};

/// One exported entry point's call into the generic `ffi` function of the model `M` in
/// scope (used by [`export_fmu!`]).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_forward {
    ($f:ident($($arg:expr),*)) => {
        // SAFETY: the host passes the entry point's arguments as FMI 2.0 defines them
        // (each pointer NULL or valid for the count given with it, a component from
        // fmi2Instantiate); every `ffi` function checks NULL before it dereferences.
        unsafe { $crate::ffi::$f::<M>($($arg),*) }
    };
}

/// Exports the 34 FMI 2.0 Co-Simulation functions for a model type. Call it once, in the
/// crate that builds the FMU's cdylib.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use std::os::raw::{c_char, c_int};
            use $crate::ffi;
            use $crate::fmi2_abi::*;
            use $crate::state::Func2;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                ffi::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                ffi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> c_int {
                $crate::__fmi2_forward!(set_debug_logging(c, on, n, cats))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: c_int,
                guid: fmi2String,
                res: fmi2String,
                f: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging: fmi2Boolean,
            ) -> fmi2Component {
                $crate::__fmi2_forward!(instantiate(name, ty, guid, res, f, visible, logging))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                $crate::__fmi2_forward!(free_instance(c))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                td: fmi2Boolean,
                tol: fmi2Real,
                t0: fmi2Real,
                sd: fmi2Boolean,
                t1: fmi2Real,
            ) -> c_int {
                $crate::__fmi2_forward!(setup_experiment(c, td, tol, t0, sd, t1))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> c_int {
                $crate::__fmi2_forward!(enter_initialization_mode(c))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> c_int {
                $crate::__fmi2_forward!(exit_initialization_mode(c))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> c_int {
                $crate::__fmi2_forward!(terminate(c))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> c_int {
                $crate::__fmi2_forward!(reset(c))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> c_int {
                $crate::__fmi2_forward!(get_real(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> c_int {
                $crate::__fmi2_forward!(get_integer(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> c_int {
                $crate::__fmi2_forward!(get_boolean(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> c_int {
                $crate::__fmi2_forward!(get_string(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> c_int {
                $crate::__fmi2_forward!(set_real(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> c_int {
                $crate::__fmi2_forward!(set_integer(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> c_int {
                $crate::__fmi2_forward!(set_boolean(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> c_int {
                $crate::__fmi2_forward!(set_string(c, vr, n, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> c_int {
                $crate::__fmi2_forward!(get_fmu_state(c, s))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> c_int {
                $crate::__fmi2_forward!(set_fmu_state(c, s))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> c_int {
                $crate::__fmi2_forward!(free_fmu_state(c, s))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                n: *mut usize,
            ) -> c_int {
                $crate::__fmi2_forward!(serialized_fmu_state_size(c, s, n))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                n: usize,
            ) -> c_int {
                $crate::__fmi2_forward!(serialize_fmu_state(c, s, b, n))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                n: usize,
                s: *mut fmi2FMUstate,
            ) -> c_int {
                $crate::__fmi2_forward!(deserialize_fmu_state(c, b, n, s))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: usize,
                _z: *const fmi2ValueReference,
                _nz: usize,
                _dv: *const fmi2Real,
                _df: *mut fmi2Real,
            ) -> c_int {
                $crate::__fmi2_forward!(unsupported(
                    c,
                    Func2::GetDirectionalDerivative,
                    "providesDirectionalDerivative is false"
                ))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> c_int {
                $crate::__fmi2_forward!(unsupported(
                    c,
                    Func2::SetRealInputDerivatives,
                    "canInterpolateInputs is false"
                ))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> c_int {
                $crate::__fmi2_forward!(unsupported(
                    c,
                    Func2::GetRealOutputDerivatives,
                    "maxOutputDerivativeOrder is 0"
                ))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                p: fmi2Boolean,
            ) -> c_int {
                $crate::__fmi2_forward!(do_step(c, t, h, p))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> c_int {
                $crate::__fmi2_forward!(unsupported(
                    c,
                    Func2::CancelStep,
                    "steps never run asynchronously"
                ))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: c_int,
                v: *mut c_int,
            ) -> c_int {
                $crate::__fmi2_forward!(get_status(c, k, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: c_int,
                v: *mut fmi2Real,
            ) -> c_int {
                $crate::__fmi2_forward!(get_real_status(c, k, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                _k: c_int,
                _v: *mut fmi2Integer,
            ) -> c_int {
                $crate::__fmi2_forward!(unsupported(
                    c,
                    Func2::GetIntegerStatus,
                    "no integer status is defined for Co-Simulation"
                ))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: c_int,
                v: *mut fmi2Boolean,
            ) -> c_int {
                $crate::__fmi2_forward!(get_boolean_status(c, k, v))
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                _k: c_int,
                _v: *mut fmi2String,
            ) -> c_int {
                $crate::__fmi2_forward!(unsupported(
                    c,
                    Func2::GetStringStatus,
                    "asynchronous steps are not provided"
                ))
            }
        }
    };
}
