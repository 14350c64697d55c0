//! Every choice of the learner, with the paper's values where it gives them and Si & Wang's
//! program's choices where it is silent.

use serde::{Deserialize, Serialize};

use crate::choice::{Choice, choice};
use crate::net::Activation;

choice! {
    /// How the learner's continuous action u becomes the torque it applies.
    #[derive(Default)]
    pub enum Actuation {
        /// The paper's bang-bang torque: tau_max sign(u).
        #[default]
        BangBang = "bang_bang": "tau_max sign(u): +tau_max if u > 0, else -tau_max",
        /// A continuous torque: tau_max u within [-tau_max, tau_max]. The networks' u lies in (-1, 1);
        /// model_lqr's u = -Kx / tau_max, so its torque is -Kx saturated.
        Continuous = "continuous": "tau_max u, saturated at +-tau_max (model_lqr: the saturated -Kx)",
    }
}

impl Actuation {
    /// The torque of action `u` at magnitude `tau_max`.
    pub fn torque(self, u: f64, tau_max: f64) -> f64 {
        match self {
            Self::BangBang if u > 0.0 => tau_max,
            Self::BangBang => -tau_max,
            Self::Continuous => tau_max * u.clamp(-1.0, 1.0),
        }
    }
}

choice! {
    /// Which learner runs. Each keeps its learned state across trials, in its weights file and in FMU
    /// state; a weights file of one is refused by another.
    #[derive(Default)]
    pub enum Algorithm {
        /// Action-dependent HDP after Si & Wang with the paper's trace critic (eq. 19-20): the critic
        /// J(x, u) sees the action, and the actor follows dJ/du. lambda = 0 is plain ADHDP.
        #[default]
        Adhdp = "adhdp": "ADHDP(lambda): critic J(x, u), actor through dJ/du; lambda = 0 is ADHDP",
        /// HDP(lambda), the paper's section III.B: a critic of the state alone, J(x), trained along the
        /// same trace; a model network learned online from the observed transitions; the actor trained
        /// on J(x^(t+1)) back-propagated through the model to u.
        Hdp = "hdp": "HDP(lambda): critic J(x), a model network, actor through J(model(x, u))",
        /// Indirect adaptive control, HDP with a linear model network and a quadratic critic J = -x'Xx
        /// solved to its fixed point: a linear model x(t+1) = A x(t) + b tau(t) fitted by recursive
        /// least squares to every transition, and the discrete LQR of that model, re-solved after each
        /// trial and every `lqr_every` steps; tau = tau_max sign(-Kx).
        ModelLqr = "model_lqr": "a linear model by recursive least squares and its discrete LQR, re-solved online",
    }
}

choice! {
    /// How HDP's actor gradient reaches u through the bang-bang actuator, which has none.
    #[derive(Default)]
    pub enum ModelAction {
        /// The model network is evaluated at the torque tau_max u: the actor's continuous output as a
        /// smooth surrogate of the applied +-tau_max (the model is trained on the applied torque).
        #[default]
        Surrogate = "surrogate": "the model's torque input tau_max u, a smooth surrogate of the bang-bang torque",
        /// The model's derivative is taken at the torque actually applied, +-tau_max, and passed
        /// straight through the sign (d tau / du = tau_max).
        Applied = "applied": "the model at the applied torque, straight through the sign",
    }
}

choice! {
    /// What HDP's model network predicts from (x(t), tau(t)).
    #[derive(Default)]
    pub enum ModelTarget {
        /// x(t+1) - x(t), in the networks' input scaling: over one 10 ms step the state moves by about
        /// a hundredth of itself, and the increment is what the torque changes.
        #[default]
        Increment = "increment": "the scaled change of the state over the step",
        /// x(t+1) itself, in the networks' input scaling.
        NextState = "next_state": "the scaled next state",
    }
}

choice! {
    /// How `model_lqr` chooses its torque before it has its first model.
    #[derive(Default)]
    pub enum LqrExplore {
        /// tau_max sign(w . x / input_scale), with w uniform in [-1, 1)^4 drawn at each trial start: a
        /// random switching surface, so that a trial's transitions span both torques and the state.
        RandomSurface = "random_surface": "tau_max sign(w . x) with w drawn at each trial start",
        /// tau_max times a random sign at each step.
        #[default]
        RandomSign = "random_sign": "a random torque sign at each step",
    }
}

