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

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform on [-sqrt 3, sqrt 3): mean 0, variance 1, and every draw inside the interval.
    #[test]
    fn unit_variance_draws_have_unit_variance() {
        let mut rng = LearnerRng::from_seed(7);
        let n = 200_000;
        let draws: Vec<f64> = (0..n).map(|_| rng.unit_variance()).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let variance = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!(mean.abs() < 0.01 && (variance - 1.0).abs() < 0.01, "mean {mean}, variance {variance}");
        assert!(draws.iter().all(|d| d.abs() < 3f64.sqrt()), "a draw outside [-sqrt 3, sqrt 3)");
        let mut again = LearnerRng::from_seed(7);
        assert_eq!(again.unit_variance(), 3f64.sqrt() * LearnerRng::from_seed(7).symmetric_unit());
    }
}
