//! Crash safety of the weights file under SIGKILL, and memory safety of the FMUs under valgrind.

use std::process::Command;
use std::time::Duration;

#[test]
fn weights_file_survives_sigkill_at_random_moments() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("weights.json");
    let mut seen_complete = 0;
    for k in 0..60u64 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_weights_writer")).arg(&path).spawn().unwrap();
        // Kill anywhere from before the first save to deep inside a long stream of saves.
        std::thread::sleep(Duration::from_micros(500 + (k * 7919) % 20_000));
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        if path.exists() {
            let file = learners::WeightsFile::load(&path).unwrap_or_else(|e| panic!("after kill {k}: {e}"));
            assert_eq!(file.networks.map(|n| n.n_hidden), Some(16));
            seen_complete += 1;
        }
    }
    assert!(seen_complete > 40, "the writer got to save in most runs ({seen_complete})");
}

#[test]
fn a_read_only_directory_is_an_error_and_nothing_is_lost() {
    let dir = tempfile::tempdir().unwrap();
    let learner = learners::AnyLearner::new(learners::LearnerConfig::default()).unwrap();
    let good = dir.path().join("w.json");
    learner.weights().save(&good).unwrap();
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    let mut perms = std::fs::metadata(&ro).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    std::fs::set_permissions(&ro, perms).unwrap();
    let err = learner.weights().save(&ro.join("w.json"));
    // root may write anyway; the error path is then covered by a missing directory.
    match err {
        Ok(()) => assert!(learner.weights().save(&dir.path().join("missing/w.json")).is_err()),
        Err(e) => assert!(e.to_string().contains("cannot write weights file")),
    }
    assert_eq!(learners::WeightsFile::load(&good).unwrap(), learner.weights());
}

#[test]
fn fmus_are_clean_under_valgrind() {
    if Command::new("valgrind").arg("--version").output().is_err() {
        panic!("valgrind is not installed: scripts/setup installs it");
    }
    let out = Command::new("valgrind")
        .args([
            "--error-exitcode=99",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--show-leak-kinds=definite,indirect",
            "--quiet",
        ])
        .arg(env!("CARGO_BIN_EXE_fmu_soak"))
        .arg("1000")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "valgrind reported errors or leaks (exit {:?}):\n{stderr}", out.status.code());
    assert!(String::from_utf8_lossy(&out.stdout).contains("soak done"));
}
