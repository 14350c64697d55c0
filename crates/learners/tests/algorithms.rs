//! The learners beside ADHDP: `model_lqr` (recursive least squares and the discrete LQR, with every
//! failed update keeping the last good gain) and `hdp` (state critic, model network, actor through
//! the model); the weights file across algorithms; settling.

use learners::lqr::{dlqr, dynamic, zero_order_hold};
use learners::{
    Agent, Algorithm, AnyLearner, KeptReason, LearnerConfig, ModelEvent, ModelLqrLearner, StepReport, WeightsError,
    WeightsFile,
};
use nalgebra::{Matrix4, Vector4};
use pendubot::{PendubotParams, Plant, PlantConfig, TrialPlant};

fn lqr(extra: impl FnOnce(&mut LearnerConfig)) -> LearnerConfig {
    let mut cfg = LearnerConfig { algorithm: Algorithm::ModelLqr, ..LearnerConfig::default() };
    extra(&mut cfg);
    cfg
}

/// The exact 10 ms model of the printed pendubot at upright.
fn exact_model() -> (Matrix4<f64>, Vector4<f64>) {
    let (a, b) = PendubotParams::default().linearize_upright();
    zero_order_hold(&a, &b, 0.01)
}

/// Feeds `learner` the transitions of the linear system (a, b) from `x0` under the learner's own
/// torques, for `steps` steps without a failure; returns the reports.
fn drive_linear(
    learner: &mut impl Agent,
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    x0: Vector4<f64>,
    steps: usize,
) -> Vec<StepReport> {
    let mut x = x0;
    (0..steps)
        .map(|_| {
            let rep = learner.step(&[x[0], x[1], x[2], x[3]], 0.0);
            x = a * x + b * rep.tau;
            rep
        })
        .collect()
}

#[test]
fn model_lqr_recovers_a_linear_plant_and_its_lqr() {
    let (a, b) = exact_model();
    let cfg = lqr(|_| {});
    let mut learner = ModelLqrLearner::new(cfg.clone());
    let reps = drive_linear(&mut learner, &a, &b, Vector4::new(0.01, 0.0, -0.01, 0.0), 40);
    // The first design comes at the step that brings the lqr_min_transitions-th transition.
    let (needed, every) = (cfg.model_lqr.min_transitions as usize, cfg.model_lqr.every as usize);
    let first = reps.iter().position(|r| matches!(r.model_event, ModelEvent::Designed { .. })).unwrap();
    assert_eq!(first, needed);
    let d = learner.design().unwrap();
    assert!((&d.a - dynamic(&a)).norm() < 1e-8 * a.norm(), "A = {}", d.a);
    assert!((&d.b - dynamic(&b)).norm() < 1e-8 * b.norm(), "b = {}", d.b);
    let q = nalgebra::DVector::from_column_slice(&cfg.model_lqr.q.0);
    let exact = dlqr(&dynamic(&a), &dynamic(&b), &q, cfg.model_lqr.r).unwrap();
    assert!((&d.k - &exact.k).norm() < 1e-6 * exact.k.norm(), "K = {} against {}", d.k, exact.k);
    // From then on the torque follows the LQR's sign, and the gain is re-solved every lqr_every steps.
    for (k, rep) in reps.iter().enumerate().skip(first + 1) {
        assert_eq!(matches!(rep.model_event, ModelEvent::Designed { .. }), (k - first) % every == 0, "step {k}");
    }
    assert_eq!(learner.counters().designs as usize, (40 - 1 - first) / every + 1);
    assert_eq!(learner.gain().unwrap()[0], d.k[0]);
}

