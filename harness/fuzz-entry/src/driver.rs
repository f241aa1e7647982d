//! The call-sequence driver both versions' targets share: the instance, the call state the
//! host expects, the saved FMU states and the decoding of the calls whose arguments and
//! invariants are the same in FMI 2.0 and FMI 3.0 (typed getters and setters, FMU states,
//! debug logging). Each version gives its entry points through [`Abi`] and decodes the
//! calls of its own (instantiation, the experiment, the step, what it refuses); a call
//! reads the same bytes of the input as it did when each version had its own driver, so
//! the corpus keeps its meaning.

use crate::calls::{assert_finite, Input, Log, Model, OK};
use fmi2_export::{Model as _, VarType};
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};

/// An instance (`fmi2Component`, `fmi3Instance`).
pub type Inst = *mut c_void;
/// A saved FMU state (`fmi2FMUstate`, `fmi3FMUState`).
pub type State = *mut c_void;
/// A string argument.
pub type Str = *const c_char;

/// The most calls one input makes, and the most steps among them (each step is bounded
/// by the model's own limit on internal updates).
pub const MAX_CALLS: usize = 256;
const MAX_STEPS: usize = 16;
pub const SLOTS: usize = 4;

/// One version's entry points, and the calls it decodes itself.
pub trait Abi: Sized {
    /// The type of a Boolean value.
    type Bool: Copy + Default;
    /// The names of the functions the invariants' messages name.
    const GET_REAL: &'static str;
    const SET_REAL: &'static str;
    const GET_STRING: &'static str;
    const FREE_STATE: &'static str;
    const STATE_SIZE: &'static str;
    /// How the saved states are freed at the end (after what).
    const FREE_AT_END: &'static str;
    const DO_STEP: &'static str;
    /// The name of the fatal status.
    const FATAL: &'static str;
    /// The number of operations the version decodes (the first, 0, instantiates).
    const OPS: u8;

    /// A Boolean value read from the input.
    fn bool_value(input: &mut Input) -> Self::Bool;
    /// The count of values given with `n` references.
    fn value_count(input: &mut Input, n: usize) -> usize;
    /// The array of a Real getter or setter, or now and then NULL (where the version's
    /// driver tries that).
    fn real_array<T>(input: &mut Input, p: *const T) -> *const T;

    unsafe fn get_f64(c: Inst, vr: *const u32, n: usize, v: *mut f64, nv: usize) -> c_int;
    unsafe fn set_f64(c: Inst, vr: *const u32, n: usize, v: *const f64, nv: usize) -> c_int;
    unsafe fn get_i32(c: Inst, vr: *const u32, n: usize, v: *mut i32, nv: usize) -> c_int;
    unsafe fn set_i32(c: Inst, vr: *const u32, n: usize, v: *const i32, nv: usize) -> c_int;
    unsafe fn get_bool(c: Inst, vr: *const u32, n: usize, v: *mut Self::Bool, nv: usize) -> c_int;
    unsafe fn set_bool(c: Inst, vr: *const u32, n: usize, v: *const Self::Bool, nv: usize)
        -> c_int;
    unsafe fn get_str(c: Inst, vr: *const u32, n: usize, v: *mut Str, nv: usize) -> c_int;
    unsafe fn set_str(c: Inst, vr: *const u32, n: usize, v: *const Str, nv: usize) -> c_int;
    unsafe fn get_state(c: Inst, s: *mut State) -> c_int;
    unsafe fn set_state(c: Inst, s: State) -> c_int;
    unsafe fn free_state(c: Inst, s: *mut State) -> c_int;
    unsafe fn state_size(c: Inst, s: State, n: *mut usize) -> c_int;
    unsafe fn serialize(c: Inst, s: State, b: *mut u8, n: usize) -> c_int;
    unsafe fn deserialize(c: Inst, b: *const u8, n: usize, s: *mut State) -> c_int;
    unsafe fn set_debug_logging(c: Inst, on: u8, n: usize, cats: *const Str) -> c_int;
    unsafe fn free_instance(c: Inst);
    unsafe fn exit_initialization_mode(c: Inst) -> c_int;
    unsafe fn terminate(c: Inst) -> c_int;
    unsafe fn reset(c: Inst) -> c_int;
    /// What the host calls before it frees the saved states at the end (FMI 2.0: reset,
    /// out of the error state, where freeing one is not allowed).
    unsafe fn before_freeing_states(c: Inst);

    /// A new instance with the right token, as a host starts one.
    fn instantiate_good(d: &mut Driver<Self>);
    /// Reads the time the FMU is at, where the version allows it.
    fn sync_time(d: &mut Driver<Self>);
    /// Decodes and makes the call `op` of the version (never 0 without an instance);
    /// false when it made none (a step beyond the most steps an input makes).
    fn call(d: &mut Driver<Self>, op: u8, input: &mut Input, steps: &mut usize) -> bool;
}

