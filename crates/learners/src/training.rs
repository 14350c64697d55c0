//! What ADHDP(lambda) and HDP(lambda) share. The paper: "HDP(lambda) and ADHDP(lambda) have the
//! same update algorithm for the weights of the critic network" — [`TracedCritic`], over the
//! critic's input of either (the scaled state and the action, or the scaled state alone); the inner
//! training loop every network trains in; and [`Progress`], the trial bookkeeping (learning-rate
//! schedule, exploration noise, the stuck rule's history, settling).

use std::collections::VecDeque;

use nalgebra::{SVector, Vector4};
use serde::{Deserialize, Serialize};

use crate::agent::{Counters, StepReport};
use crate::config::{CriticRule, FailureValue, LearnerConfig, StopRule, TraceCycles, TraceKind};
use crate::net::{Actor, ActorPass, Critic, CriticPass};
use crate::rng::LearnerRng;

/// The offline forward view keeps at most this many of a trial's last steps: older ones carry
/// gamma^20000 of the failure, nothing.
const MAX_RECORD: usize = 20_000;

/// A critic over `I` inputs with its eligibility trace and its memory of the previous step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TracedCritic<const N: usize, const I: usize> {
    pub net: Critic<N, I>,
    /// The eligibility trace e(t-1) of eq. 20.
    pub trace: Critic<N, I>,
    /// J(t-1), or None at a trial's first step.
    pub j_prev: Option<f64>,
    /// The critic's input at the previous step, for the temporal-difference rule; None at a
    /// trial's first step.
    pub prev_input: Option<SVector<f64, I>>,
    /// The trial's critic inputs, for the offline forward view.
    pub record: VecDeque<SVector<f64, I>>,
}

impl<const N: usize, const I: usize> TracedCritic<N, I> {
    pub fn new(net: Critic<N, I>) -> Self {
        Self { net, trace: Critic::zeros(), j_prev: None, prev_input: None, record: VecDeque::new() }
    }

    /// Forgets the trial: the trace, J(t-1), the previous input and the record.
    pub fn clear(&mut self) {
        self.trace = Critic::zeros();
        self.j_prev = None;
        self.prev_input = None;
        self.record.clear();
    }

    /// Trains on e_c at this step's critic input `input` (needs J(t-1)): the rule of
    /// `critic_rule`. Returns the critic's pass at `input` after training, when the rule computed
    /// it (None with the temporal-difference rule or a terminal zero value).
    pub fn train(
        &mut self,
        cfg: &LearnerConfig,
        lr_c: f64,
        input: &SVector<f64, I>,
        r: f64,
        failure: bool,
        rep: &mut StepReport,
    ) -> Option<CriticPass<N, I>> {
        let j_prev = self.j_prev?;
        match (cfg.critic_rule, self.prev_input) {
            (CriticRule::TemporalDifference, Some(prev)) => {
                self.train_td(cfg, lr_c, input, &prev, r, failure, rep);
                None
            }
            _ => self.train_through_current(cfg, lr_c, input, r, j_prev, failure, rep),
        }
    }

