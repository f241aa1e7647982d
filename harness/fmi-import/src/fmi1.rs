//! FMI 1.0 Co-Simulation (stand-alone slaves): the binary's functions, each named with the
//! model identifier as FMI 1.0 requires (`Model_fmiDoStep`), and an [`Instance1`] behind
//! the same [`Slave`] interface as FMI 2.0 and 3.0 instances.
//!
//! How FMI 1.0 maps onto that interface (libcosim and fmpy call it the same way):
//! - there is no setup call and no initialization mode: the experiment's start and stop
//!   are kept, start values and initial inputs are set after `fmiInstantiateSlave`, and
//!   leaving initialization mode is `fmiInitializeSlave(tStart, stopTimeDefined, tStop)`;
//!   FMI 1.0 Co-Simulation has no tolerance argument, so a tolerance is not passed;
//! - `fmuLocation` is the `file://` URI of the unpacked archive (not its `resources/`);
//! - a discarded step reports its last successful time (`fmiLastSuccessfulTime`); FMI 1.0
//!   has no status by which a slave asks to terminate;
//! - FMI 1.0 has no FMU state: saving and restoring are refused by name;
//! - the logger receives the calling component and no environment pointer, so messages
//!   find their instance's log through a table of live components (and, during
//!   `fmiInstantiateSlave`, before the component exists, through the calling thread).

use crate::error::{Error, Result};
use crate::fmi::{c_text, open_library, Slave, StepResult};
use crate::log::LogContext;
use std::cell::Cell;
use std::collections::HashMap;
use std::ffi::CString;
use std::os::raw::{c_char, c_int, c_void};
use std::path::Path;
use std::sync::{LazyLock, Mutex};

type Component = *mut c_void;
type Status = c_int;
type Boolean = c_char;
type Vr = *const u32;

/// fmiCallbackLogger: variadic, as the FMU calls it.
type Logger =
    unsafe extern "C" fn(Component, *const c_char, Status, *const c_char, *const c_char, ...);

/// `fmiCallbackFunctions`, passed by value to `fmiInstantiateSlave`.
#[repr(C)]
struct Callbacks {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(Component, Status)>,
}

use crate::fmi::{allocate_memory, free_memory};
use fmi2_abi::{fmi1_logger_shim, fmi1_set_sink};

const STATUS: [&str; 6] =
    ["fmiOK", "fmiWarning", "fmiDiscard", "fmiError", "fmiFatal", "fmiPending"];

fn status_name(s: Status) -> &'static str {
    usize::try_from(s).ok().and_then(|k| STATUS.get(k)).copied().unwrap_or("an unknown status")
}

/// The logs of the live components, by component address (a log's address as a number).
static LOGS: LazyLock<Mutex<HashMap<usize, usize>>> = LazyLock::new(Default::default);

thread_local! {
    /// The log of the instance this thread is instantiating, for messages logged before
    /// `fmiInstantiateSlave` returns its component.
    static INSTANTIATING: Cell<*const LogContext> = const { Cell::new(std::ptr::null()) };
}

unsafe extern "C" fn sink(
    c: Component,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the strings come from the shim and are valid for the call.
        let (inst, cat, msg) = unsafe { (c_text(instance), c_text(category), c_text(message)) };
        let (error, ok, st) = (status >= 3 && status != 5, status == 0, status_name(status));
        // The lock is held while the message is filed: an instance leaves the table (under
        // the lock) before its log is freed.
        let logs = LOGS.lock().unwrap_or_else(|p| p.into_inner());
        let log = match logs.get(&(c as usize)) {
            Some(&p) => p as *const LogContext,
            None => INSTANTIATING.with(|i| i.get()),
        };
        if log.is_null() {
            eprintln!("[{inst}] {st} {cat}: {msg}");
        } else {
            // SAFETY: a log in the table, or the one being instantiated, is alive.
            unsafe { &*log }.message(error, ok, st, &cat, &msg);
        }
    });
}