/// HDP's model network: a 5-n-4 network (scaled state and torque over tau_max in, scaled state
/// change out, linear output), trained online on every observed transition.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelNetwork {
    #[serde(rename = "model_action")]
    pub action: ModelAction,
    #[serde(rename = "model_target")]
    pub target: ModelTarget,
    /// Learning rate of the model network (constant).
    #[serde(rename = "lm")]
    pub rate: f64,
    /// At most this many model cycles per transition ...
    #[serde(rename = "Nm")]
    pub cycles: u32,
    /// ... until half the squared prediction error falls below this.
    #[serde(rename = "Tm")]
    pub threshold: f64,
}

impl Default for ModelNetwork {
    fn default() -> Self {
        Self { action: ModelAction::Surrogate, target: ModelTarget::Increment, rate: 0.1, cycles: 10, threshold: 1e-6 }
    }
}

simkit::named_reals! {
    /// The state weights of `model_lqr`'s quadratic cost, the diagonal of Q (per rad^2 and
    /// (rad/s)^2).
    pub struct LqrWeights[4] { lqr_q1, lqr_dq1, lqr_q2, lqr_dq2 }
}

impl Default for LqrWeights {
    fn default() -> Self {
        Self([1.0, 1.0, 1.0, 1.0])
    }
}

/// The options of `model_lqr`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelLqr {
    /// Forgetting factor of the recursive least squares: a transition k steps old weighs
    /// rls_forgetting^k (1: every transition alike, the plant does not change).
    #[serde(rename = "rls_forgetting")]
    pub forgetting: f64,
    /// Inside a trial the gain is re-solved every this many steps (and always after a failure).
    #[serde(rename = "lqr_every")]
    pub every: u32,
    /// Transitions needed before the first model is fitted (5 parameters per state: at least 5).
    #[serde(rename = "lqr_min_transitions")]
    pub min_transitions: u32,
    /// Diagonal of Q.
    #[serde(rename = "lqr_weights")]
    pub q: LqrWeights,
    /// The torque's weight R (per (N.m)^2).
    #[serde(rename = "lqr_r")]
    pub r: f64,
    /// The torque before the first model.
    #[serde(rename = "lqr_explore")]
    pub explore: LqrExplore,
    /// Steps between the learner's torque and the plant's: 0 where the master passes the torque
    /// computed from x(t) on at t (Gauss-Seidel, or ordered by the declared dependencies); 1 where
    /// it steps the FMUs side by side, so the plant holds over [t, t+h] the torque computed from
    /// x(t-h) (libcosim, fmpy's simulate_ssp). With 1 the model is fitted to the torque the plant
    /// held, and the gain acts on the state predicted for when the torque arrives.
    #[serde(rename = "lqr_delay")]
    pub delay: u32,
}

impl Default for ModelLqr {
    /// The values `scripts/search --learner model_lqr` chose on seeds 0-99 of the printed pendubot
    /// (confirmed on seeds 100-199 of both plants, docs/REPRODUCTION.md); the trials to success
    /// barely move with the cost and the forgetting factor.
    fn default() -> Self {
        Self {
            forgetting: 1.0,
            every: 5,
            min_transitions: 5,
            q: LqrWeights::default(),
            r: 1.0,
            explore: LqrExplore::RandomSign,
            delay: 0,
        }
    }
}

choice! {
    /// When an inner training loop stops early.
    pub enum StopRule {
        /// Stop once E = e^2 / 2 < T (Si & Wang's program).
        HalfSquare = "half_square": "E = e^2/2 < T, Si & Wang",
        /// Stop once |e| < T (the paper's words: |e_c| < 0.05, |e_a| < 0.005).
        Absolute = "absolute": "|e| < T, the paper",
    }
}

impl StopRule {
    #[inline]
    pub fn done(self, e: f64, threshold: f64) -> bool {
        match self {
            Self::HalfSquare => 0.5 * e * e < threshold,
            Self::Absolute => e.abs() < threshold,
        }
    }
}

