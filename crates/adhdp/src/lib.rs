//! ADHDP and ADHDP(lambda) after the paper *Heuristic Dynamic Programming Strategy with
//! Eligibility Traces*, in the style of Si & Wang's action-dependent HDP: a 4-n-1 action network
//! and a 5-n-1 critic trained online, the critic along an eligibility trace (eq. 19-20).
//!
//! [`LearnerConfig`] holds every choice the paper leaves open as a named option; [`AnyLearner`]
//! is the learner for a run-time hidden size; [`WeightsFile`] persists the networks. Pure Rust:
//! no FMI and no `unsafe`.

#![forbid(unsafe_code)]

mod any;
pub mod choice;
pub mod config;
mod learner;
pub mod net;
mod rng;
pub mod views;
pub mod weights;

pub use any::AnyLearner;
pub use choice::Choice;
pub use config::{
    ActorRule, CriticAction, CriticRule, Exploration, FailureValue, ForwardView, InputScale, LearnerConfig, MAX_HIDDEN,
    Schedule, StopRule, StuckRule, TraceCycles, TraceKind,
};
pub use learner::{Counters, Learner, Probe, StepReport};
pub use net::Activation;
pub use rng::LearnerRng;
pub use weights::{WeightsError, WeightsFile};
