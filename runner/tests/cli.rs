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

fn runner(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_adhdp-run")).args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn table_rows_follow_the_algorithm() {
    let rows = |sets: &[&str]| -> Vec<(String, f64)> {
        let mut args = vec!["rows", "--lambda", "0.5"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let doc: serde_json::Value = serde_json::from_str(&runner(&args)).unwrap();
        doc.as_array()
            .unwrap()
            .iter()
            .map(|r| (r["name"].as_str().unwrap().to_owned(), r["lambda"].as_f64().unwrap()))
            .collect()
    };
    assert_eq!(rows(&[]), [("ADHDP".into(), 0.0), ("ADHDP(λ)".into(), 0.5)]);
    assert_eq!(rows(&["algorithm=hdp"]), [("HDP".into(), 0.0), ("HDP(λ)".into(), 0.5)]);
    assert_eq!(rows(&["algorithm=model_lqr"]), [("model_lqr".into(), 0.5)]);
}

#[test]
fn the_exact_lqr_weights_file_plays_the_ceiling() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("exact.json");
    let file = path.to_str().unwrap();
    let said = runner(&["exact-lqr", "--set", "theta2=0.0106", "--out", file]);
    assert!(said.contains("exact bang-bang LQR: K = ["), "{said}");
    let weights = format!("weights_file={file}");
    for seed in ["3", "4", "5"] {
        let sets = ["algorithm=model_lqr", "learning=false", "theta2=0.0106", "max_trials=1", &weights];
        let mut args = vec!["run", "--seed", seed];
        for s in &sets {
            args.extend(["--set", s]);
        }
        let run: serde_json::Value = serde_json::from_str(&runner(&args)).unwrap();
        assert_eq!(run["success"], true, "seed {seed}: {run}");
    }
    // Another algorithm refuses the file, by name.
    let out = Command::new(env!("CARGO_BIN_EXE_adhdp-run")).args(["run", "--set", &weights]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("set algorithm = model_lqr"));
}
