//! A controller packaged for a plant interface file: its description, its signals and its
//! learner's configuration, from the file alone.

use fmi_layer::{ModelInfo, Unit};
use learners::{Algorithm, LearnerConfig, OPTIONS};
use plant_interface::{ActuatorKind, FROM_THE_INTERFACE, Failure, PlantInterface, STATE_WEIGHT_PREFIX};

use crate::signals::{FailureInput, Signal, Signals};

/// The plant interface a packaged controller's resources/ hold.
pub const INTERFACE_FILE: &str = "interface.toml";

/// What a packaged controller is made of: its description, its signals and its learner's
/// configuration, all from one interface file.
pub struct Packaged {
    pub info: ModelInfo,
    pub(crate) signals: Signals,
    /// The learner's configuration the parameters start from.
    pub config: LearnerConfig,
    /// The interface file in its canonical form ([`PlantInterface::canonical`]), which the GUID covers.
    pub source: String,
}

/// The model description's units: the project's, and a user's unit by its name only.
fn unit_of(name: &str) -> Unit {
    fmu_common::units::all().into_iter().find(|u| u.name == name).unwrap_or_else(|| Unit::named(name.to_owned()))
}

fn plain(name: &str, unit: Option<&str>, description: &str, fallback: String) -> Signal {
    Signal {
        name: name.to_owned().into(),
        unit: unit.map(|u| u.to_owned().into()),
        display_unit: None,
        description: if description.is_empty() { fallback } else { description.to_owned() },
    }
}

impl Packaged {
    /// Reads an interface file's text; a message names what is wrong.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        Self::of(&PlantInterface::from_toml(text)?)
    }

    /// The controller for an interface file already read; a message names what is wrong.
    pub fn of(interface: &PlantInterface) -> Result<Self, String> {
        let config = interface.learner_config()?;
        let name = &interface.plant.name;
        let model_identifier = format!("{name}Controller");
        if !plant_interface::is_identifier(name) || !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
            return Err(format!(
                "plant.name '{name}' names the FMU ({model_identifier}) and its library: it must start with a letter and \
                 hold only letters, digits and '_'"
            ));
        }
        check_texts(interface)?;
        let algorithm = config.algorithm;
        let states: Vec<Signal> = interface
            .states
            .iter()
            .map(|s| plain(&s.name, s.unit.as_deref(), &s.description, format!("Plant state {}", s.name)))
            .collect();
        let several = interface.actuators.len() > 1;
        let actuators: Vec<Signal> = interface
            .actuators
            .iter()
            .map(|a| {
                let acts = match a.kind {
                    ActuatorKind::BangBang => {
                        format!("bang-bang: {} if u > 0, else {}; 0 before the first step", a.max, a.min)
                    }
                    ActuatorKind::Continuous => format!("within [{}, {}]; 0 before the first step", a.min, a.max),
                };
                let what =
                    if a.description.is_empty() { format!("Actuator {}", a.name) } else { a.description.clone() };
                plain(&a.name, a.unit.as_deref(), "", format!("{what} ({acts})"))
            })
            .collect();
        let actions = interface
            .actuators
            .iter()
            .map(|a| if several { format!("action_{}", a.name).into() } else { "action".into() })
            .collect();
        let per = |s: &Signal| s.unit.as_deref().map_or(String::new(), |u| format!(" per {u}"));
        let mut gains = Vec::new();
        for a in &interface.actuators {
            for s in &states {
                let name = if several { format!("gain_{}_{}", a.name, s.name) } else { format!("gain_{}", s.name) };
                gains.push(Signal {
                    name: name.into(),
                    unit: None,
                    display_unit: None,
                    description: format!(
                        "model_lqr: the gain K in use, {} = -K x within its limits, its {} entry, in {}{} (0 before \
                         the first model)",
                        a.name,
                        s.name,
                        a.unit.as_deref().unwrap_or("actuator units"),
                        per(s)
                    ),
                });
            }
        }
        let state_weights = if config.plant.is_some() {
            states
                .iter()
                .map(|s| Signal {
                    name: format!("{STATE_WEIGHT_PREFIX}{}", s.name).into(),
                    unit: None,
                    display_unit: None,
                    description: format!(
                        "model_lqr: weight of {} in the LQR cost (diagonal of Q), in 1/({})^2",
                        s.name,
                        s.unit.as_deref().unwrap_or("its unit")
                    ),
                })
                .collect()
        } else {
            Vec::new()
        };
        let failure = match &interface.failure {
            Failure::Reward { input } => FailureInput::Reward(input.clone().into()),
            Failure::Failure { input } => FailureInput::Flag(input.clone().into()),
            Failure::Box {} => {
                FailureInput::Box(interface.states.iter().map(|s| s.failure_bound.unwrap_or(f64::INFINITY)).collect())
            }
        };
        let options = OPTIONS
            .iter()
            .filter(|o| o.used_by(algorithm) && !FROM_THE_INTERFACE.iter().any(|(n, _)| *n == o.name))
            .filter(|o| o.state_index().is_none_or(|i| config.plant.is_none() && i < states.len()))
            .collect();
        let signals = Signals {
            states,
            failure,
            actuators,
            actions,
            gains,
            state_weights,
            algorithm: Some(algorithm),
            options,
            defaults: config.clone(),
            pretrained: false,
        };
        let mut info = fmu_common::model_info(
            model_identifier,
            format!(
                "Learning controller for {name}{}: {} trained online from the plant's states and failures, packaged from \
                 the plant interface in resources/{INTERFACE_FILE}",
                if interface.plant.description.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", interface.plant.description)
                },
                algorithm_text(algorithm)
            ),
            fmu_common::DefaultExperiment { step_size: interface.plant.sample_period, stop_time: Some(60.0) },
        );
        let mut units: Vec<&str> = interface.states.iter().filter_map(|s| s.unit.as_deref()).collect();
        units.extend(interface.actuators.iter().filter_map(|a| a.unit.as_deref()));
        for u in units {
            if !info.units.iter().any(|known| known.name == u) {
                info.units.push(unit_of(u));
            }
        }
        Ok(Self { info, signals, config, source: interface.canonical() })
    }
}

