//! The model of every plant FMU, once: a [`TrialPlant`] behind the FMI layer, for Co-Simulation
//! (its own RK4 inside each step) and Model Exchange (the host's solver; the failure bounds as event
//! indicators, trial restarts as events, [`TrialEvents`]). A plant FMU declares only what is its
//! own ([`PlantDeclaration`]): its signals, parameters and failure margins.
//!
//! Value references follow the order of [`PlantSlave::variables`]: the actuator input 0, the
//! states 1 .. 4, the trial outputs 5 .. 8, `restart` 9, the plant's parameters from 10, then
//! `max_substeps`, the state derivatives, `restart_delay` and the two margins.

use fmi_layer::model::work;
use fmi_layer::{
    Causality, DerivativeRequest, EventUpdate, Experiment, InstantiateContext, Interface, Log, Model, ModelInfo, Named,
    StepError, VarType, Variability, Variable,
};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use simkit::{State, StepOutcome, TrialPlant, Trials};

use crate::events::{DEFAULT_RESTART_DELAY, TrialEvent, TrialEvents};

/// The parameters a plant is built from.
pub type ConfigOf<D> = <<D as PlantDeclaration>::Plant as TrialPlant>::Config;

/// A variable of a plant FMU.
pub type PlantVariable<D> = fmi_layer::Variable<PlantSlave<D>>;

/// One of the four states: an output (what the sensors report) and, under Model Exchange, a
/// continuous state with its derivative.
#[derive(Clone, Copy, Debug)]
pub struct StateSignal {
    pub name: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    /// Of the output.
    pub description: &'static str,
    /// What the state is, for its derivative's description ("Time derivative of q1: ...").
    pub quantity: &'static str,
    /// The parameters the output's start value is computed from.
    pub start_from: &'static [&'static str],
    pub derivative: &'static str,
    pub derivative_unit: &'static str,
    /// The states and the input the derivative depends on.
    pub derivative_depends: &'static [&'static str],
}

/// A failure bound as an event indicator, positive inside: the trial fails where it reaches 0.
#[derive(Clone, Copy, Debug)]
pub struct Margin<C> {
    pub name: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// The state it is computed from.
    pub depends: &'static str,
    pub value: fn(&C, &State) -> f64,
}

/// What a plant FMU declares of its own; [`PlantSlave`] does the rest.
pub trait PlantDeclaration: Clone + std::fmt::Debug + Send + Sync + 'static {
    type Plant: TrialPlant<Config: Default + std::fmt::Debug + Send + Serialize + DeserializeOwned>
        + std::fmt::Debug
        + Send
        + Serialize
        + DeserializeOwned;

    const MODEL_IDENTIFIER: &'static str;
    const DESCRIPTION: &'static str;
    const DEFAULT_EXPERIMENT: fmi_layer::DefaultExperiment;
    /// The actuator input: name, unit and description.
    const INPUT: (&'static str, &'static str, &'static str);
    const STATES: [StateSignal; 4];
    /// The descriptions of the outputs `r` and `failed`, and the parameters they start from.
    const TRIAL_DOCS: [&'static str; 2];
    const TRIAL_FROM: &'static [&'static str];
    const MARGINS: [Margin<ConfigOf<Self>>; 2];

    /// The plant's parameters, bound to its config (their value references are numbered by order).
    fn parameters() -> Vec<PlantVariable<Self>>;

    /// Why the parameters do not suit the interface (Model Exchange has no communication steps).
    fn check_interface(_config: &ConfigOf<Self>, _model_exchange: bool) -> Result<(), String> {
        Ok(())
    }

    /// The relative sensor noise on the state outputs (0: they are the true state).
    fn sensor_noise(_config: &ConfigOf<Self>) -> f64 {
        0.0
    }
}

/// A plant FMU's instance.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct PlantSlave<D: PlantDeclaration> {
    /// The parameters as last set; the plant is rebuilt from them until initialization ends.
    pub config: ConfigOf<D>,
    plant: D::Plant,
    /// What the sensors reported after the last step (drawn once per step).
    observed: State,
    /// The actuator input.
    input: f64,
    /// The `restart` input ([`restart_input`]).
    restart: bool,
    /// The bound on one step's RK4 substeps ([`work`]).
    max_substeps: i32,
    /// Model Exchange: seconds from a failure to the next trial's start.
    restart_delay: f64,
    /// Model Exchange: the pending restart and the `restart` input's last value.
    events: TrialEvents,
    model_exchange: bool,
    /// Derived from the declaration, not state: never in a state blob.
    #[serde(skip, default = "layout::<D>")]
    layout: PlantLayout,
}

