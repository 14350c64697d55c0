//! What the project's FMUs share beyond the generic FMI layer: the unit catalogue and the
//! outputs and the restart input of trial bookkeeping.

/// The units the project's models use, for `ModelInfo::units` (modelDescription.xml lists only
/// those a variable uses). Exponents of (kg, m, s, A, K, mol, cd, rad).
pub mod units {
    use fmi2_cs::Unit;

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

use fmi2_cs::{VarType, Variability, Variable};
use simkit::Trials;

/// The outputs every plant FMU has after its state, at value references `first` .. `first + 3`:
/// the reward `r`, `failed`, `trial` and `trial_steps`; `r` and `failed` are initially computed
/// from the parameters `from`.
pub fn trial_outputs<M: 'static>(
    first: u32,
    docs: [&str; 2],
    from: &[&'static str],
    reward: fn(&M) -> f64,
    trials: fn(&M) -> &Trials,
) -> Vec<Variable<M>> {
    let int = |lo| VarType::Integer { min: Some(lo), max: None, start: None };
    vec![
        Variable::real_output("r", first, Variability::Discrete, None, docs[0])
            .real_range(Some(-1.0), Some(0.0))
            .initially_from(from)
            .read(reward),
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
            "Steps taken in the current trial, the failing step included",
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
