//! One ADHDP(lambda) learner: the two networks, the critic's eligibility trace, the learning-rate
//! schedule and the trial bookkeeping, advanced one time step at a time.
//!
//! At each time step t the learner receives x(t) and r(t) (r = -1 marks a failure) and:
//! 1. evaluates u(t) = actor(x(t)) and J(t) = critic(x(t), u(t));
//! 2. trains the critic on e_c(t) = r(t) + gamma J(t) - J(t-1) (eq. 1), for at most N_c cycles,
//!    along the trace e(t) = gamma lambda e(t-1) + dJ(t)/dWc (eq. 19-20, see [`TraceCycles`]);
//! 3. trains the actor on e_a(t) = J(t) - U_c through dJ/du (eq. 3 and 5), for at most N_a
//!    cycles;
//! 4. recomputes u(t) and J(t) with the new weights; u(t) drives the plant over [t, t + h], and
//!    J(t) is the J(t-1) of the next step.
//!
//! At a failure the critic does its terminal update (no actor training: the action at a failed
//! state is never applied), the trace is cleared, and the next step is the first of a new trial,
//! where no J(t-1) exists and nothing is trained. The weights are kept across trials.

use std::collections::VecDeque;

use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

use crate::config::{
    ActorRule, CriticAction, CriticRule, FailureValue, LearnerConfig, StopRule, TraceCycles, TraceKind,
};
use crate::net::{Actor, ActorPass, Critic, CriticPass};
use crate::rng::LearnerRng;

/// What one step did and produced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// Action network output after training, in (-1, 1).
    pub u: f64,
    /// Bang-bang torque: +tau_max if u > 0, else -tau_max.
    pub tau: f64,
    /// Critic output J(t) after training.
    pub j: f64,
    /// Critic error after the last critic cycle (0 when the critic was not trained).
    pub e_c: f64,
    /// Actor error after the last actor cycle (0 when the actor was not trained).
    pub e_a: f64,
    pub critic_cycles: u32,
    pub actor_cycles: u32,
    /// This step was a failure: it ended a trial.
    pub failure: bool,
    /// The stuck rule re-initialised the weights at this failure.
    pub reinitialized: bool,
    /// Training produced non-finite values; the weights of the start of the step were restored.
    pub diverged: bool,
}

/// What the networks say at a state, without training: for diagnosis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    /// Actor output u(x).
    pub u: f64,
    /// J(x, u) with the critic's action input for u (no exploration).
    pub j: f64,
    /// dJ/du there: the direction the gradient actor rule moves u.
    pub d_j_d_u: f64,
    /// J(x, +1) and J(x, -1): the comparison the compare actor rule follows.
    pub j_plus: f64,
    pub j_minus: f64,
}

/// Counters over a learner's life.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    pub steps: u64,
    pub reinitializations: u32,
    pub divergences: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Learner<const N: usize> {
    cfg: LearnerConfig,
    actor: Actor<N>,
    critic: Critic<N>,
    /// The eligibility trace e(t-1) of eq. 20.
    trace: Critic<N>,
    /// J(t-1), or None at a trial's first step.
    j_prev: Option<f64>,
    /// The critic's input (scaled x(t-1), u(t-1)) at the previous step, for the
    /// temporal-difference rule; None at a trial's first step.
    prev_input: Option<(Vector4<f64>, f64)>,
    lr_c: f64,
    lr_a: f64,
    /// Steps since the schedule (re)started.
    schedule_steps: u64,
    /// 1 for the first trial.
    trial: u32,
    /// Non-failure steps in the current trial: equals the plant's trial length at the failure.
    trial_steps: u64,
    /// Lengths of the most recent failed trials, for the stuck rule.
    recent_failures: VecDeque<u64>,
    rng: LearnerRng,
    counters: Counters,
    /// Exploration: the correlated noise n(t) and the current sigma.
    #[serde(default)]
    noise: f64,
    #[serde(default)]
    explore_sigma: f64,
    /// The trial's critic inputs (scaled x, critic action), for the offline forward view.
    #[serde(default)]
    record: VecDeque<(Vector4<f64>, f64)>,
}

/// The offline forward view keeps at most this many of a trial's last steps: older ones carry
/// gamma^20000 of the failure, nothing.
const MAX_RECORD: usize = 20_000;

