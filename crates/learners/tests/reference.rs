//! The learners' steps against answers computed independently (tests/data/reference_steps.json,
//! written by tests/python/make_reference_steps.py): ADHDP(lambda) and HDP(lambda) by a NumPy
//! implementation of the paper's networks, trace and training loops (every trace kind, both
//! critic rules, every trace-cycle mode, both activations, failures among the steps), model_lqr's
//! least squares by NumPy and its LQR design by scipy's solve_discrete_are. Each case is a learner's
//! state before a step; the step here must give the reference's weights, trace, model and report,
//! to 1e-12 (the network learners and the information sums) or 1e-9 relative (the design, which
//! scipy solves another way).

use learners::AnyLearner;
use serde_json::Value;

fn close(ours: &Value, theirs: &Value, tolerance: f64, at: &str, errors: &mut Vec<String>) {
    match (ours, theirs) {
        (Value::Object(a), Value::Object(b)) => {
            for (key, value) in b {
                match a.get(key) {
                    Some(mine) => close(mine, value, tolerance, &format!("{at}.{key}"), errors),
                    None => errors.push(format!("{at}.{key}: missing")),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                close(x, y, tolerance, &format!("{at}[{i}]"), errors);
            }
        }
        (Value::Number(_), Value::Number(_)) => {
            let (x, y) = (ours.as_f64().unwrap(), theirs.as_f64().unwrap());
            if (x - y).abs() > tolerance * (1.0 + y.abs()) {
                errors.push(format!("{at}: {x} here, {y} in the reference"));
            }
        }
        _ if ours == theirs => {}
        _ => errors.push(format!("{at}: {ours} here, {theirs} in the reference")),
    }
}

#[test]
fn every_learner_step_gives_the_independent_references_answer() {
    let text = include_str!("data/reference_steps.json");
    let fixture: Value = serde_json::from_str(text).unwrap();
    let cases = fixture["cases"].as_array().unwrap();
    assert!(cases.len() >= 45, "{} cases", cases.len());
    let mut failures = Vec::new();
    for (k, case) in cases.iter().enumerate() {
        let mut learner: AnyLearner = serde_json::from_value(case["before"].clone()).unwrap();
        let s: Vec<f64> = serde_json::from_value(case["step"].clone()).unwrap();
        let report = learner.step(&[s[0], s[1], s[2], s[3]], s[4]);
        let after = serde_json::to_value(&learner).unwrap();
        let lqr = case["expected"].get("ModelLqr").is_some();
        let mut errors = Vec::new();
        if lqr {
            let (mine, theirs) = (&after["ModelLqr"], &case["expected"]["ModelLqr"]);
            close(&mine["info"], &theirs["info"], 1e-12, "info", &mut errors);
            close(&mine["cross"], &theirs["cross"], 1e-12, "cross", &mut errors);
            // Relative to the design's scale: X is in the tens of thousands. A matrix is stored as
            // [column-major entries, rows, columns].
            for (key, value) in theirs["design"].as_object().unwrap() {
                let entries = |v: &Value| v[0].as_array().cloned().unwrap_or_default();
                let scale = entries(value).iter().map(|v| v.as_f64().unwrap().abs()).fold(0.0, f64::max);
                let scaled = |v: &Value| -> Value {
                    entries(v).iter().map(|x| Value::from(x.as_f64().unwrap() / scale)).collect()
                };
                let at = format!("design.{key}");
                close(&scaled(&mine["design"][key]), &scaled(value), 1e-9, &at, &mut errors);
                let shape = |v: &Value| (v[1].clone(), v[2].clone());
                if shape(&mine["design"][key]) != shape(value) {
                    errors.push(format!(
                        "{at}: shape {:?} here, {:?} in the reference",
                        shape(&mine["design"][key]),
                        shape(value)
                    ));
                }
            }
        } else {
            close(&after, &case["expected"], 1e-12, "after", &mut errors);
        }
        let tolerance = if lqr { 1e-9 } else { 1e-12 };
        close(&serde_json::to_value(report).unwrap(), &case["report"], tolerance, "report", &mut errors);
        if !errors.is_empty() {
            let variant = case["before"].as_object().unwrap().keys().next().unwrap().clone();
            failures.push(format!("case {k} ({variant}): {}", errors[..errors.len().min(5)].join("; ")));
        }
    }
    assert!(failures.is_empty(), "{} of {} cases differ:\n{}", failures.len(), cases.len(), failures.join("\n"));
}
