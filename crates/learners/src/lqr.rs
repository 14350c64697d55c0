//! The discrete linear-quadratic regulator of a model x(t+1) = A x(t) + B u(t), with
//! every way the design can fail told apart: a model that is not stabilizable, a Riccati iteration
//! that does not converge, a gain that does not stabilize the model.
//!
//! The Riccati equation X = A'XA - A'Xb (r + b'Xb)^-1 b'XA + Q is solved by the structure-preserving
//! doubling algorithm (Chu, Fan, Lin & Wang 2004), which converges quadratically from Q to the
//! stabilizing solution when (A, b) is stabilizable and (A, Q) detectable: about ten iterations of
//! one n x n LU and a few products here. nalgebra provides the decompositions (LU, Schur, SVD); the
//! doubling step is written on them.

use nalgebra::allocator::Allocator;
use nalgebra::{Complex, DMatrix, DVector, DefaultAllocator, Dim, DimMin, Matrix4, OMatrix, OVector, U4, Vector4};

/// A solved design: the Riccati solution X (cost-to-go x'Xx), the gain K (u = -Kx, one row per
/// input) and the spectral radius of the closed loop A - BK.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    pub x: DMatrix<f64>,
    pub k: DMatrix<f64>,
    pub closed_loop_radius: f64,
}

/// Why no gain was designed.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum DesignError {
    /// The model holds non-finite entries.
    NotFinite,
    /// A mode of A on or outside the unit circle that B cannot move (PBH test): no gain stabilizes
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
/// A mode counts as unmoved by the inputs when the smallest singular value of [A - lambda I, B] is
/// below this times the norm of [A B].
const UNCONTROLLABLE: f64 = 1e-9;

/// a b, one column of b at a time, for matrices of any dimension types, fixed or dynamic.
/// nalgebra hands products of matrices larger than 5 x 5 to matrixmultiply, whose kernels (chosen
/// at run time for the processor) round differently from one machine to another; column by
/// column every size is summed in the same order everywhere, the order nalgebra uses for the
/// small ones.
pub fn mul<R: Dim, C: Dim, K: Dim>(a: &OMatrix<f64, R, C>, b: &OMatrix<f64, C, K>) -> OMatrix<f64, R, K>
where
    DefaultAllocator: Allocator<R, C> + Allocator<C, K> + Allocator<R, K>,
{
    let mut out = OMatrix::zeros_generic(a.shape_generic().0, b.shape_generic().1);
    for j in 0..b.ncols() {
        out.column_mut(j).gemv(1.0, a, &b.column(j), 0.0);
    }
    out
}

/// A matrix of any fixed size as a dynamic one.
pub fn dynamic<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, k| m[(i, k)])
}

/// The dot product of two vectors of one length. Four entries are summed as nalgebra sums a
/// fixed-size vector of four, (a0 b0 + a2 b2) + (a1 b1 + a3 b3), which the pendubot's learner used
/// before it took other shapes (its runs stay bit for bit); other lengths in index order.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    match (a, b) {
        ([a0, a1, a2, a3], [b0, b1, b2, b3]) => (a0 * b0 + a2 * b2) + (a1 * b1 + a3 * b3),
        _ => a.iter().zip(b).fold(0.0, |sum, (x, y)| sum + x * y),
    }
}

/// The Frobenius norm, column by column as nalgebra sums it, each column by [`dot`].
pub fn frobenius<R: Dim, C: Dim>(m: &OMatrix<f64, R, C>) -> f64
where
    DefaultAllocator: Allocator<R, C>,
{
    let columns = m.as_slice().chunks(m.nrows().max(1));
    columns.fold(0.0, |sum, c| sum + dot(c, c)).sqrt()
}

/// Eigenvalues of a real square matrix, or None when the Schur iteration does not converge.
fn eigenvalues(m: &DMatrix<f64>) -> Option<DVector<Complex<f64>>> {
    let schur = nalgebra::Schur::try_new(m.clone(), f64::EPSILON, 1000)?;
    Some(schur.complex_eigenvalues())
}

/// The largest modulus of an eigenvalue of `m` (infinite when it cannot be computed).
pub fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    eigenvalues(m).map_or(f64::INFINITY, |ev| ev.iter().map(|z| z.norm()).fold(0.0, f64::max))
}

