//! Equation 21: tau = D(q) q'' + C(q, q') q' + G(q), with the five lumped parameters theta1..theta5.
//!
//! The paper prints the lower-left entry of D as `theta2 + theta3 cos q3`; D is symmetric and the
//! pendubot has no q3, so it is `theta2 + theta3 cos q2` here.

use nalgebra::{Matrix2, Matrix4, Vector2, Vector4};
use serde::{Deserialize, Serialize};

/// `(q1, dq1, q2, dq2)`: angles in rad, angular velocities in rad/s.
pub use simkit::State;

simkit::named_reals! {
    /// theta1..theta5 as in eq. 21 (kg.m2 for theta1..theta3, kg.m for theta4 and theta5).
    pub struct Theta[5] { theta1, theta2, theta3, theta4, theta5 }
}

impl Default for Theta {
    fn default() -> Self {
        PendubotParams::PAPER.theta
    }
}

/// The lumped parameters of eq. 21 and gravity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PendubotParams {
    pub theta: Theta,
    /// Gravitational acceleration (m/s2).
    pub g: f64,
}

impl Default for PendubotParams {
    fn default() -> Self {
        Self::PAPER
    }
}

impl PendubotParams {
    /// The values printed in the paper (theta2 = 0.0306).
    pub const PAPER: Self = Self { theta: Theta([0.0308, 0.0306, 0.0095, 0.2087, 0.0630]), g: 9.81 };
    /// The published laboratory pendubot (Block & Spong), which differs from the paper in theta2 only.
    pub const LAB: Self = Self { theta: Theta([0.0308, 0.0106, 0.0095, 0.2087, 0.0630]), g: 9.81 };

    /// Checks that the parameters describe a physical pendubot. D(q) is positive definite for
    /// every q exactly when theta1 > 0, theta2 > 0 and theta1 theta2 > theta3^2, because
    /// det D(q) = theta1 theta2 - theta3^2 cos^2 q2.
    pub fn validate(&self) -> Result<(), String> {
        for (name, value) in Theta::NAMES.iter().zip(self.theta.0) {
            if !value.is_finite() {
                return Err(format!("{name} = {value} must be finite"));
            }
        }
        let [t1, t2, t3, t4, t5] = self.theta.0;
        if t1 <= 0.0 {
            return Err(format!("theta1 = {t1} must be > 0 (an inertia, kg.m2)"));
        }
        if t2 <= 0.0 {
            return Err(format!("theta2 = {t2} must be > 0 (an inertia, kg.m2)"));
        }
        if t1 * t2 <= t3 * t3 {
            return Err(format!(
                "theta1 * theta2 = {} must exceed theta3^2 = {} so that D(q) is positive definite",
                t1 * t2,
                t3 * t3
            ));
        }
        if t4 < 0.0 || t5 < 0.0 {
            return Err(format!("theta4 = {t4} and theta5 = {t5} must be >= 0 (mass times length, kg.m)"));
        }
        if !(self.g.is_finite() && self.g >= 0.0) {
            return Err(format!("g = {} must be finite and >= 0 (m/s2)", self.g));
        }
        Ok(())
    }

    /// The inertia matrix D(q).
    pub fn inertia(&self, q2: f64) -> Matrix2<f64> {
        let [t1, t2, t3, _, _] = self.theta.0;
        let c2 = libm::cos(q2);
        let off = t2 + t3 * c2;
        Matrix2::new(t1 + t2 + 2.0 * t3 * c2, off, off, t2)
    }

    /// Time derivative of the state under a torque `tau` (N.m) on joint 1.
    pub fn derivative(&self, x: &State, tau: f64) -> State {
        let [_, _, t3, t4, t5] = self.theta.0;
        let (q1, dq1, q2, dq2) = (x[0], x[1], x[2], x[3]);
        let (s2, s12) = (libm::sin(q2), libm::sin(q1 + q2));
        // C(q, dq) dq
        let coriolis = Vector2::new(-t3 * dq2 * s2 * dq1 - t3 * (dq2 + dq1) * s2 * dq2, t3 * dq1 * s2 * dq1);
        let gravity = Vector2::new(-t4 * self.g * libm::sin(q1) - t5 * self.g * s12, -t5 * self.g * s12);
        let rhs = Vector2::new(tau, 0.0) - coriolis - gravity;
        let ddq = solve_2x2(&self.inertia(q2), &rhs);
        Vector4::new(dq1, ddq[0], dq2, ddq[1])
    }

