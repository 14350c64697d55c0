//! The weights-file parser and loader on arbitrary text: for a learner of every algorithm, an error
//! or a learner that steps with a bang-bang torque, never a panic; a refused file leaves the
//! learner unchanged.
#![no_main]

use learners::{Algorithm, AnyLearner, LearnerConfig, WeightsFile};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(file) = WeightsFile::parse("fuzz.json", text) else { return };
    for algorithm in [Algorithm::Adhdp, Algorithm::Hdp, Algorithm::ModelLqr] {
        let mut learner = AnyLearner::new(LearnerConfig { algorithm, ..LearnerConfig::default() }).unwrap();
        let before = learner.clone();
        match learner.load_weights(&file) {
            Ok(()) => assert!(learner.step(&[0.01, 0.0, 0.0, 0.0], 0.0).tau.abs() == 0.5),
            Err(_) => assert_eq!(learner, before),
        }
    }
});
