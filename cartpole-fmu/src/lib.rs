//! CartPole.fmu: the [`cartpole::CartPole`] behind the FMI 2.0 Co-Simulation layer. Trials
//! restart on the step after a failure (as Pendubot.fmu with reset_on_failure), so the learner's
//! validation runs through the same FMUs and master as the pendubot.

use cartpole::{CartPole, CartPoleConfig, State};
use fmi2_cs::model::{units, work};
use fmi2_cs::{Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, VarType, Variability, Variable};
use serde::{Deserialize, Serialize};

pub mod vr {
    pub const F: u32 = 0;
    pub const THETA: u32 = 1;
    pub const DTHETA: u32 = 2;
    pub const X: u32 = 3;
    pub const DX: u32 = 4;
    pub const R: u32 = 5;
    pub const FAILED: u32 = 6;
    pub const TRIAL: u32 = 7;
    pub const TRIAL_STEPS: u32 = 8;
    pub const G: u32 = 10;
    pub const CART_MASS: u32 = 11;
    pub const POLE_MASS: u32 = 12;
    pub const HALF_LENGTH: u32 = 13;
    pub const CART_FRICTION: u32 = 14;
    pub const POLE_FRICTION: u32 = 15;
    pub const THETA_MAX: u32 = 16;
    pub const X_MAX: u32 = 17;
    pub const THETA_SPREAD: u32 = 18;
    pub const MAX_STEP: u32 = 19;
    pub const ACTUATOR_NOISE: u32 = 20;
    pub const SENSOR_NOISE: u32 = 21;
    pub const SEED: u32 = 22;
    pub const MAX_SUBSTEPS: u32 = 23;
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CartPoleSlave {
    config: CartPoleConfig,
    plant: CartPole,
    /// What the sensors reported after the last step (drawn once per step).
    observed: State,
    force: f64,
    /// The bound on one fmi2DoStep's RK4 substeps ([`work`]).
    max_substeps: i32,
}

impl CartPoleSlave {
    fn rebuild(&mut self) {
        self.plant = CartPole::new(self.config);
        self.observed = self.plant.observe();
    }
}

impl Model for CartPoleSlave {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "CartPole",
            description: "Cart-pole of Barto, Sutton & Anderson (1983) with friction, as Si & Wang (2001) used it for ADHDP; \
                          trials restart at zero after |theta| > 12 deg or |x| > 2.4 m; optional actuator and sensor noise",
            version: env!("CARGO_PKG_VERSION"),
            author: "pendubot-adhdp",
            license: "MIT OR Apache-2.0",
            units: vec![
                units::rad(),
                units::rad_per_s(),
                units::metre(),
                units::metre_per_s(),
                units::newton(),
                units::kilogram(),
                units::m_per_s2(),
                units::second(),
            ],
            log_categories: vec![],
            default_step_size: 0.02,
            default_stop_time: Some(120.0),
        }
    }

    fn variables() -> Vec<Variable> {
        use vr::*;
        let d = CartPoleConfig::default();
        let p = d.params;
        let seen = [THETA_SPREAD, SEED, SENSOR_NOISE];
        let mut vars = vec![
            Variable::real_input("F", F, 0.0, Some("N"), "Force on the cart, held constant over the step"),
            Variable::real_output(
                "theta",
                THETA,
                Variability::Continuous,
                Some("rad"),
                "Measured pole angle from upright (with sensor noise)",
            )
            .display_unit("deg")
            .initially_from(&seen),
            Variable::real_output(
                "dtheta",
                DTHETA,
                Variability::Continuous,
                Some("rad/s"),
                "Measured pole angular velocity (with sensor noise)",
            )
            .display_unit("deg/s")
            .initially_from(&seen),
            Variable::real_output(
                "x",
                X,
                Variability::Continuous,
                Some("m"),
                "Measured cart position (with sensor noise)",
            )
            .initially_from(&seen),
            Variable::real_output(
                "dx",
                DX,
                Variability::Continuous,
                Some("m/s"),
                "Measured cart velocity (with sensor noise)",
            )
            .initially_from(&seen),
            Variable::real_output(
                "r",
                R,
                Variability::Discrete,
                None,
                "Reward: 0, or -1 when the true state has left the bounds",
            )
            .real_range(Some(-1.0), Some(0.0))
            .initially_from(&[]),
            Variable::output(
                "failed",
                FAILED,
                Variability::Discrete,
                VarType::Boolean { start: None },
                "The trial has failed",
            )
            .initially_from(&[]),
            Variable::output(
                "trial",
                TRIAL,
                Variability::Discrete,
                VarType::Integer { min: Some(1), max: None, start: None },
                "Trial number, 1 for the first",
            )
            .initially_from(&[]),
            Variable::output(
                "trial_steps",
                TRIAL_STEPS,
                Variability::Discrete,
                VarType::Integer { min: Some(0), max: None, start: None },
                "Steps taken in the current trial, the failing step included",
            )
            .initially_from(&[]),
            Variable::real_parameter("g", G, p.g, Some("m/s2"), "Gravitational acceleration")
                .real_range(Some(0.0), None),
            Variable::real_parameter("cart_mass", CART_MASS, p.cart_mass, Some("kg"), "Cart mass")
                .real_range(Some(0.0), None),
            Variable::real_parameter("pole_mass", POLE_MASS, p.pole_mass, Some("kg"), "Pole mass")
                .real_range(Some(0.0), None),
            Variable::real_parameter("half_length", HALF_LENGTH, p.half_length, Some("m"), "Half the pole length")
                .real_range(Some(0.0), None),
            Variable::real_parameter(
                "cart_friction",
                CART_FRICTION,
                p.cart_friction,
                None,
                "Friction coefficient of the cart on the track",
            )
            .real_range(Some(0.0), None),
            Variable::real_parameter(
                "pole_friction",
                POLE_FRICTION,
                p.pole_friction,
                None,
                "Friction coefficient of the pole on the cart",
            )
            .real_range(Some(0.0), None),
            Variable::real_parameter("theta_max", THETA_MAX, d.theta_max, Some("rad"), "Failure bound on |theta|")
                .display_unit("deg")
                .real_range(Some(0.0), None),
            Variable::real_parameter("x_max", X_MAX, d.x_max, Some("m"), "Failure bound on |x|")
                .real_range(Some(0.0), None),
            Variable::real_parameter(
                "theta_spread",
                THETA_SPREAD,
                d.theta_spread,
                Some("rad"),
                "Half-width of a uniform random offset of theta at each trial start",
            )
            .display_unit("deg")
            .real_range(Some(0.0), None),
            Variable::real_parameter(
                "max_step",
                MAX_STEP,
                d.max_step,
                Some("s"),
                "Longest RK4 substep inside one communication step",
            )
            .real_range(Some(0.0), None),
            Variable::real_parameter(
                "actuator_noise",
                ACTUATOR_NOISE,
                d.actuator_noise,
                None,
                "Relative amplitude of uniform noise on the applied force",
            )
            .real_range(Some(0.0), None),
            Variable::real_parameter(
                "sensor_noise",
                SENSOR_NOISE,
                d.sensor_noise,
                None,
                "Relative amplitude of uniform noise on each measured output",
            )
            .real_range(Some(0.0), None),
            Variable::integer_parameter(
                "seed",
                SEED,
                d.seed as i32,
                "Seed of trial starts (stream 0) and noise (stream 2)",
            )
            .integer_range(Some(0), None),
            work::max_substeps_parameter(MAX_SUBSTEPS),
        ];
        for v in &mut vars {
            if v.causality == fmi2_cs::Causality::Output {
                v.output_dependencies = Some(vec![]);
            }
        }
        vars
    }

    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        let config = CartPoleConfig::default();
        let mut s = Self {
            config,
            plant: CartPole::new(config),
            observed: State::zeros(),
            force: 0.0,
            max_substeps: work::DEFAULT_MAX_SUBSTEPS,
        };
        s.rebuild();
        Ok(s)
    }

    fn get_real(&self, vr: u32) -> f64 {
        let c = &self.config;
        match vr {
            vr::F => self.force,
            vr::THETA..=vr::DX => self.observed[(vr - vr::THETA) as usize],
            vr::R => self.plant.reward(),
            vr::G => c.params.g,
            vr::CART_MASS => c.params.cart_mass,
            vr::POLE_MASS => c.params.pole_mass,
            vr::HALF_LENGTH => c.params.half_length,
            vr::CART_FRICTION => c.params.cart_friction,
            vr::POLE_FRICTION => c.params.pole_friction,
            vr::THETA_MAX => c.theta_max,
            vr::X_MAX => c.x_max,
            vr::THETA_SPREAD => c.theta_spread,
            vr::MAX_STEP => c.max_step,
            vr::ACTUATOR_NOISE => c.actuator_noise,
            vr::SENSOR_NOISE => c.sensor_noise,
            _ => unreachable!("Real value reference {vr} is not in the table"),
        }
    }

    fn get_integer(&self, vr: u32) -> i32 {
        match vr {
            vr::TRIAL => self.plant.trial() as i32,
            vr::TRIAL_STEPS => self.plant.trial_steps().min(i32::MAX as u64) as i32,
            vr::SEED => self.config.seed as i32,
            vr::MAX_SUBSTEPS => self.max_substeps,
            _ => unreachable!("Integer value reference {vr} is not in the table"),
        }
    }

    fn get_boolean(&self, vr: u32) -> bool {
        assert_eq!(vr, vr::FAILED);
        self.plant.failed()
    }

    fn set_real(&mut self, vr: u32, v: f64) {
        let c = &mut self.config;
        match vr {
            vr::F => return self.force = v,
            vr::G => c.params.g = v,
            vr::CART_MASS => c.params.cart_mass = v,
            vr::POLE_MASS => c.params.pole_mass = v,
            vr::HALF_LENGTH => c.params.half_length = v,
            vr::CART_FRICTION => c.params.cart_friction = v,
            vr::POLE_FRICTION => c.params.pole_friction = v,
            vr::THETA_MAX => c.theta_max = v,
            vr::X_MAX => c.x_max = v,
            vr::THETA_SPREAD => c.theta_spread = v,
            vr::MAX_STEP => c.max_step = v,
            vr::ACTUATOR_NOISE => c.actuator_noise = v,
            vr::SENSOR_NOISE => c.sensor_noise = v,
            _ => unreachable!("Real value reference {vr} cannot be set"),
        }
        self.rebuild();
    }

    fn set_integer(&mut self, vr: u32, v: i32) {
        if vr == vr::MAX_SUBSTEPS {
            self.max_substeps = v; // min 1 is enforced by the layer
            return;
        }
        assert_eq!(vr, vr::SEED);
        self.config.seed = v as u64;
        self.rebuild();
    }

    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        self.config.validate()?;
        self.rebuild();
        Ok(())
    }

    fn check_step_work(&self, h: f64) -> Result<(), String> {
        let max_step = self.config.max_step;
        work::check_substeps(h, max_step, rk4::integration_substeps(h, max_step), self.max_substeps)
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepError> {
        let trial = self.plant.trial();
        self.plant.step(self.force, h).map_err(StepError::Error)?;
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
mod tests {
    use super::*;

    #[test]
    fn checked_in_model_description_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/CartPole.xml");
        fmi2_cs::xml::check_checked_in::<CartPoleSlave>(&path).unwrap();
    }
}
