//! The tests' one table of the FMI 2.0 state machine: in which instance state each function may
//! be called, written from the standard (FMI 2.0.4, section 3.2.3, the Model Exchange table,
//! and section 4.2.4, the Co-Simulation table), independently of the FMU's own masks
//! (`src/fmi2/src/export/state_machine.rs`), which it checks. The misuse catalogues
//! (`common/misuse/`: every function in every reachable Co-Simulation state, allowed or
//! refused) and the Model Exchange misuse table of `tests/quarter_car_model_exchange.rs` derive
//! their cases from it; what a call leads to and what it must answer with are theirs.
//!
//! Only the states a test can reach are listed: stepInProgress, stepFailed, stepCanceled, error
//! and fatal cannot be provoked with these synchronous FMUs (every function allowed there is
//! allowed in one of these, except fmi2CancelStep, allowed in stepInProgress only).

/// The FMI 2.0 instance states a test can reach: Co-Simulation's ([`CS_STATES`]) and Model
/// Exchange's ([`ME_STATES`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum St {
    Instantiated,
    InitializationMode,
    /// Co-Simulation only.
    StepComplete,
    /// Model Exchange only.
    EventMode,
    /// Model Exchange only.
    ContinuousTimeMode,
    Terminated,
}

use St::{
    ContinuousTimeMode as C, EventMode as E, InitializationMode as N, Instantiated as I,
    StepComplete as S, Terminated as T,
};

/// The reachable states of a Co-Simulation instance.
pub const CS_STATES: [St; 4] = [I, N, S, T];

/// The reachable states of a Model Exchange instance.
pub const ME_STATES: [St; 5] = [I, N, E, C, T];

/// Every reachable state.
const EVERY_STATE: &[St] = &[I, N, S, E, C, T];

/// One function's row: the states it is allowed in, and those where the standard's table and
/// the Reference FMUs' masks differ (a test accepts either answer there).
pub struct Row {
    pub func: &'static str,
    pub allowed: &'static [St],
    pub disputed: &'static [St],
}

const fn row(func: &'static str, allowed: &'static [St]) -> Row {
    Row {
        func,
        allowed,
        disputed: &[],
    }
}

const fn disputed(func: &'static str, allowed: &'static [St], disputed: &'static [St]) -> Row {
    Row {
        func,
        allowed,
        disputed,
    }
}

/// The table. A state not listed for a function forbids it there: fmi2Error, "fmi2X: Illegal
/// call sequence.", the state unchanged.
pub const TABLE: &[Row] = &[
    // Both interfaces.
    row("fmi2SetDebugLogging", EVERY_STATE),
    row("fmi2FreeInstance", EVERY_STATE),
    row("fmi2SetupExperiment", &[I]),
    row("fmi2EnterInitializationMode", &[I]),
    row("fmi2ExitInitializationMode", &[N]),
    row("fmi2Terminate", &[S, E, C]),
    row("fmi2Reset", EVERY_STATE),
    row("fmi2GetReal", &[N, S, E, C, T]),
    row("fmi2GetInteger", &[N, S, E, C, T]),
    row("fmi2GetBoolean", &[N, S, E, C, T]),
    row("fmi2GetString", &[N, S, E, C, T]),
    // In stepComplete, event mode and continuous-time mode only inputs (and tunable
    // parameters, outside continuous-time mode) may be set: which variable is the caller's.
    row("fmi2SetReal", &[I, N, S, E, C]),
    row("fmi2SetInteger", &[I, N, S, E, C]),
    row("fmi2SetBoolean", &[I, N, S, E, C]),
    row("fmi2SetString", &[I, N, S, E, C]),
    row("fmi2GetFMUstate", EVERY_STATE),
    row("fmi2SetFMUstate", EVERY_STATE),
    row("fmi2FreeFMUstate", EVERY_STATE),
    row("fmi2SerializedFMUstateSize", EVERY_STATE),
    row("fmi2SerializeFMUstate", EVERY_STATE),
    row("fmi2DeSerializeFMUstate", EVERY_STATE),
    row("fmi2GetDirectionalDerivative", &[N, S, E, C, T]),
    // Model Exchange.
    disputed("fmi2EnterEventMode", &[C], &[E]),
    row("fmi2NewDiscreteStates", &[E]),
    row("fmi2EnterContinuousTimeMode", &[E]),
    row("fmi2CompletedIntegratorStep", &[C]),
    row("fmi2SetTime", &[E, C]),
    disputed("fmi2SetContinuousStates", &[C], &[E]),
    disputed("fmi2GetDerivatives", &[E, C], &[N, T]),
    disputed("fmi2GetEventIndicators", &[E, C], &[N, T]),
    disputed("fmi2GetContinuousStates", &[E, C], &[N, T]),
    disputed("fmi2GetNominalsOfContinuousStates", &[E, C], &[I, N, T]),
    // Co-Simulation.
    row("fmi2SetRealInputDerivatives", &[I, N, S]),
    row("fmi2GetRealOutputDerivatives", &[S, T]),
    row("fmi2DoStep", &[S]),
    row("fmi2CancelStep", &[]),
    row("fmi2GetStatus", &[S, T]),
    row("fmi2GetRealStatus", &[S, T]),
    row("fmi2GetIntegerStatus", &[S, T]),
    row("fmi2GetBooleanStatus", &[S, T]),
    row("fmi2GetStringStatus", &[S, T]),
];

/// The row of `func` (panics for a function the table does not know).
pub fn row_of(func: &str) -> &'static Row {
    TABLE
        .iter()
        .find(|r| r.func == func)
        .unwrap_or_else(|| panic!("{func} is not in the FMI 2.0 state table"))
}

/// Whether the standard allows `func` in `state` (a disputed state is not allowed).
pub fn allowed(func: &str, state: St) -> bool {
    row_of(func).allowed.contains(&state)
}

/// Whether the standard's table and the Reference FMUs differ on `func` in `state`.
pub fn is_disputed(func: &str, state: St) -> bool {
    row_of(func).disputed.contains(&state)
}

/// The states of `among` that allow `func`, in the order of `among`.
pub fn allowed_among(func: &str, among: &[St]) -> Vec<St> {
    among
        .iter()
        .copied()
        .filter(|&s| allowed(func, s))
        .collect()
}

/// The states of `among` that forbid `func` (neither allowed nor disputed), in the order of
/// `among`.
pub fn forbidden_among(func: &str, among: &[St]) -> Vec<St> {
    among
        .iter()
        .copied()
        .filter(|&s| !allowed(func, s) && !is_disputed(func, s))
        .collect()
}
