//! The discrete linear-quadratic regulator of a single-input model x(t+1) = A x(t) + b u(t), with
//! every way the design can fail told apart: a model that is not stabilizable, a Riccati iteration
//! that does not converge, a gain that does not stabilize the model.
//!
//! The Riccati equation X = A'XA - A'Xb (r + b'Xb)^-1 b'XA + Q is solved by the structure-preserving
//! doubling algorithm (Chu, Fan, Lin & Wang 2004), which converges quadratically from Q to the
//! stabilizing solution when (A, b) is stabilizable and (A, Q) detectable: about ten iterations of
//! one 4x4 LU and a few products here. nalgebra provides the decompositions (LU, Schur, SVD); the
//! doubling step is written on them.

use nalgebra::{Complex, Matrix4, Matrix4x5, RowVector4, Vector4};

/// A solved design: the Riccati solution X (cost-to-go x'Xx), the gain K (u = -Kx) and the spectral
/// radius of the closed loop A - bK.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    pub x: Matrix4<f64>,
    pub k: RowVector4<f64>,
    pub closed_loop_radius: f64,
}

/// Why no gain was designed.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum DesignError {
    /// The model holds non-finite entries.
    NotFinite,
    /// A mode of A on or outside the unit circle that b cannot move (PBH test): no gain stabilizes
    /// the model. `modulus` is that eigenvalue's.
    NotStabilizable { modulus: f64 },
    /// The doubling iteration met a singular matrix or did not converge.
    RiccatiFailed { iterations: u32 },
    /// The gain leaves the model's closed loop unstable (spectral radius >= 1).
    Unstable { radius: f64 },
}

impl std::fmt::Display for DesignError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Self::NotFinite => write!(f, "the model holds non-finite values"),
            Self::NotStabilizable { modulus } => write!(
                f,
                "the model is not stabilizable: a mode of modulus {modulus:.4} (on or outside the unit circle) is not \
                 moved by the torque"
            ),
            Self::RiccatiFailed { iterations } => {
                write!(f, "the Riccati iteration did not converge ({iterations} doubling steps)")
            }
            Self::Unstable { radius } => {
                write!(f, "the designed gain leaves the model unstable (closed-loop spectral radius {radius:.4})")
            }
        }
    }
}

/// Most doubling steps: each squares the closed loop's contraction, so 60 cover any radius below
/// 1 - 1e-15; a stabilizable model converges in far fewer.
const MAX_DOUBLINGS: u32 = 60;
/// Relative change of X at which the doubling iteration has converged (a few ulps of its size).
const CONVERGED: f64 = 1e-13;
/// A mode counts as unmoved by the torque when the smallest singular value of [A - lambda I, b] is
/// below this times the norm of [A b].
const UNCONTROLLABLE: f64 = 1e-9;

/// Eigenvalues of a 4x4 real matrix, or None when the Schur iteration does not converge.
fn eigenvalues(m: &Matrix4<f64>) -> Option<[Complex<f64>; 4]> {
    let schur = nalgebra::Schur::try_new(*m, f64::EPSILON, 1000)?;
    let ev = schur.complex_eigenvalues();
    Some([ev[0], ev[1], ev[2], ev[3]])
}

/// The largest modulus of an eigenvalue of `m` (infinite when it cannot be computed).
pub fn spectral_radius(m: &Matrix4<f64>) -> f64 {
    eigenvalues(m).map_or(f64::INFINITY, |ev| ev.iter().map(|z| z.norm()).fold(0.0, f64::max))
}

