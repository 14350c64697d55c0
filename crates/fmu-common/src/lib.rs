//! What the project's FMUs share beyond the generic FMI layer.

/// The units the project's models use, for `ModelInfo::units` (modelDescription.xml lists only
/// those a variable uses). Exponents of (kg, m, s, A, K, mol, cd, rad).
pub mod units {
    use fmi2_cs::Unit;

    const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

    pub fn all() -> Vec<Unit> {
        vec![
            Unit::new("rad", [0, 0, 0, 0, 0, 0, 0, 1]).display("deg", DEG_PER_RAD),
            Unit::new("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]).display("deg/s", DEG_PER_RAD),
            Unit::new("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
            Unit::new("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
            Unit::new("kg.m", [1, 1, 0, 0, 0, 0, 0, 0]),
            Unit::new("m/s2", [0, 1, -2, 0, 0, 0, 0, 0]),
            Unit::new("m", [0, 1, 0, 0, 0, 0, 0, 0]),
            Unit::new("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
            Unit::new("N", [1, 1, -2, 0, 0, 0, 0, 0]),
            Unit::new("kg", [1, 0, 0, 0, 0, 0, 0, 0]),
            Unit::new("s", [0, 0, 1, 0, 0, 0, 0, 0]).display("ms", 1000.0),
        ]
    }
}
