//! Classic fourth-order Runge-Kutta in equal substeps, with the input held constant over the
//! communication step (zero-order hold, as a digital controller applies it). One place for the
//! integrator of every plant of the project, so that their arithmetic, and hence their seeded
//! runs, are the same everywhere.

use crate::state::State;

/// One RK4 step of length `dt` of dx/dt = f(x).
#[inline]
pub fn step(f: impl Fn(&State) -> State, x: &State, dt: f64) -> State {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (0.5 * dt)));
    let k3 = f(&(x + k2 * (0.5 * dt)));
    let k4 = f(&(x + k3 * dt));
    x + (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0)
}

/// Integrates over `h`, rounded to the picosecond ([`communication_step`]), in the fewest equal
/// substeps no longer than `max_step`.
pub fn integrate(f: impl Fn(&State) -> State, x: &State, h: f64, max_step: f64) -> State {
    let n = integration_substeps(h, max_step);
    let h = communication_step(h);
    let dt = h / n as f64;
    let mut x = *x;
    for _ in 0..n {
        x = step(&f, &x, dt);
    }
    x
}

/// The step actually integrated for a communication step `h`: `h` rounded to the nearest multiple
/// of 1e-12 s. A master that computes its step as (t + 0.01) - t hands over 0.01 plus a rounding
/// error of up to half an ulp of t (7e-15 s at t = 100 s); in the unstable closed loop such an
/// error grows until a bang-bang decision flips, so the same run would differ between masters.
/// Rounded, that step is exactly 0.01 for t up to about 4000 s; 0.01 itself is unchanged, since
/// 1e10 / 1e12 is correctly rounded to the double nearest 0.01; and the change is far below the
/// integration error. Steps too small or too large to round keep their value.
pub fn communication_step(h: f64) -> f64 {
    const TICKS: f64 = 1e12;
    let rounded = (h * TICKS).round() / TICKS;
    if rounded > 0.0 && rounded.is_finite() { rounded } else { h }
}

/// The substeps [`integrate`] takes for a communication step `h`: what a bound on one call's
/// work must count.
pub fn integration_substeps(h: f64, max_step: f64) -> u64 {
    substeps(communication_step(h), max_step)
}

/// Number of substeps: ceil(h / max_step), with a relative slack of 1e-9 so that rounding never
/// adds a substep: 0.01 / 0.001 is 10, and so is a step a master computes as (t + 0.01) - t,
/// which at t = 200 s differs from 0.01 by 1e-12 relative (OMSimulator's fixed-step master does).
pub fn substeps(h: f64, max_step: f64) -> u64 {
    ((h / max_step) * (1.0 - 1e-9)).ceil().max(1.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substep_count_is_not_fooled_by_rounding() {
        assert_eq!(substeps(0.01, 0.001), 10);
        assert_eq!(substeps(0.01, 0.01), 1);
        assert_eq!(substeps(0.0105, 0.001), 11);
        assert_eq!(substeps(1e-5, 0.001), 1);
        for t in [1.0, 200.0, 1e4] {
            let h: f64 = (t + 0.01) - t;
            assert_ne!(h, 0.01, "the rounding this guards against happens at t = {t}");
            assert_eq!(substeps(h, 0.001), 10, "t = {t}");
        }
    }

    #[test]
    fn a_step_rounded_by_a_master_integrates_like_the_nominal_one() {
        for h in [0.01, 0.02, 0.005, 1e-9, 60.0, 1e9] {
            assert_eq!(communication_step(h), h, "nominal steps are unchanged");
        }
        for t in [1.0, 64.0, 200.0, 3000.0] {
            assert_eq!(communication_step((t + 0.01) - t), 0.01, "t = {t}");
        }
        for h in [5e-324, 1e-300, 1e300, f64::MAX] {
            assert_eq!(communication_step(h), h, "too small or too large to round");
        }
    }

    #[test]
    fn integrates_a_rotation_to_fourth_order() {
        // x1' = x2, x2' = -x1: the exact solution is a rotation.
        let f = |x: &State| State::new(x[1], -x[0], 0.0, 0.0);
        let x0 = State::new(1.0, 0.0, 0.0, 0.0);
        let exact = State::new(1f64.cos(), -1f64.sin(), 0.0, 0.0);
        let e1 = (integrate(f, &x0, 1.0, 0.1) - exact).norm();
        let e2 = (integrate(f, &x0, 1.0, 0.05) - exact).norm();
        assert!(((e1 / e2).log2() - 4.0).abs() < 0.2);
    }
}