/// The PBH test on the modes of A on or outside the unit circle: the modulus of one that b does
/// not move, if any.
fn unstabilizable_mode(a: &Matrix4<f64>, b: &Vector4<f64>) -> Option<f64> {
    let scale = Matrix4x5::from_columns(&[a.column(0), a.column(1), a.column(2), a.column(3), b.column(0)]).norm();
    let ev = eigenvalues(a)?;
    ev.iter().filter(|z| z.norm() >= 1.0).find_map(|&lambda| {
        let m: nalgebra::Matrix4x5<Complex<f64>> = Matrix4x5::from_fn(|i, k| {
            let entry = if k < 4 { a[(i, k)] } else { b[i] };
            let diagonal = if k == i { lambda } else { Complex::new(0.0, 0.0) };
            Complex::new(entry, 0.0) - diagonal
        });
        let sigma = m.singular_values();
        let smallest = sigma.iter().copied().fold(f64::INFINITY, f64::min);
        (smallest <= UNCONTROLLABLE * scale.max(f64::MIN_POSITIVE)).then_some(lambda.norm())
    })
}

/// The discrete LQR of (A, b) with state weight `q` (diagonal, >= 0) and input weight `r` > 0:
/// the stabilizing Riccati solution, its gain and the closed loop's spectral radius. The
/// stabilizability test runs only when the design fails, to say why: a converged doubling
/// iteration with a stable closed loop proves the model stabilizable.
pub fn dlqr(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Vector4<f64>, r: f64) -> Result<Design, DesignError> {
    if !(a.iter().chain(b.iter()).all(|v| v.is_finite())) {
        return Err(DesignError::NotFinite);
    }
    let why = |otherwise: DesignError| match unstabilizable_mode(a, b) {
        Some(modulus) => DesignError::NotStabilizable { modulus },
        None => otherwise,
    };
    let x = riccati(a, b, q, r).map_err(|iterations| why(DesignError::RiccatiFailed { iterations }))?;
    let bx = b.transpose() * x;
    let k = (bx * a) / (r + (bx * b)[0]);
    let radius = spectral_radius(&(a - b * k));
    if radius.is_nan() || radius >= 1.0 {
        return Err(why(DesignError::Unstable { radius }));
    }
    Ok(Design { x, k, closed_loop_radius: radius })
}

/// The doubling iteration from Q: the Riccati solution, or the steps taken before it met a
/// singular matrix, a non-finite value or the step limit.
fn riccati(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Vector4<f64>, r: f64) -> Result<Matrix4<f64>, u32> {
    let identity = Matrix4::identity();
    let (mut ak, mut g, mut h) = (*a, b * b.transpose() / r, Matrix4::from_diagonal(q));
    for iterations in 1..=MAX_DOUBLINGS {
        let w = (identity + g * h).lu().try_inverse().ok_or(iterations)?;
        let aw = ak * w;
        let next_h = h + ak.transpose() * h * w * ak;
        let next_g = g + aw * g * ak.transpose();
        ak = aw * ak;
        let change = (next_h - h).norm();
        h = 0.5 * (next_h + next_h.transpose());
        g = 0.5 * (next_g + next_g.transpose());
        if !h.iter().all(|v| v.is_finite()) {
            return Err(iterations);
        }
        if change <= CONVERGED * h.norm() {
            return Ok(h);
        }
    }
    Err(MAX_DOUBLINGS)
}

