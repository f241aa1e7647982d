//! The FMI 2.0 call-sequence target: the ExtremumSeeking model's exported `fmi2*`
//! functions, linked into this process, driven by a sequence of calls the fuzz input
//! decodes (any order, any arguments: NaN, infinities, huge values, NULL pointers, wrong
//! value references, FMU states saved, restored, serialized, damaged and re-sealed).
//!
//! The invariants, each a panic when broken: no panic inside the FMU (the layer logs one
//! and returns fmi2Fatal), no fmi2OK read of a non-finite Real, and no successful
//! fmi2DoStep outside step mode or with a step size that is not positive and finite.

use crate::calls::{Input, Log, Model, DISCARD, ERROR, OK};
use crate::driver::{ptr, Abi, Driver, Inst, State, Str};
use fmi2_abi::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2String, fmi2ValueReference,
};
use fmi2_abi::{LogSink, LogSinkFn};
use std::ffi::{c_char, c_int, c_void, CStr};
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

/// FMI 2.0's entry points, and the logger callbacks an instance keeps.
pub(crate) struct Fmi2 {
    // Read by the FMU only, through `callbacks`.
    _sink: Box<LogSink>,
    callbacks: Box<fmi2CallbackFunctions>,
}

impl Abi for Fmi2 {
    type Bool = fmi2Boolean;
    const GET_REAL: &'static str = "fmi2GetReal";
    const SET_REAL: &'static str = "fmi2SetReal";
    const GET_STRING: &'static str = "fmi2GetString";
    const FREE_STATE: &'static str = "fmi2FreeFMUstate";
    const STATE_SIZE: &'static str = "fmi2SerializedFMUstateSize";
    const FREE_AT_END: &'static str = " after fmi2Reset";
    const DO_STEP: &'static str = "fmi2DoStep";
    const FATAL: &'static str = "fmi2Fatal";
    const OPS: u8 = 26;

    fn bool_value(input: &mut Input) -> fmi2Boolean {
        input.i32()
    }
    fn value_count(_input: &mut Input, n: usize) -> usize {
        n
    }
    fn real_array<T>(input: &mut Input, p: *const T) -> *const T {
        // A NULL array with a non-zero count, now and then.
        if input.byte() == 0xff {
            null()
        } else {
            p
        }
    }
    unsafe fn get_f64(c: Inst, vr: *const u32, n: usize, v: *mut f64, _nv: usize) -> c_int {
        // SAFETY: the caller's arguments, as FMI 2.0 takes them.
        unsafe { fmi2GetReal(c, vr, n, v) }
    }
    unsafe fn set_f64(c: Inst, vr: *const u32, n: usize, v: *const f64, _nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2SetReal(c, vr, n, v) }
    }
    unsafe fn get_i32(c: Inst, vr: *const u32, n: usize, v: *mut i32, _nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2GetInteger(c, vr, n, v) }
    }
    unsafe fn set_i32(c: Inst, vr: *const u32, n: usize, v: *const i32, _nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2SetInteger(c, vr, n, v) }
    }
    unsafe fn get_bool(c: Inst, vr: *const u32, n: usize, v: *mut c_int, _nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2GetBoolean(c, vr, n, v) }
    }
    unsafe fn set_bool(c: Inst, vr: *const u32, n: usize, v: *const c_int, _nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2SetBoolean(c, vr, n, v) }
    }
    unsafe fn get_str(c: Inst, vr: *const u32, n: usize, v: *mut Str, _nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2GetString(c, vr, n, v) }
    }
    unsafe fn set_str(c: Inst, vr: *const u32, n: usize, v: *const Str, _nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2SetString(c, vr, n, v) }
    }
    unsafe fn get_state(c: Inst, s: *mut State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2GetFMUstate(c, s) }
    }
    unsafe fn set_state(c: Inst, s: State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2SetFMUstate(c, s) }
    }
    unsafe fn free_state(c: Inst, s: *mut State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2FreeFMUstate(c, s) }
    }
    unsafe fn state_size(c: Inst, s: State, n: *mut usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2SerializedFMUstateSize(c, s, n) }
    }
    unsafe fn serialize(c: Inst, s: State, b: *mut u8, n: usize) -> c_int {
        // SAFETY: as above (fmi2Byte is a byte).
        unsafe { fmi2SerializeFMUstate(c, s, b as *mut fmi2Byte, n) }
    }
    unsafe fn deserialize(c: Inst, b: *const u8, n: usize, s: *mut State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2DeSerializeFMUstate(c, b as *const fmi2Byte, n, s) }
    }
    unsafe fn set_debug_logging(c: Inst, on: u8, n: usize, cats: *const Str) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2SetDebugLogging(c, c_int::from(on), n, cats) }
    }
    unsafe fn free_instance(c: Inst) {
        // SAFETY: as above.
        unsafe { fmi2FreeInstance(c) }
    }
    unsafe fn exit_initialization_mode(c: Inst) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2ExitInitializationMode(c) }
    }
    unsafe fn terminate(c: Inst) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2Terminate(c) }
    }
    unsafe fn reset(c: Inst) -> c_int {
        // SAFETY: as above.
        unsafe { fmi2Reset(c) }
    }
    unsafe fn before_freeing_states(c: Inst) {
        // SAFETY: a live instance.
        unsafe { fmi2Reset(c) };
    }

    fn instantiate_good(d: &mut Driver<Self>) {
        let name = c"fuzz";
        // SAFETY: valid strings and callbacks that outlive the instance.
        d.c = unsafe {
            fmi2Instantiate(name.as_ptr(), 1, d.token.as_ptr(), null(), &*d.host.callbacks, 0, 0)
        };
        assert!(!d.c.is_null(), "fmi2Instantiate with the right GUID failed: {}", d.log.last);
        d.model = Model::Instantiated;
        d.time = 0.0;
    }

    /// Reads the time the FMU is at where the state allows it (after a step, a restore).
    fn sync_time(d: &mut Driver<Self>) {
        if matches!(d.model, Model::StepComplete | Model::StepFailed | Model::Terminated) {
            let mut t = f64::NAN;
            // SAFETY: a live instance; a writable real.
            let st = unsafe { fmi2GetRealStatus(d.c, LAST_SUCCESSFUL_TIME, &mut t) };
            if st == OK {
                assert!(
                    t.is_finite(),
                    "fmi2GetRealStatus(fmi2LastSuccessfulTime) returned OK with {t}"
                );
                d.time = t;
            } else {
                d.model = d.model.after(st, d.model);
            }
        }
    }

    fn call(d: &mut Driver<Self>, op: u8, input: &mut Input, steps: &mut usize) -> bool {
        d.call(op, input, steps)
    }
}