/// The functions of an FMI 1.0 Co-Simulation binary this master calls.
pub struct Library1 {
    _lib: libloading::Library,
    get_version: unsafe extern "C" fn() -> *const c_char,
    instantiate: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        *const c_char,
        f64,
        Boolean,
        Boolean,
        Callbacks,
        Boolean,
    ) -> Component,
    initialize: unsafe extern "C" fn(Component, f64, Boolean, f64) -> Status,
    terminate: unsafe extern "C" fn(Component) -> Status,
    free_instance: unsafe extern "C" fn(Component),
    set_debug_logging: unsafe extern "C" fn(Component, Boolean) -> Status,
    get_real: unsafe extern "C" fn(Component, Vr, usize, *mut f64) -> Status,
    get_integer: unsafe extern "C" fn(Component, Vr, usize, *mut c_int) -> Status,
    get_boolean: unsafe extern "C" fn(Component, Vr, usize, *mut Boolean) -> Status,
    get_string: unsafe extern "C" fn(Component, Vr, usize, *mut *const c_char) -> Status,
    set_real: unsafe extern "C" fn(Component, Vr, usize, *const f64) -> Status,
    set_integer: unsafe extern "C" fn(Component, Vr, usize, *const c_int) -> Status,
    set_boolean: unsafe extern "C" fn(Component, Vr, usize, *const Boolean) -> Status,
    set_string: unsafe extern "C" fn(Component, Vr, usize, *const *const c_char) -> Status,
    do_step: unsafe extern "C" fn(Component, f64, f64, Boolean) -> Status,
    get_real_status: unsafe extern "C" fn(Component, c_int, *mut f64) -> Status,
}

impl Library1 {
    /// Opens the binary at `path` (after the whole-ELF check) and resolves its FMI 1.0
    /// Co-Simulation functions, each prefixed with `model_identifier`.
    pub fn load(path: &Path, model_identifier: &str) -> Result<Self> {
        let lib = open_library(path)?;
        fn get<T: Copy>(lib: &libloading::Library, path: &Path, id: &str, f: &str) -> Result<T> {
            let name = format!("{id}_{f}\0");
            // SAFETY: the symbol is looked up by its FMI 1.0 name and read as the type the
            // standard gives it (fmiFunctions.h of FMI 1.0 Co-Simulation).
            match unsafe { lib.get::<T>(name.as_bytes()) } {
                Ok(s) => Ok(*s),
                Err(_) => Err(Error::Library(format!(
                    "{}: the binary does not export {id}_{f} (an FMI 1.0 binary names its functions with the model identifier)",
                    path.display()
                ))),
            }
        }
        let id = model_identifier;
        Ok(Library1 {
            get_version: get(&lib, path, id, "fmiGetVersion")?,
            instantiate: get(&lib, path, id, "fmiInstantiateSlave")?,
            initialize: get(&lib, path, id, "fmiInitializeSlave")?,
            terminate: get(&lib, path, id, "fmiTerminateSlave")?,
            free_instance: get(&lib, path, id, "fmiFreeSlaveInstance")?,
            set_debug_logging: get(&lib, path, id, "fmiSetDebugLogging")?,
            get_real: get(&lib, path, id, "fmiGetReal")?,
            get_integer: get(&lib, path, id, "fmiGetInteger")?,
            get_boolean: get(&lib, path, id, "fmiGetBoolean")?,
            get_string: get(&lib, path, id, "fmiGetString")?,
            set_real: get(&lib, path, id, "fmiSetReal")?,
            set_integer: get(&lib, path, id, "fmiSetInteger")?,
            set_boolean: get(&lib, path, id, "fmiSetBoolean")?,
            set_string: get(&lib, path, id, "fmiSetString")?,
            do_step: get(&lib, path, id, "fmiDoStep")?,
            get_real_status: get(&lib, path, id, "fmiGetRealStatus")?,
            _lib: lib,
        })
    }

    /// `fmiGetVersion` of the binary ("1.0").
    pub fn version(&self) -> String {
        // SAFETY: returns NULL or a static NUL-terminated string.
        unsafe { c_text((self.get_version)()) }
    }
}

/// One instance of an FMI 1.0 Co-Simulation slave.
pub struct Instance1<'lib> {
    lib: &'lib Library1,
    c: Component,
    name: String,
    time: f64,
    start: f64,
    stop: Option<f64>,
    initialized: bool,
    log: Box<LogContext>,
}

// SAFETY: as for FMI 2.0 instances: calls are never concurrent (`&mut self`).
unsafe impl Send for Instance1<'_> {}