choice! {
    /// How the eligibility trace e(t) = gamma lambda e(t-1) + dJ(t)/dWc (eq. 20) meets the up to N_c
    /// critic cycles of one time step. In every mode the trace kept for the next step is
    /// `gamma lambda e(t-1) + dJ(t)/dWc` with the gradient taken when x(t) is first evaluated.
    pub enum TraceCycles {
        /// Each cycle moves along `gamma lambda e(t-1) + dJ(t)/dWc` with the gradient at the current
        /// weights: eq. 19-20 read literally for every cycle. lambda = 0 is plain ADHDP exactly.
        Refresh = "refresh": "refreshed gradient each cycle",
        /// Each cycle moves along the trace of the first cycle, unchanged.
        Frozen = "frozen": "the first cycle's trace, unchanged",
        /// The first cycle moves along the trace; later cycles along the plain gradient, so the
        /// past is credited once per time step.
        FirstCycleOnly = "first_cycle_only": "the trace in the first cycle only",
    }
}

choice! {
    /// Which critic output the critic error trains.
    pub enum CriticRule {
        /// The paper's eq. 4 and 19-20 as printed, and Si & Wang's program: the gradient of
        /// e_c = r + gamma J(t) - J(t-1) is taken through J(t), which is fitted to (J(t-1) - r) / gamma,
        /// and the trace accumulates dJ(t)/dWc; dWc = -l_c e_c e(t).
        ThroughCurrent = "through_current": "through J(t) as eq. 19-20 print it, Si & Wang",
        /// Temporal-difference TD(lambda), the reading under which the paper's forward view (eq. 17-18)
        /// and its equivalence (eq. 11) hold: the earlier estimate J(t-1) moves toward r + gamma J(t),
        /// the trace accumulates dJ(t-1)/dWc, and dWc = +l_c e_c e(t-1).
        TemporalDifference = "temporal_difference": "J(t-1) toward r + gamma J(t)",
    }
}

choice! {
    /// The critic value J(t) used in e_c at a failure step.
    pub enum FailureValue {
        /// The critic's own output at the failed state (Si & Wang's program); it is also what the
        /// critic's gradient flows through.
        Critic = "critic": "the critic's output",
        /// 0, a terminal value; with the paper's gradient through J(t) only the trace then carries
        /// the failure back.
        Zero = "zero": "0, the value of the terminal state",
    }
}

choice! {
    /// Which action the critic sees as its fifth input.
    pub enum CriticAction {
        /// The actor's continuous output u in (-1, 1) (the paper, Si & Wang).
        Continuous = "continuous": "the actor's continuous u",
        /// The action the plant received: +1 or -1 (the sign of u, after exploration). The plant only
        /// sees the sign, so this is the input J(x, a) can be learned from; the actor's gradient rule
        /// then takes dJ/du at the applied action (straight through the sign).
        Applied = "applied": "the applied action +-1",
    }
}

choice! {
    /// How the actor is trained.
    pub enum ActorRule {
        /// Gradient descent on e_a = J - U_c through dJ/du (eq. 3 and 5).
        Gradient = "gradient": "gradient of J - Uc through dJ/du, eq. 3 and 5",
        /// Toward the better action of the critic's comparison J(x, +1) against J(x, -1): u is moved
        /// toward that action until it agrees with it by `compare_margin`, at most N_a cycles.
        Compare = "compare": "toward the better of J(x, +1) and J(x, -1)",
        /// A diagnostic control, not a remedy: `gradient` with dJ/du given a random sign at each step
        /// (same magnitude). If this learns as often as `gradient`, the critic's action dependence plays
        /// no part in what success there is.
        RandomSign = "random_sign": "dJ/du with a random sign, a diagnostic control",
    }
}

choice! {
    /// How the eligibility trace takes in each step's gradient g = dJ/dWc (eq. 20 is `accumulating`).
    pub enum TraceKind {
        /// e = gamma lambda e + g (eq. 20).
        Accumulating = "accumulating": "eq. 20",
        /// Per weight, the larger in magnitude of gamma lambda e and g (Singh & Sutton's replacing trace,
        /// for real-valued gradients).
        Replacing = "replacing": "each weight's trace: the gradient where it is at least the decayed trace in size",
        /// e = gamma lambda e + (1 - l_c gamma lambda e.g) g (van Seijen & Sutton's dutch trace).
        Dutch = "dutch": "the decayed trace plus (1 - lc e . grad) grad, van Seijen & Sutton",
    }
}

