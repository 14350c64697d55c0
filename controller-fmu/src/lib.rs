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

use adhdp::{Access, AnyLearner, Choice, LearnerConfig, LearnerOption, ModelEvent, OPTIONS, StepReport, WeightsFile};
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

/// A learner option of the option table as a parameter bound to its field of `cfg`: its name, its
/// description, the range validation accepts, the default as start value.
fn option_parameter(o: &'static LearnerOption, vr: u32) -> Variable {
    let (d, description) = (LearnerConfig::default(), o.fmu_description());
    match o.access {
        Access::Real(get, set) => Variable::real_parameter(o.name, vr, get(&d), o.unit, description)
            .real_range(o.min.declared(), o.max.declared())
            .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v)),
        Access::Integer(get, set) => Variable::integer_parameter(o.name, vr, get(&d) as i32, description)
            .integer_range(Some(o.int_min as i32), o.int_max.map(|hi| hi as i32))
            .bind(move |s| get(&s.cfg).min(i32::MAX as i64) as i32, move |s, v| set(&mut s.cfg, v as i64)),
        Access::Flag(get, set) => Variable::boolean_parameter(o.name, vr, get(&d), description)
            .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v)),
        Access::Choice(get, set, items) => Variable::enumeration_parameter(o.name, vr, get(&d), &items(), &description)
            .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v)),
    }
}

/// Outputs hold their start values until the first evaluation computes them (initial = exact).
fn output(name: &'static str, ty: VarType, description: impl Into<String>) -> Variable {
    Variable::output(name, 0, Variability::Discrete, ty, description).exact()
}

fn real_out(name: &'static str, unit: Option<&'static str>, start: f64, doc: &'static str) -> Variable {
    output(name, VarType::real(unit, Some(start)), doc)
}

