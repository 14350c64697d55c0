//! ADHDPController.fmu: the [`adhdp::AnyLearner`] behind the FMI 2.0 Co-Simulation layer: ADHDP(λ),
//! HDP(λ) or model_lqr, chosen by the `algorithm` parameter.
//!
//! Timing: every output depends directly on the inputs q1, dq1, q2, dq2, r (declared in
//! ModelStructure). At a communication point t the learner trains on x(t), r(t) exactly once, when
//! first needed: on the first fmi2Get after inputs were set at t, or in fmi2DoStep if nothing was
//! read. Inputs set again at the same t re-evaluate from the learner as it was at t, reading again
//! changes nothing, and fmi2DoStep then only advances time. So a Gauss-Seidel master and a master
//! that orders its exchange by the declared dependencies both play the paper's loop: u(t) from
//! x(t), held by the plant over [t, t + h].

use std::path::PathBuf;

use adhdp::{AnyLearner, Choice, InputScale, LearnerConfig, LqrWeights, ModelEvent, StepReport, WeightsFile};
use fmi_layer::{Causality, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, VarType, Variability};
use serde::{Deserialize, Serialize};

/// The packaged weights `pretrained` starts from for `algorithm`, in the FMU's resources/
/// (scripts/pretrain).
pub fn pretrained_file(algorithm: adhdp::Algorithm) -> String {
    format!("pretrained-{}.json", algorithm.name())
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ControllerSlave {
    cfg: LearnerConfig,
    weights_file: String,
    /// q1, dq1, q2, dq2, r as last set.
    inputs: [f64; 5],
    save_weights: bool,
    /// save_weights at the previous step, to save on its rising edge.
    save_weights_before: bool,
    /// Built at the end of initialization.
    learner: Option<AnyLearner>,
    last: StepReport,
    /// The learner as it was at the current communication point, before its evaluation there;
    /// None until the outputs are evaluated at this point.
    at_point: Option<Box<AnyLearner>>,
    /// Inputs were set since the outputs were last evaluated.
    inputs_changed: bool,
    /// Start from the packaged weights in `resources/`.
    pretrained: bool,
    /// The FMU's resources/ directory, from fmuResourceLocation.
    resource_dir: Option<PathBuf>,
}

type Variable = fmi_layer::Variable<ControllerSlave>;

const INPUTS: [(&str, &str, &str); 4] = [
    ("q1", "rad", "Plant state: angle of link 1 from upright"),
    ("dq1", "rad/s", "Plant state: angular velocity of link 1"),
    ("q2", "rad", "Plant state: angle of link 2 relative to link 1"),
    ("dq2", "rad/s", "Plant state: angular velocity of link 2"),
];

/// Each learner option as a parameter bound to its field of `cfg` (a dotted path), under the
/// option's one name; the start value is the default.
macro_rules! real {
    ($name:literal, $vr:literal, $($f:ident).+, $lo:expr, $hi:expr, $doc:literal $(, $unit:literal)?) => {
        Variable::real_parameter($name, $vr, LearnerConfig::default().$($f).+, None $(.or(Some($unit)))?, $doc)
            .real_range($lo, $hi)
            .bind(|s| s.cfg.$($f).+, |s, v| s.cfg.$($f).+ = v)
    };
}
macro_rules! int {
    ($name:literal, $vr:literal, $($f:ident).+, $lo:expr, $hi:expr, $doc:literal) => {
        Variable::integer_parameter($name, $vr, LearnerConfig::default().$($f).+ as i32, $doc)
            .integer_range(Some($lo), $hi)
            .bind(|s| s.cfg.$($f).+.min(i32::MAX as _) as i32, |s, v| s.cfg.$($f).+ = v as _)
    };
}
macro_rules! flag {
    ($name:literal, $vr:literal, $($f:ident).+, $doc:literal) => {
        Variable::boolean_parameter($name, $vr, LearnerConfig::default().$($f).+, $doc)
            .bind(|s| s.cfg.$($f).+, |s, v| s.cfg.$($f).+ = v)
    };
}
macro_rules! choice {
    ($name:literal, $vr:literal, $($f:ident).+, $doc:literal) => {
        Variable::enumeration_parameter(
            $name,
            $vr,
            LearnerConfig::default().$($f).+.code(),
            &items(&LearnerConfig::default().$($f).+),
            $doc,
        )
        .bind(|s| s.cfg.$($f).+.code(), |s, v| s.cfg.$($f).+ = Choice::from_code(v).unwrap_or(s.cfg.$($f).+))
    };
}

/// (name, meaning) of every value of a choice, in code order.
fn items<C: Choice>(_: &C) -> Vec<(&'static str, &'static str)> {
    C::ITEMS.iter().map(|&(_, name, meaning)| (name, meaning)).collect()
}

/// Outputs hold their start values until the first evaluation computes them (initial = exact).
fn output(name: &'static str, vr: u32, ty: VarType, description: impl Into<String>) -> Variable {
    Variable::output(name, vr, Variability::Discrete, ty, description).exact()
}

fn real_out(name: &'static str, vr: u32, unit: Option<&'static str>, start: f64, doc: &'static str) -> Variable {
    output(name, vr, VarType::real(unit, Some(start)), doc)
}

fn int_out(name: &'static str, vr: u32, start: i32, doc: &'static str) -> Variable {
    output(name, vr, VarType::Integer { min: Some(0), max: None, start: Some(start) }, doc)
}

impl ControllerSlave {
    fn set_input(&mut self, i: usize, v: f64) {
        self.inputs[i] = v;
        self.inputs_changed = true;
    }

    /// `learning` is tunable: it reaches the learner now, and the learner as it was at this point.
    fn set_learning(&mut self, v: bool) {
        self.cfg.learning = v;
        for l in self.learner.iter_mut().chain(self.at_point.as_deref_mut()) {
            l.set_learning(v);
        }
    }

    fn learner(&self) -> Option<&AnyLearner> {
        self.learner.as_ref()
    }

    /// Trains on the inputs at the current communication point: from the learner as it was at
    /// this point, so that inputs set again at the same point re-evaluate instead of training twice.
    fn evaluate(&mut self, log: &Log) {
        let Some(learner) = self.learner.as_mut() else { return };
        match &self.at_point {
            Some(before) => learner.clone_from(before),
            None => self.at_point = Some(Box::new(learner.clone())),
        }
        let [q1, dq1, q2, dq2, r] = self.inputs;
        let (trial, steps) = (learner.trial(), learner.trial_steps());
        self.last = learner.step(&[q1, dq1, q2, dq2], r);
        self.inputs_changed = false;
        if self.last.failure {
            log.event(&format!("trial {trial} ended by a failure after {steps} steps"));
        }
        if self.last.reinitialized {
            log.event("the last failed trials had nearly equal lengths: all weights re-initialised (stuck rule)");
        }
        if self.last.diverged {
            log.warning("training produced non-finite values: this step's weight changes were rolled back");
        }
        match self.last.model_event {
            ModelEvent::Designed { transitions, closed_loop_radius } if learner.counters().designs == 1 => {
                let k = learner.gain().unwrap_or_default();
                log.event(&format!(
                    "first linear model from {transitions} transitions: gain K = {k:?}, closed-loop spectral radius \
                     of the model {closed_loop_radius:.4}"
                ));
            }
            ModelEvent::Kept(reason) => log.event(&format!("gain update refused, the last good gain stays: {reason}")),
            _ => {}
        }
    }

    fn save(&self, log: &Log) -> Result<(), String> {
        let Some(learner) = self.learner() else { return Ok(()) };
        if self.weights_file.is_empty() {
            return Ok(());
        }
        let weights = learner.weights();
        weights.save(&PathBuf::from(&self.weights_file)).map_err(|e| format!("{e}; the weights are kept in memory"))?;
        log.event(&format!("weights saved to {} after {} completed trials", self.weights_file, weights.trials));
        Ok(())
    }
}

impl Model for ControllerSlave {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "ADHDPController",
            description: "Learning controller with bang-bang torque output, trained online from the plant's state and \
                          reward: ADHDP(lambda) (action-dependent heuristic dynamic programming with an eligibility-trace \
                          critic), HDP(lambda) (a model network) or model_lqr (a linear model by recursive least squares \
                          and its discrete LQR), chosen by the algorithm parameter",
            version: env!("CARGO_PKG_VERSION"),
            author: "pendubot-adhdp",
            license: "MIT OR Apache-2.0",
            units: fmu_common::units::all(),
            log_categories: vec![],
            default_step_size: 0.01,
            default_stop_time: Some(60.0),
        }
    }

    fn variables() -> Vec<Variable> {
        let s = LearnerConfig::default().schedule;
        let counters = |s: &ControllerSlave| s.learner().map(|l| l.counters()).unwrap_or_default();
        let rates =
            |s: &ControllerSlave| s.learner().map_or((s.cfg.schedule.lc0, s.cfg.schedule.la0), |l| l.learning_rates());
        let mut vars = Vec::new();
        for (i, (name, unit, doc)) in INPUTS.into_iter().enumerate() {
            vars.push(
                Variable::real_input(name, i as u32, 0.0, Some(unit), doc)
                    .display_unit(if unit == "rad" { "deg" } else { "deg/s" })
                    .bind(move |s| s.inputs[i], move |s, v| s.set_input(i, v)),
            );
        }
        vars.extend([
            Variable::real_input("r", 4, 0.0, None, "Reward from the plant: 0, or -1 at a failure (ends the trial)")
                .discrete()
                .real_range(Some(-1.0), Some(0.0))
                .bind(|s| s.inputs[4], |s, v| s.set_input(4, v)),
            Variable::boolean_input("save_weights", 5, false, "Set true to save the weights to weights_file at the next step (on the rising edge)")
                .bind(|s| s.save_weights, |s, v| s.save_weights = v),
            real_out("u", 10, None, 0.0, "Continuous action before the sign: the action network's output in (-1, 1) after this step's training (adhdp, hdp), -Kx/tau_max (model_lqr)").read(|s| s.last.u),
            real_out("tau", 11, Some("N.m"), 0.0, "Bang-bang torque: +tau_max if u > 0, else -tau_max (0 before the first step)").read(|s| s.last.tau),
            real_out("J", 12, None, 0.0, "Critic output J(t): the estimated discounted sum of rewards to come (model_lqr: -x'Xx)").read(|s| s.last.j),
            real_out("e_c", 13, None, 0.0, "Critic error r + gamma J(t) - J(t-1) after the last critic cycle").read(|s| s.last.e_c),
            real_out("e_a", 14, None, 0.0, "Actor error J(t) - Uc after the last actor cycle").read(|s| s.last.e_a),
            int_out("trial", 15, 1, "Trial the learner is in: 1 for the first, +1 after each failure").read(|s| s.learner().map_or(1, |l| l.trial() as i32)),
            int_out("critic_cycles", 16, 0, "Critic training cycles used in this step").read(|s| s.last.critic_cycles as i32),
            int_out("actor_cycles", 17, 0, "Actor training cycles used in this step").read(|s| s.last.actor_cycles as i32),
            real_out("lr_c", 18, None, s.lc0, "Critic learning rate for the next step").read(move |s| rates(s).0),
            real_out("lr_a", 19, None, s.la0, "Actor learning rate for the next step").read(move |s| rates(s).1),
            int_out("divergences", 20, 0, "Steps whose training went non-finite and was rolled back").read(move |s| counters(s).divergences as i32),
            int_out("reinitializations", 21, 0, "Weight re-initialisations by the stuck rule").read(move |s| counters(s).reinitializations as i32),
            real_out("e_m", 22, None, 0.0, "The model's prediction error on the last transition, before learning from it, in the networks' input scaling (hdp, model_lqr; 0 without a model)").read(|s| s.last.e_m),
            output("settled", 23, VarType::Boolean { start: Some(false) }, "The actor is settled (settle_steps): it trains again after the next failure").read(|s| s.last.settled),
            int_out("designs", 24, 0, "model_lqr: gains designed from a fitted model").read(move |s| counters(s).designs as i32),
            int_out("kept_gains", 25, 0, "model_lqr: gain updates refused (singular regressor, model not stabilizable, Riccati failure), the last good gain kept").read(move |s| counters(s).kept_gains as i32),
            real!("lambda", 30, lambda, Some(0.0), Some(1.0), "Eligibility-trace decay lambda (0: plain ADHDP)"),
            real!("gamma", 31, gamma, Some(0.0), Some(1.0), "Discount factor gamma"),
            int!("n_hidden", 32, n_hidden, 1, Some(adhdp::MAX_HIDDEN as i32), "Hidden neurons of both networks (structural)"),
            real!("lc0", 33, schedule.lc0, Some(0.0), None, "Initial critic learning rate"),
            real!("la0", 34, schedule.la0, Some(0.0), None, "Initial actor learning rate"),
            real!("lr_decrement", 35, schedule.decrement, Some(0.0), None, "Subtracted from both learning rates every lr_every steps"),
            int!("lr_every", 36, schedule.every, 0, None, "Steps between learning-rate decrements (0: constant rates)"),
            real!("lr_threshold", 37, schedule.threshold, Some(0.0), None, "A rate that falls below this is set to lr_floor"),
            real!("lr_floor", 38, schedule.floor, Some(0.0), None, "Final learning rate"),
            flag!("lr_reset_each_trial", 39, schedule.reset_each_trial, "Restart the learning-rate schedule at every trial (else once per run)"),
            int!("Nc", 40, nc, 0, None, "Maximum critic training cycles per step"),
            int!("Na", 41, na, 0, None, "Maximum actor training cycles per step"),
            real!("Tc", 42, tc, Some(0.0), None, "Critic stop threshold (see stop_rule)"),
            real!("Ta", 43, ta, Some(0.0), None, "Actor stop threshold (see stop_rule)"),
            real!("Uc", 44, uc, None, None, "Desired ultimate objective of the actor error J - Uc"),
            real!("tau_max", 45, tau_max, Some(0.0), None, "Magnitude of the bang-bang torque", "N.m"),
            int!("seed", 46, seed, 0, None, "Seed of the initial weights and re-initialisations (ChaCha8, stream 1)"),
            flag!("learning", 47, learning, "Train the networks; false freezes them (evaluation)").tunable().bind(|s| s.cfg.learning, |s, v| s.set_learning(v)),
            Variable::string_parameter(
                "weights_file",
                48,
                "",
                "JSON weights file: loaded at initialization when it exists, saved at termination (fmi2Terminate, fmi3Terminate) and on save_weights; empty for none; \
                 tunable: set after initialization, it only moves where the next save goes",
            )
            .tunable()
            .bind(|s| s.weights_file.clone(), |s, v| s.weights_file = v),
            real!("init_range", 49, init_range, Some(0.0), None, "Initial weights uniform in [-init_range, init_range)"),
            flag!("biases", 50, biases, "Biases in the hidden layers and outputs"),
        ]);
        for (i, name) in InputScale::NAMES.into_iter().enumerate() {
            let (unit, kind) = if i % 2 == 0 { ("rad", "angle") } else { ("rad/s", "speed") };
            let doc = format!("Input scaling: the network sees the state divided by this ({kind})");
            vars.push(
                Variable::real_parameter(name, 51 + i as u32, LearnerConfig::default().input_scale[i], Some(unit), doc)
                    .real_range(Some(0.0), None)
                    .bind(move |s| s.cfg.input_scale[i], move |s, v| s.cfg.input_scale[i] = v),
            );
        }
        vars.extend([
            choice!("stop_rule", 55, stop_rule, "Inner-loop stop rule: when a critic or actor cycle loop stops before its Nc or Na cycles"),
            choice!("trace_cycles", 56, trace_cycles, "How the eligibility trace is used over the critic cycles of one step"),
            choice!("failure_value", 57, failure_value, "The critic's target J(t) at a failure"),
            flag!("gamma_in_critic_gradient", 58, gamma_in_critic_gradient, "Scale the critic step by gamma (Si & Wang's program)"),
            real!("critic_renorm", 59, critic_renorm, Some(0.0), None, "Divide a critic layer by its largest |weight| above this (0: never)"),
            real!("actor_renorm", 76, actor_renorm, Some(0.0), None, "Divide an actor layer by its largest |weight| above this (0: never)"),
            flag!("stuck_reinit", 60, stuck.enabled, "Re-initialise all weights when the last failed trials have nearly equal lengths"),
            int!("stuck_trials", 61, stuck.trials, 0, None, "Failed trials compared by the stuck rule"),
            int!("stuck_tolerance", 62, stuck.tolerance, 0, None, "Trial lengths within this many steps count as equal"),
            choice!("activation", 63, activation, "Activation of the hidden layers of the actor and critic"),
            choice!("critic_rule", 64, critic_rule, "The critic's error and update rule"),
            choice!("critic_action", 65, critic_action, "The action the critic sees"),
            choice!("actor_rule", 66, actor_rule, "The actor's update rule"),
            real!("compare_margin", 67, compare_margin, Some(0.0), Some(1.0), "With actor_rule = compare: the agreement u a* the actor is trained to"),
            choice!("trace_kind", 68, trace_kind, "Kind of eligibility trace of the critic (eq. 19-20)"),
            real!("explore_sigma", 69, exploration.sigma, Some(0.0), None, "Exploration: standard deviation of the correlated noise added to u before the sign (0: none)"),
            real!("explore_rho", 70, exploration.rho, Some(0.0), Some(1.0), "Exploration: step-to-step correlation of the noise"),
            real!("explore_decay", 71, exploration.decay, Some(0.0), Some(1.0), "Exploration: factor on explore_sigma after every failed trial"),
            Variable::boolean_parameter(
                "pretrained",
                75,
                false,
                "Start from the weights packed in this FMU's resources/ for the chosen algorithm (adhdp and model_lqr have them; \
                 trained by the project's learners, held-out rates in docs/controller-fmu.md), unless weights_file names an existing file",
            )
            .bind(|s| s.pretrained, |s, v| s.pretrained = v),
            flag!("forward_view", 72, forward_view.enabled, "At each failure, also fit the critic to the recorded trial's lambda-returns (eq. 17-18, offline)"),
            real!("forward_view_rate", 73, forward_view.rate, Some(0.0), None, "Critic learning rate of the offline forward-view fit"),
            int!("forward_view_passes", 74, forward_view.passes, 1, None, "Passes of the offline forward-view fit over the trial"),
            choice!("algorithm", 77, algorithm, "Learner: ADHDP(lambda) (lambda = 0 is ADHDP), HDP(lambda) with a model network, or a linear model's LQR re-solved online"),
            choice!("model_action", 78, model_network.action, "hdp: how the actor's gradient reaches u through the bang-bang torque"),
            choice!("model_target", 79, model_network.target, "hdp: what the model network predicts"),
            real!("lm", 80, model_network.rate, Some(0.0), None, "hdp: learning rate of the model network"),
            int!("Nm", 81, model_network.cycles, 0, None, "hdp: maximum model training cycles per transition"),
            real!("Tm", 82, model_network.threshold, Some(0.0), None, "hdp: model cycles stop when half the squared prediction error is below this"),
            real!("rls_forgetting", 83, model_lqr.forgetting, Some(0.0), Some(1.0), "model_lqr: forgetting factor of the recursive least squares (1: every transition weighs alike)"),
            int!("lqr_every", 84, model_lqr.every, 1, None, "model_lqr: steps between gain updates inside a trial (and one after every failure)"),
            int!("lqr_min_transitions", 85, model_lqr.min_transitions, 5, None, "model_lqr: transitions before the first model"),
            real!("lqr_r", 90, model_lqr.r, Some(0.0), None, "model_lqr: weight R of the torque in the LQR cost", "1/(N.m)2"),
            choice!("lqr_explore", 91, model_lqr.explore, "model_lqr: the torque before the first model"),
            int!("settle_steps", 92, settle_steps, 0, None, "A trial this long settles the actor: it trains again only after the next failure (0: never)"),
        ]);
        for (i, name) in LqrWeights::NAMES.into_iter().enumerate() {
            let unit = if i % 2 == 0 { "1/rad2" } else { "s2/rad2" };
            let doc = format!("model_lqr: weight of {} in the LQR cost (diagonal of Q)", &name[4..]);
            vars.push(
                Variable::real_parameter(name, 86 + i as u32, LqrWeights::default()[i], Some(unit), doc)
                    .real_range(Some(0.0), None)
                    .bind(move |s| s.cfg.model_lqr.q[i], move |s, v| s.cfg.model_lqr.q[i] = v),
            );
        }
        for (i, name) in ["gain_q1", "gain_dq1", "gain_q2", "gain_dq2"].into_iter().enumerate() {
            let unit = if i % 2 == 0 { "N.m/rad" } else { "N.m.s/rad" };
            let doc = format!(
                "model_lqr: the gain K in use, tau = tau_max sign(-K x), its {} entry (0 before the first model)",
                &name[5..]
            );
            vars.push(
                output(name, 26 + i as u32, VarType::real(Some(unit), Some(0.0)), doc)
                    .read(move |s| s.learner().and_then(|l| l.gain()).map_or(0.0, |k| k[i])),
            );
        }
        for v in &mut vars {
            if v.causality == Causality::Output {
                // Direct feedthrough: each output is computed from the inputs at the same point.
                v.output_dependencies = Some(vec!["q1", "dq1", "q2", "dq2", "r"]);
            }
        }
        vars
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        // Every variable at its start value: the learner's defaults, no inputs yet, nothing learned.
        Ok(Self { resource_dir: ctx.resource_dir.clone(), ..Self::default() })
    }

    fn exit_initialization(&mut self, _experiment: &Experiment, log: &Log) -> Result<(), String> {
        let mut learner = AnyLearner::new(self.cfg.clone())?;
        let own = (!self.weights_file.is_empty()).then(|| PathBuf::from(&self.weights_file));
        let load = |learner: &mut AnyLearner, path: &PathBuf| -> Result<u32, String> {
            let file = WeightsFile::load(path).map_err(|e| e.to_string())?;
            learner.load_weights(&file).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(file.trials)
        };
        match own.filter(|p| p.exists()) {
            Some(path) => {
                let trials = load(&mut learner, &path)?;
                log.event(&format!("weights loaded from {} (trained for {trials} trials)", path.display()));
            }
            None if self.pretrained => {
                let dir = self.resource_dir.as_ref().ok_or(
                    "pretrained = true needs the FMU's resources/ directory, but the host gave no fmuResourceLocation",
                )?;
                let path = dir.join(pretrained_file(self.cfg.algorithm));
                if !path.exists() {
                    return Err(format!(
                        "pretrained = true: this FMU packs no pretrained weights for algorithm = {} ({} is absent; \
                         scripts/pretrain packs one for each algorithm with a successful training run)",
                        self.cfg.algorithm.name(),
                        path.display()
                    ));
                }
                let trials = load(&mut learner, &path).map_err(|e| {
                    format!("pretrained weights: {e}; they fit the default network shape and input scaling")
                })?;
                log.event(&format!("pretrained weights loaded from {} (trained for {trials} trials)", path.display()));
            }
            None => {
                if !self.weights_file.is_empty() {
                    log.event(&format!(
                        "no weights file at {} yet: starting from fresh weights (seed {})",
                        self.weights_file, self.cfg.seed
                    ));
                }
            }
        }
        self.learner = Some(learner);
        Ok(())
    }

    fn evaluate_outputs(&mut self, read: fmi_layer::Named<'_, Self>, log: &Log) -> Result<(), String> {
        if self.inputs_changed && read.iter().any(|v| v.causality == Causality::Output) {
            self.evaluate(log);
        }
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, log: &Log) -> Result<(), StepError> {
        if self.at_point.is_none() || self.inputs_changed {
            self.evaluate(log);
        }
        // Time moves on: the next communication point evaluates afresh.
        self.at_point = None;
        if self.save_weights
            && !self.save_weights_before
            && let Err(m) = self.save(log)
        {
            // Reported as an error, but the step stands and training goes on in memory.
            log.error(&m);
        }
        self.save_weights_before = self.save_weights;
        Ok(())
    }

    fn terminate(&mut self, log: &Log) -> Result<(), String> {
        self.save(log)
    }

    fn check_restored(&self) -> Result<(), String> {
        if let Some(l) = &self.learner {
            l.check()?;
        }
        if !self.inputs.iter().all(|v| v.is_finite()) {
            return Err("the inputs hold non-finite values".into());
        }
        Ok(())
    }
}

fmi_layer::export_fmi2!(ControllerSlave);
fmi_layer::export_fmi3!(ControllerSlave);

#[cfg(test)]
fmi_layer::model_test!(ControllerSlave, "ADHDPController", "controller-fmu");
