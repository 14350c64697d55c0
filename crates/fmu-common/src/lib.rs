//! What the project's FMUs share beyond the generic FMI layer: the unit catalogue, the outputs
//! and the restart input of trial bookkeeping, and the trial events of the plants under Model
//! Exchange.

/// The units the project's models use, for `ModelInfo::units` (modelDescription.xml lists only
/// those a variable uses). Exponents of (kg, m, s, A, K, mol, cd, rad).
pub mod units {
    use fmi_layer::Unit;

    const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

    pub fn all() -> Vec<Unit> {
        vec![
            Unit::new("rad", [0, 0, 0, 0, 0, 0, 0, 1]).display("deg", DEG_PER_RAD),
            Unit::new("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]).display("deg/s", DEG_PER_RAD),
            Unit::new("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1]).display("deg/s2", DEG_PER_RAD),
            Unit::new("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
            Unit::new("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
            Unit::new("kg.m", [1, 1, 0, 0, 0, 0, 0, 0]),
            Unit::new("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
            Unit::new("m", [0, 1, 0, 0, 0, 0, 0, 0]),
            Unit::new("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
            Unit::new("N", [1, 1, -2, 0, 0, 0, 0, 0]),
            Unit::new("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
            Unit::new("s", [0, 0, 1, 0, 0, 0, 0, 0]).display("ms", 1000.0),
            // The gain and the weights of model_lqr's quadratic cost x'Qx + R tau^2 (dimensionless).
            Unit::new("N.m/rad", [1, 2, -2, 0, 0, 0, 0, -1]),
            Unit::new("N.m.s/rad", [1, 2, -1, 0, 0, 0, 0, -1]),
            Unit::new("1/rad2", [0, 0, 0, 0, 0, 0, 0, -2]),
            Unit::new("s2/rad2", [0, 0, 2, 0, 0, 0, 0, -2]),
            Unit::new("1/(N.m)2", [-2, -4, 4, 0, 0, 0, 0, 0]),
        ]
    }
}

use fmi_layer::{VarType, Variability, Variable};
use simkit::Trials;

/// The outputs every plant FMU has after its state, at value references `first` .. `first + 3`:
/// the reward `r` (eq. 22: -1 while the trial has failed, else 0), `failed`, `trial` and
/// `trial_steps`; `r` and `failed` are initially computed from the parameters `from`. Under Model
/// Exchange they change at events only, and `trial_steps` stays 0 (there are no steps).
pub fn trial_outputs<M: 'static>(
    first: u32,
    docs: [&str; 2],
    from: &[&'static str],
    trials: fn(&M) -> &Trials,
) -> Vec<Variable<M>> {
    let int = |lo| VarType::Integer { min: Some(lo), max: None, start: None };
    vec![
        Variable::real_output("r", first, Variability::Discrete, None, docs[0])
            .real_range(Some(-1.0), Some(0.0))
            .initially_from(from)
            .read(move |s| if trials(s).failed() { -1.0 } else { 0.0 }),
        Variable::output("failed", first + 1, Variability::Discrete, VarType::Boolean { start: None }, docs[1])
            .initially_from(from)
            .read(move |s| trials(s).failed()),
        Variable::output("trial", first + 2, Variability::Discrete, int(1), "Trial number, 1 for the first")
            .initially_from(&[])
            .read(move |s| trials(s).trial() as i32),
        Variable::output(
            "trial_steps",
            first + 3,
            Variability::Discrete,
            int(0),
            "Steps taken in the current trial, the failing step included (Co-Simulation; 0 under Model Exchange)",
        )
        .initially_from(&[])
        .read(move |s| trials(s).steps().min(i32::MAX as u64) as i32),
    ]
}

/// The `restart` input of every plant FMU: a master that ends a trial itself (a success, an
/// episode limit of a reinforcement-learning loop) sets it true for one step to start the plant's
/// next trial, drawn from the same seeded stream as a restart after a failure. A step taken while it
/// is true draws the start instead of integrating (its torque is ignored, as after a failure); it
/// is read at each step, not latched, so a master that leaves it true restarts at every step.
pub fn restart_input<M: 'static>(vr: u32, get: fn(&M) -> bool, set: fn(&mut M, bool)) -> Variable<M> {
    Variable::boolean_input(
        "restart",
        vr,
        false,
        "While true, each step starts the next trial from the seeded start stream instead of integrating, \
         as the step after a failure does; set it for one step to end a trial early",
    )
    .bind(get, set)
}

/// Where a plant's variables of its directional derivative sit: four continuous states at
/// `state_vr` .. `state_vr + 3` (outputs), their derivatives at `derivative_vr` .. + 3 and the
/// actuator input at `input_vr`.
#[derive(Clone, Copy, Debug)]
pub struct PlantLayout {
    pub state_vr: u32,
    pub derivative_vr: u32,
    pub input_vr: u32,
}

impl PlantLayout {
    /// `out = J seed`, with `partial(row, column)` the exact Jacobian of the state derivatives
    /// (rows in the state order) by (the four states, the input): a state derivative's row is
    /// that Jacobian's, a state output's the identity's, any other output's (reward, trial
    /// bookkeeping: piecewise constant) zero. The layer has checked every reference.
    pub fn directional_derivative(
        &self,
        partial: impl Fn(usize, usize) -> f64,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) {
        let in_block = |vr: u32, first: u32| (first..first + 4).contains(&vr).then(|| (vr - first) as usize);
        let column = |vr: u32| if vr == self.input_vr { 4 } else { (vr - self.state_vr) as usize };
        for (o, &unknown) in out.iter_mut().zip(unknowns) {
            *o = knowns
                .iter()
                .zip(seed)
                .map(|(&known, &dv)| {
                    let c = column(known);
                    let value = if let Some(row) = in_block(unknown, self.derivative_vr) {
                        partial(row, c)
                    } else if let Some(row) = in_block(unknown, self.state_vr) {
                        f64::from(u8::from(row == c))
                    } else {
                        0.0
                    };
                    value * dv
                })
                .sum();
        }
    }

    /// Whether `vr` is one of the state outputs.
    pub fn is_state_output(&self, vr: u32) -> bool {
        (self.state_vr..self.state_vr + 4).contains(&vr)
    }
}

/// The `restart_delay` parameter of every plant FMU (Model Exchange only).
pub fn restart_delay_parameter<M: 'static>(vr: u32, get: fn(&M) -> f64, set: fn(&mut M, f64)) -> Variable<M> {
    Variable::real_parameter(
        "restart_delay",
        vr,
        DEFAULT_RESTART_DELAY,
        Some("s"),
        "Model Exchange: time from the state event at which a trial fails to the time event at which the next \
         trial starts (0: at the failure event itself); Co-Simulation restarts on the step after the failing one",
    )
    .display_unit("ms")
    .real_range(Some(0.0), None)
    .bind(get, set)
}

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
