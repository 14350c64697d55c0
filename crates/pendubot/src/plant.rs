//! The plant as the experiment sees it: trials that start from a seeded random state, end when the
//! state leaves the failure box, and (optionally) restart on the next step.

use serde::{Deserialize, Serialize};

use simkit::{Progress, StepOutcome, TrialPlant, Trials};

use crate::dynamics::{PendubotParams, State};
use crate::trial::{StartDistribution, TrialRng};

/// The box outside which a trial has failed (eq. 22): |q1| < q1_max and |q2| < q2_max.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FailureBox {
    /// rad; the paper's 40 degrees.
    pub q1_max: f64,
    /// rad; the paper's 12 degrees.
    pub q2_max: f64,
}

impl Default for FailureBox {
    fn default() -> Self {
        Self { q1_max: 40f64.to_radians(), q2_max: 12f64.to_radians() }
    }
}

impl FailureBox {
    /// Strictly inside the box (the paper's open inequalities).
    pub fn contains(&self, x: &State) -> bool {
        x[0].abs() < self.q1_max && x[2].abs() < self.q2_max
    }

    /// Eq. 22: 0 inside the box, -1 outside.
    pub fn reward(&self, x: &State) -> f64 {
        if self.contains(x) { 0.0 } else { -1.0 }
    }
}

/// Everything that defines a plant run. Each field is a parameter of the FMU.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantConfig {
    pub params: PendubotParams,
    pub failure: FailureBox,
    pub start: StartDistribution,
    /// Longest RK4 substep inside one communication step (s). The default, 2.5 ms (four substeps
    /// of a 10 ms step), keeps the angles within 2.1e-8 rad of a DOP853 reference at 1e-12 over 1 s
    /// of switching torque: far inside the 1e-6 rad the plant is tested to, at under half the work
    /// of 1 ms, whose 5.5e-10 rad no learner or controller here can tell apart.
    pub max_step: f64,
    /// Start a new trial on the step after a failure.
    pub reset_on_failure: bool,
    /// Seed of the trial-start stream.
    pub seed: u64,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            params: PendubotParams::PAPER,
            failure: FailureBox::default(),
            start: StartDistribution::default(),
            max_step: 2.5e-3,
            reset_on_failure: true,
            seed: 0,
        }
    }
}

impl PlantConfig {
    /// Checks every parameter; the message names the parameter and its allowed range.
    pub fn validate(&self) -> Result<(), String> {
        self.params.validate()?;
        let FailureBox { q1_max, q2_max } = self.failure;
        for (name, v) in [("q1_max", q1_max), ("q2_max", q2_max)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v} must be finite and > 0 (rad)"));
            }
        }
        if !(self.max_step.is_finite() && self.max_step > 0.0) {
            return Err(format!("max_step = {} must be finite and > 0 (s)", self.max_step));
        }
        let s = &self.start;
        for (name, v) in [("q_spread", s.q_spread), ("dq_spread", s.dq_spread)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} must be finite and >= 0"));
            }
        }
        for (name, v) in [("q1_0", s.centre[0]), ("dq1_0", s.centre[1]), ("q2_0", s.centre[2]), ("dq2_0", s.centre[3])]
        {
            if !v.is_finite() {
                return Err(format!("{name} = {v} must be finite"));
            }
        }
        // Every start must lie inside the box, or a trial would fail before its first step.
        for (centre, max, names) in
            [(s.centre[0], q1_max, "|q1_0| + q_spread < q1_max"), (s.centre[2], q2_max, "|q2_0| + q_spread < q2_max")]
        {
            if centre.abs() + s.q_spread >= max {
                return Err(format!(
                    "start states must lie inside the failure box: {names} is violated ({} + {} >= {max} rad)",
                    centre.abs(),
                    s.q_spread
                ));
            }
        }
        Ok(())
    }
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PlantError {
    #[error("the state became non-finite after integrating torque {tau} N.m over {h} s; the previous state is kept")]
    NonFinite { tau: f64, h: f64 },
    #[error("step size h = {0} s must be finite and > 0")]
    BadStep(f64),
}

/// A pendubot run: the current state, the trial counter and the trial-start stream.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    config: PlantConfig,
    rng: TrialRng,
    progress: Progress,
}

impl Plant {
    /// [`TrialPlant::step`] with its error typed.
    ///
    /// After a failed step with `reset_on_failure`, the next call starts a new trial instead of
    /// integrating: the new start state is the output at the end of that interval, and `tau` is
    /// ignored (it was computed for the failed state). Without `reset_on_failure` the plant keeps
    /// integrating and `failed` tracks whether the state is outside the box.
    pub fn step(&mut self, tau: f64, h: f64) -> Result<StepOutcome, PlantError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::BadStep(h));
        }
        if self.failed() && self.config.reset_on_failure {
            self.start_next_trial();
            return Ok(StepOutcome::Restarted);
        }
        let params = &self.config.params;
        let next = simkit::rk4::integrate(|x| params.derivative(x, tau), &self.progress.state, h, self.config.max_step);
        if !next.iter().all(|v| v.is_finite()) {
            return Err(PlantError::NonFinite { tau, h });
        }
        Ok(self.advance_to(next))
    }
}