/// Under a master that holds over [t, t+h] the torque computed from x(t-h), `lqr_delay = 1` fits
/// the plant itself (its model pairs each transition with the torque held), and its torque is
/// the gain applied to the state predicted one step ahead, -K (A x + b tau_held), recomputed here.
#[test]
fn model_lqr_with_a_delayed_torque_recovers_the_plant_and_acts_one_step_ahead() {
    let (a, b) = exact_model();
    let cfg = lqr(|c| {
        c.model_lqr.delay = 1;
        c.actuation = learners::Actuation::Continuous;
    });
    let mut learner = ModelLqrLearner::new(cfg.clone());
    let (mut x, mut held) = (Vector4::new(0.01, 0.0, -0.01, 0.0), 0.0);
    let mut checked = 0;
    for step in 0..2000 {
        let rep = learner.step(&[x[0], x[1], x[2], x[3]], 0.0);
        if let Some(d) = learner.design().filter(|_| !matches!(rep.model_event, ModelEvent::Designed { .. })) {
            let predicted = &d.a * dynamic(&x) + &d.b * held;
            let expected = (-(&d.k * predicted)[0]).clamp(-cfg.tau_max, cfg.tau_max);
            assert!((rep.tau - expected).abs() <= 1e-12, "step {step}: {} != {expected}", rep.tau);
            checked += 1;
        }
        x = a * x + b * held; // the plant holds the torque sent at the previous step
        held = rep.tau;
    }
    let d = learner.design().unwrap();
    assert!((&d.a - dynamic(&a)).norm() < 1e-8 * a.norm(), "A = {}", d.a);
    assert!((&d.b - dynamic(&b)).norm() < 1e-8 * b.norm(), "b = {}", d.b);
    assert!(checked > 1000 && x.norm() < 1e-6, "{checked} steps checked; the state ends at {x}");
}

#[test]
fn model_lqr_keeps_its_last_good_gain_on_bad_data() {
    // A state that never moves: the regressor (x, tau) has rank 1.
    let mut stuck = ModelLqrLearner::new(lqr(|_| {}));
    let reps: Vec<StepReport> = (0..30).map(|_| stuck.step(&[0.0; 4], 0.0)).collect();
    let kept: Vec<&ModelEvent> = reps.iter().map(|r| &r.model_event).filter(|e| **e != ModelEvent::None).collect();
    assert!(!kept.is_empty());
    assert!(kept.iter().all(|e| matches!(e, ModelEvent::Kept(KeptReason::SingularRegressor { .. }))), "{kept:?}");
    assert!(stuck.design().is_none() && reps.iter().all(|r| r.tau.abs() == 0.5), "it explores on");
    assert_eq!(stuck.counters().kept_gains as usize, kept.len());
    // A failed update is retried on the schedule, not at every step.
    let at: Vec<usize> = (0..reps.len()).filter(|&k| reps[k].model_event != ModelEvent::None).collect();
    let every = LearnerConfig::default().model_lqr.every as usize;
    assert!(at.windows(2).all(|w| w[1] - w[0] == every), "{at:?}");

    // A good model first, then transitions in which the torque does nothing: with fast
    // forgetting the fitted model becomes unstabilizable, and the gain stays.
    let (a, b) = exact_model();
    let mut learner = ModelLqrLearner::new(lqr(|c| c.model_lqr.forgetting = 0.5));
    let x = drive_linear(&mut learner, &a, &b, Vector4::new(0.01, 0.0, -0.01, 0.0), 20);
    assert!(x.iter().any(|r| matches!(r.model_event, ModelEvent::Designed { .. })));
    // The torque now does nothing; step by step, every refused update leaves the gain as it was.
    let mut x = Vector4::new(0.003, 0.0, 0.002, 0.01);
    let mut reasons = vec![];
    for _ in 0..80 {
        let before = learner.design().cloned();
        let rep = learner.step(&[x[0], x[1], x[2], x[3]], 0.0);
        x = a * x;
        if let ModelEvent::Kept(reason) = rep.model_event {
            assert_eq!(learner.design().cloned(), before, "a refused update keeps the last good gain");
            reasons.push(reason.to_string());
        }
    }
    assert!(reasons.iter().any(|m| m.contains("not stabilizable")), "{reasons:?}");
    assert!(learner.design().is_some());
}

#[test]
fn model_lqr_balances_the_pendubot_within_a_few_trials() {
    for seed in 0..5 {
        let mut learner = AnyLearner::new(lqr(|c| c.seed = seed)).unwrap();
        let mut plant = Plant::new(PlantConfig { seed, ..PlantConfig::default() });
        let mut longest = 0;
        while learner.trial() <= 10 && longest < 6000 {
            let x = *plant.state();
            let rep = learner.step(&[x[0], x[1], x[2], x[3]], plant.reward());
            plant.step(rep.tau, 0.01).unwrap();
            longest = longest.max(plant.trial_steps());
        }
        assert!(longest >= 6000, "seed {seed}: no 60 s trial within 10 trials");
    }
}

