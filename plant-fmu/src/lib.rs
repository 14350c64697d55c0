//! Pendubot.fmu: the [`pendubot::Plant`] behind the FMI 2.0 layer, for Co-Simulation (its own RK4
//! inside fmi2DoStep) and Model Exchange (the host's solver; the failure box as event indicators,
//! trial restarts as events, [`fmu_common::TrialEvents`]).
//!
//! [`PendubotSlave::variables`] declares every variable once, with its access; docs/pendubot-fmu.md
//! lists them (generated from this table).

use fmi_layer::model::work;
use fmi_layer::{
    Causality, EventUpdate, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, Variability,
};
use fmu_common::{TrialEvent, TrialEvents};
use pendubot::{Centre, Plant, PlantConfig, State, StepOutcome, Theta};
use serde::{Deserialize, Serialize};

type Variable = fmi_layer::Variable<PendubotSlave>;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PendubotSlave {
    /// The parameters as last set; the plant is rebuilt from them until initialization ends.
    config: PlantConfig,
    plant: Plant,
    tau: f64,
    /// The `restart` input ([`fmu_common::restart_input`]).
    restart: bool,
    /// The bound on one fmi2DoStep's RK4 substeps ([`work`]).
    max_substeps: i32,
    /// Model Exchange: seconds from a failure to the next trial's start.
    restart_delay: f64,
    /// Model Exchange: the pending restart and the `restart` input's last value.
    events: TrialEvents,
}

const THETA_DOC: [(&str, &str); 5] = [
    ("theta1 = m1 lc1^2 + m2 l1^2 + I1 (eq. 21); > 0, and theta1 theta2 > theta3^2", "kg.m2"),
    (
        "theta2 = m2 lc2^2 + I2 (eq. 21; printed 0.0306, the lab pendubot has 0.0106); > 0, and theta1 theta2 > theta3^2",
        "kg.m2",
    ),
    ("theta3 = m2 l1 lc2 (eq. 21); theta1 theta2 > theta3^2", "kg.m2"),
    ("theta4 = m1 lc1 + m2 l1 (eq. 21)", "kg.m"),
    ("theta5 = m2 lc2 (eq. 21)", "kg.m"),
];

const STATE: [(&str, &str, &str); 4] = [
    ("q1", "rad", "Angle of link 1 from upright"),
    ("dq1", "rad/s", "Angular velocity of link 1"),
    ("q2", "rad", "Angle of link 2 relative to link 1"),
    ("dq2", "rad/s", "Angular velocity of link 2 relative to link 1"),
];

/// The state derivatives, at value references DER_VR .. DER_VR + 3, in the state's order.
const DERIVATIVES: [&str; 4] = ["der(q1)", "der(dq1)", "der(q2)", "der(dq2)"];
const DER_UNITS: [&str; 4] = ["rad/s", "rad/s2", "rad/s", "rad/s2"];
const DER_VR: u32 = 28;
/// Value references of the continuous states (the state outputs) and of the torque input.
const STATE_VR: u32 = 1;
const TAU_VR: u32 = 0;
const LAYOUT: fmu_common::PlantLayout =
    fmu_common::PlantLayout { state_vr: STATE_VR, derivative_vr: DER_VR, input_vr: TAU_VR };

/// The display unit of an angle or a speed.
fn display(unit: &str) -> &'static str {
    if unit == "rad" { "deg" } else { "deg/s" }
}

