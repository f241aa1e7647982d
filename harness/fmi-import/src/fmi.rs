//! Loading an FMU's binary and calling it. An [`Instance`] borrows its [`Library`], so it
//! cannot outlive it; every call's status becomes a `Result` naming the instance, the
//! function and the time.

use crate::error::{Error, Result};
pub use crate::log::LogContext;
use fmi2_abi::*;
use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_int, c_void};
use std::path::Path;

/// The functions of an FMI 2.0 Co-Simulation binary this master calls.
pub struct Library {
    _lib: libloading::Library,
    /// `fmi2GetVersion`: the FMI version the binary implements.
    pub get_version: fmi2GetVersionTYPE,
    /// `fmi2GetTypesPlatform`: the platform types the binary was compiled for ("default").
    pub get_types_platform: fmi2GetTypesPlatformTYPE,
    set_debug_logging: fmi2SetDebugLoggingTYPE,
    instantiate: fmi2InstantiateTYPE,
    free_instance: fmi2FreeInstanceTYPE,
    setup_experiment: fmi2SetupExperimentTYPE,
    enter_init: fmi2EnterInitializationModeTYPE,
    exit_init: fmi2ExitInitializationModeTYPE,
    terminate: fmi2TerminateTYPE,
    reset: fmi2ResetTYPE,
    get_real: fmi2GetRealTYPE,
    get_integer: fmi2GetIntegerTYPE,
    get_boolean: fmi2GetBooleanTYPE,
    get_string: fmi2GetStringTYPE,
    set_real: fmi2SetRealTYPE,
    set_integer: fmi2SetIntegerTYPE,
    set_boolean: fmi2SetBooleanTYPE,
    set_string: fmi2SetStringTYPE,
    do_step: Option<fmi2DoStepTYPE>,
    get_real_status: Option<fmi2GetRealStatusTYPE>,
    get_boolean_status: Option<fmi2GetBooleanStatusTYPE>,
    /// The Model Exchange functions, where the binary exports them all.
    pub(crate) me: Option<crate::me::MeFunctions>,
    get_state: Option<fmi2GetFMUstateTYPE>,
    set_state: Option<fmi2SetFMUstateTYPE>,
    free_state: Option<fmi2FreeFMUstateTYPE>,
    state_size: Option<fmi2SerializedFMUstateSizeTYPE>,
    serialize: Option<fmi2SerializeFMUstateTYPE>,
    deserialize: Option<fmi2DeSerializeFMUstateTYPE>,
}

macro_rules! sym {
    ($lib:expr, $path:expr, $name:literal) => {{
        // SAFETY: the symbol is looked up by its FMI name and cast to the function type
        // the standard gives it (fmi2FunctionTypes.h, fmi3FunctionTypes.h).
        let s: std::result::Result<libloading::Symbol<'_, _>, _> =
            unsafe { $lib.get(concat!($name, "\0").as_bytes()) };
        match s {
            Ok(f) => *f,
            Err(_) => {
                return Err(Error::Library(format!(
                    "{}: the binary does not export {}",
                    $path.display(),
                    $name
                )))
            }
        }
    }};
}

macro_rules! opt_sym {
    ($lib:expr, $name:literal) => {{
        // SAFETY: as for `sym!`.
        let s: std::result::Result<libloading::Symbol<'_, _>, _> =
            unsafe { $lib.get(concat!($name, "\0").as_bytes()) };
        s.ok().map(|f| *f)
    }};
}

// The FMI 3.0 binary (`fmi3`) resolves its functions the same way.
pub(crate) use {opt_sym, sym};

/// Loads the shared library at `path` after checking it is a whole x86-64 ELF library (a
/// truncated one would otherwise fault on first touch); errors name the file and the
/// loader's own reason.
pub(crate) fn open_library(path: &Path) -> Result<libloading::Library> {
    let bytes = std::fs::read(path)
        .map_err(|e| Error::Library(format!("{}: cannot be read: {e}", path.display())))?;
    check_elf(&bytes).map_err(|why| {
        Error::Library(format!("{}: not a loadable library: {why}", path.display()))
    })?;
    // SAFETY: loading a shared library runs its initializers; an FMU binary is code the
    // user chose to run, as in every FMI tool.
    unsafe { libloading::Library::new(path) }.map_err(|e| {
        // The loader's own reason is the error's source (dlerror's text).
        let reason = std::error::Error::source(&e).map(|s| format!(": {s}")).unwrap_or_default();
        Error::Library(format!("{}: cannot be loaded: {e}{reason}", path.display()))
    })
}

