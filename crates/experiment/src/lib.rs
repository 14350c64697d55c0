//! The paper's experiment, played in-process on the same crates the FMUs use: a run is a sequence
//! of trials of one learner on one plant, both seeded with the run's seed, coupled exactly as a
//! Gauss-Seidel FMI master couples the two FMUs at h = 0.01 s:
//!
//! ```text
//! at each communication point t:
//!     x(t), r(t)  <- plant outputs
//!     u(t), tau   <- learner.step(x(t), r(t))     (controller doStep)
//!     plant.step(tau, h)                          (plant doStep; a reset step after a failure)
//! ```
//!
//! A run succeeds when a trial lasts `success_steps` steps, and fails after `max_trials` failed
//! trials.

use cartpole::{CartPole, CartPoleConfig};
use learners::{AnyLearner, LearnerConfig, WeightsFile};
use pendubot::{Plant, PlantConfig, TrialPlant};
use serde::{Deserialize, Serialize};

pub mod stats;

/// The paper's protocol.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Protocol {
    /// A run ends unsuccessfully after this many failed trials.
    pub max_trials: u32,
    /// A run succeeds when one trial lasts this many steps.
    pub success_steps: u64,
    /// Communication step (s).
    pub step_size: f64,
}

impl Default for Protocol {
    fn default() -> Self {
        Self { max_trials: 300, success_steps: 6000, step_size: 0.01 }
    }
}

/// The system under control.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum System {
    /// The pendubot of the paper (`plant`).
    #[default]
    Pendubot,
    /// Si & Wang's cart-pole (`cartpole`), the learner's validation case.
    Cartpole,
}

/// Everything a run depends on besides its seed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExperimentConfig {
    pub system: System,
    /// The pendubot, when `system` is `pendubot`.
    pub plant: PlantConfig,
    /// The cart-pole, when `system` is `cartpole`.
    pub cartpole: CartPoleConfig,
    pub learner: LearnerConfig,
    pub protocol: Protocol,
    /// A weights file loaded into every run's learner before its first step, as
    /// ADHDPController.fmu loads its `weights_file`; empty: fresh weights. A run only reads it.
    pub weights_file: String,
}

/// A plant as a run sees it: a state for the learner, a reward, trial bookkeeping, a step.
pub trait Environment {
    /// The state as the learner receives it (with sensor noise where the plant has it); called
    /// once per step.
    fn observe(&mut self) -> [f64; 4];
    fn reward(&self) -> f64;
    fn failed(&self) -> bool;
    fn trial_steps(&self) -> u64;
    /// One step with the learner's torque or force; after a failure, the next trial's start.
    fn advance(&mut self, action: f64, h: f64) -> Result<(), String>;
    /// A copy, for what-if roll-outs (diagnosis).
    fn boxed_clone(&self) -> Box<dyn Environment>;
}

impl<P: TrialPlant + 'static> Environment for P {
    fn observe(&mut self) -> [f64; 4] {
        let x = TrialPlant::observe(self);
        [x[0], x[1], x[2], x[3]]
    }
    fn reward(&self) -> f64 {
        TrialPlant::reward(self)
    }
    fn failed(&self) -> bool {
        TrialPlant::failed(self)
    }
    fn trial_steps(&self) -> u64 {
        TrialPlant::trial_steps(self)
    }
    fn advance(&mut self, action: f64, h: f64) -> Result<(), String> {
        self.step(action, h).map(|_| ())
    }
    fn boxed_clone(&self) -> Box<dyn Environment> {
        Box::new(self.clone())
    }
}

/// The outcome of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub seed: u64,
    pub success: bool,
    /// Trials played: the number of the successful trial, or `max_trials`.
    pub trials: u32,
    /// Length of every trial in steps; the last one of a successful run is `success_steps`.
    pub trial_lengths: Vec<u64>,
    pub steps: u64,
    pub divergences: u32,
    pub reinitializations: u32,
}

impl ExperimentConfig {
    /// Checks the plant, the learner and the protocol.
    pub fn validate(&self) -> Result<(), String> {
        match self.system {
            System::Pendubot => self.plant.validate()?,
            System::Cartpole => self.cartpole.validate()?,
        }
        self.learner.validate()?;
        let p = &self.protocol;
        if p.max_trials == 0 || p.success_steps == 0 {
            return Err("max_trials and success_steps must be >= 1".into());
        }
        if !(p.step_size.is_finite() && p.step_size > 0.0) {
            return Err(format!("step_size = {} must be finite and > 0", p.step_size));
        }
        Ok(())
    }

    /// The plant and the learner of the run with `seed`: both take the run's seed (they draw from
    /// different ChaCha streams), and the plant restarts trials itself.
    pub fn instantiate(&self, seed: u64) -> Result<(Box<dyn Environment>, AnyLearner), String> {
        self.validate()?;
        let env: Box<dyn Environment> = match self.system {
            System::Pendubot => {
                Box::new(Plant::new(PlantConfig { seed, reset_on_failure: true, ..self.plant.clone() }))
            }
            System::Cartpole => Box::new(CartPole::new(CartPoleConfig { seed, ..self.cartpole })),
        };
        let mut learner = AnyLearner::new(LearnerConfig { seed, ..self.learner.clone() })?;
        if !self.weights_file.is_empty() {
            let file = WeightsFile::load(std::path::Path::new(&self.weights_file)).map_err(|e| e.to_string())?;
            learner.load_weights(&file).map_err(|e| format!("{}: {e}", self.weights_file))?;
        }
        Ok((env, learner))
    }
}