/// Runs the calls the input decodes into against the FMI 2.0 entry points, checking the
/// invariants after each (see the module's documentation).
pub fn fmi2_calls(data: &[u8]) {
    let mut d = Driver::of_model(
        |log| {
            let sink_fn: LogSinkFn = sink;
            let sink = Box::new(LogSink { sink: Some(sink_fn), ctx: log });
            let callbacks = Box::new(fmi2CallbackFunctions {
                logger: Some(fmi2_abi::fmi2_logger_shim),
                allocateMemory: None,
                freeMemory: None,
                stepFinished: None,
                componentEnvironment: &*sink as *const LogSink as *mut c_void,
            });
            Fmi2 { _sink: sink, callbacks }
        },
        &[],
    );
    // SAFETY: the version strings are static NUL-terminated strings.
    unsafe {
        assert!(!fmi2GetTypesPlatform().is_null() && !fmi2GetVersion().is_null());
    }
    d.run(data);
}

impl Driver<Fmi2> {
    fn call(&mut self, op: u8, input: &mut Input, steps: &mut usize) -> bool {
        let c = self.c;
        let before = self.model;
        match op {
            0 => {
                let [name, guid, res] = self.instantiate_args(input);
                let ty = c_int::from(input.byte() % 3);
                let callbacks: *const fmi2CallbackFunctions =
                    if input.byte() == 0xff { null() } else { &*self.host.callbacks };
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
            4 => self.exit_initialization_mode(),
            5 => self.terminate(),
            6 => self.reset(),
            7 => self.get_reals(input),
            8 => self.set_reals(input),
            9 => self.get_ints(input),
            10 => self.set_ints(input),
            11 => self.get_bools(input),
            12 => self.set_bools(input),
            13 => self.get_strings(input),
            14 => self.set_strings(input),
            15 => self.get_state(input),
            16 => self.set_state(input),
            17 => self.free_state(input),
            18 => self.serialize(input),
            19 => self.deserialize(input),
            20 | 25 => {
                let Some((t, h)) = self.step_args(input, steps, op == 25) else { return false };
                // SAFETY: a live instance.
                let st = unsafe { fmi2DoStep(c, t, h, c_int::from(input.byte() & 1)) };
                if st == OK || st == DISCARD || st == 1 {
                    self.check_step(before, st, t, h);
                }
                self.model = match st {
                    DISCARD => Model::StepFailed,
                    _ => before.after(st, Model::StepComplete),
                };
                self.after_step(st);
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
            22 => self.set_debug_logging(input),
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
        true
    }
}
