//! The FMI 3.0 call-sequence target: the ExtremumSeeking model's exported `fmi3*`
//! functions (Co-Simulation), driven as [`crate::fmi2`] drives the FMI 2.0 ones, with FMI
//! 3.0's differences: no setup call (fmi3EnterInitializationMode takes the experiment),
//! counts of values given apart from counts of references, getters allowed before
//! initialization and after an error, the time variable, types the model has none of,
//! and the entry points it refuses.
//!
//! The invariants are those of FMI 2.0: no panic inside the FMU, no fmi3OK read of a
//! non-finite Float64, no successful fmi3DoStep outside step mode or with a step size
//! that is not positive and finite (and none after a step that asked to terminate).

use crate::calls::{Input, Log, Model, ERROR, OK};
use crate::driver::{ptr, Abi, Driver, Inst, State, Str};
use fmi3_export::{
    Fmi3Boolean as B, Fmi3Byte, Fmi3FmuState, Fmi3Instance as I, Fmi3InstanceEnvironment,
    Fmi3Status as S, Fmi3String,
};
use fmi3_export::{Fmi3LogMessageCallback, Fmi3ValueReference as VR};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr::{null, null_mut};

use extremum_seeking as _;

extern "C" {
    fn fmi3GetVersion() -> *const c_char;
    fn fmi3SetDebugLogging(c: I, on: B, n: usize, cats: *const Fmi3String) -> S;
    fn fmi3InstantiateCoSimulation(
        name: Fmi3String,
        token: Fmi3String,
        resources: Fmi3String,
        visible: B,
        logging: B,
        event_mode_used: B,
        early_return_allowed: B,
        required: *const VR,
        n_required: usize,
        env: Fmi3InstanceEnvironment,
        log: Fmi3LogMessageCallback,
        intermediate: *const c_void,
    ) -> I;
    fn fmi3InstantiateModelExchange(
        name: Fmi3String,
        token: Fmi3String,
        resources: Fmi3String,
        visible: B,
        logging: B,
        env: Fmi3InstanceEnvironment,
        log: Fmi3LogMessageCallback,
    ) -> I;
    fn fmi3FreeInstance(c: I);
    fn fmi3EnterInitializationMode(
        c: I,
        tol_defined: B,
        tol: f64,
        start: f64,
        stop_defined: B,
        stop: f64,
    ) -> S;
    fn fmi3ExitInitializationMode(c: I) -> S;
    fn fmi3Terminate(c: I) -> S;
    fn fmi3Reset(c: I) -> S;
    fn fmi3DoStep(
        c: I,
        t: f64,
        h: f64,
        no_set_prior: B,
        event: *mut B,
        terminate: *mut B,
        early: *mut B,
        last: *mut f64,
    ) -> S;
    fn fmi3GetFloat64(c: I, vr: *const VR, n: usize, v: *mut f64, nv: usize) -> S;
    fn fmi3SetFloat64(c: I, vr: *const VR, n: usize, v: *const f64, nv: usize) -> S;
    fn fmi3GetInt32(c: I, vr: *const VR, n: usize, v: *mut i32, nv: usize) -> S;
    fn fmi3SetInt32(c: I, vr: *const VR, n: usize, v: *const i32, nv: usize) -> S;
    fn fmi3GetBoolean(c: I, vr: *const VR, n: usize, v: *mut B, nv: usize) -> S;
    fn fmi3SetBoolean(c: I, vr: *const VR, n: usize, v: *const B, nv: usize) -> S;
    fn fmi3GetString(c: I, vr: *const VR, n: usize, v: *mut Fmi3String, nv: usize) -> S;
    fn fmi3SetString(c: I, vr: *const VR, n: usize, v: *const Fmi3String, nv: usize) -> S;
    fn fmi3GetFloat32(c: I, vr: *const VR, n: usize, v: *mut f32, nv: usize) -> S;
    fn fmi3SetUInt64(c: I, vr: *const VR, n: usize, v: *const u64, nv: usize) -> S;
    fn fmi3GetBinary(
        c: I,
        vr: *const VR,
        n: usize,
        sizes: *mut usize,
        v: *mut *const u8,
        nv: usize,
    ) -> S;
    fn fmi3GetClock(c: I, vr: *const VR, n: usize, v: *mut B) -> S;
    fn fmi3GetFMUState(c: I, s: *mut Fmi3FmuState) -> S;
    fn fmi3SetFMUState(c: I, s: Fmi3FmuState) -> S;
    fn fmi3FreeFMUState(c: I, s: *mut Fmi3FmuState) -> S;
    fn fmi3SerializedFMUStateSize(c: I, s: Fmi3FmuState, n: *mut usize) -> S;
    fn fmi3SerializeFMUState(c: I, s: Fmi3FmuState, b: *mut Fmi3Byte, n: usize) -> S;
    fn fmi3DeserializeFMUState(c: I, b: *const Fmi3Byte, n: usize, s: *mut Fmi3FmuState) -> S;
    fn fmi3EnterEventMode(c: I) -> S;
    fn fmi3EnterStepMode(c: I) -> S;
    fn fmi3EnterConfigurationMode(c: I) -> S;
    fn fmi3GetNumberOfVariableDependencies(c: I, vr: VR, n: *mut usize) -> S;
}

