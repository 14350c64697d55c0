//! The trial events of a plant under Model Exchange.

/// The default `restart_delay`: one 10 ms control period, so that a master sampling the plant every
/// 10 ms sees the failed state (r = -1) once before the next trial starts, as under Co-Simulation.
pub const DEFAULT_RESTART_DELAY: f64 = 0.01;

/// What a plant does at a Model Exchange event, as [`TrialEvents::update`] decides it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrialEvent {
    /// Nothing changes.
    None,
    /// The state has left the failure box: the trial has failed (its state keeps evolving).
    Failed,
    /// Without restarts, the state has come back inside the box.
    Recovered,
    /// The next trial starts from the seeded start stream: the continuous states jump.
    Restart,
}

/// The trial logic of a plant under Model Exchange, where the host's solver integrates and the FMU
/// sees only events. The failure box is a pair of event indicators; at the state event where the
/// state leaves it the trial fails, and with restarts on, the next trial starts at a time event
/// `restart_delay` later (a reinitialization of the continuous states). A rising edge of the
/// `restart` input (a discrete input, set in Event Mode) starts the next trial at once, as
/// Modelica's `when restart then reinit(...)` would.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrialEvents {
    /// When the restart after the current trial's failure is due.
    restart_at: Option<f64>,
    /// The `restart` input at the last event, for its rising edge.
    restart_seen: bool,
}

impl TrialEvents {
    /// The events of a run that starts with the `restart` input at `restart` (not an edge).
    pub fn new(restart: bool) -> Self {
        Self { restart_at: None, restart_seen: restart }
    }

    /// Decides the event at `time`: `outside` is whether the state is outside the failure box now,
    /// `failed` whether the trial is marked failed.
    pub fn update(
        &mut self,
        time: f64,
        outside: bool,
        failed: bool,
        restart: bool,
        reset_on_failure: bool,
        restart_delay: f64,
    ) -> TrialEvent {
        let edge = restart && !self.restart_seen;
        self.restart_seen = restart;
        let due = self.restart_at.is_some_and(|t| time >= t - 1e-12 * t.abs().max(1.0));
        if edge || due {
            self.restart_at = None;
            return TrialEvent::Restart;
        }
        match (outside, failed) {
            (true, false) if reset_on_failure && restart_delay == 0.0 => TrialEvent::Restart,
            (true, false) => {
                if reset_on_failure {
                    self.restart_at = Some(time + restart_delay);
                }
                TrialEvent::Failed
            }
            (false, true) if !reset_on_failure => TrialEvent::Recovered,
            _ => TrialEvent::None,
        }
    }

    /// The next time event: the restart due after a failure.
    pub fn next_event_time(&self) -> Option<f64> {
        self.restart_at
    }

    /// Whether a restored value is consistent: a restart time, if any, is finite.
    pub fn is_valid(&self) -> bool {
        self.restart_at.is_none_or(f64::is_finite)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failure_schedules_the_restart_and_the_restart_clears_it() {
        let mut e = TrialEvents::new(false);
        assert_eq!(e.update(1.0, false, false, false, true, 0.01), TrialEvent::None);
        assert_eq!(e.update(1.5, true, false, false, true, 0.01), TrialEvent::Failed);
        assert_eq!(e.next_event_time(), Some(1.51));
        assert_eq!(e.update(1.505, true, true, false, true, 0.01), TrialEvent::None, "not due yet");
        assert_eq!(e.update(1.51, true, true, false, true, 0.01), TrialEvent::Restart);
        assert_eq!(e.next_event_time(), None);
        assert_eq!(
            e.update(1.51, false, false, false, true, 0.01),
            TrialEvent::None,
            "a second update changes nothing"
        );
    }

    #[test]
    fn restart_acts_on_its_rising_edge_and_a_zero_delay_at_the_failure() {
        let mut e = TrialEvents::new(true);
        assert_eq!(e.update(0.0, false, false, true, true, 0.01), TrialEvent::None, "held true from the start");
        assert_eq!(e.update(0.1, false, false, false, true, 0.01), TrialEvent::None);
        assert_eq!(e.update(0.2, false, false, true, true, 0.01), TrialEvent::Restart);
        assert_eq!(e.update(0.2, false, false, true, true, 0.01), TrialEvent::None, "once per edge");
        assert_eq!(e.update(0.3, true, false, true, true, 0.0), TrialEvent::Restart);
        assert_eq!(e.next_event_time(), None);
    }

    #[test]
    fn without_restarts_the_trial_follows_the_box() {
        let mut e = TrialEvents::new(false);
        assert_eq!(e.update(1.0, true, false, false, false, 0.01), TrialEvent::Failed);
        assert_eq!(e.next_event_time(), None);
        assert_eq!(e.update(2.0, false, true, false, false, 0.01), TrialEvent::Recovered);
    }
}
