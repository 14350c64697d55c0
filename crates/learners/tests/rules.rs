//! The learners' small rules, each at its edge: what `act`, `probe` and `learning_rates` answer,
//! the torque's sign convention at u = 0, learning switched off, the stop rules and the learning-rate
//! schedule at their thresholds, the choices' codes, the speed scale, the exploration noise in the
//! applied torque, and the roll-back of a step that diverges in one network only.

use learners::lqr::dynamic;
use learners::{
    Algorithm, AnyLearner, Choice, CriticAction, Exploration, LearnerConfig, LinearDesign, LqrExplore, Schedule,
    StopRule, StuckRule, TraceCycles, TraceKind, WeightsFile,
};
use nalgebra::{Matrix4, RowVector4, Vector4};

fn learner(cfg: LearnerConfig) -> AnyLearner {
    AnyLearner::new(cfg).unwrap()
}

const X: [f64; 4] = [0.1, -0.4, 0.05, 0.9];

fn sign_torque(u: f64, tau_max: f64) -> f64 {
    if u > 0.0 { tau_max } else { -tau_max }
}

#[test]
fn act_answers_the_actors_output_and_its_bang_bang_torque() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp] {
        let l = learner(LearnerConfig { algorithm, tau_max: 0.7, ..Default::default() });
        let (u, tau) = l.act(&X);
        assert_eq!(u, l.probe(&X).u, "{algorithm:?}: act's u is the actor's");
        assert!(u.abs() < 1.0 && u != 0.0, "{algorithm:?}: {u}");
        assert_eq!(tau, sign_torque(u, 0.7), "{algorithm:?}");
    }
}

/// A model_lqr learner frozen on a known design.
fn lqr_with(k: [f64; 4], tau_max: f64) -> AnyLearner {
    let cfg = LearnerConfig { algorithm: Algorithm::ModelLqr, tau_max, learning: false, ..LearnerConfig::default() };
    let a = Matrix4::new(1.0, 0.01, 0.0, 0.0, 0.6, 1.0, -0.1, 0.0, 0.0, 0.0, 1.0, 0.01, -0.6, 0.0, 0.3, 1.0);
    let b = Vector4::new(0.002, 0.36, -0.002, -0.47);
    let x = Matrix4::from_diagonal(&Vector4::new(5.0, 1.0, 4.0, 0.5));
    let design = LinearDesign { a: dynamic(&a), b: dynamic(&b), x: dynamic(&x), k: dynamic(&RowVector4::from(k)) };
    let file = WeightsFile::from_design(&cfg, design);
    let mut l = learner(cfg);
    l.load_weights(&file).unwrap();
    l
}

#[test]
fn model_lqr_acts_and_probes_with_its_gain_and_cost() {
    let (k, tau_max) = ([-40.0, -10.0, -45.0, -9.0], 0.5);
    let l = lqr_with(k, tau_max);
    let kx: f64 = k.iter().zip(X).map(|(k, x)| k * x).sum();
    let (u, tau) = l.act(&X);
    assert_eq!(u, -kx / tau_max);
    assert_eq!(tau, sign_torque(u, tau_max));
    // The probe: J of the model's next state, -x'Xx, and its derivative in u, at +-tau_max too.
    let a = Matrix4::new(1.0, 0.01, 0.0, 0.0, 0.6, 1.0, -0.1, 0.0, 0.0, 0.0, 1.0, 0.01, -0.6, 0.0, 0.3, 1.0);
    let b = Vector4::new(0.002, 0.36, -0.002, -0.47);
    let x_cost = Vector4::new(5.0, 1.0, 4.0, 0.5);
    let value = |tau: f64| {
        let next = a * Vector4::from(X) + b * tau;
        let weighted = next.component_mul(&x_cost);
        (-next.dot(&weighted), -2.0 * b.dot(&weighted))
    };
    let p = l.probe(&X);
    let (j, d_j_d_tau) = value(tau_max * u);
    assert!((p.j - j).abs() <= 1e-12 * j.abs() && (p.d_j_d_u - d_j_d_tau * tau_max).abs() <= 1e-12 * d_j_d_tau.abs());
    assert!((p.j_plus - value(tau_max).0).abs() <= 1e-12 * p.j_plus.abs());
    assert!((p.j_minus - value(-tau_max).0).abs() <= 1e-12 * p.j_minus.abs());
    assert_eq!(l.learning_rates(), (0.0, 0.0), "model_lqr has no learning rates");
    assert_eq!(l.gain().map(|g| g.as_slice().to_vec()), Some(k.to_vec()));
}

