//! The FMI 2.0 Co-Simulation call-sequence table: in which states each function may be
//! called (FMI 2.0.4 §4.2.4, the table of the Co-Simulation state machine). After
//! fmi2Error the standard allows the getters and fmi2GetFMUstate (their values for
//! debugging only), the other FMU-state functions (to roll the error back), debug logging,
//! reset and free, and not fmi2Terminate; after fmi2Fatal only free, which releases the
//! instance's memory.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
/// The states of the FMI 2.0 Co-Simulation state machine.
pub enum CallState {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode,
    /// Ready for a step.
    StepComplete,
    /// A step ended the run (fmi2Discard).
    StepFailed,
    /// After fmi2Terminate.
    Terminated,
    /// After a call returned fmi2Error.
    Error,
    /// After a call returned fmi2Fatal.
    Fatal,
}

impl CallState {
    /// Every state.
    pub const ALL: [CallState; 7] = [
        CallState::Instantiated,
        CallState::InitializationMode,
        CallState::StepComplete,
        CallState::StepFailed,
        CallState::Terminated,
        CallState::Error,
        CallState::Fatal,
    ];
    const fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// What the call-sequence check needs of a function: whether it may be called in a state,
/// and its C name for the log.
pub trait Call: Copy {
    /// Whether the function may be called in state `s`.
    fn allowed(self, s: CallState) -> bool;
    /// The C name, as exported and written in log messages.
    fn name(self) -> &'static str;
}

/// A table of FMI functions that take an instance: each variant, its C name and the states
/// in which it may be called. The enum, `ALL`, the names in messages and the call-sequence
/// checks all come from this one list.
macro_rules! fmi_functions {
    ($(#[$tdoc:meta])* $table:ident { $($(#[$doc:meta])* $variant:ident($cname:ident) => $mask:expr,)* }) => {
        $(#[$tdoc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum $table {
            $(#[doc = concat!("`", stringify!($cname), "`.")] $(#[$doc])* $variant,)*
        }

        impl $table {
            /// How many there are.
            pub const COUNT: usize = [$($table::$variant,)*].len();
            /// Every function of the table.
            pub const ALL: [$table; $table::COUNT] = [$($table::$variant,)*];

            /// The states in which the function may be called, as a bit set.
            const fn mask(self) -> u8 {
                match self {
                    $($table::$variant => $mask,)*
                }
            }

            /// The C name, as exported and written in log messages.
            pub fn c_name(self) -> &'static str {
                match self {
                    $($table::$variant => stringify!($cname),)*
                }
            }

            /// Whether the function may be called in state `s`.
            pub const fn allowed_in(self, s: CallState) -> bool {
                self.mask() & s.bit() != 0
            }
        }

        impl Call for $table {
            fn allowed(self, s: CallState) -> bool {
                self.allowed_in(s)
            }
            fn name(self) -> &'static str {
                self.c_name()
            }
        }
    };
}

const I: u8 = CallState::Instantiated.bit();
const INIT: u8 = CallState::InitializationMode.bit();
const SC: u8 = CallState::StepComplete.bit();
const SF: u8 = CallState::StepFailed.bit();
const T: u8 = CallState::Terminated.bit();
const E: u8 = CallState::Error.bit();
const F: u8 = CallState::Fatal.bit();
const ANY_BUT_ERROR: u8 = I | INIT | SC | SF | T;
/// Every state but Fatal: FMI 2.0 allows these functions after fmi2Error as well.
const SETTABLE: u8 = ANY_BUT_ERROR | E;
/// The getters: after fmi2Error too, whose values are for debugging only (note 7 of the
/// table); a value that is not finite is refused there as everywhere.
const GET: u8 = INIT | SC | SF | T | E;
const SET: u8 = I | INIT | SC;
const AFTER_STEP: u8 = SC | SF | T;

fmi_functions! {
    /// Every FMI 2.0 function that takes an instance.
    Func2 {
    SetDebugLogging(fmi2SetDebugLogging) => SETTABLE,
    FreeInstance(fmi2FreeInstance) => SETTABLE | F,
    SetupExperiment(fmi2SetupExperiment) => I,
    EnterInitializationMode(fmi2EnterInitializationMode) => I,
    ExitInitializationMode(fmi2ExitInitializationMode) => INIT,
    /// Not after an error: only reset, free or a restored FMU state leave the error state.
    Terminate(fmi2Terminate) => SC | SF,
    Reset(fmi2Reset) => SETTABLE,
    GetReal(fmi2GetReal) => GET,
    GetInteger(fmi2GetInteger) => GET,
    GetBoolean(fmi2GetBoolean) => GET,
    GetString(fmi2GetString) => GET,
    SetReal(fmi2SetReal) => SET,
    SetInteger(fmi2SetInteger) => SET,
    SetBoolean(fmi2SetBoolean) => SET,
    SetString(fmi2SetString) => SET,
    GetFMUstate(fmi2GetFMUstate) => SETTABLE,
    SetFMUstate(fmi2SetFMUstate) => SETTABLE,
    FreeFMUstate(fmi2FreeFMUstate) => SETTABLE,
    SerializedFMUstateSize(fmi2SerializedFMUstateSize) => SETTABLE,
    SerializeFMUstate(fmi2SerializeFMUstate) => SETTABLE,
    DeSerializeFMUstate(fmi2DeSerializeFMUstate) => SETTABLE,
    GetDirectionalDerivative(fmi2GetDirectionalDerivative) => GET,
    SetRealInputDerivatives(fmi2SetRealInputDerivatives) => SET,
    GetRealOutputDerivatives(fmi2GetRealOutputDerivatives) => AFTER_STEP | E,
    DoStep(fmi2DoStep) => SC,
    /// Steps never run asynchronously, so there is never a step to cancel.
    CancelStep(fmi2CancelStep) => 0,
    GetStatus(fmi2GetStatus) => AFTER_STEP,
    GetRealStatus(fmi2GetRealStatus) => AFTER_STEP,
    GetIntegerStatus(fmi2GetIntegerStatus) => AFTER_STEP,
    GetBooleanStatus(fmi2GetBooleanStatus) => AFTER_STEP,
    GetStringStatus(fmi2GetStringStatus) => AFTER_STEP,
    }
}

/// FMI 3.0 lets a master read start values before initialization and read values after an
/// error (for debugging), and roll an error back to a saved FMU state (FMI 3.0 §2.3): a
/// function that returns fmi3Error moves the instance to Terminated, where the getters,
/// the FMU-state functions, debug logging, reset and free are allowed, and fmi3Terminate
/// is not (it is a call of the Initialized super state).
const GET3: u8 = I | GET;
const STATE3: u8 = SETTABLE;

fmi_functions! {
    /// The FMI 3.0 functions whose states are checked by a table of their own (the others
    /// are checked as their FMI 2.0 counterparts).
    Func3 {
    GetFloat64(fmi3GetFloat64) => GET3,
    GetInt32(fmi3GetInt32) => GET3,
    GetBoolean(fmi3GetBoolean) => GET3,
    GetString(fmi3GetString) => GET3,
    /// A getter of a type the model has no variable of.
    GetOther(fmi3GetOtherType) => GET3,
    SetFloat64(fmi3SetFloat64) => SET,
    SetInt32(fmi3SetInt32) => SET,
    SetBoolean(fmi3SetBoolean) => SET,
    SetString(fmi3SetString) => SET,
    /// A setter of a type the model has no variable of.
    SetOther(fmi3SetOtherType) => SET,
    EnterInitializationMode(fmi3EnterInitializationMode) => I,
    DoStep(fmi3DoStep) => SC,
    /// In Step Mode only, also after the model ended the run; not in Terminated, nor after
    /// an error (which FMI 3.0 makes Terminated).
    Terminate(fmi3Terminate) => SC | SF,
    SetDebugLogging(fmi3SetDebugLogging) => STATE3,
    GetFMUState(fmi3GetFMUState) => STATE3,
    SetFMUState(fmi3SetFMUState) => STATE3,
    FreeFMUState(fmi3FreeFMUState) => STATE3,
    SerializedFMUStateSize(fmi3SerializedFMUStateSize) => STATE3,
    SerializeFMUState(fmi3SerializeFMUState) => STATE3,
    DeserializeFMUState(fmi3DeserializeFMUState) => STATE3,
    }
}
