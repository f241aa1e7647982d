//! What the call-sequence targets share: the fuzz input read as the arguments of calls,
//! the call-state machine the FMU should follow, and the log the FMU writes to.

use std::ffi::CString;

/// The fuzz input, read front to back; past its end every read gives zeros.
pub struct Input<'a> {
    data: &'a [u8],
}

/// Reals worth trying often: the edges of the type and of the model's ranges.
const SPECIAL: [f64; 20] = [
    0.0,
    1.0,
    -1.0,
    0.1,
    1e-9,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    -0.0,
    1e6,
    100.0,
    6000.0,
    1e100,
    1.5,
    -1e-300,
];

impl<'a> Input<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Input { data }
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    pub fn byte(&mut self) -> u8 {
        match self.data.split_first() {
            Some((b, rest)) => {
                self.data = rest;
                *b
            }
            None => 0,
        }
    }

    pub fn bytes(&mut self, n: usize) -> &'a [u8] {
        let n = n.min(self.data.len());
        let (a, b) = self.data.split_at(n);
        self.data = b;
        a
    }

    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    pub fn i32(&mut self) -> i32 {
        match self.byte() % 8 {
            0 => 0,
            1 => 1,
            2 => 2,
            3 => -1,
            4 => i32::MAX,
            5 => i32::MIN,
            _ => self.u32() as i32,
        }
    }

    /// A real: mostly a special value, else any bit pattern (NaN payloads included).
    pub fn real(&mut self) -> f64 {
        let tag = self.byte();
        match SPECIAL.get(tag as usize) {
            Some(x) => *x,
            None if tag < 200 => f64::from(tag) - 100.0,
            None => f64::from_le_bytes(std::array::from_fn(|_| self.byte())),
        }
    }

    /// A value reference: mostly one of the model's (`n` of them from 0), else the FMI 3.0
    /// time variable's or any.
    pub fn vr(&mut self, n: u32) -> u32 {
        let b = self.byte();
        match b {
            0..=199 => u32::from(b) % (n + 2),
            200..=219 => 1_000_000_000,
            _ => self.u32(),
        }
    }

    /// A count of values, small (0..=8).
    pub fn count(&mut self) -> usize {
        usize::from(self.byte() % 9)
    }

    /// A string argument: its bytes up to the first NUL, or None for a NULL pointer.
    pub fn string(&mut self) -> Option<CString> {
        let n = self.byte();
        if n == 255 {
            return None;
        }
        let raw = self.bytes(usize::from(n % 32));
        let raw: Vec<u8> = raw.iter().copied().take_while(|&b| b != 0).collect();
        CString::new(raw).ok()
    }
}

/// Where an instance is in the call-state machine that FMI 2.0 (§4.2.4) and FMI 3.0 define,
/// as the host sees it from the statuses returned; `Unknown` after restoring a state whose
/// bytes the fuzzer made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
    Unknown,
}

/// The statuses, the same numbers in FMI 2.0 and 3.0.
pub const OK: i32 = 0;
pub const WARNING: i32 = 1;
pub const DISCARD: i32 = 2;
pub const ERROR: i32 = 3;
pub const FATAL: i32 = 4;

impl Model {
    /// The state after a call in state `self` returned `status`, where `ok` is the state
    /// the call leads to when it succeeds.
    pub fn after(self, status: i32, ok: Model) -> Model {
        match status {
            OK | WARNING => ok,
            ERROR => {
                if self == Model::Fatal {
                    Model::Fatal
                } else {
                    Model::Error
                }
            }
            FATAL => Model::Fatal,
            _ => self,
        }
    }
}

/// What the FMU logged: the last line (for the invariants' messages) and any line that
/// reports a panic the layer caught (checked after each call, outside the callback, which
/// must not unwind into the FMU).
#[derive(Default)]
pub struct Log {
    pub last: String,
    pub panic: Option<String>,
}

impl Log {
    /// Keeps a line the FMU logged with `status`; a fatal line of the layer's panic guard
    /// ("<function>: internal error (panic): ...") is kept as a finding.
    pub fn record(&mut self, status: i32, message: &str) {
        if status == FATAL && message.contains(": internal error (panic)") && self.panic.is_none() {
            self.panic = Some(message.to_string());
        }
        self.last.clear();
        self.last.push_str(message.get(..message.len().min(2000)).unwrap_or(message));
    }

    /// Panics if the FMU reported a panic of its own: the layer turns one into a fatal
    /// status, and a model that panics is a finding.
    pub fn check(&self, func: &str) {
        if let Some(m) = &self.panic {
            panic!("{func}: the FMU panicked: {m}");
        }
    }
}

/// Panics unless every value of a successful read is finite.
pub fn assert_finite(func: &str, vrs: &[u32], values: &[f64], log: &Log) {
    for (vr, v) in vrs.iter().zip(values) {
        assert!(v.is_finite(), "{func} returned OK with the non-finite value {v} for value reference {vr} (last log line: {})", log.last);
    }
}

/// With `FUZZ_ENTRY_TRACE` set, each call's operation, the state before and after it, and
/// the FMU's last log line go to stderr (to read what an input does).
pub fn trace(op: u8, before: Model, after: Model, log: &Log) {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    if *ON.get_or_init(|| std::env::var_os("FUZZ_ENTRY_TRACE").is_some()) {
        eprintln!("op {op:>2}: {before:?} -> {after:?}  {}", log.last);
    }
}
