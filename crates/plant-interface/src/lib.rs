//! A plant's interface as a learning controller sees it, read from a TOML file: the measured
//! states (name, unit, input scale, optional failure bound), the actuators (name, unit, limits,
//! bang-bang or continuous), where failures come from, the sample period, and the learner with
//! its options. `interfaces/pendubot.toml` and `interfaces/cartpole.toml` are the shipped examples;
//! docs/own-plant.md describes every field.
//!
//! Pure code: no FMI. Reading a file checks everything it can say on its own, naming the field;
//! [`PlantInterface::learner_config`] turns it into the learner's configuration through the option
//! table (`learners::OPTIONS`), refusing what the learners of this build cannot take, by name.

#![forbid(unsafe_code)]

use learners::{Access, Actuation, ActuatorSpec, Algorithm, Choice, LearnerConfig, PlantShape, StateSpec};
use serde::{Deserialize, Serialize};

pub use learners::{MAX_ACTUATORS, MAX_STATES};

/// The plant shape the network learners (adhdp, hdp) take: (states, actuators), the actuator
/// within +-max. model_lqr takes any shape up to [`MAX_STATES`] and [`MAX_ACTUATORS`].
pub const NETWORK_SHAPE: (usize, usize) = (4, 1);

/// The longest name of the plant, a state, an actuator or the failure input, in characters: names
/// become variable names and, for the plant, the FMU's model identifier, its library's and its
/// archive's file names, which file systems bound (255 bytes).
pub const MAX_NAME_CHARS: usize = 64;

/// The longest description, in characters: descriptions become attributes of the model
/// description, which importers read whole.
pub const MAX_DESCRIPTION_CHARS: usize = 1000;

/// The longest unit, in characters.
pub const MAX_UNIT_CHARS: usize = 64;

/// The largest interface file read, in bytes.
pub const MAX_FILE_BYTES: usize = 1 << 20;

/// The sample periods accepted, in s: a microsecond to a day. The period is the packaged FMU's
/// communication step; outside this range a master takes more steps for a second of plant time
/// than a run can hold, or one step for a day.
pub const SAMPLE_PERIOD_RANGE: (f64, f64) = (1e-6, 86_400.0);

/// The scales accepted, in the state's unit. The learners divide the state by its scale, and
/// model_lqr fits and designs in the state's own unit with tolerances that are absolute: across
/// this range a plant trains as it does in units of order one (a test rescales one to both ends);
/// beyond it model_lqr's design loses its precision. Give a state in another unit to come inside.
pub const SCALE_RANGE: (f64, f64) = (1e-6, 1e6);

/// The magnitudes accepted for an actuator's larger limit, max(|min|, |max|), in its unit: model_lqr
/// weighs the actuator's value in its cost without a scale (`lqr_r`), so that, as for the scales,
/// this is the range across which a plant trains as in units of order one.
pub const ACTUATOR_LIMIT_RANGE: (f64, f64) = (1e-6, 1e6);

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

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlantInterface {
    pub plant: Plant,
    pub states: Vec<State>,
    pub actuators: Vec<Actuator>,
    pub failure: Failure,
    pub learner: Learner,
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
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
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorKind {
    /// `max` when the learner's action is positive, else `min`.
    BangBang,
    /// The learner's action scaled into [min, max].
    Continuous,
}

/// An actuator, an output of the controller.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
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
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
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
    /// reaches it. A struct variant, so that a key it does not take (an `input`) is refused as in
    /// every other table.
    Box {},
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
            Self::Box {} => None,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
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

fn within(what: &str, v: f64, (lo, hi): (f64, f64), why: &str) -> Result<(), String> {
    positive(what, v)?;
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!("{what} = {} is outside {lo:e} … {hi:e}: {why}", number(v)))
    }
}

/// A number as a message writes it: plainly, or with an exponent where plain digits would run long.
fn number(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) { format!("{v}") } else { format!("{v:e}") }
}

/// A text of at most `max` characters; the message names the field.
fn bounded(what: &str, text: &str, max: usize) -> Result<(), String> {
    let chars = text.chars().count();
    if chars <= max { Ok(()) } else { Err(format!("{what} has {chars} characters; at most {max} are taken")) }
}

