//! Pendubot.fmu through the rust-fmi importer (`fmi` crate), as a Rust host would use it.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};
use importer_tests::fmu_path;

importer_tests::value_references!("Pendubot" { TAU = "tau", STATE = ["q1", "dq1", "q2", "dq2"], R = "r", FAILED = "failed", TRIAL = "trial", TRIAL_STEPS = "trial_steps", SEED = "seed" });

fn import() -> Fmi2Import {
    fmi::import::from_path(fmu_path("Pendubot")).expect("rust-fmi parses and unpacks Pendubot.fmu")
}

fn initialized(import: &Fmi2Import, seed: i32) -> InstanceCS {
    let mut inst = import.instantiate_cs("plant", false, true).expect("instantiates");
    inst.set_integer(&[*SEED], &[seed]).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    inst
}

/// Steps with a bang-bang torque against q1 and returns (q1, q2, trial) after every step.
fn run(inst: &mut InstanceCS, t0: f64, steps: &[f64]) -> Vec<(f64, f64, i32)> {
    let mut t = t0;
    let mut out = Vec::new();
    for &h in steps {
        let mut x = [0.0; 4];
        inst.get_real(&STATE[..], &mut x).unwrap();
        inst.set_real(&[*TAU], &[if x[0] > 0.0 { -0.5 } else { 0.5 }]).unwrap();
        inst.do_step(t, h, true).unwrap();
        t += h;
        let mut trial = [0];
        inst.get_integer(&[*TRIAL], &mut trial).unwrap();
        out.push((x[0], x[2], trial[0]));
    }
    out
}

#[test]
fn model_description_parses_strictly() {
    let import = import();
    let md = import.model_description();
    assert_eq!(md.model_name, "Pendubot");
    assert_eq!(md.fmi_version, "2.0");
    let cs = md.co_simulation.as_ref().expect("a CoSimulation element");
    assert_eq!(cs.model_identifier, "Pendubot");
}

#[test]
fn steps_through_trials_with_the_rust_importer() {
    let import = import();
    let mut inst = initialized(&import, 11);
    // Constant torque topples the arm; with reset_on_failure the next step starts trial 2.
    inst.set_real(&[*TAU], &[0.5]).unwrap();
    let mut t = 0.0;
    let mut failed_at = None;
    for k in 0..1000 {
        inst.do_step(t, 0.01, true).unwrap();
        t += 0.01;
        let (mut failed, mut r, mut steps) = ([0], [0.0], [0]);
        inst.get_boolean(&[*FAILED], &mut failed).unwrap();
        inst.get_real(&[*R], &mut r).unwrap();
        inst.get_integer(&[*TRIAL_STEPS], &mut steps).unwrap();
        if failed[0] != 0 {
            assert_eq!(r[0], -1.0);
            assert_eq!(steps[0], k + 1);
            failed_at = Some(k);
            break;
        }
        assert_eq!(r[0], 0.0);
    }
    let failed_at = failed_at.expect("constant torque must topple the pendubot within 10 s");
    assert!(failed_at > 5, "it takes a while to fall out of a 12 degree box");
    inst.do_step(t, 0.01, true).unwrap();
    let (mut trial, mut failed, mut steps) = ([0], [1], [-1]);
    inst.get_integer(&[*TRIAL], &mut trial).unwrap();
    inst.get_boolean(&[*FAILED], &mut failed).unwrap();
    inst.get_integer(&[*TRIAL_STEPS], &mut steps).unwrap();
    assert_eq!((trial[0], failed[0], steps[0]), (2, 0, 0));
    FmiInstance::terminate(&mut inst).unwrap();
}

#[test]
fn fmu_state_get_set_and_serialize_round_trip() {
    let import = import();
    let mut inst = initialized(&import, 3);
    let steps = vec![0.01; 200];
    run(&mut inst, 0.0, &steps);
    let state = inst.get_fmu_state().unwrap();
    let reference = run(&mut inst, 2.0, &steps);
    inst.set_fmu_state(&state).ok().expect("state restores");
    assert_eq!(run(&mut inst, 2.0, &steps), reference);

    let blob = inst.serialize_fmu_state(&state).unwrap();
    let mut other = initialized(&import, 99);
    let restored = other.deserialize_fmu_state(&blob).unwrap();
    other.set_fmu_state(&restored).ok().expect("deserialized state restores");
    assert_eq!(run(&mut other, 2.0, &steps), reference, "a deserialized state continues bit-identically");
}

