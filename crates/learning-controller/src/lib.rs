//! The learning controller as an FMI model, [`ControllerSlave`]: the [`adhdp::AnyLearner`] behind
//! the FMI layer's Co-Simulation (FMI 2.0 and 3.0): ADHDP(λ), HDP(λ) or model_lqr, chosen by the
//! `algorithm` parameter. controller-fmu exports it as ADHDPController.fmu.
//!
//! The same library is every packaged controller ([`package`]): an FMU whose resources/ hold a
//! plant interface file (`interface.toml`, docs/own-plant.md) declares the variables that file
//! names, with its algorithm fixed and only that algorithm's options as parameters.
//!
//! Timing: every output depends directly on the inputs q1, dq1, q2, dq2, r (declared in
//! ModelStructure). At a communication point t the learner trains on x(t), r(t) exactly once, when
//! first needed: on the first fmi2Get after inputs were set at t, or in fmi2DoStep if nothing was
//! read. Inputs set again at the same t re-evaluate from the learner as it was at t, reading again
//! changes nothing, and fmi2DoStep then only advances time. So a Gauss-Seidel master and a master
//! that orders its exchange by the declared dependencies both play the paper's loop: u(t) from
//! x(t), held by the plant over [t, t + h].

#![forbid(unsafe_code)]

use std::path::PathBuf;

use adhdp::{Access, AnyLearner, Choice, LearnerConfig, LearnerOption, ModelEvent, OPTIONS, StepReport, WeightsFile};
use fmi_layer::{
    Causality, Declaration, Experiment, InstantiateContext, Log, Model, ModelInfo, Name, StepError, VarType,
    Variability,
};
use serde::{Deserialize, Serialize};

mod package;
mod signals;

pub use package::{INTERFACE_FILE, Packaged};
use signals::{FailureInput, Signal, Signals};

