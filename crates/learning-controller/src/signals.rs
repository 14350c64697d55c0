//! What a controller's variable table is made of, its plant's signals, its learner's options and
//! their start values, and the table made of them ([`Signals::table`]).

use fmi_layer::{Causality, Name, VarType, Variability};
use learners::{Access, LearnerConfig, LearnerOption, OPTIONS};

use crate::{ControllerSlave, Variable};

/// A plant signal as the controller declares it.
pub struct Signal {
    pub name: Name,
    pub unit: Option<Name>,
    pub display_unit: Option<&'static str>,
    pub description: String,
}

/// How the plant reports a failed trial.
pub enum FailureInput {
    /// A Real reward: 0, or -1 on the step that failed.
    Reward(Name),
    /// A Boolean, true on the step that failed (the learner's reward -1).
    Flag(Name),
    /// None: the controller's own box, the failure bound of each state (infinite for a state
    /// without one); a trial fails when |state| reaches its bound, and the output `failed` tells
    /// the master.
    Box(Vec<f64>),
}

/// What a controller's variable table is made of: the pendubot's signals and every option for
/// ADHDPController.fmu ([`Signals::pendubot`]), an interface file's for a packaged controller.
pub struct Signals {
    /// The measured states, in the learner's order.
    pub states: Vec<Signal>,
    pub failure: FailureInput,
    /// The actuators, each with the sentence that says how it acts.
    pub actuators: Vec<Signal>,
    /// The names of the learner's continuous actions u, one per actuator: `u`, or in a packaged
    /// controller `action` (plants often call their input u), `action_<actuator>` for several.
    pub actions: Vec<Name>,
    /// The gain outputs of model_lqr, one per actuator and state, actuator by actuator.
    pub gains: Vec<Signal>,
    /// model_lqr's cost weights as parameters, one per state, in a packaged controller whose
    /// learner takes the plant's shape (empty: the option table's per-state weights).
    pub state_weights: Vec<Signal>,
    /// The algorithm a packaged controller fixes; `None`: the `algorithm` parameter chooses.
    pub algorithm: Option<learners::Algorithm>,
    /// The options declared as parameters, with their start values.
    pub options: Vec<&'static LearnerOption>,
    pub defaults: LearnerConfig,
    /// The `pretrained` parameter (weights for the pendubot in resources/).
    pub pretrained: bool,
}

/// Which learners compute an output; a packaged controller declares those of its algorithm.
#[derive(Clone, Copy, PartialEq)]
enum Producer {
    Every,
    /// ADHDP(λ) and HDP(λ): their networks' training.
    Networks,
    /// HDP(λ)'s model network and model_lqr's linear model.
    Models,
    ModelLqr,
}

impl Producer {
    fn of(self, algorithm: Option<learners::Algorithm>) -> bool {
        use learners::Algorithm as A;
        match (self, algorithm) {
            (_, None) | (Self::Every, _) => true,
            (Self::Networks, Some(a)) => a != A::ModelLqr,
            (Self::Models, Some(a)) => a != A::Adhdp,
            (Self::ModelLqr, Some(a)) => a == A::ModelLqr,
        }
    }
}

