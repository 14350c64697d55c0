//! Recordings for `scripts/diagnose`: every step of one run, the oracle's true advantage of
//! +tau_max over -tau_max at sampled states, and (on the pendubot) the actor's sign on slices of
//! the state space at the end of the run. The run is exactly `experiment::run`'s (same seeds, same
//! coupling), on either system.

use experiment::{Environment, ExperimentConfig};
use learners::AnyLearner;
use serde::Serialize;

/// Every step of a run, column by column.
#[derive(Default, Serialize)]
pub struct Steps {
    pub trial: Vec<u32>,
    pub x: Vec<[f64; 4]>,
    pub r: Vec<f64>,
    /// The learner's outputs after its training at this step.
    pub u: Vec<f64>,
    pub tau: Vec<f64>,
    pub j: Vec<f64>,
    /// The networks before training at this step (the policy that chose the previous action).
    pub j_before: Vec<f64>,
    pub d_j_d_u: Vec<f64>,
    pub j_plus: Vec<f64>,
    pub j_minus: Vec<f64>,
    /// The model's prediction error on the transition that ended at this step (hdp, model_lqr).
    pub e_m: Vec<f64>,
}

/// At a sampled state: how long the plant survives after +tau_max (then the frozen current
/// policy), and after -tau_max, against what the critic says.
#[derive(Serialize)]
pub struct OracleSample {
    pub trial: u32,
    pub step_in_trial: u64,
    pub x: [f64; 4],
    pub survive_plus: u64,
    pub survive_minus: u64,
    /// J(x, u) before training: the actor's error e_a = J - U_c, so the actor moves u along
    /// -(J - U_c) dJ/du.
    pub j: f64,
    pub d_j_d_u: f64,
    pub j_plus: f64,
    pub j_minus: f64,
    /// The actor's own choice there (sign of u).
    pub u: f64,
}

/// The final actor's u on a grid over two state components, the others 0.
#[derive(Serialize)]
pub struct Slice {
    pub axes: [usize; 2],
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    /// u[i][k] at (a[k], b[i]).
    pub u: Vec<Vec<f64>>,
}

#[derive(Serialize)]
pub struct Recording {
    pub seed: u64,
    pub config: ExperimentConfig,
    pub success: bool,
    pub trial_lengths: Vec<u64>,
    pub steps: Steps,
    pub oracle: Vec<OracleSample>,
    pub slices: Vec<Slice>,
}

/// Steps survived from `env` after `first` action, then `learner`'s frozen policy, up to `horizon`.
fn survival(env: &dyn Environment, learner: &AnyLearner, first: f64, h: f64, horizon: u64) -> u64 {
    let mut p = env.boxed_clone();
    let mut action = first;
    for n in 0..horizon {
        if p.advance(action, h).is_err() || p.failed() {
            return n;
        }
        action = learner.act(&p.observe()).1;
    }
    horizon
}

/// Plays the run of `seed`, recording it; the oracle runs every `oracle_every` steps (0: never).
pub fn record(cfg: &ExperimentConfig, seed: u64, oracle_every: u64, horizon: u64) -> Result<Recording, String> {
    let (mut plant, mut learner) = cfg.instantiate(seed)?;
    let mut frozen = learner.clone();
    let (p, h) = (cfg.protocol, cfg.protocol.step_size);
    let tau_max = cfg.learner.tau_max;
    let mut steps = Steps::default();
    let mut oracle = Vec::new();
    let mut lengths = Vec::new();
    let mut k = 0u64;
    let success = loop {
        // Before the observation: a copy for the oracle that has not drawn this step's sensor noise.
        let before = plant.boxed_clone();
        let x = plant.observe();
        let r = plant.reward();
        let probe = learner.probe(&x);
        if oracle_every > 0 && k.is_multiple_of(oracle_every) && !plant.failed() {
            frozen.clone_from(&learner);
            frozen.set_learning(false);
            oracle.push(OracleSample {
                trial: learner.trial(),
                step_in_trial: plant.trial_steps(),
                x,
                survive_plus: survival(&*before, &frozen, tau_max, h, horizon),
                survive_minus: survival(&*before, &frozen, -tau_max, h, horizon),
                j: probe.j,
                d_j_d_u: probe.d_j_d_u,
                j_plus: probe.j_plus,
                j_minus: probe.j_minus,
                u: probe.u,
            });
        }
        let rep = learner.step(&x, r);
        steps.trial.push(learner.trial() - u32::from(rep.failure));
        steps.x.push(x);
        steps.r.push(r);
        steps.u.push(rep.u);
        steps.tau.push(rep.tau);
        steps.j.push(rep.j);
        steps.j_before.push(probe.j);
        steps.d_j_d_u.push(probe.d_j_d_u);
        steps.j_plus.push(probe.j_plus);
        steps.j_minus.push(probe.j_minus);
        steps.e_m.push(rep.e_m);
        if plant.failed() {
            lengths.push(plant.trial_steps());
            if lengths.len() as u32 >= p.max_trials {
                break false;
            }
        }
        plant.advance(rep.tau, h)?;
        k += 1;
        if plant.trial_steps() >= p.success_steps {
            lengths.push(plant.trial_steps());
            break true;
        }
    };
    if cfg.system != experiment::System::Pendubot {
        return Ok(Recording {
            seed,
            config: cfg.clone(),
            success,
            trial_lengths: lengths,
            steps,
            oracle,
            slices: vec![],
        });
    }
    let bounds = [
        cfg.plant.failure.q1_max,
        4.0 * std::f64::consts::PI / 3.0,
        cfg.plant.failure.q2_max,
        4.0 * std::f64::consts::PI / 3.0,
    ];
    let grid = |i: usize| -> Vec<f64> { (0..61).map(|n| bounds[i] * (n as f64 / 30.0 - 1.0)).collect() };
    let slices = [[0, 2], [1, 3], [0, 1], [2, 3]]
        .into_iter()
        .map(|axes| {
            let (a, b) = (grid(axes[0]), grid(axes[1]));
            let u = b
                .iter()
                .map(|&vb| {
                    a.iter()
                        .map(|&va| {
                            let mut x = [0.0; 4];
                            x[axes[0]] = va;
                            x[axes[1]] = vb;
                            learner.act(&x).0
                        })
                        .collect()
                })
                .collect();
            Slice { axes, a, b, u }
        })
        .collect();
    Ok(Recording { seed, config: cfg.clone(), success, trial_lengths: lengths, steps, oracle, slices })
}