/// The packaged weights `pretrained` starts from for `algorithm`, in the FMU's resources/
/// (scripts/pretrain).
pub fn pretrained_file(algorithm: adhdp::Algorithm) -> String {
    format!("pretrained-{}.json", algorithm.name())
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ControllerSlave {
    cfg: LearnerConfig,
    weights_file: String,
    /// The states (q1, dq1, q2, dq2 for the pendubot) and the reward, as last set.
    inputs: Vec<f64>,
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
    /// The text of the plant interface in resources/, for a packaged controller: what its
    /// variables are declared from ([`Model::declaration`]).
    interface: Option<String>,
    /// The failure bound of each state where the controller keeps its own failure box
    /// (`failure.source = "box"`): the reward is computed from the states.
    failure_box: Option<Vec<f64>>,
}

type Variable = fmi_layer::Variable<ControllerSlave>;

/// Which learners compute an output; a packaged controller declares those of its algorithm.
#[derive(Clone, Copy, PartialEq)]
enum Producer {
    Every,
    /// ADHDP(λ) and HDP(λ): their networks' training.
    Networks,
    /// HDP(λ)'s model network and model_lqr's linear model.
    Models,
    ModelLqr,
}

impl Producer {
    fn of(self, algorithm: Option<adhdp::Algorithm>) -> bool {
        use adhdp::Algorithm as A;
        match (self, algorithm) {
            (_, None) | (Self::Every, _) => true,
            (Self::Networks, Some(a)) => a != A::ModelLqr,
            (Self::Models, Some(a)) => a != A::Adhdp,
            (Self::ModelLqr, Some(a)) => a == A::ModelLqr,
        }
    }
}

impl Signals {
    /// ADHDPController.fmu's: Pendubot.fmu's outputs and input, every option.
    fn pendubot() -> Self {
        let state = |name: &'static str, unit: &'static str, description: &str| Signal {
            name: name.into(),
            unit: Some(unit.into()),
            display_unit: Some(if unit == "rad" { "deg" } else { "deg/s" }),
            description: format!("Plant state: {description}"),
        };
        let gain = |state: &str, unit: &'static str| Signal {
            name: format!("gain_{state}").into(),
            unit: Some(unit.into()),
            display_unit: None,
            description: format!(
                "model_lqr: the gain K in use, tau = tau_max sign(-K x), its {state} entry (0 before the first model)"
            ),
        };
        Self {
            states: vec![
                state("q1", "rad", "angle of link 1 from upright"),
                state("dq1", "rad/s", "angular velocity of link 1"),
                state("q2", "rad", "angle of link 2 relative to link 1"),
                state("dq2", "rad/s", "angular velocity of link 2"),
            ],
            failure: FailureInput::Reward("r".into()),
            actuators: vec![Signal {
                name: "tau".into(),
                unit: Some("N.m".into()),
                display_unit: None,
                description:
                    "Torque: +tau_max if u > 0, else -tau_max (actuation = bang_bang), or tau_max u within +-tau_max \
                              (continuous); 0 before the first step"
                        .into(),
            }],
            actions: vec!["u".into()],
            gains: vec![
                gain("q1", "N.m/rad"),
                gain("dq1", "N.m.s/rad"),
                gain("q2", "N.m/rad"),
                gain("dq2", "N.m.s/rad"),
            ],
            state_weights: Vec::new(),
            algorithm: None,
            options: OPTIONS.iter().collect(),
            defaults: LearnerConfig::default(),
            pretrained: true,
        }
    }

    /// A learner option as a parameter bound to its field of `cfg`: its name, its description,
    /// the range validation accepts, the start value of `defaults`. An option that holds one
    /// entry per state names that state in a packaged controller, whose states have their own
    /// units.
    fn option_parameter(&self, o: &'static LearnerOption) -> Variable {
        let (d, mut description, mut unit) = (&self.defaults, o.fmu_description(), o.unit);
        // Every unit of the option table is one of the pendubot's signals: a packaged controller,
        // whose plant has its own units, declares its options without units and names the state
        // an option per state is for.
        if self.algorithm.is_some() {
            unit = None;
            if let Some(i) = o.state_index() {
                description = format!("{description} (here: the state {})", self.states[i].name);
            }
        }
        match o.access {
            Access::Real(get, set) => Variable::real_parameter(o.name, 0, get(d), description)
                .unit(unit)
                .real_range(o.min.declared(), o.max.declared())
                .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v)),
            Access::Integer(get, set) => Variable::integer_parameter(o.name, 0, get(d) as i32, description)
                .integer_range(Some(o.int_min as i32), o.int_max.map(|hi| hi as i32))
                .bind(move |s| get(&s.cfg).min(i32::MAX as i64) as i32, move |s, v| set(&mut s.cfg, v as i64)),
            Access::Flag(get, set) => Variable::boolean_parameter(o.name, 0, get(d), description)
                .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v)),
            Access::Choice(get, set, items) => {
                Variable::enumeration_parameter(o.name, 0, get(d), &items(), &description)
                    .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v))
            }
        }
    }

    /// The variable table. Value references follow its order: the inputs, the outputs, then the
    /// learner options in the option table's order, then the weights' parameters.
    fn table(&self) -> Vec<Variable> {
        let s = self.defaults.schedule;
        let counters = |s: &ControllerSlave| s.learner().map(|l| l.counters()).unwrap_or_default();
        let rates =
            |s: &ControllerSlave| s.learner().map_or((s.cfg.schedule.lc0, s.cfg.schedule.la0), |l| l.learning_rates());
        let mut vars = Vec::new();
        for (i, state) in self.states.iter().enumerate() {
            vars.push(
                Variable::real_input(state.name.clone(), 0, 0.0, state.description.clone())
                    .unit(state.unit.clone())
                    .display_unit(state.display_unit)
                    .bind(move |s| s.input(i), move |s, v| s.set_input(i, v)),
            );
        }
        let failure = self.states.len();
        let from_plant = match &self.failure {
            FailureInput::Reward(name) => Variable::real_input(
                name.clone(),
                0,
                0.0,
                "Reward from the plant: 0, or -1 at a failure (ends the trial)",
            )
            .discrete()
            .real_range(Some(-1.0), Some(0.0))
            .bind(move |s| s.input(failure), move |s, v| s.set_input(failure, v)),
            FailureInput::Flag(name) => Variable::boolean_input(
                name.clone(),
                0,
                false,
                "Failure signal from the plant: true on the step that ends the trial (the learner's reward -1)",
            )
            .bind(move |s| s.input(failure) < 0.0, move |s, v| s.set_input(failure, if v { -1.0 } else { 0.0 })),
            FailureInput::Box(_) => output(
                "failed",
                VarType::Boolean { start: Some(false) },
                "The controller's failure box: true on the step where a state reached its failure_bound (the learner's \
                 reward -1, the trial ends); the master restarts the plant",
            )
            .read(|s| s.last.failure),
        };
        vars.push(from_plant);
        vars.push(
            Variable::boolean_input(
                "save_weights",
                0,
                false,
                "Set true to save the weights to weights_file at the next step (on the rising edge)",
            )
            .bind(|s| s.save_weights, |s, v| s.save_weights = v),
        );
        let mut outputs: Vec<(Producer, Variable)> = Vec::new();
        for (j, (action, actuator)) in self.actions.iter().zip(&self.actuators).enumerate() {
            outputs.push((Producer::Every, output(action.clone(), VarType::real(Some(0.0)), "Continuous action before the sign: the action network's output in (-1, 1) after this step's training (adhdp, hdp), -Kx/tau_max (model_lqr)").read(move |s| s.action(j).0)));
            outputs.push((
                Producer::Every,
                output(actuator.name.clone(), VarType::real(Some(0.0)), actuator.description.clone())
                    .unit(actuator.unit.clone())
                    .read(move |s| s.action(j).1),
            ));
        }
        outputs.extend([
            (Producer::Every, real_out("J", None, 0.0, "Critic output J(t): the estimated discounted sum of rewards to come (model_lqr: -x'Xx)").read(|s| s.last.j)),
            (Producer::Networks, real_out("e_c", None, 0.0, "Critic error r + gamma J(t) - J(t-1) after the last critic cycle").read(|s| s.last.e_c)),
            (Producer::Networks, real_out("e_a", None, 0.0, "Actor error J(t) - Uc after the last actor cycle").read(|s| s.last.e_a)),
            (Producer::Every, int_out("trial", 1, "Trial the learner is in: 1 for the first, +1 after each failure").read(|s| s.learner().map_or(1, |l| l.trial() as i32))),
            (Producer::Networks, int_out("critic_cycles", 0, "Critic training cycles used in this step").read(|s| s.last.critic_cycles as i32)),
            (Producer::Networks, int_out("actor_cycles", 0, "Actor training cycles used in this step").read(|s| s.last.actor_cycles as i32)),
            (Producer::Networks, real_out("lr_c", None, s.lc0, "Critic learning rate for the next step").read(move |s| rates(s).0)),
            (Producer::Networks, real_out("lr_a", None, s.la0, "Actor learning rate for the next step").read(move |s| rates(s).1)),
            (Producer::Every, int_out("divergences", 0, "Steps whose training went non-finite and was rolled back").read(move |s| counters(s).divergences as i32)),
            (Producer::Networks, int_out("reinitializations", 0, "Weight re-initialisations by the stuck rule").read(move |s| counters(s).reinitializations as i32)),
            (Producer::Models, real_out("e_m", None, 0.0, "The model's prediction error on the last transition, before learning from it, in the networks' input scaling (hdp, model_lqr; 0 without a model)").read(|s| s.last.e_m)),
            (Producer::Networks, output("settled", VarType::Boolean { start: Some(false) }, "The actor is settled (settle_steps): it trains again after the next failure").read(|s| s.last.settled)),
            (Producer::ModelLqr, int_out("designs", 0, "model_lqr: gains designed from a fitted model").read(move |s| counters(s).designs as i32)),
            (Producer::ModelLqr, int_out("kept_gains", 0, "model_lqr: gain updates refused (singular regressor, model not stabilizable, Riccati failure), the last good gain kept").read(move |s| counters(s).kept_gains as i32)),
        ]);
        vars.extend(outputs.into_iter().filter(|(p, _)| p.of(self.algorithm)).map(|(_, v)| v));
        if Producer::ModelLqr.of(self.algorithm) {
            let n = self.states.len();
            for (k, gain) in self.gains.iter().enumerate() {
                let (j, i) = (k / n, k % n);
                vars.push(
                    output(gain.name.clone(), VarType::real(Some(0.0)), gain.description.clone())
                        .unit(gain.unit.clone())
                        .read(move |s| {
                            s.learner().and_then(|l| l.gain()).and_then(|g| g.get((j, i)).copied()).unwrap_or(0.0)
                        }),
                );
            }
        }
        for &o in &self.options {
            let parameter = self.option_parameter(o);
            // `learning` is tunable: it reaches the learner now, and the learner as it was at this point.
            vars.push(if o.name == "learning" {
                parameter.tunable().bind(|s| s.cfg.learning, |s, v| s.set_learning(v))
            } else {
                parameter
            });
        }
        for (i, w) in self.state_weights.iter().enumerate() {
            // The range adhdp's validation of a plant shape accepts: finite and >= 0.
            vars.push(
                Variable::real_parameter(w.name.clone(), 0, self.defaults.lqr_weight(i), w.description.clone())
                    .real_range(Some(0.0), None)
                    .bind(move |s| s.cfg.lqr_weight(i), move |s, v| s.set_state_weight(i, v)),
            );
        }
        vars.push(
            Variable::string_parameter(
                "weights_file",
                0,
                "",
                "JSON weights file: loaded at initialization when it exists, saved at termination (fmi2Terminate, fmi3Terminate) and on save_weights; empty for none; \
                 tunable: set after initialization, it only moves where the next save goes",
            )
            .tunable()
            .bind(|s| s.weights_file.clone(), |s, v| s.weights_file = v),
        );
        if self.pretrained {
            vars.push(
                Variable::boolean_parameter(
                    "pretrained",
                    0,
                    false,
                    "Start from the weights packed in this FMU's resources/ for the chosen algorithm (adhdp and model_lqr have them; \
                     trained by the project's learners, held-out rates in docs/controller-fmu.md), unless weights_file names an existing file",
                )
                .bind(|s| s.pretrained, |s, v| s.pretrained = v),
            );
        }
        let inputs: Vec<Name> = vars
            .iter()
            .filter(|v| v.causality == Causality::Input && v.name != "save_weights")
            .map(|v| v.name.clone())
            .collect();
        for (vr, v) in vars.iter_mut().enumerate() {
            v.vr = vr as u32;
            if v.causality == Causality::Output {
                // Direct feedthrough: each output is computed from the plant's signals at the same point.
                v.output_dependencies = Some(inputs.clone());
            }
        }
        vars
    }
}