    /// The paper's rule: the gradient of e_c = r + gamma J(t) - J(t-1) through J(t), along
    /// e(t) = gamma lambda e(t-1) + dJ(t)/dWc.
    #[allow(clippy::too_many_arguments)]
    fn train_through_current(
        &mut self,
        cfg: &LearnerConfig,
        lr_c: f64,
        input: &SVector<f64, I>,
        r: f64,
        j_prev: f64,
        failure: bool,
        rep: &mut StepReport,
    ) -> Option<CriticPass<N, I>> {
        let (act, gamma) = (cfg.activation, cfg.gamma);
        let decay = gamma * cfg.lambda;
        let terminal_zero = failure && cfg.failure_value == FailureValue::Zero;
        let step_gain = if cfg.gamma_in_critic_gradient { gamma } else { 1.0 };
        // J(t) at the current critic weights, and dJ(t)/dWc only for cycles that run.
        let value = |critic: &Critic<N, I>| if terminal_zero { None } else { Some(critic.evaluate(act, *input)) };
        let gradient = |critic: &Critic<N, I>, pass: &Option<CriticPass<N, I>>| {
            pass.as_ref().map_or_else(Critic::zeros, |p| critic.gradient(p))
        };
        let mut pass = value(&self.net);
        let j_of = |pass: &Option<CriticPass<N, I>>| pass.as_ref().map_or(0.0, |p| p.j);
        let mut grad = gradient(&self.net, &pass);
        // e(t) = gamma lambda e(t-1) + dJ(t)/dWc; with lambda = 0 exactly the gradient.
        let (decayed, trace) = advance_trace(&mut self.trace, decay, &grad, cfg.trace_kind, lr_c);
        let e_c = r + gamma * j_of(&pass) - j_prev;
        let critic = &mut self.net;
        (rep.e_c, rep.critic_cycles) = train_until(cfg.stop_rule, cfg.nc, cfg.tc, e_c, |cycle, e_c| {
            if cycle > 0 && cfg.trace_cycles != TraceCycles::Frozen {
                grad = gradient(critic, &pass);
            }
            move_critic(critic, cfg, -lr_c * e_c * step_gain, cycle, [&trace, &grad, &decayed], decay);
            pass = value(critic);
            r + gamma * j_of(&pass) - j_prev
        });
        self.trace = trace;
        pass
    }

    /// The temporal-difference critic: J(t-1) = critic(previous input) moves toward
    /// r(t) + gamma J(t) along e(t-1) = gamma lambda e(t-2) + dJ(t-1)/dWc. J(t) is the critic at
    /// this step's input, or 0 at a failure with `FailureValue::Zero`; it is a target, not
    /// differentiated (semi-gradient TD).
    #[allow(clippy::too_many_arguments)]
    fn train_td(
        &mut self,
        cfg: &LearnerConfig,
        lr_c: f64,
        input: &SVector<f64, I>,
        prev: &SVector<f64, I>,
        r: f64,
        failure: bool,
        rep: &mut StepReport,
    ) {
        let (act, gamma) = (cfg.activation, cfg.gamma);
        let decay = gamma * cfg.lambda;
        let terminal_zero = failure && cfg.failure_value == FailureValue::Zero;
        let target =
            |critic: &Critic<N, I>| r + if terminal_zero { 0.0 } else { gamma * critic.evaluate(act, *input).j };
        let mut pass = self.net.evaluate(act, *prev);
        let mut grad = self.net.gradient(&pass);
        let (decayed, trace) = advance_trace(&mut self.trace, decay, &grad, cfg.trace_kind, lr_c);
        let delta = target(&self.net) - pass.j;
        let critic = &mut self.net;
        let (delta, cycles) = train_until(cfg.stop_rule, cfg.nc, cfg.tc, delta, |cycle, delta| {
            if cycle > 0 && cfg.trace_cycles != TraceCycles::Frozen {
                grad = critic.gradient(&pass);
            }
            move_critic(critic, cfg, lr_c * delta, cycle, [&trace, &grad, &decayed], decay);
            pass = critic.evaluate(act, *prev);
            target(critic) - pass.j
        });
        self.trace = trace;
        (rep.e_c, rep.critic_cycles) = (delta, cycles);
    }

    /// The forward view offline (eq. 17-18): at a failure with reward `r`, the recorded trial's
    /// critic values are fitted to their lambda-returns, last step first, `passes` times.
    pub fn fit_forward_view(&mut self, cfg: &LearnerConfig, r: f64) {
        let (act, gamma, lambda) = (cfg.activation, cfg.gamma, cfg.lambda);
        let fv = cfg.forward_view;
        for _ in 0..fv.passes {
            // G for the last recorded step: its successor is the failure, a terminal 0 value.
            let mut g_next = r;
            let mut j_next = 0.0;
            for (k, input) in self.record.iter().enumerate().rev() {
                let target =
                    if k + 1 == self.record.len() { r } else { gamma * ((1.0 - lambda) * j_next + lambda * g_next) };
                let pass = self.net.evaluate(act, *input);
                let grad = self.net.gradient(&pass);
                self.net.add_scaled(fv.rate * (target - pass.j), &grad, cfg.biases);
                if cfg.critic_renorm > 0.0 {
                    self.net.renormalize(cfg.critic_renorm);
                }
                g_next = target;
                j_next = pass.j;
            }
        }
        self.record.clear();
    }