/// The `fmiStatusKind` of `fmiGetRealStatus` that gives the last successful time.
const LAST_SUCCESSFUL_TIME: c_int = 2;

impl<'lib> Instance1<'lib> {
    /// `fmiInstantiateSlave` of a stand-alone slave; `location` is the `file://` URI of the
    /// unpacked archive; `echo_info` is its `loggingOn`.
    pub fn new(
        lib: &'lib Library1,
        name: &str,
        guid: &str,
        location: &str,
        echo_info: bool,
    ) -> Result<Self> {
        // SAFETY: the sink is a function of this module, valid for the whole process.
        unsafe { fmi1_set_sink(sink) };
        let log = Box::new(LogContext::new(name, echo_info));
        let cs = |s: &str| {
            CString::new(s).map_err(|_| Error::Library(format!("\"{s}\" contains a NUL byte")))
        };
        let (n, g, l) = (cs(name)?, cs(guid)?, cs(location)?);
        let mime = cs("application/x-fmu-sharedlibrary")?;
        let callbacks = Callbacks {
            logger: Some(fmi1_logger_shim),
            allocate_memory: Some(allocate_memory),
            free_memory: Some(free_memory),
            step_finished: None,
        };
        INSTANTIATING.with(|i| i.set(&*log));
        // SAFETY: the strings are valid for the call; the callbacks are plain functions.
        let c = unsafe {
            (lib.instantiate)(
                n.as_ptr(),
                g.as_ptr(),
                l.as_ptr(),
                mime.as_ptr(),
                0.0,
                0,
                0,
                callbacks,
                echo_info as Boolean,
            )
        };
        if !c.is_null() {
            LOGS.lock()
                .unwrap_or_else(|p| p.into_inner())
                .insert(c as usize, &*log as *const LogContext as usize);
        }
        INSTANTIATING.with(|i| i.set(std::ptr::null()));
        log.instantiated("fmiInstantiateSlave", c.is_null())?;
        Ok(Instance1 {
            lib,
            c,
            name: name.to_string(),
            time: 0.0,
            start: 0.0,
            stop: None,
            initialized: false,
            log,
        })
    }

    fn check(&self, function: &'static str, status: Status) -> Result<Status> {
        let failed = !matches!(status, 0..=2);
        self.log.ended(function, failed, status_name(status), self.time).map(|_| status)
    }

    fn same_len(&self, function: &'static str, a: usize, b: usize) -> Result<()> {
        crate::fmi::same_len(&self.name, function, a, b)
    }

    /// The refusal of a state save or restore, which FMI 1.0 has no functions for.
    fn no_state(&self, what: &str) -> Error {
        Error::Library(format!(
            "instance \"{}\": FMI 1.0 has no FMU state, so the FMU cannot {what} it",
            self.name
        ))
    }
}

impl Drop for Instance1<'_> {
    fn drop(&mut self) {
        // SAFETY: the component is valid and freed once.
        unsafe { (self.lib.free_instance)(self.c) };
        LOGS.lock().unwrap_or_else(|p| p.into_inner()).remove(&(self.c as usize));
    }
}

