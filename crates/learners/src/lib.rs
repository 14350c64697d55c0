//! The learners of the controller: ADHDP and ADHDP(lambda) after the paper *Heuristic Dynamic
//! Programming Strategy with Eligibility Traces*, in the style of Si & Wang's action-dependent HDP
//! (a 4-n-1 action network and a 5-n-1 critic trained online, the critic along an eligibility
//! trace, eq. 19-20); HDP(lambda), the paper's variant whose actor learns through a model network;
//! and `model_lqr`, HDP with a linear model fitted by recursive least squares and a quadratic
//! critic solved to its Riccati fixed point.
//!
//! [`LearnerConfig`] holds every choice the paper leaves open as a named option, `algorithm`
//! among them; [`AnyLearner`] is the learner for a run-time algorithm and hidden size;
//! [`WeightsFile`] persists what it learned. Pure Rust: no FMI and no `unsafe`.

#![forbid(unsafe_code)]

mod agent;
mod any;
pub mod choice;
pub mod config;
mod hdp;
mod learner;
pub mod lqr;
mod model_lqr;
pub mod net;
pub mod options;
mod rng;
pub mod table;
mod training;
pub mod weights;

pub use agent::{Agent, Counters, KeptReason, ModelEvent, Probe, StepReport};
pub use any::AnyLearner;
pub use choice::Choice;
pub use config::{
    ActorRule, Actuation, ActuatorSpec, Algorithm, CriticAction, CriticRule, Exploration, FailureValue, ForwardView,
    InputScale, LearnerConfig, LqrExplore, LqrWeights, MAX_ACTUATORS, MAX_HIDDEN, MAX_STATES, ModelAction, ModelLqr,
    ModelNetwork, ModelTarget, PlantShape, Schedule, StateSpec, StopRule, StuckRule, TraceCycles, TraceKind,
};
pub use hdp::HdpLearner;
pub use learner::AdhdpLearner;
pub use model_lqr::{LinearDesign, ModelLqrLearner};
pub use net::Activation;
pub use options::{Access, Bound, LearnerOption, OPTIONS};
pub use rng::LearnerRng;
pub use weights::{WeightsError, WeightsFile};
