//! Loading an FMI 3.0 Co-Simulation binary and calling it behind the same [`Slave`]
//! interface as an FMI 2.0 instance, so that both run in one system.
//!
//! Supported: `fmi3InstantiateCoSimulation` without event mode, early return or
//! intermediate update; scalar Float64, Float32, Int8–Int64, UInt8–UInt64, Boolean and
//! String variables (Float32 is exchanged as f64, the integer types as i128, which holds
//! each exactly, with their ranges checked on every set); `fmi3DoStep` with `terminateSimulation` ending the run;
//! serialized FMU states. Arrays, Binary and Clock variables are refused by name when a
//! system uses them (see `md3`).

use crate::error::{Error, Result};
use crate::fmi::{c_text, opt_sym, sym, Slave, StepResult};
use crate::log::LogContext;
use std::collections::HashMap;
use std::ffi::CString;
use std::os::raw::{c_char, c_int, c_void};
use std::path::Path;

type Inst = *mut c_void;
type LogFn = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);
type IntermediateFn =
    unsafe extern "C" fn(*mut c_void, f64, bool, bool, bool, bool, *mut u8, *mut f64);
type InstantiateFn = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    bool,
    bool,
    *const u32,
    usize,
    *mut c_void,
    Option<LogFn>,
    Option<IntermediateFn>,
) -> Inst;
type InstFn = unsafe extern "C" fn(Inst) -> c_int;
type FreeFn = unsafe extern "C" fn(Inst);
type EnterInitFn = unsafe extern "C" fn(Inst, bool, f64, f64, bool, f64) -> c_int;
type DebugFn = unsafe extern "C" fn(Inst, bool, usize, *const *const c_char) -> c_int;
type GetFn<T> = unsafe extern "C" fn(Inst, *const u32, usize, *mut T, usize) -> c_int;
type SetFn<T> = unsafe extern "C" fn(Inst, *const u32, usize, *const T, usize) -> c_int;
/// fmi3InstantiateModelExchange.
type InstantiateMeFn = unsafe extern "C" fn(
    *const c_char,
    *const c_char,
    *const c_char,
    bool,
    bool,
    *mut c_void,
    Option<LogFn>,
) -> Inst;
type DoStepFn =
    unsafe extern "C" fn(Inst, f64, f64, bool, *mut u8, *mut u8, *mut u8, *mut f64) -> c_int;
type GetStateFn = unsafe extern "C" fn(Inst, *mut *mut c_void) -> c_int;
type SetStateFn = unsafe extern "C" fn(Inst, *mut c_void) -> c_int;
type StateSizeFn = unsafe extern "C" fn(Inst, *mut c_void, *mut usize) -> c_int;
type SerializeFn = unsafe extern "C" fn(Inst, *mut c_void, *mut u8, usize) -> c_int;
type DeserializeFn = unsafe extern "C" fn(Inst, *const u8, usize, *mut *mut c_void) -> c_int;
type VersionFn = unsafe extern "C" fn() -> *const c_char;

/// The scalar type of an FMI 3.0 variable, which picks its getter and setter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Type3 {
    /// 64-bit floating point (`fmi3Float64`).
    Float64,
    /// 32-bit floating point, exchanged as f64.
    Float32,
    /// Signed 8-bit integer.
    Int8,
    /// Unsigned 8-bit integer.
    UInt8,
    /// Signed 16-bit integer.
    Int16,
    /// Unsigned 16-bit integer.
    UInt16,
    /// Signed 32-bit integer.
    Int32,
    /// Unsigned 32-bit integer.
    UInt32,
    /// Signed 64-bit integer (also an Enumeration).
    Int64,
    /// Unsigned 64-bit integer.
    UInt64,
    /// Boolean (`fmi3Boolean`, one byte).
    Boolean,
    /// UTF-8 string.
    String,
}

impl Type3 {
    /// The element name in modelDescription.xml (`Enumeration` is read as Int64).
    pub fn parse(tag: &str) -> Option<Self> {
        Some(match tag {
            "Float64" => Self::Float64,
            "Float32" => Self::Float32,
            "Int8" => Self::Int8,
            "UInt8" => Self::UInt8,
            "Int16" => Self::Int16,
            "UInt16" => Self::UInt16,
            "Int32" => Self::Int32,
            "UInt32" => Self::UInt32,
            "Int64" | "Enumeration" => Self::Int64,
            "UInt64" => Self::UInt64,
            "Boolean" => Self::Boolean,
            "String" => Self::String,
            _ => return None,
        })
    }

