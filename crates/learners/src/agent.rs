//! What every learner reports and offers, whatever its algorithm.

use serde::{Deserialize, Serialize};

use crate::config::LearnerConfig;
use crate::lqr::DesignError;
use crate::weights::{WeightsError, WeightsFile};

/// What one step did and produced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// The continuous action before the sign: the action network's output after training, in
    /// (-1, 1) (adhdp, hdp), or -Kx / tau_max (model_lqr).
    pub u: f64,
    /// Bang-bang torque: +tau_max if u (plus exploration) > 0, else -tau_max.
    pub tau: f64,
    /// The critic's value J(t) after training (model_lqr: -x'Xx of its Riccati solution X).
    pub j: f64,
    /// Critic error after the last critic cycle (0 when the critic was not trained).
    pub e_c: f64,
    /// Actor error after the last actor cycle (0 when the actor was not trained).
    pub e_a: f64,
    /// The model's error on this step's transition, before it learned from it: the norm of the
    /// predicted minus the observed state, in the networks' input scaling (0 without a model).
    pub e_m: f64,
    pub critic_cycles: u32,
    pub actor_cycles: u32,
    /// This step was a failure: it ended a trial.
    pub failure: bool,
    /// The stuck rule re-initialised the weights at this failure.
    pub reinitialized: bool,
    /// Training produced non-finite values; the weights of the start of the step were restored.
    pub diverged: bool,
    /// The actor is settled (`settle_steps`): it did not train at this step.
    pub settled: bool,
    /// What `model_lqr` did with its model at this step.
    pub model_event: ModelEvent,
}

impl StepReport {
    /// The report of a step that received reward `r`, before the step: a negative reward is a
    /// failure.
    pub(crate) fn of_reward(r: f64) -> Self {
        Self { failure: r < 0.0, ..Self::default() }
    }
}

/// A gain update of `model_lqr`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum ModelEvent {
    /// No update was due.
    #[default]
    None,
    /// A model was fitted and its LQR designed; the new gain is in use.
    Designed { transitions: u64, closed_loop_radius: f64 },
    /// An update was due but failed; the last good gain (or the exploration rule) stays in use.
    Kept(KeptReason),
}

/// Why `model_lqr` kept its last good gain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum KeptReason {
    /// The transitions do not determine a model: their regressor matrix is singular, or nearly
    /// (its reciprocal condition number after scaling is `rcond`).
    SingularRegressor { rcond: f64 },
    /// The fitted model has no usable LQR.
    Design(DesignError),
}

impl std::fmt::Display for KeptReason {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Self::SingularRegressor { rcond } => write!(
                f,
                "the transitions do not determine a model: their regressor is singular (reciprocal condition \
                 {rcond:.1e} after scaling); more varied states and torques are needed"
            ),
            Self::Design(e) => e.fmt(f),
        }
    }
}

/// What the learner says at a state, without training: for diagnosis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    /// The continuous action u(x).
    pub u: f64,
    /// The critic's value for u: J(x, u) (adhdp), J(model(x, u)) (hdp), -x'Xx of the model's next
    /// state (model_lqr).
    pub j: f64,
    /// dJ/du there: the direction a gradient actor moves u.
    pub d_j_d_u: f64,
    /// The value of +tau_max and of -tau_max: the comparison a greedy actor follows.
    pub j_plus: f64,
    pub j_minus: f64,
}

/// Counters over a learner's life.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    pub steps: u64,
    pub reinitializations: u32,
    pub divergences: u32,
    /// Gains designed by `model_lqr`.
    pub designs: u32,
    /// Gain updates of `model_lqr` that failed, keeping the last good gain.
    pub kept_gains: u32,
}

/// One learner of any algorithm: what [`crate::AnyLearner`] dispatches to.
pub trait Agent {
    /// One time step with state `x` (the pendubot's: rad, rad/s; [`LearnerConfig::states`]
    /// entries) and reward `r` (0, or -1 at a failure).
    fn step(&mut self, x: &[f64], r: f64) -> StepReport;
    /// The continuous action and the torque for a state, without any learning or bookkeeping
    /// (the first actuator's).
    fn act(&self, x: &[f64]) -> (f64, f64);
    fn probe(&self, x: &[f64]) -> Probe;
    fn config(&self) -> &LearnerConfig;
    /// 1 for the first trial.
    fn trial(&self) -> u32;
    /// Non-failure steps in the current trial.
    fn trial_steps(&self) -> u64;
    fn counters(&self) -> Counters;
    /// (l_c, l_a) for the next step; (0, 0) where the algorithm has none.
    fn learning_rates(&self) -> (f64, f64);
    /// Switches training on or off; what was learned is kept either way.
    fn set_learning(&mut self, on: bool);
    /// The learned state as a weights file.
    fn weights(&self) -> WeightsFile;
    /// Loads a weights file; one of another algorithm, shape or scaling is refused and nothing
    /// changes.
    fn load_weights(&mut self, file: &WeightsFile) -> Result<(), WeightsError>;
    /// The gain K in use (tau = -Kx, one row per actuator), for `model_lqr`.
    fn gain(&self) -> Option<&nalgebra::DMatrix<f64>> {
        None
    }
    /// The actions u and the actuators' values of the last step, one per actuator, where the
    /// learner drives more than one (the report holds the first's).
    fn last_actions(&self) -> Option<(&[f64], &[f64])> {
        None
    }
}
