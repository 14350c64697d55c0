//! The option table: every option of [`LearnerConfig`] once, with its name, the field it sets, its
//! range, unit and description. [`LearnerConfig::validate`] checks the table's ranges, the
//! controller FMU declares one parameter per row (the range it declares is the range validation
//! accepts), and docs/learners.md's option tables are generated from it ([`markdown`]).
//!
//! Defaults are the `Default` impls of the configuration's types; a row reads its default from
//! `LearnerConfig::default()`.

use crate::choice::Choice;
use crate::config::{InputScale, LearnerConfig, LqrWeights};

/// One end of a real option's range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    Unbounded,
    /// The value itself is allowed.
    Inclusive(f64),
    /// Values beyond it are allowed, the value itself is not. FMI declares inclusive bounds only,
    /// so an FMU declares no bound here and says it in the description.
    Exclusive(f64),
}

impl Bound {
    /// The bound an FMI variable declares: an inclusive one.
    pub fn declared(self) -> Option<f64> {
        match self {
            Self::Inclusive(v) => Some(v),
            _ => None,
        }
    }
}

/// How an option's value is read from and written into a configuration. Integers travel as i64
/// (the fields are u32, u64 and usize; FMUs carry them as Int32 within the declared range).
#[derive(Clone, Copy)]
pub enum Access {
    Real(fn(&LearnerConfig) -> f64, fn(&mut LearnerConfig, f64)),
    Integer(fn(&LearnerConfig) -> i64, fn(&mut LearnerConfig, i64)),
    Flag(fn(&LearnerConfig) -> bool, fn(&mut LearnerConfig, bool)),
    /// A choice by its code, with its items' (name, meaning) in code order.
    Choice(fn(&LearnerConfig) -> i32, fn(&mut LearnerConfig, i32), fn() -> Vec<(&'static str, &'static str)>),
}

/// Which learners an option concerns; docs/learners.md has a table for each group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// Every learner (the networks, the training loops, the schedule, the rules around them).
    Common,
    /// The ADHDP(λ) variants: the critic's rule and input, the actor's rule, the trace, exploration, the forward view.
    Adhdp,
    /// HDP(λ)'s model network and model_lqr.
    Model,
}

impl Group {
    pub const ALL: [Group; 3] = [Group::Common, Group::Adhdp, Group::Model];

    pub fn key(self) -> &'static str {
        match self {
            Self::Common => "common",
            Self::Adhdp => "adhdp",
            Self::Model => "model",
        }
    }
}

/// One option.
#[derive(Clone, Copy)]
pub struct LearnerOption {
    /// The one name: FMU parameter, `adhdp-run --set` key, preset key, sweep grid key.
    pub name: &'static str,
    /// The field of [`LearnerConfig`] it sets, as a path.
    pub field: &'static str,
    pub access: Access,
    /// Reals: the range.
    pub min: Bound,
    pub max: Bound,
    /// Integers: the range (inclusive; `None`: no upper bound).
    pub int_min: i64,
    pub int_max: Option<i64>,
    pub unit: Option<&'static str>,
    /// One sentence: what the option is ([`Self::fmu_description`] adds the range where FMI
    /// cannot declare it).
    pub description: &'static str,
    /// More for docs/learners.md: why the default, what the alternatives do, what the paper says.
    pub notes: &'static str,
    pub group: Group,
}

impl LearnerOption {
    const fn new(name: &'static str, field: &'static str, access: Access, group: Group) -> Self {
        Self {
            name,
            field,
            access,
            min: Bound::Unbounded,
            max: Bound::Unbounded,
            int_min: 0,
            int_max: None,
            unit: None,
            description: "",
            notes: "",
            group,
        }
    }

    const fn range(mut self, min: Bound, max: Bound) -> Self {
        self.min = min;
        self.max = max;
        self
    }

    const fn ints(mut self, min: i64, max: Option<i64>) -> Self {
        self.int_min = min;
        self.int_max = max;
        self
    }

