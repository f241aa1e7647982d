//! The FMI 2.0 call-sequence target: the ExtremumSeeking model's exported `fmi2*`
//! functions, linked into this process, driven by a sequence of calls the fuzz input
//! decodes (any order, any arguments: NaN, infinities, huge values, NULL pointers, wrong
//! value references, FMU states saved, restored, serialized, damaged and re-sealed).
//!
//! The invariants, each a panic when broken: no panic inside the FMU (the layer logs one
//! and returns fmi2Fatal), no fmi2OK read of a non-finite Real, and no successful
//! fmi2DoStep outside step mode or with a step size that is not positive and finite.

use crate::calls::{assert_finite, Input, Log, Model, DISCARD, ERROR, OK};
use fmi2_abi::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2String, fmi2ValueReference,
};
use fmi2_abi::{LogSink, LogSinkFn};
use fmi2_export::Model as _;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};

// The model's C entry points (exported by `fmi2_export::export_fmu!` in the
// extremum-seeking crate, linked as an rlib).
use extremum_seeking as _;

extern "C" {
    fn fmi2GetTypesPlatform() -> *const c_char;
    fn fmi2GetVersion() -> *const c_char;
    fn fmi2SetDebugLogging(
        c: fmi2Component,
        on: fmi2Boolean,
        n: usize,
        cats: *const fmi2String,
    ) -> c_int;
    fn fmi2Instantiate(
        name: fmi2String,
        ty: c_int,
        guid: fmi2String,
        res: fmi2String,
        f: *const fmi2CallbackFunctions,
        visible: fmi2Boolean,
        logging: fmi2Boolean,
    ) -> fmi2Component;
    fn fmi2FreeInstance(c: fmi2Component);
    fn fmi2SetupExperiment(
        c: fmi2Component,
        td: fmi2Boolean,
        tol: fmi2Real,
        t0: fmi2Real,
        sd: fmi2Boolean,
        t1: fmi2Real,
    ) -> c_int;
    fn fmi2EnterInitializationMode(c: fmi2Component) -> c_int;
    fn fmi2ExitInitializationMode(c: fmi2Component) -> c_int;
    fn fmi2Terminate(c: fmi2Component) -> c_int;
    fn fmi2Reset(c: fmi2Component) -> c_int;
    fn fmi2GetReal(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *mut fmi2Real,
    ) -> c_int;
    fn fmi2GetInteger(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *mut fmi2Integer,
    ) -> c_int;
    fn fmi2GetBoolean(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *mut fmi2Boolean,
    ) -> c_int;
    fn fmi2GetString(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *mut fmi2String,
    ) -> c_int;
    fn fmi2SetReal(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *const fmi2Real,
    ) -> c_int;
    fn fmi2SetInteger(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *const fmi2Integer,
    ) -> c_int;
    fn fmi2SetBoolean(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *const fmi2Boolean,
    ) -> c_int;
    fn fmi2SetString(
        c: fmi2Component,
        vr: *const fmi2ValueReference,
        n: usize,
        v: *const fmi2String,
    ) -> c_int;
    fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> c_int;
    fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> c_int;
    fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> c_int;
    fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, n: *mut usize) -> c_int;
    fn fmi2SerializeFMUstate(
        c: fmi2Component,
        s: fmi2FMUstate,
        b: *mut fmi2Byte,
        n: usize,
    ) -> c_int;
    fn fmi2DeSerializeFMUstate(
        c: fmi2Component,
        b: *const fmi2Byte,
        n: usize,
        s: *mut fmi2FMUstate,
    ) -> c_int;
    fn fmi2GetDirectionalDerivative(
        c: fmi2Component,
        u: *const fmi2ValueReference,
        nu: usize,
        z: *const fmi2ValueReference,
        nz: usize,
        du: *const fmi2Real,
        dz: *mut fmi2Real,
    ) -> c_int;
    fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, p: fmi2Boolean) -> c_int;
    fn fmi2CancelStep(c: fmi2Component) -> c_int;
    fn fmi2GetStatus(c: fmi2Component, k: c_int, v: *mut c_int) -> c_int;
    fn fmi2GetRealStatus(c: fmi2Component, k: c_int, v: *mut fmi2Real) -> c_int;
    fn fmi2GetIntegerStatus(c: fmi2Component, k: c_int, v: *mut fmi2Integer) -> c_int;
    fn fmi2GetBooleanStatus(c: fmi2Component, k: c_int, v: *mut fmi2Boolean) -> c_int;
    fn fmi2GetStringStatus(c: fmi2Component, k: c_int, v: *mut fmi2String) -> c_int;
}

