//! Every choice of the learner, with the paper's values where it gives them and Si & Wang's
//! program's choices where it is silent.

use serde::{Deserialize, Serialize};

use crate::choice::{Choice, choice};
use crate::net::Activation;
use crate::table::Bound::{Exclusive, Inclusive, Unbounded};
use crate::table::option_table;

/// The most training cycles of one kind in one step: with 16 hidden neurons a step of
/// 10 000 critic, 10 000 actor and 10 000 model cycles takes milliseconds, so no value in range
/// makes a step run for long.
pub const MAX_CYCLES: i64 = 10_000;
/// The most passes of the offline forward-view fit: each pass runs over the recorded trial (at
/// most its last 20 000 steps), at each failure.
pub const MAX_FORWARD_VIEW_PASSES: i64 = 10;
/// The most failed trials the stuck rule compares.
pub const MAX_STUCK_TRIALS: i64 = 1_000;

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
    /// The torque of action `u` at magnitude `tau_max`: that of a symmetric actuator,
    /// [`ActuatorSpec::apply`] over [-tau_max, tau_max].
    pub fn torque(self, u: f64, tau_max: f64) -> f64 {
        ActuatorSpec { min: -tau_max, max: tau_max, actuation: self }.apply(u)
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

option_table! {
    /// HDP's model network: a 5-n-4 network (scaled state and torque over tau_max in, scaled state
    /// change out, linear output), trained online on every observed transition.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct ModelNetwork {
        "model_action" => action: ModelAction = ModelAction::Surrogate, choice(Model),
            "hdp: how the actor's gradient reaches u through the bang-bang torque",
            "hdp: how ∂J/∂u reaches u through the bang-bang torque: the model at τ_max u (`surrogate`), or at the \
             applied ±τ_max, straight through the sign (`applied`, 1)";
        "model_target" => target: ModelTarget = ModelTarget::Increment, choice(Model),
            "hdp: what the model network predicts",
            "hdp: the model network predicts the scaled state's change over the step, or `next_state` (1)";
        "lm" => rate: f64 = 0.1, real(Model, Inclusive(0.0), Unbounded),
            "hdp: learning rate of the model network",
            "hdp: the model network's learning rate";
        "Nm" => cycles: u32 = 10, int(Model, 0, Some(MAX_CYCLES)),
            "hdp: maximum model training cycles per transition",
            "hdp: the model network's cycles per transition";
        "Tm" => threshold: f64 = 1e-6, real(Model, Inclusive(0.0), Unbounded),
            "hdp: model cycles stop when half the squared prediction error is below this",
            "hdp: the half squared prediction error at which the model cycles stop";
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

option_table! {
    /// The options of `model_lqr`. Their defaults are the values `scripts/search --learner model_lqr`
    /// chose on seeds 0-99 of the printed pendubot (confirmed on seeds 100-199 of both plants,
    /// docs/REPRODUCTION.md); the trials to success barely move with the cost and the forgetting
    /// factor.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct ModelLqr {
        "rls_forgetting" => forgetting: f64 = 1.0, real(Model, Inclusive(0.0), Inclusive(1.0)),
            "model_lqr: forgetting factor of the recursive least squares (1: every transition weighs alike)",
            "model_lqr: a transition k steps old weighs `rls_forgetting`^k (1: all alike; the search found 0.95-1 \
             equal; 0 keeps one transition, too few for a model, so no gain is designed)";
        "lqr_every" => every: u32 = 5, int(Model, 1, None),
            "model_lqr: steps between gain updates inside a trial (and one after every failure)",
            "model_lqr: steps between gain updates inside a trial (one is always due after a failure)";
        "lqr_min_transitions" => min_transitions: u32 = 5, int(Model, 5, None),
            "model_lqr: transitions before the first model",
            "model_lqr: transitions before the first model (≥ 5: five parameters per state)";
        "lqr_weights" => q: LqrWeights = LqrWeights::default(), items(Model, [
            (0, Inclusive(0.0), Unbounded, "1/rad2",
                "model_lqr: weight of q1 in the LQR cost (diagonal of Q)",
                "model_lqr: Q, the diagonal state weights of the LQR cost"),
            (1, Inclusive(0.0), Unbounded, "s2/rad2", "model_lqr: weight of dq1 in the LQR cost (diagonal of Q)",
                "as `lqr_q1`"),
            (2, Inclusive(0.0), Unbounded, "1/rad2", "model_lqr: weight of q2 in the LQR cost (diagonal of Q)",
                "as `lqr_q1`"),
            (3, Inclusive(0.0), Unbounded, "s2/rad2", "model_lqr: weight of dq2 in the LQR cost (diagonal of Q)",
                "as `lqr_q1`"),
        ]),
            "Diagonal of Q.", "";
        "lqr_r" => r: f64 = 1.0, real(Model, Exclusive(0.0), Unbounded, "1/(N.m)2"),
            "model_lqr: weight R of the torque in the LQR cost",
            "model_lqr: R, the torque's weight";
        "lqr_explore" => explore: LqrExplore = LqrExplore::RandomSign, choice(Model),
            "model_lqr: the torque before the first model",
            "model_lqr: the torque before the first model: a random sign each step, or `random_surface` (0), τ_max \
             sign(w·x/scale) with w drawn per trial";
        /// With 1 the model is fitted to the torque the plant held, and the gain acts on the state
        /// predicted for when the torque arrives.
        "lqr_delay" => delay: u32 = 0, int(Model, 0, Some(1)),
            "model_lqr: steps the master delays the torque (0: Gauss-Seidel or dependency order; 1: FMUs stepped side by side, as libcosim and fmpy's simulate_ssp do)",
            "model_lqr: the master's torque delay in steps: 0 (Gauss-Seidel, or ordered by the declared \
             dependencies: OMSimulator, the project's master), 1 (side by side: libcosim, fmpy's `simulate_ssp`); \
             with 1 the model is fitted to the torque the plant held and the gain acts on the state predicted one \
             step ahead";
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

option_table! {
    /// Exploration: temporally correlated noise added to u before the sign, during learning only.
    /// n(t) = rho n(t-1) + sigma_k sqrt(1 - rho^2) w(t), w uniform with unit variance, reset to 0 at
    /// every trial start; sigma_k = sigma decay^(k-1) in trial k.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Exploration {
        "explore_sigma" => sigma: f64 = 0.0, real(Adhdp, Inclusive(0.0), Unbounded),
            "Exploration: standard deviation of the correlated noise added to u before the sign (0: none)",
            "temporally correlated noise n(t) = ρ n(t−1) + σ_k √(1−ρ²) w(t) (w uniform, unit variance, from the \
             learner's stream) added to u before the sign, during learning only; reset at each trial, σ_k = σ \
             decay^(k−1); σ = 0 draws nothing";
        "explore_rho" => rho: f64 = 0.9, real(Adhdp, Inclusive(0.0), Inclusive(1.0)),
            "Exploration: step-to-step correlation of the noise",
            "ρ of the noise (1: the noise stays at its start, 0)";
        "explore_decay" => decay: f64 = 1.0, real(Adhdp, Inclusive(0.0), Inclusive(1.0)),
            "Exploration: factor on explore_sigma after every failed trial",
            "the factor on σ after every failed trial";
    }
}

option_table! {
    /// The paper's forward view (eq. 17-18) played offline: at each failure the critic is also
    /// fitted, over the recorded trial, to the lambda-returns G(t) = r(t+1) + gamma ((1 - lambda)
    /// J(t+1) + lambda G(t+1)), with G = r at the failure.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct ForwardView {
        "forward_view" => enabled: bool = false, flag(Adhdp),
            "At each failure, also fit the critic to the recorded trial's lambda-returns (eq. 17-18, offline)",
            "the paper's forward view (eq. 17-18) offline: at each failure the critic is also fitted, last step \
             first, to the recorded trial's λ-returns G(t) = γ((1 − λ) J(t+1) + λ G(t+1)), G = r at the failure (at \
             most the last 20 000 steps are recorded)";
        "forward_view_rate" => rate: f64 = 0.05, real(Adhdp, Inclusive(0.0), Unbounded),
            "Critic learning rate of the offline forward-view fit",
            "the offline fit's critic learning rate";
        "forward_view_passes" => passes: u32 = 1, int(Adhdp, 1, Some(MAX_FORWARD_VIEW_PASSES)),
            "Passes of the offline forward-view fit over the trial",
            "passes of the offline fit over the recorded trial";
    }
}

option_table! {
    /// Learning rates l_c(t) and l_a(t): both drop by `decrement` every `every` steps, and a rate
    /// that falls below `threshold` is set to `floor` and stays there.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Schedule {
        "lc0" => lc0: f64 = 0.3, real(Common, Inclusive(0.0), Unbounded),
            "Initial critic learning rate",
            "initial critic learning rate (0: the critic does not learn)";
        "la0" => la0: f64 = 0.3, real(Common, Inclusive(0.0), Unbounded),
            "Initial actor learning rate",
            "initial actor learning rate (0: the actor does not learn)";
        "lr_decrement" => decrement: f64 = 0.05, real(Common, Inclusive(0.0), Unbounded),
            "Subtracted from both learning rates every lr_every steps",
            "both rates drop by this every `lr_every` steps";
        "lr_every" => every: u32 = 5, int(Common, 0, None),
            "Steps between learning-rate decrements (0: constant rates)",
            "steps between the decrements (0: constant rates)";
        "lr_threshold" => threshold: f64 = 0.01, real(Common, Inclusive(0.0), Unbounded),
            "A rate that falls below this is set to lr_floor",
            "a rate below the threshold is set to the floor";
        "lr_floor" => floor: f64 = 0.005, real(Common, Inclusive(0.0), Unbounded),
            "Final learning rate",
            "the rate a schedule ends at";
        "lr_reset_each_trial" => reset_each_trial: bool = true, flag(Common),
            "Restart the learning-rate schedule at every trial (else once per run)",
            "the schedule restarts at every trial (Si & Wang) or runs once over the whole run";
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

option_table! {
    /// Re-initialise all weights when the last failed trials have nearly equal lengths (Si & Wang's
    /// "stuck" rule): a learner that keeps failing the same way starts afresh. Off by default: on
    /// the pendubot, re-initialising throws away what was learned far more often than it rescues a
    /// stuck learner (docs/REPRODUCTION.md); presets/cartpole-si.toml turns it on, as Si & Wang's
    /// program has it.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub struct StuckRule {
        "stuck_reinit" => enabled: bool = false, flag(Common),
            "Re-initialise all weights when the last failed trials have nearly equal lengths",
            "re-initialise all weights when the last `stuck_trials` failed trials have lengths within \
             `stuck_tolerance` steps of each other (Si & Wang's \"stuck\" rule; partly random search, so every \
             success table needs a no-learning baseline). Off by default: on the pendubot it discards what was \
             learned (docs/REPRODUCTION.md); `presets/cartpole-si.toml` turns it on";
        "stuck_trials" => trials: u32 = 3, int(Common, 2, Some(MAX_STUCK_TRIALS)),
            "Failed trials compared by the stuck rule",
            "failed trials the stuck rule compares (at least two, to compare lengths)";
        "stuck_tolerance" => tolerance: u64 = 5, int(Common, 0, None),
            "Trial lengths within this many steps count as equal",
            "trial lengths within this many steps of each other count as equal";
    }
}

option_table! {
    root
    /// Every choice of the learner: the option table. Each entry is one option (or a section of
    /// them), with its name, default, range, unit, description and notes; validation, the
    /// controller FMU's parameters (in this order) and docs/learners.md's tables come from it.
    #[derive(Clone, Debug, PartialEq)]
    pub struct LearnerConfig {
        "algorithm" => algorithm: Algorithm = Algorithm::Adhdp, choice(Common),
            "Learner: ADHDP(lambda) (lambda = 0 is ADHDP), HDP(lambda) with a model network, or a linear model's LQR re-solved online",
            "the learner: `adhdp` (0), `hdp` (1) or `model_lqr` (2), above";
        "lambda" => lambda: f64 = 0.85, real(Common, Inclusive(0.0), Inclusive(1.0)),
            "Eligibility-trace decay lambda (0: plain ADHDP)",
            "trace decay λ; 0 is ADHDP (HDP with `hdp`)";
        "gamma" => gamma: f64 = 0.85, real(Common, Inclusive(0.0), Inclusive(1.0)),
            "Discount factor gamma",
            "discount γ";
        "n_hidden" => n_hidden: usize = 6, int(Common, 1, Some(MAX_HIDDEN as i64)),
            "Hidden neurons of every network (structural)",
            "hidden neurons of every network";
        "activation" => activation: Activation = Activation::BipolarSigmoid, choice(Common),
            "Activation of the hidden layers of the actor and critic",
            "hidden and actor-output activation: `(1 − e^−z)/(1 + e^−z)` (Si & Wang), or `tanh` (1)";
        "biases" => biases: bool = false, flag(Common),
            "Biases in the hidden layers and outputs",
            "biases in hidden layers and outputs (Si & Wang: none)";
        "init_range" => init_range: f64 = 1.0, real(Common, Inclusive(0.0), Unbounded),
            "Initial weights uniform in [-init_range, init_range)",
            "initial weights uniform in `[−init_range, init_range)` (\"random normalized weights\"; 0: all zero)";
        "input_scale" => input_scale: InputScale = InputScale::default(), items(Common, [
            (0, Exclusive(0.0), Unbounded, "rad", "Input scaling of q1: the networks see q1 divided by this",
                "the failure bound of q1 (as Si & Wang scale by bounds)"),
            (1, Exclusive(0.0), Unbounded, "rad/s", "Input scaling of dq1: the networks see dq1 divided by this",
                "240°/s = 4π/3 rad/s for both speeds, the staged search's best reading under the former arithmetic \
                 (`scripts/search`, docs/REPRODUCTION.md) and 6–8 times better than the former typical speeds (2 and \
                 4 rad/s, `presets/typical-speeds.toml`: 2 % / 3 % against 17 % / 19 %); the current search goes on \
                 to `presets/searched.toml`"),
            (2, Exclusive(0.0), Unbounded, "rad", "Input scaling of q2: the networks see q2 divided by this",
                "the failure bound of q2; all four scales at 1 feed raw SI values"),
            (3, Exclusive(0.0), Unbounded, "rad/s", "Input scaling of dq2: the networks see dq2 divided by this",
                "as `scale_dq1`"),
        ]),
            "Network inputs are x_i / input_scale_i (all ones feeds raw SI values).", "";
        "Nc" => nc: u32 = 50, int(Common, 0, Some(MAX_CYCLES)),
            "Maximum critic training cycles per step",
            "critic cycles per step (the most any step may run is the table's maximum)";
        "Tc" => tc: f64 = 0.05, real(Common, Inclusive(0.0), Unbounded),
            "Critic stop threshold (see stop_rule)",
            "the critic cycles stop once the critic error passes it under `stop_rule`";
        "Na" => na: u32 = 100, int(Common, 0, Some(MAX_CYCLES)),
            "Maximum actor training cycles per step",
            "actor cycles per step";
        "Ta" => ta: f64 = 0.005, real(Common, Inclusive(0.0), Unbounded),
            "Actor stop threshold (see stop_rule)",
            "the actor cycles stop once the actor error passes it";
        "Uc" => uc: f64 = 0.0, real(Common),
            "Desired ultimate objective of the actor error J - Uc",
            "desired objective `U_c`";
        "stop_rule" => stop_rule: StopRule = StopRule::HalfSquare, choice(Common),
            "Inner-loop stop rule: when a critic or actor cycle loop stops before its Nc or Na cycles",
            "stop a loop when `½e² < T` (Si & Wang's program) or `absolute` (1): `|e| < T` (the paper's words)";
        "schedule" => schedule: Schedule = Schedule::default(), section(),
            "Learning rates l_c(t) and l_a(t).", "";
        "trace_cycles" => trace_cycles: TraceCycles = TraceCycles::Refresh, choice(Common),
            "How the eligibility trace is used over the critic cycles of one step",
            "how the trace meets the internal cycles: each cycle moves along `γλ e(t−1) + ∂J(t)/∂W_c` at the \
             current weights (`refresh`), along the first cycle's trace unchanged (`frozen`, 1), or along the trace \
             in the first cycle and the plain gradient after (`first_cycle_only`, 2); the trace kept for the next \
             step is always `γλ e(t−1)` plus the gradient at the step's first evaluation";
        "failure_value" => failure_value: FailureValue = FailureValue::Critic, choice(Common),
            "The critic's target J(t) at a failure",
            "`J(t)` in `e_c` at a failure: the critic's own output (Si & Wang) or `zero` (1), a terminal value";
        "gamma_in_critic_gradient" => gamma_in_critic_gradient: bool = false, flag(Common),
            "Scale the critic step by gamma (Si & Wang's program)",
            "scale the critic step by γ, the derivative of `e_c` through `J(t)` (Si & Wang's program); eq. 4 and 19 \
             have no such factor";
        "critic_renorm" => critic_renorm: f64 = 1.5, real(Common, Inclusive(0.0), Unbounded),
            "Divide a critic layer by its largest |weight| above this (0: never)",
            "divide a critic layer by its largest `|w|` when that exceeds this (Si & Wang: 1.5); 0 = never";
        "actor_renorm" => actor_renorm: f64 = 0.0, real(Common, Inclusive(0.0), Unbounded),
            "Divide an actor layer by its largest |weight| above this (0: never)",
            "the same for the actor's layers, after each actor cycle; 0 = never (Si & Wang renormalise only the \
             critic)";
        "stuck" => stuck: StuckRule = StuckRule::default(), section(),
            "Si & Wang's stuck rule.", "";
        /// On a plant where the critic's action signal is unreliable, updates that no failure asked
        /// for move a working switching surface off its narrow set (docs/REPRODUCTION.md); a weights
        /// file records that the actor settled. Runs that end at a trial of this length are the
        /// same as without the rule.
        "settle_steps" => settle_steps: u64 = 6000, int(Common, 0, None),
            "A trial this long settles the actor: it trains again only after the next failure (0: never)",
            "a trial this long settles the actor: it trains again only after the next failure (0 = never; \
             \"Settling\" above)";
        "learning" => learning: bool = true, flag(Common),
            "Train the networks; false freezes them (evaluation)",
            "false freezes what was learned: evaluation, or a no-learning baseline (the stuck rule still applies; \
             model_lqr without a model keeps exploring); tunable in the FMU";
        "tau_max" => tau_max: f64 = 0.5, real(Common, Exclusive(0.0), Unbounded, "N.m"),
            "Magnitude of the bang-bang torque",
            "bang-bang torque";
        "seed" => seed: u64 = 0, int(Common, 0, None),
            "Seed of the initial weights and re-initialisations (ChaCha8, stream 1)",
            "initial weights and re-initialisations (ChaCha8, stream 1; the plant uses stream 0, so both may take \
             the run's seed)";
        "critic_rule" => critic_rule: CriticRule = CriticRule::ThroughCurrent, choice(Adhdp),
            "The critic's error and update rule",
            "the critic update as eq. 4 and 19-20 print it and Si & Wang's program does it (the gradient through \
             J(t), J(t) fitted to (J(t−1) − r)/γ, trace of ∂J(t)/∂W_c), or `temporal_difference` (1): TD(λ), J(t−1) \
             moved toward r + γJ(t) along a trace of ∂J(t−1)/∂W_c — the reading under which the paper's forward view \
             (eq. 17-18) and its equivalence (eq. 11) hold";
        "critic_action" => critic_action: CriticAction = CriticAction::Continuous, choice(Adhdp),
            "The action the critic sees",
            "the critic's action input: the actor's continuous u (the paper), or `applied` (1): the ±1 the plant \
             received (after exploration); the gradient actor rule then takes ∂J/∂u at ±1, straight through the sign";
        "actor_rule" => actor_rule: ActorRule = ActorRule::Gradient, choice(Adhdp),
            "The actor's update rule",
            "the actor update: gradient of `J − U_c` through ∂J/∂u (eq. 3, 5); `compare` (1): u moved toward the \
             better of J(x, +1) and J(x, −1) until `u a* > compare_margin`; `random_sign` (2): a diagnostic control, \
             not a remedy — ∂J/∂u with a random sign at each step";
        "compare_margin" => compare_margin: f64 = 0.1, real(Adhdp, Inclusive(0.0), Inclusive(1.0)),
            "With actor_rule = compare: the agreement u a* the actor is trained to",
            "agreement `u a*` the `compare` rule trains to (1 is never reached: the rule then runs all `Na` cycles)";
        "trace_kind" => trace_kind: TraceKind = TraceKind::Accumulating, choice(Adhdp),
            "Kind of eligibility trace of the critic (eq. 19-20)",
            "the eligibility trace: eq. 20's `γλe + g`; `replacing` (1): per weight the larger in magnitude of `γλe` \
             and `g`; `dutch` (2): `γλe + (1 − l_c γλ e·g) g`. With λ = 0 all three are plain ADHDP bit for bit";
        "exploration" => exploration: Exploration = Exploration::default(), section(),
            "Exploration noise.", "";
        "forward_view" => forward_view: ForwardView = ForwardView::default(), section(),
            "The forward view, offline.", "";
        "model_network" => model_network: ModelNetwork = ModelNetwork::default(), section(),
            "HDP's model network (`algorithm = hdp`).", "";
        "model_lqr" => model_lqr: ModelLqr = ModelLqr::default(), section(),
            "The options of `algorithm = model_lqr`.", "";
        "actuation" => actuation: Actuation = Actuation::BangBang, choice(Common),
            "How the action becomes the torque: bang-bang tau_max sign(u) (the paper), or continuous tau_max u within +-tau_max",
            "`bang_bang` (0): τ_max sign(u), the paper's; `continuous` (1): τ_max u saturated at ±τ_max (model_lqr: \
             the saturated −Kx; the networks: the action before the sign)";
        /// None is the pendubot's: four states scaled by `input_scale` and weighed by
        /// `lqr_weights`, one actuator within +-`tau_max` acting as `actuation` says.
        "plant" => plant: Option<PlantShape> = None, plain(),
            "A plant of its own shape (model_lqr only): its states' scales and cost weights and its actuators' \
             ranges; no option, it comes from a plant's interface file.",
            "";
    }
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
    /// continuous `max` u within [min, max].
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
    /// The pendubot's state as the networks see it: each entry over its input scale. A learner
    /// of the pendubot's shape is only ever given four states; a missing one is NaN.
    pub fn scaled_state(&self, x: &[f64]) -> nalgebra::Vector4<f64> {
        nalgebra::Vector4::from_fn(|i, _| x.get(i).copied().unwrap_or(f64::NAN) / self.input_scale[i])
    }

    /// The torque of action `u`: `actuation` at magnitude `tau_max`.
    pub fn torque(&self, u: f64) -> f64 {
        self.actuation.torque(u, self.tau_max)
    }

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