impl<const N: usize> Learner<N> {
    /// A learner with fresh random weights. `cfg` must be valid and have `n_hidden == N`.
    pub fn new(cfg: LearnerConfig) -> Self {
        debug_assert_eq!(cfg.n_hidden, N);
        let mut rng = LearnerRng::from_seed(cfg.seed);
        let actor = Actor::random(&mut rng, cfg.init_range, cfg.biases);
        let critic = Critic::random(&mut rng, cfg.init_range, cfg.biases);
        Self {
            actor,
            critic,
            trace: Critic::zeros(),
            j_prev: None,
            prev_input: None,
            lr_c: cfg.schedule.lc0,
            lr_a: cfg.schedule.la0,
            schedule_steps: 0,
            trial: 1,
            trial_steps: 0,
            recent_failures: VecDeque::new(),
            rng,
            counters: Counters::default(),
            noise: 0.0,
            explore_sigma: cfg.exploration.sigma,
            record: VecDeque::new(),
            cfg,
        }
    }

    pub fn config(&self) -> &LearnerConfig {
        &self.cfg
    }
    pub fn actor(&self) -> &Actor<N> {
        &self.actor
    }
    pub fn critic(&self) -> &Critic<N> {
        &self.critic
    }
    pub fn trial(&self) -> u32 {
        self.trial
    }
    pub fn trial_steps(&self) -> u64 {
        self.trial_steps
    }
    pub fn counters(&self) -> Counters {
        self.counters
    }
    /// (l_c, l_a) for the next step.
    pub fn learning_rates(&self) -> (f64, f64) {
        (self.lr_c, self.lr_a)
    }

    /// Switches training on or off; the weights are kept either way.
    pub fn set_learning(&mut self, on: bool) {
        self.cfg.learning = on;
    }

    /// Replaces the weights (from a weights file) and starts the next step as a trial's first.
    pub fn set_weights(&mut self, actor: Actor<N>, critic: Critic<N>) {
        self.actor = actor;
        self.critic = critic;
        self.trace = Critic::zeros();
        self.j_prev = None;
        self.prev_input = None;
        self.record.clear();
    }

    fn scaled(&self, x: &[f64; 4]) -> Vector4<f64> {
        let s = &self.cfg.input_scale;
        Vector4::new(x[0] / s[0], x[1] / s[1], x[2] / s[2], x[3] / s[3])
    }

    fn torque(&self, u: f64) -> f64 {
        if u > 0.0 { self.cfg.tau_max } else { -self.cfg.tau_max }
    }

    /// The critic's action input for actor output `u` with exploration noise `noise`.
    fn critic_u(&self, u: f64, noise: f64) -> f64 {
        critic_input(self.cfg.critic_action, u, noise)
    }

    /// Draws this step's exploration noise (nothing is drawn when sigma is 0).
    fn draw_noise(&mut self) -> f64 {
        let e = self.cfg.exploration;
        if !self.cfg.learning || self.explore_sigma == 0.0 {
            return 0.0;
        }
        self.noise = e.rho * self.noise + self.explore_sigma * (1.0 - e.rho * e.rho).sqrt() * self.rng.unit_variance();
        self.noise
    }

    /// The action for a state without any learning or bookkeeping.
    pub fn act(&self, x: &[f64; 4]) -> (f64, f64) {
        let u = self.actor.forward(self.cfg.activation, &self.scaled(x)).u;
        (u, self.torque(u))
    }

    /// The networks at state `x`, untouched.
    pub fn probe(&self, x: &[f64; 4]) -> Probe {
        let act = self.cfg.activation;
        let xs = self.scaled(x);
        let u = self.actor.forward(act, &xs).u;
        let pass = self.critic.forward(act, &xs, self.critic_u(u, 0.0));
        Probe {
            u,
            j: pass.j,
            d_j_d_u: self.critic.d_j_d_u(&pass),
            j_plus: self.critic.forward(act, &xs, 1.0).j,
            j_minus: self.critic.forward(act, &xs, -1.0).j,
        }
    }

