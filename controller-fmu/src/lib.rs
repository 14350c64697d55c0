//! ADHDPController.fmu: the [`adhdp::AnyLearner`] behind the FMI 2.0 Co-Simulation layer.
//!
//! Timing: every output depends directly on the inputs q1, dq1, q2, dq2, r (declared in
//! ModelStructure). At a communication point t the learner trains on x(t), r(t) exactly once, when
//! first needed: on the first fmi2Get after inputs were set at t, or in fmi2DoStep if nothing was
//! read. Inputs set again at the same t re-evaluate from the learner as it was at t, reading again
//! changes nothing, and fmi2DoStep then only advances time. So a Gauss-Seidel master and a master
//! that orders its exchange by the declared dependencies both play the paper's loop: u(t) from
//! x(t), held by the plant over [t, t + h].

use std::path::PathBuf;

use adhdp::{
    Activation, ActorRule, AnyLearner, CriticAction, CriticRule, FailureValue, LearnerConfig, StepReport, StopRule,
    TraceCycles, TraceKind, WeightsFile,
};
use fmi2_cs::model::units;
use fmi2_cs::{Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, VarType, Variability, Variable};
use serde::{Deserialize, Serialize};

/// Value references, unique across types.
pub mod vr {
    pub const Q1: u32 = 0;
    pub const DQ1: u32 = 1;
    pub const Q2: u32 = 2;
    pub const DQ2: u32 = 3;
    pub const R: u32 = 4;
    pub const SAVE_WEIGHTS: u32 = 5;
    pub const U: u32 = 10;
    pub const TAU: u32 = 11;
    pub const J: u32 = 12;
    pub const E_C: u32 = 13;
    pub const E_A: u32 = 14;
    pub const TRIAL: u32 = 15;
    pub const CRITIC_CYCLES: u32 = 16;
    pub const ACTOR_CYCLES: u32 = 17;
    pub const LR_C: u32 = 18;
    pub const LR_A: u32 = 19;
    pub const DIVERGENCES: u32 = 20;
    pub const REINITIALIZATIONS: u32 = 21;
    pub const LAMBDA: u32 = 30;
    pub const GAMMA: u32 = 31;
    pub const N_HIDDEN: u32 = 32;
    pub const LC0: u32 = 33;
    pub const LA0: u32 = 34;
    pub const LR_DECREMENT: u32 = 35;
    pub const LR_EVERY: u32 = 36;
    pub const LR_THRESHOLD: u32 = 37;
    pub const LR_FLOOR: u32 = 38;
    pub const LR_RESET_EACH_TRIAL: u32 = 39;
    pub const NC: u32 = 40;
    pub const NA: u32 = 41;
    pub const TC: u32 = 42;
    pub const TA: u32 = 43;
    pub const UC: u32 = 44;
    pub const TAU_MAX: u32 = 45;
    pub const SEED: u32 = 46;
    pub const LEARNING: u32 = 47;
    pub const WEIGHTS_FILE: u32 = 48;
    pub const INIT_RANGE: u32 = 49;
    pub const BIASES: u32 = 50;
    pub const SCALE_Q1: u32 = 51; // scale_q1, scale_dq1, scale_q2, scale_dq2 are 51..54
    pub const STOP_RULE: u32 = 55;
    pub const TRACE_CYCLES: u32 = 56;
    pub const FAILURE_VALUE: u32 = 57;
    pub const GAMMA_IN_CRITIC_GRADIENT: u32 = 58;
    pub const CRITIC_RENORM: u32 = 59;
    pub const STUCK_REINIT: u32 = 60;
    pub const STUCK_TRIALS: u32 = 61;
    pub const STUCK_TOLERANCE: u32 = 62;
    pub const ACTIVATION: u32 = 63;
    pub const CRITIC_RULE: u32 = 64;
    pub const CRITIC_ACTION: u32 = 65;
    pub const ACTOR_RULE: u32 = 66;
    pub const COMPARE_MARGIN: u32 = 67;
    pub const TRACE_KIND: u32 = 68;
    pub const EXPLORE_SIGMA: u32 = 69;
    pub const EXPLORE_RHO: u32 = 70;
    pub const EXPLORE_DECAY: u32 = 71;
    pub const FORWARD_VIEW: u32 = 72;
    pub const FORWARD_VIEW_RATE: u32 = 73;
    pub const FORWARD_VIEW_PASSES: u32 = 74;
    pub const PRETRAINED: u32 = 75;
}