impl PlantInterface {
    /// Reads and checks an interface file's text; a message names the field at fault.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        if text.len() > MAX_FILE_BYTES {
            return Err(format!("the file has {} bytes; an interface file has at most {MAX_FILE_BYTES}", text.len()));
        }
        let interface: Self = toml::from_str(text).map_err(|e| e.to_string())?;
        interface.check()?;
        Ok(interface)
    }

    /// Reads and checks an interface file.
    pub fn read(path: &std::path::Path) -> Result<Self, String> {
        Self::from_toml(&read_text(path)?).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Everything the file can say wrong on its own.
    pub fn check(&self) -> Result<(), String> {
        within(
            "plant.sample_period",
            self.plant.sample_period,
            SAMPLE_PERIOD_RANGE,
            "the packaged controller's communication step, in s",
        )?;
        bounded("plant.name", &self.plant.name, MAX_NAME_CHARS)?;
        bounded("plant.description", &self.plant.description, MAX_DESCRIPTION_CHARS)?;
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
            let at = format!("states[{i}] ({})", s.name);
            let why = "across this range the learners train as in units of order one; give the state in another unit";
            within(&format!("{at}.scale"), s.scale, SCALE_RANGE, why)?;
            texts(&at, s.unit.as_deref(), &s.description)?;
            if let Some(bound) = s.failure_bound {
                positive(&format!("{at}.failure_bound"), bound)?;
            }
        }
        for (i, a) in self.actuators.iter().enumerate() {
            names.push((&a.name, format!("actuators[{i}]")));
            let at = format!("actuators[{i}] ({})", a.name);
            if !(a.min.is_finite() && a.max.is_finite() && a.min < a.max) {
                return Err(format!("{at}: min = {} and max = {} must be finite with min < max", a.min, a.max));
            }
            let (lo, hi) = ACTUATOR_LIMIT_RANGE;
            let larger = a.min.abs().max(a.max.abs());
            if !(lo..=hi).contains(&larger) {
                return Err(format!(
                    "{at}: min = {} and max = {}: the larger magnitude must be within {lo:e} … {hi:e}, across which \
                     the learners train as in units of order one; give the actuator in another unit",
                    number(a.min),
                    number(a.max)
                ));
            }
            texts(&at, a.unit.as_deref(), &a.description)?;
        }
        if let Some(input) = self.failure.input() {
            names.push((input, "failure.input".into()));
        }
        for (k, (name, at)) in names.iter().enumerate() {
            bounded(&format!("{at}: name '{}…'", name.chars().take(16).collect::<String>()), name, MAX_NAME_CHARS)?;
            if !is_identifier(name) {
                return Err(format!(
                    "{at}: name '{name}' must start with a letter or '_' and hold only letters, digits and '_'"
                ));
            }
            if let Some((_, first)) = names[..k].iter().find(|(other, _)| other == name) {
                return Err(format!("{at}: name '{name}' is already the name of {first}"));
            }
        }
        if self.failure == (Failure::Box {}) && self.states.iter().all(|s| s.failure_bound.is_none()) {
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

    /// Everything the file says, in one canonical text: every field with its value (defaults
    /// filled in), without the file's comments and layout. Two files that differ in anything but
    /// those give different texts; a packaged controller's GUID covers it.
    pub fn canonical(&self) -> String {
        toml::to_string(self).expect("an interface read from TOML writes as TOML")
    }

    /// The keys of `[learner.options]` naming options that the file's learner does not read
    /// ([`learners::LearnerOption::used_by`]), in the order of their names: they have no effect, which the
    /// packager says. Keys that are no option, or that [`Self::learner_config`] refuses, are not
    /// among them.
    pub fn unread_options(&self) -> Vec<&str> {
        let Some(algorithm) = Algorithm::from_name(&self.learner.algorithm) else { return Vec::new() };
        let unread = |key: &&String| learners::options::option(key).is_some_and(|o| !o.used_by(algorithm));
        let set_here = |key: &&String| FROM_THE_INTERFACE.iter().any(|(name, _)| name == key);
        self.learner.options.keys().filter(|k| unread(k) && !set_here(k)).map(String::as_str).collect()
    }

    /// The learner's configuration: the defaults, the algorithm, the states' scales and the
    /// actuators' ranges, then `[learner.options]` through the option table, validated. model_lqr
    /// takes the plant's shape ([`learners::PlantShape`]; its per-state cost weights are the options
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
                if learners::options::option(&weight).is_some_and(|o| o.state_index().is_none()) {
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
            let option = learners::options::option(key).ok_or_else(|| {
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
        // An integer beyond 2^53 has no exact double: it would be packaged as another value.
        toml::Value::Integer(v) if v.unsigned_abs() <= 1 << 53 => Ok(*v as f64),
        toml::Value::Integer(v) => Err(format!("{v} has no exact double-precision value; write it as a float")),
        other => Err(format!("{other} is not a number")),
    }
}

/// Sets one option from its TOML value: a real from a float or an integer, an integer, a flag, a
/// choice by its name or its code.
fn set(option: &learners::LearnerOption, cfg: &mut LearnerConfig, value: &toml::Value) -> Result<(), String> {
    use toml::Value as V;
    match (option.access, value) {
        (Access::Real(_, set), value) => set(cfg, real(value)?),
        (Access::Integer(_, set), V::Integer(v)) => {
            option.check_integer(*v)?;
            // The packaged FMU declares every integer option as an Int32 parameter.
            if i32::try_from(*v).is_err() {
                return Err(format!(
                    "{v} is beyond the range of the FMU's Int32 parameters ({} … {})",
                    i32::MIN,
                    i32::MAX
                ));
            }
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

/// Checks a state's or actuator's unit and description against the lengths taken.
fn texts(at: &str, unit: Option<&str>, description: &str) -> Result<(), String> {
    if let Some(unit) = unit {
        if unit.is_empty() {
            return Err(format!("{at}.unit is empty: leave the key out for a signal without a unit"));
        }
        bounded(&format!("{at}.unit"), unit, MAX_UNIT_CHARS)?;
    }
    bounded(&format!("{at}.description"), description, MAX_DESCRIPTION_CHARS)
}

/// The text of an interface file, read only up to [`MAX_FILE_BYTES`] and one byte more, so that no
/// file (a device, a huge file) is read whole to be refused.
pub fn read_text(path: &std::path::Path) -> Result<String, String> {
    use std::io::Read;
    let cannot = |e: &dyn std::fmt::Display| format!("cannot read {}: {e}", path.display());
    if path.is_dir() {
        return Err(cannot(&"it is a directory, not an interface file"));
    }
    let file = std::fs::File::open(path).map_err(|e| cannot(&e))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES as u64 + 1).read_to_end(&mut bytes).map_err(|e| cannot(&e))?;
    if bytes.len() > MAX_FILE_BYTES {
        return Err(format!("{}: an interface file has at most {MAX_FILE_BYTES} bytes", path.display()));
    }
    String::from_utf8(bytes).map_err(|e| cannot(&format!("not UTF-8 text ({e})")))
}

/// Every leaf of an interface file's TOML, each changed on its own: (its path, the file with it
/// changed). A string gains a character, a number moves by one (a real by its least step), a flag
/// flips; comments and layout are dropped. For checks that every field reaches what is made from
/// the file (a packaged controller's GUID); an edit may give a file that is refused.
pub fn field_edits(text: &str) -> Result<Vec<(String, String)>, String> {
    use toml::Value as V;
    #[derive(Clone)]
    enum Step {
        Key(String),
        Index(usize),
    }
    fn leaves(value: &V, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
        match value {
            V::Table(t) => t.iter().for_each(|(k, v)| {
                path.push(Step::Key(k.clone()));
                leaves(v, path, out);
                path.pop();
            }),
            V::Array(a) => a.iter().enumerate().for_each(|(i, v)| {
                path.push(Step::Index(i));
                leaves(v, path, out);
                path.pop();
            }),
            _ => out.push(path.clone()),
        }
    }
    fn at<'a>(value: &'a mut V, path: &[Step]) -> &'a mut V {
        path.iter().fold(value, |v, step| match (v, step) {
            (V::Table(t), Step::Key(k)) => t.get_mut(k).expect("a leaf's path"),
            (V::Array(a), Step::Index(i)) => &mut a[*i],
            _ => unreachable!("a leaf's path"),
        })
    }
    let root = V::Table(toml::from_str(text).map_err(|e| e.to_string())?);
    let mut paths = Vec::new();
    leaves(&root, &mut Vec::new(), &mut paths);
    Ok(paths
        .into_iter()
        .map(|path| {
            let mut changed = root.clone();
            let leaf = at(&mut changed, &path);
            *leaf = match &*leaf {
                V::String(s) => V::String(format!("{s}x")),
                V::Integer(v) => V::Integer(v.wrapping_add(1)),
                V::Float(v) if v.is_finite() && *v != 0.0 => V::Float(f64::from_bits(v.to_bits() + 1)),
                V::Float(v) => V::Float(v + 1.0),
                V::Boolean(b) => V::Boolean(!b),
                other => other.clone(),
            };
            let name = path
                .iter()
                .map(|step| match step {
                    Step::Key(k) => format!(".{k}"),
                    Step::Index(i) => format!("[{i}]"),
                })
                .collect::<String>();
            (name[1..].to_owned(), toml::to_string(&changed).expect("a table writes as TOML"))
        })
        .collect())
}
