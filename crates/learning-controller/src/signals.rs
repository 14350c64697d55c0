//! What a controller's variable table is made of: its plant's signals, its learner's options and
//! their start values.

use adhdp::{LearnerConfig, LearnerOption};
use fmi_layer::Name;

/// A plant signal as the controller declares it.
pub struct Signal {
    pub name: Name,
    pub unit: Option<Name>,
    pub display_unit: Option<&'static str>,
    pub description: String,
}

/// How the plant reports a failed trial.
pub enum FailureInput {
    /// A Real reward: 0, or -1 on the step that failed.
    Reward(Name),
    /// A Boolean, true on the step that failed (the learner's reward -1).
    Flag(Name),
    /// None: the controller's own box, the failure bound of each state (infinite for a state
    /// without one); a trial fails when |state| reaches its bound, and the output `failed` tells
    /// the master.
    Box(Vec<f64>),
}

/// What a controller's variable table is made of: the pendubot's signals and every option for
/// ADHDPController.fmu ([`Signals::pendubot`]), an interface file's for a packaged controller.
pub struct Signals {
    /// The measured states, in the learner's order.
    pub states: Vec<Signal>,
    pub failure: FailureInput,
    /// The actuators, each with the sentence that says how it acts.
    pub actuators: Vec<Signal>,
    /// The names of the learner's continuous actions u, one per actuator: `u`, or in a packaged
    /// controller `action` (plants often call their input u), `action_<actuator>` for several.
    pub actions: Vec<Name>,
    /// The gain outputs of model_lqr, one per actuator and state, actuator by actuator.
    pub gains: Vec<Signal>,
    /// model_lqr's cost weights as parameters, one per state, in a packaged controller whose
    /// learner takes the plant's shape (empty: the option table's per-state weights).
    pub state_weights: Vec<Signal>,
    /// The algorithm a packaged controller fixes; `None`: the `algorithm` parameter chooses.
    pub algorithm: Option<adhdp::Algorithm>,
    /// The options declared as parameters, with their start values.
    pub options: Vec<&'static LearnerOption>,
    pub defaults: LearnerConfig,
    /// The `pretrained` parameter (weights for the pendubot in resources/).
    pub pretrained: bool,
}