    /// At the end of a step that did not fail: J(t) becomes J(t-1) and `input` the previous
    /// input (both forgotten after a rolled-back step), and the forward view records `input`.
    pub fn remember(&mut self, cfg: &LearnerConfig, j: f64, input: SVector<f64, I>, diverged: bool) {
        self.j_prev = if diverged { None } else { Some(j) };
        self.prev_input = if diverged { None } else { Some(input) };
        if cfg.forward_view.enabled && cfg.learning {
            if self.record.len() == MAX_RECORD {
                self.record.pop_front();
            }
            self.record.push_back(input);
        }
    }
}

/// A learner's bookkeeping over trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    pub lr_c: f64,
    pub lr_a: f64,
    /// Steps since the schedule (re)started.
    schedule_steps: u64,
    /// 1 for the first trial.
    pub trial: u32,
    /// Non-failure steps in the current trial: equals the plant's trial length at the failure.
    pub trial_steps: u64,
    /// Lengths of the most recent failed trials, for the stuck rule.
    recent_failures: VecDeque<u64>,
    pub counters: Counters,
    /// Exploration: the correlated noise n(t) and the current sigma.
    noise: f64,
    explore_sigma: f64,
    /// The actor is settled (`settle_steps`) until the next failure.
    pub settled: bool,
}

/// What ADHDP(λ) and HDP(λ) start from: the learner's stream seeded with `cfg.seed`, and the
/// actor and the critic drawn from it in that order (HDP(λ) then draws its model network).
pub fn fresh_networks<const N: usize, const I: usize>(
    cfg: &LearnerConfig,
) -> (LearnerRng, Actor<N>, TracedCritic<N, I>) {
    debug_assert_eq!(cfg.n_hidden, N);
    let mut rng = LearnerRng::from_seed(cfg.seed);
    let (actor, critic) = random_networks(&mut rng, cfg);
    (rng, actor, TracedCritic::new(critic))
}

/// An actor and a critic with random weights, drawn in that order: at the start and at each
/// re-initialisation of the stuck rule.
pub fn random_networks<const N: usize, const I: usize>(
    rng: &mut LearnerRng,
    cfg: &LearnerConfig,
) -> (Actor<N>, Critic<N, I>) {
    let actor = Actor::random(rng, cfg.init_range, cfg.biases);
    (actor, Critic::random(rng, cfg.init_range, cfg.biases))
}

impl Progress {
    pub fn new(cfg: &LearnerConfig) -> Self {
        Self {
            lr_c: cfg.schedule.lc0,
            lr_a: cfg.schedule.la0,
            schedule_steps: 0,
            trial: 1,
            trial_steps: 0,
            recent_failures: VecDeque::new(),
            counters: Counters::default(),
            noise: 0.0,
            explore_sigma: cfg.exploration.sigma,
            settled: false,
        }
    }

    /// The start of a network learner's step: the scaled state, the report of the reward with
    /// whether the actor is settled, and this step's exploration noise (none at a failure).
    pub fn begin_step(
        &mut self,
        cfg: &LearnerConfig,
        rng: &mut LearnerRng,
        x: &[f64],
        r: f64,
    ) -> (Vector4<f64>, StepReport, f64) {
        let mut rep = StepReport::of_reward(r);
        let noise = if rep.failure { 0.0 } else { self.draw_noise(cfg, rng) };
        rep.settled = self.settle(cfg);
        (cfg.scaled_state(x), rep, noise)
    }

    /// Draws this step's exploration noise (nothing is drawn when sigma is 0 or learning is off).
    pub fn draw_noise(&mut self, cfg: &LearnerConfig, rng: &mut LearnerRng) -> f64 {
        let e = cfg.exploration;
        if !cfg.learning || self.explore_sigma == 0.0 {
            return 0.0;
        }
        self.noise = e.rho * self.noise + self.explore_sigma * (1.0 - e.rho * e.rho).sqrt() * rng.unit_variance();
        self.noise
    }