/// With a continuous actuator model_lqr applies its own gain's -Kx saturated at +-tau_max
/// (recomputed here from the gain it reports), and balances the pendubot as with bang-bang.
#[test]
fn model_lqr_with_a_continuous_actuator_applies_the_saturated_gain_and_balances() {
    for seed in 0..5 {
        let cfg = lqr(|c| {
            c.seed = seed;
            c.actuation = learners::Actuation::Continuous;
        });
        let mut learner = AnyLearner::new(cfg.clone()).unwrap();
        let mut plant = Plant::new(PlantConfig { seed, ..PlantConfig::default() });
        let (mut longest, mut checked, mut saturated) = (0, 0, 0);
        while learner.trial() <= 10 && longest < 6000 {
            let x = *plant.state();
            let gain_before = learner.gain().cloned();
            let rep = learner.step(&[x[0], x[1], x[2], x[3]], plant.reward());
            if let (Some(k), Some(k_before)) = (learner.gain(), gain_before)
                && *k == k_before
            {
                let kx: f64 = (0..4).map(|i| k[i] * x[i]).sum();
                let expected = (-kx).clamp(-cfg.tau_max, cfg.tau_max);
                assert!((rep.tau - expected).abs() <= 1e-12 * cfg.tau_max, "seed {seed}: {} != {expected}", rep.tau);
                checked += 1;
                saturated += usize::from(expected.abs() == cfg.tau_max);
            }
            assert!(rep.tau.abs() <= cfg.tau_max);
            plant.step(rep.tau, 0.01).unwrap();
            longest = longest.max(plant.trial_steps());
        }
        assert!(longest >= 6000, "seed {seed}: no 60 s trial within 10 trials");
        assert!(checked > 1000 && saturated < checked, "seed {seed}: {checked} steps checked, {saturated} saturated");
    }
}

#[test]
fn weights_files_carry_every_algorithm_and_refuse_another() {
    let dir = tempfile::tempdir().unwrap();
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp, Algorithm::ModelLqr] {
        let cfg = LearnerConfig { algorithm, seed: 3, ..LearnerConfig::default() };
        let mut original = AnyLearner::new(cfg.clone()).unwrap();
        let mut plant = Plant::new(PlantConfig { seed: 3, ..PlantConfig::default() });
        // Train through a few trials, to just after a failure (model_lqr balances soon: then for
        // a while).
        for _ in 0..20_000 {
            let x = *plant.state();
            let rep = original.step(&[x[0], x[1], x[2], x[3]], plant.reward());
            plant.step(rep.tau, 0.01).unwrap();
            if rep.failure && original.trial() >= 3 {
                break;
            }
        }
        let path = dir.path().join(format!("{algorithm:?}.json"));
        original.weights().save(&path).unwrap();
        let file = WeightsFile::load(&path).unwrap();
        assert_eq!(file.algorithm, algorithm);
        let mut restored = AnyLearner::new(cfg.clone()).unwrap();
        restored.load_weights(&file).unwrap();
        let mut reloaded = restored.weights();
        reloaded.trials = file.trials;
        assert_eq!(reloaded, original.weights(), "{algorithm:?}");
        for other in [Algorithm::Adhdp, Algorithm::Hdp, Algorithm::ModelLqr].into_iter().filter(|&o| o != algorithm) {
            let mut l = AnyLearner::new(LearnerConfig { algorithm: other, ..cfg.clone() }).unwrap();
            let before = l.clone();
            let err = l.load_weights(&file).unwrap_err();
            assert!(matches!(err, WeightsError::Algorithm { .. }), "{err}");
            assert!(
                err.to_string().contains(&format!("set algorithm = {}", learners::Choice::name(algorithm))),
                "{err}"
            );
            assert_eq!(l, before, "a refused file changes nothing");
        }
    }
    // A model_lqr file designed for another cost is refused.
    let cfg = lqr(|_| {});
    let file = AnyLearner::new(cfg.clone()).unwrap().weights();
    let mut other = AnyLearner::new(lqr(|c| c.model_lqr.r = 2.0)).unwrap();
    assert!(other.load_weights(&file).unwrap_err().to_string().contains("lqr_r"));
}

