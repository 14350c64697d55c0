//! The learner's random stream: ChaCha8 on stream 1, so that a learner and a plant given the same
//! seed draw unrelated numbers (the plant uses stream 0).

use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use serde::{Deserialize, Serialize};

const LEARNER_STREAM: u64 = 1;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnerRng(ChaCha8Rng);

impl LearnerRng {
    pub fn from_seed(seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(LEARNER_STREAM);
        Self(rng)
    }

    /// Uniform in [-1, 1) from the top 53 bits of one output.
    pub fn symmetric_unit(&mut self) -> f64 {
        simkit::random::symmetric_unit(&mut self.0)
    }

    /// Uniform with mean 0 and variance 1: sqrt(3) times [`Self::symmetric_unit`].
    pub fn unit_variance(&mut self) -> f64 {
        3f64.sqrt() * self.symmetric_unit()
    }
}