/// A string a binary returns (NULL: empty).
///
/// # Safety
/// `p` is NULL or a NUL-terminated string valid for the call.
pub(crate) unsafe fn c_text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: as the caller promises.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Refuses a call with as many values as value references, naming the instance.
pub(crate) fn same_len(instance: &str, function: &'static str, a: usize, b: usize) -> Result<()> {
    if a == b {
        return Ok(());
    }
    Err(Error::Library(format!(
        "instance \"{instance}\": {function} called with {a} value references and {b} values"
    )))
}

/// The String values `v` as C strings: a value with a NUL byte cannot reach the FMU whole,
/// so it is refused (naming its value reference), not cut or emptied.
pub(crate) fn c_strings(instance: &str, vr: &[u32], v: &[&str]) -> Result<Vec<CString>> {
    v.iter()
        .zip(vr)
        .map(|(s, r)| {
            CString::new(*s).map_err(|_| {
                Error::Library(format!(
                    "instance \"{instance}\": the String value for valueReference {r} contains a NUL byte"
                ))
            })
        })
        .collect()
}

/// Checks that `bytes` are a whole 64-bit little-endian ELF shared object for x86-64:
/// every program header, every loadable segment and the section headers lie inside the
/// file. A truncated library would otherwise be mapped and fault (SIGBUS) on first touch,
/// killing the master instead of giving an error.
pub fn check_elf(bytes: &[u8]) -> std::result::Result<(), String> {
    let u16_at = |o: usize| bytes.get(o..o + 2).map(|b| u16::from_le_bytes([b[0], b[1]]) as u64);
    let u64_at = |o: usize| {
        bytes
            .get(o..o + 8)
            .map(|b| u64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]))
    };
    if bytes.len() < 64 || &bytes[..4] != b"\x7fELF" {
        return Err("not an ELF file".into());
    }
    if bytes[4] != 2 || bytes[5] != 1 {
        return Err("not a 64-bit little-endian ELF file".into());
    }
    let machine = u16_at(18).unwrap_or(0);
    if machine != 62 {
        return Err(format!("built for ELF machine {machine}, not x86-64 (62)"));
    }
    let size = bytes.len() as u64;
    let short =
        |what: &str| format!("truncated: its {what} reach past the end of the file ({size} bytes)");
    let (phoff, phentsize, phnum) =
        (u64_at(32).unwrap_or(0), u16_at(54).unwrap_or(0), u16_at(56).unwrap_or(0));
    let (shoff, shentsize, shnum) =
        (u64_at(40).unwrap_or(0), u16_at(58).unwrap_or(0), u16_at(60).unwrap_or(0));
    let end = |off: u64, len: u64| off.checked_add(len).filter(|e| *e <= size).is_some();
    if !end(phoff, phentsize * phnum) {
        return Err(short("program headers"));
    }
    if shnum > 0 && !end(shoff, shentsize * shnum) {
        return Err(short("section headers"));
    }
    for k in 0..phnum {
        let o = (phoff + k * phentsize) as usize;
        let ty =
            bytes.get(o..o + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).unwrap_or(0);
        let (off, filesz) = (u64_at(o + 8).unwrap_or(0), u64_at(o + 32).unwrap_or(0));
        if ty == 1 && !end(off, filesz) {
            return Err(short("loadable segments"));
        }
    }
    Ok(())
}