    /// One time step with state `x` (rad, rad/s) and reward `r` (0, or -1 at a failure).
    pub fn step(&mut self, x: &[f64; 4], r: f64) -> StepReport {
        let xs = self.scaled(x);
        let failure = r < 0.0;
        let learning = self.cfg.learning;
        let backup = learning.then(|| (self.actor.clone(), self.critic.clone()));
        let mut rep = StepReport { failure, ..StepReport::default() };
        let act = self.cfg.activation;
        let noise = if failure { 0.0 } else { self.draw_noise() };
        // Passes are pure functions of the weights and the input, so each one computed at the
        // weights as they are is reused rather than recomputed (the same bits, fewer passes).
        let actor_pass = self.actor.forward(act, &xs);
        let u0 = self.critic_u(actor_pass.u, noise);
        let mut end = (actor_pass.u, None);
        if learning {
            if let Some(j_prev) = self.j_prev {
                let critic_pass = match (self.cfg.critic_rule, self.prev_input) {
                    (CriticRule::TemporalDifference, Some((x_prev, u_prev))) => {
                        self.train_critic_td(&xs, u0, &x_prev, u_prev, r, failure, &mut rep);
                        None
                    }
                    _ => self.train_critic(&xs, u0, r, j_prev, failure, &mut rep),
                };
                if !failure {
                    end = self.train_actor(&xs, noise, &mut rep, actor_pass, critic_pass);
                }
            }
            if failure && self.cfg.forward_view.enabled {
                self.fit_forward_view(r);
            }
        }
        rep.u = end.0;
        rep.j = match end.1 {
            Some(j) => j,
            None => self.critic.forward(act, &xs, self.critic_u(rep.u, noise)).j,
        };
        let finite = rep.j.is_finite() && self.actor.is_finite() && self.critic.is_finite() && self.trace.is_finite();
        if !finite {
            let (actor, critic) = backup.expect("only training can produce non-finite values");
            self.actor = actor;
            self.critic = critic;
            self.trace = Critic::zeros();
            rep.u = self.actor.forward(act, &xs).u;
            rep.j = self.critic.forward(act, &xs, self.critic_u(rep.u, noise)).j;
            rep.diverged = true;
            self.counters.divergences += 1;
        }
        self.counters.steps += 1;
        if failure {
            self.end_trial(&mut rep);
        } else {
            self.j_prev = if rep.diverged { None } else { Some(rep.j) };
            let input = (xs, self.critic_u(rep.u, noise));
            self.prev_input = if rep.diverged { None } else { Some(input) };
            if self.cfg.forward_view.enabled && learning {
                if self.record.len() == MAX_RECORD {
                    self.record.pop_front();
                }
                self.record.push_back(input);
            }
            self.trial_steps += 1;
            self.schedule_steps += 1;
            let s = self.cfg.schedule;
            if s.due(self.schedule_steps) {
                self.lr_c = s.next(self.lr_c);
                self.lr_a = s.next(self.lr_a);
            }
        }
        rep.tau = self.torque(rep.u + noise);
        rep
    }

    /// Returns the critic's pass at (x(t), u) at its weights after training (None with a terminal
    /// zero value).
    fn train_critic(
        &mut self,
        xs: &Vector4<f64>,
        u: f64,
        r: f64,
        j_prev: f64,
        failure: bool,
        rep: &mut StepReport,
    ) -> Option<CriticPass<N>> {
        let cfg = &self.cfg;
        let (act, gamma) = (cfg.activation, cfg.gamma);
        let decay = gamma * cfg.lambda;
        let terminal_zero = failure && cfg.failure_value == FailureValue::Zero;
        let step_gain = if cfg.gamma_in_critic_gradient { gamma } else { 1.0 };
        // J(t) at the current critic weights, and dJ(t)/dWc only for cycles that run.
        let value = |critic: &Critic<N>| if terminal_zero { None } else { Some(critic.forward(act, xs, u)) };
        let gradient = |critic: &Critic<N>, pass: &Option<CriticPass<N>>| {
            pass.as_ref().map_or_else(Critic::zeros, |p| critic.gradient(p))
        };
        let mut pass = value(&self.critic);
        let j_of = |pass: &Option<CriticPass<N>>| pass.as_ref().map_or(0.0, |p| p.j);
        let mut grad = gradient(&self.critic, &pass);
        // e(t) = gamma lambda e(t-1) + dJ(t)/dWc; with lambda = 0 exactly the gradient.
        let (decayed, trace) = advance_trace(&mut self.trace, decay, &grad, cfg.trace_kind, self.lr_c);
        let e_c = r + gamma * j_of(&pass) - j_prev;
        let (lr_c, critic) = (self.lr_c, &mut self.critic);
        let (e_c, cycles) = train_until(cfg.stop_rule, cfg.nc, cfg.tc, e_c, |cycle, e_c| {
            if cycle > 0 && cfg.trace_cycles != TraceCycles::Frozen {
                grad = gradient(critic, &pass);
            }
            move_critic(critic, cfg, -lr_c * e_c * step_gain, cycle, [&trace, &grad, &decayed], decay);
            pass = value(critic);
            r + gamma * j_of(&pass) - j_prev
        });
        self.trace = trace;
        rep.e_c = e_c;
        rep.critic_cycles = cycles;
        pass
    }

