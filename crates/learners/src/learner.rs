//! One ADHDP(lambda) learner: the action network, the action-dependent critic with its
//! eligibility trace, and the trial bookkeeping, advanced one time step at a time.
//!
//! At each time step t the learner receives x(t) and r(t) (r = -1 marks a failure) and:
//! 1. evaluates u(t) = actor(x(t)) and J(t) = critic(x(t), u(t));
//! 2. trains the critic on e_c(t) = r(t) + gamma J(t) - J(t-1) (eq. 1), for at most N_c cycles,
//!    along the trace e(t) = gamma lambda e(t-1) + dJ(t)/dWc (eq. 19-20, see [`TraceCycles`]);
//! 3. trains the actor on e_a(t) = J(t) - U_c through dJ/du (eq. 3 and 5), for at most N_a
//!    cycles, unless it is settled (`settle_steps`);
//! 4. recomputes u(t) and J(t) with the new weights; u(t) drives the plant over [t, t + h], and
//!    J(t) is the J(t-1) of the next step.
//!
//! At a failure the critic does its terminal update (no actor training: the action at a failed
//! state is never applied), the trace is cleared, and the next step is the first of a new trial,
//! where no J(t-1) exists and nothing is trained. The weights are kept across trials.
//!
//! [`TraceCycles`]: crate::TraceCycles

use nalgebra::{Vector4, Vector5};
use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Counters, Probe, StepReport};
use crate::config::{ActorRule, CriticAction, LearnerConfig};
use crate::net::{Actor, ActorPass, Critic, CriticPass};
use crate::rng::LearnerRng;
use crate::training::{self, Progress, TracedCritic, fresh_networks, progress_accessors, random_networks, train_until};
use crate::weights::{WeightsError, WeightsFile};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdhdpLearner<const N: usize> {
    cfg: LearnerConfig,
    actor: Actor<N>,
    critic: TracedCritic<N, 5>,
    progress: Progress,
    rng: LearnerRng,
}

impl<const N: usize> AdhdpLearner<N> {
    /// A learner with fresh random weights. `cfg` must be valid and have `n_hidden == N`.
    pub fn new(cfg: LearnerConfig) -> Self {
        let (rng, actor, critic) = fresh_networks(&cfg);
        Self { actor, critic, progress: Progress::new(&cfg), rng, cfg }
    }

    pub fn actor(&self) -> &Actor<N> {
        &self.actor
    }
    pub fn critic(&self) -> &Critic<N> {
        &self.critic.net
    }

    /// The critic's action input for actor output `u` with exploration noise `noise`.
    fn critic_u(&self, u: f64, noise: f64) -> f64 {
        critic_input(&self.cfg, u, noise)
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
        let critic_u = |u| critic_input(cfg, u, noise);
        let mut pa = pa;
        let mut pc = pc.unwrap_or_else(|| self.critic.net.forward(act, xs, critic_u(pa.u)));
        let flip = if cfg.actor_rule == ActorRule::RandomSign && self.rng.symmetric_unit() < 0.0 { -1.0 } else { 1.0 };
        let (lr_a, critic, actor) = (self.progress.lr_a, &self.critic.net, &mut self.actor);
        (rep.e_a, rep.actor_cycles) = train_until(cfg.stop_rule, cfg.na, cfg.ta, pc.j - cfg.uc, |_, e_a| {
            let d_j_d_u = flip * critic.d_j_d_u(&pc);
            pa = training::move_actor(cfg, actor, -lr_a * e_a * d_j_d_u, &pa, xs);
            pc = critic.forward(act, xs, critic_u(pa.u));
            pc.j - cfg.uc
        });
        (pa.u, Some(pc.j))
    }

    /// The actor moves toward the action the critic rates higher, a* = sign(J(x, +1) - J(x, -1)),
    /// until u a* > compare_margin; e_a is reported as u - a*.
    fn train_actor_compare(&mut self, xs: &Vector4<f64>, rep: &mut StepReport, pa: ActorPass<N>) -> f64 {
        let cfg = &self.cfg;
        let act = cfg.activation;
        let critic = &self.critic.net;
        let better = if critic.forward(act, xs, 1.0).j >= critic.forward(act, xs, -1.0).j { 1.0 } else { -1.0 };
        let mut pa = pa;
        let mut cycles = 0;
        while cycles < cfg.na && pa.u * better <= cfg.compare_margin {
            pa = training::move_actor(cfg, &mut self.actor, -self.progress.lr_a * (pa.u - better), &pa, xs);
            cycles += 1;
            if !pa.u.is_finite() {
                break;
            }
        }
        (rep.e_a, rep.actor_cycles) = (pa.u - better, cycles);
        pa.u
    }
}

