//! Speed of the learner and of whole runs, measured here and now; prints figures and asserts
//! nothing about time.

use std::hint::black_box;
use std::time::Instant;

use experiment::ExperimentConfig;
use learners::net::{Activation, Actor, Critic};
use learners::{Algorithm, AnyLearner, LearnerConfig, LearnerRng};
use nalgebra::Vector4;
use pendubot::{Plant, PlantConfig, TrialPlant};
use serde::Serialize;

#[derive(Serialize)]
pub struct LearnerSpeed {
    pub algorithm: String,
    pub steps: u64,
    /// Critic plus actor cycles per time step, on average.
    pub cycles_per_step: f64,
    pub learner_us_per_step: f64,
    pub plant_us_per_step: f64,
    /// Learner time over all internal cycles (forward passes and bookkeeping included); NaN (null
    /// in JSON) for a learner without network cycles.
    pub ns_per_cycle_in_loop: f64,
    pub runs_per_second: f64,
    pub rss_kib_start: u64,
    pub rss_kib_end: u64,
}

/// The Table I workload (defaults, the given seeds, one core): every run played as
/// `experiment::run` plays it, then its plant replayed alone with the same torques.
#[derive(Serialize)]
pub struct Workload {
    pub algorithm: String,
    pub runs: u64,
    pub steps: u64,
    pub cycles_per_step: f64,
    pub learner_us_per_step: f64,
    pub plant_us_per_step: f64,
    /// Learner and plant: one native coupled step.
    pub step_us: f64,
    pub wall_s: f64,
}

#[derive(Serialize)]
pub struct Report {
    pub critic_cycle_ns: f64,
    pub actor_cycle_ns: f64,
    pub algorithms: Vec<LearnerSpeed>,
    pub table_i_workload: Vec<Workload>,
}

fn workload(name: &str, learner: LearnerConfig, runs: u64) -> Workload {
    let cfg = ExperimentConfig { learner, ..ExperimentConfig::default() };
    let p = cfg.protocol;
    let (mut steps, mut cycles, mut total, mut plant_only) = (0u64, 0u64, 0.0, 0.0);
    let mut torques = Vec::new();
    for seed in 0..runs {
        let (mut env, mut learner) = cfg.instantiate(seed).expect("defaults are valid");
        torques.clear();
        let mut failures = 0u32;
        let t = Instant::now();
        loop {
            let x = env.observe();
            let rep = learner.step(&x, env.reward());
            cycles += (rep.critic_cycles + rep.actor_cycles) as u64;
            if env.failed() {
                failures += 1;
                if failures >= p.max_trials {
                    break;
                }
            }
            torques.push(rep.tau);
            env.advance(rep.tau, p.step_size).expect("finite");
            if env.trial_steps() >= p.success_steps {
                break;
            }
        }
        total += t.elapsed().as_secs_f64();
        steps += torques.len() as u64;
        let (mut replay, _) = cfg.instantiate(seed).expect("defaults are valid");
        let t = Instant::now();
        for &tau in &torques {
            black_box(replay.observe());
            replay.advance(tau, p.step_size).expect("finite");
        }
        plant_only += t.elapsed().as_secs_f64();
    }
    let per_step = |s: f64| s / steps.max(1) as f64 * 1e6;
    Workload {
        algorithm: name.into(),
        runs,
        steps,
        cycles_per_step: cycles as f64 / steps.max(1) as f64,
        learner_us_per_step: per_step((total - plant_only).max(0.0)),
        plant_us_per_step: per_step(plant_only),
        step_us: per_step(total),
        wall_s: total,
    }
}

fn rss_kib() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1).and_then(|p| p.parse::<u64>().ok()))
        .map_or(0, |pages| pages * 4)
}

/// One critic cycle and one actor cycle, isolated, in ns.
fn cycles(n: u64) -> (f64, f64) {
    let mut rng = LearnerRng::from_seed(1);
    let mut critic = Critic::<6>::random(&mut rng, 1.0, false);
    let mut actor = Actor::<6>::random(&mut rng, 1.0, false);
    let act = Activation::BipolarSigmoid;
    let x = Vector4::new(0.1, -0.2, 0.05, 0.3);
    let t = Instant::now();
    for i in 0..n {
        let pass = critic.forward(act, black_box(&x), 0.3);
        let g = critic.gradient(&pass);
        let k = -1e-9 * (pass.j + (i & 1) as f64);
        critic.add_scaled(k, &g, false);
        critic.renormalize(1.5);
    }
    let critic_ns = t.elapsed().as_nanos() as f64 / n as f64;
    let t = Instant::now();
    for _ in 0..n {
        let pa = actor.forward(act, black_box(&x));
        let pc = critic.forward(act, &x, pa.u);
        let d = critic.d_j_d_u(&pc);
        let g = actor.gradient(&pa, &x);
        actor.add_scaled(-1e-9 * pc.j * d, &g, false);
    }
    let actor_ns = t.elapsed().as_nanos() as f64 / n as f64;
    black_box((&critic, &actor));
    (critic_ns, actor_ns)
}