/// The most calls one input makes, and the most steps among them (each step is bounded
/// by the model's own limit on internal updates).
const MAX_CALLS: usize = 256;
const MAX_STEPS: usize = 16;
const SLOTS: usize = 4;
const LAST_SUCCESSFUL_TIME: c_int = 2;

unsafe extern "C" fn sink(
    ctx: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    _category: *const c_char,
    message: *const c_char,
) {
    if ctx.is_null() || message.is_null() {
        return;
    }
    // SAFETY: `ctx` is the `Log` the driver below owns for the whole input; the message a
    // NUL-terminated string from the logger shim.
    let (log, m) = unsafe { (&mut *(ctx as *mut Log), CStr::from_ptr(message)) };
    log.record(status, &m.to_string_lossy());
}

/// One saved FMU state: its pointer and the call state it carries (Unknown when its
/// bytes were made by the fuzzer).
#[derive(Clone, Copy)]
struct Slot {
    state: fmi2FMUstate,
    carries: Model,
}

struct Driver {
    c: fmi2Component,
    model: Model,
    time: f64,
    slots: [Slot; SLOTS],
    serialized: Vec<u8>,
    reals: Vec<u32>,
    nvars: u32,
    guid: CString,
    // Boxed: the FMU keeps their addresses for the instance's life.
    log: Box<Log>,
    // Read by the FMU only, through `callbacks`.
    _sink: Box<LogSink>,
    callbacks: Box<fmi2CallbackFunctions>,
}

/// Runs the calls the input decodes into against the FMI 2.0 entry points, checking the
/// invariants after each (see the module's documentation).
pub fn fmi2_calls(data: &[u8]) {
    let info = extremum_seeking::ExtremumSeeking::info();
    let mut log = Box::new(Log::default());
    let sink_fn: LogSinkFn = sink;
    let sink = Box::new(LogSink { sink: Some(sink_fn), ctx: &mut *log as *mut Log as *mut c_void });
    let callbacks = Box::new(fmi2CallbackFunctions {
        logger: Some(fmi2_abi::fmi2_logger_shim),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &*sink as *const LogSink as *mut c_void,
    });
    let mut d = Driver {
        c: null_mut(),
        model: Model::Instantiated,
        time: 0.0,
        slots: [Slot { state: null_mut(), carries: Model::Unknown }; SLOTS],
        serialized: Vec::new(),
        reals: info
            .variables
            .iter()
            .filter(|v| v.ty == fmi2_export::VarType::Real)
            .map(|v| v.vr)
            .collect(),
        nvars: info.variables.len() as u32,
        guid: CString::new(info.guid.as_str()).unwrap_or_default(),
        log,
        _sink: sink,
        callbacks,
    };
    // SAFETY: the version strings are static NUL-terminated strings.
    unsafe {
        assert!(!fmi2GetTypesPlatform().is_null() && !fmi2GetVersion().is_null());
    }
    d.instantiate_good();
    let mut input = Input::new(data);
    let mut steps = 0;
    for _ in 0..MAX_CALLS {
        if input.is_empty() {
            break;
        }
        d.log.last.clear();
        d.call(&mut input, &mut steps);
        d.log.check("after the call");
    }
    d.finish();
}

impl Driver {
    fn instantiate_good(&mut self) {
        let name = c"fuzz";
        // SAFETY: valid strings and callbacks that outlive the instance.
        self.c = unsafe {
            fmi2Instantiate(name.as_ptr(), 1, self.guid.as_ptr(), null(), &*self.callbacks, 0, 0)
        };
        assert!(!self.c.is_null(), "fmi2Instantiate with the right GUID failed: {}", self.log.last);
        self.model = Model::Instantiated;
        self.time = 0.0;
    }