#[test]
fn version_1_files_load_as_adhdp() {
    let learner = AnyLearner::new(LearnerConfig::default()).unwrap();
    let v2: serde_json::Value = serde_json::to_value(learner.weights()).unwrap();
    let mut v1 = v2["networks"].clone();
    for key in ["format", "trials"] {
        v1[key] = v2[key].clone();
    }
    v1["version"] = 1.into();
    v1.as_object_mut().unwrap().remove("model");
    let file = WeightsFile::parse("v1.json", &v1.to_string()).unwrap();
    assert_eq!((file.algorithm, file.version, file.settled), (Algorithm::Adhdp, 1, false));
    let mut l = learner.clone();
    l.load_weights(&file).unwrap();
    assert_eq!(l.weights().networks, learner.weights().networks);
}

#[test]
fn hdp_learns_a_model_of_the_plant_and_is_seeded() {
    let run = |seed, lambda| {
        let cfg = LearnerConfig { algorithm: Algorithm::Hdp, seed, lambda, ..LearnerConfig::default() };
        let mut learner = AnyLearner::new(cfg).unwrap();
        let mut plant = Plant::new(PlantConfig { seed, ..PlantConfig::default() });
        let mut errors = vec![];
        let mut bits = vec![];
        for _ in 0..20_000 {
            let x = *plant.state();
            let rep = learner.step(&[x[0], x[1], x[2], x[3]], plant.reward());
            if rep.e_m > 0.0 {
                errors.push(rep.e_m);
            }
            bits.push((rep.u.to_bits(), rep.j.to_bits()));
            plant.step(rep.tau, 0.01).unwrap();
        }
        (errors, bits)
    };
    let (errors, bits) = run(2, 0.85);
    let median = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (early, late) = (median(&errors[..500]), median(&errors[errors.len() - 2000..]));
    assert!(late < early / 4.0, "the model's prediction error falls: {early} -> {late}");
    assert_eq!(bits, run(2, 0.85).1, "seeded");
    assert_ne!(bits, run(2, 0.0).1, "lambda changes the learning");
}

#[test]
fn a_settled_actor_trains_again_after_a_failure() {
    // Ta = 0: an actor that is not settled trains at every step.
    let cfg = LearnerConfig { settle_steps: 50, seed: 5, ta: 0.0, ..LearnerConfig::default() };
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp] {
        let mut l = AnyLearner::new(LearnerConfig { algorithm, ..cfg.clone() }).unwrap();
        // A state whose critic value is far from U_c keeps the actor training.
        let x = [0.3, 1.0, -0.1, -2.0];
        let reps: Vec<StepReport> = (0..120).map(|_| l.step(&x, 0.0)).collect();
        assert!(reps[1..50].iter().all(|r| !r.settled));
        assert!(reps[50..].iter().all(|r| r.settled && r.actor_cycles == 0), "{algorithm:?}");
        assert!(reps[1..50].iter().all(|r| r.actor_cycles > 0), "{algorithm:?}: the actor trained before");
        assert!(l.weights().settled, "the weights file records it");
        let actor = l.weights().networks.unwrap().actor;
        l.step(&x, -1.0);
        let again: Vec<StepReport> = (0..10).map(|_| l.step(&x, 0.0)).collect();
        assert!(again.iter().all(|r| !r.settled));
        assert!(again[1..].iter().all(|r| r.actor_cycles > 0));
        assert_ne!(l.weights().networks.unwrap().actor, actor);
        // Loaded settled, a learner stays settled until its first failure.
        let mut fresh = AnyLearner::new(LearnerConfig { algorithm, ..cfg.clone() }).unwrap();
        let mut file = l.weights();
        file.settled = true;
        fresh.load_weights(&file).unwrap();
        assert!((0..5).map(|_| fresh.step(&x, 0.0)).all(|r| r.settled && r.actor_cycles == 0));
        // settle_steps = 0 turns the rule off, for a settled file too.
        let mut off = AnyLearner::new(LearnerConfig { algorithm, settle_steps: 0, ..cfg.clone() }).unwrap();
        off.load_weights(&file).unwrap();
        assert!((0..5).map(|_| off.step(&x, 0.0)).skip(1).all(|r| !r.settled && r.actor_cycles > 0));
    }
}

