//! Pendubot.fmu and ADHDPController.fmu coupled through the rust-fmi importer, Gauss-Seidel at
//! 10 ms, against the native runner on the same seeds; and the controller's persistence.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiInstance;
use importer_tests::fmu_path;

importer_tests::value_references!("Pendubot" { P_TAU = "tau", P_OUT = ["q1", "dq1", "q2", "dq2", "r"], P_FAILED = "failed", P_TRIAL_STEPS = "trial_steps", P_SEED = "seed" });
importer_tests::value_references!("ADHDPController" { C_IN = ["q1", "dq1", "q2", "dq2", "r"], C_TAU = "tau", C_TRIAL = "trial", C_SEED = "seed", C_WEIGHTS_FILE = "weights_file" });

// Plant value references.
// Controller value references.

fn start(import: &Fmi2Import, name: &str, seed_vr: u32, seed: i32, strings: &[(u32, &str)]) -> InstanceCS {
    let mut inst = import.instantiate_cs(name, false, true).unwrap();
    inst.set_integer(&[seed_vr], &[seed]).unwrap();
    for (vr, s) in strings {
        inst.set_string(&[*vr], &[std::ffi::CString::new(*s).unwrap()]).unwrap();
    }
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    inst
}

/// Per-trial lengths of a coupled run, ended like the native runner's.
fn coupled_run(
    plant: &mut InstanceCS,
    ctrl: &mut InstanceCS,
    max_trials: usize,
    success_steps: i32,
) -> (bool, Vec<u64>) {
    let (mut t, h) = (0.0, 0.01);
    let mut lengths = Vec::new();
    let mut x = [0.0; 5];
    loop {
        plant.get_real(&P_OUT[..], &mut x).unwrap();
        ctrl.set_real(&C_IN[..], &x).unwrap();
        ctrl.do_step(t, h, true).unwrap();
        let mut tau = [0.0];
        ctrl.get_real(&[*C_TAU], &mut tau).unwrap();
        let (mut failed, mut steps) = ([0], [0]);
        plant.get_boolean(&[*P_FAILED], &mut failed).unwrap();
        plant.get_integer(&[*P_TRIAL_STEPS], &mut steps).unwrap();
        if failed[0] != 0 {
            lengths.push(steps[0] as u64);
            if lengths.len() >= max_trials {
                return (false, lengths);
            }
        }
        plant.set_real(&[*P_TAU], &tau).unwrap();
        plant.do_step(t, h, true).unwrap();
        t += h;
        plant.get_integer(&[*P_TRIAL_STEPS], &mut steps).unwrap();
        if steps[0] >= success_steps {
            lengths.push(steps[0] as u64);
            return (true, lengths);
        }
    }
}

#[test]
fn coupled_fmus_match_the_native_runner_trial_for_trial() {
    let plant_fmu: Fmi2Import = fmi::import::from_path(fmu_path("Pendubot")).unwrap();
    let ctrl_fmu: Fmi2Import = fmi::import::from_path(fmu_path("ADHDPController")).unwrap();
    let protocol = experiment::Protocol { max_trials: 8, success_steps: 1500, step_size: 0.01 };
    let cfg = experiment::ExperimentConfig { protocol, ..Default::default() };
    for seed in [0, 1, 2] {
        let mut plant = start(&plant_fmu, "plant", *P_SEED, seed, &[]);
        let mut ctrl = start(&ctrl_fmu, "ctrl", *C_SEED, seed, &[]);
        let (success, lengths) = coupled_run(&mut plant, &mut ctrl, 8, 1500);
        let native = experiment::run(&cfg, seed as u64).unwrap();
        assert_eq!((success, &lengths), (native.success, &native.trial_lengths), "seed {seed}");
        assert!(lengths.len() >= 2, "several trials were compared");
        let mut trial = [0];
        ctrl.get_integer(&[*C_TRIAL], &mut trial).unwrap();
        assert_eq!(trial[0] as usize, lengths.len() + usize::from(!success), "the controller counted the same trials");
    }
}

#[test]
fn weights_file_carries_learning_across_instances() {
    let plant_fmu: Fmi2Import = fmi::import::from_path(fmu_path("Pendubot")).unwrap();
    let ctrl_fmu: Fmi2Import = fmi::import::from_path(fmu_path("ADHDPController")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("weights.json");
    let file_s = file.to_str().unwrap();
    // First instance trains for a few trials and saves at fmi2Terminate.
    let mut plant = start(&plant_fmu, "plant", *P_SEED, 4, &[]);
    let mut ctrl = start(&ctrl_fmu, "ctrl", *C_SEED, 4, &[(*C_WEIGHTS_FILE, file_s)]);
    coupled_run(&mut plant, &mut ctrl, 4, 100_000);
    FmiInstance::terminate(&mut ctrl).unwrap();
    let saved = learners::WeightsFile::load(&file).unwrap();
    assert_eq!(saved.trials, 4);
    // A second instance with another seed starts from those weights, not from its own.
    let x = [0.01, 0.02, -0.01, 0.0, 0.0];
    let step_once = |inst: &mut InstanceCS| {
        inst.set_real(&C_IN[..], &x).unwrap();
        inst.do_step(0.0, 0.01, true).unwrap();
        let mut u = [0.0];
        inst.get_real(&[importer_tests::vr("ADHDPController", "u")], &mut u).unwrap();
        u[0]
    };
    let u_fresh = step_once(&mut start(&ctrl_fmu, "fresh", *C_SEED, 99, &[]));
    let u_loaded = step_once(&mut start(&ctrl_fmu, "loaded", *C_SEED, 99, &[(*C_WEIGHTS_FILE, file_s)]));
    let expected = {
        let cfg = learners::LearnerConfig { seed: 99, ..Default::default() };
        let mut l = learners::AnyLearner::new(cfg).unwrap();
        l.load_weights(&saved).unwrap();
        l.step(&[x[0], x[1], x[2], x[3]], 0.0).u
    };
    assert_eq!(u_loaded, expected);
    assert_ne!(u_fresh, u_loaded);
}

#[test]
fn coupled_runs_on_threads_equal_the_same_runs_one_after_another() {
    let run = |seed: i32| {
        let plant_fmu: Fmi2Import = fmi::import::from_path(fmu_path("Pendubot")).unwrap();
        let ctrl_fmu: Fmi2Import = fmi::import::from_path(fmu_path("ADHDPController")).unwrap();
        let mut plant = start(&plant_fmu, "plant", *P_SEED, seed, &[]);
        let mut ctrl = start(&ctrl_fmu, "ctrl", *C_SEED, seed, &[]);
        coupled_run(&mut plant, &mut ctrl, 5, 1000)
    };
    let seeds = [10, 11, 12, 13, 14, 15];
    let sequential: Vec<_> = seeds.iter().map(|&s| run(s)).collect();
    let threaded: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds.iter().map(|&s| scope.spawn(move || run(s))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, threaded);
    assert!(sequential.windows(2).any(|w| w[0] != w[1]), "different seeds give different runs");
}
