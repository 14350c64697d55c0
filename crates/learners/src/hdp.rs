//! HDP(lambda), the paper's section III.B: a critic of the state alone, J(x), trained along the
//! eligibility trace exactly as ADHDP(lambda)'s (eq. 19-20), a model network learned online from
//! the observed transitions (x(t), applied torque) -> x(t+1), and an action network trained on
//! e_a = J(x^(t+1)) - U_c, where x^(t+1) is the model's prediction, with dJ/du back-propagated
//! through the model: "the item dE_a/du is achieved through a model network".
//!
//! The bang-bang actuator has no gradient; `model_action` says how dJ/du reaches u: through the
//! model at the torque tau_max u (a smooth surrogate) or at the applied torque (straight through
//! the sign). At each time step t the learner receives x(t) and r(t) and:
//! 1. trains the model on the transition that ended at x(t) (at most N_m cycles);
//! 2. trains the critic on e_c(t) = r(t) + gamma J(x(t)) - J(x(t-1)), as ADHDP(lambda) does;
//! 3. trains the actor through the model (at most N_a cycles), unless it is settled;
//! 4. outputs u(t) and J(x(t)).
//!
//! The stuck rule re-initialises the actor and the critic; the model keeps what it has learned of
//! the plant.

use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Counters, Probe, StepReport};
use crate::config::{LearnerConfig, ModelAction, ModelTarget};
use crate::net::{Actor, ActorPass, Critic, CriticPass, ModelNet};
use crate::rng::LearnerRng;
use crate::training::{self, Progress, TracedCritic, fresh_networks, progress_accessors, random_networks, train_until};
use crate::weights::{WeightsError, WeightsFile};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HdpLearner<const N: usize> {
    cfg: LearnerConfig,
    actor: Actor<N>,
    critic: TracedCritic<N, 4>,
    model: ModelNet<N>,
    /// The scaled state and the applied torque over tau_max at the previous step of this trial.
    previous: Option<(Vector4<f64>, f64)>,
    progress: Progress,
    rng: LearnerRng,
}

impl<const N: usize> HdpLearner<N> {
    /// A learner with fresh random weights. `cfg` must be valid and have `n_hidden == N`.
    pub fn new(cfg: LearnerConfig) -> Self {
        let (mut rng, actor, critic) = fresh_networks(&cfg);
        let model = ModelNet::random(&mut rng, cfg.init_range, cfg.biases);
        Self { actor, critic, model, previous: None, progress: Progress::new(&cfg), rng, cfg }
    }

    pub fn actor(&self) -> &Actor<N> {
        &self.actor
    }
    pub fn critic(&self) -> &Critic<N, 4> {
        &self.critic.net
    }
    pub fn model(&self) -> &ModelNet<N> {
        &self.model
    }

    /// What the model network is trained to output for the transition `before` -> `after`.
    fn model_target(&self, before: &Vector4<f64>, after: &Vector4<f64>) -> Vector4<f64> {
        match self.cfg.model_network.target {
            ModelTarget::Increment => after - before,
            ModelTarget::NextState => *after,
        }
    }

    /// Trains the model network on the transition from `before` under torque input `v` to
    /// `after`; returns the prediction error before training.
    fn train_model(&mut self, before: &Vector4<f64>, v: f64, after: &Vector4<f64>) -> f64 {
        let cfg = &self.cfg;
        let m = cfg.model_network;
        let target = self.model_target(before, after);
        let mut e = self.model.forward(cfg.activation, before, v).out - target;
        let error = e.norm();
        if !cfg.learning {
            return error;
        }
        let mut cycles = 0;
        while cycles < m.cycles && 0.5 * e.norm_squared() >= m.threshold && e.iter().all(|v| v.is_finite()) {
            let pass = self.model.forward(cfg.activation, before, v);
            let grad = self.model.error_gradient(&pass, &e);
            self.model.add_scaled(-m.rate, &grad, cfg.biases);
            e = self.model.forward(cfg.activation, before, v).out - target;
            cycles += 1;
        }
        error
    }

    /// Trains the actor on e_a = J(x^(t+1)) - U_c through the model. Returns u(t).
    fn train_actor(&mut self, xs: &Vector4<f64>, noise: f64, rep: &mut StepReport, pa: ActorPass<N>) -> f64 {
        let mut pa = pa;
        let (cfg, lr_a, critic, model, actor) =
            (&self.cfg, self.progress.lr_a, &self.critic.net, &self.model, &mut self.actor);
        let value = |u| value_through_model(cfg, critic, model, xs, torque_input(cfg, u, noise));
        let (mut pc, mut d_j_d_v) = value(pa.u);
        (rep.e_a, rep.actor_cycles) = train_until(cfg.stop_rule, cfg.na, cfg.ta, pc.j - cfg.uc, |_, e_a| {
            // dv/du = 1 both ways: the surrogate is u itself, the applied torque is passed straight
            // through its sign.
            pa = training::move_actor(cfg, actor, -lr_a * e_a * d_j_d_v, &pa, xs);
            (pc, d_j_d_v) = value(pa.u);
            pc.j - cfg.uc
        });
        pa.u
    }
}