/// Where the directional derivative's variables sit in the variable table (the states and their
/// derivatives are declared in blocks of four).
fn layout<D: PlantDeclaration>() -> PlantLayout {
    let vars = PlantSlave::<D>::variables();
    let vr = |name: &str| vars.iter().find(|v| v.name == name).map_or(u32::MAX, |v| v.vr);
    PlantLayout {
        state_vr: vr(D::STATES[0].name),
        derivative_vr: vr(D::STATES[0].derivative),
        input_vr: vr(D::INPUT.0),
    }
}

/// A state for a log message: "q1 = 0.010000 rad, dq1 = ...".
fn describe<D: PlantDeclaration>(x: &State) -> String {
    let parts: Vec<String> =
        D::STATES.iter().zip(x.iter()).map(|(s, v)| format!("{} = {v:.6} {}", s.name, s.unit)).collect();
    parts.join(", ")
}

impl<D: PlantDeclaration> PlantSlave<D> {
    fn rebuild(&mut self) {
        self.plant = D::Plant::new(self.config.clone());
        self.observed = self.plant.observe();
    }
}

impl<D: PlantDeclaration> Model for PlantSlave<D> {
    fn info() -> ModelInfo {
        crate::info::model_info(D::MODEL_IDENTIFIER, D::DESCRIPTION, D::DEFAULT_EXPERIMENT)
    }

    fn variables() -> Vec<PlantVariable<D>> {
        let (input, input_unit, input_doc) = D::INPUT;
        let mut vars = vec![
            PlantVariable::<D>::real_input(input, 0, 0.0, input_doc)
                .unit(Some(input_unit))
                .bind(|s| s.input, |s, v| s.input = v),
        ];
        for (i, x) in D::STATES.into_iter().enumerate() {
            vars.push(
                PlantVariable::<D>::real_output(x.name, 0, Variability::Continuous, x.description)
                    .unit(Some(x.unit))
                    .display_unit(x.display_unit)
                    .initially_from(x.start_from)
                    .read(move |s| s.observed[i]),
            );
        }
        vars.extend(trial_outputs(D::TRIAL_DOCS, D::TRIAL_FROM, |s: &Self| s.plant.trials()));
        vars.push(restart_input(|s: &Self| s.restart, |s, v| s.restart = v));
        vars.extend(D::parameters());
        vars.push(work::max_substeps_parameter::<Self>(0).bind(|s| s.max_substeps, |s, v| s.max_substeps = v));
        for (i, x) in D::STATES.into_iter().enumerate() {
            let doc = format!("Time derivative of {}: {}", x.name, x.quantity);
            vars.push(
                PlantVariable::<D>::state_derivative(x.derivative, 0, x.name, doc)
                    .unit(Some(x.derivative_unit))
                    .depends_on_inputs(x.derivative_depends)
                    .read(move |s| s.plant.derivative(s.input)[i]),
            );
        }
        vars.push(restart_delay_parameter(|s: &Self| s.restart_delay, |s, v| s.restart_delay = v));
        for m in D::MARGINS {
            let value = m.value;
            vars.push(
                PlantVariable::<D>::event_indicator(m.name, 0, m.description)
                    .unit(Some(m.unit))
                    .display_unit(m.display_unit)
                    .depends_on_inputs(&[m.depends])
                    .read(move |s| value(&s.config, s.plant.state())),
            );
        }
        for (vr, v) in vars.iter_mut().enumerate() {
            v.vr = vr as u32;
            if v.causality == Causality::Output {
                // Outputs change only in a step or at an event: no direct feedthrough from the input.
                v.output_dependencies = Some(vec![]);
            }
        }
        vars
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let config = ConfigOf::<D>::default();
        let mut s = Self {
            plant: D::Plant::new(config.clone()),
            config,
            observed: State::zeros(),
            input: 0.0,
            restart: false,
            max_substeps: work::DEFAULT_MAX_SUBSTEPS,
            restart_delay: DEFAULT_RESTART_DELAY,
            events: TrialEvents::default(),
            model_exchange: ctx.interface == Interface::ModelExchange,
            layout: layout::<D>(),
        };
        s.rebuild();
        Ok(s)
    }

    fn after_set(&mut self, set: Named<'_, Self>) {
        // Fixed parameters change only before the first step: the outputs seen in Initialization
        // Mode are those of trial 1 under the current parameters.
        if set.iter().any(|v| v.is_fixed_parameter()) {
            self.rebuild();
        }
    }

