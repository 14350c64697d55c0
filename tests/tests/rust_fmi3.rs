//! The FMI 3.0 FMUs through the rust-fmi importer (`fmi` crate, FMI 3): Pendubot-fmi3.fmu stepped
//! in Co-Simulation gives the FMI 2.0 FMU's states bit for bit, and integrated under Model
//! Exchange it raises the failure and restart events; the controller steps too.

use fmi::EventFlags;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::{FmiImport, FmiInstance};
use importer_tests::fmu_path;

importer_tests::value_references!("Pendubot" { TAU = "tau", STATE = ["q1", "dq1", "q2", "dq2"], TRIAL = "trial", FAILED = "failed", SEED = "seed" });

fn import() -> Fmi3Import {
    fmi::import::from_path(fmu_path("Pendubot-fmi3")).expect("rust-fmi parses and unpacks Pendubot-fmi3.fmu")
}

#[test]
fn the_fmi3_model_descriptions_parse_strictly() {
    for name in ["Pendubot-fmi3", "CartPole-fmi3", "ADHDPController-fmi3"] {
        let import: Fmi3Import = fmi::import::from_path(fmu_path(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let md = import.model_description();
        assert_eq!(md.fmi_version, "3.0");
        assert!(md.co_simulation.is_some(), "{name}");
        assert_eq!(md.model_exchange.is_some(), name != "ADHDPController-fmi3", "{name}");
    }
}

#[test]
fn co_simulation_gives_the_fmi2_states_bit_for_bit() {
    let import = import();
    let mut fmi3 = import.instantiate_cs("plant", false, true, false, false, &[]).expect("instantiates");
    fmi3.set_int32(&[*SEED], &[9]).unwrap();
    Common::enter_initialization_mode(&mut fmi3, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut fmi3).unwrap();
    let import2: Fmi2Import = fmi::import::from_path(fmu_path("Pendubot")).unwrap();
    let mut fmi2 = import2.instantiate_cs("plant", false, true).unwrap();
    fmi2.set_integer(&[*SEED], &[9]).unwrap();
    FmiInstance::enter_initialization_mode(&mut fmi2, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut fmi2).unwrap();
    let (mut t, mut trials) = (0.0, 1);
    for _ in 0..2000 {
        let (mut x3, mut x2) = ([0.0; 4], [0.0; 4]);
        fmi3.get_float64(&STATE[..], &mut x3).unwrap();
        fmi2.get_real(&STATE[..], &mut x2).unwrap();
        assert_eq!(x3, x2, "at t = {t}");
        let tau = if x3[0] + 0.3 * x3[1] > 0.0 { -0.5 } else { 0.5 };
        fmi3.set_float64(&[*TAU], &[tau]).unwrap();
        fmi2.set_real(&[*TAU], &[tau]).unwrap();
        let (mut event, mut stop, mut early, mut last) = (true, true, true, -1.0);
        fmi3.do_step(t, 0.01, true, &mut event, &mut stop, &mut early, &mut last).unwrap();
        fmi2.do_step(t, 0.01, true).unwrap();
        t += 0.01;
        assert_eq!((event, stop, early), (false, false, false));
        assert!((last - t).abs() < 1e-12);
        let mut trial = [0];
        fmi3.get_int32(&[*TRIAL], &mut trial).unwrap();
        trials = trials.max(trial[0]);
    }
    assert!(trials > 1, "the run goes through trials");
    Common::terminate(&mut fmi3).unwrap();
}

#[test]
fn model_exchange_raises_the_failure_and_restart_events() {
    let import = import();
    let mut inst = import.instantiate_me("plant", false, true).expect("instantiates for Model Exchange");
    inst.set_int32(&[*SEED], &[7]).unwrap();
    Common::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = EventFlags::default();
    inst.update_discrete_states(&mut flags).unwrap();
    // FMI 3.0 answers the counts in Instantiated and Event Mode (sections 2.3.2, 2.3.5).
    assert_eq!(
        (inst.get_number_of_continuous_states().unwrap(), inst.get_number_of_event_indicators().unwrap()),
        (4, 2)
    );
    inst.enter_continuous_time_mode().unwrap();
    assert!(inst.get_number_of_continuous_states().is_err(), "not in Continuous-Time Mode");
    inst.set_float64(&[*TAU], &[0.5]).unwrap();
    let (h, mut t): (f64, f64) = (1e-3, 0.0);
    let (mut x, mut dx, mut z) = ([0.0; 4], [0.0; 4], [0.0; 2]);
    inst.get_continuous_states(&mut x).unwrap();
    let mut events = vec![];
    while t < 3.0 && events.len() < 2 {
        let dt = flags.next_event_time.map_or(h, |te| h.min(te - t));
        inst.get_continuous_state_derivatives(&mut dx).unwrap();
        (0..4).for_each(|i| x[i] += dt * dx[i]);
        t += dt;
        inst.set_time(t).unwrap();
        inst.set_continuous_states(&x).unwrap();
        inst.get_event_indicators(&mut z).unwrap();
        let mut failed = [false];
        inst.get_boolean(&[*FAILED], &mut failed).unwrap();
        if z.iter().any(|z| *z <= 0.0) && !failed[0] || flags.next_event_time.is_some_and(|te| t >= te) {
            Common::enter_event_mode(&mut inst).unwrap();
            flags.reset();
            inst.update_discrete_states(&mut flags).unwrap();
            inst.enter_continuous_time_mode().unwrap();
            inst.get_continuous_states(&mut x).unwrap();
            let (mut trial, mut failed) = ([0], [false]);
            inst.get_int32(&[*TRIAL], &mut trial).unwrap();
            inst.get_boolean(&[*FAILED], &mut failed).unwrap();
            events.push((t, trial[0], failed[0], flags.values_of_continuous_states_changed, flags.next_event_time));
        }
    }
    let (t_fail, trial, failed, moved, next) = events[0];
    assert_eq!((trial, failed, moved), (1, true, false), "{events:?}");
    assert!((next.unwrap() - (t_fail + 0.01)).abs() < 1e-12);
    let (_, trial, failed, moved, next) = events[1];
    assert_eq!((trial, failed, moved, next), (2, false, true, None), "{events:?}");
    Common::terminate(&mut inst).unwrap();
}

#[test]
fn the_fmi3_controller_steps_and_reads_its_enumerations_as_int64() {
    let import: Fmi3Import = fmi::import::from_path(fmu_path("ADHDPController-fmi3")).unwrap();
    let algorithm = importer_tests::vr("ADHDPController", "algorithm");
    let tau = importer_tests::vr("ADHDPController", "tau");
    let mut inst = import.instantiate_cs("controller", false, true, false, false, &[]).unwrap();
    Common::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    inst.set_int64(&[algorithm], &[2]).unwrap();
    assert!(inst.set_int64(&[algorithm], &[3]).is_err(), "not an item's value");
    assert!(inst.set_int32(&[algorithm], &[1]).is_err(), "an Enumeration is not an Int32 variable");
    Common::exit_initialization_mode(&mut inst).unwrap();
    let mut value = [-1i64];
    inst.get_int64(&[algorithm], &mut value).unwrap();
    assert_eq!(value, [2]);
    let (mut event, mut stop, mut early, mut last) = (false, false, false, 0.0);
    let mut t = 0.0;
    for _ in 0..100 {
        inst.do_step(t, 0.01, true, &mut event, &mut stop, &mut early, &mut last).unwrap();
        t += 0.01;
    }
    let mut torque = [f64::NAN];
    inst.get_float64(&[tau], &mut torque).unwrap();
    assert!(torque[0].abs() <= 0.5 + 1e-12, "a bounded torque: {torque:?}");
    Common::terminate(&mut inst).unwrap();
}
