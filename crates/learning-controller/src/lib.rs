//! The learning controller as an FMI model, [`ControllerSlave`]: the [`learners::AnyLearner`] behind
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

use fmi_layer::{Causality, Declaration, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError};
use learners::{AnyLearner, Choice, LearnerConfig, ModelEvent, StepReport, WeightsFile};
use serde::{Deserialize, Serialize};

mod package;
#[cfg(feature = "packager")]
pub mod packager;
mod signals;

pub use package::{INTERFACE_FILE, Packaged};
/// Reads an interface file's text, refusing a file too large to be one.
pub use plant_interface::read_text as read_interface;
use signals::{FailureInput, Signals};

/// The packaged weights `pretrained` starts from for `algorithm`, in the FMU's resources/
/// (scripts/pretrain).
pub fn pretrained_file(algorithm: learners::Algorithm) -> String {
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
    Ok(Declaration { info: packaged.info, variables: vars, source: Some(packaged.source) })
}

/// What packaging an interface file gives: the file as read, the controller's model identifier,
/// its FMI 2.0 and FMI 3.0 model descriptions, and what the packager warns of.
pub struct Package {
    /// The interface file, read and checked (defaults filled in).
    pub interface: plant_interface::PlantInterface,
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
        interface: file,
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

    fn declaration_source(&self) -> Option<PathBuf> {
        self.resource_dir.as_ref().map(|d| d.join(INTERFACE_FILE))
    }

    fn same_declaration(&self, restored: &Self) -> bool {
        // As the GUID: the same interface but for comments and layout is the same declaration.
        let canonical = |text: &Option<String>| {
            text.as_deref().map(|t| plant_interface::PlantInterface::from_toml(t).map(|i| i.canonical()).ok())
        };
        self.interface == restored.interface || canonical(&self.interface) == canonical(&restored.interface)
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
