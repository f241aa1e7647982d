//! The FMI 2.0 Co-Simulation call-sequence table: in which states each function may be
//! called (FMI 2.0.4 §4.2.4), with the project's rule that after fmi2Error only reset,
//! terminate and free are accepted, and after fmi2Fatal only free.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CallState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl CallState {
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

/// Every function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const I: u8 = CallState::Instantiated.bit();
const INIT: u8 = CallState::InitializationMode.bit();
const SC: u8 = CallState::StepComplete.bit();
const SF: u8 = CallState::StepFailed.bit();
const T: u8 = CallState::Terminated.bit();
const E: u8 = CallState::Error.bit();
const F: u8 = CallState::Fatal.bit();

impl Func {
    pub const ALL: [Func; 31] = [
        Func::SetDebugLogging,
        Func::FreeInstance,
        Func::SetupExperiment,
        Func::EnterInitializationMode,
        Func::ExitInitializationMode,
        Func::Terminate,
        Func::Reset,
        Func::GetReal,
        Func::GetInteger,
        Func::GetBoolean,
        Func::GetString,
        Func::SetReal,
        Func::SetInteger,
        Func::SetBoolean,
        Func::SetString,
        Func::GetFMUstate,
        Func::SetFMUstate,
        Func::FreeFMUstate,
        Func::SerializedFMUstateSize,
        Func::SerializeFMUstate,
        Func::DeSerializeFMUstate,
        Func::GetDirectionalDerivative,
        Func::SetRealInputDerivatives,
        Func::GetRealOutputDerivatives,
        Func::DoStep,
        Func::CancelStep,
        Func::GetStatus,
        Func::GetRealStatus,
        Func::GetIntegerStatus,
        Func::GetBooleanStatus,
        Func::GetStringStatus,
    ];

    /// The states in which the function may be called, as a bit set.
    const fn mask(self) -> u8 {
        match self {
            Func::SetDebugLogging => I | INIT | SC | SF | T,
            Func::FreeInstance => I | INIT | SC | SF | T | E | F,
            Func::SetupExperiment | Func::EnterInitializationMode => I,
            Func::ExitInitializationMode => INIT,
            Func::Terminate => SC | SF | E,
            Func::Reset => I | INIT | SC | SF | T | E,
            Func::GetReal | Func::GetInteger | Func::GetBoolean | Func::GetString => INIT | SC | SF | T,
            Func::SetReal | Func::SetInteger | Func::SetBoolean | Func::SetString => I | INIT | SC,
            Func::GetFMUstate
            | Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate
            | Func::DeSerializeFMUstate => I | INIT | SC | SF | T,
            Func::GetDirectionalDerivative => INIT | SC | SF | T,
            Func::SetRealInputDerivatives => I | INIT | SC,
            Func::GetRealOutputDerivatives => SC | SF | T,
            Func::DoStep => SC,
            // Steps never run asynchronously, so there is never a step to cancel.
            Func::CancelStep => 0,
            Func::GetStatus | Func::GetRealStatus | Func::GetIntegerStatus | Func::GetBooleanStatus | Func::GetStringStatus => SC | SF | T,
        }
    }

    pub const fn allowed_in(self, s: CallState) -> bool {
        self.mask() & s.bit() != 0
    }

    pub fn c_name(self) -> &'static str {
        match self {
            Func::SetDebugLogging => "fmi2SetDebugLogging",
            Func::FreeInstance => "fmi2FreeInstance",
            Func::SetupExperiment => "fmi2SetupExperiment",
            Func::EnterInitializationMode => "fmi2EnterInitializationMode",
            Func::ExitInitializationMode => "fmi2ExitInitializationMode",
            Func::Terminate => "fmi2Terminate",
            Func::Reset => "fmi2Reset",
            Func::GetReal => "fmi2GetReal",
            Func::GetInteger => "fmi2GetInteger",
            Func::GetBoolean => "fmi2GetBoolean",
            Func::GetString => "fmi2GetString",
            Func::SetReal => "fmi2SetReal",
            Func::SetInteger => "fmi2SetInteger",
            Func::SetBoolean => "fmi2SetBoolean",
            Func::SetString => "fmi2SetString",
            Func::GetFMUstate => "fmi2GetFMUstate",
            Func::SetFMUstate => "fmi2SetFMUstate",
            Func::FreeFMUstate => "fmi2FreeFMUstate",
            Func::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Func::SerializeFMUstate => "fmi2SerializeFMUstate",
            Func::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Func::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Func::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Func::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Func::DoStep => "fmi2DoStep",
            Func::CancelStep => "fmi2CancelStep",
            Func::GetStatus => "fmi2GetStatus",
            Func::GetRealStatus => "fmi2GetRealStatus",
            Func::GetIntegerStatus => "fmi2GetIntegerStatus",
            Func::GetBooleanStatus => "fmi2GetBooleanStatus",
            Func::GetStringStatus => "fmi2GetStringStatus",
        }
    }
}