    /// Total energy 1/2 dq' D dq + theta4 g cos q1 + theta5 g cos(q1 + q2) (J). Conserved with
    /// zero torque.
    pub fn energy(&self, x: &State) -> f64 {
        let [_, _, _, t4, t5] = self.theta.0;
        let dq = Vector2::new(x[1], x[3]);
        0.5 * dq.dot(&(self.inertia(x[2]) * dq)) + t4 * self.g * libm::cos(x[0]) + t5 * self.g * libm::cos(x[0] + x[2])
    }

    /// The analytic linearization dx/dt = A x + B tau at the upright equilibrium.
    pub fn linearize_upright(&self) -> (Matrix4<f64>, Vector4<f64>) {
        let [_, _, _, t4, t5] = self.theta.0;
        let g = self.g;
        let d0_inv = self.inertia(0.0).try_inverse().expect("D(0) is positive definite for valid parameters");
        // -G(q) to first order in q; C(q, dq) dq is second order in dq and drops out.
        let stiffness = Matrix2::new((t4 + t5) * g, t5 * g, t5 * g, t5 * g);
        let k = d0_inv * stiffness;
        let b = d0_inv * Vector2::new(1.0, 0.0);
        #[rustfmt::skip]
        let a = Matrix4::new(
            0.0,     1.0, 0.0,     0.0,
            k[(0, 0)], 0.0, k[(0, 1)], 0.0,
            0.0,     0.0, 0.0,     1.0,
            k[(1, 0)], 0.0, k[(1, 1)], 0.0,
        );
        (a, Vector4::new(0.0, b[0], 0.0, b[1]))
    }
}

/// The exact Jacobian of [`PendubotParams::derivative`]: columns are d/d(q1, dq1, q2, dq2, tau)
/// of the rows (dq1, q1'', dq2, q2''), analytic from eq. 21 (what a directional derivative of
/// `der(x)` returns). With q'' = D(q2)^-1 r(q, dq, tau),
/// d q''/dz = D^-1 (dr/dz - dD/dz q''), and only q2 moves D.
impl PendubotParams {
    pub fn jacobian(&self, x: &State, tau: f64) -> nalgebra::Matrix4x5<f64> {
        let [_, _, t3, t4, t5] = self.theta.0;
        let g = self.g;
        let (q1, dq1, q2, dq2) = (x[0], x[1], x[2], x[3]);
        let (s2, c2) = (libm::sin(q2), libm::cos(q2));
        let c1 = libm::cos(q1);
        let c12 = libm::cos(q1 + q2);
        let d = self.inertia(q2);
        let ddq = {
            let f = self.derivative(x, tau);
            Vector2::new(f[1], f[3])
        };
        // dr/dz for z = (q1, dq1, q2, dq2, tau), r = (r1, r2) the right-hand side of D q'' = r.
        let velocity_terms = 2.0 * dq1 * dq2 + dq2 * dq2;
        #[rustfmt::skip]
        let dr = nalgebra::Matrix2x5::new(
            t4 * g * c1 + t5 * g * c12, 2.0 * t3 * s2 * dq2,  t3 * c2 * velocity_terms + t5 * g * c12, 2.0 * t3 * s2 * (dq1 + dq2), 1.0,
            t5 * g * c12,               -2.0 * t3 * s2 * dq1, -t3 * c2 * dq1 * dq1 + t5 * g * c12,     0.0,                         0.0,
        );
        let d_inertia_dq2 = Matrix2::new(-2.0 * t3 * s2, -t3 * s2, -t3 * s2, 0.0);
        let mut rhs = dr;
        let moved = d_inertia_dq2 * ddq;
        rhs[(0, 2)] -= moved[0];
        rhs[(1, 2)] -= moved[1];
        let dddq = d.try_inverse().expect("D(q) is positive definite for valid parameters") * rhs;
        let mut j = nalgebra::Matrix4x5::zeros();
        j[(0, 1)] = 1.0;
        j[(2, 3)] = 1.0;
        for c in 0..5 {
            j[(1, c)] = dddq[(0, c)];
            j[(3, c)] = dddq[(1, c)];
        }
        j
    }
}

