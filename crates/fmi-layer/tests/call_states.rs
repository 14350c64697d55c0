//! The layer's call-state rules checked cell by cell against the FMI 2.0 and FMI 3.0 tables
//! (`fmi-conformance`): a probe model with a variable of every kind the layer supports is
//! exported through both front ends into this test binary, and every function is called in every
//! state its instances reach, once per variable for gets and sets. A refused call must return
//! Error and leave the serialized FMU state unchanged.

use fmi_conformance::{Description, Fmu, Interface, Report, State};
use fmi_layer::{
    Causality, DerivativeRequest, EventUpdate, Experiment, InstantiateContext, Log, Model, ModelInfo, StepError,
    VarType, Variability, Variable,
};
use serde::{Deserialize, Serialize};

/// A harmonic oscillator x'' = -k x + u, which misbehaves on request.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Probe {
    x: f64,
    v: f64,
    u: f64,
    flag: bool,
    k: f64,
    gain: f64,
    misbehaviour: i32,
    label: String,
    crossings: i32,
    order: i32,
    enabled: bool,
    note: String,
    positive: bool,
}

use common::{DISCARD, ERROR, NONE, PANIC};

impl Probe {
    fn derivatives(&self) -> [f64; 2] {
        [self.v, -self.k * self.x + self.u]
    }

    fn count_crossing(&mut self) {
        let positive = self.x > 0.0;
        if positive != self.positive {
            self.crossings += 1;
            self.positive = positive;
        }
    }
}