impl TrialPlant for Plant {
    type Config = PlantConfig;

    fn new(config: PlantConfig) -> Self {
        let mut rng = TrialRng::from_seed(config.seed);
        let state = rng.draw(&config.start);
        let trials = Trials::first(!config.failure.contains(&state));
        Self { config, rng, progress: Progress { state, trials } }
    }
    simkit::trial_plant_accessors!();
    fn outside(&self) -> bool {
        !self.config.failure.contains(&self.progress.state)
    }
    fn restarts_on_failure(&self) -> bool {
        self.config.reset_on_failure
    }
    fn step(&mut self, tau: f64, h: f64) -> Result<StepOutcome, String> {
        Plant::step(self, tau, h).map_err(|e| e.to_string())
    }
    fn start_next_trial(&mut self) {
        self.progress.state = self.rng.draw(&self.config.start);
        self.progress.trials.next(self.outside());
    }
    /// Eq. 22 for the current state.
    fn reward(&self) -> f64 {
        self.config.failure.reward(&self.progress.state)
    }
    fn derivative(&self, tau: f64) -> State {
        self.config.params.derivative(&self.progress.state, tau)
    }
    fn jacobian(&self, tau: f64) -> nalgebra::Matrix4x5<f64> {
        self.config.params.jacobian(&self.progress.state, tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_config_is_valid_and_starts_inside() {
        let cfg = PlantConfig::default();
        cfg.validate().unwrap();
        let p = Plant::new(cfg);
        assert_eq!(p.trial(), 1);
        assert!(!p.failed());
        assert_eq!(p.reward(), 0.0);
    }

    #[test]
    fn reward_box_is_open() {
        let b = FailureBox::default();
        assert_eq!(b.reward(&State::new(0.6981, 0.0, 0.2094, 0.0)), 0.0);
        assert_eq!(b.reward(&State::new(40f64.to_radians(), 0.0, 0.0, 0.0)), -1.0);
        assert_eq!(b.reward(&State::new(0.0, 0.0, -12f64.to_radians(), 0.0)), -1.0);
        assert_eq!(b.reward(&State::new(0.0, 100.0, 0.0, -100.0)), 0.0);
    }

    #[test]
    fn failure_then_restart_without_integrating() {
        let mut p = Plant::new(PlantConfig { seed: 3, ..PlantConfig::default() });
        let mut steps = 0;
        // Constant torque topples the arm.
        while p.step(0.5, 0.01).unwrap() != StepOutcome::Failed {
            steps += 1;
            assert!(steps < 10_000);
        }
        assert_eq!(p.trial_steps(), steps + 1);
        assert_eq!(p.reward(), -1.0);
        let fresh = {
            let mut rng = TrialRng::from_seed(3);
            rng.draw(&p.config().start);
            rng.draw(&p.config().start)
        };
        assert_eq!(p.step(123.0, 0.01).unwrap(), StepOutcome::Restarted);
        assert_eq!(p.trial(), 2);
        assert_eq!(p.trial_steps(), 0);
        assert_eq!(*p.state(), fresh, "second trial starts from the second draw, torque ignored");
    }

    #[test]
    fn without_reset_the_plant_keeps_integrating() {
        let mut p = Plant::new(PlantConfig { reset_on_failure: false, ..PlantConfig::default() });
        while p.step(0.5, 0.01).unwrap() != StepOutcome::Failed {}
        let before = *p.state();
        assert_eq!(p.step(0.5, 0.01).unwrap(), StepOutcome::Failed);
        assert_ne!(*p.state(), before);
        assert_eq!(p.trial(), 1);
    }

    #[test]
    fn invalid_configs_name_the_parameter() {
        let mut c = PlantConfig::default();
        c.start.q_spread = 13f64.to_radians();
        assert!(c.validate().unwrap_err().contains("q2_max"));
        let c = PlantConfig { max_step: 0.0, ..Default::default() };
        assert!(c.validate().unwrap_err().contains("max_step"));
        let mut c = PlantConfig::default();
        c.failure.q1_max = -1.0;
        assert!(c.validate().unwrap_err().contains("q1_max"));
    }

    #[test]
    fn non_finite_result_keeps_the_previous_state() {
        let mut p = Plant::new(PlantConfig::default());
        let before = p.clone();
        assert!(matches!(p.step(f64::MAX, 0.01), Err(PlantError::NonFinite { .. })));
        assert_eq!(p, before);
        assert_eq!(p.step(0.0, -0.01), Err(PlantError::BadStep(-0.01)));
    }
}