#[test]
fn a_continuous_action_of_exactly_zero_gives_the_negative_torque() {
    // "+tau_max if u > 0, else -tau_max": at the origin -Kx is 0.
    let mut l = lqr_with([-40.0, -10.0, -45.0, -9.0], 0.5);
    assert_eq!(l.act(&[0.0; 4]), (-0.0, -0.5));
    assert_eq!(l.step(&[0.0; 4], 0.0).tau, -0.5);
}

#[test]
fn model_lqr_reports_its_models_prediction_error_in_the_input_scaling() {
    let mut l = lqr_with([-40.0, -10.0, -45.0, -9.0], 0.5);
    let first = l.step(&X, 0.0);
    assert_eq!(first.e_m, 0.0, "no transition yet");
    let after = [0.12, -0.3, 0.06, 0.7];
    let second = l.step(&after, 0.0);
    let a = Matrix4::new(1.0, 0.01, 0.0, 0.0, 0.6, 1.0, -0.1, 0.0, 0.0, 0.0, 1.0, 0.01, -0.6, 0.0, 0.3, 1.0);
    let b = Vector4::new(0.002, 0.36, -0.002, -0.47);
    let predicted = a * Vector4::from(X) + b * first.tau;
    let s = LearnerConfig::default().input_scale;
    let e: f64 = (0..4).map(|i| ((predicted[i] - after[i]) / s[i]).powi(2)).sum::<f64>().sqrt();
    assert!((second.e_m - e).abs() <= 1e-12 * e, "{} against {e}", second.e_m);
}

#[test]
fn learning_off_leaves_every_network_as_it_was() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp] {
        let mut l = learner(LearnerConfig { algorithm, ..Default::default() });
        l.step(&X, 0.0);
        l.set_learning(false);
        assert!(!l.config().learning);
        let before = l.weights();
        for k in 0..5 {
            l.step(&[0.01 * k as f64, 0.2, -0.03, 0.5], if k == 4 { -1.0 } else { 0.0 });
        }
        let after = l.weights();
        assert_eq!(before.networks, after.networks, "{algorithm:?}");
        assert!(after.networks.is_some());
    }
}

#[test]
fn the_stop_rules_stop_strictly_below_their_threshold() {
    // Half the square: 0.5 e^2 < T.
    assert!(StopRule::HalfSquare.done(0.1, 0.0051));
    assert!(!StopRule::HalfSquare.done(0.1, 0.005), "0.005 is not below 0.005");
    assert!(StopRule::HalfSquare.done(-0.1, 0.0051));
    assert!(!StopRule::HalfSquare.done(0.2, 0.0051));
    // The magnitude: |e| < T.
    assert!(StopRule::Absolute.done(0.04, 0.05));
    assert!(StopRule::Absolute.done(-0.04, 0.05));
    assert!(!StopRule::Absolute.done(0.05, 0.05));
    assert!(!StopRule::Absolute.done(-0.06, 0.05));
}

#[test]
fn the_schedule_lowers_a_rate_at_its_threshold_too() {
    let s = Schedule { decrement: 0.004, threshold: 0.01, floor: 0.001, ..Schedule::default() };
    // At the threshold a rate is lowered (it is not below it); below it, it stays.
    assert_eq!(s.next(0.01), 0.001, "0.01 - 0.004 falls below the threshold: the floor");
    assert_eq!(s.next(0.02), 0.016);
    assert_eq!(s.next(0.009), 0.009);
    // A rate lowered exactly onto the threshold is not below it: it stays (binary fractions, exact).
    let exact = Schedule { decrement: 0.25, threshold: 0.25, floor: 0.125, ..Schedule::default() };
    assert_eq!(exact.next(0.5), 0.25);
    assert_eq!(exact.next(0.375), 0.125);
    assert!(s.due(10) && !s.due(11) && !Schedule { every: 0, ..s }.due(10));
}

