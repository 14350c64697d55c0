//! What a plant that plays trials offers the native runner and the plant FMUs, once.

use serde::{Deserialize, Serialize};

use crate::state::State;
use crate::trials::Trials;

/// Where a plant is: its state and its trial bookkeeping.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    pub state: State,
    pub trials: Trials,
}

/// What a step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOutcome {
    /// Integrated; the state is inside the failure bounds.
    Inside,
    /// Integrated; the state left the bounds: the trial has failed.
    Failed,
    /// The previous step failed (or a master asked for it): this step started a new trial and did
    /// not integrate.
    Restarted,
}

/// The parts of [`TrialPlant`] every plant of this workspace implements alike, inside its `impl
/// TrialPlant` block: a plant with the fields `config` and `progress`, whose config has a
/// `validate()` method and a `max_step` field.
#[macro_export]
macro_rules! trial_plant_accessors {
    () => {
        fn validate(config: &Self::Config) -> Result<(), String> {
            config.validate()
        }
        fn max_step(config: &Self::Config) -> f64 {
            config.max_step
        }
        fn config(&self) -> &Self::Config {
            &self.config
        }
        fn progress(&self) -> &$crate::Progress {
            &self.progress
        }
        fn progress_mut(&mut self) -> &mut $crate::Progress {
            &mut self.progress
        }
    };
}

/// A four-state plant that plays trials: stepped one communication step at a time (the native
/// runner, Co-Simulation) or integrated by a host's solver (Model Exchange); a trial fails when the
/// state leaves the failure bounds, and the next one starts from a seeded start stream.
pub trait TrialPlant: Clone {
    /// The parameters the plant is built from.
    type Config: Clone + PartialEq;

    /// A plant at the start of its first trial. The config is not validated here, so that an FMU
    /// can hold any parameter values before initialization; call [`Self::validate`] first.
    fn new(config: Self::Config) -> Self;
    /// Why `config` cannot build a plant, naming the parameters.
    fn validate(config: &Self::Config) -> Result<(), String>;
    /// The longest RK4 substep inside one communication step.
    fn max_step(config: &Self::Config) -> f64;

    fn config(&self) -> &Self::Config;
    fn progress(&self) -> &Progress;
    fn progress_mut(&mut self) -> &mut Progress;
    /// Whether the state is outside the failure bounds now (what `failed` becomes at the next step).
    fn outside(&self) -> bool;
    /// Whether a failed trial is followed by the next one (else the plant integrates on and
    /// `failed` follows the bounds).
    fn restarts_on_failure(&self) -> bool;

    /// Advances by one communication step with `action` held over `h` seconds; after a failure
    /// with restarts, starts the next trial instead (ignoring `action`, computed for the failed
    /// state). On error the state is kept as it was.
    fn step(&mut self, action: f64, h: f64) -> Result<StepOutcome, String>;
    /// Starts the next trial from the seeded start stream.
    fn start_next_trial(&mut self);

    /// The time derivative of the state under `action`.
    fn derivative(&self, action: f64) -> State;
    /// The exact Jacobian of [`Self::derivative`] by (the four states, the action).
    fn jacobian(&self, action: f64) -> nalgebra::Matrix4x5<f64>;
    /// The state as the sensors report it: the true state, unless the plant has sensor noise
    /// (drawn at each call).
    fn observe(&mut self) -> State {
        *self.state()
    }

    fn state(&self) -> &State {
        &self.progress().state
    }
    fn trials(&self) -> &Trials {
        &self.progress().trials
    }
    /// Sets the state as a host's solver integrated it (Model Exchange); the trial bookkeeping
    /// changes only through [`Self::set_failed`] and [`Self::start_next_trial`] at events.
    fn set_state(&mut self, state: State) {
        self.progress_mut().state = state;
    }
    /// Ends a communication step at the integrated state `next` (finite): the trial bookkeeping
    /// counts the step and fails the trial if `next` is outside the bounds.
    fn advance_to(&mut self, next: State) -> StepOutcome {
        self.set_state(next);
        let outside = self.outside();
        self.progress_mut().trials.stepped(outside);
        if self.failed() { StepOutcome::Failed } else { StepOutcome::Inside }
    }
    /// Marks the trial failed (or, without restarts, back inside the bounds) at an event.
    fn set_failed(&mut self, failed: bool) {
        self.progress_mut().trials.set_failed(failed);
    }
    fn trial(&self) -> u32 {
        self.trials().trial()
    }
    fn trial_steps(&self) -> u64 {
        self.trials().steps()
    }
    fn failed(&self) -> bool {
        self.trials().failed()
    }
    /// Eq. 22: -1 while the trial has failed, else 0.
    fn reward(&self) -> f64 {
        if self.failed() { -1.0 } else { 0.0 }
    }
}