    const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }

    const fn doc(mut self, description: &'static str, notes: &'static str) -> Self {
        self.description = description;
        self.notes = notes;
        self
    }

    /// The FMU parameter's description: [`Self::description`], and the range where a bound is
    /// exclusive, since FMI declares inclusive bounds only.
    pub fn fmu_description(&self) -> String {
        let exclusive = |b: Bound| matches!(b, Bound::Exclusive(_));
        if matches!(self.access, Access::Real(..)) && (exclusive(self.min) || exclusive(self.max)) {
            format!("{}; {}", self.description, self.range_text())
        } else {
            self.description.to_owned()
        }
    }

    /// The range as docs and messages write it: `[0, 1]`, `> 0`, `1 … 16`; empty for flags and choices.
    pub fn range_text(&self) -> String {
        let num = |v: f64| format!("{v}");
        match self.access {
            Access::Real(..) => match (self.min, self.max) {
                (Bound::Unbounded, Bound::Unbounded) => "finite".into(),
                (Bound::Inclusive(lo), Bound::Unbounded) => format!("≥ {}", num(lo)),
                (Bound::Exclusive(lo), Bound::Unbounded) => format!("> {}", num(lo)),
                (lo, hi) => {
                    let open = |b: Bound, incl: &'static str, excl: &'static str| match b {
                        Bound::Inclusive(v) => (incl, num(v)),
                        Bound::Exclusive(v) => (excl, num(v)),
                        Bound::Unbounded => (excl, "∞".into()),
                    };
                    let ((l, lv), (r, rv)) = (open(lo, "[", "("), open(hi, "]", ")"));
                    let lv = if lo == Bound::Unbounded { "−∞".into() } else { lv };
                    format!("{l}{lv}, {rv}{r}")
                }
            },
            Access::Integer(..) => match self.int_max {
                Some(hi) => format!("{} … {hi}", self.int_min),
                None => format!("≥ {}", self.int_min),
            },
            Access::Flag(..) | Access::Choice(..) => String::new(),
        }
    }

    /// Whether `cfg`'s value of this option is in its range; the message names the option, its
    /// value and the range.
    pub fn check(&self, cfg: &LearnerConfig) -> Result<(), String> {
        match self.access {
            Access::Real(get, _) => {
                let v = get(cfg);
                let above = match self.min {
                    Bound::Unbounded => true,
                    Bound::Inclusive(lo) => v >= lo,
                    Bound::Exclusive(lo) => v > lo,
                };
                let below = match self.max {
                    Bound::Unbounded => true,
                    Bound::Inclusive(hi) => v <= hi,
                    Bound::Exclusive(hi) => v < hi,
                };
                if v.is_finite() && above && below {
                    Ok(())
                } else {
                    Err(format!("{} = {v} must be finite and {}", self.name, self.range_text()))
                }
            }
            Access::Integer(get, _) => self.check_integer(get(cfg)),
            Access::Flag(..) | Access::Choice(..) => Ok(()),
        }
    }

    /// Whether `v` is in an integer option's range, before it is cast into the field's type.
    pub fn check_integer(&self, v: i64) -> Result<(), String> {
        if v >= self.int_min && self.int_max.is_none_or(|hi| v <= hi) {
            Ok(())
        } else {
            Err(format!("{} = {v} must be {}", self.name, self.range_text()))
        }
    }

    /// The default as docs write it.
    pub fn default_text(&self) -> String {
        let d = LearnerConfig::default();
        match self.access {
            Access::Real(get, _) => {
                let v = get(&d);
                match self.unit {
                    Some("rad") => format!("{v:.4} ({}°)", round(v.to_degrees())),
                    Some("rad/s") => format!("{v:.4} ({}°/s)", round(v.to_degrees())),
                    _ => format!("{v}"),
                }
            }
            Access::Integer(get, _) => get(&d).to_string(),
            Access::Flag(get, _) => get(&d).to_string(),
            Access::Choice(get, _, items) => {
                let code = get(&d);
                format!("`{}` ({code})", items()[code as usize].0)
            }
        }
    }
}