/// One saved FMU state: its pointer and the call state it carries (Unknown when its
/// bytes were made by the fuzzer).
#[derive(Clone, Copy)]
pub struct Slot {
    pub state: State,
    pub carries: Model,
}

/// An instance driven by the input, with what the host knows of it.
pub struct Driver<A: Abi> {
    pub c: Inst,
    pub model: Model,
    pub time: f64,
    pub slots: [Slot; SLOTS],
    pub serialized: Vec<u8>,
    /// The Reals read after each step.
    pub reals: Vec<u32>,
    pub nvars: u32,
    /// The GUID or instantiation token.
    pub token: CString,
    // Boxed: the FMU keeps its address for the instance's life.
    pub log: Box<Log>,
    /// What the version keeps for the instance's life (its callbacks).
    pub host: A,
}

/// NULL or the string.
pub fn ptr(s: &Option<CString>) -> Str {
    s.as_ref().map_or(null(), |s| s.as_ptr())
}

impl<A: Abi> Driver<A> {
    /// A driver of the ExtremumSeeking model before its first instance, with the version's
    /// host data made for the log (the environment pointer its callback gets) and the
    /// version's Reals beyond the model's own (FMI 3.0's time).
    pub fn of_model(host: impl FnOnce(*mut c_void) -> A, extra_reals: &[u32]) -> Self {
        let info = extremum_seeking::ExtremumSeeking::info();
        let reals = info.variables.iter().filter(|v| v.ty == VarType::Real).map(|v| v.vr);
        let mut log = Box::new(Log::default());
        let host = host(&mut *log as *mut Log as *mut c_void);
        Driver {
            c: null_mut(),
            model: Model::Instantiated,
            time: 0.0,
            slots: [Slot { state: null_mut(), carries: Model::Unknown }; SLOTS],
            serialized: Vec::new(),
            reals: reals.chain(extra_reals.iter().copied()).collect(),
            nvars: info.variables.len() as u32,
            token: CString::new(info.guid.as_str()).unwrap_or_default(),
            log,
            host,
        }
    }

    /// Runs the calls the input decodes into, checking the invariants after each.
    pub fn run(&mut self, data: &[u8]) {
        A::instantiate_good(self);
        let mut input = Input::new(data);
        let mut steps = 0;
        for _ in 0..MAX_CALLS {
            if input.is_empty() {
                break;
            }
            self.log.last.clear();
            let op = input.byte() % A::OPS;
            if self.c.is_null() && op != 0 {
                // Without an instance only instantiation can be called: start one as a host
                // would.
                A::instantiate_good(self);
            } else {
                let before = self.model;
                if A::call(self, op, &mut input, &mut steps) {
                    if self.model == Model::Fatal {
                        assert!(self.log.panic.is_none(), "{}: {}", A::FATAL, self.log.last);
                    }
                    crate::calls::trace(op, before, self.model, &self.log);
                }
            }
            self.log.check("after the call");
        }
        self.finish();
    }

    /// The log as the environment pointer of its callback.
    pub fn log_ptr(&mut self) -> *mut c_void {
        &mut *self.log as *mut Log as *mut c_void
    }

    pub fn free_instance(&mut self) {
        if !self.c.is_null() {
            // SAFETY: an instance from the version's instantiate function, not yet freed.
            unsafe { A::free_instance(self.c) };
            self.c = null_mut();
        }
    }

    /// Frees every saved state, then the instance.
    fn finish(&mut self) {
        if self.slots.iter().any(|s| !s.state.is_null()) {
            if self.c.is_null() || matches!(self.model, Model::Fatal) {
                self.free_instance();
                A::instantiate_good(self);
            }
            // SAFETY: a live instance.
            unsafe { A::before_freeing_states(self.c) };
            for s in &mut self.slots {
                if !s.state.is_null() {
                    // SAFETY: a state this instance's model handed out.
                    let st = unsafe { A::free_state(self.c, &mut s.state) };
                    assert_eq!(st, OK, "{}{}: {}", A::FREE_STATE, A::FREE_AT_END, self.log.last);
                }
            }
        }
        self.free_instance();
    }

    /// After a successful step: every Real the model has, which must be finite.
    pub fn read_all_reals(&mut self) {
        let n = self.reals.len();
        let mut v = vec![0.0; n];
        // SAFETY: a live instance; arrays of the length passed.
        let st = unsafe { A::get_f64(self.c, self.reals.as_ptr(), n, v.as_mut_ptr(), n) };
        if st == OK {
            let func = format!("{} after the step", A::GET_REAL);
            assert_finite(&func, &self.reals, &v, &self.log);
        }
        self.model = self.model.after(st, self.model);
    }

