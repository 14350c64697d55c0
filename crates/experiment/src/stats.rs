//! Summary statistics of a set of runs.

use serde::{Deserialize, Serialize};

use crate::RunResult;

/// z for a two-sided 95 % interval.
const Z95: f64 = 1.959963984540054;

/// The Wilson score interval for `successes` out of `n` at 95 %.
pub fn wilson95(successes: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (n, p) = (n as f64, successes as f64 / n as f64);
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Success rate with its interval, and trials to success over the successful runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub runs: u64,
    pub successes: u64,
    pub success_rate: f64,
    pub success_ci95: (f64, f64),
    /// Mean number of trials up to and including the first successful one.
    pub trials_mean: Option<f64>,
    /// Sample standard deviation of the same.
    pub trials_sd: Option<f64>,
    /// The most trials a successful run needed.
    pub trials_max: Option<u32>,
    pub divergences: u64,
    pub reinitializations: u64,
}

pub fn summarize(results: &[RunResult]) -> Summary {
    let runs = results.len() as u64;
    let trials: Vec<f64> = results.iter().filter(|r| r.success).map(|r| r.trials as f64).collect();
    let successes = trials.len() as u64;
    let mean = (!trials.is_empty()).then(|| trials.iter().sum::<f64>() / trials.len() as f64);
    let sd = mean
        .filter(|_| trials.len() > 1)
        .map(|m| (trials.iter().map(|t| (t - m).powi(2)).sum::<f64>() / (trials.len() - 1) as f64).sqrt());
    Summary {
        runs,
        successes,
        success_rate: if runs == 0 { 0.0 } else { successes as f64 / runs as f64 },
        success_ci95: wilson95(successes, runs),
        trials_mean: mean,
        trials_sd: sd,
        trials_max: results.iter().filter(|r| r.success).map(|r| r.trials).max(),
        divergences: results.iter().map(|r| r.divergences as u64).sum(),
        reinitializations: results.iter().map(|r| r.reinitializations as u64).sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_hand_computed_values() {
        // 24 of 100 by hand: centre (p + z^2/2n) / (1 + z^2/n) = 0.24962, half-width 0.08271.
        let (lo, hi) = wilson95(24, 100);
        assert!((lo - 0.16691).abs() < 1e-4 && (hi - 0.33232).abs() < 1e-4, "{lo} {hi}");
        let (lo, hi) = wilson95(0, 20);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.1611).abs() < 5e-4);
        assert!((wilson95(10, 10).1 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn summary_of_runs() {
        let run = |success, trials| RunResult {
            seed: 0,
            success,
            trials,
            trial_lengths: vec![],
            steps: 0,
            divergences: 1,
            reinitializations: 0,
        };
        let s = summarize(&[run(true, 10), run(true, 20), run(false, 300)]);
        assert_eq!((s.successes, s.runs), (2, 3));
        assert_eq!(s.trials_mean, Some(15.0));
        assert!((s.trials_sd.unwrap() - 7.0710678).abs() < 1e-6);
        assert_eq!(s.divergences, 3);
    }
}
