//! [`AnyLearner`]: a [`Learner`] whose hidden size is chosen at run time, 1 to [`MAX_HIDDEN`].

use serde::{Deserialize, Serialize};

use crate::config::{LearnerConfig, MAX_HIDDEN};
use crate::learner::{Counters, Learner, Probe, StepReport};
use crate::weights::{WeightsError, WeightsFile};

macro_rules! sizes {
    ($($n:literal => $variant:ident),* $(,)?) => {
        /// A learner of any supported hidden size.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub enum AnyLearner {
            $($variant(Learner<$n>)),*
        }

        macro_rules! dispatch {
            ($self:expr, $l:ident => $body:expr) => {
                match $self { $(AnyLearner::$variant($l) => $body),* }
            };
        }

        impl AnyLearner {
            /// A learner with fresh weights; the config is validated first.
            pub fn new(cfg: LearnerConfig) -> Result<Self, String> {
                cfg.validate()?;
                match cfg.n_hidden {
                    $($n => Ok(Self::$variant(Learner::new(cfg))),)*
                    n => Err(format!("n_hidden = {n} must be in [1, {MAX_HIDDEN}]")),
                }
            }
        }
    };
}

sizes!(1 => H1, 2 => H2, 3 => H3, 4 => H4, 5 => H5, 6 => H6, 7 => H7, 8 => H8,
       9 => H9, 10 => H10, 11 => H11, 12 => H12, 13 => H13, 14 => H14, 15 => H15, 16 => H16);

impl AnyLearner {
    pub fn step(&mut self, x: &[f64; 4], r: f64) -> StepReport {
        dispatch!(self, l => l.step(x, r))
    }
    pub fn act(&self, x: &[f64; 4]) -> (f64, f64) {
        dispatch!(self, l => l.act(x))
    }
    pub fn probe(&self, x: &[f64; 4]) -> Probe {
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
    /// The weights as a weights file.
    pub fn weights(&self) -> WeightsFile {
        dispatch!(self, l => WeightsFile::from_nets(l.config(), l.actor(), l.critic(), l.trial() - 1))
    }
    /// Loads weights; a file for another network shape or input scaling is refused and nothing
    /// changes.
    pub fn load_weights(&mut self, file: &WeightsFile) -> Result<(), WeightsError> {
        dispatch!(self, l => {
            let (actor, critic) = file.to_nets(l.config())?;
            l.set_weights(actor, critic);
            Ok(())
        })
    }
    /// A consistency check after deserialization: the variant must match `n_hidden`.
    pub fn check(&self) -> Result<(), String> {
        let n = self.hidden_size();
        if n != self.config().n_hidden {
            return Err(format!("a learner of {n} hidden neurons has n_hidden = {}", self.config().n_hidden));
        }
        self.config().validate()
    }
    fn hidden_size(&self) -> usize {
        macro_rules! size_of {
            ($($variant:ident = $n:literal),*) => { match self { $(Self::$variant(_) => $n),* } };
        }
        size_of!(
            H1 = 1,
            H2 = 2,
            H3 = 3,
            H4 = 4,
            H5 = 5,
            H6 = 6,
            H7 = 7,
            H8 = 8,
            H9 = 9,
            H10 = 10,
            H11 = 11,
            H12 = 12,
            H13 = 13,
            H14 = 14,
            H15 = 15,
            H16 = 16
        )
    }
}