impl Slave for Instance1<'_> {
    fn name(&self) -> &str {
        &self.name
    }
    fn setup_experiment(
        &mut self,
        _tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        self.start = start;
        self.stop = stop;
        self.time = start;
        Ok(())
    }
    fn set_debug_logging(&mut self, on: bool) -> Result<()> {
        // SAFETY: valid component.
        let s = unsafe { (self.lib.set_debug_logging)(self.c, on as Boolean) };
        self.check("fmiSetDebugLogging", s).map(|_| ())
    }
    fn enter_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<()> {
        let (defined, stop) = (self.stop.is_some() as Boolean, self.stop.unwrap_or(0.0));
        // SAFETY: valid component.
        let s = unsafe { (self.lib.initialize)(self.c, self.start, defined, stop) };
        self.check("fmiInitializeSlave", s)?;
        self.initialized = true;
        Ok(())
    }
    fn terminate(&mut self) -> Result<()> {
        if !self.initialized {
            return Ok(());
        }
        self.initialized = false;
        // SAFETY: valid component.
        let s = unsafe { (self.lib.terminate)(self.c) };
        self.check("fmiTerminateSlave", s).map(|_| ())
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()> {
        self.same_len("fmiGetReal", vr.len(), out.len())?;
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        self.check("fmiGetReal", s).map(|_| ())
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<()> {
        self.same_len("fmiSetReal", vr.len(), v.len())?;
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        self.check("fmiSetReal", s).map(|_| ())
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i128]) -> Result<()> {
        self.same_len("fmiGetInteger", vr.len(), out.len())?;
        let mut buf = vec![0 as c_int; vr.len()];
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.get_integer)(self.c, vr.as_ptr(), vr.len(), buf.as_mut_ptr()) };
        self.check("fmiGetInteger", s)?;
        for (o, x) in out.iter_mut().zip(buf) {
            *o = i128::from(x);
        }
        Ok(())
    }
    fn set_integer(&mut self, vr: &[u32], v: &[i128]) -> Result<()> {
        self.same_len("fmiSetInteger", vr.len(), v.len())?;
        let buf = vr
            .iter()
            .zip(v)
            .map(|(r, x)| {
                c_int::try_from(*x).map_err(|_| {
                    Error::Library(format!(
                        "instance \"{}\": {x} for value reference {r} is outside the range of an FMI 1.0 Integer (32 bits)",
                        self.name
                    ))
                })
            })
            .collect::<Result<Vec<c_int>>>()?;
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.set_integer)(self.c, vr.as_ptr(), vr.len(), buf.as_ptr()) };
        self.check("fmiSetInteger", s).map(|_| ())
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<()> {
        self.same_len("fmiGetBoolean", vr.len(), out.len())?;
        let mut b = vec![0 as Boolean; vr.len()];
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.get_boolean)(self.c, vr.as_ptr(), vr.len(), b.as_mut_ptr()) };
        self.check("fmiGetBoolean", s)?;
        for (o, x) in out.iter_mut().zip(b) {
            *o = x != 0;
        }
        Ok(())
    }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<()> {
        self.same_len("fmiSetBoolean", vr.len(), v.len())?;
        let b: Vec<Boolean> = v.iter().map(|&x| x as Boolean).collect();
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.set_boolean)(self.c, vr.as_ptr(), vr.len(), b.as_ptr()) };
        self.check("fmiSetBoolean", s).map(|_| ())
    }
    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>> {
        let mut p: Vec<*const c_char> = vec![std::ptr::null(); vr.len()];
        // SAFETY: both arrays hold vr.len() elements.
        let s = unsafe { (self.lib.get_string)(self.c, vr.as_ptr(), vr.len(), p.as_mut_ptr()) };
        self.check("fmiGetString", s)?;
        // SAFETY: the FMU returns valid strings, alive until its next call.
        Ok(p.iter().map(|&q| unsafe { c_text(q) }).collect())
    }
    fn set_string(&mut self, vr: &[u32], v: &[&str]) -> Result<()> {
        self.same_len("fmiSetString", vr.len(), v.len())?;
        let owned = crate::fmi::c_strings(&self.name, vr, v)?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays hold vr.len() elements; the strings live through the call.
        let s = unsafe { (self.lib.set_string)(self.c, vr.as_ptr(), vr.len(), ptrs.as_ptr()) };
        self.check("fmiSetString", s).map(|_| ())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepResult> {
        // SAFETY: valid component.
        let s = unsafe { (self.lib.do_step)(self.c, t, h, 1) };
        if self.check("fmiDoStep", s)? == 2 {
            let mut last = t;
            // SAFETY: valid component and pointer.
            let st = unsafe { (self.lib.get_real_status)(self.c, LAST_SUCCESSFUL_TIME, &mut last) };
            if st != 0 || !last.is_finite() {
                last = t;
            }
            self.time = last;
            return Ok(StepResult::Discarded { terminated: false, last_successful_time: last });
        }
        self.time = t + h;
        Ok(StepResult::Completed)
    }
    fn save_state(&mut self) -> Result<Vec<u8>> {
        Err(self.no_state("save"))
    }
    fn restore_state(&mut self, _bytes: &[u8], _time: f64) -> Result<()> {
        Err(self.no_state("restore"))
    }
}