#[test]
fn a_choices_code_is_its_position() {
    assert_eq!(TraceKind::Accumulating.code(), 0);
    assert_eq!(TraceKind::Dutch.code(), 2);
    assert_eq!(TraceCycles::FirstCycleOnly.code(), 2);
    assert_eq!(CriticAction::Applied.code(), 1);
    assert_eq!(LqrExplore::RandomSign.code(), 1);
    for (i, (value, ..)) in TraceKind::ITEMS.iter().enumerate() {
        assert_eq!(value.code(), i as i32);
        assert_eq!(TraceKind::from_code(i as i32), Some(*value));
    }
    assert_eq!(TraceKind::from_code(3), None);
}

#[test]
fn the_speeds_are_scaled_by_240_degrees_a_second() {
    let s = LearnerConfig::default().input_scale;
    assert!((s[1] - 240f64.to_radians()).abs() < 1e-15 && s[1] == s[3]);
    assert!((s[0] - 40f64.to_radians()).abs() < 1e-15 && (s[2] - 12f64.to_radians()).abs() < 1e-15);
}

#[test]
fn validation_takes_its_bounds_and_refuses_past_them() {
    let ok = |c: LearnerConfig| c.validate().unwrap();
    let bad = |c: LearnerConfig, what: &str| assert!(c.validate().unwrap_err().contains(what), "{what}");
    // A renormalisation threshold below 1 divides a layer whenever its largest weight exceeds it.
    ok(LearnerConfig { critic_renorm: 0.999, ..Default::default() });
    ok(LearnerConfig { critic_renorm: 0.0, ..Default::default() });
    bad(LearnerConfig { critic_renorm: -0.001, ..Default::default() }, "critic_renorm");
    let explore =
        |decay: f64| LearnerConfig { exploration: Exploration { decay, ..Default::default() }, ..Default::default() };
    ok(explore(1.0));
    ok(explore(0.0));
    let stuck =
        |enabled, trials| LearnerConfig { stuck: StuckRule { enabled, trials, tolerance: 5 }, ..Default::default() };
    ok(stuck(true, 2));
    bad(stuck(true, 1), "stuck_trials");
    bad(stuck(false, 1), "stuck_trials");
    let forgetting = |forgetting| LearnerConfig {
        model_lqr: learners::ModelLqr { forgetting, ..Default::default() },
        ..Default::default()
    };
    ok(forgetting(1.0));
    ok(forgetting(0.0));
    bad(forgetting(1.5), "rls_forgetting");
    bad(forgetting(-1e-9), "rls_forgetting");
    bad(explore(1.5), "explore_decay");
    bad(explore(-1e-9), "explore_decay");
}

/// With exploration the applied torque is the sign of u plus this step's noise, which the learner
/// keeps (serialized) for the next step's correlated draw.
#[test]
fn the_applied_torque_carries_the_exploration_noise() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp] {
        let exploration = Exploration { sigma: 0.5, ..Default::default() };
        let mut l = learner(LearnerConfig { algorithm, init_range: 0.01, exploration, ..Default::default() });
        let mut flipped = 0;
        for k in 0..200 {
            let rep = l.step(&[0.01 + 0.001 * (k % 5) as f64, 0.1, -0.01, 0.2], 0.0);
            let state = serde_json::to_value(&l).unwrap();
            let inner = state.as_object().unwrap().values().next().unwrap();
            let noise = inner["progress"]["noise"].as_f64().unwrap();
            assert_eq!(rep.tau, sign_torque(rep.u + noise, 0.5), "{algorithm:?}, step {k}");
            assert!(rep.u != 0.0);
            flipped += usize::from(rep.tau.signum() != rep.u.signum());
        }
        assert!(flipped > 20, "{algorithm:?}: the noise decides the torque in {flipped} of 200 steps");
    }
}

