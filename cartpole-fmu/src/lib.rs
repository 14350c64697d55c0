//! CartPole.fmu: the [`cartpole::CartPole`] behind the FMI layer ([`fmu_common::PlantSlave`]), for
//! Co-Simulation and Model Exchange. Trials restart on the step after a failure (as Pendubot.fmu
//! with reset_on_failure), so the learner's validation runs through the same FMUs and master as the
//! pendubot.
//!
//! [`CartPole`] declares what is the cart-pole's own; docs/cartpole-fmu.md lists every variable
//! (generated from the table).

use cartpole::CartPoleConfig;
use fmi_layer::model::work;
use fmu_common::{DefaultExperiment, Margin, PlantDeclaration, PlantVariable, StateSignal};

/// The cart-pole's declaration.
#[derive(Clone, Debug)]
pub struct CartPole;

/// The instance type the FMU exports.
pub type CartPoleSlave = fmu_common::PlantSlave<CartPole>;
type Variable = PlantVariable<CartPole>;

/// A Real parameter with minimum 0.
fn param(name: &'static str, start: f64, unit: Option<&'static str>, doc: &str) -> Variable {
    Variable::real_parameter(name, 0, start, doc).unit(unit).real_range(Some(0.0), None)
}

/// A Real parameter that must be > 0: FMI declares inclusive bounds only, so no bound is declared
/// and the description says it.
fn positive(name: &'static str, start: f64, unit: Option<&'static str>, doc: &str) -> Variable {
    Variable::real_parameter(name, 0, start, format!("{doc}; > 0")).unit(unit)
}

const ACCELERATION: &[&str] = &["theta", "dtheta", "dx", "F"];