impl Library {
    /// Opens the binary at `path` (after the whole-ELF check) and resolves its FMI 2.0
    /// functions; the state functions, those of Co-Simulation (`fmi2DoStep`, checked when
    /// a Co-Simulation instance is made) and those of Model Exchange are optional.
    pub fn load(path: &Path) -> Result<Self> {
        let lib = open_library(path)?;
        Ok(Library {
            get_version: sym!(lib, path, "fmi2GetVersion"),
            get_types_platform: sym!(lib, path, "fmi2GetTypesPlatform"),
            set_debug_logging: sym!(lib, path, "fmi2SetDebugLogging"),
            instantiate: sym!(lib, path, "fmi2Instantiate"),
            free_instance: sym!(lib, path, "fmi2FreeInstance"),
            setup_experiment: sym!(lib, path, "fmi2SetupExperiment"),
            enter_init: sym!(lib, path, "fmi2EnterInitializationMode"),
            exit_init: sym!(lib, path, "fmi2ExitInitializationMode"),
            terminate: sym!(lib, path, "fmi2Terminate"),
            reset: sym!(lib, path, "fmi2Reset"),
            get_real: sym!(lib, path, "fmi2GetReal"),
            get_integer: sym!(lib, path, "fmi2GetInteger"),
            get_boolean: sym!(lib, path, "fmi2GetBoolean"),
            get_string: sym!(lib, path, "fmi2GetString"),
            set_real: sym!(lib, path, "fmi2SetReal"),
            set_integer: sym!(lib, path, "fmi2SetInteger"),
            set_boolean: sym!(lib, path, "fmi2SetBoolean"),
            set_string: sym!(lib, path, "fmi2SetString"),
            do_step: opt_sym!(lib, "fmi2DoStep"),
            get_real_status: opt_sym!(lib, "fmi2GetRealStatus"),
            get_boolean_status: opt_sym!(lib, "fmi2GetBooleanStatus"),
            me: crate::me::MeFunctions::load(&lib),
            get_state: opt_sym!(lib, "fmi2GetFMUstate"),
            set_state: opt_sym!(lib, "fmi2SetFMUstate"),
            free_state: opt_sym!(lib, "fmi2FreeFMUstate"),
            state_size: opt_sym!(lib, "fmi2SerializedFMUstateSize"),
            serialize: opt_sym!(lib, "fmi2SerializeFMUstate"),
            deserialize: opt_sym!(lib, "fmi2DeSerializeFMUstate"),
            _lib: lib,
        })
    }

    /// `fmi2GetVersion` of the binary.
    pub fn version(&self) -> String {
        // SAFETY: returns NULL or a static NUL-terminated string (FMI 2.0 §2.1.4).
        unsafe { c_text((self.get_version)()) }
    }
}

unsafe extern "C" fn log_sink(
    ctx: *mut c_void,
    _inst: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let r = std::panic::catch_unwind(|| {
        // SAFETY: ctx is the LogContext this module boxed for the instance; the strings
        // come from the C shim and are valid for the call.
        let c = unsafe { &*(ctx as *const LogContext) };
        let (cat, msg) = unsafe { (c_text(category), c_text(message)) };
        let st = fmi2Status::from_raw(status).map(|s| s.name()).unwrap_or("?");
        c.message(status >= fmi2Status::fmi2Error as c_int, status == 0, st, &cat, &msg);
    });
    let _ = r;
}

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// `allocateMemory`: the C library's `calloc` (zeroed memory, as FMI 2.0 §2.1.5 asks),
/// NULL for a zero-sized request.
pub(crate) unsafe extern "C" fn allocate_memory(n: usize, size: usize) -> *mut c_void {
    if n == 0 || size == 0 {
        return std::ptr::null_mut();
    }
    // SAFETY: calloc checks n * size for overflow itself and returns NULL then.
    unsafe { calloc(n, size) }
}

/// `freeMemory`: the C library's `free` (NULL is allowed and does nothing).
pub(crate) unsafe extern "C" fn free_memory(p: *mut c_void) {
    // SAFETY: p is NULL or came from `allocate_memory` (the FMU's contract).
    unsafe { free(p) }
}

/// How a step ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepResult {
    /// The FMU reached the end of the step.
    Completed,
    /// The FMU ended the step early or ended the run (fmi2Discard).
    Discarded {
        /// The FMU asks to end the run (fmi2Terminated).
        terminated: bool,
        /// The time up to which the FMU did integrate \[s\].
        last_successful_time: f64,
    },
}