/// A step whose actor alone goes non-finite (a huge actor rate toward an objective far away, a
/// tiny critic rate) is rolled back whole: the learner reports it, keeps finite weights and a finite torque.
#[test]
fn a_step_that_diverges_in_the_actor_alone_is_rolled_back() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp] {
        let schedule = Schedule { la0: 1e308, lc0: 1e-12, every: 0, ..Default::default() };
        let mut l = learner(LearnerConfig { algorithm, schedule, uc: 10.0, ta: 0.0, ..Default::default() });
        let mut diverged = 0;
        for k in 0..20 {
            let rep = l.step(&[0.05 * (k % 3) as f64, 0.3, -0.02, 0.4], 0.0);
            diverged += usize::from(rep.diverged);
            assert!(rep.u.is_finite() && rep.j.is_finite() && rep.tau.abs() == 0.5, "{algorithm:?}: {rep:?}");
            assert!(serde_json::to_string(&l.weights()).unwrap().find("null").is_none(), "finite weights");
        }
        assert!(diverged > 0, "{algorithm:?}: the actor's rate makes some step diverge");
        assert_eq!(l.counters().divergences as usize, diverged);
    }
}

/// Every weight, biases included, starts uniform in [-init_range, init_range); without biases the
/// biases are 0 (drawn all the same, so that the weights do not depend on the choice).
#[test]
fn the_initial_weights_lie_in_the_init_range() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp] {
        for biases in [true, false] {
            let l = learner(LearnerConfig { algorithm, init_range: 0.01, biases, ..Default::default() });
            let weights = serde_json::to_value(l.weights().networks.unwrap()).unwrap();
            let (mut values, mut bias_values) = (Vec::new(), Vec::new());
            for part in ["actor", "critic", "model"] {
                let Some(layers) = weights[part].as_object() else { continue };
                for (name, layer) in layers {
                    let into =
                        if name.starts_with('b') || name.starts_with('c') { &mut bias_values } else { &mut values };
                    let flat = layer.as_array().map_or_else(|| vec![layer.clone()], |rows| rows.clone());
                    for v in flat {
                        match v.as_array() {
                            Some(row) => into.extend(row.iter().map(|x| x.as_f64().unwrap())),
                            None => into.push(v.as_f64().unwrap()),
                        }
                    }
                }
            }
            let what = format!("{algorithm:?}, biases {biases}");
            assert!(values.len() > 50 && bias_values.len() > 10, "{what}: {} weights", values.len());
            assert!(values.iter().chain(&bias_values).all(|w| (-0.01..0.01).contains(w)), "{what}");
            assert!(values.iter().any(|w| w.abs() > 0.005), "{what}: spread over the range");
            if biases {
                assert!(bias_values.iter().filter(|b| b.abs() > 0.001).count() > bias_values.len() / 2, "{what}");
            } else {
                assert!(bias_values.iter().all(|b| *b == 0.0), "{what}: {bias_values:?}");
            }
        }
    }
}

/// A weights file saved once a trial has lasted `settle_steps` steps records a settled actor.
#[test]
fn a_weights_file_records_the_actor_settled_from_settle_steps_on() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp] {
        for settle_steps in [3, 0] {
            let mut l = learner(LearnerConfig { algorithm, settle_steps, ..Default::default() });
            for k in 0..5u64 {
                assert_eq!(l.weights().settled, settle_steps > 0 && k >= 3, "{algorithm:?}, {settle_steps}, {k}");
                l.step(&[0.01, 0.1, -0.01, 0.2], 0.0);
            }
        }
    }
}

/// Before its first model, `random_surface` acts by the sign of w . x / input_scale.
#[test]
fn model_lqr_explores_by_its_random_surface_before_its_first_model() {
    let cfg = LearnerConfig {
        algorithm: Algorithm::ModelLqr,
        model_lqr: learners::ModelLqr { explore: LqrExplore::RandomSurface, ..Default::default() },
        ..Default::default()
    };
    let mut l = learner(cfg);
    let s = LearnerConfig::default().input_scale;
    for k in 0..4 {
        let x = [0.1 * k as f64 - 0.15, 0.7, -0.05, -1.3 + k as f64];
        let state = serde_json::to_value(&l).unwrap();
        // One surface per actuator, stored as [column-major entries, rows, columns].
        let w: Vec<f64> = serde_json::from_value(state["ModelLqr"]["surface"][0].clone()).unwrap();
        let expected: f64 = (0..4).map(|i| w[i] * x[i] / s[i]).sum();
        let rep = l.step(&x, 0.0);
        assert!((rep.u - expected).abs() <= 1e-15 * (1.0 + expected.abs()), "{} against {expected}", rep.u);
        assert_eq!(rep.tau, sign_torque(expected, 0.5));
    }
}