simkit::named_reals! {
    /// Network inputs are x_i / scale_i (rad for the angles, rad/s for the speeds).
    pub struct InputScale[4] { scale_q1, scale_dq1, scale_q2, scale_dq2 }
}

impl Default for InputScale {
    /// The failure bounds for the angles, `SPEED_SCALE` for both speeds.
    fn default() -> Self {
        Self([40f64.to_radians(), SPEED_SCALE, 12f64.to_radians(), SPEED_SCALE])
    }
}

/// Exploration: temporally correlated noise added to u before the sign, during learning only.
/// n(t) = rho n(t-1) + sigma_k sqrt(1 - rho^2) w(t), w uniform with unit variance, reset to 0 at
/// every trial start; sigma_k = sigma decay^(k-1) in trial k.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Exploration {
    /// Standard deviation of the noise (0 = none, nothing is drawn).
    #[serde(rename = "explore_sigma")]
    pub sigma: f64,
    /// Step-to-step correlation rho in [0, 1).
    #[serde(rename = "explore_rho")]
    pub rho: f64,
    /// Factor on sigma after every failed trial, in (0, 1].
    #[serde(rename = "explore_decay")]
    pub decay: f64,
}

impl Default for Exploration {
    fn default() -> Self {
        Self { sigma: 0.0, rho: 0.9, decay: 1.0 }
    }
}

/// The paper's forward view (eq. 17-18) played offline: at each failure the critic is also fitted,
/// over the recorded trial, to the lambda-returns G(t) = r(t+1) + gamma ((1 - lambda) J(t+1) +
/// lambda G(t+1)), with G = r at the failure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForwardView {
    #[serde(rename = "forward_view")]
    pub enabled: bool,
    /// Critic learning rate of the offline fit.
    #[serde(rename = "forward_view_rate")]
    pub rate: f64,
    /// Passes over the trial, last step first.
    #[serde(rename = "forward_view_passes")]
    pub passes: u32,
}

impl Default for ForwardView {
    fn default() -> Self {
        Self { enabled: false, rate: 0.05, passes: 1 }
    }
}

/// Learning rates l_c(t) and l_a(t).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Schedule {
    /// Initial critic learning rate.
    pub lc0: f64,
    /// Initial actor learning rate.
    pub la0: f64,
    /// Subtracted from both every `every` steps ...
    #[serde(rename = "lr_decrement")]
    pub decrement: f64,
    /// ... (0 = constant rates) ...
    #[serde(rename = "lr_every")]
    pub every: u32,
    /// ... and once a rate falls below `threshold` ...
    #[serde(rename = "lr_threshold")]
    pub threshold: f64,
    /// ... it is set to `floor` and stays there.
    #[serde(rename = "lr_floor")]
    pub floor: f64,
    /// Restart the schedule at every trial (Si & Wang's program) rather than once per run.
    #[serde(rename = "lr_reset_each_trial")]
    pub reset_each_trial: bool,
}

impl Default for Schedule {
    fn default() -> Self {
        Self { lc0: 0.3, la0: 0.3, decrement: 0.05, every: 5, threshold: 0.01, floor: 0.005, reset_each_trial: true }
    }
}

impl Schedule {
    /// The rate after one more decrement: `rate - decrement`, or `floor` once that is below
    /// `threshold` (a rate already below the threshold stays where it is).
    pub fn next(&self, rate: f64) -> f64 {
        if rate < self.threshold {
            return rate;
        }
        let lowered = rate - self.decrement;
        if lowered < self.threshold { self.floor } else { lowered }
    }

    /// Whether the rates change after the `steps`-th step of the schedule.
    pub fn due(&self, steps: u64) -> bool {
        self.every > 0 && steps.is_multiple_of(self.every as u64)
    }
}