fn round(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

use Bound::{Exclusive, Inclusive, Unbounded};
use Group::{Adhdp, Common, Model};

/// The items of a choice for [`Access::Choice`].
fn items<C: Choice>() -> Vec<(&'static str, &'static str)> {
    C::ITEMS.iter().map(|&(_, name, meaning)| (name, meaning)).collect()
}

macro_rules! real {
    ($name:literal, $group:expr, $($f:ident).+) => {
        LearnerOption::new($name, stringify!($($f).+), Access::Real(|c| c.$($f).+, |c, v| c.$($f).+ = v), $group)
    };
}
macro_rules! int {
    ($name:literal, $group:expr, $($f:ident).+) => {
        LearnerOption::new(
            $name,
            stringify!($($f).+),
            Access::Integer(|c| c.$($f).+ as i64, |c, v| c.$($f).+ = v as _),
            $group,
        )
    };
}
macro_rules! flag {
    ($name:literal, $group:expr, $($f:ident).+) => {
        LearnerOption::new($name, stringify!($($f).+), Access::Flag(|c| c.$($f).+, |c, v| c.$($f).+ = v), $group)
    };
}
macro_rules! choice {
    ($name:literal, $group:expr, $ty:ty, $($f:ident).+) => {
        LearnerOption::new(
            $name,
            stringify!($($f).+),
            Access::Choice(
                |c| Choice::code(c.$($f).+),
                |c, v| {
                    if let Some(v) = <$ty as Choice>::from_code(v) {
                        c.$($f).+ = v
                    }
                },
                items::<$ty>,
            ),
            $group,
        )
    };
}
/// An item of a named array field (`input_scale[i]`, `model_lqr.q[i]`).
macro_rules! item {
    ($names:expr, $i:literal, $group:expr, $field:literal, $($f:ident).+) => {
        LearnerOption::new(
            $names[$i],
            concat!($field, "[", $i, "]"),
            Access::Real(|c| c.$($f).+[$i], |c, v| c.$($f).+[$i] = v),
            $group,
        )
    };
}

/// The most training cycles of one kind in one step: with 16 hidden neurons a step of
/// 10 000 critic, 10 000 actor and 10 000 model cycles takes milliseconds, so no value in range
/// makes a step run for long.
pub const MAX_CYCLES: i64 = 10_000;
/// The most passes of the offline forward-view fit: each pass runs over the recorded trial (at
/// most its last 20 000 steps), at each failure.
pub const MAX_FORWARD_VIEW_PASSES: i64 = 10;
/// The most failed trials the stuck rule compares.
pub const MAX_STUCK_TRIALS: i64 = 1_000;

/// Every option of [`LearnerConfig`], in the controller FMU's parameter order.
pub static OPTIONS: &[LearnerOption] = &[
    choice!("algorithm", Common, crate::config::Algorithm, algorithm).doc(
        "Learner: ADHDP(lambda) (lambda = 0 is ADHDP), HDP(lambda) with a model network, or a linear model's LQR re-solved online",
        "the learner: `adhdp` (0), `hdp` (1) or `model_lqr` (2), above",
    ),
    real!("lambda", Common, lambda).range(Inclusive(0.0), Inclusive(1.0)).doc(
        "Eligibility-trace decay lambda (0: plain ADHDP)",
        "trace decay λ; 0 is ADHDP (HDP with `hdp`)",
    ),
    real!("gamma", Common, gamma).range(Inclusive(0.0), Inclusive(1.0)).doc("Discount factor gamma", "discount γ"),
    int!("n_hidden", Common, n_hidden).ints(1, Some(crate::config::MAX_HIDDEN as i64)).doc(
        "Hidden neurons of every network (structural)",
        "hidden neurons of every network",
    ),
    choice!("activation", Common, crate::net::Activation, activation).doc(
        "Activation of the hidden layers of the actor and critic",
        "hidden and actor-output activation: `(1 − e^−z)/(1 + e^−z)` (Si & Wang), or `tanh` (1)",
    ),
    flag!("biases", Common, biases).doc(
        "Biases in the hidden layers and outputs",
        "biases in hidden layers and outputs (Si & Wang: none)",
    ),
    real!("init_range", Common, init_range).range(Inclusive(0.0), Unbounded).doc(
        "Initial weights uniform in [-init_range, init_range)",
        "initial weights uniform in `[−init_range, init_range)` (\"random normalized weights\"; 0: all zero)",
    ),
    item!(InputScale::NAMES, 0, Common, "input_scale", input_scale).range(Exclusive(0.0), Unbounded).unit("rad").doc(
        "Input scaling of q1: the networks see q1 divided by this",
        "the failure bound of q1 (as Si & Wang scale by bounds)",
    ),
    item!(InputScale::NAMES, 1, Common, "input_scale", input_scale).range(Exclusive(0.0), Unbounded).unit("rad/s").doc(
        "Input scaling of dq1: the networks see dq1 divided by this",
        "240°/s = 4π/3 rad/s for both speeds, the staged search's best reading under the former arithmetic \
         (`scripts/search`, docs/REPRODUCTION.md) and 6–8 times better than the former typical speeds (2 and 4 rad/s, \
         `presets/typical-speeds.toml`: 2 % / 3 % against 17 % / 19 %); the current search goes on to \
         `presets/searched.toml`",
    ),
    item!(InputScale::NAMES, 2, Common, "input_scale", input_scale).range(Exclusive(0.0), Unbounded).unit("rad").doc(
        "Input scaling of q2: the networks see q2 divided by this",
        "the failure bound of q2; all four scales at 1 feed raw SI values",
    ),
    item!(InputScale::NAMES, 3, Common, "input_scale", input_scale).range(Exclusive(0.0), Unbounded).unit("rad/s").doc(
        "Input scaling of dq2: the networks see dq2 divided by this",
        "as `scale_dq1`",
    ),
    int!("Nc", Common, nc).ints(0, Some(MAX_CYCLES)).doc(
        "Maximum critic training cycles per step",
        "critic cycles per step (the most any step may run is the table's maximum)",
    ),
    real!("Tc", Common, tc).range(Inclusive(0.0), Unbounded).doc(
        "Critic stop threshold (see stop_rule)",
        "the critic cycles stop once the critic error passes it under `stop_rule`",
    ),
    int!("Na", Common, na).ints(0, Some(MAX_CYCLES)).doc(
        "Maximum actor training cycles per step",
        "actor cycles per step",
    ),
    real!("Ta", Common, ta).range(Inclusive(0.0), Unbounded).doc(
        "Actor stop threshold (see stop_rule)",
        "the actor cycles stop once the actor error passes it",
    ),
    real!("Uc", Common, uc).doc("Desired ultimate objective of the actor error J - Uc", "desired objective `U_c`"),
    choice!("stop_rule", Common, crate::config::StopRule, stop_rule).doc(
        "Inner-loop stop rule: when a critic or actor cycle loop stops before its Nc or Na cycles",
        "stop a loop when `½e² < T` (Si & Wang's program) or `absolute` (1): `|e| < T` (the paper's words)",
    ),
    real!("lc0", Common, schedule.lc0).range(Inclusive(0.0), Unbounded).doc(
        "Initial critic learning rate",
        "initial critic learning rate (0: the critic does not learn)",
    ),
    real!("la0", Common, schedule.la0).range(Inclusive(0.0), Unbounded).doc(
        "Initial actor learning rate",
        "initial actor learning rate (0: the actor does not learn)",
    ),
    real!("lr_decrement", Common, schedule.decrement).range(Inclusive(0.0), Unbounded).doc(
        "Subtracted from both learning rates every lr_every steps",
        "both rates drop by this every `lr_every` steps",
    ),
    int!("lr_every", Common, schedule.every).ints(0, None).doc(
        "Steps between learning-rate decrements (0: constant rates)",
        "steps between the decrements (0: constant rates)",
    ),
    real!("lr_threshold", Common, schedule.threshold).range(Inclusive(0.0), Unbounded).doc(
        "A rate that falls below this is set to lr_floor",
        "a rate below the threshold is set to the floor",
    ),
    real!("lr_floor", Common, schedule.floor).range(Inclusive(0.0), Unbounded).doc(
        "Final learning rate",
        "the rate a schedule ends at",
    ),
    flag!("lr_reset_each_trial", Common, schedule.reset_each_trial).doc(
        "Restart the learning-rate schedule at every trial (else once per run)",
        "the schedule restarts at every trial (Si & Wang) or runs once over the whole run",
    ),
    choice!("trace_cycles", Common, crate::config::TraceCycles, trace_cycles).doc(
        "How the eligibility trace is used over the critic cycles of one step",
        "how the trace meets the internal cycles: each cycle moves along `γλ e(t−1) + ∂J(t)/∂W_c` at the current \
         weights (`refresh`), along the first cycle's trace unchanged (`frozen`, 1), or along the trace in the first \
         cycle and the plain gradient after (`first_cycle_only`, 2); the trace kept for the next step is always \
         `γλ e(t−1)` plus the gradient at the step's first evaluation",
    ),
    choice!("failure_value", Common, crate::config::FailureValue, failure_value).doc(
        "The critic's target J(t) at a failure",
        "`J(t)` in `e_c` at a failure: the critic's own output (Si & Wang) or `zero` (1), a terminal value",
    ),
    flag!("gamma_in_critic_gradient", Common, gamma_in_critic_gradient).doc(
        "Scale the critic step by gamma (Si & Wang's program)",
        "scale the critic step by γ, the derivative of `e_c` through `J(t)` (Si & Wang's program); eq. 4 and 19 have \
         no such factor",
    ),
    real!("critic_renorm", Common, critic_renorm).range(Inclusive(0.0), Unbounded).doc(
        "Divide a critic layer by its largest |weight| above this (0: never)",
        "divide a critic layer by its largest `|w|` when that exceeds this (Si & Wang: 1.5); 0 = never",
    ),
    real!("actor_renorm", Common, actor_renorm).range(Inclusive(0.0), Unbounded).doc(
        "Divide an actor layer by its largest |weight| above this (0: never)",
        "the same for the actor's layers, after each actor cycle; 0 = never (Si & Wang renormalise only the critic)",
    ),
    flag!("stuck_reinit", Common, stuck.enabled).doc(
        "Re-initialise all weights when the last failed trials have nearly equal lengths",
        "re-initialise all weights when the last `stuck_trials` failed trials have lengths within `stuck_tolerance` \
         steps of each other (Si & Wang's \"stuck\" rule; partly random search, so every success table needs a \
         no-learning baseline). Off by default: on the pendubot it discards what was learned (docs/REPRODUCTION.md); \
         `presets/cartpole-si.toml` turns it on",
    ),
    int!("stuck_trials", Common, stuck.trials).ints(2, Some(MAX_STUCK_TRIALS)).doc(
        "Failed trials compared by the stuck rule",
        "failed trials the stuck rule compares (at least two, to compare lengths)",
    ),
    int!("stuck_tolerance", Common, stuck.tolerance).ints(0, None).doc(
        "Trial lengths within this many steps count as equal",
        "trial lengths within this many steps of each other count as equal",
    ),
    int!("settle_steps", Common, settle_steps).ints(0, None).doc(
        "A trial this long settles the actor: it trains again only after the next failure (0: never)",
        "a trial this long settles the actor: it trains again only after the next failure (0 = never; \"Settling\" above)",
    ),
    flag!("learning", Common, learning).doc(
        "Train the networks; false freezes them (evaluation)",
        "false freezes what was learned: evaluation, or a no-learning baseline (the stuck rule still applies; model_lqr \
         without a model keeps exploring); tunable in the FMU",
    ),
    real!("tau_max", Common, tau_max).range(Exclusive(0.0), Unbounded).unit("N.m").doc(
        "Magnitude of the bang-bang torque",
        "bang-bang torque",
    ),
    int!("seed", Common, seed).ints(0, None).doc(
        "Seed of the initial weights and re-initialisations (ChaCha8, stream 1)",
        "initial weights and re-initialisations (ChaCha8, stream 1; the plant uses stream 0, so both may take the \
         run's seed)",
    ),
    choice!("critic_rule", Adhdp, crate::config::CriticRule, critic_rule).doc(
        "The critic's error and update rule",
        "the critic update as eq. 4 and 19-20 print it and Si & Wang's program does it (the gradient through J(t), J(t) \
         fitted to (J(t−1) − r)/γ, trace of ∂J(t)/∂W_c), or `temporal_difference` (1): TD(λ), J(t−1) moved toward \
         r + γJ(t) along a trace of ∂J(t−1)/∂W_c — the reading under which the paper's forward view (eq. 17-18) and \
         its equivalence (eq. 11) hold",
    ),
    choice!("critic_action", Adhdp, crate::config::CriticAction, critic_action).doc(
        "The action the critic sees",
        "the critic's action input: the actor's continuous u (the paper), or `applied` (1): the ±1 the plant received \
         (after exploration); the gradient actor rule then takes ∂J/∂u at ±1, straight through the sign",
    ),
    choice!("actor_rule", Adhdp, crate::config::ActorRule, actor_rule).doc(
        "The actor's update rule",
        "the actor update: gradient of `J − U_c` through ∂J/∂u (eq. 3, 5); `compare` (1): u moved toward the better of \
         J(x, +1) and J(x, −1) until `u a* > compare_margin`; `random_sign` (2): a diagnostic control, not a remedy — \
         ∂J/∂u with a random sign at each step",
    ),
    real!("compare_margin", Adhdp, compare_margin).range(Inclusive(0.0), Inclusive(1.0)).doc(
        "With actor_rule = compare: the agreement u a* the actor is trained to",
        "agreement `u a*` the `compare` rule trains to (1 is never reached: the rule then runs all `Na` cycles)",
    ),
    choice!("trace_kind", Adhdp, crate::config::TraceKind, trace_kind).doc(
        "Kind of eligibility trace of the critic (eq. 19-20)",
        "the eligibility trace: eq. 20's `γλe + g`; `replacing` (1): per weight the larger in magnitude of `γλe` and \
         `g`; `dutch` (2): `γλe + (1 − l_c γλ e·g) g`. With λ = 0 all three are plain ADHDP bit for bit",
    ),
    real!("explore_sigma", Adhdp, exploration.sigma).range(Inclusive(0.0), Unbounded).doc(
        "Exploration: standard deviation of the correlated noise added to u before the sign (0: none)",
        "temporally correlated noise n(t) = ρ n(t−1) + σ_k √(1−ρ²) w(t) (w uniform, unit variance, from the \
         learner's stream) added to u before the sign, during learning only; reset at each trial, σ_k = σ \
         decay^(k−1); σ = 0 draws nothing",
    ),
    real!("explore_rho", Adhdp, exploration.rho).range(Inclusive(0.0), Inclusive(1.0)).doc(
        "Exploration: step-to-step correlation of the noise",
        "ρ of the noise (1: the noise stays at its start, 0)",
    ),
    real!("explore_decay", Adhdp, exploration.decay).range(Inclusive(0.0), Inclusive(1.0)).doc(
        "Exploration: factor on explore_sigma after every failed trial",
        "the factor on σ after every failed trial",
    ),
    flag!("forward_view", Adhdp, forward_view.enabled).doc(
        "At each failure, also fit the critic to the recorded trial's lambda-returns (eq. 17-18, offline)",
        "the paper's forward view (eq. 17-18) offline: at each failure the critic is also fitted, last step first, to \
         the recorded trial's λ-returns G(t) = γ((1 − λ) J(t+1) + λ G(t+1)), G = r at the failure (at most the last \
         20 000 steps are recorded)",
    ),
    real!("forward_view_rate", Adhdp, forward_view.rate).range(Inclusive(0.0), Unbounded).doc(
        "Critic learning rate of the offline forward-view fit",
        "the offline fit's critic learning rate",
    ),
    int!("forward_view_passes", Adhdp, forward_view.passes).ints(1, Some(MAX_FORWARD_VIEW_PASSES)).doc(
        "Passes of the offline forward-view fit over the trial",
        "passes of the offline fit over the recorded trial",
    ),
    choice!("model_action", Model, crate::config::ModelAction, model_network.action).doc(
        "hdp: how the actor's gradient reaches u through the bang-bang torque",
        "hdp: how ∂J/∂u reaches u through the bang-bang torque: the model at τ_max u (`surrogate`), or at the applied \
         ±τ_max, straight through the sign (`applied`, 1)",
    ),
    choice!("model_target", Model, crate::config::ModelTarget, model_network.target).doc(
        "hdp: what the model network predicts",
        "hdp: the model network predicts the scaled state's change over the step, or `next_state` (1)",
    ),
    real!("lm", Model, model_network.rate).range(Inclusive(0.0), Unbounded).doc(
        "hdp: learning rate of the model network",
        "hdp: the model network's learning rate",
    ),
    int!("Nm", Model, model_network.cycles).ints(0, Some(MAX_CYCLES)).doc(
        "hdp: maximum model training cycles per transition",
        "hdp: the model network's cycles per transition",
    ),
    real!("Tm", Model, model_network.threshold).range(Inclusive(0.0), Unbounded).doc(
        "hdp: model cycles stop when half the squared prediction error is below this",
        "hdp: the half squared prediction error at which the model cycles stop",
    ),
    real!("rls_forgetting", Model, model_lqr.forgetting).range(Inclusive(0.0), Inclusive(1.0)).doc(
        "model_lqr: forgetting factor of the recursive least squares (1: every transition weighs alike)",
        "model_lqr: a transition k steps old weighs `rls_forgetting`^k (1: all alike; the search found 0.95-1 equal; \
         0 keeps one transition, too few for a model, so no gain is designed)",
    ),
    int!("lqr_every", Model, model_lqr.every).ints(1, None).doc(
        "model_lqr: steps between gain updates inside a trial (and one after every failure)",
        "model_lqr: steps between gain updates inside a trial (one is always due after a failure)",
    ),
    int!("lqr_min_transitions", Model, model_lqr.min_transitions).ints(5, None).doc(
        "model_lqr: transitions before the first model",
        "model_lqr: transitions before the first model (≥ 5: five parameters per state)",
    ),
    item!(LqrWeights::NAMES, 0, Model, "model_lqr.q", model_lqr.q).range(Inclusive(0.0), Unbounded).unit("1/rad2").doc(
        "model_lqr: weight of q1 in the LQR cost (diagonal of Q)",
        "model_lqr: Q, the diagonal state weights of the LQR cost",
    ),
    item!(LqrWeights::NAMES, 1, Model, "model_lqr.q", model_lqr.q).range(Inclusive(0.0), Unbounded).unit("s2/rad2").doc(
        "model_lqr: weight of dq1 in the LQR cost (diagonal of Q)",
        "as `lqr_q1`",
    ),
    item!(LqrWeights::NAMES, 2, Model, "model_lqr.q", model_lqr.q).range(Inclusive(0.0), Unbounded).unit("1/rad2").doc(
        "model_lqr: weight of q2 in the LQR cost (diagonal of Q)",
        "as `lqr_q1`",
    ),
    item!(LqrWeights::NAMES, 3, Model, "model_lqr.q", model_lqr.q).range(Inclusive(0.0), Unbounded).unit("s2/rad2").doc(
        "model_lqr: weight of dq2 in the LQR cost (diagonal of Q)",
        "as `lqr_q1`",
    ),
    real!("lqr_r", Model, model_lqr.r).range(Exclusive(0.0), Unbounded).unit("1/(N.m)2").doc(
        "model_lqr: weight R of the torque in the LQR cost",
        "model_lqr: R, the torque's weight",
    ),
    choice!("lqr_explore", Model, crate::config::LqrExplore, model_lqr.explore).doc(
        "model_lqr: the torque before the first model",
        "model_lqr: the torque before the first model: a random sign each step, or `random_surface` (0), τ_max \
         sign(w·x/scale) with w drawn per trial",
    ),
    // Last, so that ADHDPController.fmu's value references of the other options stay as they were.
    int!("lqr_delay", Model, model_lqr.delay).ints(0, Some(1)).doc(
        "model_lqr: steps the master delays the torque (0: Gauss-Seidel or dependency order; 1: FMUs stepped side by side, as libcosim and fmpy's simulate_ssp do)",
        "model_lqr: the master's torque delay in steps: 0 (Gauss-Seidel, or ordered by the declared \
         dependencies: OMSimulator, the project's master), 1 (side by side: libcosim, fmpy's `simulate_ssp`); with 1 \
         the model is fitted to the torque the plant held and the gain acts on the state predicted one step ahead",
    ),
    choice!("actuation", Common, crate::config::Actuation, actuation).doc(
        "How the action becomes the torque: bang-bang tau_max sign(u) (the paper), or continuous tau_max u within +-tau_max",
        "`bang_bang` (0): τ_max sign(u), the paper's; `continuous` (1): τ_max u saturated at ±τ_max (model_lqr: the \
         saturated −Kx; the networks: the action before the sign)",
    ),
];

/// The options of the common group that model_lqr reads: it has no networks, no training loops
/// and no learning-rate schedule; its own options are the model group's `model_lqr` fields.
const COMMON_OPTIONS_OF_MODEL_LQR: [&str; 5] = ["algorithm", "learning", "tau_max", "seed", "actuation"];
/// The options of the ADHDP group that only the action-dependent critic reads (the critic's action
/// input and the actor's rule); HDP(λ) reads the others (the trace, exploration, forward view).
const ACTION_DEPENDENT_OPTIONS: [&str; 3] = ["critic_action", "actor_rule", "compare_margin"];

impl LearnerOption {
    /// Whether the learner `algorithm` reads this option (a packaged controller declares only
    /// those): the common group's options are every learner's, except that model_lqr reads only
    /// the input scaling and [`COMMON_OPTIONS_OF_MODEL_LQR`]; the ADHDP group's are adhdp's and,
    /// but for [`ACTION_DEPENDENT_OPTIONS`], hdp's; the model group's `model_lqr` fields are
    /// model_lqr's and the others (the model network) hdp's.
    pub fn used_by(&self, algorithm: crate::config::Algorithm) -> bool {
        use crate::config::Algorithm as A;
        let model_lqr_field = self.field.starts_with("model_lqr.");
        match (self.group, algorithm) {
            (Group::Common, A::ModelLqr) => {
                self.state_index().is_some() || COMMON_OPTIONS_OF_MODEL_LQR.contains(&self.name)
            }
            (Group::Common, _) => true,
            (Group::Adhdp, A::Adhdp) => true,
            (Group::Adhdp, A::Hdp) => !ACTION_DEPENDENT_OPTIONS.contains(&self.name),
            (Group::Adhdp, A::ModelLqr) => false,
            (Group::Model, A::ModelLqr) => model_lqr_field,
            (Group::Model, a) => a == A::Hdp && !model_lqr_field,
        }
    }

    /// For an option that holds one entry per measured state (an input scale, a weight of
    /// model_lqr's cost), the state's index: its field ends in `[i]`.
    pub fn state_index(&self) -> Option<usize> {
        let (_, index) = self.field.strip_suffix(']')?.rsplit_once('[')?;
        index.parse().ok()
    }
}

impl LearnerConfig {
    /// Checks every option against its range in the option table; the message names the option,
    /// its value and the range.
    pub fn validate(&self) -> Result<(), String> {
        OPTIONS.iter().try_for_each(|o| o.check(self))?;
        self.validate_plant()
    }
}

/// The option of this name.
pub fn option(name: &str) -> Option<&'static LearnerOption> {
    OPTIONS.iter().find(|o| o.name == name)
}