/// The weights file counts the completed trials: one per failure, for every learner.
#[test]
fn the_weights_file_counts_the_completed_trials() {
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp, Algorithm::ModelLqr] {
        let mut l = learner(LearnerConfig { algorithm, ..Default::default() });
        assert_eq!(l.weights().trials, 0, "{algorithm:?}");
        for failures in 1..=3 {
            for _ in 0..7 {
                l.step(&X, 0.0);
            }
            l.step(&X, -1.0);
            assert_eq!(l.weights().trials, failures, "{algorithm:?}");
        }
    }
}

/// A system that model_lqr can identify: x(t+1) = A x + b tau, from a state that keeps it excited.
fn lqr_plant(x: &[f64; 4], tau: f64) -> [f64; 4] {
    let a = Matrix4::new(1.0, 0.01, 0.0, 0.0, 0.6, 1.0, -0.1, 0.0, 0.0, 0.0, 1.0, 0.01, -0.6, 0.0, 0.3, 1.0);
    let b = Vector4::new(0.002, 0.36, -0.002, -0.47);
    let next = a * Vector4::from(*x) + b * tau;
    [next[0], next[1], next[2], next[3]]
}

/// Frozen, model_lqr gathers no statistics; learning, one transition a step.
#[test]
fn model_lqr_learns_its_statistics_only_when_learning() {
    for learning in [false, true] {
        let mut l = learner(LearnerConfig { algorithm: Algorithm::ModelLqr, learning, ..Default::default() });
        let mut x = [0.01, 0.0, -0.01, 0.0];
        for _ in 0..20 {
            let rep = l.step(&x, 0.0);
            x = lqr_plant(&x, rep.tau);
        }
        let transitions = l.weights().linear_model.unwrap().transitions;
        assert_eq!(transitions, if learning { 19 } else { 0 }, "learning = {learning}");
    }
}

/// Inside a trial the gain is re-designed every `lqr_every` steps once there is a model.
#[test]
fn model_lqr_redesigns_every_lqr_every_steps() {
    let every = 4;
    let cfg = LearnerConfig {
        algorithm: Algorithm::ModelLqr,
        model_lqr: learners::ModelLqr { every, ..Default::default() },
        ..Default::default()
    };
    let mut l = learner(cfg);
    let mut x = [0.02, 0.0, -0.01, 0.0];
    let mut designs = vec![];
    for _ in 0..40 {
        let rep = l.step(&x, 0.0);
        x = lqr_plant(&x, rep.tau);
        designs.push(l.counters().designs + l.counters().kept_gains);
    }
    let first = designs.iter().position(|&d| d > 0).expect("a first design");
    for (k, pair) in designs[first..].windows(2).enumerate() {
        let due = (k + 1) % every as usize == 0;
        assert_eq!(pair[1] - pair[0], u32::from(due), "step {} after the first design: {designs:?}", k + 1);
    }
}

/// Before its first model, `lqr_explore = random_sign` applies both torques.
#[test]
fn model_lqr_explores_with_both_signs_before_its_first_model() {
    let mut l = learner(LearnerConfig {
        algorithm: Algorithm::ModelLqr,
        learning: false,
        model_lqr: learners::ModelLqr { explore: LqrExplore::RandomSign, ..Default::default() },
        ..Default::default()
    });
    let taus: Vec<f64> = (0..50).map(|_| l.step(&X, 0.0).tau).collect();
    let positive = taus.iter().filter(|&&t| t > 0.0).count();
    assert!(positive > 10 && positive < 40, "{positive} of 50 positive: {taus:?}");
}