    /// Frees the instance and reads the name, the token (mostly the right one) and the
    /// resource location of a new one.
    pub fn instantiate_args(&mut self, input: &mut Input) -> [Option<CString>; 3] {
        self.free_instance();
        let name = input.string();
        let token = if input.byte() & 3 == 0 { input.string() } else { Some(self.token.clone()) };
        [name, token, input.string()]
    }

    pub fn exit_initialization_mode(&mut self) {
        // SAFETY: a live instance.
        let st = unsafe { A::exit_initialization_mode(self.c) };
        self.model = self.model.after(st, Model::StepComplete);
    }

    pub fn terminate(&mut self) {
        // SAFETY: a live instance.
        let st = unsafe { A::terminate(self.c) };
        self.model = self.model.after(st, Model::Terminated);
    }

    pub fn reset(&mut self) {
        // SAFETY: a live instance.
        let st = unsafe { A::reset(self.c) };
        self.model = self.model.after(st, Model::Instantiated);
        if st == OK {
            self.time = 0.0;
        }
    }

    /// The communication point and the step size of a step, None beyond the most steps an
    /// input makes: a regular step from the FMU's time, or any.
    pub fn step_args(
        &self,
        input: &mut Input,
        steps: &mut usize,
        regular: bool,
    ) -> Option<(f64, f64)> {
        if *steps >= MAX_STEPS {
            return None;
        }
        *steps += 1;
        Some(if regular {
            (self.time, 0.1 * f64::from(1 + input.byte() % 20))
        } else {
            // The communication point: mostly the FMU's time, else any.
            let t = if input.byte() & 3 == 0 { input.real() } else { self.time };
            (t, input.real())
        })
    }

    /// The invariants of a step that did not fail: made in step mode, with a finite
    /// communication point and a positive, finite step size.
    pub fn check_step(&self, before: Model, st: c_int, t: f64, h: f64) {
        assert!(
            matches!(before, Model::StepComplete | Model::Unknown),
            "{} returned {st} in state {before:?} (last log line: {})",
            A::DO_STEP,
            self.log.last
        );
        assert!(
            h > 0.0 && h.is_finite() && t.is_finite(),
            "{} returned {st} for t = {t}, h = {h}",
            A::DO_STEP
        );
    }

    /// After a step that returned `st`: when it succeeded, every Real and the time.
    pub fn after_step(&mut self, st: c_int) {
        if st == OK {
            self.read_all_reals();
            A::sync_time(self);
        }
    }

    pub fn vrs(&self, input: &mut Input, n: usize) -> Vec<u32> {
        (0..n).map(|_| input.vr(self.nvars)).collect()
    }

    /// References and a count of values for a typed getter or setter.
    fn refs(&self, input: &mut Input) -> (Vec<u32>, usize) {
        let n = input.count();
        let vr = self.vrs(input, n);
        let nv = A::value_count(input, n);
        (vr, nv)
    }

    pub fn get_reals(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let mut v = vec![0.0; nv];
        let p = A::real_array(input, vr.as_ptr());
        // SAFETY: `n` references (or NULL), `nv` values.
        let st = unsafe { A::get_f64(self.c, p, vr.len(), v.as_mut_ptr(), nv) };
        if st == OK {
            assert_finite(A::GET_REAL, &vr, &v, &self.log);
        }
        self.model = self.model.after(st, self.model);
    }

    pub fn set_reals(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let v: Vec<f64> = (0..nv).map(|_| input.real()).collect();
        let p = A::real_array(input, v.as_ptr());
        // SAFETY: `n` references, `nv` values (or NULL).
        let st = unsafe { A::set_f64(self.c, vr.as_ptr(), vr.len(), p, nv) };
        if st == OK {
            assert!(
                v.iter().all(|x| x.is_finite()),
                "{} accepted a non-finite value: {v:?}",
                A::SET_REAL
            );
        }
        self.model = self.model.after(st, self.model);
    }

    pub fn get_ints(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let mut v = vec![0; nv];
        // SAFETY: `n` references, `nv` values.
        let st = unsafe { A::get_i32(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr(), nv) };
        self.model = self.model.after(st, self.model);
    }

    pub fn set_ints(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let v: Vec<i32> = (0..nv).map(|_| input.i32()).collect();
        // SAFETY: `n` references, `nv` values.
        let st = unsafe { A::set_i32(self.c, vr.as_ptr(), vr.len(), v.as_ptr(), nv) };
        self.model = self.model.after(st, self.model);
    }

    pub fn get_bools(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let mut v = vec![A::Bool::default(); nv];
        // SAFETY: `n` references, `nv` values.
        let st = unsafe { A::get_bool(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr(), nv) };
        self.model = self.model.after(st, self.model);
    }

