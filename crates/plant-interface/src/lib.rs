//! A plant's interface as a learning controller sees it, read from a TOML file: the measured
//! states (name, unit, input scale, optional failure bound), the actuators (name, unit, limits,
//! bang-bang or continuous), where failures come from, the sample period, and the learner with
//! its options. `interfaces/pendubot.toml` and `interfaces/cartpole.toml` are the shipped examples;
//! docs/own-plant.md describes every field.
//!
//! Pure code: no FMI. Reading a file checks everything it can say on its own, naming the field;
//! [`PlantInterface::learner_config`] turns it into the learner's configuration through the option
//! table (`adhdp::OPTIONS`), refusing what the learners of this build cannot take, by name.

#![forbid(unsafe_code)]

use adhdp::{Access, Actuation, ActuatorSpec, Algorithm, Choice, LearnerConfig, PlantShape, StateSpec};
use serde::Deserialize;

pub use adhdp::{MAX_ACTUATORS, MAX_STATES};

/// The plant shape the network learners (adhdp, hdp) take: (states, actuators), the actuator
/// within +-max. model_lqr takes any shape up to [`MAX_STATES`] and [`MAX_ACTUATORS`].
pub const NETWORK_SHAPE: (usize, usize) = (4, 1);

/// The prefix of model_lqr's per-state cost weights in `[learner.options]` and among a packaged
/// controller's parameters: `lqr_<state name>`.
pub const STATE_WEIGHT_PREFIX: &str = "lqr_";

/// The learner options an interface sets through its own fields, not through `[learner.options]`
/// (nor as parameters of a packaged controller).
pub const FROM_THE_INTERFACE: [(&str, &str); 7] = [
    ("algorithm", "learner.algorithm"),
    ("tau_max", "the actuator's min and max"),
    ("actuation", "the actuator's kind"),
    ("scale_q1", "the scale of the first state"),
    ("scale_dq1", "the scale of the second state"),
    ("scale_q2", "the scale of the third state"),
    ("scale_dq2", "the scale of the fourth state"),
];

#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantInterface {
    pub plant: Plant,
    pub states: Vec<State>,
    pub actuators: Vec<Actuator>,
    pub failure: Failure,
    pub learner: Learner,
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plant {
    /// The plant's name, for the packaged controller's description.
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Seconds between two controller steps.
    pub sample_period: f64,
}

/// A measured state, an input of the controller.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    pub name: String,
    #[serde(default)]
    pub unit: Option<String>,
    #[serde(default)]
    pub description: String,
    /// The learner sees the state divided by this (> 0).
    pub scale: f64,
    /// With `failure.source = "box"`: the trial fails when |state| reaches this (> 0).
    #[serde(default)]
    pub failure_bound: Option<f64>,
}

/// How an actuator acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorKind {
    /// `max` when the learner's action is positive, else `min`.
    BangBang,
    /// The learner's action scaled into [min, max].
    Continuous,
}

/// An actuator, an output of the controller.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Actuator {
    pub name: String,
    #[serde(default)]
    pub unit: Option<String>,
    #[serde(default)]
    pub description: String,
    pub min: f64,
    pub max: f64,
    pub kind: ActuatorKind,
}

/// Where the controller learns that a trial has failed.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "source", rename_all = "snake_case", deny_unknown_fields)]
pub enum Failure {
    /// A reward input from the plant: 0, or -1 on the step that failed (eq. 22).
    Reward {
        #[serde(default = "reward_input")]
        input: String,
    },
    /// A Boolean failure input from the plant.
    Failure {
        #[serde(default = "failure_input")]
        input: String,
    },
    /// The controller's own failure box: a trial fails when a state with a `failure_bound`
    /// reaches it.
    Box,
}

fn reward_input() -> String {
    "r".into()
}

fn failure_input() -> String {
    "failed".into()
}

