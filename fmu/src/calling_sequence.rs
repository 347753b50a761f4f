//! Which FMI call is allowed in which state: the FMI 2.0 Co-Simulation calling-sequence table
//! (FMI 2.0.x, section 4.2.4), written once, checked by the C shell before any entry point
//! runs, and shared by both ABI layers of this FMU. The FMI 3.0 Co-Simulation state machine
//! (FMI 3.0, section 4.2, without Event Mode, which this FMU does not offer) has the same states
//! under other names (Step Mode for stepComplete) and the same rows for the functions the two
//! versions share: an FMI 3.0 entry point is checked as the FMI 2.0 call it corresponds to
//! (`fmi3GetFloat64` as `fmi2GetReal`, `fmi3EnterInitializationMode` as
//! `fmi2EnterInitializationMode`, whose FMI 2.0 predecessor `fmi2SetupExperiment` it absorbs),
//! and the functions FMI 3.0 adds that this FMU does not provide as [`Call::NotProvided`].
//!
//! The states of the table that this FMU reaches: Instantiated, Initialization Mode,
//! stepComplete, stepFailed (after a `fmi2Discard` from `fmi2DoStep`), Terminated, Error and
//! Fatal. `fmi2DoStep` is synchronous, so stepInProgress and stepCanceled never occur.
//! The one deliberate extension (getters in Instantiated) is marked where it is made.
//! `fmi2GetTypesPlatform`, `fmi2GetVersion` and `fmi2Instantiate` need no instance, and
//! `fmi2FreeInstance` is accepted in every state (freeing is what a master does after an error,
//! and refusing it would leak the instance); they are not in the table.

use serde::{Deserialize, Serialize};

use Mode::*;

/// The FMI 2.0 co-simulation state machine (the states of the calling-sequence table that a
/// synchronous FMU reaches; which call is allowed where is this table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Ready for the next `fmi2DoStep` (the standard's stepComplete).
    StepComplete,
    /// After `fmi2DoStep` returned `fmi2Discard`: the state is that of the step's start.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`: getters, reset, free or a state restore.
    Error,
    /// After an internal error (a caught panic): only free.
    Fatal,
}

impl Mode {
    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::Initialization => "Initialization Mode",
            Mode::StepComplete => "stepComplete",
            Mode::StepFailed => "stepFailed",
            Mode::Terminated => "Terminated",
            Mode::Error => "Error",
            Mode::Fatal => "Fatal",
        }
    }
}

/// The FMI version whose C entry points an instance was created through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Abi {
    /// FMI 2.0 (`fmi2Instantiate`).
    Fmi2,
    /// FMI 3.0 (`fmi3InstantiateCoSimulation`).
    Fmi3,
}

impl Abi {
    /// "2.0" or "3.0".
    pub fn version(self) -> &'static str {
        match self {
            Abi::Fmi2 => "2.0",
            Abi::Fmi3 => "3.0",
        }
    }

    /// The name of a state in this version's standard.
    pub fn mode_name(self, mode: Mode) -> &'static str {
        match (self, mode) {
            (Abi::Fmi3, StepComplete) => "Step Mode",
            (Abi::Fmi3, StepFailed) => "Step Mode after a discarded step",
            _ => mode.name(),
        }
    }

    /// This version's name of the FMU-state restore function.
    fn restore_name(self) -> &'static str {
        match self {
            Abi::Fmi2 => "fmi2SetFMUstate",
            Abi::Fmi3 => "fmi3SetFMUState",
        }
    }

    /// This version's name of the reset function.
    fn reset_name(self) -> &'static str {
        match self {
            Abi::Fmi2 => "fmi2Reset",
            Abi::Fmi3 => "fmi3Reset",
        }
    }
}

/// An FMI entry point that acts on an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Call {
    /// `fmi2SetDebugLogging`.
    SetDebugLogging,
    /// `fmi2SetupExperiment`.
    SetupExperiment,
    /// `fmi2EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi2ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi2Terminate`.
    Terminate,
    /// `fmi2Reset`.
    Reset,
    /// `fmi2GetReal`.
    GetReal,
    /// `fmi2GetInteger`.
    GetInteger,
    /// `fmi2GetBoolean`.
    GetBoolean,
    /// `fmi2GetString`.
    GetString,
    /// `fmi2SetReal`.
    SetReal,
    /// `fmi2SetInteger`.
    SetInteger,
    /// `fmi2SetBoolean`.
    SetBoolean,
    /// `fmi2SetString`.
    SetString,
    /// `fmi2GetFMUstate`.
    GetFmuState,
    /// `fmi2SetFMUstate`.
    SetFmuState,
    /// `fmi2FreeFMUstate`.
    FreeFmuState,
    /// `fmi2SerializedFMUstateSize`.
    SerializedFmuStateSize,
    /// `fmi2SerializeFMUstate`.
    SerializeFmuState,
    /// `fmi2DeSerializeFMUstate`.
    DeSerializeFmuState,
    /// `fmi2GetDirectionalDerivative`.
    GetDirectionalDerivative,
    /// `fmi2SetRealInputDerivatives`.
    SetRealInputDerivatives,
    /// `fmi2GetRealOutputDerivatives`.
    GetRealOutputDerivatives,
    /// `fmi2DoStep`.
    DoStep,
    /// `fmi2CancelStep`.
    CancelStep,
    /// `fmi2GetStatus`.
    GetStatus,
    /// `fmi2GetRealStatus`.
    GetRealStatus,
    /// `fmi2GetIntegerStatus`.
    GetIntegerStatus,
    /// `fmi2GetBooleanStatus`.
    GetBooleanStatus,
    /// `fmi2GetStringStatus`.
    GetStringStatus,
    /// An FMI 3.0 function this FMU does not provide (Event Mode, clocks, Model Exchange,
    /// Configuration Mode, adjoint derivatives, variable dependencies): accepted in every
    /// state but Fatal, then answered with `fmi3Error` and the reason.
    NotProvided,
}