    pub fn set_bools(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let v: Vec<A::Bool> = (0..nv).map(|_| A::bool_value(input)).collect();
        // SAFETY: `n` references, `nv` values.
        let st = unsafe { A::set_bool(self.c, vr.as_ptr(), vr.len(), v.as_ptr(), nv) };
        self.model = self.model.after(st, self.model);
    }

    pub fn get_strings(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let mut v: Vec<Str> = vec![null(); nv];
        // SAFETY: `n` references, `nv` values.
        let st = unsafe { A::get_str(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr(), nv) };
        if st == OK {
            for s in &v {
                assert!(!s.is_null(), "{} returned OK with a NULL string", A::GET_STRING);
                // SAFETY: the FMU's string, valid until its next call.
                let _ = unsafe { CStr::from_ptr(*s) }.to_bytes().len();
            }
        }
        self.model = self.model.after(st, self.model);
    }

    pub fn set_strings(&mut self, input: &mut Input) {
        let (vr, nv) = self.refs(input);
        let owned: Vec<Option<CString>> = (0..nv).map(|_| input.string()).collect();
        let v: Vec<Str> = owned.iter().map(ptr).collect();
        // SAFETY: `n` references, `nv` NULL or valid strings.
        let st = unsafe { A::set_str(self.c, vr.as_ptr(), vr.len(), v.as_ptr(), nv) };
        self.model = self.model.after(st, self.model);
    }

    pub fn get_state(&mut self, input: &mut Input) {
        let before = self.model;
        let slot = &mut self.slots[usize::from(input.byte()) % SLOTS];
        // SAFETY: NULL or a state of this model (reused in place, as the standard allows).
        let st = unsafe { A::get_state(self.c, &mut slot.state) };
        if st == OK {
            slot.carries = before;
        }
        self.model = before.after(st, before);
    }

    pub fn set_state(&mut self, input: &mut Input) {
        let slot = self.slots[usize::from(input.byte()) % SLOTS];
        // SAFETY: NULL or a state of this model.
        let st = unsafe { A::set_state(self.c, slot.state) };
        self.model = self.model.after(st, slot.carries);
        if st == OK {
            A::sync_time(self);
        }
    }

    pub fn free_state(&mut self, input: &mut Input) {
        let i = usize::from(input.byte()) % SLOTS;
        // SAFETY: NULL or a state of this model.
        let st = unsafe { A::free_state(self.c, &mut self.slots[i].state) };
        if st == OK {
            assert!(
                self.slots[i].state.is_null(),
                "{} returned OK and left the state",
                A::FREE_STATE
            );
        }
        self.model = self.model.after(st, self.model);
    }

    pub fn serialize(&mut self, input: &mut Input) {
        let slot = self.slots[usize::from(input.byte()) % SLOTS];
        let mut n = 0usize;
        // SAFETY: NULL or a state of this model; a writable size.
        let st = unsafe { A::state_size(self.c, slot.state, &mut n) };
        self.model = self.model.after(st, self.model);
        if st == OK {
            assert!(n < 1 << 24, "{}: {n} bytes", A::STATE_SIZE);
            // Sometimes a buffer too small.
            let len = if input.byte() == 0xff { n / 2 } else { n };
            let mut buf = vec![0u8; len];
            // SAFETY: a buffer of `len` bytes.
            let st = unsafe { A::serialize(self.c, slot.state, buf.as_mut_ptr(), len) };
            if st == OK {
                self.serialized = buf;
            }
            self.model = self.model.after(st, self.model);
        }
    }

    pub fn deserialize(&mut self, input: &mut Input) {
        let i = usize::from(input.byte()) % SLOTS;
        let bytes = damaged(&self.serialized, input);
        let p = if input.byte() == 0xff { null() } else { bytes.as_ptr() };
        // SAFETY: `len` readable bytes (or NULL); NULL or a state of this model.
        let st = unsafe { A::deserialize(self.c, p, bytes.len(), &mut self.slots[i].state) };
        if st == OK {
            self.slots[i].carries = Model::Unknown;
        }
        self.model = self.model.after(st, self.model);
    }

    pub fn set_debug_logging(&mut self, input: &mut Input) {
        let n = input.count();
        let owned: Vec<Option<CString>> = (0..n).map(|_| input.string()).collect();
        let cats: Vec<Str> = owned.iter().map(ptr).collect();
        let p = if input.byte() == 0xff { null() } else { cats.as_ptr() };
        // SAFETY: `n` NULL or valid strings (or a NULL array).
        let st = unsafe { A::set_debug_logging(self.c, input.byte() & 1, n, p) };
        self.model = self.model.after(st, self.model);
    }
}

/// The bytes a deserialization is given: the last serialized state as it is, damaged
/// (with or without its checksum made right again, so that the checks behind it are
/// reached), cut short, or bytes of the input.
fn damaged(serialized: &[u8], input: &mut Input) -> Vec<u8> {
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