fn learner_speed(name: &str, cfg: LearnerConfig, steps: u64, runs: u64) -> LearnerSpeed {
    let mut learner = AnyLearner::new(cfg.clone()).expect("defaults are valid");
    let mut plant = Plant::new(PlantConfig::default());
    // Touched before the first RSS reading, so that only the learner and plant could grow it.
    let mut torques = vec![f64::NAN; steps as usize];
    let mut total_cycles = 0u64;
    let rss_start = rss_kib();
    let t = Instant::now();
    for slot in torques.iter_mut() {
        let x = plant.state();
        let rep = learner.step(&[x[0], x[1], x[2], x[3]], plant.reward());
        total_cycles += (rep.critic_cycles + rep.actor_cycles) as u64;
        *slot = rep.tau;
        plant.step(rep.tau, 0.01).expect("finite");
    }
    let both = t.elapsed().as_secs_f64();
    let rss_end = rss_kib();
    // The plant alone, replaying the same torques, so the learner's share is the difference.
    let mut replay = Plant::new(PlantConfig::default());
    let t = Instant::now();
    for &tau in &torques {
        black_box(replay.state());
        replay.step(tau, 0.01).expect("finite");
    }
    let plant_s = t.elapsed().as_secs_f64();
    let learner_s = (both - plant_s).max(0.0);
    let exp = ExperimentConfig { learner: cfg, ..ExperimentConfig::default() };
    let t = Instant::now();
    for seed in 0..runs {
        black_box(experiment::run(&exp, seed).expect("valid"));
    }
    let runs_per_second = runs as f64 / t.elapsed().as_secs_f64();
    LearnerSpeed {
        algorithm: name.into(),
        steps,
        cycles_per_step: total_cycles as f64 / steps as f64,
        learner_us_per_step: learner_s / steps as f64 * 1e6,
        plant_us_per_step: plant_s / steps as f64 * 1e6,
        ns_per_cycle_in_loop: if total_cycles == 0 { f64::NAN } else { learner_s * 1e9 / total_cycles as f64 },
        runs_per_second,
        rss_kib_start: rss_start,
        rss_kib_end: rss_end,
    }
}

/// The learners measured: ADHDP, ADHDP(λ) and model_lqr, at the defaults otherwise.
fn learners() -> [(&'static str, LearnerConfig); 3] {
    let d = LearnerConfig::default();
    [
        ("ADHDP", LearnerConfig { lambda: 0.0, ..d.clone() }),
        ("ADHDP(λ)", d.clone()),
        ("model_lqr", LearnerConfig { algorithm: Algorithm::ModelLqr, ..d }),
    ]
}

/// Everything, or (`workload_only`) only the Table I workload over seeds 0 .. workload_runs - 1.
pub fn run(steps: u64, runs: u64, workload_runs: u64, workload_only: bool) -> Report {
    let (critic_cycle_ns, actor_cycle_ns) = if workload_only { (f64::NAN, f64::NAN) } else { cycles(2_000_000) };
    let algorithms = if workload_only {
        vec![]
    } else {
        learners().into_iter().map(|(name, cfg)| learner_speed(name, cfg, steps, runs)).collect()
    };
    let table_i_workload = learners().into_iter().map(|(name, cfg)| workload(name, cfg, workload_runs)).collect();
    Report { critic_cycle_ns, actor_cycle_ns, algorithms, table_i_workload }
}

pub fn print(r: &Report) {
    if r.critic_cycle_ns.is_finite() {
        outln!(
            "network update cycle (n_hidden 6, isolated): critic {:.0} ns, actor {:.0} ns",
            r.critic_cycle_ns,
            r.actor_cycle_ns
        );
    }
    for a in &r.algorithms {
        let per_cycle = if a.ns_per_cycle_in_loop.is_finite() {
            format!(" ({:.0} ns/cycle)", a.ns_per_cycle_in_loop)
        } else {
            String::new()
        };
        outln!(
            "{:<9} closed loop over {} steps: {:.2} cycles/step, learner {:.3} µs/step{per_cycle}, plant {:.3} µs/step, {:.2} full runs/s on one core, RSS {} -> {} KiB",
            a.algorithm,
            a.steps,
            a.cycles_per_step,
            a.learner_us_per_step,
            a.plant_us_per_step,
            a.runs_per_second,
            a.rss_kib_start,
            a.rss_kib_end
        );
    }
    for w in &r.table_i_workload {
        outln!(
            "{:<9} Table I workload (defaults, seeds 0-{}, one core): {} steps in {:.2} s, {:.2} cycles/step, learner {:.3} µs/step, plant {:.3} µs/step, native step {:.3} µs",
            w.algorithm,
            w.runs - 1,
            w.steps,
            w.wall_s,
            w.cycles_per_step,
            w.learner_us_per_step,
            w.plant_us_per_step,
            w.step_us
        );
    }
    let learner =
        |set: &[Workload], name: &str| set.iter().find(|w| w.algorithm == name).map(|w| w.learner_us_per_step);
    if let (Some(lqr), Some(adhdp)) = (learner(&r.table_i_workload, "model_lqr"), learner(&r.table_i_workload, "ADHDP"))
    {
        outln!("model_lqr's learner step against ADHDP's, Table I workloads of this run: {:.2} ×", lqr / adhdp);
    }
}
