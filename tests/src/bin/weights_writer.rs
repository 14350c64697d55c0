//! Saves weights files to the path given, as fast as it can, forever: the victim of the
//! crash-safety test, which kills it with SIGKILL at random moments. Each save holds a different
//! network (and its `trials` counter), so a torn file could not pass for a good one.

fn main() {
    let path = std::path::PathBuf::from(std::env::args().nth(1).expect("usage: weights_writer <path>"));
    let mut learner =
        learners::AnyLearner::new(learners::LearnerConfig { n_hidden: 16, ..Default::default() }).expect("valid");
    for k in 0u64.. {
        // Change the weights between saves: a failure step moves the critic.
        learner.step(&[0.01 * (k % 7) as f64, 0.0, 0.0, 0.0], if k % 3 == 0 { -1.0 } else { 0.0 });
        learner.weights().save(&path).expect("save");
    }
}