/// Outputs hold their start values until the first evaluation computes them (initial = exact).
fn output(name: impl Into<Name>, ty: VarType, description: impl Into<String>) -> Variable {
    Variable::output(name, 0, Variability::Discrete, ty, description).exact()
}

fn real_out(name: &'static str, unit: Option<&'static str>, start: f64, doc: &'static str) -> Variable {
    output(name, VarType::real(Some(start)), doc).unit(unit)
}

fn int_out(name: &'static str, start: i32, doc: &'static str) -> Variable {
    output(name, VarType::Integer { min: Some(0), max: None, start: Some(start) }, doc)
}

/// A packaged controller's declaration: the variable table of its signals, in which a plant
/// signal may not take the name of one of the controller's own variables.
fn declare(packaged: Packaged) -> Result<Declaration<ControllerSlave>, String> {
    let vars = packaged.signals.table();
    for (k, v) in vars.iter().enumerate() {
        if let Some(first) = vars[..k].iter().find(|w| w.name == v.name) {
            return Err(format!(
                "the name '{}' is taken twice in the packaged controller: by '{}' ({}) and by '{}' ({}); rename the \
                 plant's signal in the interface file",
                v.name, first.name, first.description, v.name, v.description
            ));
        }
    }
    Ok(Declaration { info: packaged.info, variables: vars })
}