/// Cramer's rule for the symmetric positive definite 2x2 inertia matrix: exact and branch-free,
/// cheaper than a general LU in the integrator's inner loop.
fn solve_2x2(m: &Matrix2<f64>, rhs: &Vector2<f64>) -> Vector2<f64> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    Vector2::new((m[(1, 1)] * rhs[0] - m[(0, 1)] * rhs[1]) / det, (m[(0, 0)] * rhs[1] - m[(1, 0)] * rhs[0]) / det)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn integrate(p: &PendubotParams, x: &State, tau: f64, h: f64, max_step: f64) -> State {
        simkit::rk4::integrate(|x| p.derivative(x, tau), x, h, max_step)
    }

    #[test]
    fn rk4_converges_at_fourth_order() {
        let p = PendubotParams::PAPER;
        let x0 = State::new(0.05, 0.0, -0.03, 0.1);
        let reference = integrate(&p, &x0, 0.3, 0.5, 1e-5);
        let e1 = (integrate(&p, &x0, 0.3, 0.5, 0.01) - reference).norm();
        let e2 = (integrate(&p, &x0, 0.3, 0.5, 0.005) - reference).norm();
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.3, "observed order {order}");
    }

    #[test]
    fn printed_and_lab_parameters_are_valid() {
        PendubotParams::PAPER.validate().unwrap();
        PendubotParams::LAB.validate().unwrap();
    }

    #[test]
    fn meaningless_parameters_are_rejected_by_name() {
        let mut p = PendubotParams::PAPER;
        p.theta[0] = 0.0;
        assert!(p.validate().unwrap_err().contains("theta1"));
        let mut p = PendubotParams::PAPER;
        p.theta[2] = 0.05; // theta3^2 > theta1 theta2: D(q) indefinite near q2 = 0
        assert!(p.validate().unwrap_err().contains("positive definite"));
        let mut p = PendubotParams::PAPER;
        p.g = f64::NAN;
        assert!(p.validate().unwrap_err().contains("g ="));
        // theta4 and theta5 (mass times length) may be 0, not negative; g likewise.
        for (i, name) in [(3, "theta4"), (4, "theta5")] {
            let mut p = PendubotParams::PAPER;
            p.theta[i] = 0.0;
            p.validate().unwrap();
            p.theta[i] = -0.01;
            assert!(p.validate().unwrap_err().contains(name), "{name}");
        }
        PendubotParams { g: 0.0, ..PendubotParams::PAPER }.validate().unwrap();
        assert!(PendubotParams { g: -9.81, ..PendubotParams::PAPER }.validate().is_err());
    }

    #[test]
    fn upright_is_an_equilibrium() {
        let dx = PendubotParams::PAPER.derivative(&State::zeros(), 0.0);
        assert_eq!(dx, State::zeros());
    }

    #[test]
    fn energy_is_conserved_with_zero_torque() {
        for p in [PendubotParams::PAPER, PendubotParams::LAB] {
            // A large swing through the nonlinear range, not just the linear neighbourhood.
            let mut x = State::new(0.4, -0.3, -0.6, 1.0);
            let e0 = p.energy(&x);
            let mut worst: f64 = 0.0;
            for _ in 0..1000 {
                x = integrate(&p, &x, 0.0, 0.01, 1e-4);
                worst = worst.max(((p.energy(&x) - e0) / e0).abs());
            }
            assert!(worst < 1e-9, "relative energy drift {worst:e} over 10 s");
            // The test must be able to fail: a coarse step drifts visibly.
            let mut y = State::new(0.4, -0.3, -0.6, 1.0);
            for _ in 0..1000 {
                y = integrate(&p, &y, 0.0, 0.01, 0.01);
            }
            assert!(((p.energy(&y) - e0) / e0).abs() > 1e-9);
        }
    }

    #[test]
    fn analytic_linearization_matches_finite_differences() {
        for p in [PendubotParams::PAPER, PendubotParams::LAB] {
            let (a, b) = p.linearize_upright();
            let eps = 1e-6;
            for j in 0..4 {
                let mut plus = State::zeros();
                plus[j] = eps;
                let col = (p.derivative(&plus, 0.0) - p.derivative(&-plus, 0.0)) / (2.0 * eps);
                for i in 0..4 {
                    assert!((col[i] - a[(i, j)]).abs() < 1e-6 * (1.0 + a[(i, j)].abs()), "A[{i},{j}]");
                }
            }
            let db = (p.derivative(&State::zeros(), eps) - p.derivative(&State::zeros(), -eps)) / (2.0 * eps);
            assert!((db - b).norm() < 1e-6 * b.norm());
            // Upright is unstable: A has an eigenvalue with positive real part.
            let eig = a.complex_eigenvalues();
            assert!(eig.iter().any(|l| l.re > 1.0));
        }
    }

    #[test]
    fn inertia_is_symmetric_and_uses_q2() {
        let p = PendubotParams::PAPER;
        let d = p.inertia(0.7);
        assert_eq!(d[(0, 1)], d[(1, 0)]);
        assert!((d[(1, 0)] - (p.theta[1] + p.theta[2] * 0.7f64.cos())).abs() < 1e-15);
    }

    /// Central differences of `derivative` in each of the five arguments.
    fn central_differences(p: &PendubotParams, x: &State, tau: f64) -> nalgebra::Matrix4x5<f64> {
        let mut j = nalgebra::Matrix4x5::zeros();
        for c in 0..5 {
            let h = 1e-6 * (1.0 + if c < 4 { x[c].abs() } else { tau.abs() });
            let (mut xp, mut xm, mut tp, mut tm) = (*x, *x, tau, tau);
            if c < 4 {
                xp[c] += h;
                xm[c] -= h;
            } else {
                tp += h;
                tm -= h;
            }
            let column = (p.derivative(&xp, tp) - p.derivative(&xm, tm)) / (2.0 * h);
            j.set_column(c, &column);
        }
        j
    }

    #[test]
    fn the_exact_jacobian_matches_central_differences_over_random_states() {
        // A small portable generator (SplitMix64): the states are the same on every platform.
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = move |lo: f64, hi: f64| {
            seed = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = seed;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            lo + (hi - lo) * ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst: f64 = 0.0;
        for (n, p) in [PendubotParams::PAPER, PendubotParams::LAB].iter().cycle().take(10_000).enumerate() {
            let x = State::new(uniform(-3.2, 3.2), uniform(-20.0, 20.0), uniform(-3.2, 3.2), uniform(-20.0, 20.0));
            let tau = uniform(-1.0, 1.0);
            let exact = p.jacobian(&x, tau);
            let numeric = central_differences(p, &x, tau);
            // Relative to each column's size: entries near zero are compared at that scale.
            for c in 0..5 {
                let scale = exact.column(c).amax().max(1.0);
                let err = (exact.column(c) - numeric.column(c)).amax() / scale;
                worst = worst.max(err);
                assert!(err < 1e-7, "state {n} {x:?}, tau {tau}, column {c}: relative error {err:e}");
            }
        }
        assert!(worst > 0.0, "the differences are real numbers, not a copy");
    }

    #[test]
    fn the_jacobian_at_upright_is_the_analytic_linearization() {
        for p in [PendubotParams::PAPER, PendubotParams::LAB] {
            let j = p.jacobian(&State::zeros(), 0.0);
            let (a, b) = p.linearize_upright();
            assert!((j.fixed_columns::<4>(0) - a).amax() < 1e-12, "{j} against {a}");
            assert!((j.column(4) - b).amax() < 1e-12);
        }
    }
}
