//! The learner's behaviour: lambda = 0 is plain ADHDP, determinism,
//! persistence, divergence handling, the stuck rule and renormalisation.

use learners::net::{Actor, Critic};
use learners::weights::Networks;
use learners::{AdhdpLearner, Agent, AnyLearner, LearnerConfig, StepReport, TraceCycles, WeightsError, WeightsFile};
use nalgebra::Vector4;
use pendubot::{Plant, PlantConfig, TrialPlant};

/// The networks of an adhdp or hdp weights file.
fn nets(file: WeightsFile) -> Networks {
    file.networks.expect("a network learner's file holds networks")
}

/// Drives a learner on the pendubot for `steps` steps (plant seed = learner seed), calling `each`
/// after every step.
fn drive<F: FnMut(&StepReport)>(
    step: &mut dyn FnMut(&[f64; 4], f64) -> StepReport,
    seed: u64,
    steps: usize,
    mut each: F,
) {
    let mut plant = Plant::new(PlantConfig { seed, ..PlantConfig::default() });
    for _ in 0..steps {
        let x = plant.state();
        let rep = step(&[x[0], x[1], x[2], x[3]], plant.reward());
        each(&rep);
        plant.step(rep.tau, 0.01).unwrap();
    }
}

/// Plain ADHDP written without any trace, from the network primitives: the reference that
/// lambda = 0 must reproduce bit for bit.
struct PlainAdhdp {
    cfg: LearnerConfig,
    actor: Actor<6>,
    critic: Critic<6>,
    j_prev: Option<f64>,
    lr: (f64, f64),
    steps: u64,
}

impl PlainAdhdp {
    fn new(cfg: LearnerConfig) -> Self {
        let mut rng = learners::LearnerRng::from_seed(cfg.seed);
        let actor = Actor::random(&mut rng, cfg.init_range, cfg.biases);
        let critic = Critic::random(&mut rng, cfg.init_range, cfg.biases);
        Self { lr: (cfg.schedule.lc0, cfg.schedule.la0), cfg, actor, critic, j_prev: None, steps: 0 }
    }

    fn step(&mut self, x: &[f64; 4], r: f64) -> StepReport {
        let c = &self.cfg;
        let s = c.input_scale;
        let xs = Vector4::new(x[0] / s[0], x[1] / s[1], x[2] / s[2], x[3] / s[3]);
        let act = c.activation;
        let u = self.actor.forward(act, &xs).u;
        if let Some(j_prev) = self.j_prev {
            let mut pass = self.critic.forward(act, &xs, u);
            let mut e_c = r + c.gamma * pass.j - j_prev;
            let mut n = 0;
            while n < c.nc && !c.stop_rule.done(e_c, c.tc) {
                let g = self.critic.gradient(&pass);
                self.critic.add_scaled(-self.lr.0 * e_c, &g, c.biases);
                if c.critic_renorm > 0.0 {
                    self.critic.renormalize(c.critic_renorm);
                }
                n += 1;
                pass = self.critic.forward(act, &xs, u);
                e_c = r + c.gamma * pass.j - j_prev;
            }
            if r >= 0.0 {
                let mut pa = self.actor.forward(act, &xs);
                let mut pc = self.critic.forward(act, &xs, pa.u);
                let mut n = 0;
                while n < c.na && !c.stop_rule.done(pc.j - c.uc, c.ta) {
                    let k = -self.lr.1 * (pc.j - c.uc) * self.critic.d_j_d_u(&pc);
                    let g = self.actor.gradient(&pa, &xs);
                    self.actor.add_scaled(k, &g, c.biases);
                    n += 1;
                    pa = self.actor.forward(act, &xs);
                    pc = self.critic.forward(act, &xs, pa.u);
                }
            }
        }
        let u = self.actor.forward(act, &xs).u;
        let j = self.critic.forward(act, &xs, u).j;
        if r < 0.0 {
            self.j_prev = None;
            self.lr = (c.schedule.lc0, c.schedule.la0);
            self.steps = 0;
        } else {
            self.j_prev = Some(j);
            self.steps += 1;
            if c.schedule.due(self.steps) {
                self.lr = (c.schedule.next(self.lr.0), c.schedule.next(self.lr.1));
            }
        }
        StepReport { u, j, tau: if u > 0.0 { c.tau_max } else { -c.tau_max }, ..StepReport::default() }
    }
}