/// Plays one run.
pub fn run(cfg: &ExperimentConfig, seed: u64) -> Result<RunResult, String> {
    let (mut env, mut learner) = cfg.instantiate(seed)?;
    let p = cfg.protocol;
    let mut lengths = Vec::new();
    let mut steps = 0u64;
    let success = loop {
        let x = env.observe();
        let report = learner.step(&x, env.reward());
        if env.failed() {
            lengths.push(env.trial_steps());
            if lengths.len() as u32 >= p.max_trials {
                break false;
            }
        }
        env.advance(report.tau, p.step_size)?;
        steps += 1;
        if env.trial_steps() >= p.success_steps {
            lengths.push(env.trial_steps());
            break true;
        }
    };
    let counters = learner.counters();
    Ok(RunResult {
        seed,
        success,
        trials: lengths.len() as u32,
        trial_lengths: lengths,
        steps,
        divergences: counters.divergences,
        reinitializations: counters.reinitializations,
    })
}

fn published_entries(system: System) -> serde_json::Map<String, serde_json::Value> {
    let doc: serde_json::Value =
        serde_json::from_str(include_str!("../published.json")).expect("published.json parses");
    let system = match system {
        System::Pendubot => "pendubot",
        System::Cartpole => "cartpole",
    };
    doc.get(system).and_then(|v| v.as_object()).cloned().unwrap_or_default()
}

fn text(entry: &serde_json::Value, key: &str) -> String {
    entry.get(key).and_then(|v| v.as_str()).unwrap_or_default().to_owned()
}

/// The published success rate and trials to success a result is set beside, as text, if there
/// are any: the paper's Table I on the pendubot, Si & Wang's noise-free result on the cart-pole
/// (`published.json`, read by the Python harness too).
pub fn published(system: System, name: &str) -> Option<(String, String)> {
    let entry = published_entries(system).remove(name)?;
    Some((text(&entry, "success"), text(&entry, "trials_text")))
}

/// Every published row of a system: (name, source, success, trials), in the file's order.
pub fn published_rows(system: System) -> Vec<(String, String, String, String)> {
    published_entries(system)
        .into_iter()
        .map(|(name, e)| (name, text(&e, "source"), text(&e, "success"), text(&e, "trials_text")))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_reproducible_and_end_by_the_protocol() {
        let cfg = ExperimentConfig {
            protocol: Protocol { max_trials: 5, success_steps: 400, ..Protocol::default() },
            ..Default::default()
        };
        let a = run(&cfg, 3).unwrap();
        assert_eq!(a, run(&cfg, 3).unwrap());
        assert_eq!(a.trials as usize, a.trial_lengths.len());
        if a.success {
            assert_eq!(*a.trial_lengths.last().unwrap(), 400);
        } else {
            assert_eq!(a.trials, 5);
        }
        assert!(a.trial_lengths[..a.trial_lengths.len() - 1].iter().all(|&n| n < 400));
        // Steps: every trial's integration steps plus one reset step per failed trial.
        let failed = if a.success { a.trials - 1 } else { a.trials };
        let expected: u64 = a.trial_lengths.iter().sum::<u64>() + failed as u64 - u64::from(!a.success);
        assert_eq!(a.steps, expected);
    }

    /// FNV-1a over the bits of every step's critic value, torque and observed state.
    fn fingerprint(cfg: &ExperimentConfig, seed: u64, steps: usize) -> u64 {
        let (mut env, mut learner) = cfg.instantiate(seed).unwrap();
        let mut hash = 0xcbf2_9ce4_8422_2325u64;
        for _ in 0..steps {
            let x = env.observe();
            let rep = learner.step(&x, env.reward());
            for v in [rep.j, rep.tau, x[0], x[1], x[2], x[3]] {
                hash = (hash ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
            }
            env.advance(rep.tau, cfg.protocol.step_size).unwrap();
        }
        hash
    }

    #[test]
    fn seeded_runs_have_the_same_bits_on_every_platform() {
        // The learner's exponential is its own and the plants' sines and cosines are libm's, pure
        // Rust from IEEE operations: no platform library is in a run, so these values hold on
        // every platform. A change of arithmetic anywhere in a run changes them; it also changes
        // every seeded result documented, which must then be measured again.
        let pendubot = ExperimentConfig::default();
        let plain =
            ExperimentConfig { learner: LearnerConfig { lambda: 0.0, ..LearnerConfig::default() }, ..pendubot.clone() };
        let tanh = ExperimentConfig {
            learner: LearnerConfig { activation: learners::Activation::Tanh, ..LearnerConfig::default() },
            ..pendubot.clone()
        };
        let cartpole = ExperimentConfig { system: System::Cartpole, ..pendubot.clone() };
        let got = [
            fingerprint(&pendubot, 1, 3000),
            fingerprint(&plain, 2, 3000),
            fingerprint(&tanh, 3, 3000),
            fingerprint(&cartpole, 4, 3000),
        ];
        assert_eq!(
            got,
            [0xe06f_ad01_8111_f120, 0xa019_11a3_d2c5_af63, 0x18b8_c28f_ccd5_552f, 0x992a_195e_ddb8_3e7f],
            "{got:#x?}"
        );
    }

    #[test]
    fn published_figures_are_read_from_the_one_file() {
        assert_eq!(published(System::Pendubot, "ADHDP(λ)"), Some(("89 %".into(), "100.3".into())));
        assert_eq!(published(System::Cartpole, "ADHDP(λ)"), None);
    }
}
