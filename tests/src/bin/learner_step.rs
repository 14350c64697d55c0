//! One learner step laid bare, for the tests that check the learners against an independent
//! implementation (tests/python/test_learner_reference.py): reads
//! `{"config": <LearnerConfig>, "steps": [[q1, dq1, q2, dq2, r], ...]}` on stdin, runs every step
//! but the last, and writes `{"before": <learner>, "report": <StepReport>, "after": <learner>}` of
//! the last step as JSON (the learner in its serde form, every float exactly). A request may give
//! `"learner": <learner>` (a `before` of an earlier answer, edited) instead of `"config"`: the steps
//! then start from it. With `"reports": true` it writes `{"reports": [<StepReport>, ...]}`, one
//! report per step, instead (a run replayed from recorded inputs). With `--defaults` it writes the
//! default configuration.

use std::io::Read;

use learners::{AnyLearner, LearnerConfig};

#[derive(serde::Deserialize)]
struct Request {
    config: Option<LearnerConfig>,
    learner: Option<AnyLearner>,
    steps: Vec<[f64; 5]>,
    #[serde(default)]
    reports: bool,
}

fn main() {
    if std::env::args().any(|a| a == "--defaults") {
        println!("{}", serde_json::to_string(&LearnerConfig::default()).expect("serializes"));
        return;
    }
    let mut text = String::new();
    std::io::stdin().read_to_string(&mut text).expect("stdin");
    let request: Request = serde_json::from_str(&text).expect("a request: {\"config\": ..., \"steps\": [...]}");
    let mut learner = match (request.learner, request.config) {
        (Some(learner), _) => learner,
        (None, Some(config)) => AnyLearner::new(config).unwrap_or_else(|m| panic!("{m}")),
        (None, None) => panic!("a request gives \"config\" or \"learner\""),
    };
    if request.reports {
        let reports: Vec<_> = request.steps.iter().map(|s| learner.step(&[s[0], s[1], s[2], s[3]], s[4])).collect();
        println!("{}", serde_json::json!({ "reports": reports }));
        return;
    }
    let (last, warmup) = request.steps.split_last().expect("at least one step");
    for s in warmup {
        learner.step(&[s[0], s[1], s[2], s[3]], s[4]);
    }
    let before = serde_json::to_value(&learner).expect("serializes");
    let report = learner.step(&[last[0], last[1], last[2], last[3]], last[4]);
    let out = serde_json::json!({"before": before, "report": report, "after": learner});
    println!("{}", serde_json::to_string(&out).expect("serializes"));
}