impl Failure {
    /// The plant's input the controller reads failures from, if any.
    pub fn input(&self) -> Option<&str> {
        match self {
            Self::Reward { input } | Self::Failure { input } => Some(input),
            Self::Box => None,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Learner {
    /// `adhdp`, `hdp` or `model_lqr`.
    pub algorithm: String,
    /// Learner options by their names (docs/learners.md#options); the others keep their defaults.
    #[serde(default)]
    pub options: toml::Table,
}

/// Whether `name` can name a variable of a packaged FMU and a key of the harness: a letter or `_`,
/// then letters, digits and `_`.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn positive(what: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{what} = {v} must be finite and > 0")) }
}

impl PlantInterface {
    /// Reads and checks an interface file's text; a message names the field at fault.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let interface: Self = toml::from_str(text).map_err(|e| e.to_string())?;
        interface.check()?;
        Ok(interface)
    }

    /// Reads and checks an interface file.
    pub fn read(path: &std::path::Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Self::from_toml(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Everything the file can say wrong on its own.
    pub fn check(&self) -> Result<(), String> {
        positive("plant.sample_period", self.plant.sample_period)?;
        let (n, m) = (self.states.len(), self.actuators.len());
        if !(1..=MAX_STATES).contains(&n) {
            return Err(format!("{n} states: an interface has 1 to {MAX_STATES} [[states]]"));
        }
        if !(1..=MAX_ACTUATORS).contains(&m) {
            return Err(format!("{m} actuators: an interface has 1 to {MAX_ACTUATORS} [[actuators]]"));
        }
        let mut names: Vec<(&str, String)> = Vec::new();
        for (i, s) in self.states.iter().enumerate() {
            names.push((&s.name, format!("states[{i}]")));
            positive(&format!("states[{i}] ({}).scale", s.name), s.scale)?;
            if let Some(bound) = s.failure_bound {
                positive(&format!("states[{i}] ({}).failure_bound", s.name), bound)?;
            }
        }
        for (i, a) in self.actuators.iter().enumerate() {
            names.push((&a.name, format!("actuators[{i}]")));
            let at = format!("actuators[{i}] ({})", a.name);
            if !(a.min.is_finite() && a.max.is_finite() && a.min < a.max) {
                return Err(format!("{at}: min = {} and max = {} must be finite with min < max", a.min, a.max));
            }
        }
        if let Some(input) = self.failure.input() {
            names.push((input, "failure.input".into()));
        }
        for (k, (name, at)) in names.iter().enumerate() {
            if !is_identifier(name) {
                return Err(format!(
                    "{at}: name '{name}' must start with a letter or '_' and hold only letters, digits and '_'"
                ));
            }
            if let Some((_, first)) = names[..k].iter().find(|(other, _)| other == name) {
                return Err(format!("{at}: name '{name}' is already the name of {first}"));
            }
        }
        if self.failure == Failure::Box && self.states.iter().all(|s| s.failure_bound.is_none()) {
            return Err("failure.source = \"box\" needs a failure_bound on at least one state".into());
        }
        if Algorithm::from_name(&self.learner.algorithm).is_none() {
            return Err(format!(
                "learner.algorithm = '{}' is none of {}",
                self.learner.algorithm,
                Algorithm::ITEMS.iter().map(|(_, name, _)| *name).collect::<Vec<_>>().join(", ")
            ));
        }
        Ok(())
    }

    /// The keys of `[learner.options]` naming options that the file's learner does not read
    /// ([`adhdp::LearnerOption::used_by`]), in the order of their names: they have no effect, which the
    /// packager says. Keys that are no option, or that [`Self::learner_config`] refuses, are not
    /// among them.
    pub fn unread_options(&self) -> Vec<&str> {
        let Some(algorithm) = Algorithm::from_name(&self.learner.algorithm) else { return Vec::new() };
        let unread = |key: &&String| adhdp::options::option(key).is_some_and(|o| !o.used_by(algorithm));
        let set_here = |key: &&String| FROM_THE_INTERFACE.iter().any(|(name, _)| name == key);
        self.learner.options.keys().filter(|k| unread(k) && !set_here(k)).map(String::as_str).collect()
    }

    /// The learner's configuration: the defaults, the algorithm, the states' scales and the
    /// actuators' ranges, then `[learner.options]` through the option table, validated. model_lqr
    /// takes the plant's shape ([`adhdp::PlantShape`]; its per-state cost weights are the options
    /// `lqr_<state name>`); the network learners take the pendubot's four states and one actuator
    /// with min = -max. What a learner cannot take is refused by name.
    pub fn learner_config(&self) -> Result<LearnerConfig, String> {
        // The fields are public: what `check` proves of a file read is proved again here.
        self.check()?;
        let (n, m) = (self.states.len(), self.actuators.len());
        let name = &self.learner.algorithm;
        let algorithm = Algorithm::from_name(name).ok_or("learner.algorithm is unknown")?;
        let actuation = |a: &Actuator| match a.kind {
            ActuatorKind::BangBang => Actuation::BangBang,
            ActuatorKind::Continuous => Actuation::Continuous,
        };
        let first = &self.actuators[0];
        let mut cfg =
            LearnerConfig { algorithm, tau_max: first.max, actuation: actuation(first), ..LearnerConfig::default() };
        if algorithm == Algorithm::ModelLqr {
            for (j, a) in self.actuators.iter().enumerate() {
                if !(a.min <= 0.0 && a.max > 0.0) {
                    return Err(format!(
                        "actuators[{j}] ({}): min = {} and max = {}: model_lqr regulates about zero action, so min <= 0 < max",
                        a.name, a.min, a.max
                    ));
                }
            }
            for (i, s) in self.states.iter().enumerate() {
                let weight = format!("{STATE_WEIGHT_PREFIX}{}", s.name);
                if adhdp::options::option(&weight).is_some_and(|o| o.state_index().is_none()) {
                    return Err(format!(
                        "states[{i}] ({}): model_lqr names this state's cost weight {weight}, which is another option; \
                         rename the state",
                        s.name
                    ));
                }
            }
            let states = self.states.iter().map(|s| StateSpec { scale: s.scale, weight: 1.0 }).collect();
            let actuators = self
                .actuators
                .iter()
                .map(|a| ActuatorSpec { min: a.min, max: a.max, actuation: actuation(a) })
                .collect();
            cfg.plant = Some(PlantShape { states, actuators });
        } else {
            if (n, m) != NETWORK_SHAPE {
                return Err(format!(
                    "{n} states and {m} actuators: {name} takes {} states and {} actuator (model_lqr takes 1 to \
                     {MAX_STATES} states and 1 to {MAX_ACTUATORS} actuators)",
                    NETWORK_SHAPE.0, NETWORK_SHAPE.1
                ));
            }
            if first.min != -first.max {
                return Err(format!(
                    "actuators[0] ({}): min = {} and max = {}: {name} acts within +-tau_max, so min must be -max",
                    first.name, first.min, first.max
                ));
            }
            for (i, s) in self.states.iter().enumerate() {
                cfg.input_scale[i] = s.scale;
            }
        }
        for (key, value) in &self.learner.options {
            if let Some((_, place)) = FROM_THE_INTERFACE.iter().find(|(name, _)| name == key) {
                return Err(format!("learner.options.{key}: set by {place}, not as an option"));
            }
            if let Some(plant) = cfg.plant.as_mut() {
                let state =
                    key.strip_prefix(STATE_WEIGHT_PREFIX).and_then(|s| self.states.iter().position(|x| x.name == s));
                if let Some(i) = state {
                    plant.states[i].weight = real(value).map_err(|e| format!("learner.options.{key}: {e}"))?;
                    continue;
                }
            }
            let option = adhdp::options::option(key).ok_or_else(|| {
                format!("learner.options.{key}: no such option (the options are in docs/learners.md#options)")
            })?;
            if cfg.plant.is_some() && option.state_index().is_some() {
                let names: Vec<String> =
                    self.states.iter().map(|s| format!("{STATE_WEIGHT_PREFIX}{}", s.name)).collect();
                return Err(format!(
                    "learner.options.{key}: model_lqr's per-state options are named by this interface's states: {}",
                    names.join(", ")
                ));
            }
            set(option, &mut cfg, value).map_err(|e| format!("learner.options.{key}: {e}"))?;
        }
        cfg.validate().map_err(|e| format!("learner.options: {e}"))?;
        Ok(cfg)
    }
}

/// A real from a TOML float or integer.
fn real(value: &toml::Value) -> Result<f64, String> {
    match value {
        toml::Value::Float(v) => Ok(*v),
        toml::Value::Integer(v) => Ok(*v as f64),
        other => Err(format!("{other} is not a number")),
    }
}

/// Sets one option from its TOML value: a real from a float or an integer, an integer, a flag, a
/// choice by its name or its code.
fn set(option: &adhdp::LearnerOption, cfg: &mut LearnerConfig, value: &toml::Value) -> Result<(), String> {
    use toml::Value as V;
    match (option.access, value) {
        (Access::Real(_, set), value) => set(cfg, real(value)?),
        (Access::Integer(_, set), V::Integer(v)) => {
            option.check_integer(*v)?;
            set(cfg, *v)
        }
        (Access::Flag(_, set), V::Boolean(v)) => set(cfg, *v),
        (Access::Choice(_, set, items), value) => {
            let items = items();
            let code = match value {
                V::String(name) => items.iter().position(|(item, _)| item == name).map(|i| i as i64),
                V::Integer(code) => (0..items.len() as i64).contains(code).then_some(*code),
                _ => None,
            };
            let listed: Vec<String> = items.iter().enumerate().map(|(i, (name, _))| format!("{i} = {name}")).collect();
            let code = code.ok_or_else(|| format!("{value} is none of {}", listed.join(", ")))?;
            set(cfg, code as i32)
        }
        (access, value) => {
            let wanted = match access {
                Access::Real(..) => "a number",
                Access::Integer(..) => "an integer",
                Access::Flag(..) => "true or false",
                Access::Choice(..) => "a choice",
            };
            return Err(format!("{value} is not {wanted}"));
        }
    }
    Ok(())
}
