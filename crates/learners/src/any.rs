//! [`AnyLearner`]: the learner of a run-time algorithm and, for the network learners, hidden size
//! (1 to [`MAX_HIDDEN`]).

use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Counters, Probe, StepReport};
use crate::config::{Algorithm, LearnerConfig, MAX_HIDDEN};
use crate::hdp::HdpLearner;
use crate::learner::AdhdpLearner;
use crate::model_lqr::ModelLqrLearner;
use crate::weights::{WeightsError, WeightsFile};

macro_rules! sizes {
    ($($n:literal => $adhdp:ident $hdp:ident),* $(,)?) => {
        /// A learner of any algorithm and any supported hidden size. An instance holds one, and
        /// steps it on the per-step path: its variants stay inline (unboxed), whatever their sizes.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub enum AnyLearner {
            $($adhdp(AdhdpLearner<$n>),)*
            $($hdp(HdpLearner<$n>),)*
            ModelLqr(ModelLqrLearner),
        }

        macro_rules! dispatch {
            ($self:expr, $l:ident => $body:expr) => {
                match $self {
                    $(AnyLearner::$adhdp($l) => $body,)*
                    $(AnyLearner::$hdp($l) => $body,)*
                    AnyLearner::ModelLqr($l) => $body,
                }
            };
        }

        impl AnyLearner {
            /// A learner with fresh weights (no data); the config is validated first.
            pub fn new(cfg: LearnerConfig) -> Result<Self, String> {
                cfg.validate()?;
                match (cfg.algorithm, cfg.n_hidden) {
                    (Algorithm::ModelLqr, _) => Ok(Self::ModelLqr(ModelLqrLearner::new(cfg))),
                    $((Algorithm::Adhdp, $n) => Ok(Self::$adhdp(AdhdpLearner::new(cfg))),)*
                    $((Algorithm::Hdp, $n) => Ok(Self::$hdp(HdpLearner::new(cfg))),)*
                    (_, n) => Err(format!("n_hidden = {n} must be in [1, {MAX_HIDDEN}]")),
                }
            }

            /// The variant's algorithm and, for the network learners, hidden size.
            fn shape(&self) -> (Algorithm, Option<usize>) {
                match self {
                    $(Self::$adhdp(_) => (Algorithm::Adhdp, Some($n)),)*
                    $(Self::$hdp(_) => (Algorithm::Hdp, Some($n)),)*
                    Self::ModelLqr(_) => (Algorithm::ModelLqr, None),
                }
            }
        }
    };
}

sizes!(1 => Adhdp1 Hdp1, 2 => Adhdp2 Hdp2, 3 => Adhdp3 Hdp3, 4 => Adhdp4 Hdp4, 5 => Adhdp5 Hdp5,
       6 => Adhdp6 Hdp6, 7 => Adhdp7 Hdp7, 8 => Adhdp8 Hdp8, 9 => Adhdp9 Hdp9, 10 => Adhdp10 Hdp10,
       11 => Adhdp11 Hdp11, 12 => Adhdp12 Hdp12, 13 => Adhdp13 Hdp13, 14 => Adhdp14 Hdp14,
       15 => Adhdp15 Hdp15, 16 => Adhdp16 Hdp16);

impl AnyLearner {
    /// One time step with state `x` ([`LearnerConfig::states`] entries; the pendubot's in rad,
    /// rad/s) and reward `r` (0, or -1 at a failure).
    pub fn step(&mut self, x: &[f64], r: f64) -> StepReport {
        dispatch!(self, l => l.step(x, r))
    }
    /// The continuous action and the torque for a state, without learning.
    pub fn act(&self, x: &[f64]) -> (f64, f64) {
        dispatch!(self, l => l.act(x))
    }
    pub fn probe(&self, x: &[f64]) -> Probe {
        dispatch!(self, l => l.probe(x))
    }
    pub fn config(&self) -> &LearnerConfig {
        dispatch!(self, l => l.config())
    }
    pub fn trial(&self) -> u32 {
        dispatch!(self, l => l.trial())
    }
    pub fn trial_steps(&self) -> u64 {
        dispatch!(self, l => l.trial_steps())
    }
    pub fn counters(&self) -> Counters {
        dispatch!(self, l => l.counters())
    }
    pub fn learning_rates(&self) -> (f64, f64) {
        dispatch!(self, l => l.learning_rates())
    }
    pub fn set_learning(&mut self, on: bool) {
        dispatch!(self, l => l.set_learning(on))
    }
    /// The gain K of `model_lqr` (tau = -Kx, one row per actuator), once it has one.
    pub fn gain(&self) -> Option<&nalgebra::DMatrix<f64>> {
        dispatch!(self, l => l.gain())
    }
    /// The actions and actuators' values of the last step, one per actuator (model_lqr).
    pub fn last_actions(&self) -> Option<(&[f64], &[f64])> {
        dispatch!(self, l => l.last_actions())
    }
    /// What was learned, as a weights file.
    pub fn weights(&self) -> WeightsFile {
        dispatch!(self, l => l.weights())
    }
    /// Loads a weights file; one of another algorithm, network shape, input scaling or cost is
    /// refused and nothing changes.
    pub fn load_weights(&mut self, file: &WeightsFile) -> Result<(), WeightsError> {
        dispatch!(self, l => l.load_weights(file))
    }
    /// A consistency check after deserialization: the variant must match the configuration.
    pub fn check(&self) -> Result<(), String> {
        let cfg = self.config();
        let (algorithm, hidden) = self.shape();
        if algorithm != cfg.algorithm {
            return Err(format!("a learner of algorithm {algorithm:?} has algorithm = {:?}", cfg.algorithm));
        }
        if let Some(n) = hidden.filter(|&n| n != cfg.n_hidden) {
            return Err(format!("a learner of {n} hidden neurons has n_hidden = {}", cfg.n_hidden));
        }
        cfg.validate()
    }
}