    /// Whether the actor is settled now, at the start of a step: the trial has lasted
    /// `settle_steps` steps, or the learner was settled and has not failed since.
    pub fn settle(&mut self, cfg: &LearnerConfig) -> bool {
        if cfg.settle_steps > 0 && self.trial_steps >= cfg.settle_steps {
            self.settled = true;
        }
        self.settled
    }

    /// Whether a weights file saved now records a settled actor.
    pub fn settled_now(&self, cfg: &LearnerConfig) -> bool {
        self.settled || (cfg.settle_steps > 0 && self.trial_steps >= cfg.settle_steps)
    }

    /// A weights file's `settled`, loaded: it holds unless settling is off.
    pub fn load_settled(&mut self, cfg: &LearnerConfig, settled: bool) {
        self.settled = settled && cfg.settle_steps > 0;
    }

    /// After a step that did not fail: the trial goes on and the schedule moves.
    pub fn stepped(&mut self, cfg: &LearnerConfig) {
        self.trial_steps += 1;
        self.schedule_steps += 1;
        let s = cfg.schedule;
        if s.due(self.schedule_steps) {
            self.lr_c = s.next(self.lr_c);
            self.lr_a = s.next(self.lr_a);
        }
    }

    /// At a failure: the stuck rule's verdict (true: re-initialise every network now), then the
    /// next trial starts.
    pub fn end_trial(&mut self, cfg: &LearnerConfig, rep: &mut StepReport) -> bool {
        let stuck = cfg.stuck;
        let mut reinitialize = false;
        if stuck.enabled {
            self.recent_failures.push_back(self.trial_steps);
            while self.recent_failures.len() > stuck.trials as usize {
                self.recent_failures.pop_front();
            }
            let (lo, hi) = self.recent_failures.iter().fold((u64::MAX, 0), |(lo, hi), &n| (lo.min(n), hi.max(n)));
            if self.recent_failures.len() == stuck.trials as usize && hi - lo <= stuck.tolerance {
                self.recent_failures.clear();
                self.counters.reinitializations += 1;
                rep.reinitialized = true;
                reinitialize = true;
            }
        }
        self.settled = false;
        self.noise = 0.0;
        self.explore_sigma *= cfg.exploration.decay;
        self.trial += 1;
        self.trial_steps = 0;
        if cfg.schedule.reset_each_trial {
            self.lr_c = cfg.schedule.lc0;
            self.lr_a = cfg.schedule.la0;
            self.schedule_steps = 0;
        }
        reinitialize
    }
}

/// The [`crate::Agent`] accessors of a learner whose fields `cfg` and `progress` hold its
/// configuration and bookkeeping.
macro_rules! progress_accessors {
    () => {
        fn config(&self) -> &LearnerConfig {
            &self.cfg
        }
        fn trial(&self) -> u32 {
            self.progress.trial
        }
        fn trial_steps(&self) -> u64 {
            self.progress.trial_steps
        }
        fn counters(&self) -> Counters {
            self.progress.counters
        }
        fn learning_rates(&self) -> (f64, f64) {
            (self.progress.lr_c, self.progress.lr_a)
        }
        fn set_learning(&mut self, on: bool) {
            self.cfg.learning = on;
        }
    };
}
pub(crate) use progress_accessors;

/// Decays the trace and takes in this step's gradient as `kind` says: returns (gamma lambda e(t-1),
/// e(t)), leaving zeros behind. With lambda = 0, e(t) is exactly the gradient for every kind, so
/// that ADHDP is reproduced bit for bit. `lr_c` is the dutch trace's step size.
fn advance_trace<const N: usize, const I: usize>(
    trace: &mut Critic<N, I>,
    decay: f64,
    grad: &Critic<N, I>,
    kind: TraceKind,
    lr_c: f64,
) -> (Critic<N, I>, Critic<N, I>) {
    let mut decayed = std::mem::replace(trace, Critic::zeros());
    if decay == 0.0 {
        return (decayed, grad.clone());
    }
    decayed.scale(decay);
    let mut next = decayed.clone();
    match kind {
        TraceKind::Accumulating => next.add_scaled(1.0, grad, true),
        TraceKind::Replacing => next.keep_larger(grad),
        TraceKind::Dutch => next.add_scaled(1.0 - lr_c * decayed.dot(grad), grad, true),
    }
    (decayed, next)
}

