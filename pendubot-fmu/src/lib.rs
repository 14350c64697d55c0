//! Pendubot.fmu: the [`pendubot::Plant`] behind the FMI layer ([`fmu_common::PlantSlave`]), for
//! Co-Simulation and Model Exchange.
//!
//! [`Pendubot`] declares what is the pendubot's own: its signals, its parameters and its failure
//! box; docs/pendubot-fmu.md lists every variable (generated from the table).

use fmi_layer::model::work;
use fmu_common::{DefaultExperiment, Margin, PlantDeclaration, PlantVariable, StateSignal};
use pendubot::{Centre, PlantConfig, Theta};

/// The pendubot's declaration.
#[derive(Clone, Debug)]
pub struct Pendubot;

/// The instance type the FMU exports.
pub type PendubotSlave = fmu_common::PlantSlave<Pendubot>;
type Variable = PlantVariable<Pendubot>;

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

const ACCELERATION: &[&str] = &["q1", "dq1", "q2", "dq2", "tau"];

impl PlantDeclaration for Pendubot {
    type Plant = pendubot::Plant;
    const MODEL_IDENTIFIER: &'static str = "Pendubot";
    const DESCRIPTION: &'static str = "Pendubot (two-link arm, torque on joint 1) balanced around upright, eq. 21 of \
        the ADHDP(lambda) paper; trials restart from a seeded random state after leaving the failure box";
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment { step_size: 0.01, stop_time: Some(60.0) };
    const INPUT: (&'static str, &'static str, &'static str) =
        ("tau", "N.m", "Torque on joint 1, held constant over the step");
    #[rustfmt::skip]
    const STATES: [StateSignal; 4] = [
        StateSignal { name: "q1", unit: "rad", display_unit: Some("deg"), description: "Angle of link 1 from upright", quantity: "angle of link 1 from upright", start_from: &["q1_0", "q_spread", "seed"], derivative: "der(q1)", derivative_unit: "rad/s", derivative_depends: &["dq1"] },
        StateSignal { name: "dq1", unit: "rad/s", display_unit: Some("deg/s"), description: "Angular velocity of link 1", quantity: "angular velocity of link 1", start_from: &["dq1_0", "dq_spread", "seed"], derivative: "der(dq1)", derivative_unit: "rad/s2", derivative_depends: ACCELERATION },
        StateSignal { name: "q2", unit: "rad", display_unit: Some("deg"), description: "Angle of link 2 relative to link 1", quantity: "angle of link 2 relative to link 1", start_from: &["q2_0", "q_spread", "seed"], derivative: "der(q2)", derivative_unit: "rad/s", derivative_depends: &["dq2"] },
        StateSignal { name: "dq2", unit: "rad/s", display_unit: Some("deg/s"), description: "Angular velocity of link 2 relative to link 1", quantity: "angular velocity of link 2 relative to link 1", start_from: &["dq2_0", "dq_spread", "seed"], derivative: "der(dq2)", derivative_unit: "rad/s2", derivative_depends: ACCELERATION },
    ];
    const TRIAL_DOCS: [&'static str; 2] = [
        "Reward (eq. 22): 0 inside the failure box, -1 outside",
        "The state is outside the failure box: the trial has failed",
    ];
    const TRIAL_FROM: &'static [&'static str] = &["q1_0", "q2_0", "q_spread", "seed", "q1_max", "q2_max"];
    #[rustfmt::skip]
    const MARGINS: [Margin<PlantConfig>; 2] = [
        Margin { name: "margin_q1", unit: "rad", display_unit: Some("deg"), description: "q1_max - |q1|: how far q1 is inside its failure bound; the trial fails where it reaches 0 (the event indicator of Model Exchange)", depends: "q1", value: |c, x| c.failure.q1_max - x[0].abs() },
        Margin { name: "margin_q2", unit: "rad", display_unit: Some("deg"), description: "q2_max - |q2|: how far q2 is inside its failure bound; the trial fails where it reaches 0 (the event indicator of Model Exchange)", depends: "q2", value: |c, x| c.failure.q2_max - x[2].abs() },
    ];