impl Model for PendubotSlave {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Pendubot",
            description: "Pendubot (two-link arm, torque on joint 1) balanced around upright, eq. 21 of the \
                          ADHDP(lambda) paper; trials restart from a seeded random state after leaving the failure box",
            version: env!("CARGO_PKG_VERSION"),
            author: "pendubot-adhdp",
            license: "MIT OR Apache-2.0",
            units: fmu_common::units::all(),
            log_categories: vec![],
            default_step_size: 0.01,
            default_stop_time: Some(60.0),
        }
    }

    fn variables() -> Vec<Variable> {
        let start = PlantConfig::default();
        let c = start.start;
        let in_box = ["q1_0", "q2_0", "q_spread", "seed", "q1_max", "q2_max"];
        let mut vars = vec![
            Variable::real_input("tau", TAU_VR, 0.0, Some("N.m"), "Torque on joint 1, held constant over the step")
                .bind(|s| s.tau, |s, v| s.tau = v),
        ];
        for (i, (name, unit, doc)) in STATE.into_iter().enumerate() {
            let from = [Centre::NAMES[i], if i % 2 == 0 { "q_spread" } else { "dq_spread" }, "seed"];
            vars.push(
                Variable::real_output(name, STATE_VR + i as u32, Variability::Continuous, Some(unit), doc)
                    .display_unit(display(unit))
                    .initially_from(&from)
                    .read(move |s| s.plant.state()[i]),
            );
        }
        let docs = [
            "Reward (eq. 22): 0 inside the failure box, -1 outside",
            "The state is outside the failure box: the trial has failed",
        ];
        vars.extend(fmu_common::trial_outputs(5, docs, &in_box, |s: &Self| s.plant.trials()));
        vars.push(fmu_common::restart_input(9, |s: &Self| s.restart, |s, v| s.restart = v));
        for (i, (name, _, doc)) in STATE.into_iter().enumerate() {
            let depends: &[&'static str] = match i {
                0 => &["dq1"],
                2 => &["dq2"],
                _ => &["q1", "dq1", "q2", "dq2", "tau"],
            };
            vars.push(
                Variable::state_derivative(
                    DERIVATIVES[i],
                    DER_VR + i as u32,
                    name,
                    Some(DER_UNITS[i]),
                    format!("Time derivative of {}: {}", name, doc.to_lowercase()),
                )
                .depends_on_inputs(depends)
                .read(move |s| s.plant.config().params.derivative(s.plant.state(), s.tau)[i]),
            );
        }
        // The failure box as event indicators, positive inside: q1_max - |q1| and q2_max - |q2|.
        vars.extend([
            Variable::event_indicator("margin_q1", 33, Some("rad"), "q1_max - |q1|: how far q1 is inside its failure bound; the trial fails where it reaches 0 (the event indicator of Model Exchange)")
                .display_unit("deg")
                .depends_on_inputs(&["q1"])
                .read(|s| s.config.failure.q1_max - s.plant.state()[0].abs()),
            Variable::event_indicator("margin_q2", 34, Some("rad"), "q2_max - |q2|: how far q2 is inside its failure bound; the trial fails where it reaches 0 (the event indicator of Model Exchange)")
                .display_unit("deg")
                .depends_on_inputs(&["q2"])
                .read(|s| s.config.failure.q2_max - s.plant.state()[2].abs()),
        ]);
        for (i, (doc, unit)) in THETA_DOC.into_iter().enumerate() {
            vars.push(
                Variable::real_parameter(Theta::NAMES[i], 10 + i as u32, start.params.theta[i], Some(unit), doc)
                    // theta1 and theta2 are > 0: FMI declares inclusive bounds only, the description says it.
                    .real_range((i >= 2).then_some(0.0), None)
                    .bind(move |s| s.config.params.theta[i], move |s, v| s.config.params.theta[i] = v),
            );
        }
        vars.push(
            Variable::real_parameter("g", 15, start.params.g, Some("m/s2"), "Gravitational acceleration")
                .real_range(Some(0.0), None)
                .bind(|s| s.config.params.g, |s, v| s.config.params.g = v),
        );
        for (i, (_, unit, _)) in STATE.into_iter().enumerate() {
            let doc = format!("Centre of {} at each trial start", STATE[i].0);
            vars.push(
                Variable::real_parameter(Centre::NAMES[i], 16 + i as u32, c.centre[i], Some(unit), doc)
                    .display_unit(display(unit))
                    .bind(move |s| s.config.start.centre[i], move |s, v| s.config.start.centre[i] = v),
            );
        }
        vars.extend([
            Variable::real_parameter("q_spread", 20, c.q_spread, Some("rad"), "Half-width of the uniform random offset added to q1 and q2 at each trial start")
                .display_unit("deg")
                .real_range(Some(0.0), None)
                .bind(|s| s.config.start.q_spread, |s, v| s.config.start.q_spread = v),
            Variable::real_parameter("dq_spread", 21, c.dq_spread, Some("rad/s"), "Half-width of the uniform random offset added to dq1 and dq2 at each trial start")
                .display_unit("deg/s")
                .real_range(Some(0.0), None)
                .bind(|s| s.config.start.dq_spread, |s, v| s.config.start.dq_spread = v),
            Variable::real_parameter("q1_max", 22, start.failure.q1_max, Some("rad"), "Failure bound: a trial fails when |q1| >= q1_max; > 0")
                .display_unit("deg")
                .bind(|s| s.config.failure.q1_max, |s, v| s.config.failure.q1_max = v),
            Variable::real_parameter("q2_max", 23, start.failure.q2_max, Some("rad"), "Failure bound: a trial fails when |q2| >= q2_max; > 0")
                .display_unit("deg")
                .bind(|s| s.config.failure.q2_max, |s, v| s.config.failure.q2_max = v),
            Variable::real_parameter("max_step", 24, start.max_step, Some("s"), format!("Longest RK4 substep inside one communication step; > 0 ({})", work::SUBSTEP_RULE))
                .display_unit("ms")
                .bind(|s| s.config.max_step, |s, v| s.config.max_step = v),
            Variable::boolean_parameter("reset_on_failure", 25, start.reset_on_failure, "After a failed step, the next step starts a new trial from a fresh random state instead of integrating")
                .bind(|s| s.config.reset_on_failure, |s, v| s.config.reset_on_failure = v),
            Variable::integer_parameter("seed", 26, start.seed as i32, "Seed of the trial-start random stream (ChaCha8)")
                .integer_range(Some(0), None)
                .bind(|s| s.config.seed as i32, |s, v| s.config.seed = v as u64),
            work::max_substeps_parameter::<Self>(27).bind(|s| s.max_substeps, |s, v| s.max_substeps = v),
            fmu_common::restart_delay_parameter(32, |s: &Self| s.restart_delay, |s, v| s.restart_delay = v),
        ]);
        for v in &mut vars {
            if v.causality == Causality::Output {
                // Outputs change only in fmi2DoStep: no direct feedthrough from tau.
                v.output_dependencies = Some(vec![]);
            }
        }
        vars
    }

    fn instantiate(_ctx: &InstantiateContext) -> Result<Self, String> {
        let config = PlantConfig::default();
        Ok(Self {
            plant: Plant::new(config.clone()),
            config,
            tau: 0.0,
            restart: false,
            max_substeps: work::DEFAULT_MAX_SUBSTEPS,
            restart_delay: fmu_common::DEFAULT_RESTART_DELAY,
            events: TrialEvents::default(),
        })
    }

    fn after_set(&mut self, set: fmi_layer::Named<'_, Self>) {
        // Fixed parameters change only before the first step: the outputs seen in Initialization
        // Mode are those of trial 1 under the current parameters.
        if set.iter().any(|v| v.is_fixed_parameter()) {
            self.plant = Plant::new(self.config.clone());
        }
    }

    fn exit_initialization(&mut self, _experiment: &Experiment, log: &Log) -> Result<(), String> {
        self.config.validate()?;
        self.plant = Plant::new(self.config.clone());
        self.events = TrialEvents::new(self.restart);
        let x = self.plant.state();
        log.event(&format!(
            "trial 1 starts at q1 = {:.6} rad, dq1 = {:.6} rad/s, q2 = {:.6} rad, dq2 = {:.6} rad/s",
            x[0], x[1], x[2], x[3]
        ));
        Ok(())
    }

    fn check_step_work(&self, h: f64) -> Result<(), String> {
        let max_step = self.config.max_step;
        work::check_substeps(h, max_step, simkit::rk4::integration_substeps(h, max_step), self.max_substeps)
    }

    fn do_step(&mut self, t: f64, h: f64, log: &Log) -> Result<(), StepError> {
        let outcome = if self.restart {
            self.plant.start_next_trial();
            StepOutcome::Restarted
        } else {
            self.plant.step(self.tau, h).map_err(|e| StepError::Error(e.to_string()))?
        };
        if log.enabled(fmi_layer::log::EVENTS) {
            let (trial, x) = (self.plant.trial(), self.plant.state());
            match outcome {
                StepOutcome::Failed => log.event(&format!(
                    "trial {trial} failed after {} steps at t = {}",
                    self.plant.trial_steps(),
                    t + h
                )),
                StepOutcome::Restarted => log.event(&format!(
                    "trial {trial} starts at t = {} from q1 = {:.6} rad, q2 = {:.6} rad",
                    t + h,
                    x[0],
                    x[2]
                )),
                StepOutcome::Inside => {}
            }
        }
        Ok(())
    }

    fn provides_directional_derivative() -> bool {
        true
    }

    /// Exact, from the analytic Jacobian of eq. 21 at the current state and torque
    /// ([`fmu_common::PlantLayout::directional_derivative`]).
    fn directional_derivative(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let j = self.plant.config().params.jacobian(self.plant.state(), self.tau);
        LAYOUT.directional_derivative(|r, c| j[(r, c)], unknowns, knowns, seed, out);
        Ok(())
    }

    fn provides_model_exchange() -> bool {
        true
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.plant.set_state(State::from_column_slice(x));
    }

    fn update_discrete_states(&mut self, time: f64, log: &Log) -> Result<EventUpdate, String> {
        let (config, plant) = (&self.config, &mut self.plant);
        let event = self.events.update(
            time,
            plant.outside(),
            plant.failed(),
            self.restart,
            config.reset_on_failure,
            self.restart_delay,
        );
        match event {
            TrialEvent::None => {}
            TrialEvent::Failed => {
                plant.set_failed(true);
                log.event(&format!("trial {} failed at t = {time}", plant.trial()));
            }
            TrialEvent::Recovered => plant.set_failed(false),
            TrialEvent::Restart => {
                plant.start_next_trial();
                let x = plant.state();
                log.event(&format!(
                    "trial {} starts at t = {time} from q1 = {:.6} rad, q2 = {:.6} rad",
                    plant.trial(),
                    x[0],
                    x[2]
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
        if !self.tau.is_finite() || !self.plant.state().iter().all(|v| v.is_finite()) {
            return Err("the state holds non-finite values".into());
        }
        Ok(())
    }
}

fmi_layer::export_fmi2!(PendubotSlave);
fmi_layer::export_fmi3!(PendubotSlave);

#[cfg(test)]
fmi_layer::model_test!(PendubotSlave, "Pendubot", "pendubot-fmu");
