//! The trial bookkeeping every plant keeps the same way.

use serde::{Deserialize, Serialize};

/// Which trial a plant is in, how many steps into it, and whether it has failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Trials {
    /// 1 for the first trial.
    trial: u32,
    /// Integration steps taken in the current trial, the failing one included.
    steps: u64,
    failed: bool,
}

impl Trials {
    /// The first trial, from a start state that is already outside the bounds when `failed`.
    pub fn first(failed: bool) -> Self {
        Self { trial: 1, steps: 0, failed }
    }

    /// The next trial starts.
    pub fn next(&mut self, failed: bool) {
        self.trial += 1;
        self.steps = 0;
        self.failed = failed;
    }

    /// One integration step was taken; `failed` is whether its end state is outside the bounds.
    pub fn stepped(&mut self, failed: bool) {
        self.steps += 1;
        self.failed = failed;
    }

    /// Between steps (a Model Exchange event): the state left the bounds, or came back inside;
    /// no step is counted.
    pub fn set_failed(&mut self, failed: bool) {
        self.failed = failed;
    }

    pub fn trial(&self) -> u32 {
        self.trial
    }
    pub fn steps(&self) -> u64 {
        self.steps
    }
    pub fn failed(&self) -> bool {
        self.failed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_trials_and_steps() {
        let mut t = Trials::first(false);
        t.stepped(false);
        t.stepped(true);
        assert_eq!((t.trial(), t.steps(), t.failed()), (1, 2, true));
        t.next(false);
        assert_eq!((t.trial(), t.steps(), t.failed()), (2, 0, false));
    }
}