/// What the co-simulation calls on an instance of an FMU, whatever its FMI version. Values
/// travel as f64 (Float32 and Float64), i64 (every integer type, ranges checked by the
/// instance), bool and String.
pub trait Slave {
    /// The instance's name.
    fn name(&self) -> &str;
    /// FMI 2.0's fmi2SetupExperiment; FMI 3.0 passes the experiment on entering
    /// initialization mode.
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()>;
    /// Switches the FMU's debug logging on or off (all categories).
    fn set_debug_logging(&mut self, on: bool) -> Result<()>;
    /// Enters initialization mode, where start values and initial inputs are set.
    fn enter_initialization_mode(&mut self) -> Result<()>;
    /// Leaves initialization mode; the instance is then ready to step.
    fn exit_initialization_mode(&mut self) -> Result<()>;
    /// Ends the run; the instance can only be freed (or reset) afterwards.
    fn terminate(&mut self) -> Result<()>;
    /// Reads the floating-point variables `vr` into `out` (one value each).
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()>;
    /// Sets the floating-point variables `vr` to `v` (one value each).
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<()>;
    /// Reads the integer variables `vr` into `out` (one value each), exactly for every
    /// FMI integer type (i128 holds Int64 and UInt64 alike).
    fn get_integer(&mut self, vr: &[u32], out: &mut [i128]) -> Result<()>;
    /// Sets the integer variables `vr` to `v`, refusing a value outside a variable's type.
    fn set_integer(&mut self, vr: &[u32], v: &[i128]) -> Result<()>;
    /// Reads the Boolean variables `vr` into `out` (one value each).
    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<()>;
    /// Sets the Boolean variables `vr` to `v` (one value each).
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<()>;
    /// Reads the String variables `vr`, one string each.
    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>>;
    /// Sets the String variables `vr` to `v` (one string each).
    fn set_string(&mut self, vr: &[u32], v: &[&str]) -> Result<()>;
    /// One step; a discard or an FMU's request to terminate is answered with what the
    /// FMU says about it.
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepResult>;
    /// The FMU's state as bytes (needs a serializable FMU state).
    fn save_state(&mut self) -> Result<Vec<u8>>;
    /// Restores a state saved by [`Slave::save_state`] at `time`.
    fn restore_state(&mut self, bytes: &[u8], time: f64) -> Result<()>;
    /// What the instance's own solver did, where rampsim integrates the FMU (Model
    /// Exchange): steps, function evaluations, events.
    fn statistics(&self) -> Option<String> {
        None
    }
}

/// One instance of an FMU.
pub struct Instance<'lib> {
    pub(crate) lib: &'lib Library,
    pub(crate) c: fmi2Component,
    /// The instance's name, as passed to `fmi2Instantiate`.
    pub name: String,
    /// The time of the last successful step (for error messages).
    pub time: f64,
    _callbacks: Box<fmi2CallbackFunctions>,
    _sink: Box<LogSink>,
    log: Box<LogContext>,
}

// SAFETY: an FMU instance may be used from another thread as long as calls are not
// concurrent (FMI 2.0 §2.1.5); `&mut self` on every call enforces that.
unsafe impl Send for Instance<'_> {}

impl<'lib> Instance<'lib> {
    /// `fmi2Instantiate` for Co-Simulation; `echo_info` also switches on the FMU's debug
    /// logging (its `loggingOn` argument).
    pub fn new(
        lib: &'lib Library,
        name: &str,
        guid: &str,
        resource_uri: &str,
        echo_info: bool,
    ) -> Result<Self> {
        if lib.do_step.is_none()
            || lib.get_real_status.is_none()
            || lib.get_boolean_status.is_none()
        {
            return Err(Error::Library(format!(
                "instance \"{name}\": the binary does not export fmi2DoStep, fmi2GetRealStatus and fmi2GetBooleanStatus, which Co-Simulation needs"
            )));
        }
        Self::of_type(lib, name, guid, resource_uri, echo_info, fmi2Type::fmi2CoSimulation)
    }