impl Signals {
    /// ADHDPController.fmu's: Pendubot.fmu's outputs and input, every option.
    pub(crate) fn pendubot() -> Self {
        let state = |name: &'static str, unit: &'static str, description: &str| Signal {
            name: name.into(),
            unit: Some(unit.into()),
            display_unit: Some(if unit == "rad" { "deg" } else { "deg/s" }),
            description: format!("Plant state: {description}"),
        };
        let gain = |state: &str, unit: &'static str| Signal {
            name: format!("gain_{state}").into(),
            unit: Some(unit.into()),
            display_unit: None,
            description: format!(
                "model_lqr: the gain K in use, tau = tau_max sign(-K x), its {state} entry (0 before the first model)"
            ),
        };
        Self {
            states: vec![
                state("q1", "rad", "angle of link 1 from upright"),
                state("dq1", "rad/s", "angular velocity of link 1"),
                state("q2", "rad", "angle of link 2 relative to link 1"),
                state("dq2", "rad/s", "angular velocity of link 2"),
            ],
            failure: FailureInput::Reward("r".into()),
            actuators: vec![Signal {
                name: "tau".into(),
                unit: Some("N.m".into()),
                display_unit: None,
                description:
                    "Torque: +tau_max if u > 0, else -tau_max (actuation = bang_bang), or tau_max u within +-tau_max \
                              (continuous); 0 before the first step"
                        .into(),
            }],
            actions: vec!["u".into()],
            gains: vec![
                gain("q1", "N.m/rad"),
                gain("dq1", "N.m.s/rad"),
                gain("q2", "N.m/rad"),
                gain("dq2", "N.m.s/rad"),
            ],
            state_weights: Vec::new(),
            algorithm: None,
            options: OPTIONS.iter().collect(),
            defaults: LearnerConfig::default(),
            pretrained: true,
        }
    }

    /// A learner option as a parameter bound to its field of `cfg`: its name, its description,
    /// the range validation accepts, the start value of `defaults`. An option that holds one
    /// entry per state names that state in a packaged controller, whose states have their own
    /// units.
    fn option_parameter(&self, o: &'static LearnerOption) -> Variable {
        let (d, mut description, mut unit) = (&self.defaults, o.fmu_description(), o.unit);
        // Every unit of the option table is one of the pendubot's signals: a packaged controller,
        // whose plant has its own units, declares its options without units and names the state
        // an option per state is for.
        if self.algorithm.is_some() {
            unit = None;
            if let Some(i) = o.state_index() {
                description = format!("{description} (here: the state {})", self.states[i].name);
            }
        }
        match o.access {
            Access::Real(get, set) => Variable::real_parameter(o.name, 0, get(d), description)
                .unit(unit)
                .real_range(o.min.declared(), o.max.declared())
                .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v)),
            Access::Integer(get, set) => Variable::integer_parameter(o.name, 0, get(d) as i32, description)
                .integer_range(Some(o.int_min as i32), o.int_max.map(|hi| hi as i32))
                .bind(move |s| get(&s.cfg).min(i32::MAX as i64) as i32, move |s, v| set(&mut s.cfg, v as i64)),
            Access::Flag(get, set) => Variable::boolean_parameter(o.name, 0, get(d), description)
                .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v)),
            Access::Choice(get, set, items) => {
                Variable::enumeration_parameter(o.name, 0, get(d), &items(), &description)
                    .bind(move |s| get(&s.cfg), move |s, v| set(&mut s.cfg, v))
            }
        }
    }

    /// The variable table. Value references follow its order: the inputs, the outputs, then the
    /// learner options in the option table's order, then the weights' parameters.
    pub(crate) fn table(&self) -> Vec<Variable> {
        let s = self.defaults.schedule;
        let counters = |s: &ControllerSlave| s.learner().map(|l| l.counters()).unwrap_or_default();
        let rates =
            |s: &ControllerSlave| s.learner().map_or((s.cfg.schedule.lc0, s.cfg.schedule.la0), |l| l.learning_rates());
        let mut vars = Vec::new();
        for (i, state) in self.states.iter().enumerate() {
            vars.push(
                Variable::real_input(state.name.clone(), 0, 0.0, state.description.clone())
                    .unit(state.unit.clone())
                    .display_unit(state.display_unit)
                    .bind(move |s| s.input(i), move |s, v| s.set_input(i, v)),
            );
        }
        let failure = self.states.len();
        let from_plant = match &self.failure {
            FailureInput::Reward(name) => Variable::real_input(
                name.clone(),
                0,
                0.0,
                "Reward from the plant: 0, or -1 at a failure (ends the trial)",
            )
            .discrete()
            .real_range(Some(-1.0), Some(0.0))
            .bind(move |s| s.input(failure), move |s, v| s.set_input(failure, v)),
            FailureInput::Flag(name) => Variable::boolean_input(
                name.clone(),
                0,
                false,
                "Failure signal from the plant: true on the step that ends the trial (the learner's reward -1)",
            )
            .bind(move |s| s.input(failure) < 0.0, move |s, v| s.set_input(failure, if v { -1.0 } else { 0.0 })),
            FailureInput::Box(_) => output(
                "failed",
                VarType::Boolean { start: Some(false) },
                "The controller's failure box: true on the step where a state reached its failure_bound (the learner's \
                 reward -1, the trial ends); the master restarts the plant",
            )
            .read(|s| s.last.failure),
        };
        vars.push(from_plant);
        vars.push(
            Variable::boolean_input(
                "save_weights",
                0,
                false,
                "Set true to save the weights to weights_file at the next step (on the rising edge)",
            )
            .bind(|s| s.save_weights, |s, v| s.save_weights = v),
        );
        let mut outputs: Vec<(Producer, Variable)> = Vec::new();
        for (j, (action, actuator)) in self.actions.iter().zip(&self.actuators).enumerate() {
            outputs.push((Producer::Every, output(action.clone(), VarType::real(Some(0.0)), "Continuous action before the sign: the action network's output in (-1, 1) after this step's training (adhdp, hdp), -Kx/tau_max (model_lqr)").read(move |s| s.action(j).0)));
            outputs.push((
                Producer::Every,
                output(actuator.name.clone(), VarType::real(Some(0.0)), actuator.description.clone())
                    .unit(actuator.unit.clone())
                    .read(move |s| s.action(j).1),
            ));
        }
        outputs.extend([
            (Producer::Every, real_out("J", None, 0.0, "Critic output J(t): the estimated discounted sum of rewards to come (model_lqr: -x'Xx)").read(|s| s.last.j)),
            (Producer::Networks, real_out("e_c", None, 0.0, "Critic error r + gamma J(t) - J(t-1) after the last critic cycle").read(|s| s.last.e_c)),
            (Producer::Networks, real_out("e_a", None, 0.0, "Actor error J(t) - Uc after the last actor cycle").read(|s| s.last.e_a)),
            (Producer::Every, int_out("trial", 1, "Trial the learner is in: 1 for the first, +1 after each failure").read(|s| s.learner().map_or(1, |l| l.trial() as i32))),
            (Producer::Networks, int_out("critic_cycles", 0, "Critic training cycles used in this step").read(|s| s.last.critic_cycles as i32)),
            (Producer::Networks, int_out("actor_cycles", 0, "Actor training cycles used in this step").read(|s| s.last.actor_cycles as i32)),
            (Producer::Networks, real_out("lr_c", None, s.lc0, "Critic learning rate for the next step").read(move |s| rates(s).0)),
            (Producer::Networks, real_out("lr_a", None, s.la0, "Actor learning rate for the next step").read(move |s| rates(s).1)),
            (Producer::Every, int_out("divergences", 0, "Steps whose training went non-finite and was rolled back").read(move |s| counters(s).divergences as i32)),
            (Producer::Networks, int_out("reinitializations", 0, "Weight re-initialisations by the stuck rule").read(move |s| counters(s).reinitializations as i32)),
            (Producer::Models, real_out("e_m", None, 0.0, "The model's prediction error on the last transition, before learning from it, in the networks' input scaling (hdp, model_lqr; 0 without a model)").read(|s| s.last.e_m)),
            (Producer::Networks, output("settled", VarType::Boolean { start: Some(false) }, "The actor is settled (settle_steps): it trains again after the next failure").read(|s| s.last.settled)),
            (Producer::ModelLqr, int_out("designs", 0, "model_lqr: gains designed from a fitted model").read(move |s| counters(s).designs as i32)),
            (Producer::ModelLqr, int_out("kept_gains", 0, "model_lqr: gain updates refused (singular regressor, model not stabilizable, Riccati failure), the last good gain kept").read(move |s| counters(s).kept_gains as i32)),
        ]);
        vars.extend(outputs.into_iter().filter(|(p, _)| p.of(self.algorithm)).map(|(_, v)| v));
        if Producer::ModelLqr.of(self.algorithm) {
            let n = self.states.len();
            for (k, gain) in self.gains.iter().enumerate() {
                let (j, i) = (k / n, k % n);
                vars.push(
                    output(gain.name.clone(), VarType::real(Some(0.0)), gain.description.clone())
                        .unit(gain.unit.clone())
                        .read(move |s| {
                            s.learner().and_then(|l| l.gain()).and_then(|g| g.get((j, i)).copied()).unwrap_or(0.0)
                        }),
                );
            }
        }
        for &o in &self.options {
            let parameter = self.option_parameter(o);
            // `learning` is tunable: it reaches the learner now, and the learner as it was at this point.
            vars.push(if o.name == "learning" {
                parameter.tunable().bind(|s| s.cfg.learning, |s, v| s.set_learning(v))
            } else {
                parameter
            });
        }
        for (i, w) in self.state_weights.iter().enumerate() {
            // The range adhdp's validation of a plant shape accepts: finite and >= 0.
            vars.push(
                Variable::real_parameter(w.name.clone(), 0, self.defaults.lqr_weight(i), w.description.clone())
                    .real_range(Some(0.0), None)
                    .bind(move |s| s.cfg.lqr_weight(i), move |s, v| s.set_state_weight(i, v)),
            );
        }
        vars.push(
            Variable::string_parameter(
                "weights_file",
                0,
                "",
                "JSON weights file: loaded at initialization when it exists, saved at termination (fmi2Terminate, fmi3Terminate) and on save_weights; empty for none; \
                 tunable: set after initialization, it only moves where the next save goes",
            )
            .tunable()
            .bind(|s| s.weights_file.clone(), |s, v| s.weights_file = v),
        );
        if self.pretrained {
            vars.push(
                Variable::boolean_parameter(
                    "pretrained",
                    0,
                    false,
                    "Start from the weights packed in this FMU's resources/ for the chosen algorithm (adhdp and model_lqr have them; \
                     trained by the project's learners, held-out rates in docs/controller-fmu.md), unless weights_file names an existing file",
                )
                .bind(|s| s.pretrained, |s, v| s.pretrained = v),
            );
        }
        let inputs: Vec<Name> = vars
            .iter()
            .filter(|v| v.causality == Causality::Input && v.name != "save_weights")
            .map(|v| v.name.clone())
            .collect();
        for (vr, v) in vars.iter_mut().enumerate() {
            v.vr = vr as u32;
            if v.causality == Causality::Output {
                // Direct feedthrough: each output is computed from the plant's signals at the same point.
                v.output_dependencies = Some(inputs.clone());
            }
        }
        vars
    }
}

/// Outputs hold their start values until the first evaluation computes them (initial = exact).
fn output(name: impl Into<Name>, ty: VarType, description: impl Into<String>) -> Variable {
    Variable::output(name, 0, Variability::Discrete, ty, description).exact()
}

fn real_out(name: &'static str, unit: Option<&'static str>, start: f64, doc: &'static str) -> Variable {
    output(name, VarType::real(Some(start)), doc).unit(unit)
}

fn int_out(name: &'static str, start: i32, doc: &'static str) -> Variable {
    output(name, VarType::Integer { min: Some(0), max: None, start: Some(start) }, doc)
}
