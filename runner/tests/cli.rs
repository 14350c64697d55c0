//! The runner as a command: what a shell pipeline sees.

use std::process::Command;

#[test]
fn a_reader_that_goes_away_ends_the_run_quietly() {
    // The reader of the runner's stdout is closed before the runner writes, as `| head` closes it
    // after its lines: the run must end with status 0 and no panic, not with a backtrace.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = Command::new(env!("CARGO_BIN_EXE_adhdp-run")).arg("options").stdout(writer).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "status {:?}, stderr: {stderr}", out.status);
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn output_reaches_a_reader_that_stays() {
    let out = Command::new(env!("CARGO_BIN_EXE_adhdp-run"))
        .args(["run", "--seed", "0", "--set", "max_trials=2"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("{\"seed\":0,") && text.ends_with("}\n"), "{text}");
}
