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

/// `adhdp-run package` with `args`: (exit status success, stdout, stderr).
fn package(args: &[&std::ffi::OsStr]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_adhdp-run")).arg("package").args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// A folder with stand-ins of the library FMUs (`fmi2`, `fmi3`: which of the two), whose library
/// the packager copies without reading it.
fn library(dir: &std::path::Path, fmi2: bool, fmi3: bool) {
    let entry =
        |name: &str, bytes: &[u8], executable| fmu_pack::Entry { name: name.into(), bytes: bytes.to_vec(), executable };
    for (suffix, wanted) in [("", fmi2), ("-fmi3", fmi3)] {
        if wanted {
            let entries = [
                entry("modelDescription.xml", b"<fmiModelDescription/>", false),
                entry("binaries/x86_64-linux/ADHDPController.so", b"library", true),
            ];
            fmu_pack::write_archive(&dir.join(format!("ADHDPController{suffix}.fmu")), &entries).unwrap();
        }
    }
}

/// Every file under `dir`, by its path relative to `dir`, with its bytes.
fn tree(dir: &std::path::Path) -> Vec<(std::path::PathBuf, Vec<u8>)> {
    let mut files = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.is_dir() {
            files.push((path.strip_prefix(dir).unwrap().to_path_buf(), b"<dir>".to_vec()));
            files.extend(tree(&path).into_iter().map(|(p, b)| (path.strip_prefix(dir).unwrap().join(p), b)));
        } else {
            files.push((path.strip_prefix(dir).unwrap().to_path_buf(), std::fs::read(&path).unwrap()));
        }
    }
    files.sort();
    files
}

fn interface(dir: &std::path::Path, name: &str) -> std::path::PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(root.join("interfaces/pendubot.toml")).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text.replacen("name = \"Pendubot\"", &format!("name = \"{name}\""), 1)).unwrap();
    path
}

#[test]
fn packaging_writes_both_fmus_or_nothing_and_never_over_what_it_reads() {
    let dir = tempfile::tempdir().unwrap();
    let (from, out) = (dir.path().join("from"), dir.path().join("out"));
    std::fs::create_dir_all(&from).unwrap();
    let file = interface(dir.path(), "Rig");
    let os = |p: &std::path::Path| p.as_os_str().to_owned();
    let args =
        |from: &std::path::Path, out: &std::path::Path| [os(&file), "--from".into(), os(from), "--out".into(), os(out)];
    let run = |a: &[std::ffi::OsString]| package(&a.iter().map(|s| s.as_os_str()).collect::<Vec<_>>());

    // Only the FMI 2.0 library: nothing is written, not even the --out folder.
    library(&from, true, false);
    let (ok, _, err) = run(&args(&from, &out));
    assert!(!ok && err.contains("ADHDPController-fmi3.fmu"), "{err}");
    assert!(!out.exists(), "--out was created for nothing");

    library(&from, true, true);
    let (ok, said, err) = run(&args(&from, &out));
    assert!(ok, "{err}");
    assert_eq!(said.lines().count(), 2, "{said}");
    let written = tree(&out);
    assert_eq!(
        written.iter().map(|(p, _)| p.to_str().unwrap()).collect::<Vec<_>>(),
        ["RigController-fmi3.fmu", "RigController.fmu"]
    );
    // Packaged again over its own output: replaced, as a user re-packaging expects.
    let (ok, _, err) = run(&args(&from, &out));
    assert!(ok, "{err}");
    assert_eq!(tree(&out), written);

    // A directory where an FMU goes: refused, and nothing else is written or left behind.
    let blocked = dir.path().join("blocked");
    std::fs::create_dir_all(blocked.join("RigController-fmi3.fmu")).unwrap();
    let before = tree(&blocked);
    let (ok, _, err) = run(&args(&from, &blocked));
    assert!(!ok && err.contains("RigController-fmi3.fmu is a directory"), "{err}");
    assert_eq!(tree(&blocked), before);

    // A file that is not a packaged controller: refused, untouched; --force writes over it.
    let foreign = dir.path().join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("RigController.fmu"), b"my own notes").unwrap();
    let (ok, _, err) = run(&args(&from, &foreign));
    assert!(!ok && err.contains("is not a controller this packager wrote: --force writes over it"), "{err}");
    assert_eq!(tree(&foreign), [("RigController.fmu".into(), b"my own notes".to_vec())]);
    let mut forced = args(&from, &foreign).to_vec();
    forced.push("--force".into());
    let (ok, _, err) = run(&forced);
    assert!(ok, "{err}");
    assert_eq!(tree(&foreign), written);

    // A plant named so that its controller is the library: refused even with --force.
    let library_named = interface(dir.path(), "ADHDP");
    let before = tree(&from);
    let (ok, _, err) =
        run(&[os(&library_named), "--from".into(), os(&from), "--out".into(), os(&from), "--force".into()]);
    assert!(!ok && err.contains("which this packaging reads"), "{err}");
    assert_eq!(tree(&from), before, "the library FMUs are as they were");

    // --out naming a file.
    let (ok, _, err) = run(&args(&from, &foreign.join("RigController.fmu")));
    assert!(!ok && err.contains("is a file, not a directory"), "{err}");
    // A refused interface writes nothing.
    let long = dir.path().join("long.toml");
    std::fs::write(
        &long,
        std::fs::read_to_string(&file).unwrap().replacen(
            "name = \"Rig\"",
            &format!("name = \"{}\"", "R".repeat(300)),
            1,
        ),
    )
    .unwrap();
    let fresh = dir.path().join("fresh");
    let (ok, _, err) = run(&[os(&long), "--from".into(), os(&from), "--out".into(), os(&fresh)]);
    assert!(!ok && err.contains("plant.name has 300 characters; at most 64"), "{err}");
    assert!(!fresh.exists());
}
