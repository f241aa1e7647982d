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

use crate::calls::{assert_finite, Input, Log, Model, ERROR, OK};
use fmi2_export::Model as _;
use fmi3_export::{
    Fmi3Boolean as B, Fmi3Byte, Fmi3FmuState, Fmi3Instance as I, Fmi3InstanceEnvironment,
    Fmi3Status as S, Fmi3String,
};
use fmi3_export::{Fmi3LogMessageCallback, Fmi3ValueReference as VR};
use std::ffi::{c_char, c_void, CStr, CString};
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

const MAX_CALLS: usize = 256;
const MAX_STEPS: usize = 16;
const SLOTS: usize = 4;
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

#[derive(Clone, Copy)]
struct Slot {
    state: Fmi3FmuState,
    carries: Model,
}

struct Driver {
    c: I,
    model: Model,
    time: f64,
    slots: [Slot; SLOTS],
    serialized: Vec<u8>,
    reals: Vec<u32>,
    nvars: u32,
    token: CString,
    log: Box<Log>,
}

/// Runs the calls the input decodes into against the FMI 3.0 entry points, checking the
/// invariants after each (see the module's documentation).
pub fn fmi3_calls(data: &[u8]) {
    let info = extremum_seeking::ExtremumSeeking::info();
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
            .chain([TIME_VR])
            .collect(),
        nvars: info.variables.len() as u32,
        token: CString::new(info.guid.as_str()).unwrap_or_default(),
        log: Box::new(Log::default()),
    };
    // SAFETY: a static NUL-terminated string.
    assert!(!unsafe { fmi3GetVersion() }.is_null());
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
    fn env(&mut self) -> Fmi3InstanceEnvironment {
        &mut *self.log as *mut Log as *mut c_void
    }

    fn instantiate_good(&mut self) {
        let env = self.env();
        // SAFETY: valid strings; an environment and a callback that outlive the instance.
        self.c = unsafe {
            fmi3InstantiateCoSimulation(
                c"fuzz".as_ptr(),
                self.token.as_ptr(),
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
            !self.c.is_null(),
            "fmi3InstantiateCoSimulation with the right token failed: {}",
            self.log.last
        );
        self.model = Model::Instantiated;
        self.time = 0.0;
    }

    fn free_instance(&mut self) {
        if !self.c.is_null() {
            // SAFETY: an instance from fmi3Instantiate*, not yet freed.
            unsafe { fmi3FreeInstance(self.c) };
            self.c = null_mut();
        }
    }

    /// Frees every saved state (FMI 3.0 allows it in any state but the fatal one), then
    /// the instance.
    fn finish(&mut self) {
        if self.slots.iter().any(|s| !s.state.is_null()) {
            if self.c.is_null() || matches!(self.model, Model::Fatal) {
                self.free_instance();
                self.instantiate_good();
            }
            for s in &mut self.slots {
                if !s.state.is_null() {
                    // SAFETY: a state this model handed out.
                    let st = unsafe { fmi3FreeFMUState(self.c, &mut s.state) };
                    assert_eq!(st, OK, "fmi3FreeFMUState: {}", self.log.last);
                }
            }
        }
        self.free_instance();
    }

    /// The FMU's time, read from its time variable (allowed in every state but the fatal one).
    fn sync_time(&mut self) {
        let mut t = f64::NAN;
        // SAFETY: a live instance; arrays of one.
        let st = unsafe { fmi3GetFloat64(self.c, &TIME_VR, 1, &mut t, 1) };
        if st == OK {
            assert!(t.is_finite(), "fmi3GetFloat64(time) returned OK with {t}");
            self.time = t;
        }
        self.model = self.model.after(st, self.model);
    }

    fn read_all_reals(&mut self) {
        let mut v = vec![0.0; self.reals.len()];
        // SAFETY: a live instance; arrays of the lengths passed.
        let st = unsafe {
            fmi3GetFloat64(self.c, self.reals.as_ptr(), self.reals.len(), v.as_mut_ptr(), v.len())
        };
        if st == OK {
            assert_finite("fmi3GetFloat64 after fmi3DoStep", &self.reals, &v, &self.log);
        }
        self.model = self.model.after(st, self.model);
    }

    fn vrs(&self, input: &mut Input, n: usize) -> Vec<u32> {
        (0..n).map(|_| input.vr(self.nvars)).collect()
    }

    /// The count of values given with `n` references: mostly `n`, sometimes another.
    fn nv(input: &mut Input, n: usize) -> usize {
        if input.byte() == 0xff {
            input.count()
        } else {
            n
        }
    }

    fn call(&mut self, input: &mut Input, steps: &mut usize) {
        let op = input.byte() % 24;
        if self.c.is_null() && op != 0 {
            self.instantiate_good();
            return;
        }
        let c = self.c;
        let before = self.model;
        match op {
            0 => {
                self.free_instance();
                let name = input.string();
                let token =
                    if input.byte() & 3 == 0 { input.string() } else { Some(self.token.clone()) };
                let res = input.string();
                let flags = input.byte();
                let ptr = |s: &Option<CString>| s.as_ref().map_or(null(), |s| s.as_ptr());
                let env = if flags & 0x40 != 0 { null_mut() } else { self.env() };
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
            3 => {
                // SAFETY: a live instance.
                let st = unsafe { fmi3ExitInitializationMode(c) };
                self.model = before.after(st, Model::StepComplete);
            }
            4 => {
                // SAFETY: a live instance.
                let st = unsafe { fmi3Terminate(c) };
                self.model = before.after(st, Model::Terminated);
            }
            5 => {
                // SAFETY: a live instance.
                let st = unsafe { fmi3Reset(c) };
                self.model = before.after(st, Model::Instantiated);
                if st == OK {
                    self.time = 0.0;
                }
            }
            6 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                let mut v = vec![0.0; nv];
                // SAFETY: `n` references, `nv` values.
                let st = unsafe { fmi3GetFloat64(c, vr.as_ptr(), n, v.as_mut_ptr(), nv) };
                if st == OK {
                    assert_finite("fmi3GetFloat64", &vr, &v, &self.log);
                }
                self.model = before.after(st, before);
            }
            7 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                let v: Vec<f64> = (0..nv).map(|_| input.real()).collect();
                // SAFETY: `n` references, `nv` values.
                let st = unsafe { fmi3SetFloat64(c, vr.as_ptr(), n, v.as_ptr(), nv) };
                if st == OK {
                    assert!(
                        v.iter().all(|x| x.is_finite()),
                        "fmi3SetFloat64 accepted a non-finite value: {v:?}"
                    );
                }
                self.model = before.after(st, before);
            }
            8 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                let mut v = vec![0; nv];
                // SAFETY: `n` references, `nv` values.
                let st = unsafe { fmi3GetInt32(c, vr.as_ptr(), n, v.as_mut_ptr(), nv) };
                self.model = before.after(st, before);
            }
            9 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                let v: Vec<i32> = (0..nv).map(|_| input.i32()).collect();
                // SAFETY: `n` references, `nv` values.
                let st = unsafe { fmi3SetInt32(c, vr.as_ptr(), n, v.as_ptr(), nv) };
                self.model = before.after(st, before);
            }
            10 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                let mut v = vec![0; nv];
                // SAFETY: `n` references, `nv` values.
                let st = unsafe { fmi3GetBoolean(c, vr.as_ptr(), n, v.as_mut_ptr(), nv) };
                self.model = before.after(st, before);
            }
            11 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                // Any byte: FMI 3.0's bool is read as a byte, non-zero is true.
                let v: Vec<u8> = (0..nv).map(|_| input.byte()).collect();
                // SAFETY: `n` references, `nv` values.
                let st = unsafe { fmi3SetBoolean(c, vr.as_ptr(), n, v.as_ptr(), nv) };
                self.model = before.after(st, before);
            }
            12 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                let mut v: Vec<Fmi3String> = vec![null(); nv];
                // SAFETY: `n` references, `nv` values.
                let st = unsafe { fmi3GetString(c, vr.as_ptr(), n, v.as_mut_ptr(), nv) };
                if st == OK {
                    for s in &v {
                        assert!(!s.is_null(), "fmi3GetString returned OK with a NULL string");
                        // SAFETY: the FMU's string, valid until its next call.
                        let _ = unsafe { CStr::from_ptr(*s) }.to_bytes().len();
                    }
                }
                self.model = before.after(st, before);
            }
            13 => {
                let n = input.count();
                let vr = self.vrs(input, n);
                let nv = Self::nv(input, n);
                let owned: Vec<Option<CString>> = (0..nv).map(|_| input.string()).collect();
                let v: Vec<Fmi3String> =
                    owned.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
                // SAFETY: `n` references, `nv` NULL or valid strings.
                let st = unsafe { fmi3SetString(c, vr.as_ptr(), n, v.as_ptr(), nv) };
                self.model = before.after(st, before);
            }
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
            15 => {
                let i = usize::from(input.byte()) % SLOTS;
                let slot = &mut self.slots[i];
                // SAFETY: NULL or a state of this model (reused in place).
                let st = unsafe { fmi3GetFMUState(c, &mut slot.state) };
                if st == OK {
                    slot.carries = before;
                }
                self.model = before.after(st, before);
            }
            16 => {
                let slot = self.slots[usize::from(input.byte()) % SLOTS];
                // SAFETY: NULL or a state of this model.
                let st = unsafe { fmi3SetFMUState(c, slot.state) };
                self.model = before.after(st, slot.carries);
                if st == OK {
                    self.sync_time();
                }
            }
            17 => {
                let i = usize::from(input.byte()) % SLOTS;
                // SAFETY: NULL or a state of this model.
                let st = unsafe { fmi3FreeFMUState(c, &mut self.slots[i].state) };
                if st == OK {
                    assert!(
                        self.slots[i].state.is_null(),
                        "fmi3FreeFMUState returned OK and left the state"
                    );
                }
                self.model = before.after(st, before);
            }
            18 => {
                let slot = self.slots[usize::from(input.byte()) % SLOTS];
                let mut n = 0usize;
                // SAFETY: NULL or a state of this model; a writable size.
                let st = unsafe { fmi3SerializedFMUStateSize(c, slot.state, &mut n) };
                self.model = before.after(st, before);
                if st == OK {
                    assert!(n < 1 << 24, "fmi3SerializedFMUStateSize: {n} bytes");
                    let len = if input.byte() == 0xff { n / 2 } else { n };
                    let mut buf = vec![0u8; len];
                    // SAFETY: a buffer of `len` bytes.
                    let st = unsafe { fmi3SerializeFMUState(c, slot.state, buf.as_mut_ptr(), len) };
                    if st == OK {
                        self.serialized = buf;
                    }
                    self.model = self.model.after(st, self.model);
                }
            }
            19 => {
                let i = usize::from(input.byte()) % SLOTS;
                let bytes = crate::fmi2::damaged(&self.serialized, input);
                let p = if input.byte() == 0xff { null() } else { bytes.as_ptr() };
                // SAFETY: `len` readable bytes (or NULL); NULL or a state of this model.
                let st =
                    unsafe { fmi3DeserializeFMUState(c, p, bytes.len(), &mut self.slots[i].state) };
                if st == OK {
                    self.slots[i].carries = Model::Unknown;
                }
                self.model = before.after(st, before);
            }
            20 | 23 => {
                if *steps >= MAX_STEPS {
                    return;
                }
                *steps += 1;
                let (t, h) = if op == 23 {
                    (self.time, 0.1 * f64::from(1 + input.byte() % 20))
                } else {
                    (if input.byte() & 3 == 0 { input.real() } else { self.time }, input.real())
                };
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
                    assert!(
                        matches!(before, Model::StepComplete | Model::Unknown),
                        "fmi3DoStep returned {st} in state {before:?} (last log line: {})",
                        self.log.last
                    );
                    assert!(
                        h > 0.0 && h.is_finite() && t.is_finite(),
                        "fmi3DoStep returned {st} for t = {t}, h = {h}"
                    );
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
                if st == OK {
                    self.read_all_reals();
                    self.sync_time();
                }
            }
            21 => {
                let n = input.count();
                let owned: Vec<Option<CString>> = (0..n).map(|_| input.string()).collect();
                let cats: Vec<Fmi3String> =
                    owned.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
                let p = if input.byte() == 0xff { null() } else { cats.as_ptr() };
                // SAFETY: `n` NULL or valid strings (or a NULL array).
                let st = unsafe { fmi3SetDebugLogging(c, input.byte() & 1, n, p) };
                self.model = before.after(st, before);
            }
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
        crate::calls::trace(op, before, self.model, &self.log);
    }
}