/// Re-initialise all weights when the last failed trials have nearly equal lengths (Si & Wang's
/// "stuck" rule): a learner that keeps failing the same way starts afresh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StuckRule {
    #[serde(rename = "stuck_reinit")]
    pub enabled: bool,
    /// How many of the last failed trials are compared.
    #[serde(rename = "stuck_trials")]
    pub trials: u32,
    /// Their lengths (steps) must lie within this many steps of each other.
    #[serde(rename = "stuck_tolerance")]
    pub tolerance: u64,
}

impl Default for StuckRule {
    /// Off by default: on the pendubot, re-initialising throws away what was learned far more
    /// often than it rescues a stuck learner (docs/REPRODUCTION.md); presets/cartpole-si.toml
    /// turns it on, as Si & Wang's program has it.
    fn default() -> Self {
        Self { enabled: false, trials: 3, tolerance: 5 }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerConfig {
    pub algorithm: Algorithm,
    /// Hidden neurons of every network.
    pub n_hidden: usize,
    /// Discount gamma of e_c = r + gamma J(t) - J(t-1).
    pub gamma: f64,
    /// Trace decay lambda; 0 is plain ADHDP.
    pub lambda: f64,
    pub activation: Activation,
    /// Biases in the hidden layers and outputs (Si & Wang's program has none).
    pub biases: bool,
    /// Initial weights uniform in [-init_range, init_range).
    pub init_range: f64,
    /// Network inputs are x_i / input_scale_i: the failure bounds for the angles and 240 deg/s for
    /// both velocities (rad, rad/s). All ones feeds raw SI values.
    pub input_scale: InputScale,
    /// At most this many critic cycles per step ...
    #[serde(rename = "Nc")]
    pub nc: u32,
    /// ... until the critic error passes `tc` under `stop_rule`.
    #[serde(rename = "Tc")]
    pub tc: f64,
    /// At most this many actor cycles per step ...
    #[serde(rename = "Na")]
    pub na: u32,
    /// ... until the actor error passes `ta`.
    #[serde(rename = "Ta")]
    pub ta: f64,
    /// Desired ultimate objective U_c of e_a = J - U_c.
    #[serde(rename = "Uc")]
    pub uc: f64,
    pub stop_rule: StopRule,
    pub schedule: Schedule,
    pub trace_cycles: TraceCycles,
    pub critic_rule: CriticRule,
    pub failure_value: FailureValue,
    /// Multiply the critic step by gamma, the derivative of e_c through J(t) (Si & Wang's
    /// program); the paper's eq. 4 and 19 have no such factor.
    pub gamma_in_critic_gradient: bool,
    /// Divide a critic layer by its largest |weight| when that exceeds this (0 = never).
    pub critic_renorm: f64,
    /// The same renormalisation for the actor's layers, after each actor cycle (0 = never; Si &
    /// Wang renormalise only the critic).
    pub actor_renorm: f64,
    pub stuck: StuckRule,
    pub critic_action: CriticAction,
    pub actor_rule: ActorRule,
    /// With `actor_rule = compare`: the agreement u * a* the actor is trained to.
    pub compare_margin: f64,
    pub trace_kind: TraceKind,
    pub exploration: Exploration,
    pub forward_view: ForwardView,
    /// HDP's model network (`algorithm = hdp`).
    pub model_network: ModelNetwork,
    /// The options of `algorithm = model_lqr`.
    pub model_lqr: ModelLqr,
    /// Once a trial has lasted this many steps the actor is settled: it trains again only after
    /// the next failure (the critic and the model keep training); a weights file records it. 0
    /// never settles (a settled weights file included). On a plant
    /// where the critic's action signal is unreliable, updates that no failure asked for move a
    /// working switching surface off its narrow set (docs/REPRODUCTION.md). Runs that end at a
    /// trial of this length are the same as without the rule.
    pub settle_steps: u64,
    /// Train the networks; off freezes them (evaluation, no-learning baselines).
    pub learning: bool,
    /// Torque magnitude (N.m): the bang-bang torque +-tau_max, or the limit of a continuous one.
    pub tau_max: f64,
    /// Bang-bang or continuous torque.
    pub actuation: Actuation,
    /// Seed of the initial weights and of every re-initialisation.
    pub seed: u64,
    /// A plant of its own shape (model_lqr only): its states' scales and cost weights and its
    /// actuators' ranges. None is the pendubot's: four states scaled by `input_scale` and weighed
    /// by `lqr_weights`, one actuator within +-`tau_max` acting as `actuation` says.
    pub plant: Option<PlantShape>,
}

/// The most measured states a plant shape may have.
pub const MAX_STATES: usize = 12;
/// The most actuators a plant shape may have.
pub const MAX_ACTUATORS: usize = 4;

/// A measured state of a plant shape.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateSpec {
    /// The state as the learner sees it is divided by this (> 0): the exploration surface and
    /// the prediction error are in these units.
    pub scale: f64,
    /// Its weight in the LQR cost, a diagonal entry of Q (>= 0).
    pub weight: f64,
}

/// An actuator: its range and how the action becomes its value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// min <= 0 < max: the LQR regulates about zero action.
    pub min: f64,
    pub max: f64,
    pub actuation: Actuation,
}