impl PlantDeclaration for CartPole {
    type Plant = cartpole::CartPole;
    const MODEL_IDENTIFIER: &'static str = "CartPole";
    const DESCRIPTION: &'static str = "Cart-pole of Barto, Sutton & Anderson (1983) with friction, as Si & Wang \
        (2001) used it for ADHDP; trials restart at zero after |theta| > 12 deg or |x| > 2.4 m; optional actuator and \
        sensor noise";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { step_size: 0.02, stop_time: Some(120.0) };
    const INPUT: (&'static str, &'static str, &'static str) =
        ("F", "N", "Force on the cart, held constant over the step");
    #[rustfmt::skip]
    const STATES: [StateSignal; 4] = [
        StateSignal { name: "theta", unit: "rad", display_unit: Some("deg"), description: "Measured pole angle from upright (with sensor noise)", quantity: "the true pole angle from upright (Model Exchange state)", start_from: START_FROM, derivative: "der(theta)", derivative_unit: "rad/s", derivative_depends: &["dtheta"] },
        StateSignal { name: "dtheta", unit: "rad/s", display_unit: Some("deg/s"), description: "Measured pole angular velocity (with sensor noise)", quantity: "the true pole angular velocity (Model Exchange state)", start_from: START_FROM, derivative: "der(dtheta)", derivative_unit: "rad/s2", derivative_depends: ACCELERATION },
        StateSignal { name: "x", unit: "m", display_unit: None, description: "Measured cart position (with sensor noise)", quantity: "the true cart position (Model Exchange state)", start_from: START_FROM, derivative: "der(x)", derivative_unit: "m/s", derivative_depends: &["dx"] },
        StateSignal { name: "dx", unit: "m/s", display_unit: None, description: "Measured cart velocity (with sensor noise)", quantity: "the true cart velocity (Model Exchange state)", start_from: START_FROM, derivative: "der(dx)", derivative_unit: "m/s2", derivative_depends: ACCELERATION },
    ];
    const TRIAL_DOCS: [&'static str; 2] =
        ["Reward: 0, or -1 when the true state has left the bounds", "The trial has failed"];
    const TRIAL_FROM: &'static [&'static str] = &[];
    // The cart's Coulomb friction switches with the sign of dx without an event indicator: at
    // 5e-4 N it is far below a solver's error control, and an indicator dx would start every trial
    // at exactly 0.
    #[rustfmt::skip]
    const MARGINS: [Margin<CartPoleConfig>; 2] = [
        Margin { name: "margin_theta", unit: "rad", display_unit: Some("deg"), description: "theta_max - |theta| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)", depends: "theta", value: |c, x| c.theta_max - x[0].abs() },
        Margin { name: "margin_x", unit: "m", display_unit: None, description: "x_max - |x| of the true state; the trial fails where it falls below 0 (the event indicator of Model Exchange)", depends: "x", value: |c, x| c.x_max - x[2].abs() },
    ];

    fn parameters() -> Vec<Variable> {
        let d = CartPoleConfig::default();
        let p = d.params;
        let substep = format!("Longest RK4 substep inside one communication step ({})", work::SUBSTEP_RULE);
        #[rustfmt::skip]
        let vars = vec![
            param("g", p.g, Some("m/s2"), "Gravitational acceleration").bind(|s| s.config.params.g, |s, v| s.config.params.g = v),
            positive("cart_mass", p.cart_mass, Some("kg"), "Cart mass").bind(|s| s.config.params.cart_mass, |s, v| s.config.params.cart_mass = v),
            positive("pole_mass", p.pole_mass, Some("kg"), "Pole mass").bind(|s| s.config.params.pole_mass, |s, v| s.config.params.pole_mass = v),
            positive("half_length", p.half_length, Some("m"), "Half the pole length").bind(|s| s.config.params.half_length, |s, v| s.config.params.half_length = v),
            param("cart_friction", p.cart_friction, None, "Friction coefficient of the cart on the track").bind(|s| s.config.params.cart_friction, |s, v| s.config.params.cart_friction = v),
            param("pole_friction", p.pole_friction, None, "Friction coefficient of the pole on the cart").bind(|s| s.config.params.pole_friction, |s, v| s.config.params.pole_friction = v),
            positive("theta_max", d.theta_max, Some("rad"), "Failure bound on |theta|").display_unit("deg").bind(|s| s.config.theta_max, |s, v| s.config.theta_max = v),
            positive("x_max", d.x_max, Some("m"), "Failure bound on |x|").bind(|s| s.config.x_max, |s, v| s.config.x_max = v),
            param("theta_spread", d.theta_spread, Some("rad"), "Half-width of a uniform random offset of theta at each trial start").display_unit("deg").bind(|s| s.config.theta_spread, |s, v| s.config.theta_spread = v),
            positive("max_step", d.max_step, Some("s"), &substep).bind(|s| s.config.max_step, |s, v| s.config.max_step = v),
            param("actuator_noise", d.actuator_noise, None, "Relative amplitude of uniform noise on the applied force").bind(|s| s.config.actuator_noise, |s, v| s.config.actuator_noise = v),
            param("sensor_noise", d.sensor_noise, None, "Relative amplitude of uniform noise on each measured output").bind(|s| s.config.sensor_noise, |s, v| s.config.sensor_noise = v),
            Variable::integer_parameter("seed", 0, d.seed as i32, "Seed of trial starts (stream 0) and noise (stream 2)")
                .integer_range(Some(0), None)
                .bind(|s| s.config.seed as i32, |s, v| s.config.seed = v as u64),
        ];
        vars
    }

    /// Noise is drawn once per communication step, and Model Exchange has none.
    fn check_interface(c: &CartPoleConfig, model_exchange: bool) -> Result<(), String> {
        if model_exchange && (c.actuator_noise != 0.0 || c.sensor_noise != 0.0) {
            return Err(format!(
                "actuator_noise = {} and sensor_noise = {} must be 0 under Model Exchange: noise is drawn once \
                 per communication step, and Model Exchange has none",
                c.actuator_noise, c.sensor_noise
            ));
        }
        Ok(())
    }

    fn sensor_noise(c: &CartPoleConfig) -> f64 {
        c.sensor_noise
    }
}

/// The parameters the measured outputs start from.
const START_FROM: &[&str] = &["theta_spread", "seed", "sensor_noise"];

fmi_layer::export_fmi2!(CartPoleSlave);
fmi_layer::export_fmi3!(CartPoleSlave);

#[cfg(test)]
fmi_layer::model_test!(CartPoleSlave, "CartPole", "cartpole-fmu");