#[test]
fn variable_communication_step_sizes() {
    let import = import();
    // The same 0.2 s covered with varying steps lands on the same state as uniform steps, up to
    // the integration error of the different RK4 substeps (torque held constant throughout).
    let mut uniform = initialized(&import, 5);
    let mut varied = initialized(&import, 5);
    let mut t = 0.0;
    for _ in 0..20 {
        uniform.set_real(&[*TAU], &[0.1]).unwrap();
        uniform.do_step(t, 0.01, true).unwrap();
        t += 0.01;
    }
    let mut t = 0.0;
    for h in [0.005, 0.015, 0.02, 0.0025, 0.0075, 0.05, 0.1] {
        varied.set_real(&[*TAU], &[0.1]).unwrap();
        varied.do_step(t, h, true).unwrap();
        t += h;
    }
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    uniform.get_real(&STATE[..], &mut a).unwrap();
    varied.get_real(&STATE[..], &mut b).unwrap();
    for i in 0..4 {
        assert!((a[i] - b[i]).abs() < 1e-9, "component {i}: {} vs {}", a[i], b[i]);
    }
    assert!(a[0] != 0.0);
    assert!((varied.last_successful_time().unwrap() - 0.2).abs() < 1e-12);
}

#[test]
fn thousand_instantiate_free_cycles_through_the_importer() {
    let import = import();
    for seed in 0..1000 {
        let inst = initialized(&import, seed);
        drop(inst);
    }
}

/// Model Exchange through the importer: a forward-Euler host at 1 ms with constant torque until
/// the failure event, then to the restart's time event, which reinitializes the states.
#[test]
fn model_exchange_integrates_and_handles_the_failure_and_restart_events() {
    use fmi::EventFlags;
    use fmi::fmi2::instance::ModelExchange;

    let import = import();
    let me = import.model_description().model_exchange.as_ref().expect("a ModelExchange element");
    assert_eq!(me.model_identifier, "Pendubot");
    assert_eq!(import.model_description().number_of_event_indicators, Some(2));
    let mut inst = import.instantiate_me("plant", false, true).expect("instantiates for Model Exchange");
    inst.set_integer(&[*SEED], &[7]).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = EventFlags::default();
    inst.new_discrete_states(&mut flags).unwrap();
    assert!(!flags.discrete_states_need_update && flags.next_event_time.is_none());
    inst.enter_continuous_time_mode().unwrap();
    inst.set_real(&[*TAU], &[0.5]).unwrap();
    let (h, mut t): (f64, f64) = (1e-3, 0.0);
    let (mut x, mut dx, mut z) = ([0.0; 4], [0.0; 4], [0.0; 2]);
    inst.get_continuous_states(&mut x).unwrap();
    let trial = |inst: &mut fmi::fmi2::instance::InstanceME| {
        let (mut trial, mut failed) = ([0], [0]);
        inst.get_integer(&[*TRIAL], &mut trial).unwrap();
        inst.get_boolean(&[*FAILED], &mut failed).unwrap();
        (trial[0], failed[0] != 0)
    };
    let mut events = vec![];
    while t < 3.0 && events.len() < 2 {
        let dt = flags.next_event_time.map_or(h, |te| h.min(te - t));
        inst.get_derivatives(&mut dx).unwrap();
        (0..4).for_each(|i| x[i] += dt * dx[i]);
        t += dt;
        inst.set_time(t).unwrap();
        inst.set_continuous_states(&x).unwrap();
        let (mut enter, mut stop) = (true, true);
        inst.completed_integrator_step(true, &mut enter, &mut stop).unwrap();
        assert!(!enter && !stop);
        inst.get_event_indicators(&mut z).unwrap();
        if z.iter().any(|z| *z <= 0.0) && !trial(&mut inst).1 || flags.next_event_time.is_some_and(|te| t >= te) {
            ModelExchange::enter_event_mode(&mut inst).unwrap();
            flags.reset();
            inst.new_discrete_states(&mut flags).unwrap();
            inst.enter_continuous_time_mode().unwrap();
            inst.get_continuous_states(&mut x).unwrap();
            events.push((t, trial(&mut inst), flags.values_of_continuous_states_changed, flags.next_event_time));
        }
    }
    let (t_fail, (trial_at_fail, failed), moved, next) = events[0];
    assert_eq!((trial_at_fail, failed, moved), (1, true, false), "{events:?}");
    assert!((next.unwrap() - (t_fail + 0.01)).abs() < 1e-12, "the restart is scheduled restart_delay later");
    let (t_restart, (trial, failed), moved, next) = events[1];
    assert_eq!((trial, failed, moved, next), (2, false, true, None), "{events:?}");
    assert!((t_restart - (t_fail + 0.01)).abs() < 1e-12);
    let mut outputs = [0.0; 4];
    inst.get_real(&STATE[..], &mut outputs).unwrap();
    assert_eq!(outputs, x, "the state outputs are the reinitialized states");
    FmiInstance::terminate(&mut inst).unwrap();
}