/// What packaging an interface file gives: the controller's model identifier, its FMI 2.0 and
/// FMI 3.0 model descriptions, and what the packager warns of.
pub struct Package {
    pub model_identifier: String,
    pub fmi2: String,
    pub fmi3: String,
    /// One message for each option the file sets that its learner does not read
    /// ([`plant_interface::PlantInterface::unread_options`]): set, but of no effect.
    pub warnings: Vec<String>,
}

/// The packaged controller of the text of an interface file (which the FMU carries as
/// resources/interface.toml).
pub fn package(interface: &str) -> Result<Package, String> {
    let file = plant_interface::PlantInterface::from_toml(interface)?;
    let declaration = declare(Packaged::of(&file)?)?;
    Ok(Package {
        model_identifier: declaration.info.model_identifier.to_string(),
        fmi2: fmi_layer::description::model_description_of(&declaration)?,
        fmi3: fmi_layer::description::model_description_fmi3_of(&declaration)?,
        warnings: file
            .unread_options()
            .into_iter()
            .map(|key| format!("learner.options.{key} has no effect: {} does not read it", file.learner.algorithm))
            .collect(),
    })
}

impl ControllerSlave {
    fn input(&self, i: usize) -> f64 {
        self.inputs.get(i).copied().unwrap_or(0.0)
    }