/// e^{M t} by nalgebra's Pade approximation, and the zero-order-hold discretization of
/// dx/dt = A x + b u over a step h: (e^{Ah}, integral_0^h e^{As} ds b), both from the exponential
/// of the augmented matrix [[A, b], [0, 0]].
pub fn zero_order_hold(a: &Matrix4<f64>, b: &Vector4<f64>, h: f64) -> (Matrix4<f64>, Vector4<f64>) {
    let mut m = nalgebra::Matrix5::zeros();
    m.fixed_view_mut::<4, 4>(0, 0).copy_from(&(a * h));
    m.fixed_view_mut::<4, 1>(0, 4).copy_from(&(b * h));
    let e = m.exp();
    (e.fixed_view::<4, 4>(0, 0).into_owned(), e.fixed_view::<4, 1>(0, 4).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Riccati residual relative to X's size.
    fn residual(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Vector4<f64>, r: f64, x: &Matrix4<f64>) -> f64 {
        let bx = b.transpose() * x;
        let rhs =
            a.transpose() * x * a - a.transpose() * x * b * (bx * a) / (r + (bx * b)[0]) + Matrix4::from_diagonal(q);
        (rhs - x).norm() / x.norm()
    }

    fn unstable_model() -> (Matrix4<f64>, Vector4<f64>) {
        // A discretized double pendulum-like model: two unstable and two stable real modes.
        let a = Matrix4::new(
            1.0, 0.01, 0.0, 0.0, //
            0.3, 1.0, -0.2, 0.0, //
            0.0, 0.0, 1.0, 0.01, //
            -0.5, 0.0, 0.8, 1.0,
        );
        (a, Vector4::new(0.0, 0.05, 0.0, -0.08))
    }

    #[test]
    fn solves_the_riccati_equation_and_stabilizes() {
        let (a, b) = unstable_model();
        assert!(spectral_radius(&a) > 1.0);
        let q = Vector4::new(1.0, 0.1, 1.0, 0.1);
        let d = dlqr(&a, &b, &q, 1.0).unwrap();
        assert!(residual(&a, &b, &q, 1.0, &d.x) < 1e-10, "residual {}", residual(&a, &b, &q, 1.0, &d.x));
        assert!(d.closed_loop_radius < 1.0);
        assert!((d.x - d.x.transpose()).norm() < 1e-12 * d.x.norm());
        assert!(d.x.symmetric_eigenvalues().iter().all(|&e| e > 0.0), "X is positive definite");
    }

    #[test]
    fn a_scalar_case_matches_its_closed_form() {
        // x' = 2x + u, q = 1, r = 1 in the first state only; the other three are stable and unweighted.
        let a = Matrix4::from_diagonal(&Vector4::new(2.0, 0.5, 0.5, 0.5));
        let b = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let d = dlqr(&a, &b, &Vector4::new(1.0, 0.0, 0.0, 0.0), 1.0).unwrap();
        // X = a^2 X - a^2 X^2 / (1 + X) + 1  =>  X^2 - 4X - 1 = 0.
        let x = 2.0 + 5f64.sqrt();
        assert!((d.x[(0, 0)] - x).abs() < 1e-12 * x);
        assert!((d.k[0] - 2.0 * x / (1.0 + x)).abs() < 1e-12);
        assert!((d.closed_loop_radius - (2.0 - d.k[0]).abs().max(0.5)).abs() < 1e-12);
    }

    #[test]
    fn failures_are_told_apart() {
        let (a, b) = unstable_model();
        let q = Vector4::new(1.0, 0.1, 1.0, 0.1);
        // The torque reaches no state: every unstable mode is out of its reach.
        assert!(matches!(dlqr(&a, &Vector4::zeros(), &q, 1.0), Err(DesignError::NotStabilizable { .. })));
        // An unstable mode decoupled from the input.
        let mut decoupled = Matrix4::from_diagonal(&Vector4::new(1.2, 0.5, 0.5, 0.5));
        decoupled[(1, 2)] = 0.3;
        let got = dlqr(&decoupled, &Vector4::new(0.0, 1.0, 1.0, 1.0), &q, 1.0);
        assert!(
            matches!(got, Err(DesignError::NotStabilizable { modulus }) if (modulus - 1.2).abs() < 1e-9),
            "{got:?}"
        );
        let mut bad = a;
        bad[(2, 1)] = f64::NAN;
        assert_eq!(dlqr(&bad, &b, &q, 1.0), Err(DesignError::NotFinite));
    }

    #[test]
    fn zero_order_hold_matches_the_series() {
        let (a, b) = unstable_model();
        let h = 0.01;
        let (ad, bd) = zero_order_hold(&a, &b, h);
        // e^{Ah} = sum (Ah)^n / n!, and the input integral likewise: ten terms are exact here.
        let (mut term, mut sum_a, mut sum_b) = (Matrix4::identity(), Matrix4::identity(), b * h);
        let mut term_b = b * h;
        for n in 1..12 {
            term = term * a * h / n as f64;
            sum_a += term;
            term_b = a * term_b * h / (n + 1) as f64;
            sum_b += term_b;
        }
        assert!((ad - sum_a).norm() < 1e-14);
        assert!((bd - sum_b).norm() < 1e-15);
    }
}