/// What the file may say but no model description can carry, by field: a signal named as FMI 3.0's
/// independent variable, and text outside XML's character set (fmi_layer::xml::text_problem).
fn check_texts(interface: &PlantInterface) -> Result<(), String> {
    let mut names: Vec<(String, &str)> = Vec::new();
    let mut texts: Vec<(String, &str)> = vec![("plant.description".into(), &interface.plant.description)];
    for (i, s) in interface.states.iter().enumerate() {
        let at = format!("states[{i}] ({})", s.name);
        names.push((format!("states[{i}]"), &s.name));
        texts.push((format!("{at}.description"), &s.description));
        texts.extend(s.unit.as_deref().map(|u| (format!("{at}.unit"), u)));
    }
    for (j, a) in interface.actuators.iter().enumerate() {
        let at = format!("actuators[{j}] ({})", a.name);
        names.push((format!("actuators[{j}]"), &a.name));
        texts.push((format!("{at}.description"), &a.description));
        texts.extend(a.unit.as_deref().map(|u| (format!("{at}.unit"), u)));
    }
    names.extend(interface.failure.input().map(|input| ("failure.input".to_owned(), input)));
    if let Some((at, name)) = names.iter().find(|(_, name)| *name == fmi_layer::TIME_NAME) {
        return Err(format!(
            "{at}: name '{name}' is FMI 3.0's independent variable, which every FMI 3.0 FMU declares itself; \
             rename the signal"
        ));
    }
    for (at, text) in texts {
        if let Some(problem) = fmi_layer::xml::text_problem(text) {
            return Err(format!("{at} {problem}; write it on one line of printable characters"));
        }
    }
    Ok(())
}

fn algorithm_text(algorithm: Algorithm) -> &'static str {
    match algorithm {
        Algorithm::Adhdp => {
            "ADHDP(lambda) (action-dependent heuristic dynamic programming with an eligibility-trace critic)"
        }
        Algorithm::Hdp => "HDP(lambda) (a critic of the state and a model network)",
        Algorithm::ModelLqr => "model_lqr (a linear model by recursive least squares and its discrete LQR)",
    }
}