impl Model for Probe {
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Probe".into(),
            description: "a variable of every kind".into(),
            version: "1",
            author: "tests",
            license: "MIT",
            units: vec![],
            log_categories: vec![],
            default_experiment: fmi_layer::DefaultExperiment { step_size: 0.01, stop_time: None },
        }
    }

    fn variables() -> Vec<Variable<Self>> {
        let mut energy = Variable::real_output("energy", 14, Variability::Fixed, "k, calculated");
        energy.causality = Causality::CalculatedParameter;
        vec![
            Variable::output("x", 0, Variability::Continuous, VarType::real(Some(1.0)), "a state, initial exact")
                .exact()
                .depends_on_inputs(&[])
                .read(|s: &Probe| s.x),
            Variable::output("v", 1, Variability::Continuous, VarType::real(None), "a state, calculated")
                .initially_from(&[])
                .depends_on_inputs(&[])
                .read(|s: &Probe| s.v),
            Variable::state_derivative("der(x)", 2, "x", "dx/dt").depends_on_inputs(&["v"]).read(|s: &Probe| s.v),
            Variable::state_derivative("der(v)", 3, "v", "dv/dt")
                .depends_on_inputs(&["x", "u"])
                .read(|s: &Probe| s.derivatives()[1]),
            Variable::event_indicator("z", 4, "x").depends_on_inputs(&["x"]).read(|s: &Probe| s.x),
            Variable::real_input("u", 5, 0.0, "a continuous input").bind(|s: &Probe| s.u, |s, v| s.u = v),
            Variable::boolean_input("flag", 6, false, "a discrete input").bind(|s: &Probe| s.flag, |s, v| s.flag = v),
            Variable::real_parameter("k", 7, 1.0, "a fixed parameter")
                .real_range(Some(0.0), Some(10.0))
                .bind(|s: &Probe| s.k, |s, v| s.k = v),
            Variable::real_parameter("gain", 8, 2.0, "a tunable parameter")
                .tunable()
                .bind(|s: &Probe| s.gain, |s, v| s.gain = v),
            Variable::enumeration_parameter(
                "misbehaviour",
                9,
                NONE,
                &[("none", "steps"), ("discard", "discards"), ("error", "fails"), ("panic", "panics")],
                "what the next step (or discrete update) does",
            )
            .tunable()
            .bind(|s: &Probe| s.misbehaviour, |s, v| s.misbehaviour = v),
            Variable::string_parameter("label", 10, "probe", "a fixed String")
                .bind(|s: &Probe| s.label.clone(), |s, v| s.label = v),
            Variable::real_output("y", 11, Variability::Continuous, "gain x")
                .initially_from(&["x", "gain"])
                .depends_on_inputs(&[])
                .read(|s: &Probe| s.gain * s.x),
            Variable::output(
                "crossings",
                12,
                Variability::Discrete,
                VarType::Integer { min: None, max: None, start: Some(0) },
                "an exact discrete output",
            )
            .exact()
            .depends_on_inputs(&[])
            .bind(|s: &Probe| s.crossings, |s, v| s.crossings = v),
            Variable::output("positive", 13, Variability::Discrete, VarType::Boolean { start: None }, "x > 0")
                .initially_from(&["x"])
                .depends_on_inputs(&[])
                .read(|s: &Probe| s.positive),
            energy.initially_from(&["k"]).read(|s: &Probe| s.k),
            Variable::output("pi", 15, Variability::Constant, VarType::real(Some(3.5)), "a constant")
                .exact()
                .depends_on_inputs(&[])
                .read(|_: &Probe| 3.5),
            {
                let mut w = Variable::real_output("w", 16, Variability::Discrete, "a local");
                w.causality = Causality::Local;
                w.read(|s: &Probe| 2.0 * s.x)
            },
            Variable::integer_parameter("order", 17, 3, "a fixed Integer")
                .integer_range(Some(1), Some(9))
                .bind(|s: &Probe| s.order, |s, v| s.order = v),
            Variable::boolean_parameter("enabled", 18, true, "a fixed Boolean")
                .bind(|s: &Probe| s.enabled, |s, v| s.enabled = v),
            Variable::string_parameter("note", 19, "", "a tunable String")
                .tunable()
                .bind(|s: &Probe| s.note.clone(), |s, v| s.note = v),
        ]
    }

    fn instantiate(_: &InstantiateContext) -> Result<Self, String> {
        Ok(Self {
            x: 1.0,
            v: 0.0,
            u: 0.0,
            flag: false,
            k: 1.0,
            gain: 2.0,
            misbehaviour: NONE,
            label: "probe".into(),
            crossings: 0,
            order: 3,
            enabled: true,
            note: String::new(),
            positive: true,
        })
    }

    fn exit_initialization(&mut self, _: &Experiment, _: &Log) -> Result<(), String> {
        self.v = 0.0;
        self.positive = self.x > 0.0;
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64, _: &Log) -> Result<(), StepError> {
        match self.misbehaviour {
            DISCARD => return Err(StepError::Discard("discarded on request".into())),
            ERROR => return Err(StepError::Error("failed on request".into())),
            PANIC => panic!("a panic on request"),
            _ => {}
        }
        let [dx, dv] = self.derivatives();
        self.x += h * dx;
        self.v += h * dv;
        self.count_crossing();
        Ok(())
    }

    fn provides_directional_derivative() -> bool {
        true
    }

    fn directional_derivative(&self, request: DerivativeRequest<'_>, out: &mut [f64]) -> Result<(), String> {
        let DerivativeRequest { unknowns, knowns, seed } = request;
        // d(der(x), der(v), y)/d(x, v, u).
        let column = |known: u32| -> [f64; 3] {
            match known {
                0 => [0.0, -self.k, self.gain],
                1 => [1.0, 0.0, 0.0],
                _ => [0.0, 1.0, 0.0],
            }
        };
        for (o, &unknown) in out.iter_mut().zip(unknowns) {
            let row = match unknown {
                2 => 0,
                3 => 1,
                _ => 2,
            };
            *o = knowns.iter().zip(seed).map(|(&k, s)| column(k)[row] * s).sum();
        }
        Ok(())
    }

    fn provides_model_exchange() -> bool {
        true
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        (self.x, self.v) = (x[0], x[1]);
    }

    fn update_discrete_states(&mut self, _time: f64, _log: &Log) -> Result<EventUpdate, String> {
        if self.misbehaviour == PANIC {
            panic!("a panic on request");
        }
        self.count_crossing();
        Ok(EventUpdate::default())
    }
}

fmi_layer::export_fmi2!(Probe);
fmi_layer::export_fmi3!(Probe);

#[macro_use]
mod common;
resolver!();

fn probe(xml: String) -> Fmu<'static> {
    common::conformance_fmu(&xml, resolve)
}

fn show(report: &Report) -> String {
    let mut text = format!("{} mismatches of {} calls:\n", report.mismatches.len(), report.cells());
    for m in report.mismatches.iter() {
        text += &format!("  {m}\n");
    }
    text
}