    /// The range of an integer type.
    pub fn range(self) -> Option<(i128, i128)> {
        Some(match self {
            Self::Int8 => (i8::MIN as i128, i8::MAX as i128),
            Self::UInt8 => (0, u8::MAX as i128),
            Self::Int16 => (i16::MIN as i128, i16::MAX as i128),
            Self::UInt16 => (0, u16::MAX as i128),
            Self::Int32 => (i32::MIN as i128, i32::MAX as i128),
            Self::UInt32 => (0, u32::MAX as i128),
            Self::Int64 => (i64::MIN as i128, i64::MAX as i128),
            Self::UInt64 => (0, u64::MAX as i128),
            _ => return None,
        })
    }
}

/// Each variable's type and name by value reference, from the model description.
pub type TypeMap = HashMap<u32, (Type3, String)>;

/// The functions of an FMI 3.0 Co-Simulation binary this master calls.
pub struct Library3 {
    _lib: libloading::Library,
    get_version: VersionFn,
    instantiate: Option<InstantiateFn>,
    /// fmi3InstantiateModelExchange and the Model Exchange functions, where the binary
    /// exports them all.
    pub(crate) me: Option<(InstantiateMeFn, crate::me::MeFunctions)>,
    free_instance: FreeFn,
    set_debug_logging: DebugFn,
    enter_init: EnterInitFn,
    exit_init: InstFn,
    terminate: InstFn,
    get_f64: GetFn<f64>,
    set_f64: SetFn<f64>,
    get_f32: GetFn<f32>,
    set_f32: SetFn<f32>,
    get_i8: GetFn<i8>,
    set_i8: SetFn<i8>,
    get_u8: GetFn<u8>,
    set_u8: SetFn<u8>,
    get_i16: GetFn<i16>,
    set_i16: SetFn<i16>,
    get_u16: GetFn<u16>,
    set_u16: SetFn<u16>,
    get_i32: GetFn<i32>,
    set_i32: SetFn<i32>,
    get_u32: GetFn<u32>,
    set_u32: SetFn<u32>,
    get_i64: GetFn<i64>,
    set_i64: SetFn<i64>,
    get_u64: GetFn<u64>,
    set_u64: SetFn<u64>,
    get_bool: GetFn<u8>,
    set_bool: SetFn<u8>,
    get_string: GetFn<*const c_char>,
    set_string: SetFn<*const c_char>,
    do_step: Option<DoStepFn>,
    get_state: Option<GetStateFn>,
    set_state: Option<SetStateFn>,
    free_state: Option<GetStateFn>,
    state_size: Option<StateSizeFn>,
    serialize: Option<SerializeFn>,
    deserialize: Option<DeserializeFn>,
}