/// The inner loop every network trains in: while fewer than `max` cycles ran and the error `e`
/// has not passed `threshold` under the stop rule, `cycle(k, e)` makes update k and returns the new
/// error; a non-finite error ends the loop. Returns the last error and the cycles run.
pub fn train_until(
    stop: StopRule,
    max: u32,
    threshold: f64,
    mut e: f64,
    mut cycle: impl FnMut(u32, f64) -> f64,
) -> (f64, u32) {
    let mut cycles = 0;
    while cycles < max && !stop.done(e, threshold) {
        e = cycle(cycles, e);
        cycles += 1;
        if !e.is_finite() {
            break;
        }
    }
    (e, cycles)
}

/// One critic cycle's weight change `k * direction`, the direction (from [trace, gradient, decayed
/// trace]) chosen by `trace_cycles`, then Si & Wang's renormalisation.
fn move_critic<const N: usize, const I: usize>(
    critic: &mut Critic<N, I>,
    cfg: &LearnerConfig,
    k: f64,
    cycle: u32,
    [trace, grad, decayed]: [&Critic<N, I>; 3],
    decay: f64,
) {
    match (cfg.trace_cycles, cycle) {
        (_, 0) | (TraceCycles::Frozen, _) => critic.add_scaled(k, trace, cfg.biases),
        (TraceCycles::FirstCycleOnly, _) => critic.add_scaled(k, grad, cfg.biases),
        (TraceCycles::Refresh, _) if decay == 0.0 => critic.add_scaled(k, grad, cfg.biases),
        (TraceCycles::Refresh, _) => critic.add_scaled_sum(k, grad, decayed, cfg.biases),
    }
    if cfg.critic_renorm > 0.0 {
        critic.renormalize(cfg.critic_renorm);
    }
}

