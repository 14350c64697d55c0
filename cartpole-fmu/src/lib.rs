//! CartPole.fmu: the [`cartpole::CartPole`] behind the FMI 2.0 layer, for Co-Simulation and Model
//! Exchange. Trials restart on the step after a failure (as Pendubot.fmu with reset_on_failure),
//! so the learner's validation runs through the same FMUs and master as the pendubot; under Model
//! Exchange the bounds are event indicators and restarts are events ([`fmu_common::TrialEvents`]).

use cartpole::{CartPole, CartPoleConfig, State};
use fmi_layer::model::work;
use fmi_layer::{
    Causality, EventUpdate, Experiment, InstantiateContext, Interface, Log, Model, ModelInfo, StepError, Variability,
};
use fmu_common::{TrialEvent, TrialEvents};
use serde::{Deserialize, Serialize};

type Variable = fmi_layer::Variable<CartPoleSlave>;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CartPoleSlave {
    config: CartPoleConfig,
    plant: CartPole,
    /// What the sensors reported after the last step (drawn once per step).
    observed: State,
    force: f64,
    /// The `restart` input ([`fmu_common::restart_input`]).
    restart: bool,
    /// The bound on one fmi2DoStep's RK4 substeps ([`work`]).
    max_substeps: i32,
    /// Model Exchange: seconds from a failure to the next trial's start.
    restart_delay: f64,
    /// Model Exchange: the pending restart and the `restart` input's last value.
    events: TrialEvents,
    /// Whether the instance is for Model Exchange, which has no steps to draw noise at.
    model_exchange: bool,
}

impl CartPoleSlave {
    fn rebuild(&mut self) {
        self.plant = CartPole::new(self.config);
        self.observed = self.plant.observe();
    }
}

/// The state derivatives, at value references DER_VR .. DER_VR + 3, in the state's order.
const DERIVATIVES: [&str; 4] = ["der(theta)", "der(dtheta)", "der(x)", "der(dx)"];
const DER_UNITS: [Option<&str>; 4] = [Some("rad/s"), Some("rad/s2"), Some("m/s"), Some("m/s2")];
const DER_VR: u32 = 24;
const LAYOUT: fmu_common::PlantLayout = fmu_common::PlantLayout { state_vr: 1, derivative_vr: DER_VR, input_vr: 0 };

const MEASURED: [(&str, Option<&str>, Option<&str>, &str); 4] = [
    ("theta", Some("rad"), Some("deg"), "Measured pole angle from upright (with sensor noise)"),
    ("dtheta", Some("rad/s"), Some("deg/s"), "Measured pole angular velocity (with sensor noise)"),
    ("x", Some("m"), None, "Measured cart position (with sensor noise)"),
    ("dx", Some("m/s"), None, "Measured cart velocity (with sensor noise)"),
];

/// A Real parameter with minimum 0.
fn param(name: &'static str, vr: u32, start: f64, unit: Option<&'static str>, doc: &str) -> Variable {
    Variable::real_parameter(name, vr, start, unit, doc).real_range(Some(0.0), None)
}

/// A Real parameter that must be > 0: FMI declares inclusive bounds only, so no bound is declared
/// and the description says it.
fn positive(name: &'static str, vr: u32, start: f64, unit: Option<&'static str>, doc: &str) -> Variable {
    Variable::real_parameter(name, vr, start, unit, format!("{doc}; > 0"))
}