    /// The temporal-difference critic: J(t-1) = critic(x(t-1), u(t-1)) moves toward
    /// r(t) + gamma J(t) along e(t-1) = gamma lambda e(t-2) + dJ(t-1)/dWc. J(t) is the critic at
    /// (x(t), u(t)), or 0 at a failure with `FailureValue::Zero`; it is a target, not
    /// differentiated (semi-gradient TD).
    #[allow(clippy::too_many_arguments)]
    fn train_critic_td(
        &mut self,
        xs: &Vector4<f64>,
        u: f64,
        x_prev: &Vector4<f64>,
        u_prev: f64,
        r: f64,
        failure: bool,
        rep: &mut StepReport,
    ) {
        let cfg = &self.cfg;
        let (act, gamma) = (cfg.activation, cfg.gamma);
        let decay = gamma * cfg.lambda;
        let terminal_zero = failure && cfg.failure_value == FailureValue::Zero;
        let target = |critic: &Critic<N>| r + if terminal_zero { 0.0 } else { gamma * critic.forward(act, xs, u).j };
        let mut pass = self.critic.forward(act, x_prev, u_prev);
        let mut grad = self.critic.gradient(&pass);
        let (decayed, trace) = advance_trace(&mut self.trace, decay, &grad, cfg.trace_kind, self.lr_c);
        let delta = target(&self.critic) - pass.j;
        let (lr_c, critic) = (self.lr_c, &mut self.critic);
        let (delta, cycles) = train_until(cfg.stop_rule, cfg.nc, cfg.tc, delta, |cycle, delta| {
            if cycle > 0 && cfg.trace_cycles != TraceCycles::Frozen {
                grad = critic.gradient(&pass);
            }
            move_critic(critic, cfg, lr_c * delta, cycle, [&trace, &grad, &decayed], decay);
            pass = critic.forward(act, x_prev, u_prev);
            target(critic) - pass.j
        });
        self.trace = trace;
        rep.e_c = delta;
        rep.critic_cycles = cycles;
    }

    /// Trains the actor from its pass `pa` at x(t) and, when given, the critic's pass `pc` at
    /// (x(t), the critic's action for pa.u), both at the current weights. Returns u(t) and, when
    /// known, J(t) at the weights after training.
    fn train_actor(
        &mut self,
        xs: &Vector4<f64>,
        noise: f64,
        rep: &mut StepReport,
        pa: ActorPass<N>,
        pc: Option<CriticPass<N>>,
    ) -> (f64, Option<f64>) {
        if self.cfg.actor_rule == ActorRule::Compare {
            return (self.train_actor_compare(xs, rep, pa), None);
        }
        let cfg = &self.cfg;
        let act = cfg.activation;
        let critic_u = |u| critic_input(cfg.critic_action, u, noise);
        let mut pa = pa;
        let mut pc = pc.unwrap_or_else(|| self.critic.forward(act, xs, critic_u(pa.u)));
        let flip = if cfg.actor_rule == ActorRule::RandomSign && self.rng.symmetric_unit() < 0.0 { -1.0 } else { 1.0 };
        let (lr_a, critic, actor) = (self.lr_a, &self.critic, &mut self.actor);
        let (e_a, cycles) = train_until(cfg.stop_rule, cfg.na, cfg.ta, pc.j - cfg.uc, |_, e_a| {
            let d_j_d_u = flip * critic.d_j_d_u(&pc);
            let grad = actor.gradient(&pa, xs);
            actor.add_scaled(-lr_a * e_a * d_j_d_u, &grad, cfg.biases);
            if cfg.actor_renorm > 0.0 {
                actor.renormalize(cfg.actor_renorm);
            }
            pa = actor.forward(act, xs);
            pc = critic.forward(act, xs, critic_u(pa.u));
            pc.j - cfg.uc
        });
        rep.e_a = e_a;
        rep.actor_cycles = cycles;
        (pa.u, Some(pc.j))
    }

    /// The actor moves toward the action the critic rates higher, a* = sign(J(x, +1) - J(x, -1)),
    /// until u a* > compare_margin; e_a is reported as u - a*.
    fn train_actor_compare(&mut self, xs: &Vector4<f64>, rep: &mut StepReport, pa: ActorPass<N>) -> f64 {
        let cfg = &self.cfg;
        let act = cfg.activation;
        let better =
            if self.critic.forward(act, xs, 1.0).j >= self.critic.forward(act, xs, -1.0).j { 1.0 } else { -1.0 };
        let mut pa = pa;
        let mut cycles = 0;
        while cycles < cfg.na && pa.u * better <= cfg.compare_margin {
            let grad = self.actor.gradient(&pa, xs);
            self.actor.add_scaled(-self.lr_a * (pa.u - better), &grad, cfg.biases);
            if cfg.actor_renorm > 0.0 {
                self.actor.renormalize(cfg.actor_renorm);
            }
            cycles += 1;
            pa = self.actor.forward(act, xs);
            if !pa.u.is_finite() {
                break;
            }
        }
        rep.e_a = pa.u - better;
        rep.actor_cycles = cycles;
        pa.u
    }