    /// `fmi2Instantiate` of the interface `kind`.
    pub(crate) fn of_type(
        lib: &'lib Library,
        name: &str,
        guid: &str,
        resource_uri: &str,
        echo_info: bool,
        kind: fmi2Type,
    ) -> Result<Self> {
        let log = Box::new(LogContext::new(name, echo_info));
        let sink = Box::new(LogSink {
            sink: Some(log_sink),
            ctx: &*log as *const LogContext as *mut c_void,
        });
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(fmi2_logger_shim),
            // FMI 2.0 allows NULL here only for FMUs that declare
            // canNotUseMemoryManagementFunctions; exporters that do not (Dymola,
            // OpenModelica) call these, so they are always given.
            allocateMemory: Some(allocate_memory),
            freeMemory: Some(free_memory),
            stepFinished: None,
            componentEnvironment: &*sink as *const LogSink as *mut c_void,
        });
        let cs = |s: &str| {
            CString::new(s).map_err(|_| Error::Library(format!("\"{s}\" contains a NUL byte")))
        };
        let (n, g, r) = (cs(name)?, cs(guid)?, cs(resource_uri)?);
        // SAFETY: all pointers are valid for the call; the callbacks and the sink they
        // point to are boxed and live as long as the instance.
        let c = unsafe {
            (lib.instantiate)(
                n.as_ptr(),
                kind as c_int,
                g.as_ptr(),
                r.as_ptr(),
                &*callbacks,
                fmi2False,
                echo_info as fmi2Boolean,
            )
        };
        log.instantiated("fmi2Instantiate", c.is_null())?;
        Ok(Instance {
            lib,
            c,
            name: name.to_string(),
            time: 0.0,
            _callbacks: callbacks,
            _sink: sink,
            log,
        })
    }

    fn same_len(&self, function: &'static str, a: usize, b: usize) -> Result<()> {
        same_len(&self.name, function, a, b)
    }

    pub(crate) fn check(&self, function: &'static str, status: c_int) -> Result<fmi2Status> {
        let st = fmi2Status::from_raw(status).unwrap_or(fmi2Status::fmi2Fatal);
        let failed = !matches!(
            st,
            fmi2Status::fmi2OK
                | fmi2Status::fmi2Warning
                | fmi2Status::fmi2Discard
                | fmi2Status::fmi2Pending
        );
        self.log.ended(function, failed, st.name(), self.time).map(|_| st)
    }

    /// `fmi2SetDebugLogging` for all categories.
    pub fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        // SAFETY: valid component; zero categories with a NULL array.
        let s =
            unsafe { (self.lib.set_debug_logging)(self.c, on as fmi2Boolean, 0, std::ptr::null()) };
        self.check("fmi2SetDebugLogging", s).map(|_| ())
    }

    /// `fmi2SetupExperiment`; `start` also becomes the instance's time \[s\].
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.time = start;
        // SAFETY: valid component.
        let s = unsafe {
            (self.lib.setup_experiment)(
                self.c,
                tolerance.is_some() as fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s).map(|_| ())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.lib.enter_init)(self.c) };
        self.check("fmi2EnterInitializationMode", s).map(|_| ())
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let s = unsafe { (self.lib.exit_init)(self.c) };
        self.check("fmi2ExitInitializationMode", s).map(|_| ())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        let s = unsafe { (self.lib.terminate)(self.c) };
        self.check("fmi2Terminate", s).map(|_| ())
    }

    /// `fmi2Reset`: back to the state after instantiation.
    pub fn reset(&mut self) -> Result<()> {
        let s = unsafe { (self.lib.reset)(self.c) };
        self.check("fmi2Reset", s).map(|_| ())
    }

    /// `fmi2SetReal` of `v` to the variables `vr` (same length).
    pub fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<()> {
        self.same_len("fmi2SetReal", vr.len(), v.len())?;
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetReal", s).map(|_| ())
    }

    /// `fmi2GetReal` of the variables `vr` into `out` (same length).
    pub fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()> {
        self.same_len("fmi2GetReal", vr.len(), out.len())?;
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetReal", s).map(|_| ())
    }

    /// `fmi2SetInteger` of `v` to the variables `vr` (same length).
    pub fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<()> {
        self.same_len("fmi2SetInteger", vr.len(), v.len())?;
        let s = unsafe { (self.lib.set_integer)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmi2SetInteger", s).map(|_| ())
    }

    /// `fmi2GetInteger` of the variables `vr` into `out` (same length).
    pub fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<()> {
        self.same_len("fmi2GetInteger", vr.len(), out.len())?;
        let s = unsafe { (self.lib.get_integer)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmi2GetInteger", s).map(|_| ())
    }

    /// `fmi2SetBoolean` of `v` to the variables `vr` (same length).
    pub fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<()> {
        self.same_len("fmi2SetBoolean", vr.len(), v.len())?;
        let b: Vec<fmi2Boolean> = v.iter().map(|&x| x as fmi2Boolean).collect();
        let s = unsafe { (self.lib.set_boolean)(self.c, vr.as_ptr(), vr.len(), b.as_ptr()) };
        self.check("fmi2SetBoolean", s).map(|_| ())
    }

    /// `fmi2GetBoolean` of the variables `vr` into `out` (same length).
    pub fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<()> {
        self.same_len("fmi2GetBoolean", vr.len(), out.len())?;
        let mut b = vec![0 as fmi2Boolean; vr.len()];
        let s = unsafe { (self.lib.get_boolean)(self.c, vr.as_ptr(), vr.len(), b.as_mut_ptr()) };
        self.check("fmi2GetBoolean", s)?;
        for (o, x) in out.iter_mut().zip(b) {
            *o = x != 0;
        }
        Ok(())
    }

    /// `fmi2SetString` of `v` to the variables `vr` (same length); a string with a NUL byte is passed as empty.
    pub fn set_string(&mut self, vr: &[u32], v: &[&str]) -> Result<()> {
        self.same_len("fmi2SetString", vr.len(), v.len())?;
        let owned = c_strings(&self.name, vr, v)?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let s = unsafe { (self.lib.set_string)(self.c, vr.as_ptr(), vr.len(), ptrs.as_ptr()) };
        self.check("fmi2SetString", s).map(|_| ())
    }

    /// `fmi2GetString` of the variables `vr`, copied before the FMU's next call can free them.
    pub fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>> {
        let mut p: Vec<fmi2String> = vec![std::ptr::null(); vr.len()];
        let s = unsafe { (self.lib.get_string)(self.c, vr.as_ptr(), vr.len(), p.as_mut_ptr()) };
        self.check("fmi2GetString", s)?;
        // SAFETY: the FMU returns valid strings, alive until its next call.
        Ok(p.iter().map(|&q| unsafe { c_text(q) }).collect())
    }

    /// `fmi2DoStep`; a discard is answered with what the FMU says about it.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepResult> {
        let (Some(step), Some(real_status), Some(boolean_status)) =
            (self.lib.do_step, self.lib.get_real_status, self.lib.get_boolean_status)
        else {
            return Err(Error::Library(format!(
                "instance \"{}\": the binary has no fmi2DoStep",
                self.name
            )));
        };
        // SAFETY: valid component.
        let s = unsafe { step(self.c, t, h, fmi2True) };
        let st = self.check("fmi2DoStep", s)?;
        if st == fmi2Status::fmi2Discard {
            let mut term: fmi2Boolean = 0;
            let mut last = t;
            unsafe {
                boolean_status(self.c, fmi2StatusKind::fmi2Terminated as c_int, &mut term);
                real_status(self.c, fmi2StatusKind::fmi2LastSuccessfulTime as c_int, &mut last);
            }
            self.time = last;
            return Ok(StepResult::Discarded { terminated: term != 0, last_successful_time: last });
        }
        self.time = t + h;
        Ok(StepResult::Completed)
    }

    /// The FMU's state as bytes (needs canSerializeFMUstate).
    pub fn save_state(&mut self) -> Result<Vec<u8>> {
        let (Some(get), Some(size), Some(ser), Some(free)) =
            (self.lib.get_state, self.lib.state_size, self.lib.serialize, self.lib.free_state)
        else {
            return Err(Error::Library(format!(
                "instance \"{}\": the FMU cannot serialize its state",
                self.name
            )));
        };
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe { get(self.c, &mut st) };
        self.check("fmi2GetFMUstate", s)?;
        let mut n = 0usize;
        let s = unsafe { size(self.c, st, &mut n) };
        self.check("fmi2SerializedFMUstateSize", s)?;
        let mut buf = vec![0u8; n];
        let s = unsafe { ser(self.c, st, buf.as_mut_ptr() as *mut fmi2Byte, n) };
        let r = self.check("fmi2SerializeFMUstate", s);
        let s2 = unsafe { free(self.c, &mut st) };
        r?;
        self.check("fmi2FreeFMUstate", s2)?;
        Ok(buf)
    }

    /// Restores a state saved by [`Instance::save_state`]; `time` is the time it was saved at.
    pub fn restore_state(&mut self, bytes: &[u8], time: f64) -> Result<()> {
        let (Some(de), Some(set), Some(free)) =
            (self.lib.deserialize, self.lib.set_state, self.lib.free_state)
        else {
            return Err(Error::Library(format!(
                "instance \"{}\": the FMU cannot restore a serialized state",
                self.name
            )));
        };
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        let s = unsafe { de(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut st) };
        self.check("fmi2DeSerializeFMUstate", s)?;
        let s = unsafe { set(self.c, st) };
        let r = self.check("fmi2SetFMUstate", s);
        unsafe { free(self.c, &mut st) };
        r?;
        self.time = time;
        Ok(())
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component is valid and freed once; the callbacks outlive the call.
        unsafe { (self.lib.free_instance)(self.c) };
    }
}

