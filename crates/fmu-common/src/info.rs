//! What every FMU of the project says of itself, and the units its models use.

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

/// What every FMU of the project says of itself; the rest of its `ModelInfo`.
pub fn model_info(
    model_identifier: impl Into<fmi_layer::Name>,
    description: impl Into<fmi_layer::Name>,
    default_experiment: fmi_layer::DefaultExperiment,
) -> fmi_layer::ModelInfo {
    fmi_layer::ModelInfo {
        model_identifier: model_identifier.into(),
        description: description.into(),
        version: env!("CARGO_PKG_VERSION"),
        author: "pendubot-adhdp",
        license: "MIT OR Apache-2.0",
        units: units::all(),
        log_categories: vec![],
        default_experiment,
    }
}