#[test]
fn lambda_zero_is_plain_adhdp_bit_for_bit() {
    for trace_cycles in [TraceCycles::Refresh, TraceCycles::FirstCycleOnly] {
        let cfg = LearnerConfig {
            lambda: 0.0,
            trace_cycles,
            stuck: learners::StuckRule { enabled: false, ..Default::default() },
            seed: 9,
            ..Default::default()
        };
        let mut learner = AdhdpLearner::<6>::new(cfg.clone());
        let mut plain = PlainAdhdp::new(cfg);
        let mut plant = Plant::new(PlantConfig { seed: 9, ..PlantConfig::default() });
        let mut failures = 0;
        for _ in 0..5000 {
            let x = *plant.state();
            let x = [x[0], x[1], x[2], x[3]];
            let a = learner.step(&x, plant.reward());
            let b = plain.step(&x, plant.reward());
            assert_eq!((a.u.to_bits(), a.j.to_bits()), (b.u.to_bits(), b.j.to_bits()));
            assert_eq!(learner.actor(), &plain.actor);
            assert_eq!(learner.critic(), &plain.critic);
            failures += a.failure as u32;
            plant.step(a.tau, 0.01).unwrap();
        }
        assert!(failures > 3, "the comparison covers failures and trial starts");
    }
}

#[test]
fn lambda_changes_the_learning() {
    let run = |lambda| {
        let mut l = AdhdpLearner::<6>::new(LearnerConfig { lambda, seed: 4, ..Default::default() });
        let mut us = vec![];
        drive(&mut |x, r| l.step(x, r), 4, 500, |rep| us.push(rep.u.to_bits()));
        us
    };
    assert_ne!(run(0.0), run(0.85));
}

#[test]
fn seeded_runs_are_deterministic() {
    let trace = |seed| {
        let mut l = AnyLearner::new(LearnerConfig { seed, ..Default::default() }).unwrap();
        let mut out = vec![];
        drive(&mut |x, r| l.step(x, r), seed, 3000, |rep| {
            out.push((rep.u.to_bits(), rep.j.to_bits(), rep.critic_cycles, rep.actor_cycles))
        });
        out
    };
    assert_eq!(trace(5), trace(5));
    assert_ne!(trace(5), trace(6));
}