impl Library3 {
    /// Loads the binary after the same whole-ELF check as an FMI 2.0 binary.
    pub fn load(path: &Path) -> Result<Self> {
        let lib = crate::fmi::open_library(path)?;
        Ok(Library3 {
            get_version: sym!(lib, path, "fmi3GetVersion"),
            instantiate: opt_sym!(lib, "fmi3InstantiateCoSimulation"),
            me: opt_sym!(lib, "fmi3InstantiateModelExchange")
                .and_then(|i| Some((i, crate::me::MeFunctions::load3(&lib)?))),
            free_instance: sym!(lib, path, "fmi3FreeInstance"),
            set_debug_logging: sym!(lib, path, "fmi3SetDebugLogging"),
            enter_init: sym!(lib, path, "fmi3EnterInitializationMode"),
            exit_init: sym!(lib, path, "fmi3ExitInitializationMode"),
            terminate: sym!(lib, path, "fmi3Terminate"),
            get_f64: sym!(lib, path, "fmi3GetFloat64"),
            set_f64: sym!(lib, path, "fmi3SetFloat64"),
            get_f32: sym!(lib, path, "fmi3GetFloat32"),
            set_f32: sym!(lib, path, "fmi3SetFloat32"),
            get_i8: sym!(lib, path, "fmi3GetInt8"),
            set_i8: sym!(lib, path, "fmi3SetInt8"),
            get_u8: sym!(lib, path, "fmi3GetUInt8"),
            set_u8: sym!(lib, path, "fmi3SetUInt8"),
            get_i16: sym!(lib, path, "fmi3GetInt16"),
            set_i16: sym!(lib, path, "fmi3SetInt16"),
            get_u16: sym!(lib, path, "fmi3GetUInt16"),
            set_u16: sym!(lib, path, "fmi3SetUInt16"),
            get_i32: sym!(lib, path, "fmi3GetInt32"),
            set_i32: sym!(lib, path, "fmi3SetInt32"),
            get_u32: sym!(lib, path, "fmi3GetUInt32"),
            set_u32: sym!(lib, path, "fmi3SetUInt32"),
            get_i64: sym!(lib, path, "fmi3GetInt64"),
            set_i64: sym!(lib, path, "fmi3SetInt64"),
            get_u64: sym!(lib, path, "fmi3GetUInt64"),
            set_u64: sym!(lib, path, "fmi3SetUInt64"),
            get_bool: sym!(lib, path, "fmi3GetBoolean"),
            set_bool: sym!(lib, path, "fmi3SetBoolean"),
            get_string: sym!(lib, path, "fmi3GetString"),
            set_string: sym!(lib, path, "fmi3SetString"),
            do_step: opt_sym!(lib, "fmi3DoStep"),
            get_state: opt_sym!(lib, "fmi3GetFMUState"),
            set_state: opt_sym!(lib, "fmi3SetFMUState"),
            free_state: opt_sym!(lib, "fmi3FreeFMUState"),
            state_size: opt_sym!(lib, "fmi3SerializedFMUStateSize"),
            serialize: opt_sym!(lib, "fmi3SerializeFMUState"),
            deserialize: opt_sym!(lib, "fmi3DeserializeFMUState"),
            _lib: lib,
        })
    }

    /// `fmi3GetVersion` of the binary.
    pub fn version(&self) -> String {
        // SAFETY: returns NULL or a static NUL-terminated string.
        unsafe { c_text((self.get_version)()) }
    }
}

unsafe extern "C" fn log3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: env is the LogContext boxed for this instance; the strings are valid for the call.
        let c = unsafe { &*(env as *const LogContext) };
        let (cat, msg) = unsafe { (c_text(category), c_text(message)) };
        c.message(status >= 3, status == 0, status_name(status), &cat, &msg);
    });
}

fn status_name(s: c_int) -> &'static str {
    match s {
        0 => "fmi3OK",
        1 => "fmi3Warning",
        2 => "fmi3Discard",
        3 => "fmi3Error",
        4 => "fmi3Fatal",
        _ => "fmi3 status ?",
    }
}

/// One instance of an FMI 3.0 Co-Simulation FMU.
pub struct Instance3<'lib> {
    lib: &'lib Library3,
    pub(crate) c: Inst,
    pub(crate) name: String,
    pub(crate) time: f64,
    types: &'lib TypeMap,
    /// fmi3EnterInitializationMode takes the experiment that FMI 2.0 sets up separately.
    experiment: (Option<f64>, f64, Option<f64>),
    log: Box<LogContext>,
}

// SAFETY: calls are never concurrent (`&mut self` on every call), as FMI 3.0 allows an
// instance to be used from another thread then.
unsafe impl Send for Instance3<'_> {}

/// The instance name, the instantiation token and the resource folder (FMI 3.0 passes a
/// path ending in a separator) as C strings.
fn instantiation_strings(
    name: &str,
    token: &str,
    resource_dir: &Path,
) -> Result<(CString, CString, CString)> {
    let cs = |s: &str| {
        CString::new(s).map_err(|_| Error::Library(format!("\"{s}\" contains a NUL byte")))
    };
    let res = format!("{}{}", resource_dir.display(), std::path::MAIN_SEPARATOR);
    Ok((cs(name)?, cs(token)?, cs(&res)?))
}

