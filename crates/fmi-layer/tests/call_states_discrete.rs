//! The call-state tables on a pure discrete-time model (no continuous states, no event
//! indicators): FMI 2.0 Model Exchange then allows fmi2SetTime in Event Mode (condition 8 of
//! section 3.2.3), which a model with continuous states refuses (`call_states.rs`).

use fmi_conformance::Fmu;
use fmi_layer::Variable;
use fmi_layer::{
    Causality, EventUpdate, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError, VarType, Variability,
};
use serde::{Deserialize, Serialize};

#[macro_use]
mod common;
resolver!();

/// A counter: each step or discrete update adds `increment`; misbehaves on request.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Tally {
    count: i32,
    increment: i32,
    misbehaviour: i32,
    u: f64,
}

use common::{DISCARD, ERROR, NONE, PANIC};

impl Tally {
    fn advance(&mut self) -> Result<(), StepError> {
        match self.misbehaviour {
            DISCARD => return Err(StepError::Discard("discarded on request".into())),
            ERROR => return Err(StepError::Error("failed on request".into())),
            PANIC => panic!("a panic on request"),
            _ => {}
        }
        self.count += self.increment;
        Ok(())
    }
}

impl Model for Tally {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Tally".into(),
            description: "a pure discrete-time counter".into(),
            version: "1",
            author: "tests",
            license: "MIT",
            units: vec![],
            log_categories: vec![],
            default_experiment: fmi_layer::DefaultExperiment { step_size: 1.0, stop_time: None },
        }
    }

    fn variables() -> Vec<Variable<Self>> {
        let mut increment = Variable::integer_parameter("increment", 1, 1, "added at each step or update");
        (increment.causality, increment.variability, increment.initial) =
            (Causality::Input, Variability::Discrete, None);
        vec![
            Variable::output(
                "count",
                0,
                Variability::Discrete,
                VarType::Integer { min: None, max: None, start: None },
                "the count",
            )
            .initially_from(&[])
            .depends_on_inputs(&[])
            .read(|s: &Tally| s.count),
            increment.bind(|s: &Tally| s.increment, |s, v| s.increment = v),
            Variable::enumeration_parameter(
                "misbehaviour",
                2,
                NONE,
                &[("none", "counts"), ("discard", "discards"), ("error", "fails"), ("panic", "panics")],
                "what the next step (or discrete update) does",
            )
            .tunable()
            .bind(|s: &Tally| s.misbehaviour, |s, v| s.misbehaviour = v),
            Variable::real_input("u", 3, 0.0, "a continuous input").bind(|s: &Tally| s.u, |s, v| s.u = v),
        ]
    }

    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        Ok(Self { count: 0, increment: 1, misbehaviour: NONE, u: 0.0 })
    }

    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _: &Log) -> Result<(), StepError> {
        self.advance()
    }

    fn provides_model_exchange() -> bool {
        true
    }

    fn set_continuous_states(&mut self, _: &[f64]) {}

    fn update_discrete_states(&mut self, _time: f64, _log: &Log) -> Result<EventUpdate, String> {
        self.advance().map_err(|e| format!("{e:?}"))?;
        Ok(EventUpdate::default())
    }
}

fmi_layer::export_fmi2!(Tally);
fmi_layer::export_fmi3!(Tally);

fn tally(xml: String) -> Fmu<'static> {
    common::conformance_fmu(&xml, resolve)
}

#[test]
fn every_fmi2_call_on_a_pure_discrete_time_model_is_as_the_standard_says() {
    let description = fmi_layer::description::model_description::<Tally>().unwrap();
    let fmu = tally(description);
    assert_eq!(fmu.description.state_count(), 0);
    assert_eq!(fmu.description.event_indicators, 0);
    let report = fmu.check();
    assert!(report.mismatches.is_empty(), "{:#?}", report.mismatches);
    assert!(report.cells() > 300, "{} calls", report.cells());
}

#[test]
fn every_fmi3_call_on_a_pure_discrete_time_model_is_as_the_standard_says() {
    let report = tally(fmi_layer::description::model_description_fmi3::<Tally>().unwrap()).check();
    assert!(report.mismatches.is_empty(), "{:#?}", report.mismatches);
    assert!(report.cells() > 300, "{} calls", report.cells());
}
