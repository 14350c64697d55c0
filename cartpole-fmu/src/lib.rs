//! CartPole.fmu: the [`cartpole::CartPole`] behind the FMI 2.0 Co-Simulation layer. Trials
//! restart on the step after a failure (as Pendubot.fmu with reset_on_failure), so the learner's
//! validation runs through the same FMUs and master as the pendubot.

use cartpole::{CartPole, CartPoleConfig, State};
use fmi2_cs::model::work;
use fmi2_cs::{Causality, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, Variability};
use serde::{Deserialize, Serialize};

type Variable = fmi2_cs::Variable<CartPoleSlave>;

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
}

impl CartPoleSlave {
    fn rebuild(&mut self) {
        self.plant = CartPole::new(self.config);
        self.observed = self.plant.observe();
    }
}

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
        vars.extend(fmu_common::trial_outputs(5, docs, &[], |s: &Self| s.plant.reward(), |s| s.plant.trials()));
        vars.push(fmu_common::restart_input(9, |s: &Self| s.restart, |s, v| s.restart = v));
        vars.extend([
            param("g", 10, p.g, Some("m/s2"), "Gravitational acceleration")
                .bind(|s| s.config.params.g, |s, v| s.config.params.g = v),
            param("cart_mass", 11, p.cart_mass, Some("kg"), "Cart mass")
                .bind(|s| s.config.params.cart_mass, |s, v| s.config.params.cart_mass = v),
            param("pole_mass", 12, p.pole_mass, Some("kg"), "Pole mass")
                .bind(|s| s.config.params.pole_mass, |s, v| s.config.params.pole_mass = v),
            param("half_length", 13, p.half_length, Some("m"), "Half the pole length")
                .bind(|s| s.config.params.half_length, |s, v| s.config.params.half_length = v),
            param("cart_friction", 14, p.cart_friction, None, "Friction coefficient of the cart on the track")
                .bind(|s| s.config.params.cart_friction, |s, v| s.config.params.cart_friction = v),
            param("pole_friction", 15, p.pole_friction, None, "Friction coefficient of the pole on the cart")
                .bind(|s| s.config.params.pole_friction, |s, v| s.config.params.pole_friction = v),
            param("theta_max", 16, d.theta_max, Some("rad"), "Failure bound on |theta|")
                .display_unit("deg")
                .bind(|s| s.config.theta_max, |s, v| s.config.theta_max = v),
            param("x_max", 17, d.x_max, Some("m"), "Failure bound on |x|")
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
            param("max_step", 19, d.max_step, Some("s"), "Longest RK4 substep inside one communication step")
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
        ]);
        for v in &mut vars {
            if v.causality == Causality::Output {
                v.output_dependencies = Some(vec![]);
            }
        }
        vars
    }

    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        let config = CartPoleConfig::default();
        let (force, max_substeps) = (0.0, work::DEFAULT_MAX_SUBSTEPS);
        let mut s = Self {
            config,
            plant: CartPole::new(config),
            observed: State::zeros(),
            force,
            restart: false,
            max_substeps,
        };
        s.rebuild();
        Ok(s)
    }

    fn after_set(&mut self, set: fmi2_cs::Named<'_, Self>) {
        if set.iter().any(|v| v.is_fixed_parameter()) {
            self.rebuild();
        }
    }

    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        self.config.validate()?;
        self.rebuild();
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

    fn check_restored(&self) -> Result<(), String> {
        if self.plant.config() != &self.config {
            return Err("the plant's parameters differ from the FMU's parameters".into());
        }
        Ok(())
    }
}

fmi2_cs::export_fmi2!(CartPoleSlave);

#[cfg(test)]
fmi2_cs::model_test!(CartPoleSlave, "CartPole");
