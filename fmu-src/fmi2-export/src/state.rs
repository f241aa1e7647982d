//! The FMI 2.0 Co-Simulation call-sequence table: in which states each function may be
//! called (FMI 2.0.4 §4.2.4), with the project's rule that after fmi2Error only reset,
//! terminate and free are accepted, and after fmi2Fatal only free.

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

/// The table of every FMI function that takes an instance: its variant, its C name and
/// the states in which it may be called. The enum, `ALL`, the names in messages and the
/// call-sequence checks all come from this one list.
macro_rules! fmi_functions {
    ($($(#[$doc:meta])* $variant:ident($cname:ident) => $mask:expr,)*) => {
        /// Every function that takes an instance.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Func {
            $(#[doc = concat!("`", stringify!($cname), "`.")] $(#[$doc])* $variant,)*
        }

        impl Func {
            /// How many there are.
            pub const COUNT: usize = [$(Func::$variant,)*].len();
            /// Every state.
            pub const ALL: [Func; Func::COUNT] = [$(Func::$variant,)*];

            /// The states in which the function may be called, as a bit set.
            const fn mask(self) -> u8 {
                match self {
                    $(Func::$variant => $mask,)*
                }
            }

            /// The C name, as exported and written in log messages.
            pub fn c_name(self) -> &'static str {
                match self {
                    $(Func::$variant => stringify!($cname),)*
                }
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
const GET: u8 = INIT | SC | SF | T;
const SET: u8 = I | INIT | SC;
const AFTER_STEP: u8 = SC | SF | T;

fmi_functions! {
    SetDebugLogging(fmi2SetDebugLogging) => ANY_BUT_ERROR,
    FreeInstance(fmi2FreeInstance) => ANY_BUT_ERROR | E | F,
    SetupExperiment(fmi2SetupExperiment) => I,
    EnterInitializationMode(fmi2EnterInitializationMode) => I,
    ExitInitializationMode(fmi2ExitInitializationMode) => INIT,
    Terminate(fmi2Terminate) => SC | SF | E,
    Reset(fmi2Reset) => ANY_BUT_ERROR | E,
    GetReal(fmi2GetReal) => GET,
    GetInteger(fmi2GetInteger) => GET,
    GetBoolean(fmi2GetBoolean) => GET,
    GetString(fmi2GetString) => GET,
    SetReal(fmi2SetReal) => SET,
    SetInteger(fmi2SetInteger) => SET,
    SetBoolean(fmi2SetBoolean) => SET,
    SetString(fmi2SetString) => SET,
    GetFMUstate(fmi2GetFMUstate) => ANY_BUT_ERROR,
    SetFMUstate(fmi2SetFMUstate) => ANY_BUT_ERROR,
    FreeFMUstate(fmi2FreeFMUstate) => ANY_BUT_ERROR,
    SerializedFMUstateSize(fmi2SerializedFMUstateSize) => ANY_BUT_ERROR,
    SerializeFMUstate(fmi2SerializeFMUstate) => ANY_BUT_ERROR,
    DeSerializeFMUstate(fmi2DeSerializeFMUstate) => ANY_BUT_ERROR,
    GetDirectionalDerivative(fmi2GetDirectionalDerivative) => GET,
    SetRealInputDerivatives(fmi2SetRealInputDerivatives) => SET,
    GetRealOutputDerivatives(fmi2GetRealOutputDerivatives) => AFTER_STEP,
    DoStep(fmi2DoStep) => SC,
    /// Steps never run asynchronously, so there is never a step to cancel.
    CancelStep(fmi2CancelStep) => 0,
    GetStatus(fmi2GetStatus) => AFTER_STEP,
    GetRealStatus(fmi2GetRealStatus) => AFTER_STEP,
    GetIntegerStatus(fmi2GetIntegerStatus) => AFTER_STEP,
    GetBooleanStatus(fmi2GetBooleanStatus) => AFTER_STEP,
    GetStringStatus(fmi2GetStringStatus) => AFTER_STEP,
}

impl Func {
    /// Whether the function may be called in state `s`.
    pub const fn allowed_in(self, s: CallState) -> bool {
        self.mask() & s.bit() != 0
    }
}