#[test]
fn every_fmi2_call_in_every_state_is_as_the_standard_says() {
    let report = probe(fmi_layer::description::model_description::<Probe>().unwrap()).check();
    assert!(report.mismatches.is_empty(), "{}", show(&report));
    println!("FMI 2.0: {} calls in {} states", report.cells(), report.checked.len());
    let reached: Vec<(Interface, State)> = report.checked.iter().map(|(i, s, _)| (*i, *s)).collect();
    use Interface::*;
    use State::*;
    for cell in [
        (CoSimulation, Instantiated),
        (CoSimulation, InitializationMode),
        (CoSimulation, StepComplete),
        (CoSimulation, StepFailed),
        (CoSimulation, Terminated),
        (CoSimulation, Error),
        (CoSimulation, Fatal),
        (ModelExchange, Instantiated),
        (ModelExchange, InitializationMode),
        (ModelExchange, EventMode),
        (ModelExchange, ContinuousTimeMode),
        (ModelExchange, Terminated),
        (ModelExchange, Fatal),
    ] {
        assert!(reached.contains(&cell), "{cell:?} not reached");
    }
    let unreachable: Vec<(Interface, State)> = report.unreachable.iter().map(|(i, s, _)| (*i, *s)).collect();
    assert_eq!(unreachable, [(ModelExchange, Error), (CoSimulation, StepInProgress), (CoSimulation, StepCanceled)]);
}

#[test]
fn every_fmi3_call_in_every_state_is_as_the_standard_says() {
    let report = probe(fmi_layer::description::model_description_fmi3::<Probe>().unwrap()).check();
    assert!(report.mismatches.is_empty(), "{}", show(&report));
    println!("FMI 3.0: {} calls in {} states", report.cells(), report.checked.len());
    let unreachable: Vec<(Interface, State)> = report.unreachable.iter().map(|(i, s, _)| (*i, *s)).collect();
    assert_eq!(unreachable, [(Interface::CoSimulation, State::EventMode)]);
    // Co-Simulation: Instantiated, Initialization Mode, Step Mode (and again after a discarded
    // step), Terminated (and again after a failed step), Fatal; Model Exchange: Instantiated,
    // Initialization Mode, Event Mode, Continuous-Time Mode, Terminated, Fatal.
    assert_eq!(report.checked.len(), 13);
}

/// The initial unknowns as the standards define them (FMI 2.0.5 section 2.2.8, FMI 3.0.2 section
/// 2.4.8): outputs, continuous states and state derivatives with initial = approx or calculated,
/// and calculated parameters. Of the probe: v (a state, calculated), der(x), der(v), y, positive,
/// energy; not x, crossings and pi (initial = exact), z and w (locals, no states), the inputs and
/// parameters. With their dependencies from the variables' declarations, in value references.
#[test]
fn the_initial_unknowns_are_the_standards() {
    for xml in [
        fmi_layer::description::model_description::<Probe>().unwrap(),
        fmi_layer::description::model_description_fmi3::<Probe>().unwrap(),
    ] {
        let d = Description::parse(&xml).unwrap();
        assert_eq!(d.initial_unknowns, [1, 2, 3, 11, 13, 14], "{:?}", d.standard);
        // FMI 3.0 names variables by value reference, FMI 2.0 by their 1-based index in the list.
        let fmi3 = d.standard == fmi_conformance::Standard::Fmi3;
        let id = |name: &str| {
            let (i, v) = d.variables.iter().enumerate().find(|(_, v)| v.name == name).unwrap();
            if fmi3 { v.vr } else { i as u32 + 1 }
        };
        for (name, deps) in [("y", ["x", "gain"].as_slice()), ("positive", &["x"]), ("energy", &["k"])] {
            let mut ids: Vec<u32> = deps.iter().map(|n| id(n)).collect();
            ids.sort_unstable();
            let ids: Vec<String> = ids.iter().map(u32::to_string).collect();
            let element = if fmi3 {
                format!("<InitialUnknown valueReference=\"{}\" dependencies=\"{}\"", id(name), ids.join(" "))
            } else {
                format!("<Unknown index=\"{}\" dependencies=\"{}\"", id(name), ids.join(" "))
            };
            assert!(xml.contains(&element), "{name}: no {element} in\n{xml}");
        }
    }
}

/// FMI 3.0 declares an enumeration's items once, as an EnumerationType in TypeDefinitions
/// (section 2.4.4), and the variable as an Enumeration of that declaredType.
#[test]
fn an_fmi3_enumeration_declares_its_items_in_its_type() {
    let xml = fmi_layer::description::model_description_fmi3::<Probe>().unwrap();
    let items = [("none", "steps"), ("discard", "discards"), ("error", "fails"), ("panic", "panics")];
    let mut declared = String::from("<EnumerationType name=\"Misbehaviour\">");
    for (value, (name, meaning)) in items.iter().enumerate() {
        declared += &format!("\n      <Item name=\"{name}\" value=\"{value}\" description=\"{meaning}\"/>");
    }
    assert!(xml.contains(&declared), "{declared}\nnot in\n{xml}");
    assert!(xml.contains(r#"<Enumeration name="misbehaviour" valueReference="9""#), "{xml}");
    assert!(xml.contains(r#"declaredType="Misbehaviour" start="0"/>"#), "{xml}");
}