    fn exit_initialization(&mut self, _experiment: &Experiment, log: &Log) -> Result<(), String> {
        D::Plant::validate(&self.config)?;
        D::check_interface(&self.config, self.model_exchange)?;
        self.rebuild();
        self.events = TrialEvents::new(self.restart);
        log.event(&format!("trial 1 starts at {}", describe::<D>(self.plant.state())));
        Ok(())
    }

    fn check_step_work(&self, h: f64) -> Result<(), String> {
        let max_step = D::Plant::max_step(&self.config);
        work::check_substeps(h, max_step, simkit::rk4::integration_substeps(h, max_step), self.max_substeps)
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepError> {
        let outcome = if self.restart {
            self.plant.start_next_trial();
            StepOutcome::Restarted
        } else {
            self.plant.step(self.input, h).map_err(StepError::Error)?
        };
        self.observed = self.plant.observe();
        // The messages are only formatted for a host that asked for events.
        if !log.enabled(fmi_layer::log::EVENTS) {
            return Ok(());
        }
        let trial = self.plant.trial();
        match outcome {
            StepOutcome::Failed => {
                log.event(&format!("trial {trial} failed after {} steps at t = {}", self.plant.trial_steps(), t + h))
            }
            StepOutcome::Restarted => {
                log.event(&format!("trial {trial} starts at t = {} from {}", t + h, describe::<D>(self.plant.state())))
            }
            StepOutcome::Inside => {}
        }
        Ok(())
    }

    fn provides_directional_derivative() -> bool {
        true
    }

    /// Exact, from the plant's analytic Jacobian at the current state and input
    /// ([`PlantLayout::directional_derivative`]). With sensor noise the state outputs are the
    /// state times a random factor drawn at each step: they have no derivative, and a request for
    /// one is refused (the state derivatives keep theirs).
    fn directional_derivative(&self, request: DerivativeRequest<'_>, out: &mut [f64]) -> Result<(), String> {
        let layout = self.layout;
        let noise = D::sensor_noise(&self.config);
        if noise != 0.0 && request.unknowns.iter().any(|&vr| layout.is_state_output(vr)) {
            return Err(format!(
                "the measured outputs carry sensor noise (sensor_noise = {noise}): they have no derivative; \
                 ask for the state derivatives {} .. {} instead",
                D::STATES[0].derivative,
                D::STATES[3].derivative
            ));
        }
        let j = self.plant.jacobian(self.input);
        layout.directional_derivative(|r, c| j[(r, c)], request, out);
        Ok(())
    }

    fn provides_model_exchange() -> bool {
        true
    }

    /// Under Model Exchange the outputs are the true state (a plant with noise refuses it).
    fn set_continuous_states(&mut self, x: &[f64]) {
        self.plant.set_state(State::from_column_slice(x));
        self.observed = *self.plant.state();
    }

    fn update_discrete_states(&mut self, time: f64, log: &Log) -> Result<EventUpdate, String> {
        let plant = &mut self.plant;
        let (outside, failed, restarts) = (plant.outside(), plant.failed(), plant.restarts_on_failure());
        let event = self.events.update(time, outside, failed, self.restart, restarts, self.restart_delay);
        match event {
            TrialEvent::None => {}
            TrialEvent::Failed => {
                plant.set_failed(true);
                log.event(&format!("trial {} failed at t = {time}", plant.trial()));
            }
            TrialEvent::Recovered => plant.set_failed(false),
            TrialEvent::Restart => {
                plant.start_next_trial();
                self.observed = *plant.state();
                log.event(&format!(
                    "trial {} starts at t = {time} from {}",
                    plant.trial(),
                    describe::<D>(plant.state())
                ));
            }
        }
        Ok(EventUpdate { states_changed: event == TrialEvent::Restart, next_event_time: self.events.next_event_time() })
    }

    fn check_restored(&self) -> Result<(), String> {
        if !self.events.is_valid() {
            return Err("the pending restart time is not finite".into());
        }
        if self.plant.config() != &self.config {
            return Err("the plant's parameters differ from the FMU's parameters".into());
        }
        let finite = |x: &State| x.iter().all(|v| v.is_finite());
        if !self.input.is_finite() || !finite(self.plant.state()) || !finite(&self.observed) {
            return Err("the state holds non-finite values".into());
        }
        Ok(())
    }
}

/// The outputs every plant FMU has after its state: the reward `r` (eq. 22: -1 while the trial has failed, else 0), `failed`, `trial` and
/// `trial_steps`; `r` and `failed` are initially computed from the parameters `from`. Under Model
/// Exchange they change at events only, and `trial_steps` stays 0 (there are no steps).
fn trial_outputs<M: 'static>(docs: [&str; 2], from: &[&'static str], trials: fn(&M) -> &Trials) -> Vec<Variable<M>> {
    let int = |lo| VarType::Integer { min: Some(lo), max: None, start: None };
    vec![
        Variable::real_output("r", 0, Variability::Discrete, docs[0])
            .real_range(Some(-1.0), Some(0.0))
            .initially_from(from)
            .read(move |s| if trials(s).failed() { -1.0 } else { 0.0 }),
        Variable::output("failed", 0, Variability::Discrete, VarType::Boolean { start: None }, docs[1])
            .initially_from(from)
            .read(move |s| trials(s).failed()),
        Variable::output("trial", 0, Variability::Discrete, int(1), "Trial number, 1 for the first")
            .initially_from(&[])
            .read(move |s| trials(s).trial() as i32),
        Variable::output(
            "trial_steps",
            0,
            Variability::Discrete,
            int(0),
            "Steps taken in the current trial, the failing step included (Co-Simulation; 0 under Model Exchange)",
        )
        .initially_from(&[])
        .read(move |s| trials(s).steps().min(i32::MAX as u64) as i32),
    ]
}