impl ActuatorSpec {
    /// The actuator's value for action u (u = 1 is `max`): bang-bang `max` if u > 0, else `min`;
    /// continuous `max` u within [min, max]. With min = -max this is [`Actuation::torque`].
    pub fn apply(&self, u: f64) -> f64 {
        match self.actuation {
            Actuation::BangBang if u > 0.0 => self.max,
            Actuation::BangBang => self.min,
            Actuation::Continuous => (self.max * u).clamp(self.min, self.max),
        }
    }
}

/// The shape of a plant other than the pendubot, for model_lqr.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantShape {
    /// 1 to [`MAX_STATES`] states, in the learner's order.
    pub states: Vec<StateSpec>,
    /// 1 to [`MAX_ACTUATORS`] actuators; the LQR cost weighs each by `lqr_r` in its own unit.
    pub actuators: Vec<ActuatorSpec>,
}

impl LearnerConfig {
    /// Measured states the learner takes.
    pub fn states(&self) -> usize {
        self.plant.as_ref().map_or(4, |p| p.states.len())
    }

    /// Actuators the learner drives.
    pub fn actuators(&self) -> usize {
        self.plant.as_ref().map_or(1, |p| p.actuators.len())
    }

    /// The scale of state `i` (`i` < [`Self::states`]).
    pub fn state_scale(&self, i: usize) -> f64 {
        self.plant.as_ref().map_or_else(|| self.input_scale[i], |p| p.states[i].scale)
    }

    /// The LQR cost's weight of state `i` (`i` < [`Self::states`]).
    pub fn lqr_weight(&self, i: usize) -> f64 {
        self.plant.as_ref().map_or_else(|| self.model_lqr.q[i], |p| p.states[i].weight)
    }

    /// The LQR cost's state weights, the diagonal of Q, one per state.
    pub fn cost_weights(&self) -> Vec<f64> {
        (0..self.states()).map(|i| self.lqr_weight(i)).collect()
    }

    /// Actuator `j` (`j` < [`Self::actuators`]).
    pub fn actuator(&self, j: usize) -> ActuatorSpec {
        match &self.plant {
            Some(p) => p.actuators[j],
            None => ActuatorSpec { min: -self.tau_max, max: self.tau_max, actuation: self.actuation },
        }
    }

    /// What the option table cannot check of a plant shape: its sizes and entries, and that only
    /// model_lqr takes one.
    pub(crate) fn validate_plant(&self) -> Result<(), String> {
        let Some(p) = &self.plant else { return Ok(()) };
        if self.algorithm != Algorithm::ModelLqr {
            return Err(format!(
                "algorithm = {}: only model_lqr takes a plant of its own shape; {} takes the pendubot's four states \
                 and one actuator within +-tau_max",
                self.algorithm.name(),
                self.algorithm.name()
            ));
        }
        let (n, m) = (p.states.len(), p.actuators.len());
        if !(1..=MAX_STATES).contains(&n) {
            return Err(format!("{n} states: a plant has 1 to {MAX_STATES}"));
        }
        if !(1..=MAX_ACTUATORS).contains(&m) {
            return Err(format!("{m} actuators: a plant has 1 to {MAX_ACTUATORS}"));
        }
        for (i, s) in p.states.iter().enumerate() {
            if !(s.scale.is_finite() && s.scale > 0.0) {
                return Err(format!("state {i}: scale = {} must be finite and > 0", s.scale));
            }
            if !(s.weight.is_finite() && s.weight >= 0.0) {
                return Err(format!("state {i}: weight = {} must be finite and >= 0", s.weight));
            }
        }
        for (j, a) in p.actuators.iter().enumerate() {
            if !(a.min.is_finite() && a.max.is_finite() && a.min <= 0.0 && a.max > 0.0) {
                return Err(format!(
                    "actuator {j}: min = {} and max = {} must be finite with min <= 0 < max: model_lqr regulates \
                     about zero action",
                    a.min, a.max
                ));
            }
        }
        Ok(())
    }
}