impl<const N: usize> Agent for HdpLearner<N> {
    fn step(&mut self, x: &[f64], r: f64) -> StepReport {
        let (xs, mut rep, noise) = self.progress.begin_step(&self.cfg, &mut self.rng, x, r);
        let (failure, learning, act) = (rep.failure, self.cfg.learning, self.cfg.activation);
        let backup = learning.then(|| (self.actor.clone(), self.critic.net.clone(), self.model.clone()));
        if let Some((before, v)) = self.previous {
            rep.e_m = self.train_model(&before, v, &xs);
        }
        let actor_pass = self.actor.forward(act, &xs);
        let mut u = actor_pass.u;
        if learning {
            if self.critic.j_prev.is_some() {
                self.critic.train(&self.cfg, self.progress.lr_c, &xs, r, failure, &mut rep);
                if !failure && !rep.settled {
                    u = self.train_actor(&xs, noise, &mut rep, actor_pass);
                }
            }
            if failure && self.cfg.forward_view.enabled {
                self.critic.fit_forward_view(&self.cfg, r);
            }
        }
        rep.u = u;
        rep.j = self.critic.net.evaluate(act, xs).j;
        let finite = rep.j.is_finite()
            && self.actor.is_finite()
            && self.critic.net.is_finite()
            && self.critic.trace.is_finite()
            && self.model.is_finite();
        if !finite {
            let (actor, critic, model) = backup.expect("only training can produce non-finite values");
            self.actor = actor;
            self.critic.net = critic;
            self.model = model;
            self.critic.trace = Critic::zeros();
            rep.u = self.actor.forward(act, &xs).u;
            rep.j = self.critic.net.evaluate(act, xs).j;
            rep.diverged = true;
            self.progress.counters.divergences += 1;
        }
        self.progress.counters.steps += 1;
        rep.tau = self.cfg.torque(rep.u + noise);
        if failure {
            if self.progress.end_trial(&self.cfg, &mut rep) {
                (self.actor, self.critic.net) = random_networks(&mut self.rng, &self.cfg);
            }
            self.critic.clear();
            self.previous = None;
        } else {
            self.critic.remember(&self.cfg, rep.j, xs, rep.diverged);
            self.previous = Some((xs, rep.tau / self.cfg.tau_max));
            self.progress.stepped(&self.cfg);
        }
        rep
    }

    fn act(&self, x: &[f64]) -> (f64, f64) {
        let u = self.actor.forward(self.cfg.activation, &self.cfg.scaled_state(x)).u;
        (u, self.cfg.torque(u))
    }

    fn probe(&self, x: &[f64]) -> Probe {
        let xs = self.cfg.scaled_state(x);
        let u = self.actor.forward(self.cfg.activation, &xs).u;
        let value = |v| value_through_model(&self.cfg, &self.critic.net, &self.model, &xs, v);
        let (pc, d_j_d_u) = value(torque_input(&self.cfg, u, 0.0));
        Probe { u, j: pc.j, d_j_d_u, j_plus: value(1.0).0.j, j_minus: value(-1.0).0.j }
    }

    progress_accessors!();

    fn weights(&self) -> WeightsFile {
        let settled = self.progress.settled_now(&self.cfg);
        let trials = self.progress.trial - 1;
        WeightsFile::from_nets(&self.cfg, &self.actor, &self.critic.net, Some(&self.model), trials, settled)
    }

    /// The networks are replaced and the next step starts as a trial's first.
    fn load_weights(&mut self, file: &WeightsFile) -> Result<(), WeightsError> {
        let (actor, critic, model) = file.to_hdp_nets(&self.cfg)?;
        self.actor = actor;
        self.critic.net = critic;
        self.model = model;
        self.critic.clear();
        self.previous = None;
        self.progress.load_settled(&self.cfg, file.settled);
        Ok(())
    }
}

/// The model's torque input (tau / tau_max) for actor output `u` with exploration noise `noise`.
fn torque_input(cfg: &LearnerConfig, u: f64, noise: f64) -> f64 {
    match cfg.model_network.action {
        ModelAction::Surrogate => u,
        ModelAction::Applied => cfg.actuation.torque(u + noise, 1.0),
    }
}

/// J(x^(t+1)) of the model's prediction from scaled state `xs` under torque input `v`, and its
/// derivative in v: dJ/dx^ . dx^/dv, back-propagated through the critic and the model.
fn value_through_model<const N: usize>(
    cfg: &LearnerConfig,
    critic: &Critic<N, 4>,
    model: &ModelNet<N>,
    xs: &Vector4<f64>,
    v: f64,
) -> (CriticPass<N, 4>, f64) {
    let mp = model.forward(cfg.activation, xs, v);
    let next = match cfg.model_network.target {
        ModelTarget::Increment => xs + mp.out,
        ModelTarget::NextState => mp.out,
    };
    let pc = critic.evaluate(cfg.activation, next);
    let d_j_d_v = critic.d_j_d_input(&pc).dot(&model.d_out_d_torque(&mp));
    (pc, d_j_d_v)
}