/// One move of the actor: `scale` times its gradient at `pass` (the input `xs`) added to its
/// weights, then the renormalization `actor_renorm` asks for. Returns its pass at `xs` after.
pub fn move_actor<const N: usize>(
    cfg: &LearnerConfig,
    actor: &mut Actor<N>,
    scale: f64,
    pass: &ActorPass<N>,
    xs: &Vector4<f64>,
) -> ActorPass<N> {
    let grad = actor.gradient(pass, xs);
    actor.add_scaled(scale, &grad, cfg.biases);
    if cfg.actor_renorm > 0.0 {
        actor.renormalize(cfg.actor_renorm);
    }
    actor.forward(cfg.activation, xs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{CriticRule, FailureValue, StuckRule, TraceKind};

    /// The exploration noise follows n(t) = rho n(t-1) + sigma sqrt(1 - rho^2) w(t), w from the
    /// learner's unit-variance draws.
    #[test]
    fn the_exploration_noise_is_the_correlated_process_it_is_documented_as() {
        let cfg = LearnerConfig {
            exploration: crate::config::Exploration { sigma: 0.3, rho: 0.8, decay: 1.0 },
            ..LearnerConfig::default()
        };
        let mut progress = Progress::new(&cfg);
        let (mut rng, mut twin) = (LearnerRng::from_seed(3), LearnerRng::from_seed(3));
        let mut n = 0.0;
        for _ in 0..5 {
            n = 0.8 * n + 0.3 * (1.0f64 - 0.8 * 0.8).sqrt() * twin.unit_variance();
            assert_eq!(progress.draw_noise(&cfg, &mut rng), n);
        }
    }

    /// Eq. 11 on the learner's own critic: over a trial with the weights held at W0 (offline
    /// updating), the temporal-difference critic's updates along its trace, summed (the backward
    /// view, eq. 19-20: lr delta(t) e(t-1)), equal the forward view's, lr (G(t) - J(t)) dJ(t)/dW with
    /// the lambda-returns G of eq. 6-7, computed here from the same network.
    #[test]
    fn eq_11_holds_for_the_learners_own_temporal_difference_critic() {
        for (lambda, gamma) in [(0.85, 0.85), (0.0, 0.9), (1.0, 0.95), (0.4, 1.0)] {
            let cfg = LearnerConfig {
                critic_rule: CriticRule::TemporalDifference,
                trace_kind: TraceKind::Accumulating,
                failure_value: FailureValue::Zero,
                nc: 1,
                tc: 0.0,
                critic_renorm: 0.0,
                biases: true,
                lambda,
                gamma,
                ..LearnerConfig::default()
            };
            let act = cfg.activation;
            let mut rng = LearnerRng::from_seed(5);
            let w0 = Critic::<6, 5>::random(&mut rng, 1.0, true);
            let n = 30;
            let inputs: Vec<SVector<f64, 5>> = (0..n).map(|_| SVector::from_fn(|_, _| rng.symmetric_unit())).collect();
            // r(t) arrives with input t; the last step is the failure, a terminal state of value 0.
            let rewards: Vec<f64> =
                (0..n).map(|t| if t + 1 == n { -1.0 } else { 0.2 * rng.symmetric_unit() }).collect();
            let lr = 0.1;
            let mut critic = TracedCritic::new(w0.clone());
            let mut backward = Critic::<6, 5>::zeros();
            for t in 0..n {
                let failure = t + 1 == n;
                critic.train(&cfg, lr, &inputs[t], rewards[t], failure, &mut StepReport::default());
                backward.add_scaled(1.0, &critic.net, true);
                backward.add_scaled(-1.0, &w0, true);
                critic.net = w0.clone();
                if !failure {
                    critic.remember(&cfg, w0.evaluate(act, inputs[t]).j, inputs[t], false);
                }
            }
            let values: Vec<f64> = inputs.iter().map(|x| w0.evaluate(act, *x).j).collect();
            let mut forward = Critic::<6, 5>::zeros();
            // G(t) = r(t+1) + gamma ((1 - lambda) J(t+1) + lambda G(t+1)), J and G of the terminal 0.
            let (mut g_next, mut j_next) = (0.0, 0.0);
            for t in (0..n - 1).rev() {
                let g = rewards[t + 1] + gamma * ((1.0 - lambda) * j_next + lambda * g_next);
                let pass = w0.evaluate(act, inputs[t]);
                forward.add_scaled(lr * (g - pass.j), &w0.gradient(&pass), true);
                (g_next, j_next) = (g, values[t]);
            }
            let scale = forward.dot(&forward).sqrt();
            let mut difference = backward.clone();
            difference.add_scaled(-1.0, &forward, true);
            let error = difference.dot(&difference).sqrt() / scale;
            assert!(scale > 1e-3 && error < 1e-12, "lambda {lambda}, gamma {gamma}: relative difference {error:e}");
        }
    }

    /// The stuck rule compares the last `stuck_trials` failed trials: lengths within
    /// `stuck_tolerance` steps of each other (the spread equal to it included) re-initialise, one
    /// step more does not.
    #[test]
    fn the_stuck_rule_fires_exactly_up_to_its_tolerance() {
        let cfg =
            LearnerConfig { stuck: StuckRule { enabled: true, trials: 3, tolerance: 5 }, ..LearnerConfig::default() };
        let fires = |lengths: &[u64]| {
            let mut progress = Progress::new(&cfg);
            lengths
                .iter()
                .map(|&n| {
                    progress.trial_steps = n;
                    progress.end_trial(&cfg, &mut StepReport::default())
                })
                .collect::<Vec<bool>>()
        };
        assert_eq!(fires(&[100, 105, 102]), [false, false, true], "a spread of 5 is within a tolerance of 5");
        assert_eq!(fires(&[100, 106, 102]), [false, false, false], "a spread of 6 is not");
        assert_eq!(fires(&[7, 7]), [false, false], "two trials do not make three");
        // After firing, the history starts afresh; the fourth trial is compared with the three
        // before it only.
        assert_eq!(fires(&[50, 50, 50, 50, 50, 50]), [false, false, true, false, false, true]);
        assert_eq!(fires(&[10, 200, 200, 203]), [false, false, false, true], "only the last three count");
    }
}