/// Lines that delimit a generated option table in docs/learners.md.
pub fn table_markers(group: Group) -> (String, String) {
    (
        format!(
            "<!-- options:{}:begin (generated from the option table: crates/adhdp/src/options.rs) -->",
            group.key()
        ),
        format!("<!-- options:{}:end -->", group.key()),
    )
}

/// The Markdown table of one group's options.
pub fn markdown(group: Group) -> String {
    let mut out = String::from(
        "| option | field of `LearnerConfig` | default | range | unit | meaning |\n|---|---|---|---|---|---|\n",
    );
    for o in OPTIONS.iter().filter(|o| o.group == group) {
        let meaning = if o.notes.is_empty() { o.description } else { o.notes };
        let unit = o.unit.unwrap_or("");
        out.push_str(&format!(
            "| `{}` | `{}` | {} | {} | {unit} | {} |\n",
            o.name,
            o.field,
            o.default_text(),
            o.range_text(),
            meaning.replace('|', "\\|")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exclusive bound at either end (no option of the table has one at its top yet).
    #[test]
    fn exclusive_bounds_refuse_the_bound_itself() {
        let open = real!("lambda", Common, lambda).range(Exclusive(0.0), Exclusive(1.0));
        let with = |v| open.check(&LearnerConfig { lambda: v, ..LearnerConfig::default() });
        with(0.5).unwrap();
        with(1f64.next_down()).unwrap();
        with(f64::MIN_POSITIVE).unwrap();
        for v in [0.0, 1.0, 1.5, -0.5] {
            assert_eq!(with(v).unwrap_err(), format!("lambda = {v} must be finite and (0, 1)"));
        }
    }
}
