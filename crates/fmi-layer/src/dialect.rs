//! What a standard's front end tells the core, where FMI 2.0 and FMI 3.0 differ: its call-state
//! rows, its names of states and types, and the rules it alone has. The core branches on these
//! data only, never on which standard it serves.

use crate::model::{Interface, VarType};
use crate::state::Phase;

/// The calls of the state machine, for a [`CallTable`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    Get,
    Set,
    SetupExperiment,
    EnterInitialization,
    ExitInitialization,
    DoStep,
    Terminate,
    Reset,
    /// fmi2Get/Set/Free/Serialize/DeSerializeFMUstate.
    State,
    /// fmi2Get*Status.
    Status,
    DirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    /// fmi2GetContinuousStates and fmi2GetEventIndicators.
    GetContinuousStates,
    GetDerivatives,
    GetNominals,
    /// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators.
    Counts,
}

impl Call {
    /// The interface a call belongs to, if only one.
    pub const fn interface(self) -> Option<Interface> {
        match self {
            Self::DoStep | Self::Status => Some(Interface::CoSimulation),
            Self::EnterEventMode
            | Self::NewDiscreteStates
            | Self::EnterContinuousTimeMode
            | Self::CompletedIntegratorStep
            | Self::SetTime
            | Self::SetContinuousStates
            | Self::GetContinuousStates
            | Self::GetDerivatives
            | Self::GetNominals
            | Self::Counts => Some(Interface::ModelExchange),
            _ => None,
        }
    }
}

/// A standard's call-state table: the states each call is allowed in.
pub type CallTable = fn(Call) -> &'static [Phase];

/// The kind of values a get or set carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Values {
    Real,
    /// FMI 2.0 Integers (and Enumerations); FMI 3.0 Int32.
    Integer,
    /// FMI 3.0's Int64: the Enumerations.
    Int64,
    Boolean,
    String,
}

/// The rules and names of one standard, as its front end states them (`fmi2::entry::DIALECT`,
/// `fmi3::entry::DIALECT`).
#[derive(Debug)]
pub struct Dialect {
    /// The standard's name: "FMI 2.0", "FMI 3.0".
    pub name: &'static str,
    /// The prefix of the standard's function names: "fmi2", "fmi3".
    pub prefix: &'static str,
    pub allowed: CallTable,
    /// A state's name in the standard's own words.
    pub phase_name: fn(Phase) -> &'static str,
    /// Whether the standard has the state as one of its own (FMI 3.0 has no Step Failed, and its
    /// state after an Error is Terminated): the refusals list only those.
    pub lists_phase: fn(Phase) -> bool,
    /// The name of a variable's type in the standard's get and set functions.
    pub type_name: fn(&VarType) -> &'static str,
    /// The name of the type a get or set of these values names.
    pub values_name: fn(Values) -> &'static str,
    /// Of a capability attribute's names (FMI 2.0's, FMI 3.0's), the standard's.
    pub attribute_name: fn(Option<&'static str>, Option<&'static str>) -> Option<&'static str>,
    /// Whether Integer gets and sets reach the Enumerations (FMI 2.0; FMI 3.0 reads them as Int64).
    pub enumerations_as_integers: bool,
    /// The value reference of the independent variable, whose value is the instance's time and
    /// which no set reaches (FMI 3.0's `time`).
    pub independent: Option<u32>,
    /// In Continuous-Time Mode only Reals are set (FMI 2.0, section 3.2.3).
    pub continuous_time_sets_reals_only: bool,
    /// A discarded step leaves the instance in Step Failed (FMI 2.0); FMI 3.0 keeps it where it
    /// was (section 2.2.3).
    pub discard_fails_step: bool,
}