/// The PBH test on the modes of A on or outside the unit circle: the modulus of one that B does
/// not move, if any.
fn unstabilizable_mode(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<f64> {
    let (n, m) = (a.nrows(), b.ncols());
    let scale = frobenius(&DMatrix::from_fn(n, n + m, |i, k| if k < n { a[(i, k)] } else { b[(i, k - n)] }));
    let ev = eigenvalues(a)?;
    ev.iter().filter(|z| z.norm() >= 1.0).find_map(|&lambda| {
        let pencil: DMatrix<Complex<f64>> = DMatrix::from_fn(n, n + m, |i, k| {
            let entry = if k < n { a[(i, k)] } else { b[(i, k - n)] };
            let diagonal = if k == i { lambda } else { Complex::new(0.0, 0.0) };
            Complex::new(entry, 0.0) - diagonal
        });
        let sigma = pencil.singular_values();
        let smallest = sigma.iter().copied().fold(f64::INFINITY, f64::min);
        (smallest <= UNCONTROLLABLE * scale.max(f64::MIN_POSITIVE)).then_some(lambda.norm())
    })
}

/// The discrete LQR of (A, B) (n x n, n x m) with state weight `q` (the diagonal of Q, n
/// entries, none negative) and input weight R = `r` I, r > 0: the stabilizing Riccati solution, its gain and the
/// closed loop's spectral radius. The stabilizability test runs only when the design fails, to
/// say why: a converged doubling iteration with a stable closed loop proves the model
/// stabilizable.
pub fn dlqr(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DVector<f64>, r: f64) -> Result<Design, DesignError> {
    if !(a.iter().chain(b.iter()).all(|v| v.is_finite())) {
        return Err(DesignError::NotFinite);
    }
    let why = |otherwise: DesignError| match unstabilizable_mode(a, b) {
        Some(modulus) => DesignError::NotStabilizable { modulus },
        None => otherwise,
    };
    let g = mul(b, &b.transpose()) / r;
    // Four states, the pendubot's, in fixed-size matrices: the compiler unrolls them, and they sum
    // in the same order as the dynamic ones.
    let x = if a.nrows() == 4 {
        let four = |m: &DMatrix<f64>| Matrix4::from_column_slice(m.as_slice());
        riccati::<U4>(&four(a), &four(&g), &Vector4::from_column_slice(q.as_slice()))
            .map(|x| DMatrix::from_column_slice(4, 4, x.as_slice()))
    } else {
        riccati(a, &g, q)
    };
    let x = x.map_err(|iterations| why(DesignError::RiccatiFailed { iterations }))?;
    let bx = mul(&b.transpose(), &x);
    let bxa = mul(&bx, a);
    let k = if b.ncols() == 1 {
        bxa / (r + mul(&bx, b)[0])
    } else {
        // (R + B'XB) K = B'XA; R + B'XB is symmetric positive definite.
        let s = DMatrix::<f64>::identity(b.ncols(), b.ncols()) * r + mul(&bx, b);
        s.cholesky().ok_or(DesignError::RiccatiFailed { iterations: 0 })?.solve(&bxa)
    };
    let radius = spectral_radius(&(a - mul(b, &k)));
    if radius.is_nan() || radius >= 1.0 {
        return Err(why(DesignError::Unstable { radius }));
    }
    Ok(Design { x, k, closed_loop_radius: radius })
}

/// The doubling iteration from Q, with G = B R^-1 B': the Riccati solution, or the steps taken
/// before it met a singular matrix, a non-finite value or the step limit.
fn riccati<D>(a: &OMatrix<f64, D, D>, g: &OMatrix<f64, D, D>, q: &OVector<f64, D>) -> Result<OMatrix<f64, D, D>, u32>
where
    D: Dim + DimMin<D, Output = D>,
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    let (rows, cols) = a.shape_generic();
    let identity = OMatrix::<f64, D, D>::identity_generic(rows, cols);
    let (mut ak, mut g, mut h) = (a.clone(), g.clone(), OMatrix::from_diagonal(q));
    for iterations in 1..=MAX_DOUBLINGS {
        let w = (&identity + mul(&g, &h)).lu().try_inverse().ok_or(iterations)?;
        let aw = mul(&ak, &w);
        let akt = ak.transpose();
        let next_h = &h + mul(&mul(&mul(&akt, &h), &w), &ak);
        let next_g = &g + mul(&mul(&aw, &g), &akt);
        ak = mul(&aw, &ak);
        let change = frobenius(&(&next_h - &h));
        h = (&next_h + next_h.transpose()) * 0.5;
        g = (&next_g + next_g.transpose()) * 0.5;
        if !h.iter().all(|v| v.is_finite()) {
            return Err(iterations);
        }
        if change <= CONVERGED * frobenius(&h) {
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

    fn diag(v: &Vector4<f64>) -> DVector<f64> {
        DVector::from_column_slice(v.as_slice())
    }

    /// The Riccati residual relative to X's size.
    fn residual(a: &Matrix4<f64>, b: &Vector4<f64>, q: &Vector4<f64>, r: f64, x: &DMatrix<f64>) -> f64 {
        let x = Matrix4::from_column_slice(x.as_slice());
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
        assert!(spectral_radius(&dynamic(&a)) > 1.0);
        let q = Vector4::new(1.0, 0.1, 1.0, 0.1);
        let d = dlqr(&dynamic(&a), &dynamic(&b), &diag(&q), 1.0).unwrap();
        assert!(residual(&a, &b, &q, 1.0, &d.x) < 1e-10, "residual {}", residual(&a, &b, &q, 1.0, &d.x));
        assert!(d.closed_loop_radius < 1.0);
        assert!((&d.x - d.x.transpose()).norm() < 1e-12 * d.x.norm());
        assert!(d.x.symmetric_eigenvalues().iter().all(|&e| e > 0.0), "X is positive definite");
    }

    #[test]
    fn a_scalar_case_matches_its_closed_form() {
        // x' = 2x + u, q = 1, r = 1 in the first state only; the other three are stable and unweighted.
        let a = Matrix4::from_diagonal(&Vector4::new(2.0, 0.5, 0.5, 0.5));
        let b = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let d = dlqr(&dynamic(&a), &dynamic(&b), &diag(&Vector4::new(1.0, 0.0, 0.0, 0.0)), 1.0).unwrap();
        // X = a^2 X - a^2 X^2 / (1 + X) + 1  =>  X^2 - 4X - 1 = 0.
        let x = 2.0 + 5f64.sqrt();
        assert!((d.x[(0, 0)] - x).abs() < 1e-12 * x);
        assert!((d.k[0] - 2.0 * x / (1.0 + x)).abs() < 1e-12);
        assert!((d.closed_loop_radius - (2.0 - d.k[0]).abs().max(0.5)).abs() < 1e-12);
    }

    #[test]
    fn two_inputs_on_decoupled_states_match_each_scalar_closed_form() {
        // x1' = 2 x1 + u1, x2' = 3 x2 + u2, Q = I, R = I: two scalar problems side by side.
        let a = DMatrix::from_diagonal(&DVector::from_vec(vec![2.0, 3.0]));
        let b = DMatrix::identity(2, 2);
        let d = dlqr(&a, &b, &DVector::from_vec(vec![1.0, 1.0]), 1.0).unwrap();
        for (i, ai) in [2.0f64, 3.0].into_iter().enumerate() {
            // X = a^2 X - a^2 X^2 / (1 + X) + 1  =>  X^2 - a^2 X - 1 = 0.
            let x = (ai * ai + (ai.powi(4) + 4.0).sqrt()) / 2.0;
            assert!((d.x[(i, i)] - x).abs() < 1e-12 * x, "{} {x}", d.x[(i, i)]);
            assert!((d.k[(i, i)] - ai * x / (1.0 + x)).abs() < 1e-12);
            assert!(d.x[(i, 1 - i)].abs() < 1e-12 && d.k[(i, 1 - i)].abs() < 1e-12);
        }
        // One input cannot reach the second state: that unstable mode is named.
        let one = DMatrix::from_column_slice(2, 1, &[1.0, 0.0]);
        let got = dlqr(&a, &one, &DVector::from_vec(vec![1.0, 1.0]), 1.0);
        assert!(
            matches!(got, Err(DesignError::NotStabilizable { modulus }) if (modulus - 3.0).abs() < 1e-9),
            "{got:?}"
        );
    }

    #[test]
    fn failures_are_told_apart() {
        let (a, b) = unstable_model();
        let q = Vector4::new(1.0, 0.1, 1.0, 0.1);
        // The torque reaches no state: every unstable mode is out of its reach.
        let q = diag(&q);
        assert!(matches!(
            dlqr(&dynamic(&a), &dynamic(&Vector4::zeros()), &q, 1.0),
            Err(DesignError::NotStabilizable { .. })
        ));
        // An unstable mode decoupled from the input.
        let mut decoupled = Matrix4::from_diagonal(&Vector4::new(1.2, 0.5, 0.5, 0.5));
        decoupled[(1, 2)] = 0.3;
        let got = dlqr(&dynamic(&decoupled), &dynamic(&Vector4::new(0.0, 1.0, 1.0, 1.0)), &q, 1.0);
        assert!(
            matches!(got, Err(DesignError::NotStabilizable { modulus }) if (modulus - 1.2).abs() < 1e-9),
            "{got:?}"
        );
        let mut bad = a;
        bad[(2, 1)] = f64::NAN;
        assert_eq!(dlqr(&dynamic(&bad), &dynamic(&b), &q, 1.0), Err(DesignError::NotFinite));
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
