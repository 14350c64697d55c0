//! Which calls each state of an instance allows, for both interfaces and both standards.

use crate::dialect::Call;
use crate::log::Log;
use crate::model::Model;
use crate::state::Phase;
use Phase::*;

use super::core::{CallResult, Core};

/// The states each call is allowed in, for both interfaces, where FMI 2.0's tables (sections
/// 3.2.3 and 4.2.4, whose interfaces' own states are disjoint) and FMI 3.0's allowed function calls
/// of each state (sections 2.3.1-2.3.8, 3.2.1, 4.2.1) agree; `None` for the calls where they
/// differ, whose rows each front end states in its own [`CallTable`] (`fmi2::entry::allowed`,
/// `fmi3::entry::allowed`). Under FMI 3.0 the layer's Error state is the standard's Terminated
/// entered by an Error (section 2.3.1), and a discarded step leaves the instance in Step Mode
/// (section 2.2.3). Which variables a set may name in each state is [`set_refusal`]'s; a get may
/// name any.
pub const fn allowed_in_both(call: Call) -> Option<&'static [Phase]> {
    const ANY: &[Phase] =
        &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed, Terminated, Error];
    Some(match call {
        Call::Get | Call::EnterEventMode | Call::SetTime | Call::GetNominals => return None,
        Call::Set => &[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete],
        Call::SetupExperiment | Call::EnterInitialization => &[Instantiated],
        Call::ExitInitialization => &[InitializationMode],
        Call::DoStep => &[StepComplete],
        Call::Terminate => &[EventMode, ContinuousTimeMode, StepComplete, StepFailed],
        Call::Reset | Call::State => ANY,
        Call::Status => &[StepComplete, StepFailed, Terminated],
        Call::DirectionalDerivative => {
            &[InitializationMode, EventMode, ContinuousTimeMode, StepComplete, StepFailed, Terminated, Error]
        }
        Call::NewDiscreteStates | Call::EnterContinuousTimeMode => &[EventMode],
        Call::CompletedIntegratorStep | Call::SetContinuousStates => &[ContinuousTimeMode],
        Call::GetContinuousStates | Call::GetDerivatives => {
            &[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]
        }
        // FMI 3.0 only (sections 2.3.2 and 2.3.5).
        Call::Counts => &[Instantiated, EventMode],
    })
}

impl<M: Model> Core<M> {
    /// Refuses a call of the other interface, or one not allowed in the current state.
    pub(super) fn require(&self, log: &Log, call: Call) -> CallResult {
        if let Some(own) = call.interface().filter(|own| *own != self.interface) {
            return Err(log.error(&format!(
                "a {} function, but this instance was instantiated for {}",
                own.name(),
                self.interface.name()
            )));
        }
        let d = self.dialect;
        let allowed = (d.allowed)(call);
        if allowed.contains(&self.phase) {
            return Ok(());
        }
        let names: Vec<&str> = allowed
            .iter()
            .filter(|&&p| p.belongs_to(self.interface) && (d.lists_phase)(p))
            .map(|&p| (d.phase_name)(p))
            .collect();
        Err(log.error(&format!(
            "not allowed in state {}; allowed in: {}",
            (d.phase_name)(self.phase),
            names.join(", ")
        )))
    }
}