impl<'lib> Instance3<'lib> {
    /// `fmi3InstantiateCoSimulation` without event mode, early return or intermediate
    /// update; `resource_dir` is the unpacked `resources/` folder (FMI 3.0 passes a path).
    pub fn new(
        lib: &'lib Library3,
        types: &'lib TypeMap,
        name: &str,
        token: &str,
        resource_dir: &Path,
        echo_info: bool,
    ) -> Result<Self> {
        let (Some(instantiate), Some(_)) = (lib.instantiate, lib.do_step) else {
            return Err(Error::Library(format!(
                "instance \"{name}\": the binary does not export fmi3InstantiateCoSimulation and fmi3DoStep, which Co-Simulation needs"
            )));
        };
        let log = Box::new(LogContext::new(name, echo_info));
        let (n, t, r) = instantiation_strings(name, token, resource_dir)?;
        // SAFETY: every pointer is valid for the call; the log context is boxed and lives
        // as long as the instance.
        let c = unsafe {
            instantiate(
                n.as_ptr(),
                t.as_ptr(),
                r.as_ptr(),
                false,
                echo_info,
                false,
                false,
                std::ptr::null(),
                0,
                &*log as *const LogContext as *mut c_void,
                Some(log3),
                None,
            )
        };
        Self::made(lib, types, name, log, c, "fmi3InstantiateCoSimulation")
    }

    /// `fmi3InstantiateModelExchange`, for rampsim to integrate (see `me`).
    pub(crate) fn new_me(
        lib: &'lib Library3,
        types: &'lib TypeMap,
        name: &str,
        token: &str,
        resource_dir: &Path,
        echo_info: bool,
    ) -> Result<Self> {
        let Some((instantiate, _)) = lib.me else {
            return Err(Error::Library(format!(
                "instance \"{name}\": the binary does not export the FMI 3.0 Model Exchange functions"
            )));
        };
        let log = Box::new(LogContext::new(name, echo_info));
        let (n, t, r) = instantiation_strings(name, token, resource_dir)?;
        // SAFETY: as for `new`.
        let c = unsafe {
            instantiate(
                n.as_ptr(),
                t.as_ptr(),
                r.as_ptr(),
                false,
                echo_info,
                &*log as *const LogContext as *mut c_void,
                Some(log3),
            )
        };
        Self::made(lib, types, name, log, c, "fmi3InstantiateModelExchange")
    }

    /// The instance an instantiation function returned (NULL: the error with what it
    /// logged).
    fn made(
        lib: &'lib Library3,
        types: &'lib TypeMap,
        name: &str,
        log: Box<LogContext>,
        c: Inst,
        function: &'static str,
    ) -> Result<Self> {
        log.instantiated(function, c.is_null())?;
        Ok(Instance3 {
            lib,
            c,
            name: name.to_string(),
            time: 0.0,
            types,
            experiment: (None, 0.0, None),
            log,
        })
    }

    pub(crate) fn check(&self, function: &'static str, status: c_int) -> Result<c_int> {
        self.log
            .ended(function, !(0..=2).contains(&status), status_name(status), self.time)
            .map(|_| status)
    }

    fn type_of(&self, vr: u32) -> Result<(Type3, &str)> {
        self.types.get(&vr).map(|(t, n)| (*t, n.as_str())).ok_or_else(|| {
            Error::Library(format!(
                "instance \"{}\": no variable has value reference {vr}",
                self.name
            ))
        })
    }

    fn wrong(&self, name: &str, ty: Type3, what: &str) -> Error {
        Error::Library(format!("instance \"{}\": {name} is {ty:?}, not {what}", self.name))
    }

    fn get1<T: Default + Copy>(&self, f: GetFn<T>, function: &'static str, vr: u32) -> Result<T> {
        let mut x = [T::default()];
        // SAFETY: one value reference and one value.
        let s = unsafe { f(self.c, &vr, 1, x.as_mut_ptr(), 1) };
        self.check(function, s)?;
        Ok(x[0])
    }

    fn set1<T: Copy>(&self, f: SetFn<T>, function: &'static str, vr: u32, x: T) -> Result<()> {
        // SAFETY: one value reference and one value.
        let s = unsafe { f(self.c, &vr, 1, &x, 1) };
        self.check(function, s).map(|_| ())
    }
}