/// The FMI 3.0 description's time variable.
const TIME_VR: u32 = 1_000_000_000;

unsafe extern "C" fn log_message(
    env: Fmi3InstanceEnvironment,
    status: S,
    _category: Fmi3String,
    message: Fmi3String,
) {
    if env.is_null() || message.is_null() {
        return;
    }
    // SAFETY: `env` is the `Log` the driver owns for the whole input; the message a
    // NUL-terminated string.
    let (log, m) = unsafe { (&mut *(env as *mut Log), CStr::from_ptr(message)) };
    log.record(status, &m.to_string_lossy());
}

/// FMI 3.0's entry points (an instance keeps no callbacks of the host's beyond the log's).
pub(crate) struct Fmi3;

impl Abi for Fmi3 {
    type Bool = B;
    const GET_REAL: &'static str = "fmi3GetFloat64";
    const SET_REAL: &'static str = "fmi3SetFloat64";
    const GET_STRING: &'static str = "fmi3GetString";
    const FREE_STATE: &'static str = "fmi3FreeFMUState";
    const STATE_SIZE: &'static str = "fmi3SerializedFMUStateSize";
    const FREE_AT_END: &'static str = "";
    const DO_STEP: &'static str = "fmi3DoStep";
    const FATAL: &'static str = "fmi3Fatal";
    const OPS: u8 = 24;