/// Every call of the table, for tests that walk it.
pub const ALL_CALLS: [Call; 30] = [
    Call::SetDebugLogging,
    Call::SetupExperiment,
    Call::EnterInitializationMode,
    Call::ExitInitializationMode,
    Call::Terminate,
    Call::Reset,
    Call::GetReal,
    Call::GetInteger,
    Call::GetBoolean,
    Call::GetString,
    Call::SetReal,
    Call::SetInteger,
    Call::SetBoolean,
    Call::SetString,
    Call::GetFmuState,
    Call::SetFmuState,
    Call::FreeFmuState,
    Call::SerializedFmuStateSize,
    Call::SerializeFmuState,
    Call::DeSerializeFmuState,
    Call::GetDirectionalDerivative,
    Call::SetRealInputDerivatives,
    Call::GetRealOutputDerivatives,
    Call::DoStep,
    Call::CancelStep,
    Call::GetStatus,
    Call::GetRealStatus,
    Call::GetIntegerStatus,
    Call::GetBooleanStatus,
    Call::GetStringStatus,
];

/// Every state an instance can be in.
pub const ALL_MODES: [Mode; 7] = [
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
];

// The rows of the table (stepInProgress and stepCanceled left out: never reached).
const ANY_BUT_FATAL: &[Mode] = &[
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
];
const AFTER_INSTANTIATION: &[Mode] = &[Initialization, StepComplete, StepFailed, Terminated, Error];
const SETTABLE: &[Mode] = &[Instantiated, Initialization, StepComplete];
const AFTER_A_STEP: &[Mode] = &[StepComplete, StepFailed, Terminated, Error];
const STATUS: &[Mode] = &[StepComplete, StepFailed, Terminated];

impl Call {
    /// The C name of the entry point.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::FreeFmuState => "fmi2FreeFMUstate",
            Call::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFmuState => "fmi2SerializeFMUstate",
            Call::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
            Call::NotProvided => "a function RotorCrack does not provide",
        }
    }

    /// The states in which the standard allows this call.
    pub fn allowed(self) -> &'static [Mode] {
        match self {
            Call::SetDebugLogging | Call::Reset | Call::NotProvided => ANY_BUT_FATAL,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => ANY_BUT_FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
            Call::ExitInitializationMode => &[Initialization],
            Call::Terminate => &[StepComplete, StepFailed],
            // One extension of the standard's row (which starts at Initialization Mode): the
            // getters also answer in Instantiated, for parameters and inputs, so that a master
            // can read back the start values it set (and this FMU's earlier releases allowed
            // it); outputs are refused there by the instance, with a message, since no model
            // exists before initialisation.
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => ANY_BUT_FATAL,
            Call::GetDirectionalDerivative => AFTER_INSTANTIATION,
            // Integer, Boolean and String variables are not continuous-time: in Co-Simulation
            // the table allows them in the same states as Real ones
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => SETTABLE,
            Call::SetRealInputDerivatives => SETTABLE,
            Call::GetRealOutputDerivatives => AFTER_A_STEP,
            Call::DoStep => &[StepComplete],
            // only in stepInProgress, which a synchronous doStep never leaves the FMU in
            Call::CancelStep => &[],
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STATUS,
        }
    }

    /// Whether the call is allowed in `mode`.
    pub fn allowed_in(self, mode: Mode) -> bool {
        self.allowed().contains(&mode)
    }

    /// Why the call, made as the entry point `name` of FMI version `abi`, is refused in
    /// `mode` (for the master's log).
    pub fn refusal(self, mode: Mode, abi: Abi, name: &str) -> String {
        match mode {
            Error => format!(
                "{name} refused: the instance is in the error state after an earlier error; call \
                 {} or restore a saved FMU state ({})",
                abi.reset_name(),
                abi.restore_name()
            ),
            Fatal => {
                format!("{name} refused: the instance stopped after an internal error; free it")
            }
            _ => format!(
                "{name} is not allowed in the {} state (FMI {} calling sequence: allowed in {})",
                abi.mode_name(mode),
                abi.version(),
                if self.allowed().is_empty() {
                    match (self, abi) {
                        (Call::CancelStep, _) => "no state this FMU reaches: fmi2DoStep is \
                             synchronous and never returns fmi2Pending"
                            .to_string(),
                        _ => "no state this FMU reaches: it has no Event Mode".to_string(),
                    }
                } else {
                    self.allowed()
                        .iter()
                        .map(|m| abi.mode_name(*m))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_matches_the_standard_for_its_landmarks() {
        // rows of section 4.2.4 that masters lean on
        assert!(Call::SetFmuState.allowed_in(Instantiated));
        assert!(Call::SetFmuState.allowed_in(Error));
        assert!(!Call::GetDirectionalDerivative.allowed_in(Instantiated));
        assert!(Call::GetReal.allowed_in(Error));
        assert!(Call::SetReal.allowed_in(Instantiated));
        assert!(!Call::SetReal.allowed_in(Terminated));
        assert!(Call::DoStep.allowed_in(StepComplete));
        assert!(!Call::DoStep.allowed_in(StepFailed));
        assert!(Call::Terminate.allowed_in(StepFailed));
        assert!(Call::GetRealStatus.allowed_in(StepFailed));
        for call in ALL_CALLS {
            assert!(!call.allowed_in(Fatal), "{call:?}");
        }
    }
}