/// The packaged weights `pretrained` starts from, in the FMU's resources/ (scripts/pretrain).
pub const PRETRAINED_FILE: &str = "pretrained.json";

#[derive(Clone, Debug, Serialize, Deserialize)]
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

/// Outputs: every one is computed by the learner's step at a communication point.
const OUTPUTS: std::ops::RangeInclusive<u32> = vr::U..=vr::REINITIALIZATIONS;
const INPUTS: [u32; 5] = [vr::Q1, vr::DQ1, vr::Q2, vr::DQ2, vr::R];

const SCALE_NAMES: [&str; 4] = ["scale_q1", "scale_dq1", "scale_q2", "scale_dq2"];

fn int(name: &'static str, vr: u32, start: i32, lo: i32, hi: Option<i32>, description: &'static str) -> Variable {
    Variable::integer_parameter(name, vr, start, description).integer_range(Some(lo), hi)
}

fn real(name: &'static str, vr: u32, start: f64, unit: Option<&'static str>, description: &'static str) -> Variable {
    Variable::real_parameter(name, vr, start, unit, description)
}

/// Outputs hold their start values until the first fmi2DoStep computes them (initial = exact).
fn output_real(
    name: &'static str,
    vr: u32,
    unit: Option<&'static str>,
    start: f64,
    description: &'static str,
) -> Variable {
    Variable::output(
        name,
        vr,
        Variability::Discrete,
        VarType::Real { unit, display_unit: None, min: None, max: None, start: Some(start) },
        description,
    )
    .exact()
}

fn output_int(name: &'static str, vr: u32, start: i32, description: &'static str) -> Variable {
    Variable::output(
        name,
        vr,
        Variability::Discrete,
        VarType::Integer { min: Some(0), max: None, start: Some(start) },
        description,
    )
    .exact()
}