    fn free_instance(&mut self) {
        if !self.c.is_null() {
            // SAFETY: an instance from fmi2Instantiate, not yet freed.
            unsafe { fmi2FreeInstance(self.c) };
            self.c = null_mut();
        }
    }

    /// Frees every saved state (leaving the error state first, where freeing one is not
    /// allowed), then the instance.
    fn finish(&mut self) {
        if self.slots.iter().any(|s| !s.state.is_null()) {
            if self.c.is_null() || matches!(self.model, Model::Fatal) {
                self.free_instance();
                self.instantiate_good();
            }
            // SAFETY: a live instance.
            unsafe { fmi2Reset(self.c) };
            for s in &mut self.slots {
                if !s.state.is_null() {
                    // SAFETY: a state this instance's model handed out.
                    let st = unsafe { fmi2FreeFMUstate(self.c, &mut s.state) };
                    assert_eq!(st, OK, "fmi2FreeFMUstate after fmi2Reset: {}", self.log.last);
                }
            }
        }
        self.free_instance();
    }

    /// Reads the time the FMU is at where the state allows it (after a step, a restore).
    fn sync_time(&mut self) {
        if matches!(self.model, Model::StepComplete | Model::StepFailed | Model::Terminated) {
            let mut t = f64::NAN;
            // SAFETY: a live instance; a writable real.
            let st = unsafe { fmi2GetRealStatus(self.c, LAST_SUCCESSFUL_TIME, &mut t) };
            if st == OK {
                assert!(
                    t.is_finite(),
                    "fmi2GetRealStatus(fmi2LastSuccessfulTime) returned OK with {t}"
                );
                self.time = t;
            } else {
                self.model = self.model.after(st, self.model);
            }
        }
    }

    /// After a successful step: every Real the model has, which must be finite.
    fn read_all_reals(&mut self) {
        let mut v = vec![0.0; self.reals.len()];
        // SAFETY: a live instance; arrays of the length passed.
        let st =
            unsafe { fmi2GetReal(self.c, self.reals.as_ptr(), self.reals.len(), v.as_mut_ptr()) };
        if st == OK {
            assert_finite("fmi2GetReal after fmi2DoStep", &self.reals, &v, &self.log);
        }
        self.model = self.model.after(st, self.model);
    }

    fn vrs(&self, input: &mut Input, n: usize) -> Vec<u32> {
        (0..n).map(|_| input.vr(self.nvars)).collect()
    }