    fn bool_value(input: &mut Input) -> B {
        // Any byte: FMI 3.0's bool is read as a byte, non-zero is true.
        input.byte()
    }
    /// The count of values given with `n` references: mostly `n`, sometimes another.
    fn value_count(input: &mut Input, n: usize) -> usize {
        if input.byte() == 0xff {
            input.count()
        } else {
            n
        }
    }
    fn real_array<T>(_input: &mut Input, p: *const T) -> *const T {
        p
    }
    unsafe fn get_f64(c: Inst, vr: *const u32, n: usize, v: *mut f64, nv: usize) -> c_int {
        // SAFETY: the caller's arguments, as FMI 3.0 takes them.
        unsafe { fmi3GetFloat64(c, vr, n, v, nv) }
    }
    unsafe fn set_f64(c: Inst, vr: *const u32, n: usize, v: *const f64, nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SetFloat64(c, vr, n, v, nv) }
    }
    unsafe fn get_i32(c: Inst, vr: *const u32, n: usize, v: *mut i32, nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3GetInt32(c, vr, n, v, nv) }
    }
    unsafe fn set_i32(c: Inst, vr: *const u32, n: usize, v: *const i32, nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SetInt32(c, vr, n, v, nv) }
    }
    unsafe fn get_bool(c: Inst, vr: *const u32, n: usize, v: *mut B, nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3GetBoolean(c, vr, n, v, nv) }
    }
    unsafe fn set_bool(c: Inst, vr: *const u32, n: usize, v: *const B, nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SetBoolean(c, vr, n, v, nv) }
    }
    unsafe fn get_str(c: Inst, vr: *const u32, n: usize, v: *mut Str, nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3GetString(c, vr, n, v, nv) }
    }
    unsafe fn set_str(c: Inst, vr: *const u32, n: usize, v: *const Str, nv: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SetString(c, vr, n, v, nv) }
    }
    unsafe fn get_state(c: Inst, s: *mut State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3GetFMUState(c, s) }
    }
    unsafe fn set_state(c: Inst, s: State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SetFMUState(c, s) }
    }
    unsafe fn free_state(c: Inst, s: *mut State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3FreeFMUState(c, s) }
    }
    unsafe fn state_size(c: Inst, s: State, n: *mut usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SerializedFMUStateSize(c, s, n) }
    }
    unsafe fn serialize(c: Inst, s: State, b: *mut u8, n: usize) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SerializeFMUState(c, s, b, n) }
    }
    unsafe fn deserialize(c: Inst, b: *const u8, n: usize, s: *mut State) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3DeserializeFMUState(c, b, n, s) }
    }
    unsafe fn set_debug_logging(c: Inst, on: u8, n: usize, cats: *const Str) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3SetDebugLogging(c, on, n, cats) }
    }
    unsafe fn free_instance(c: Inst) {
        // SAFETY: as above.
        unsafe { fmi3FreeInstance(c) }
    }
    unsafe fn exit_initialization_mode(c: Inst) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3ExitInitializationMode(c) }
    }
    unsafe fn terminate(c: Inst) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3Terminate(c) }
    }
    unsafe fn reset(c: Inst) -> c_int {
        // SAFETY: as above.
        unsafe { fmi3Reset(c) }
    }
    /// FMI 3.0 allows freeing a state in any state but the fatal one.
    unsafe fn before_freeing_states(_c: Inst) {}

    fn instantiate_good(d: &mut Driver<Self>) {
        let env = d.log_ptr();
        // SAFETY: valid strings; an environment and a callback that outlive the instance.
        d.c = unsafe {
            fmi3InstantiateCoSimulation(
                c"fuzz".as_ptr(),
                d.token.as_ptr(),
                null(),
                0,
                0,
                0,
                0,
                null(),
                0,
                env,
                Some(log_message),
                null(),
            )
        };
        assert!(
            !d.c.is_null(),
            "fmi3InstantiateCoSimulation with the right token failed: {}",
            d.log.last
        );
        d.model = Model::Instantiated;
        d.time = 0.0;
    }

    /// The FMU's time, read from its time variable (allowed in every state but the fatal one).
    fn sync_time(d: &mut Driver<Self>) {
        let mut t = f64::NAN;
        // SAFETY: a live instance; arrays of one.
        let st = unsafe { fmi3GetFloat64(d.c, &TIME_VR, 1, &mut t, 1) };
        if st == OK {
            assert!(t.is_finite(), "fmi3GetFloat64(time) returned OK with {t}");
            d.time = t;
        }
        d.model = d.model.after(st, d.model);
    }

    fn call(d: &mut Driver<Self>, op: u8, input: &mut Input, steps: &mut usize) -> bool {
        d.call(op, input, steps)
    }
}

/// Runs the calls the input decodes into against the FMI 3.0 entry points, checking the
/// invariants after each (see the module's documentation).
pub fn fmi3_calls(data: &[u8]) {
    let mut d = Driver::of_model(|_| Fmi3, &[TIME_VR]);
    // SAFETY: a static NUL-terminated string.
    assert!(!unsafe { fmi3GetVersion() }.is_null());
    d.run(data);
}