/// The `restart` input of every plant FMU: a master that ends a trial itself (a success, an
/// episode limit of a reinforcement-learning loop) sets it true for one step to start the plant's
/// next trial, drawn from the same seeded stream as a restart after a failure. A step taken while it
/// is true draws the start instead of integrating (its torque is ignored, as after a failure); it
/// is read at each step, not latched, so a master that leaves it true restarts at every step.
fn restart_input<M: 'static>(get: fn(&M) -> bool, set: fn(&mut M, bool)) -> Variable<M> {
    Variable::boolean_input(
        "restart",
        0,
        false,
        "While true, each step starts the next trial from the seeded start stream instead of integrating, \
         as the step after a failure does; set it for one step to end a trial early",
    )
    .bind(get, set)
}

/// Where a plant's variables of its directional derivative sit: four continuous states at
/// `state_vr` .. `state_vr + 3` (outputs), their derivatives at `derivative_vr` .. + 3 and the
/// actuator input at `input_vr`.
#[derive(Clone, Copy, Debug)]
struct PlantLayout {
    state_vr: u32,
    derivative_vr: u32,
    input_vr: u32,
}

impl PlantLayout {
    /// `out = J seed`, with `partial(row, column)` the exact Jacobian of the state derivatives
    /// (rows in the state order) by (the four states, the input): a state derivative's row is
    /// that Jacobian's, a state output's the identity's, any other output's (reward, trial
    /// bookkeeping: piecewise constant) zero. The layer has checked every reference.
    fn directional_derivative(
        &self,
        partial: impl Fn(usize, usize) -> f64,
        request: DerivativeRequest<'_>,
        out: &mut [f64],
    ) {
        let DerivativeRequest { unknowns, knowns, seed } = request;
        let in_block = |vr: u32, first: u32| (first..first + 4).contains(&vr).then(|| (vr - first) as usize);
        let column = |vr: u32| if vr == self.input_vr { 4 } else { (vr - self.state_vr) as usize };
        for (o, &unknown) in out.iter_mut().zip(unknowns) {
            *o = knowns
                .iter()
                .zip(seed)
                .map(|(&known, &dv)| {
                    let c = column(known);
                    let value = if let Some(row) = in_block(unknown, self.derivative_vr) {
                        partial(row, c)
                    } else if let Some(row) = in_block(unknown, self.state_vr) {
                        f64::from(u8::from(row == c))
                    } else {
                        0.0
                    };
                    value * dv
                })
                .sum();
        }
    }

    /// Whether `vr` is one of the state outputs.
    fn is_state_output(&self, vr: u32) -> bool {
        (self.state_vr..self.state_vr + 4).contains(&vr)
    }
}

/// The `restart_delay` parameter of every plant FMU (Model Exchange only).
fn restart_delay_parameter<M: 'static>(get: fn(&M) -> f64, set: fn(&mut M, f64)) -> Variable<M> {
    Variable::real_parameter(
        "restart_delay",
        0,
        DEFAULT_RESTART_DELAY,
        "Model Exchange: time from the state event at which a trial fails to the time event at which the next \
         trial starts (0: at the failure event itself); Co-Simulation restarts on the step after the failing one",
    )
    .unit(Some("s"))
    .display_unit("ms")
    .real_range(Some(0.0), None)
    .bind(get, set)
}