    fn call(&mut self, input: &mut Input, steps: &mut usize) {
        let op = input.byte() % 26;
        if self.c.is_null() && op != 0 {
            // Without an instance only fmi2Instantiate can be called: start one as a host would.
            self.instantiate_good();
            return;
        }
        let c = self.c;
        // A NULL array with a non-zero count, now and then.
        let null_array = |input: &mut Input| input.byte() == 0xff;
        let before = self.model;
        match op {
            0 => {
                self.free_instance();
                let name = input.string();
                let guid =
                    if input.byte() & 3 == 0 { input.string() } else { Some(self.guid.clone()) };
                let res = input.string();
                let ty = c_int::from(input.byte() % 3);
                let callbacks: *const fmi2CallbackFunctions =
                    if input.byte() == 0xff { null() } else { &*self.callbacks };
                let ptr = |s: &Option<CString>| s.as_ref().map_or(null(), |s| s.as_ptr());
                // SAFETY: NULL or valid strings; NULL or callbacks that outlive the instance.
                self.c = unsafe {
                    fmi2Instantiate(
                        ptr(&name),
                        ty,
                        ptr(&guid),
                        ptr(&res),
                        callbacks,
                        0,
                        c_int::from(input.byte() & 1),
                    )
                };
                self.model = Model::Instantiated;
                self.time = 0.0;
            }
            1 => self.free_instance(),
            2 => {
                let (td, tol, t0, sd, t1) = (
                    c_int::from(input.byte() & 1),
                    input.real(),
                    input.real(),
                    c_int::from(input.byte() & 1),
                    input.real(),
                );
                // SAFETY: a live instance.
                let st = unsafe { fmi2SetupExperiment(c, td, tol, t0, sd, t1) };
                if st == OK {
                    self.time = t0;
                }
                self.model = before.after(st, before);
            }
            3 => {
                // SAFETY: a live instance.
                let st = unsafe { fmi2EnterInitializationMode(c) };
                self.model = before.after(st, Model::Initialization);
            }
            4 => {
                // SAFETY: a live instance.
                let st = unsafe { fmi2ExitInitializationMode(c) };
                self.model = before.after(st, Model::StepComplete);
            }
            5 => {
                // SAFETY: a live instance.
                let st = unsafe { fmi2Terminate(c) };
                self.model = before.after(st, Model::Terminated);
            }
            6 => {
                // SAFETY: a live instance.
                let st = unsafe { fmi2Reset(c) };
                self.model = before.after(st, Model::Instantiated);
                if st == OK {
                    self.time = 0.0;
                }
            }
            7 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let mut v = vec![0.0; n];
                let p = if null_array(input) { null() } else { vr.as_ptr() };
                // SAFETY: arrays of `n` (or NULL).
                let st = unsafe { fmi2GetReal(c, p, n, v.as_mut_ptr()) };
                if st == OK {
                    assert_finite("fmi2GetReal", &vr, &v, &self.log);
                }
                self.model = before.after(st, before);
            }
            8 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let v: Vec<f64> = (0..n).map(|_| input.real()).collect();
                let p = if null_array(input) { null() } else { v.as_ptr() };
                // SAFETY: arrays of `n` (or NULL).
                let st = unsafe { fmi2SetReal(c, vr.as_ptr(), n, p) };
                if st == OK {
                    assert!(
                        v.iter().all(|x| x.is_finite()),
                        "fmi2SetReal accepted a non-finite value: {v:?}"
                    );
                }
                self.model = before.after(st, before);
            }
            9 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let mut v = vec![0; n];
                // SAFETY: arrays of `n`.
                let st = unsafe { fmi2GetInteger(c, vr.as_ptr(), n, v.as_mut_ptr()) };
                self.model = before.after(st, before);
            }
            10 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let v: Vec<i32> = (0..n).map(|_| input.i32()).collect();
                // SAFETY: arrays of `n`.
                let st = unsafe { fmi2SetInteger(c, vr.as_ptr(), n, v.as_ptr()) };
                self.model = before.after(st, before);
            }
            11 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let mut v = vec![0; n];
                // SAFETY: arrays of `n`.
                let st = unsafe { fmi2GetBoolean(c, vr.as_ptr(), n, v.as_mut_ptr()) };
                self.model = before.after(st, before);
            }
            12 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let v: Vec<i32> = (0..n).map(|_| input.i32()).collect();
                // SAFETY: arrays of `n`.
                let st = unsafe { fmi2SetBoolean(c, vr.as_ptr(), n, v.as_ptr()) };
                self.model = before.after(st, before);
            }
            13 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let mut v: Vec<fmi2String> = vec![null(); n];
                // SAFETY: arrays of `n`.
                let st = unsafe { fmi2GetString(c, vr.as_ptr(), n, v.as_mut_ptr()) };
                if st == OK {
                    for s in &v {
                        assert!(!s.is_null(), "fmi2GetString returned OK with a NULL string");
                        // SAFETY: the FMU's string, valid until its next call.
                        let _ = unsafe { CStr::from_ptr(*s) }.to_bytes().len();
                    }
                }
                self.model = before.after(st, before);
            }
            14 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let owned: Vec<Option<CString>> = (0..n).map(|_| input.string()).collect();
                let v: Vec<fmi2String> =
                    owned.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
                // SAFETY: arrays of `n` of NULL or valid strings.
                let st = unsafe { fmi2SetString(c, vr.as_ptr(), n, v.as_ptr()) };
                self.model = before.after(st, before);
            }
            15 => {
                let i = usize::from(input.byte()) % SLOTS;
                let slot = &mut self.slots[i];
                // SAFETY: NULL or a state of this model (reused in place, as FMI 2.0 allows).
                let st = unsafe { fmi2GetFMUstate(c, &mut slot.state) };
                if st == OK {
                    slot.carries = before;
                }
                self.model = before.after(st, before);
            }
            16 => {
                let i = usize::from(input.byte()) % SLOTS;
                let slot = self.slots[i];
                // SAFETY: NULL or a state of this model.
                let st = unsafe { fmi2SetFMUstate(c, slot.state) };
                self.model = before.after(st, slot.carries);
                if st == OK {
                    self.sync_time();
                }
            }
            17 => {
                let i = usize::from(input.byte()) % SLOTS;
                // SAFETY: NULL or a state of this model.
                let st = unsafe { fmi2FreeFMUstate(c, &mut self.slots[i].state) };
                if st == OK {
                    assert!(
                        self.slots[i].state.is_null(),
                        "fmi2FreeFMUstate returned OK and left the state"
                    );
                }
                self.model = before.after(st, before);
            }
            18 => {
                let slot = self.slots[usize::from(input.byte()) % SLOTS];
                let mut n = 0usize;
                // SAFETY: NULL or a state of this model; a writable size.
                let st = unsafe { fmi2SerializedFMUstateSize(c, slot.state, &mut n) };
                self.model = before.after(st, before);
                if st == OK {
                    assert!(n < 1 << 24, "fmi2SerializedFMUstateSize: {n} bytes");
                    // Sometimes a buffer too small.
                    let len = if input.byte() == 0xff { n / 2 } else { n };
                    let mut buf = vec![0u8; len];
                    // SAFETY: a buffer of `len` bytes.
                    let st = unsafe {
                        fmi2SerializeFMUstate(c, slot.state, buf.as_mut_ptr() as *mut fmi2Byte, len)
                    };
                    if st == OK {
                        self.serialized = buf;
                    }
                    self.model = self.model.after(st, self.model);
                }
            }
            19 => {
                let i = usize::from(input.byte()) % SLOTS;
                let bytes = damaged(&self.serialized, input);
                let (p, n) = if input.byte() == 0xff {
                    (null(), bytes.len())
                } else {
                    (bytes.as_ptr(), bytes.len())
                };
                // SAFETY: `n` readable bytes (or NULL); NULL or a state of this model.
                let st = unsafe {
                    fmi2DeSerializeFMUstate(c, p as *const fmi2Byte, n, &mut self.slots[i].state)
                };
                if st == OK {
                    self.slots[i].carries = Model::Unknown;
                }
                self.model = before.after(st, before);
            }
            20 | 25 => {
                if *steps >= MAX_STEPS {
                    return;
                }
                *steps += 1;
                let (t, h) = if op == 25 {
                    (self.time, 0.1 * f64::from(1 + input.byte() % 20))
                } else {
                    (self.time_arg(input), input.real())
                };
                // SAFETY: a live instance.
                let st = unsafe { fmi2DoStep(c, t, h, c_int::from(input.byte() & 1)) };
                if st == OK || st == DISCARD || st == 1 {
                    assert!(
                        matches!(before, Model::StepComplete | Model::Unknown),
                        "fmi2DoStep returned {st} in state {before:?} (last log line: {})",
                        self.log.last
                    );
                    assert!(
                        h > 0.0 && h.is_finite() && t.is_finite(),
                        "fmi2DoStep returned {st} for t = {t}, h = {h}"
                    );
                }
                self.model = match st {
                    DISCARD => Model::StepFailed,
                    _ => before.after(st, Model::StepComplete),
                };
                if st == OK {
                    self.read_all_reals();
                    self.sync_time();
                }
            }
            21 => {
                let kind = c_int::from(input.byte() % 5);
                let null_out = input.byte() == 0xff;
                let st = match input.byte() % 5 {
                    0 => {
                        let mut v = 0;
                        // SAFETY: NULL or a writable value.
                        unsafe {
                            fmi2GetStatus(c, kind, if null_out { null_mut() } else { &mut v })
                        }
                    }
                    1 => {
                        let mut v = 0.0;
                        // SAFETY: NULL or a writable value.
                        let st = unsafe {
                            fmi2GetRealStatus(c, kind, if null_out { null_mut() } else { &mut v })
                        };
                        if st == OK {
                            assert!(v.is_finite(), "fmi2GetRealStatus returned OK with {v}");
                        }
                        st
                    }
                    2 => {
                        let mut v = 0;
                        // SAFETY: NULL or a writable value.
                        unsafe {
                            fmi2GetIntegerStatus(
                                c,
                                kind,
                                if null_out { null_mut() } else { &mut v },
                            )
                        }
                    }
                    3 => {
                        let mut v = 0;
                        // SAFETY: NULL or a writable value.
                        unsafe {
                            fmi2GetBooleanStatus(
                                c,
                                kind,
                                if null_out { null_mut() } else { &mut v },
                            )
                        }
                    }
                    _ => {
                        let mut v: fmi2String = null();
                        // SAFETY: NULL or a writable value.
                        unsafe {
                            fmi2GetStringStatus(c, kind, if null_out { null_mut() } else { &mut v })
                        }
                    }
                };
                self.model = before.after(st, before);
            }
            22 => {
                let n = input.count();
                let owned: Vec<Option<CString>> = (0..n).map(|_| input.string()).collect();
                let cats: Vec<fmi2String> =
                    owned.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
                let p = if null_array(input) { null() } else { cats.as_ptr() };
                // SAFETY: `n` NULL or valid strings (or a NULL array).
                let st = unsafe { fmi2SetDebugLogging(c, c_int::from(input.byte() & 1), n, p) };
                self.model = before.after(st, before);
            }
            23 => {
                let st = if input.byte() & 1 == 0 {
                    // SAFETY: a live instance.
                    unsafe { fmi2CancelStep(c) }
                } else {
                    let (u, z, du) = ([0u32], [11u32], [1.0]);
                    let mut dz = [0.0];
                    // SAFETY: arrays of one.
                    unsafe {
                        fmi2GetDirectionalDerivative(
                            c,
                            u.as_ptr(),
                            1,
                            z.as_ptr(),
                            1,
                            du.as_ptr(),
                            dz.as_mut_ptr(),
                        )
                    }
                };
                assert!(st >= ERROR, "an unsupported function returned {st}");
                self.model = before.after(st, before);
            }
            _ => {
                // The usual start: setup, initialization, step mode.
                // SAFETY: a live instance.
                let st = unsafe { fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) };
                self.model = before.after(st, before);
                if st == OK {
                    self.time = 0.0;
                }
                // SAFETY: a live instance.
                let st = unsafe { fmi2EnterInitializationMode(c) };
                self.model = self.model.after(st, Model::Initialization);
                // SAFETY: a live instance.
                let st = unsafe { fmi2ExitInitializationMode(c) };
                self.model = self.model.after(st, Model::StepComplete);
            }
        }
        if self.model == Model::Fatal {
            assert!(self.log.panic.is_none(), "fmi2Fatal: {}", self.log.last);
        }
        crate::calls::trace(op, before, self.model, &self.log);
    }

    /// The step's communication point: mostly the FMU's time, else any.
    fn time_arg(&self, input: &mut Input) -> f64 {
        if input.byte() & 3 == 0 {
            input.real()
        } else {
            self.time
        }
    }
}