impl ControllerSlave {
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
            description: "ADHDP(lambda) learning controller (action-dependent heuristic dynamic programming with an eligibility-trace critic) \
                          with bang-bang torque output, trained online from the plant's state and reward",
            version: env!("CARGO_PKG_VERSION"),
            author: "pendubot-adhdp",
            license: "MIT OR Apache-2.0",
            units: vec![units::rad(), units::rad_per_s(), units::newton_metre()],
            log_categories: vec![],
            default_step_size: 0.01,
            default_stop_time: Some(60.0),
        }
    }

    fn variables() -> Vec<Variable> {
        use vr::*;
        let d = LearnerConfig::default();
        let s = d.schedule;
        let angle =
            |name, vr, description| Variable::real_input(name, vr, 0.0, Some("rad"), description).display_unit("deg");
        let speed = |name, vr, description| {
            Variable::real_input(name, vr, 0.0, Some("rad/s"), description).display_unit("deg/s")
        };
        let r_input =
            Variable::real_input("r", R, 0.0, None, "Reward from the plant: 0, or -1 at a failure (ends the trial)")
                .discrete();
        let save = Variable::boolean_input(
            "save_weights",
            SAVE_WEIGHTS,
            false,
            "Set true to save the weights to weights_file at the next step (on the rising edge)",
        );
        let mut vars = vec![
            angle("q1", Q1, "Plant state: angle of link 1 from upright"),
            speed("dq1", DQ1, "Plant state: angular velocity of link 1"),
            angle("q2", Q2, "Plant state: angle of link 2 relative to link 1"),
            speed("dq2", DQ2, "Plant state: angular velocity of link 2"),
            r_input.real_range(Some(-1.0), Some(0.0)),
            save,
            output_real("u", U, None, 0.0, "Action network output u(t) in (-1, 1), after this step's training"),
            output_real("tau", TAU, Some("N.m"), 0.0, "Bang-bang torque: +tau_max if u > 0, else -tau_max (0 before the first step)"),
            output_real("J", J, None, 0.0, "Critic output J(t): estimated discounted cost-to-go"),
            output_real("e_c", E_C, None, 0.0, "Critic error r + gamma J(t) - J(t-1) after the last critic cycle"),
            output_real("e_a", E_A, None, 0.0, "Actor error J(t) - Uc after the last actor cycle"),
            output_int("trial", TRIAL, 1, "Trial the learner is in: 1 for the first, +1 after each failure"),
            output_int("critic_cycles", CRITIC_CYCLES, 0, "Critic training cycles used in this step"),
            output_int("actor_cycles", ACTOR_CYCLES, 0, "Actor training cycles used in this step"),
            output_real("lr_c", LR_C, None, s.lc0, "Critic learning rate for the next step"),
            output_real("lr_a", LR_A, None, s.la0, "Actor learning rate for the next step"),
            output_int("divergences", DIVERGENCES, 0, "Steps whose training went non-finite and was rolled back"),
            output_int("reinitializations", REINITIALIZATIONS, 0, "Weight re-initialisations by the stuck rule"),
            real("lambda", LAMBDA, d.lambda, None, "Eligibility-trace decay lambda (0: plain ADHDP)").real_range(Some(0.0), Some(1.0)),
            real("gamma", GAMMA, d.gamma, None, "Discount factor gamma").real_range(Some(0.0), Some(1.0)),
            int("n_hidden", N_HIDDEN, d.n_hidden as i32, 1, Some(adhdp::MAX_HIDDEN as i32), "Hidden neurons of both networks (structural)"),
            real("lc0", LC0, s.lc0, None, "Initial critic learning rate").real_range(Some(0.0), None),
            real("la0", LA0, s.la0, None, "Initial actor learning rate").real_range(Some(0.0), None),
            real("lr_decrement", LR_DECREMENT, s.decrement, None, "Subtracted from both learning rates every lr_every steps").real_range(Some(0.0), None),
            int("lr_every", LR_EVERY, s.every as i32, 0, None, "Steps between learning-rate decrements (0: constant rates)"),
            real("lr_threshold", LR_THRESHOLD, s.threshold, None, "A rate that falls below this is set to lr_floor").real_range(Some(0.0), None),
            real("lr_floor", LR_FLOOR, s.floor, None, "Final learning rate").real_range(Some(0.0), None),
            Variable::boolean_parameter("lr_reset_each_trial", LR_RESET_EACH_TRIAL, s.reset_each_trial, "Restart the learning-rate schedule at every trial (else once per run)"),
            int("Nc", NC, d.nc as i32, 0, None, "Maximum critic training cycles per step"),
            int("Na", NA, d.na as i32, 0, None, "Maximum actor training cycles per step"),
            real("Tc", TC, d.tc, None, "Critic stop threshold (see stop_rule)").real_range(Some(0.0), None),
            real("Ta", TA, d.ta, None, "Actor stop threshold (see stop_rule)").real_range(Some(0.0), None),
            real("Uc", UC, d.uc, None, "Desired ultimate objective of the actor error J - Uc"),
            real("tau_max", TAU_MAX, d.tau_max, Some("N.m"), "Magnitude of the bang-bang torque").real_range(Some(0.0), None),
            int("seed", SEED, d.seed as i32, 0, None, "Seed of the initial weights and re-initialisations (ChaCha8, stream 1)"),
            Variable::boolean_parameter("learning", LEARNING, d.learning, "Train the networks; false freezes them (evaluation)").tunable(),
            Variable::string_parameter(
                "weights_file",
                WEIGHTS_FILE,
                "",
                "JSON weights file: loaded at initialization when it exists, saved at fmi2Terminate and on save_weights; empty for none; \
                 tunable: set after initialization, it only moves where the next save goes",
            )
            .tunable(),
            real("init_range", INIT_RANGE, d.init_range, None, "Initial weights uniform in [-init_range, init_range)").real_range(Some(0.0), None),
            Variable::boolean_parameter("biases", BIASES, d.biases, "Biases in the hidden layers and outputs"),
        ];
        for (i, name) in SCALE_NAMES.iter().enumerate() {
            let (unit, doc) = if i % 2 == 0 {
                (Some("rad"), "Input scaling: the network sees the state divided by this (angle)")
            } else {
                (Some("rad/s"), "Input scaling: the network sees the state divided by this (speed)")
            };
            vars.push(real(name, SCALE_Q1 + i as u32, d.input_scale[i], unit, doc).real_range(Some(0.0), None));
        }
        vars.extend([
            int("stop_rule", STOP_RULE, 0, 0, Some(1), "Inner-loop stop rule: 0 = E = e^2/2 < T (Si & Wang), 1 = |e| < T (the paper)"),
            int("trace_cycles", TRACE_CYCLES, 0, 0, Some(2), "Trace within the critic cycles: 0 = refreshed gradient each cycle, 1 = frozen, 2 = first cycle only"),
            int("failure_value", FAILURE_VALUE, 0, 0, Some(1), "J(t) at a failure: 0 = the critic's output, 1 = zero"),
            Variable::boolean_parameter("gamma_in_critic_gradient", GAMMA_IN_CRITIC_GRADIENT, d.gamma_in_critic_gradient, "Scale the critic step by gamma (Si & Wang's program)"),
            real("critic_renorm", CRITIC_RENORM, d.critic_renorm, None, "Divide a critic layer by its largest |weight| above this (0: never)").real_range(Some(0.0), None),
            Variable::boolean_parameter("stuck_reinit", STUCK_REINIT, d.stuck.enabled, "Re-initialise all weights when the last failed trials have nearly equal lengths"),
            int("stuck_trials", STUCK_TRIALS, d.stuck.trials as i32, 0, None, "Failed trials compared by the stuck rule"),
            int("stuck_tolerance", STUCK_TOLERANCE, d.stuck.tolerance as i32, 0, None, "Trial lengths within this many steps count as equal"),
            int("activation", ACTIVATION, 0, 0, Some(1), "Hidden activation: 0 = bipolar sigmoid (1 - e^-z)/(1 + e^-z), 1 = tanh"),
            int("critic_rule", CRITIC_RULE, 0, 0, Some(1), "Critic update: 0 = through J(t) as eq. 19-20 print it (Si & Wang), 1 = temporal difference, J(t-1) toward r + gamma J(t)"),
            int("critic_action", CRITIC_ACTION, 0, 0, Some(1), "Critic's action input: 0 = the actor's continuous u, 1 = the applied action +-1"),
            int("actor_rule", ACTOR_RULE, 0, 0, Some(2), "Actor update: 0 = gradient of J - Uc through dJ/du (eq. 3, 5), 1 = toward the better of J(x, +1) and J(x, -1), 2 = dJ/du with a random sign (a diagnostic control)"),
            real("compare_margin", COMPARE_MARGIN, d.compare_margin, None, "With actor_rule = 1: the agreement u a* the actor is trained to").real_range(Some(0.0), Some(1.0)),
            int("trace_kind", TRACE_KIND, 0, 0, Some(2), "Eligibility trace: 0 = accumulating (eq. 20), 1 = replacing, 2 = dutch"),
            real("explore_sigma", EXPLORE_SIGMA, d.exploration.sigma, None, "Exploration: standard deviation of the correlated noise added to u before the sign (0: none)").real_range(Some(0.0), None),
            real("explore_rho", EXPLORE_RHO, d.exploration.rho, None, "Exploration: step-to-step correlation of the noise").real_range(Some(0.0), Some(1.0)),
            real("explore_decay", EXPLORE_DECAY, d.exploration.decay, None, "Exploration: factor on explore_sigma after every failed trial").real_range(Some(0.0), Some(1.0)),
            Variable::boolean_parameter(
                "pretrained",
                PRETRAINED,
                false,
                "Start from the weights packed in this FMU's resources/ (trained by the project's learner; held-out rate in README), unless weights_file names an existing file",
            ),
            Variable::boolean_parameter("forward_view", FORWARD_VIEW, d.forward_view.enabled, "At each failure, also fit the critic to the recorded trial's lambda-returns (eq. 17-18, offline)"),
            real("forward_view_rate", FORWARD_VIEW_RATE, d.forward_view.rate, None, "Critic learning rate of the offline forward-view fit").real_range(Some(0.0), None),
            int("forward_view_passes", FORWARD_VIEW_PASSES, d.forward_view.passes as i32, 1, None, "Passes of the offline forward-view fit over the trial"),
        ]);
        for v in &mut vars {
            if v.causality == fmi2_cs::Causality::Output {
                // Direct feedthrough: each output is computed from the inputs at the same point.
                v.output_dependencies = Some(INPUTS.to_vec());
            }
        }
        vars
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        Ok(Self {
            pretrained: false,
            resource_dir: ctx.resource_dir.clone(),
            cfg: LearnerConfig::default(),
            weights_file: String::new(),
            inputs: [0.0; 5],
            save_weights: false,
            save_weights_before: false,
            learner: None,
            last: StepReport::default(),
            at_point: None,
            inputs_changed: false,
        })
    }

    fn get_real(&self, vr: u32) -> f64 {
        let c = &self.cfg;
        let rates = self.learner().map(|l| l.learning_rates()).unwrap_or((c.schedule.lc0, c.schedule.la0));
        match vr {
            vr::Q1..=vr::R => self.inputs[vr as usize],
            vr::U => self.last.u,
            vr::TAU => self.last.tau,
            vr::J => self.last.j,
            vr::E_C => self.last.e_c,
            vr::E_A => self.last.e_a,
            vr::LR_C => rates.0,
            vr::LR_A => rates.1,
            vr::LAMBDA => c.lambda,
            vr::GAMMA => c.gamma,
            vr::LC0 => c.schedule.lc0,
            vr::LA0 => c.schedule.la0,
            vr::LR_DECREMENT => c.schedule.decrement,
            vr::LR_THRESHOLD => c.schedule.threshold,
            vr::LR_FLOOR => c.schedule.floor,
            vr::TC => c.tc,
            vr::TA => c.ta,
            vr::UC => c.uc,
            vr::TAU_MAX => c.tau_max,
            vr::INIT_RANGE => c.init_range,
            vr::CRITIC_RENORM => c.critic_renorm,
            51..=54 => c.input_scale[(vr - vr::SCALE_Q1) as usize],
            vr::COMPARE_MARGIN => c.compare_margin,
            vr::EXPLORE_SIGMA => c.exploration.sigma,
            vr::EXPLORE_RHO => c.exploration.rho,
            vr::EXPLORE_DECAY => c.exploration.decay,
            vr::FORWARD_VIEW_RATE => c.forward_view.rate,
            _ => unreachable!("Real value reference {vr} is not in the table"),
        }
    }

    fn get_integer(&self, vr: u32) -> i32 {
        let c = &self.cfg;
        let counters = self.learner().map(|l| l.counters()).unwrap_or_default();
        let clamp = |v: u64| v.min(i32::MAX as u64) as i32;
        match vr {
            vr::TRIAL => self.learner().map_or(1, |l| l.trial() as i32),
            vr::CRITIC_CYCLES => self.last.critic_cycles as i32,
            vr::ACTOR_CYCLES => self.last.actor_cycles as i32,
            vr::DIVERGENCES => counters.divergences as i32,
            vr::REINITIALIZATIONS => counters.reinitializations as i32,
            vr::N_HIDDEN => c.n_hidden as i32,
            vr::LR_EVERY => c.schedule.every as i32,
            vr::NC => c.nc as i32,
            vr::NA => c.na as i32,
            vr::SEED => clamp(c.seed),
            vr::STOP_RULE => (c.stop_rule == StopRule::Absolute) as i32,
            vr::TRACE_CYCLES => match c.trace_cycles {
                TraceCycles::Refresh => 0,
                TraceCycles::Frozen => 1,
                TraceCycles::FirstCycleOnly => 2,
            },
            vr::FAILURE_VALUE => (c.failure_value == FailureValue::Zero) as i32,
            vr::STUCK_TRIALS => c.stuck.trials as i32,
            vr::STUCK_TOLERANCE => clamp(c.stuck.tolerance),
            vr::ACTIVATION => (c.activation == Activation::Tanh) as i32,
            vr::CRITIC_RULE => (c.critic_rule == CriticRule::TemporalDifference) as i32,
            vr::CRITIC_ACTION => (c.critic_action == CriticAction::Applied) as i32,
            vr::ACTOR_RULE => match c.actor_rule {
                ActorRule::Gradient => 0,
                ActorRule::Compare => 1,
                ActorRule::RandomSign => 2,
            },
            vr::TRACE_KIND => match c.trace_kind {
                TraceKind::Accumulating => 0,
                TraceKind::Replacing => 1,
                TraceKind::Dutch => 2,
            },
            vr::FORWARD_VIEW_PASSES => c.forward_view.passes as i32,
            _ => unreachable!("Integer value reference {vr} is not in the table"),
        }
    }

    fn get_boolean(&self, vr: u32) -> bool {
        let c = &self.cfg;
        match vr {
            vr::SAVE_WEIGHTS => self.save_weights,
            vr::LR_RESET_EACH_TRIAL => c.schedule.reset_each_trial,
            vr::LEARNING => c.learning,
            vr::BIASES => c.biases,
            vr::GAMMA_IN_CRITIC_GRADIENT => c.gamma_in_critic_gradient,
            vr::STUCK_REINIT => c.stuck.enabled,
            vr::FORWARD_VIEW => c.forward_view.enabled,
            vr::PRETRAINED => self.pretrained,
            _ => unreachable!("Boolean value reference {vr} is not in the table"),
        }
    }

    fn get_string(&self, vr: u32) -> String {
        assert_eq!(vr, vr::WEIGHTS_FILE);
        self.weights_file.clone()
    }

    fn set_real(&mut self, vr: u32, v: f64) {
        let c = &mut self.cfg;
        match vr {
            vr::Q1..=vr::R => {
                self.inputs[vr as usize] = v;
                self.inputs_changed = true;
            }
            vr::LAMBDA => c.lambda = v,
            vr::GAMMA => c.gamma = v,
            vr::LC0 => c.schedule.lc0 = v,
            vr::LA0 => c.schedule.la0 = v,
            vr::LR_DECREMENT => c.schedule.decrement = v,
            vr::LR_THRESHOLD => c.schedule.threshold = v,
            vr::LR_FLOOR => c.schedule.floor = v,
            vr::TC => c.tc = v,
            vr::TA => c.ta = v,
            vr::UC => c.uc = v,
            vr::TAU_MAX => c.tau_max = v,
            vr::INIT_RANGE => c.init_range = v,
            vr::CRITIC_RENORM => c.critic_renorm = v,
            51..=54 => c.input_scale[(vr - vr::SCALE_Q1) as usize] = v,
            vr::COMPARE_MARGIN => c.compare_margin = v,
            vr::EXPLORE_SIGMA => c.exploration.sigma = v,
            vr::EXPLORE_RHO => c.exploration.rho = v,
            vr::EXPLORE_DECAY => c.exploration.decay = v,
            vr::FORWARD_VIEW_RATE => c.forward_view.rate = v,
            _ => unreachable!("Real value reference {vr} cannot be set"),
        }
    }

    fn set_integer(&mut self, vr: u32, v: i32) {
        // The layer has enforced each variable's min and max.
        let c = &mut self.cfg;
        match vr {
            vr::N_HIDDEN => c.n_hidden = v as usize,
            vr::LR_EVERY => c.schedule.every = v as u32,
            vr::NC => c.nc = v as u32,
            vr::NA => c.na = v as u32,
            vr::SEED => c.seed = v as u64,
            vr::STOP_RULE => c.stop_rule = if v == 1 { StopRule::Absolute } else { StopRule::HalfSquare },
            vr::TRACE_CYCLES => {
                c.trace_cycles = match v {
                    1 => TraceCycles::Frozen,
                    2 => TraceCycles::FirstCycleOnly,
                    _ => TraceCycles::Refresh,
                }
            }
            vr::FAILURE_VALUE => c.failure_value = if v == 1 { FailureValue::Zero } else { FailureValue::Critic },
            vr::STUCK_TRIALS => c.stuck.trials = v as u32,
            vr::STUCK_TOLERANCE => c.stuck.tolerance = v as u64,
            vr::ACTIVATION => c.activation = if v == 1 { Activation::Tanh } else { Activation::BipolarSigmoid },
            vr::CRITIC_RULE => {
                c.critic_rule = if v == 1 { CriticRule::TemporalDifference } else { CriticRule::ThroughCurrent }
            }
            vr::CRITIC_ACTION => {
                c.critic_action = if v == 1 { CriticAction::Applied } else { CriticAction::Continuous }
            }
            vr::ACTOR_RULE => {
                c.actor_rule = match v {
                    1 => ActorRule::Compare,
                    2 => ActorRule::RandomSign,
                    _ => ActorRule::Gradient,
                }
            }
            vr::TRACE_KIND => {
                c.trace_kind = match v {
                    1 => TraceKind::Replacing,
                    2 => TraceKind::Dutch,
                    _ => TraceKind::Accumulating,
                }
            }
            vr::FORWARD_VIEW_PASSES => c.forward_view.passes = v as u32,
            _ => unreachable!("Integer value reference {vr} cannot be set"),
        }
    }

    fn set_boolean(&mut self, vr: u32, v: bool) {
        let c = &mut self.cfg;
        match vr {
            vr::SAVE_WEIGHTS => self.save_weights = v,
            vr::LR_RESET_EACH_TRIAL => c.schedule.reset_each_trial = v,
            vr::LEARNING => {
                c.learning = v;
                for l in self.learner.iter_mut().chain(self.at_point.as_deref_mut()) {
                    l.set_learning(v);
                }
            }
            vr::BIASES => c.biases = v,
            vr::GAMMA_IN_CRITIC_GRADIENT => c.gamma_in_critic_gradient = v,
            vr::STUCK_REINIT => c.stuck.enabled = v,
            vr::FORWARD_VIEW => c.forward_view.enabled = v,
            vr::PRETRAINED => self.pretrained = v,
            _ => unreachable!("Boolean value reference {vr} cannot be set"),
        }
    }

    fn set_string(&mut self, vr: u32, v: &str) {
        assert_eq!(vr, vr::WEIGHTS_FILE);
        self.weights_file = v.to_owned();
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
                let path = dir.join(PRETRAINED_FILE);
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

    fn evaluate_outputs(&mut self, vrs: &[u32], log: &Log) -> Result<(), String> {
        if self.inputs_changed && vrs.iter().any(|vr| OUTPUTS.contains(vr)) {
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
        if self.save_weights && !self.save_weights_before
            && let Err(m) = self.save(log) {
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

fmi2_cs::export_fmi2!(ControllerSlave);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checked_in_model_description_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/ADHDPController.xml");
        fmi2_cs::xml::check_checked_in::<ControllerSlave>(&path).unwrap();
    }
}