impl Driver<Fmi3> {
    fn call(&mut self, op: u8, input: &mut Input, steps: &mut usize) -> bool {
        let c = self.c;
        let before = self.model;
        match op {
            0 => {
                let [name, token, res] = self.instantiate_args(input);
                let flags = input.byte();
                let env = if flags & 0x40 != 0 { null_mut() } else { self.log_ptr() };
                let log: Fmi3LogMessageCallback =
                    if flags & 0x80 != 0 { None } else { Some(log_message) };
                let required = [input.vr(self.nvars)];
                let n_required = usize::from(input.byte() % 2);
                self.c = if flags & 0x20 != 0 {
                    // SAFETY: NULL or valid strings; the environment and callback outlive the instance.
                    unsafe {
                        fmi3InstantiateModelExchange(
                            ptr(&name),
                            ptr(&token),
                            ptr(&res),
                            0,
                            flags & 1,
                            env,
                            log,
                        )
                    }
                } else {
                    // SAFETY: as above; `required` holds `n_required` references.
                    unsafe {
                        fmi3InstantiateCoSimulation(
                            ptr(&name),
                            ptr(&token),
                            ptr(&res),
                            0,
                            flags & 1,
                            (flags >> 1) & 1,
                            (flags >> 2) & 1,
                            required.as_ptr(),
                            n_required,
                            env,
                            log,
                            null(),
                        )
                    }
                };
                self.model = Model::Instantiated;
                self.time = 0.0;
            }
            1 => self.free_instance(),
            2 => {
                let (td, tol, t0, sd, t1) =
                    (input.byte() & 1, input.real(), input.real(), input.byte() & 1, input.real());
                // SAFETY: a live instance.
                let st = unsafe { fmi3EnterInitializationMode(c, td, tol, t0, sd, t1) };
                if st == OK {
                    self.time = t0;
                }
                self.model = before.after(st, Model::Initialization);
            }
            3 => self.exit_initialization_mode(),
            4 => self.terminate(),
            5 => self.reset(),
            6 => self.get_reals(input),
            7 => self.set_reals(input),
            8 => self.get_ints(input),
            9 => self.set_ints(input),
            10 => self.get_bools(input),
            11 => self.set_bools(input),
            12 => self.get_strings(input),
            13 => self.set_strings(input),
            14 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let st = match input.byte() % 4 {
                    0 => {
                        let mut v = vec![0f32; n];
                        // SAFETY: arrays of `n`.
                        unsafe { fmi3GetFloat32(c, vr.as_ptr(), n, v.as_mut_ptr(), n) }
                    }
                    1 => {
                        let v = vec![u64::MAX; n];
                        // SAFETY: arrays of `n`.
                        unsafe { fmi3SetUInt64(c, vr.as_ptr(), n, v.as_ptr(), n) }
                    }
                    2 => {
                        let (mut sizes, mut v) = (vec![0usize; n], vec![null(); n]);
                        // SAFETY: arrays of `n`.
                        unsafe {
                            fmi3GetBinary(c, vr.as_ptr(), n, sizes.as_mut_ptr(), v.as_mut_ptr(), n)
                        }
                    }
                    _ => {
                        let mut v = vec![0u8; n];
                        // SAFETY: arrays of `n`.
                        unsafe { fmi3GetClock(c, vr.as_ptr(), n, v.as_mut_ptr()) }
                    }
                };
                if n > 0 {
                    assert!(st >= ERROR, "a getter or setter of a type the model has no variable of returned {st} for {vr:?}");
                }
                self.model = before.after(st, before);
            }
            15 => self.get_state(input),
            16 => self.set_state(input),
            17 => self.free_state(input),
            18 => self.serialize(input),
            19 => self.deserialize(input),
            20 | 23 => {
                let Some((t, h)) = self.step_args(input, steps, op == 23) else { return false };
                let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
                let null_out = input.byte() == 0xff;
                let last_p: *mut f64 = if null_out { null_mut() } else { &mut last };
                // SAFETY: a live instance; writable flags and time (or a NULL one).
                let st = unsafe {
                    fmi3DoStep(
                        c,
                        t,
                        h,
                        input.byte() & 1,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        last_p,
                    )
                };
                if st < ERROR {
                    self.check_step(before, st, t, h);
                    assert!(
                        last.is_finite(),
                        "fmi3DoStep returned {st} with lastSuccessfulTime {last}"
                    );
                    assert!(
                        event == 0 && early == 0 && terminate <= 1,
                        "fmi3DoStep's flags: {event} {early} {terminate}"
                    );
                }
                self.model = if st < ERROR && terminate == 1 {
                    Model::StepFailed
                } else {
                    before.after(st, Model::StepComplete)
                };
                self.after_step(st);
            }
            21 => self.set_debug_logging(input),
            22 => {
                let st = match input.byte() % 4 {
                    // SAFETY: a live instance.
                    0 => unsafe { fmi3EnterEventMode(c) },
                    // SAFETY: a live instance.
                    1 => unsafe { fmi3EnterStepMode(c) },
                    // SAFETY: a live instance.
                    2 => unsafe { fmi3EnterConfigurationMode(c) },
                    _ => {
                        let mut n = 0usize;
                        // SAFETY: a live instance; a writable count.
                        unsafe {
                            fmi3GetNumberOfVariableDependencies(c, input.vr(self.nvars), &mut n)
                        }
                    }
                };
                assert!(st >= ERROR, "an entry point the model refuses returned {st}");
                self.model = before.after(st, before);
            }
            _ => unreachable!("op < 24"),
        }
        true
    }
}