fn int_out(name: &'static str, start: i32, doc: &'static str) -> Variable {
    output(name, VarType::Integer { min: Some(0), max: None, start: Some(start) }, doc)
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
        fmu_common::model_info(
            "ADHDPController",
            "Learning controller with bang-bang torque output, trained online from the plant's state and reward: \
             ADHDP(lambda) (action-dependent heuristic dynamic programming with an eligibility-trace critic), \
             HDP(lambda) (a model network) or model_lqr (a linear model by recursive least squares and its discrete \
             LQR), chosen by the algorithm parameter",
            0.01,
            60.0,
        )
    }

    /// Value references follow the order of the table: the inputs, the outputs, then the learner
    /// options in the option table's order, then the weights' parameters.
    fn variables() -> Vec<Variable> {
        let s = LearnerConfig::default().schedule;
        let counters = |s: &ControllerSlave| s.learner().map(|l| l.counters()).unwrap_or_default();
        let rates =
            |s: &ControllerSlave| s.learner().map_or((s.cfg.schedule.lc0, s.cfg.schedule.la0), |l| l.learning_rates());
        let mut vars = Vec::new();
        for (i, (name, unit, doc)) in INPUTS.into_iter().enumerate() {
            vars.push(
                Variable::real_input(name, 0, 0.0, Some(unit), doc)
                    .display_unit(if unit == "rad" { "deg" } else { "deg/s" })
                    .bind(move |s| s.inputs[i], move |s, v| s.set_input(i, v)),
            );
        }
        vars.extend([
            Variable::real_input("r", 0, 0.0, None, "Reward from the plant: 0, or -1 at a failure (ends the trial)")
                .discrete()
                .real_range(Some(-1.0), Some(0.0))
                .bind(|s| s.inputs[4], |s, v| s.set_input(4, v)),
            Variable::boolean_input("save_weights", 0, false, "Set true to save the weights to weights_file at the next step (on the rising edge)")
                .bind(|s| s.save_weights, |s, v| s.save_weights = v),
            real_out("u", None, 0.0, "Continuous action before the sign: the action network's output in (-1, 1) after this step's training (adhdp, hdp), -Kx/tau_max (model_lqr)").read(|s| s.last.u),
            real_out("tau", Some("N.m"), 0.0, "Bang-bang torque: +tau_max if u > 0, else -tau_max (0 before the first step)").read(|s| s.last.tau),
            real_out("J", None, 0.0, "Critic output J(t): the estimated discounted sum of rewards to come (model_lqr: -x'Xx)").read(|s| s.last.j),
            real_out("e_c", None, 0.0, "Critic error r + gamma J(t) - J(t-1) after the last critic cycle").read(|s| s.last.e_c),
            real_out("e_a", None, 0.0, "Actor error J(t) - Uc after the last actor cycle").read(|s| s.last.e_a),
            int_out("trial", 1, "Trial the learner is in: 1 for the first, +1 after each failure").read(|s| s.learner().map_or(1, |l| l.trial() as i32)),
            int_out("critic_cycles", 0, "Critic training cycles used in this step").read(|s| s.last.critic_cycles as i32),
            int_out("actor_cycles", 0, "Actor training cycles used in this step").read(|s| s.last.actor_cycles as i32),
            real_out("lr_c", None, s.lc0, "Critic learning rate for the next step").read(move |s| rates(s).0),
            real_out("lr_a", None, s.la0, "Actor learning rate for the next step").read(move |s| rates(s).1),
            int_out("divergences", 0, "Steps whose training went non-finite and was rolled back").read(move |s| counters(s).divergences as i32),
            int_out("reinitializations", 0, "Weight re-initialisations by the stuck rule").read(move |s| counters(s).reinitializations as i32),
            real_out("e_m", None, 0.0, "The model's prediction error on the last transition, before learning from it, in the networks' input scaling (hdp, model_lqr; 0 without a model)").read(|s| s.last.e_m),
            output("settled", VarType::Boolean { start: Some(false) }, "The actor is settled (settle_steps): it trains again after the next failure").read(|s| s.last.settled),
            int_out("designs", 0, "model_lqr: gains designed from a fitted model").read(move |s| counters(s).designs as i32),
            int_out("kept_gains", 0, "model_lqr: gain updates refused (singular regressor, model not stabilizable, Riccati failure), the last good gain kept").read(move |s| counters(s).kept_gains as i32),
        ]);
        for (i, name) in ["gain_q1", "gain_dq1", "gain_q2", "gain_dq2"].into_iter().enumerate() {
            let unit = if i % 2 == 0 { "N.m/rad" } else { "N.m.s/rad" };
            let doc = format!(
                "model_lqr: the gain K in use, tau = tau_max sign(-K x), its {} entry (0 before the first model)",
                &name[5..]
            );
            vars.push(
                output(name, VarType::real(Some(unit), Some(0.0)), doc)
                    .read(move |s| s.learner().and_then(|l| l.gain()).map_or(0.0, |k| k[i])),
            );
        }
        for o in OPTIONS {
            let parameter = option_parameter(o, 0);
            // `learning` is tunable: it reaches the learner now, and the learner as it was at this point.
            vars.push(if o.name == "learning" {
                parameter.tunable().bind(|s| s.cfg.learning, |s, v| s.set_learning(v))
            } else {
                parameter
            });
        }
        vars.extend([
            Variable::string_parameter(
                "weights_file",
                0,
                "",
                "JSON weights file: loaded at initialization when it exists, saved at termination (fmi2Terminate, fmi3Terminate) and on save_weights; empty for none; \
                 tunable: set after initialization, it only moves where the next save goes",
            )
            .tunable()
            .bind(|s| s.weights_file.clone(), |s, v| s.weights_file = v),
            Variable::boolean_parameter(
                "pretrained",
                0,
                false,
                "Start from the weights packed in this FMU's resources/ for the chosen algorithm (adhdp and model_lqr have them; \
                 trained by the project's learners, held-out rates in docs/controller-fmu.md), unless weights_file names an existing file",
            )
            .bind(|s| s.pretrained, |s, v| s.pretrained = v),
        ]);
        for (vr, v) in vars.iter_mut().enumerate() {
            v.vr = vr as u32;
            if v.causality == Causality::Output {
                // Direct feedthrough: each output is computed from the inputs at the same point.
                v.output_dependencies = Some(["q1", "dq1", "q2", "dq2", "r"].map(Into::into).to_vec());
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