impl<const N: usize> Agent for AdhdpLearner<N> {
    fn step(&mut self, x: &[f64], r: f64) -> StepReport {
        let (xs, mut rep, noise) = self.progress.begin_step(&self.cfg, &mut self.rng, x, r);
        let (failure, learning, act) = (rep.failure, self.cfg.learning, self.cfg.activation);
        let backup = learning.then(|| (self.actor.clone(), self.critic.net.clone()));
        // Passes are pure functions of the weights and the input, so each one computed at the
        // weights as they are is reused rather than recomputed (the same bits, fewer passes).
        let actor_pass = self.actor.forward(act, &xs);
        let input = critic_vector(&xs, self.critic_u(actor_pass.u, noise));
        let mut end = (actor_pass.u, None);
        if learning {
            if self.critic.j_prev.is_some() {
                let critic_pass = self.critic.train(&self.cfg, self.progress.lr_c, &input, r, failure, &mut rep);
                if !failure && !rep.settled {
                    end = self.train_actor(&xs, noise, &mut rep, actor_pass, critic_pass);
                }
            }
            if failure && self.cfg.forward_view.enabled {
                self.critic.fit_forward_view(&self.cfg, r);
            }
        }
        rep.u = end.0;
        rep.j = match end.1 {
            Some(j) => j,
            None => self.critic.net.forward(act, &xs, self.critic_u(rep.u, noise)).j,
        };
        let finite =
            rep.j.is_finite() && self.actor.is_finite() && self.critic.net.is_finite() && self.critic.trace.is_finite();
        if !finite {
            let (actor, critic) = backup.expect("only training can produce non-finite values");
            self.actor = actor;
            self.critic.net = critic;
            self.critic.trace = Critic::zeros();
            rep.u = self.actor.forward(act, &xs).u;
            rep.j = self.critic.net.forward(act, &xs, self.critic_u(rep.u, noise)).j;
            rep.diverged = true;
            self.progress.counters.divergences += 1;
        }
        self.progress.counters.steps += 1;
        if failure {
            if self.progress.end_trial(&self.cfg, &mut rep) {
                (self.actor, self.critic.net) = random_networks(&mut self.rng, &self.cfg);
            }
            self.critic.clear();
        } else {
            let input = critic_vector(&xs, self.critic_u(rep.u, noise));
            self.critic.remember(&self.cfg, rep.j, input, rep.diverged);
            self.progress.stepped(&self.cfg);
        }
        rep.tau = self.cfg.torque(rep.u + noise);
        rep
    }

    fn act(&self, x: &[f64]) -> (f64, f64) {
        let u = self.actor.forward(self.cfg.activation, &self.cfg.scaled_state(x)).u;
        (u, self.cfg.torque(u))
    }

    fn probe(&self, x: &[f64]) -> Probe {
        let act = self.cfg.activation;
        let xs = self.cfg.scaled_state(x);
        let u = self.actor.forward(act, &xs).u;
        let critic = &self.critic.net;
        let pass = critic.forward(act, &xs, self.critic_u(u, 0.0));
        Probe {
            u,
            j: pass.j,
            d_j_d_u: critic.d_j_d_u(&pass),
            j_plus: critic.forward(act, &xs, 1.0).j,
            j_minus: critic.forward(act, &xs, -1.0).j,
        }
    }

    progress_accessors!();

    fn weights(&self) -> WeightsFile {
        let settled = self.progress.settled_now(&self.cfg);
        WeightsFile::from_nets(&self.cfg, &self.actor, &self.critic.net, None, self.progress.trial - 1, settled)
    }

    /// The networks are replaced and the next step starts as a trial's first.
    fn load_weights(&mut self, file: &WeightsFile) -> Result<(), WeightsError> {
        let (actor, critic) = file.to_nets(&self.cfg)?;
        self.actor = actor;
        self.critic.net = critic;
        self.critic.clear();
        self.progress.load_settled(&self.cfg, file.settled);
        Ok(())
    }
}

/// The critic's action input for actor output `u` with exploration noise `noise`: the applied
/// torque over tau_max is the sign for a bang-bang actuator, the saturated action for a
/// continuous one.
fn critic_input(cfg: &LearnerConfig, u: f64, noise: f64) -> f64 {
    match cfg.critic_action {
        CriticAction::Continuous => u + noise,
        CriticAction::Applied => cfg.actuation.torque(u + noise, 1.0),
    }
}

/// The critic's input vector (scaled state, action).
fn critic_vector(xs: &Vector4<f64>, u: f64) -> Vector5<f64> {
    Vector5::new(xs[0], xs[1], xs[2], xs[3], u)
}