/// Every learner's report says whether the step it learned from ended its trial (r < 0).
#[test]
fn every_learner_reports_the_failures_it_is_given() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp, Algorithm::ModelLqr] {
        let mut learner = AnyLearner::new(LearnerConfig { algorithm, ..LearnerConfig::default() }).unwrap();
        for (k, r) in [0.0, 0.0, -1.0, 0.0, -1.0].into_iter().enumerate() {
            let rep = learner.step(&[0.01, 0.0, -0.01, 0.0], r);
            assert_eq!(rep.failure, r < 0.0, "{algorithm:?}, step {k}");
        }
        assert_eq!(learner.trial(), 3, "{algorithm:?}");
    }
}

/// A plant of its own shape: `n` states, `m` actuators within +-`limit`, continuous.
fn shaped(n: usize, m: usize, limit: f64) -> LearnerConfig {
    let states = vec![learners::StateSpec { scale: 1.0, weight: 1.0 }; n];
    let actuator = learners::ActuatorSpec { min: -limit, max: limit, actuation: learners::Actuation::Continuous };
    lqr(|c| c.plant = Some(learners::PlantShape { states, actuators: vec![actuator; m] }))
}

/// model_lqr on plants of 2 and 6 states with 1 and 2 actuators: the model it fits is the plant's
/// (A, B), its gain the LQR of that model, and under it the state goes to zero. Each plant is a
/// chain of unstable coupled states, the actuators taking turns along it.
#[test]
fn model_lqr_identifies_and_stabilizes_plants_of_other_shapes() {
    use nalgebra::{DMatrix, DVector};
    for (n, m) in [(2, 1), (6, 2), (4, 2), (3, 3)] {
        let a = DMatrix::from_fn(n, n, |i, k| match (i, k) {
            _ if i == k => 1.02,
            _ if k == i + 1 => 0.05,
            _ if i == k + 1 => -0.03,
            _ => 0.0,
        });
        // Small enough that the exploration's full-range torques before the first model leave the
        // state where the saturated gain can still bring it back.
        let b = DMatrix::from_fn(n, m, |i, j| if i % m == j { 0.01 + 0.002 * i as f64 } else { 0.0 });
        let cfg = shaped(n, m, 1.0);
        let mut learner = AnyLearner::new(cfg.clone()).unwrap();
        let mut x = DVector::from_fn(n, |i, _| 0.01 * (i as f64 + 1.0).sin());
        for _ in 0..1000 {
            let rep = learner.step(x.as_slice(), 0.0);
            assert!(!rep.failure);
            let (_, tau) = learner.last_actions().unwrap();
            assert_eq!(tau.len(), m);
            assert_eq!(tau[0], rep.tau);
            x = &a * &x + &b * DVector::from_column_slice(tau);
        }
        let AnyLearner::ModelLqr(l) = &learner else { unreachable!() };
        let d = l.design().unwrap();
        let tolerance = 1e-6;
        assert!((&d.a - &a).norm() < tolerance * a.norm(), "{n}x{m}: A = {}", d.a);
        assert!((&d.b - &b).norm() < tolerance * b.norm(), "{n}x{m}: B = {}", d.b);
        let exact = dlqr(&a, &b, &DVector::from_element(n, 1.0), cfg.model_lqr.r).unwrap();
        let off = (&d.k - &exact.k).norm() / exact.k.norm();
        assert!(off < 10.0 * tolerance, "{n}x{m}: K = {} against {}", d.k, exact.k);
        assert!(x.norm() < 1e-6, "{n}x{m}: the state ends at {x}");
        // Its weights file round-trips into a learner of the same shape, and no other.
        let file = learner.weights();
        let mut again = AnyLearner::new(cfg.clone()).unwrap();
        again.load_weights(&file).unwrap();
        assert_eq!(again.gain(), learner.gain());
        let mut other = AnyLearner::new(shaped(n + 1, m, 1.0)).unwrap();
        let refused = other.load_weights(&file).unwrap_err().to_string();
        assert!(refused.contains("lqr_weights") || refused.contains("must be"), "{refused}");
    }
}