#[test]
fn weights_file_save_load_continue_equals_uninterrupted() {
    // The weights file carries the networks: at a trial boundary (trace and J(t-1) cleared, the
    // schedule restarting) with the stuck rule off, loading them into a fresh learner continues
    // exactly as the original.
    let cfg = LearnerConfig {
        seed: 12,
        stuck: learners::StuckRule { enabled: false, ..Default::default() },
        ..Default::default()
    };
    let mut original = AnyLearner::new(cfg.clone()).unwrap();
    let mut plant = Plant::new(PlantConfig { seed: 12, ..PlantConfig::default() });
    // Train until a failure has just been processed.
    loop {
        let x = *plant.state();
        let rep = original.step(&[x[0], x[1], x[2], x[3]], plant.reward());
        plant.step(rep.tau, 0.01).unwrap();
        if rep.failure && original.trial() >= 3 {
            break;
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.json");
    original.weights().save(&path).unwrap();
    let mut restored = AnyLearner::new(cfg).unwrap();
    restored.load_weights(&WeightsFile::load(&path).unwrap()).unwrap();
    let mut plant_b = plant.clone();
    for _ in 0..3000 {
        let (xa, xb) = (*plant.state(), *plant_b.state());
        let a = original.step(&[xa[0], xa[1], xa[2], xa[3]], plant.reward());
        let b = restored.step(&[xb[0], xb[1], xb[2], xb[3]], plant_b.reward());
        assert_eq!((a.u.to_bits(), a.j.to_bits()), (b.u.to_bits(), b.j.to_bits()));
        plant.step(a.tau, 0.01).unwrap();
        plant_b.step(b.tau, 0.01).unwrap();
    }
    assert_eq!(nets(original.weights()).actor, nets(restored.weights()).actor);
}

#[test]
fn corrupt_or_mismatched_weights_files_are_refused_with_reasons() {
    let learner = AnyLearner::new(LearnerConfig::default()).unwrap();
    let good = serde_json::to_string(&learner.weights()).unwrap();
    let parse = |text: &str| WeightsFile::parse("w.json", text);
    let fit = |text: &str| {
        let mut l = learner.clone();
        parse(text).and_then(|f| l.load_weights(&f)).unwrap_err().to_string()
    };
    assert!(matches!(parse(&good[..good.len() / 2]), Err(WeightsError::Parse { .. })));
    assert!(parse("").unwrap_err().to_string().contains("w.json"));
    assert!(fit(&good.replace("pendubot-adhdp weights", "other")).contains("format 'other'"));
    assert!(fit(&good.replace("\"version\":2", "\"version\":7")).contains("version 7"));
    assert!(fit(&good.replace("\"n_hidden\":6", "\"n_hidden\":5")).contains("n_hidden = 5"));
    assert!(fit(&good.replace("\"biases\":false", "\"biases\":true")).contains("biases"));
    assert!(parse(&good.replace("\"b2\":", "\"extra\":1,\"b2\":")).is_err(), "unknown fields are refused");
    let wrong_shape = {
        let mut f = learner.weights();
        f.networks.as_mut().unwrap().actor.w1[2].pop();
        serde_json::to_string(&f).unwrap()
    };
    assert!(fit(&wrong_shape).contains("actor.w1 must be 6 x 4"));
    // A refused file changes nothing.
    let mut l = learner.clone();
    assert!(l.load_weights(&parse(&wrong_shape).unwrap()).is_err());
    assert_eq!(l, learner);
}

#[test]
fn divergence_keeps_finite_weights_and_torque() {
    let cfg = LearnerConfig {
        schedule: learners::Schedule { lc0: 1e300, la0: 1e300, every: 0, ..Default::default() },
        critic_renorm: 0.0,
        seed: 1,
        ..Default::default()
    };
    let mut l = AnyLearner::new(cfg).unwrap();
    let mut diverged = 0;
    drive(&mut |x, r| l.step(x, r), 1, 2000, |rep| {
        assert!(rep.u.is_finite() && rep.j.is_finite() && rep.tau.abs() == 0.5);
        diverged += rep.diverged as u32;
    });
    assert!(diverged > 0, "a learning rate of 1e300 must diverge");
    assert_eq!(l.counters().divergences, diverged);
    let w = nets(l.weights());
    assert!(w.critic.v1.iter().flatten().chain(&w.critic.v2).all(|v| v.is_finite()));
}

#[test]
fn stuck_rule_reinitializes_after_equal_failures() {
    let cfg = LearnerConfig {
        learning: false,
        stuck: learners::StuckRule { enabled: true, ..Default::default() },
        ..Default::default()
    };
    let mut l = AnyLearner::new(cfg).unwrap();
    let before = nets(l.weights());
    let x = [0.01, 0.0, 0.0, 0.0];
    let mut reinit = vec![];
    for _ in 0..3 {
        for _ in 0..20 {
            l.step(&x, 0.0);
        }
        reinit.push(l.step(&x, -1.0).reinitialized);
    }
    assert_eq!(reinit, [false, false, true], "three trials of 20 steps");
    assert_ne!(nets(l.weights()).actor, before.actor);
    assert_eq!(l.counters().reinitializations, 1);
    // Lengths 10, 20, 30 are not stuck.
    for n in [10, 20, 30] {
        for _ in 0..n {
            l.step(&x, 0.0);
        }
        assert!(!l.step(&x, -1.0).reinitialized);
    }
}

#[test]
fn no_learning_mode_changes_no_weight() {
    let mut l = AnyLearner::new(LearnerConfig {
        learning: false,
        stuck: learners::StuckRule { enabled: false, ..Default::default() },
        ..Default::default()
    })
    .unwrap();
    let before = nets(l.weights());
    drive(&mut |x, r| l.step(x, r), 2, 2000, |rep| assert_eq!((rep.critic_cycles, rep.actor_cycles), (0, 0)));
    assert!(l.trial() > 2);
    let after = nets(l.weights());
    assert_eq!((after.actor, after.critic), (before.actor, before.critic));
}

#[test]
fn renormalization_keeps_critic_layers_bounded() {
    let mut l = AdhdpLearner::<6>::new(LearnerConfig { seed: 3, ..Default::default() });
    let mut plant = Plant::new(PlantConfig { seed: 3, ..PlantConfig::default() });
    for _ in 0..3000 {
        let x = *plant.state();
        let rep = l.step(&[x[0], x[1], x[2], x[3]], plant.reward());
        let c = l.critic();
        assert!(c.w1.amax() <= 1.5 && c.w2.amax() <= 1.5);
        plant.step(rep.tau, 0.01).unwrap();
    }
}

#[test]
fn actor_renormalization_keeps_actor_layers_bounded_and_is_off_by_default() {
    let run = |actor_renorm: f64| {
        let mut l =
            AdhdpLearner::<6>::new(LearnerConfig { seed: 3, actor_renorm, init_range: 2.0, ..Default::default() });
        let mut plant = Plant::new(PlantConfig { seed: 3, ..PlantConfig::default() });
        let mut largest: f64 = 0.0;
        for k in 0..3000 {
            let x = *plant.state();
            let rep = l.step(&[x[0], x[1], x[2], x[3]], plant.reward());
            let a = l.actor();
            if k >= 1000 {
                largest = largest.max(a.w1.amax()).max(a.w2.amax());
            }
            plant.step(rep.tau, 0.01).unwrap();
        }
        largest
    };
    assert!(run(0.0) > 1.5, "without it the actor's weights exceed the bound (init_range 2)");
    assert!(run(1.5) <= 1.5);
}

#[test]
fn every_hidden_size_runs() {
    for n in 1..=learners::MAX_HIDDEN {
        let mut l = AnyLearner::new(LearnerConfig { n_hidden: n, ..Default::default() }).unwrap();
        drive(&mut |x, r| l.step(x, r), 0, 50, |_| {});
        assert_eq!(nets(l.weights()).n_hidden, n);
        l.check().unwrap();
    }
    assert!(AnyLearner::new(LearnerConfig { n_hidden: 17, ..Default::default() }).is_err());
}