/// The bytes a deserialization is given: the last serialized state as it is, damaged
/// (with or without its checksum made right again, so that the checks behind it are
/// reached), cut short, or bytes of the input.
pub(crate) fn damaged(serialized: &[u8], input: &mut Input) -> Vec<u8> {
    let mut b = serialized.to_vec();
    match input.byte() % 5 {
        0 => {}
        1 | 2 => {
            for _ in 0..1 + input.byte() % 4 {
                if !b.is_empty() {
                    let at = (input.u32() as usize) % b.len();
                    b[at] = input.byte();
                }
            }
            if input.byte() & 1 == 0 && b.len() > 4 {
                reseal(&mut b);
            }
        }
        3 => {
            let n = (input.u32() as usize) % (b.len() + 1);
            b.truncate(n);
            if b.len() > 4 && input.byte() & 1 == 0 {
                reseal(&mut b);
            }
        }
        _ => {
            let n = usize::from(input.byte());
            b = input.bytes(n).to_vec();
        }
    }
    b
}

/// Writes the CRC-32 of everything before the last four bytes into them, as the layer's
/// serializer does.
fn reseal(b: &mut [u8]) {
    let n = b.len() - 4;
    let sum = crc32fast::hash(&b[..n]);
    b[n..].copy_from_slice(&sum.to_le_bytes());
}