/// Actuators of their own ranges: bang-bang drives min or max, continuous stays within them; a
/// plant shape is refused for the network learners and outside its limits, by name.
#[test]
fn plant_shapes_are_checked_and_their_actuators_act_within_their_ranges() {
    let spec = |min, max, actuation| learners::ActuatorSpec { min, max, actuation };
    let (bang, cont) = (learners::Actuation::BangBang, learners::Actuation::Continuous);
    assert_eq!(spec(-0.2, 1.0, bang).apply(0.3), 1.0);
    assert_eq!(spec(-0.2, 1.0, bang).apply(-0.3), -0.2);
    assert_eq!(spec(-0.2, 1.0, bang).apply(0.0), -0.2);
    assert_eq!(spec(-0.2, 1.0, cont).apply(0.5), 0.5);
    assert_eq!(spec(-0.2, 1.0, cont).apply(-0.5), -0.2);
    assert_eq!(spec(-0.2, 1.0, cont).apply(3.0), 1.0);
    // With min = -max, the pendubot's rule.
    for u in [-2.0, -0.3, 0.0, 0.4, 1.7] {
        for a in [bang, cont] {
            assert_eq!(spec(-0.5, 0.5, a).apply(u), a.torque(u, 0.5));
        }
    }
    let refused = |cfg: LearnerConfig, what: &str| {
        let m = cfg.validate().unwrap_err();
        assert!(m.contains(what), "{m}");
    };
    refused(LearnerConfig { algorithm: Algorithm::Adhdp, ..shaped(4, 1, 1.0) }, "only model_lqr");
    refused(shaped(13, 1, 1.0), "13 states");
    refused(shaped(2, 5, 1.0), "5 actuators");
    let mut positive = shaped(2, 1, 1.0);
    positive.plant.as_mut().unwrap().actuators[0].min = 0.1;
    refused(positive, "min <= 0 < max");
    let mut scale = shaped(2, 1, 1.0);
    scale.plant.as_mut().unwrap().states[1].scale = 0.0;
    refused(scale, "state 1: scale");
}

/// The ends of the shapes model_lqr takes: one state and one actuator; twelve states and four
/// actuators (four independent unstable triples, an actuator on each). Each is identified and
/// brought to rest in its first trial.
#[test]
fn model_lqr_takes_one_state_and_twelve_states_with_four_actuators() {
    use nalgebra::{DMatrix, DVector};
    for (n, m) in [(1, 1), (12, 4)] {
        let block = |i: usize| i / 3;
        let a = DMatrix::from_fn(n, n, |i, k| match (i, k) {
            _ if i == k => 1.03,
            _ if block(i) == block(k) && k == i + 1 => 0.05,
            _ => 0.0,
        });
        let b = DMatrix::from_fn(n, m, |i, j| if block(i) == j && (i % 3 == 2 || n == 1) { 0.02 } else { 0.0 });
        let cfg = shaped(n, m, 1.0);
        let mut learner = AnyLearner::new(cfg.clone()).unwrap();
        let mut x = DVector::from_fn(n, |i, _| 0.01 * (i as f64 + 1.0).cos());
        for _ in 0..2000 {
            learner.step(x.as_slice(), 0.0);
            let (_, tau) = learner.last_actions().unwrap();
            x = &a * &x + &b * DVector::from_column_slice(tau);
        }
        let AnyLearner::ModelLqr(l) = &learner else { unreachable!() };
        let d = l.design().unwrap();
        assert!((&d.a - &a).norm() < 1e-6 * a.norm(), "{n}x{m}: A = {}", d.a);
        assert!((&d.b - &b).norm() < 1e-6 * b.norm(), "{n}x{m}: B = {}", d.b);
        assert!(x.norm() < 1e-6, "{n}x{m}: the state ends at {x}");
        assert_eq!(learner.counters().steps, 2000);
    }
}