    fn parameters() -> Vec<Variable> {
        let start = PlantConfig::default();
        let c = start.start;
        let mut vars = Vec::new();
        for (i, (doc, unit)) in THETA_DOC.into_iter().enumerate() {
            vars.push(
                Variable::real_parameter(Theta::NAMES[i], 0, start.params.theta[i], doc)
                    .unit(Some(unit))
                    // theta1 and theta2 are > 0: FMI declares inclusive bounds only, the description says it.
                    .real_range((i >= 2).then_some(0.0), None)
                    .bind(move |s| s.config.params.theta[i], move |s, v| s.config.params.theta[i] = v),
            );
        }
        vars.push(
            Variable::real_parameter("g", 0, start.params.g, "Gravitational acceleration")
                .unit(Some("m/s2"))
                .real_range(Some(0.0), None)
                .bind(|s| s.config.params.g, |s, v| s.config.params.g = v),
        );
        for (i, x) in Self::STATES.into_iter().enumerate() {
            let doc = format!("Centre of {} at each trial start", x.name);
            vars.push(
                Variable::real_parameter(Centre::NAMES[i], 0, c.centre[i], doc)
                    .unit(Some(x.unit))
                    .display_unit(x.display_unit)
                    .bind(move |s| s.config.start.centre[i], move |s, v| s.config.start.centre[i] = v),
            );
        }
        #[rustfmt::skip]
        vars.extend([
            Variable::real_parameter("q_spread", 0, c.q_spread, "Half-width of the uniform random offset added to q1 and q2 at each trial start").unit(Some("rad"))
                .display_unit("deg")
                .real_range(Some(0.0), None)
                .bind(|s| s.config.start.q_spread, |s, v| s.config.start.q_spread = v),
            Variable::real_parameter("dq_spread", 0, c.dq_spread, "Half-width of the uniform random offset added to dq1 and dq2 at each trial start").unit(Some("rad/s"))
                .display_unit("deg/s")
                .real_range(Some(0.0), None)
                .bind(|s| s.config.start.dq_spread, |s, v| s.config.start.dq_spread = v),
            Variable::real_parameter("q1_max", 0, start.failure.q1_max, "Failure bound: a trial fails when |q1| >= q1_max; > 0").unit(Some("rad"))
                .display_unit("deg")
                .bind(|s| s.config.failure.q1_max, |s, v| s.config.failure.q1_max = v),
            Variable::real_parameter("q2_max", 0, start.failure.q2_max, "Failure bound: a trial fails when |q2| >= q2_max; > 0").unit(Some("rad"))
                .display_unit("deg")
                .bind(|s| s.config.failure.q2_max, |s, v| s.config.failure.q2_max = v),
            Variable::real_parameter("max_step", 0, start.max_step, format!("Longest RK4 substep inside one communication step; > 0 ({})", work::SUBSTEP_RULE)).unit(Some("s"))
                .display_unit("ms")
                .bind(|s| s.config.max_step, |s, v| s.config.max_step = v),
            Variable::boolean_parameter("reset_on_failure", 0, start.reset_on_failure, "After a failed step, the next step starts a new trial from a fresh random state instead of integrating")
                .bind(|s| s.config.reset_on_failure, |s, v| s.config.reset_on_failure = v),
            Variable::integer_parameter("seed", 0, start.seed as i32, "Seed of the trial-start random stream (ChaCha8)")
                .integer_range(Some(0), None)
                .bind(|s| s.config.seed as i32, |s, v| s.config.seed = v as u64),
        ]);
        vars
    }
}

fmi_layer::export_fmi2!(PendubotSlave);
fmi_layer::export_fmi3!(PendubotSlave);

#[cfg(test)]
fmi_layer::model_test!(PendubotSlave, "Pendubot", "pendubot-fmu");