/// The speed scale of both links: 240 deg/s (4 pi / 3 rad/s). The paper is silent on input
/// scaling; the staged search (docs/REPRODUCTION.md, `scripts/search`) found dividing both speeds by
/// this best among scales from 2 to 8 rad/s, and it stayed 3-4 times better than the former
/// typical speeds (2 and 4 rad/s, `presets/typical-speeds.toml`) on seeds the search did not use.
const SPEED_SCALE: f64 = 4.0 * std::f64::consts::PI / 3.0;

impl Default for LearnerConfig {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::Adhdp,
            n_hidden: 6,
            gamma: 0.85,
            lambda: 0.85,
            activation: Activation::BipolarSigmoid,
            biases: false,
            init_range: 1.0,
            input_scale: InputScale::default(),
            nc: 50,
            tc: 0.05,
            na: 100,
            ta: 0.005,
            uc: 0.0,
            stop_rule: StopRule::HalfSquare,
            schedule: Schedule::default(),
            trace_cycles: TraceCycles::Refresh,
            critic_rule: CriticRule::ThroughCurrent,
            failure_value: FailureValue::Critic,
            gamma_in_critic_gradient: false,
            critic_renorm: 1.5,
            actor_renorm: 0.0,
            stuck: StuckRule::default(),
            critic_action: CriticAction::Continuous,
            actor_rule: ActorRule::Gradient,
            compare_margin: 0.1,
            trace_kind: TraceKind::Accumulating,
            exploration: Exploration::default(),
            forward_view: ForwardView::default(),
            model_network: ModelNetwork::default(),
            model_lqr: ModelLqr::default(),
            settle_steps: 6000,
            learning: true,
            tau_max: 0.5,
            actuation: Actuation::BangBang,
            seed: 0,
            plant: None,
        }
    }
}

/// The largest hidden layer the learner is compiled for.
pub const MAX_HIDDEN: usize = 16;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_schedule_runs_down_to_its_floor() {
        let s = Schedule::default();
        let mut rate = s.lc0;
        let mut seen = vec![];
        for step in 1..=40u64 {
            if s.due(step) {
                rate = s.next(rate);
                seen.push(rate);
            }
        }
        let expected = [0.25, 0.2, 0.15, 0.1, 0.05, 0.005, 0.005, 0.005];
        assert_eq!(seen.len(), expected.len());
        for (a, b) in seen.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{seen:?}");
        }
        assert!(!Schedule { every: 0, ..s }.due(5));
    }

    #[test]
    fn defaults_and_literal_are_valid_and_bad_values_are_named() {
        LearnerConfig::default().validate().unwrap();
        let bad = |c: LearnerConfig, what: &str| assert!(c.validate().unwrap_err().contains(what), "{what}");
        bad(LearnerConfig { n_hidden: 0, ..Default::default() }, "n_hidden");
        bad(LearnerConfig { lambda: 1.5, ..Default::default() }, "lambda");
        bad(LearnerConfig { gamma: -0.1, ..Default::default() }, "gamma");
        bad(LearnerConfig { schedule: Schedule { lc0: -0.1, ..Schedule::default() }, ..Default::default() }, "lc0");
        bad(LearnerConfig { input_scale: InputScale([1.0, 0.0, 1.0, 1.0]), ..Default::default() }, "scale_dq1");
        bad(LearnerConfig { tau_max: f64::NAN, ..Default::default() }, "tau_max");
    }
}