impl Slave for Instance3<'_> {
    fn name(&self) -> &str {
        &self.name
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.experiment = (tolerance, start, stop);
        self.time = start;
        Ok(())
    }

    fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        // SAFETY: zero categories with a NULL array.
        let s = unsafe { (self.lib.set_debug_logging)(self.c, on, 0, std::ptr::null()) };
        self.check("fmi3SetDebugLogging", s).map(|_| ())
    }

    fn enter_initialization_mode(&mut self) -> Result<()> {
        let (tol, start, stop) = self.experiment;
        // SAFETY: valid instance.
        let s = unsafe {
            (self.lib.enter_init)(
                self.c,
                tol.is_some(),
                tol.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", s).map(|_| ())
    }

    fn exit_initialization_mode(&mut self) -> Result<()> {
        // SAFETY: valid instance. Without event mode the FMU is in step mode afterwards.
        let s = unsafe { (self.lib.exit_init)(self.c) };
        self.check("fmi3ExitInitializationMode", s).map(|_| ())
    }

    fn terminate(&mut self) -> Result<()> {
        let s = unsafe { (self.lib.terminate)(self.c) };
        self.check("fmi3Terminate", s).map(|_| ())
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let (ty, name) = self.type_of(*vr)?;
            *o = match ty {
                Type3::Float64 => self.get1(self.lib.get_f64, "fmi3GetFloat64", *vr)?,
                Type3::Float32 => self.get1(self.lib.get_f32, "fmi3GetFloat32", *vr)? as f64,
                _ => return Err(self.wrong(name, ty, "a Float64 or Float32")),
            };
        }
        Ok(())
    }

    fn set_real(&mut self, vrs: &[u32], v: &[f64]) -> Result<()> {
        for (vr, x) in vrs.iter().zip(v) {
            let (ty, name) = self.type_of(*vr)?;
            match ty {
                Type3::Float64 => self.set1(self.lib.set_f64, "fmi3SetFloat64", *vr, *x)?,
                Type3::Float32 => {
                    let y = *x as f32;
                    if x.is_finite() && !y.is_finite() {
                        return Err(Error::Library(format!(
                            "instance \"{}\": {name} = {x} is outside the range of a Float32",
                            self.name
                        )));
                    }
                    self.set1(self.lib.set_f32, "fmi3SetFloat32", *vr, y)?
                }
                _ => return Err(self.wrong(name, ty, "a Float64 or Float32")),
            }
        }
        Ok(())
    }

    fn get_integer(&mut self, vrs: &[u32], out: &mut [i128]) -> Result<()> {
        let l = self.lib;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let (ty, name) = self.type_of(*vr)?;
            let v = *vr;
            // Every integer type converts to i128 without loss.
            *o = match ty {
                Type3::Int8 => self.get1(l.get_i8, "fmi3GetInt8", v)?.into(),
                Type3::UInt8 => self.get1(l.get_u8, "fmi3GetUInt8", v)?.into(),
                Type3::Int16 => self.get1(l.get_i16, "fmi3GetInt16", v)?.into(),
                Type3::UInt16 => self.get1(l.get_u16, "fmi3GetUInt16", v)?.into(),
                Type3::Int32 => self.get1(l.get_i32, "fmi3GetInt32", v)?.into(),
                Type3::UInt32 => self.get1(l.get_u32, "fmi3GetUInt32", v)?.into(),
                Type3::Int64 => self.get1(l.get_i64, "fmi3GetInt64", v)?.into(),
                Type3::UInt64 => self.get1(l.get_u64, "fmi3GetUInt64", v)?.into(),
                _ => return Err(self.wrong(name, ty, "an integer")),
            };
        }
        Ok(())
    }

    fn set_integer(&mut self, vrs: &[u32], v: &[i128]) -> Result<()> {
        let l = self.lib;
        for (vr, x) in vrs.iter().zip(v) {
            let (ty, name) = self.type_of(*vr)?;
            let Some((lo, hi)) = ty.range() else {
                return Err(self.wrong(name, ty, "an integer"));
            };
            if *x < lo || *x > hi {
                return Err(Error::Library(format!(
                    "instance \"{}\": {name} = {x} is outside the range of {ty:?} ({lo} to {hi})",
                    self.name
                )));
            }
            let (r, x) = (*vr, *x);
            // The range is checked above, so each cast keeps the value.
            match ty {
                Type3::Int8 => self.set1(l.set_i8, "fmi3SetInt8", r, x as i8)?,
                Type3::UInt8 => self.set1(l.set_u8, "fmi3SetUInt8", r, x as u8)?,
                Type3::Int16 => self.set1(l.set_i16, "fmi3SetInt16", r, x as i16)?,
                Type3::UInt16 => self.set1(l.set_u16, "fmi3SetUInt16", r, x as u16)?,
                Type3::Int32 => self.set1(l.set_i32, "fmi3SetInt32", r, x as i32)?,
                Type3::UInt32 => self.set1(l.set_u32, "fmi3SetUInt32", r, x as u32)?,
                Type3::Int64 => self.set1(l.set_i64, "fmi3SetInt64", r, x as i64)?,
                _ => self.set1(l.set_u64, "fmi3SetUInt64", r, x as u64)?,
            }
        }
        Ok(())
    }

    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<()> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let (ty, name) = self.type_of(*vr)?;
            if ty != Type3::Boolean {
                return Err(self.wrong(name, ty, "a Boolean"));
            }
            *o = self.get1(self.lib.get_bool, "fmi3GetBoolean", *vr)? != 0;
        }
        Ok(())
    }

    fn set_boolean(&mut self, vrs: &[u32], v: &[bool]) -> Result<()> {
        for (vr, x) in vrs.iter().zip(v) {
            let (ty, name) = self.type_of(*vr)?;
            if ty != Type3::Boolean {
                return Err(self.wrong(name, ty, "a Boolean"));
            }
            self.set1(self.lib.set_bool, "fmi3SetBoolean", *vr, *x as u8)?;
        }
        Ok(())
    }

    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        let mut out = Vec::with_capacity(vrs.len());
        for vr in vrs {
            let p = self.get1(self.lib.get_string, "fmi3GetString", *vr)?;
            // SAFETY: the FMU returns a valid string, alive until its next call.
            out.push(unsafe { c_text(p) });
        }
        Ok(out)
    }

    fn set_string(&mut self, vrs: &[u32], v: &[&str]) -> Result<()> {
        for (vr, x) in vrs.iter().zip(v) {
            let c = CString::new(*x).map_err(|_| {
                Error::Library(format!(
                    "instance \"{}\": a String value contains a NUL byte",
                    self.name
                ))
            })?;
            self.set1(self.lib.set_string, "fmi3SetString", *vr, c.as_ptr())?;
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<StepResult> {
        let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, t);
        // SAFETY: valid instance and out-pointers.
        let s = unsafe {
            (self.lib.do_step.expect("checked when instantiated"))(
                self.c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        let st = self.check("fmi3DoStep", s)?;
        if terminate != 0 || st == 2 || early != 0 {
            let last = if last.is_finite() { last } else { t };
            self.time = last;
            return Ok(StepResult::Discarded {
                terminated: terminate != 0,
                last_successful_time: last,
            });
        }
        self.time = t + h;
        Ok(StepResult::Completed)
    }

    fn save_state(&mut self) -> Result<Vec<u8>> {
        let l = self.lib;
        let (Some(get), Some(size), Some(ser), Some(free)) =
            (l.get_state, l.state_size, l.serialize, l.free_state)
        else {
            return Err(Error::Library(format!(
                "instance \"{}\": the FMU cannot serialize its state",
                self.name
            )));
        };
        let mut st: *mut c_void = std::ptr::null_mut();
        self.check("fmi3GetFMUState", unsafe { get(self.c, &mut st) })?;
        let mut n = 0usize;
        let r = self.check("fmi3SerializedFMUStateSize", unsafe { size(self.c, st, &mut n) });
        let mut buf = vec![0u8; if r.is_ok() { n } else { 0 }];
        let r = r.and_then(|_| {
            self.check("fmi3SerializeFMUState", unsafe { ser(self.c, st, buf.as_mut_ptr(), n) })
        });
        let f = self.check("fmi3FreeFMUState", unsafe { free(self.c, &mut st) });
        r?;
        f?;
        Ok(buf)
    }

    fn restore_state(&mut self, bytes: &[u8], time: f64) -> Result<()> {
        let l = self.lib;
        let (Some(de), Some(set), Some(free)) = (l.deserialize, l.set_state, l.free_state) else {
            return Err(Error::Library(format!(
                "instance \"{}\": the FMU cannot restore a serialized state",
                self.name
            )));
        };
        let mut st: *mut c_void = std::ptr::null_mut();
        self.check("fmi3DeserializeFMUState", unsafe {
            de(self.c, bytes.as_ptr(), bytes.len(), &mut st)
        })?;
        let r = self.check("fmi3SetFMUState", unsafe { set(self.c, st) });
        unsafe { free(self.c, &mut st) };
        r?;
        self.time = time;
        Ok(())
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is valid and freed once.
        unsafe { (self.lib.free_instance)(self.c) };
    }
}
