//! An instance's state followed from the outside, by the transitions of the standards' state
//! machines, for callers that make calls in random order: before each call it says whether the
//! tables refuse it; after it, [`Machine::after`] moves on from the status the call returned.

use crate::description::{Description, Variable};
use crate::rules::{Deviation, Verdict, expected};
use crate::standard::{Interface, Standard, State};

/// Where an instance is, as far as its calls and their statuses tell.
#[derive(Clone, Debug)]
pub struct Machine {
    pub standard: Standard,
    pub interface: Interface,
    pub state: State,
    /// The last call's outcome does not tell the state (a step that returned Error may have been
    /// refused, with no effect, or may have failed the model; a restored FMU state may hold any
    /// state): the caller reads the state from the instance and calls [`Machine::resync`].
    pub unknown: bool,
}

const OK: i32 = 0;
const WARNING: i32 = 1;
const DISCARD: i32 = 2;
const ERROR: i32 = 3;
const FATAL: i32 = 4;

impl Machine {
    /// A freshly instantiated instance.
    pub fn new(standard: Standard, interface: Interface) -> Self {
        Self { standard, interface, state: State::Instantiated, unknown: false }
    }

    /// Whether the tables (with `deviations`) refuse `function` naming `variables` now: the
    /// function naming none is refused here, or one of the variables does not meet the cell's
    /// condition. A value reference `d` does not declare is left to the caller.
    pub fn refuses(
        &self,
        d: &Description,
        function: &str,
        variables: &[&Variable],
        deviations: &[Deviation],
    ) -> Option<String> {
        let at = |v: Option<&Variable>| expected(d, self.interface, self.state, function, v, deviations);
        let none = at(None);
        if none.verdict == Verdict::Refused {
            return Some(none.why);
        }
        variables.iter().map(|v| at(Some(v))).find(|e| e.verdict == Verdict::Refused).map(|e| e.why)
    }

    /// Follows the transition of `function` (its name without the fmi2/fmi3 prefix) returning
    /// `status`. A refused call (Error) changes nothing, except where it may also be a failure.
    pub fn after(&mut self, function: &str, status: i32) {
        let f = function.trim_start_matches("fmi2").trim_start_matches("fmi3");
        if status == FATAL {
            self.state = State::Fatal;
            return;
        }
        let success = status == OK || status == WARNING;
        match f {
            "DoStep" if status == DISCARD && self.standard == Standard::Fmi2 => self.state = State::StepFailed,
            "DoStep" if status == ERROR => self.unknown = true,
            _ if !success => {}
            "EnterInitializationMode" => self.state = State::InitializationMode,
            "ExitInitializationMode" => {
                self.state = match self.interface {
                    Interface::CoSimulation => State::StepComplete,
                    Interface::ModelExchange => State::EventMode,
                }
            }
            "Terminate" => self.state = State::Terminated,
            "Reset" => self.state = State::Instantiated,
            "EnterEventMode" => self.state = State::EventMode,
            "EnterContinuousTimeMode" => self.state = State::ContinuousTimeMode,
            "DoStep" => self.state = State::StepComplete,
            "SetFMUstate" | "SetFMUState" => self.unknown = true,
            _ => {}
        }
    }

    /// The state read from the instance, after [`Machine::unknown`] was set.
    pub fn resync(&mut self, state: State) {
        self.state = state;
        self.unknown = false;
    }
}
