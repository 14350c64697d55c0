//! Pendubot.fmu: the [`pendubot::Plant`] behind the FMI 2.0 Co-Simulation layer.
//!
//! Variables and their value references are listed in [`variables`]; README documents them.

use fmi2_cs::model::{units, work};
use fmi2_cs::{Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, VarType, Variability, Variable};
use pendubot::{Plant, PlantConfig, StepOutcome};
use serde::{Deserialize, Serialize};

/// Value references, unique across types.
pub mod vr {
    pub const TAU: u32 = 0;
    pub const Q1: u32 = 1;
    pub const DQ1: u32 = 2;
    pub const Q2: u32 = 3;
    pub const DQ2: u32 = 4;
    pub const R: u32 = 5;
    pub const FAILED: u32 = 6;
    pub const TRIAL: u32 = 7;
    pub const TRIAL_STEPS: u32 = 8;
    pub const THETA1: u32 = 10; // theta1..theta5 are 10..14
    pub const G: u32 = 15;
    pub const Q1_0: u32 = 16;
    pub const DQ1_0: u32 = 17;
    pub const Q2_0: u32 = 18;
    pub const DQ2_0: u32 = 19;
    pub const Q_SPREAD: u32 = 20;
    pub const DQ_SPREAD: u32 = 21;
    pub const Q1_MAX: u32 = 22;
    pub const Q2_MAX: u32 = 23;
    pub const MAX_STEP: u32 = 24;
    pub const RESET_ON_FAILURE: u32 = 25;
    pub const SEED: u32 = 26;
    pub const MAX_SUBSTEPS: u32 = 27;
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PendubotSlave {
    /// The parameters as last set; the plant is rebuilt from them until initialization ends.
    config: PlantConfig,
    plant: Plant,
    tau: f64,
    /// The bound on one fmi2DoStep's RK4 substeps ([`work`]).
    max_substeps: i32,
}

impl PendubotSlave {
    fn config_changed(&mut self) {
        // Parameters are fixed, so this only happens before the first step: the outputs seen in
        // Initialization Mode are those of trial 1 under the current parameters.
        self.plant = Plant::new(self.config.clone());
    }
}

const THETA_DOC: [&str; 5] = [
    "theta1 = m1 lc1^2 + m2 l1^2 + I1 (eq. 21)",
    "theta2 = m2 lc2^2 + I2 (eq. 21; printed 0.0306, the lab pendubot has 0.0106)",
    "theta3 = m2 l1 lc2 (eq. 21)",
    "theta4 = m1 lc1 + m2 l1 (eq. 21)",
    "theta5 = m2 lc2 (eq. 21)",
];
const THETA_NAMES: [&str; 5] = ["theta1", "theta2", "theta3", "theta4", "theta5"];

impl Model for PendubotSlave {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Pendubot",
            description: "Pendubot (two-link arm, torque on joint 1) balanced around upright, eq. 21 of the ADHDP(lambda) paper; \
                          trials restart from a seeded random state after leaving the failure box",
            version: env!("CARGO_PKG_VERSION"),
            author: "pendubot-adhdp",
            license: "MIT OR Apache-2.0",
            units: vec![
                units::rad(),
                units::rad_per_s(),
                units::newton_metre(),
                units::kg_m2(),
                units::kg_m(),
                units::m_per_s2(),
                units::second(),
            ],
            log_categories: vec![],
            default_step_size: 0.01,
            default_stop_time: Some(60.0),
        }
    }

    fn variables() -> Vec<Variable> {
        use vr::*;
        let start = PlantConfig::default();
        let angle = |name, vr, description| {
            Variable::real_output(name, vr, Variability::Continuous, Some("rad"), description).display_unit("deg")
        };
        let speed = |name, vr, description| {
            Variable::real_output(name, vr, Variability::Continuous, Some("rad/s"), description).display_unit("deg/s")
        };
        let box_deps = [Q1_0, Q2_0, Q_SPREAD, SEED, Q1_MAX, Q2_MAX];
        let mut vars = vec![
            Variable::real_input("tau", TAU, 0.0, Some("N.m"), "Torque on joint 1, held constant over the step"),
            angle("q1", Q1, "Angle of link 1 from upright").initially_from(&[Q1_0, Q_SPREAD, SEED]),
            speed("dq1", DQ1, "Angular velocity of link 1").initially_from(&[DQ1_0, DQ_SPREAD, SEED]),
            angle("q2", Q2, "Angle of link 2 relative to link 1").initially_from(&[Q2_0, Q_SPREAD, SEED]),
            speed("dq2", DQ2, "Angular velocity of link 2 relative to link 1")
                .initially_from(&[DQ2_0, DQ_SPREAD, SEED]),
            Variable::real_output(
                "r",
                R,
                Variability::Discrete,
                None,
                "Reward (eq. 22): 0 inside the failure box, -1 outside",
            )
            .real_range(Some(-1.0), Some(0.0))
            .initially_from(&box_deps),
            Variable::output(
                "failed",
                FAILED,
                Variability::Discrete,
                VarType::Boolean { start: None },
                "The state is outside the failure box: the trial has failed",
            )
            .initially_from(&box_deps),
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
        ];
        for (i, ((name, doc), unit)) in
            THETA_NAMES.iter().zip(THETA_DOC).zip(["kg.m2", "kg.m2", "kg.m2", "kg.m", "kg.m"]).enumerate()
        {
            vars.push(
                Variable::real_parameter(name, THETA1 + i as u32, start.params.theta[i], Some(unit), doc)
                    .real_range(Some(0.0), None),
            );
        }
        let c = &start.start;
        vars.extend([
            Variable::real_parameter("g", G, start.params.g, Some("m/s2"), "Gravitational acceleration").real_range(Some(0.0), None),
            Variable::real_parameter("q1_0", Q1_0, c.centre[0], Some("rad"), "Centre of q1 at each trial start").display_unit("deg"),
            Variable::real_parameter("dq1_0", DQ1_0, c.centre[1], Some("rad/s"), "Centre of dq1 at each trial start").display_unit("deg/s"),
            Variable::real_parameter("q2_0", Q2_0, c.centre[2], Some("rad"), "Centre of q2 at each trial start").display_unit("deg"),
            Variable::real_parameter("dq2_0", DQ2_0, c.centre[3], Some("rad/s"), "Centre of dq2 at each trial start").display_unit("deg/s"),
            Variable::real_parameter("q_spread", Q_SPREAD, c.q_spread, Some("rad"), "Half-width of the uniform random offset added to q1 and q2 at each trial start")
                .display_unit("deg")
                .real_range(Some(0.0), None),
            Variable::real_parameter("dq_spread", DQ_SPREAD, c.dq_spread, Some("rad/s"), "Half-width of the uniform random offset added to dq1 and dq2 at each trial start")
                .display_unit("deg/s")
                .real_range(Some(0.0), None),
            Variable::real_parameter("q1_max", Q1_MAX, start.failure.q1_max, Some("rad"), "Failure bound: a trial fails when |q1| >= q1_max")
                .display_unit("deg")
                .real_range(Some(0.0), None),
            Variable::real_parameter("q2_max", Q2_MAX, start.failure.q2_max, Some("rad"), "Failure bound: a trial fails when |q2| >= q2_max")
                .display_unit("deg")
                .real_range(Some(0.0), None),
            Variable::real_parameter("max_step", MAX_STEP, start.max_step, Some("s"), "Longest RK4 substep inside one communication step")
                .display_unit("ms")
                .real_range(Some(0.0), None),
            Variable::boolean_parameter(
                "reset_on_failure",
                RESET_ON_FAILURE,
                start.reset_on_failure,
                "After a failed step, the next step starts a new trial from a fresh random state instead of integrating",
            ),
            Variable::integer_parameter("seed", SEED, start.seed as i32, "Seed of the trial-start random stream (ChaCha8)").integer_range(Some(0), None),
            work::max_substeps_parameter(MAX_SUBSTEPS),
        ]);
        for v in &mut vars {
            if v.causality == fmi2_cs::Causality::Output {
                // Outputs change only in fmi2DoStep: no direct feedthrough from tau.
                v.output_dependencies = Some(vec![]);
            }
        }
        vars
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        let config = PlantConfig::default();
        Ok(Self { plant: Plant::new(config.clone()), config, tau: 0.0, max_substeps: work::DEFAULT_MAX_SUBSTEPS })
    }

    fn get_real(&self, vr: u32) -> f64 {
        let x = self.plant.state();
        let c = &self.config;
        match vr {
            vr::TAU => self.tau,
            vr::Q1 => x[0],
            vr::DQ1 => x[1],
            vr::Q2 => x[2],
            vr::DQ2 => x[3],
            vr::R => self.plant.reward(),
            vr::THETA1..=14 => c.params.theta[(vr - vr::THETA1) as usize],
            vr::G => c.params.g,
            vr::Q1_0 => c.start.centre[0],
            vr::DQ1_0 => c.start.centre[1],
            vr::Q2_0 => c.start.centre[2],
            vr::DQ2_0 => c.start.centre[3],
            vr::Q_SPREAD => c.start.q_spread,
            vr::DQ_SPREAD => c.start.dq_spread,
            vr::Q1_MAX => c.failure.q1_max,
            vr::Q2_MAX => c.failure.q2_max,
            vr::MAX_STEP => c.max_step,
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
        match vr {
            vr::FAILED => self.plant.failed(),
            vr::RESET_ON_FAILURE => self.config.reset_on_failure,
            _ => unreachable!("Boolean value reference {vr} is not in the table"),
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) {
        let c = &mut self.config;
        match vr {
            vr::TAU => return self.tau = value,
            vr::THETA1..=14 => c.params.theta[(vr - vr::THETA1) as usize] = value,
            vr::G => c.params.g = value,
            vr::Q1_0 => c.start.centre[0] = value,
            vr::DQ1_0 => c.start.centre[1] = value,
            vr::Q2_0 => c.start.centre[2] = value,
            vr::DQ2_0 => c.start.centre[3] = value,
            vr::Q_SPREAD => c.start.q_spread = value,
            vr::DQ_SPREAD => c.start.dq_spread = value,
            vr::Q1_MAX => c.failure.q1_max = value,
            vr::Q2_MAX => c.failure.q2_max = value,
            vr::MAX_STEP => c.max_step = value,
            _ => unreachable!("Real value reference {vr} cannot be set"),
        }
        self.config_changed();
    }

    fn set_integer(&mut self, vr: u32, value: i32) {
        if vr == vr::MAX_SUBSTEPS {
            self.max_substeps = value; // min 1 is enforced by the layer
            return;
        }
        assert_eq!(vr, vr::SEED, "only the seed and max_substeps are settable Integers");
        self.config.seed = value as u64; // min 0 is enforced by the layer
        self.config_changed();
    }

    fn set_boolean(&mut self, vr: u32, value: bool) {
        assert_eq!(vr, vr::RESET_ON_FAILURE, "only reset_on_failure is a settable Boolean");
        self.config.reset_on_failure = value;
        self.config_changed();
    }

    fn exit_initialization(&mut self, _experiment: &Experiment, log: &Log) -> Result<(), String> {
        self.config.validate()?;
        self.config_changed();
        let x = self.plant.state();
        log.event(&format!(
            "trial 1 starts at q1 = {:.6} rad, dq1 = {:.6} rad/s, q2 = {:.6} rad, dq2 = {:.6} rad/s",
            x[0], x[1], x[2], x[3]
        ));
        Ok(())
    }

    fn check_step_work(&self, h: f64) -> Result<(), String> {
        let max_step = self.config.max_step;
        work::check_substeps(h, max_step, rk4::integration_substeps(h, max_step), self.max_substeps)
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepError> {
        let outcome = self.plant.step(self.tau, h).map_err(|e| StepError::Error(e.to_string()))?;
        if log.enabled(fmi2_cs::log::EVENTS) {
            match outcome {
                StepOutcome::Failed => log.event(&format!(
                    "trial {} failed after {} steps at t = {}",
                    self.plant.trial(),
                    self.plant.trial_steps(),
                    t + h
                )),
                StepOutcome::Restarted => {
                    let x = self.plant.state();
                    log.event(&format!(
                        "trial {} starts at t = {} from q1 = {:.6} rad, q2 = {:.6} rad",
                        self.plant.trial(),
                        t + h,
                        x[0],
                        x[2]
                    ))
                }
                StepOutcome::Inside => {}
            }
        }
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        if self.plant.config() != &self.config {
            return Err("the plant's parameters differ from the FMU's parameters".into());
        }
        if !self.tau.is_finite() || !self.plant.state().iter().all(|v| v.is_finite()) {
            return Err("the state holds non-finite values".into());
        }
        Ok(())
    }
}

fmi2_cs::export_fmi2!(PendubotSlave);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checked_in_model_description_is_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/Pendubot.xml");
        fmi2_cs::xml::check_checked_in::<PendubotSlave>(&path).unwrap();
    }
}