    /// The forward view offline (eq. 17-18): at a failure with reward `r`, the recorded trial's
    /// critic values are fitted to their lambda-returns, last step first, `passes` times.
    fn fit_forward_view(&mut self, r: f64) {
        let cfg = &self.cfg;
        let (act, gamma, lambda) = (cfg.activation, cfg.gamma, cfg.lambda);
        let fv = cfg.forward_view;
        for _ in 0..fv.passes {
            // G for the last recorded step: its successor is the failure, a terminal 0 value.
            let mut g_next = r;
            let mut j_next = 0.0;
            for (k, (x, a)) in self.record.iter().enumerate().rev() {
                let target =
                    if k + 1 == self.record.len() { r } else { gamma * ((1.0 - lambda) * j_next + lambda * g_next) };
                let pass = self.critic.forward(act, x, *a);
                let grad = self.critic.gradient(&pass);
                self.critic.add_scaled(fv.rate * (target - pass.j), &grad, cfg.biases);
                if cfg.critic_renorm > 0.0 {
                    self.critic.renormalize(cfg.critic_renorm);
                }
                g_next = target;
                j_next = pass.j;
            }
        }
        self.record.clear();
    }

    fn end_trial(&mut self, rep: &mut StepReport) {
        let stuck = self.cfg.stuck;
        if stuck.enabled {
            self.recent_failures.push_back(self.trial_steps);
            while self.recent_failures.len() > stuck.trials as usize {
                self.recent_failures.pop_front();
            }
            let (lo, hi) = self.recent_failures.iter().fold((u64::MAX, 0), |(lo, hi), &n| (lo.min(n), hi.max(n)));
            if self.recent_failures.len() == stuck.trials as usize && hi - lo <= stuck.tolerance {
                self.actor = Actor::random(&mut self.rng, self.cfg.init_range, self.cfg.biases);
                self.critic = Critic::random(&mut self.rng, self.cfg.init_range, self.cfg.biases);
                self.recent_failures.clear();
                self.counters.reinitializations += 1;
                rep.reinitialized = true;
            }
        }
        self.trace = Critic::zeros();
        self.j_prev = None;
        self.prev_input = None;
        self.record.clear();
        self.noise = 0.0;
        self.explore_sigma *= self.cfg.exploration.decay;
        self.trial += 1;
        self.trial_steps = 0;
        if self.cfg.schedule.reset_each_trial {
            self.lr_c = self.cfg.schedule.lc0;
            self.lr_a = self.cfg.schedule.la0;
            self.schedule_steps = 0;
        }
    }
}

fn sign(v: f64) -> f64 {
    if v > 0.0 { 1.0 } else { -1.0 }
}

/// Decays the trace and takes in this step's gradient as `kind` says: returns (gamma lambda e(t-1),
/// e(t)), leaving zeros behind. With lambda = 0, e(t) is exactly the gradient for every kind, so
/// that ADHDP is reproduced bit for bit. `lr_c` is the dutch trace's step size.
fn advance_trace<const N: usize>(
    trace: &mut Critic<N>,
    decay: f64,
    grad: &Critic<N>,
    kind: TraceKind,
    lr_c: f64,
) -> (Critic<N>, Critic<N>) {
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

/// The critic's action input for actor output `u` with exploration noise `noise`.
fn critic_input(action: CriticAction, u: f64, noise: f64) -> f64 {
    match action {
        CriticAction::Continuous => u + noise,
        CriticAction::Applied => sign(u + noise),
    }
}

/// The inner loop every network trains in: while fewer than `max` cycles ran and the error `e`
/// has not passed `threshold` under the stop rule, `cycle(k, e)` makes update k and returns the new
/// error; a non-finite error ends the loop. Returns the last error and the cycles run.
fn train_until(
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
fn move_critic<const N: usize>(
    critic: &mut Critic<N>,
    cfg: &LearnerConfig,
    k: f64,
    cycle: u32,
    [trace, grad, decayed]: [&Critic<N>; 3],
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
