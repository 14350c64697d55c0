//! The call-state rules of the three packaged FMUs, checked cell by cell against the FMI 2.0 and
//! FMI 3.0 tables through their shared libraries (`fmi-conformance`), as an importer meets them:
//! every function in every state an instance reaches (the plants reach Error, FMI 3.0's
//! Terminated after an Error, through a torque no integrator survives), once per variable for gets
//! and sets. A refused call must return Error and leave the serialized FMU state unchanged.

use fmi_conformance::{Interface, Misbehaviour, State};
use importer_tests::{RawFmu, conformance};

fn check(fmu: &RawFmu, misbehaviour: Option<Misbehaviour>) -> fmi_conformance::Report {
    let report = conformance(fmu, misbehaviour).check();
    let shown: Vec<&String> = report.mismatches.iter().take(40).collect();
    assert!(
        report.mismatches.is_empty(),
        "{} mismatches of {} calls: {shown:#?}",
        report.mismatches.len(),
        report.cells()
    );
    report
}

/// A torque (or force) on the plant that makes the next step's state non-finite.
fn runaway(input: &str) -> Option<Misbehaviour> {
    Some(Misbehaviour { variable: input.into(), discard: None, error: Some(f64::MAX), panic: None, normal: 0.0 })
}

#[test]
fn the_plants_answer_every_call_in_every_state_as_the_standards_say() {
    for (name, input) in [("Pendubot", "tau"), ("CartPole", "F")] {
        for fmu in [RawFmu::open(name), RawFmu::open3(name)] {
            let report = check(&fmu, runaway(input));
            let reached: Vec<(Interface, State)> = report.checked.iter().map(|(i, s, _)| (*i, *s)).collect();
            assert!(reached.contains(&(Interface::ModelExchange, State::ContinuousTimeMode)), "{name}");
            let error =
                if fmu.model_description.contains("fmiVersion=\"3.0\"") { State::Terminated } else { State::Error };
            assert!(reached.contains(&(Interface::CoSimulation, error)), "{name}: {reached:?}");
            eprintln!("{name}: {} calls in {} states", report.cells(), report.checked.len());
        }
    }
}

#[test]
fn the_controllers_answer_every_call_in_every_state_as_the_standards_say() {
    // ADHDPController and a controller packaged for an interface file (scripts/build packages the shipped ones).
    for name in ["ADHDPController", "CartPoleController"] {
        for fmu in [RawFmu::open(name), RawFmu::open3(name)] {
            let report = check(&fmu, None);
            let interfaces: Vec<Interface> = report.checked.iter().map(|(i, _, _)| *i).collect();
            assert!(interfaces.iter().all(|i| *i == Interface::CoSimulation), "Co-Simulation only");
            eprintln!("{name}: {} calls in {} states", report.cells(), report.checked.len());
        }
    }
}