impl Slave for Instance<'_> {
    fn name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        Instance::setup_experiment(self, tolerance, start, stop)
    }
    fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        Instance::set_debug_logging(self, on)
    }
    fn enter_initialization_mode(&mut self) -> Result<()> {
        Instance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> Result<()> {
        Instance::exit_initialization_mode(self)
    }
    fn terminate(&mut self) -> Result<()> {
        Instance::terminate(self)
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()> {
        Instance::get_real(self, vr, out)
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<()> {
        Instance::set_real(self, vr, v)
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i128]) -> Result<()> {
        // Calls in the run loop read one or a few values: no allocation for those.
        let mut stack = [0i32; 16];
        let mut heap = Vec::new();
        let buf = if vr.len() <= stack.len() {
            &mut stack[..vr.len()]
        } else {
            heap.resize(vr.len(), 0);
            &mut heap[..]
        };
        Instance::get_integer(self, vr, buf)?;
        for (o, x) in out.iter_mut().zip(buf.iter()) {
            *o = i128::from(*x);
        }
        Ok(())
    }
    fn set_integer(&mut self, vr: &[u32], v: &[i128]) -> Result<()> {
        let (mut stack, mut heap) = ([0i32; 16], Vec::new());
        let buf = if v.len() <= stack.len() {
            &mut stack[..v.len()]
        } else {
            heap.resize(v.len(), 0);
            &mut heap[..]
        };
        for ((r, x), b) in vr.iter().zip(v).zip(buf.iter_mut()) {
            *b = i32::try_from(*x).map_err(|_| {
                Error::Library(format!(
                    "instance \"{}\": {x} for value reference {r} is outside the range of an FMI 2.0 Integer (32 bits)",
                    self.name
                ))
            })?;
        }
        Instance::set_integer(self, vr, buf)
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<()> {
        Instance::get_boolean(self, vr, out)
    }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<()> {
        Instance::set_boolean(self, vr, v)
    }
    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>> {
        Instance::get_string(self, vr)
    }
    fn set_string(&mut self, vr: &[u32], v: &[&str]) -> Result<()> {
        Instance::set_string(self, vr, v)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepResult> {
        Instance::do_step(self, t, h)
    }
    fn save_state(&mut self) -> Result<Vec<u8>> {
        Instance::save_state(self)
    }
    fn restore_state(&mut self, bytes: &[u8], time: f64) -> Result<()> {
        Instance::restore_state(self, bytes, time)
    }
}