    fn set_input(&mut self, i: usize, v: f64) {
        if let Some(slot) = self.inputs.get_mut(i) {
            *slot = v;
        }
        self.inputs_changed = true;
    }

    fn set_state_weight(&mut self, i: usize, v: f64) {
        if let Some(state) = self.cfg.plant.as_mut().and_then(|p| p.states.get_mut(i)) {
            state.weight = v;
        }
    }

    /// Actuator `j`'s action and value at the last evaluation (0 before the first).
    fn action(&self, j: usize) -> (f64, f64) {
        match self.learner().and_then(|l| l.last_actions()) {
            Some((u, tau)) if j > 0 => (u.get(j).copied().unwrap_or(0.0), tau.get(j).copied().unwrap_or(0.0)),
            _ => (self.last.u, self.last.tau),
        }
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
        if let (Some(bounds), Some((r, x))) = (&self.failure_box, self.inputs.split_last_mut()) {
            *r = if x.iter().zip(bounds).any(|(v, bound)| v.abs() >= *bound) { -1.0 } else { 0.0 };
        }
        let (x, r) = self.inputs.split_at(self.inputs.len().saturating_sub(1));
        let (trial, steps) = (learner.trial(), learner.trial_steps());
        self.last = learner.step(x, r.first().copied().unwrap_or(0.0));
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
                let k: Vec<f64> = learner.gain().map(|k| k.iter().copied().collect()).unwrap_or_default();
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
            "Learning controller with bang-bang (or continuous) torque output, trained online from the plant's state \
             and reward: \
             ADHDP(lambda) (action-dependent heuristic dynamic programming with an eligibility-trace critic), \
             HDP(lambda) (a model network) or model_lqr (a linear model by recursive least squares and its discrete \
             LQR), chosen by the algorithm parameter",
            fmu_common::DefaultExperiment { step_size: 0.01, stop_time: Some(60.0) },
        )
    }

    fn variables() -> Vec<Variable> {
        Signals::pendubot().table()
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        // Every variable at its start value: the learner's defaults, no inputs yet, nothing learned.
        let mut slave = Self { resource_dir: ctx.resource_dir.clone(), ..Self::default() };
        if let Some(path) = ctx.resource_dir.as_ref().map(|d| d.join(INTERFACE_FILE)).filter(|p| p.exists()) {
            let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            let packaged = Packaged::from_toml(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            if let FailureInput::Box(bounds) = &packaged.signals.failure {
                slave.failure_box = Some(bounds.clone());
            }
            slave.cfg = packaged.config;
            slave.interface = Some(text);
        }
        // The states the learner takes, then the reward.
        slave.inputs = vec![0.0; slave.cfg.states() + 1];
        Ok(slave)
    }

    fn declaration(&self) -> Result<Option<Declaration<Self>>, String> {
        let Some(text) = self.interface.as_deref() else { return Ok(None) };
        let at = |e: String| {
            format!("{}: {e}", self.resource_dir.as_deref().unwrap_or(".".as_ref()).join(INTERFACE_FILE).display())
        };
        declare(Packaged::from_toml(text).map_err(at)?).map(Some).map_err(at)
    }

    fn same_declaration(&self, restored: &Self) -> bool {
        self.interface == restored.interface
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
        if self.failure_box.as_ref().is_some_and(|b| b.len() != self.cfg.states()) {
            return Err("the failure box has another number of bounds than the controller has states".into());
        }
        let states = self.learner.as_ref().map_or(self.cfg.states(), |l| l.config().states());
        if self.inputs.len() != self.cfg.states() + 1 || states != self.cfg.states() {
            return Err(format!(
                "{} inputs and a learner of {states} states for a controller of {} states",
                self.inputs.len(),
                self.cfg.states()
            ));
        }
        Ok(())
    }
}