impl Model for CartPoleSlave {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "CartPole",
            description: "Cart-pole of Barto, Sutton & Anderson (1983) with friction, as Si & Wang (2001) used it for \
                          ADHDP; trials restart at zero after |theta| > 12 deg or |x| > 2.4 m; optional actuator and sensor noise",
            version: env!("CARGO_PKG_VERSION"),
            author: "pendubot-adhdp",
            license: "MIT OR Apache-2.0",
            units: fmu_common::units::all(),
            log_categories: vec![],
            default_step_size: 0.02,
            default_stop_time: Some(120.0),
        }
    }

    fn variables() -> Vec<Variable> {
        let d = CartPoleConfig::default();
        let p = d.params;
        let mut vars = vec![
            Variable::real_input("F", 0, 0.0, Some("N"), "Force on the cart, held constant over the step")
                .bind(|s| s.force, |s, v| s.force = v),
        ];
        for (i, (name, unit, display, doc)) in MEASURED.into_iter().enumerate() {
            let mut v = Variable::real_output(name, 1 + i as u32, Variability::Continuous, unit, doc)
                .initially_from(&["theta_spread", "seed", "sensor_noise"])
                .read(move |s| s.observed[i]);
            if let Some(display) = display {
                v = v.display_unit(display);
            }
            vars.push(v);
        }
        let docs = ["Reward: 0, or -1 when the true state has left the bounds", "The trial has failed"];
        vars.extend(fmu_common::trial_outputs(5, docs, &[], |s: &Self| s.plant.trials()));
        vars.push(fmu_common::restart_input(9, |s: &Self| s.restart, |s, v| s.restart = v));
        for (i, (name, _, _, doc)) in MEASURED.into_iter().enumerate() {
            let depends: &[&'static str] = match i {
                0 => &["dtheta"],
                2 => &["dx"],
                _ => &["theta", "dtheta", "dx", "F"],
            };
            let doc = doc.replace("Measured ", "").replace(" (with sensor noise)", "");
            vars.push(
                Variable::state_derivative(
                    DERIVATIVES[i],
                    DER_VR + i as u32,
                    name,
                    DER_UNITS[i],
                    format!("Time derivative of {name}, the true {doc} (Model Exchange state)"),
                )
                .depends_on_inputs(depends)
                .read(move |s| s.config.params.derivative(s.plant.state(), s.force)[i]),
            );
        }
        // The bounds as event indicators, positive inside. The cart's Coulomb friction switches
        // with the sign of dx without one: at 5e-4 N it is far below a solver's error control, and
        // an indicator dx would start every trial at exactly 0.
        vars.extend([
            Variable::event_indicator("margin_theta", 29, Some("rad"), "theta_max - |theta| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)")
                .display_unit("deg")
                .depends_on_inputs(&["theta"])
                .read(|s| s.config.theta_max - s.plant.state()[0].abs()),
            Variable::event_indicator("margin_x", 30, Some("m"), "x_max - |x| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)")
                .depends_on_inputs(&["x"])
                .read(|s| s.config.x_max - s.plant.state()[2].abs()),
        ]);
        vars.extend([
            param("g", 10, p.g, Some("m/s2"), "Gravitational acceleration")
                .bind(|s| s.config.params.g, |s, v| s.config.params.g = v),
            positive("cart_mass", 11, p.cart_mass, Some("kg"), "Cart mass")
                .bind(|s| s.config.params.cart_mass, |s, v| s.config.params.cart_mass = v),
            positive("pole_mass", 12, p.pole_mass, Some("kg"), "Pole mass")
                .bind(|s| s.config.params.pole_mass, |s, v| s.config.params.pole_mass = v),
            positive("half_length", 13, p.half_length, Some("m"), "Half the pole length")
                .bind(|s| s.config.params.half_length, |s, v| s.config.params.half_length = v),
            param("cart_friction", 14, p.cart_friction, None, "Friction coefficient of the cart on the track")
                .bind(|s| s.config.params.cart_friction, |s, v| s.config.params.cart_friction = v),
            param("pole_friction", 15, p.pole_friction, None, "Friction coefficient of the pole on the cart")
                .bind(|s| s.config.params.pole_friction, |s, v| s.config.params.pole_friction = v),
            positive("theta_max", 16, d.theta_max, Some("rad"), "Failure bound on |theta|")
                .display_unit("deg")
                .bind(|s| s.config.theta_max, |s, v| s.config.theta_max = v),
            positive("x_max", 17, d.x_max, Some("m"), "Failure bound on |x|")
                .bind(|s| s.config.x_max, |s, v| s.config.x_max = v),
            param(
                "theta_spread",
                18,
                d.theta_spread,
                Some("rad"),
                "Half-width of a uniform random offset of theta at each trial start",
            )
            .display_unit("deg")
            .bind(|s| s.config.theta_spread, |s, v| s.config.theta_spread = v),
            positive(
                "max_step",
                19,
                d.max_step,
                Some("s"),
                &format!("Longest RK4 substep inside one communication step ({})", work::SUBSTEP_RULE),
            )
            .bind(|s| s.config.max_step, |s, v| s.config.max_step = v),
            param(
                "actuator_noise",
                20,
                d.actuator_noise,
                None,
                "Relative amplitude of uniform noise on the applied force",
            )
            .bind(|s| s.config.actuator_noise, |s, v| s.config.actuator_noise = v),
            param(
                "sensor_noise",
                21,
                d.sensor_noise,
                None,
                "Relative amplitude of uniform noise on each measured output",
            )
            .bind(|s| s.config.sensor_noise, |s, v| s.config.sensor_noise = v),
            Variable::integer_parameter(
                "seed",
                22,
                d.seed as i32,
                "Seed of trial starts (stream 0) and noise (stream 2)",
            )
            .integer_range(Some(0), None)
            .bind(|s| s.config.seed as i32, |s, v| s.config.seed = v as u64),
            work::max_substeps_parameter::<Self>(23).bind(|s| s.max_substeps, |s, v| s.max_substeps = v),
            fmu_common::restart_delay_parameter(28, |s: &Self| s.restart_delay, |s, v| s.restart_delay = v),
        ]);
        for v in &mut vars {
            if v.causality == Causality::Output {
                v.output_dependencies = Some(vec![]);
            }
        }
        vars
    }

    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String> {
        let config = CartPoleConfig::default();
        let (force, max_substeps) = (0.0, work::DEFAULT_MAX_SUBSTEPS);
        let mut s = Self {
            config,
            plant: CartPole::new(config),
            observed: State::zeros(),
            force,
            restart: false,
            max_substeps,
            restart_delay: fmu_common::DEFAULT_RESTART_DELAY,
            events: TrialEvents::default(),
            model_exchange: ctx.interface == Interface::ModelExchange,
        };
        s.rebuild();
        Ok(s)
    }

    fn after_set(&mut self, set: fmi_layer::Named<'_, Self>) {
        if set.iter().any(|v| v.is_fixed_parameter()) {
            self.rebuild();
        }
    }

    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        self.config.validate()?;
        if self.model_exchange && (self.config.actuator_noise != 0.0 || self.config.sensor_noise != 0.0) {
            return Err(format!(
                "actuator_noise = {} and sensor_noise = {} must be 0 under Model Exchange: noise is drawn once \
                 per communication step, and Model Exchange has none",
                self.config.actuator_noise, self.config.sensor_noise
            ));
        }
        self.rebuild();
        self.events = TrialEvents::new(self.restart);
        Ok(())
    }

    fn check_step_work(&self, h: f64) -> Result<(), String> {
        let max_step = self.config.max_step;
        work::check_substeps(h, max_step, simkit::rk4::integration_substeps(h, max_step), self.max_substeps)
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepError> {
        let trial = self.plant.trial();
        if self.restart {
            self.plant.start_next_trial();
        } else {
            self.plant.step(self.force, h).map_err(|e| StepError::Error(e.to_string()))?;
        }
        self.observed = self.plant.observe();
        if self.plant.failed() {
            log.event(&format!("trial {trial} failed after {} steps at t = {}", self.plant.trial_steps(), t + h));
        }
        Ok(())
    }

    fn provides_directional_derivative() -> bool {
        true
    }

    /// Exact, from the analytic Jacobian of the true dynamics at the current state and force
    /// ([`fmu_common::PlantLayout::directional_derivative`]). With sensor noise the measured
    /// outputs are the state times a random factor drawn at each step: they have no derivative, and
    /// a request for one is refused (the state derivatives keep theirs).
    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        if self.config.sensor_noise != 0.0 && unknowns.iter().any(|&vr| LAYOUT.is_state_output(vr)) {
            return Err(format!(
                "the measured outputs carry sensor noise (sensor_noise = {}): they have no derivative; \
                 ask for the state derivatives der(theta) .. der(dx) instead",
                self.config.sensor_noise
            ));
        }
        let j = self.config.params.jacobian(self.plant.state(), self.force);
        LAYOUT.directional_derivative(|r, c| j[(r, c)], unknowns, knowns, seed, out);
        Ok(())
    }

    fn provides_model_exchange() -> bool {
        true
    }

    /// Under Model Exchange the outputs are the true state (the noise is 0).
    fn set_continuous_states(&mut self, x: &[f64]) {
        self.plant.set_state(State::from_column_slice(x));
        self.observed = *self.plant.state();
    }

    fn update_discrete_states(&mut self, time: f64, log: &Log) -> Result<EventUpdate, String> {
        let plant = &mut self.plant;
        let event = self.events.update(time, plant.outside(), plant.failed(), self.restart, true, self.restart_delay);
        match event {
            TrialEvent::Failed => {
                plant.set_failed(true);
                log.event(&format!("trial {} failed at t = {time}", plant.trial()));
            }
            TrialEvent::Restart => {
                plant.start_next_trial();
                self.observed = *plant.state();
                log.event(&format!("trial {} starts at t = {time}", plant.trial()));
            }
            TrialEvent::None | TrialEvent::Recovered => {}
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
        Ok(())
    }
}

fmi_layer::export_fmi2!(CartPoleSlave);
fmi_layer::export_fmi3!(CartPoleSlave);

#[cfg(test)]
fmi_layer::model_test!(CartPoleSlave, "CartPole", "cartpole-fmu");
