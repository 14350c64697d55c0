//! The one-hidden-layer networks of ADHDP and HDP and their analytic gradients.
//!
//! - Action network 4-N-1: `u = phi(w2 . phi(W1 x + b1) + b2)`, u in (-1, 1).
//! - Critic network 5-N-1: `J = v2 . phi(V1 [x; u] + c1) + c2`, linear output (adhdp); 4-N-1 over
//!   the state alone (hdp).
//! - Model network 5-N-4 (hdp): `dx = W2 phi(W1 [x; tau / tau_max] + b1) + b2`, linear output.
//!
//! `phi` is the hidden activation ([`Activation`]). Weights are nalgebra static matrices, so the
//! hidden size is a const generic; [`crate::AnyLearner`] picks it at run time.

use nalgebra::{SMatrix, SVector, Vector4, Vector5};
use serde::{Deserialize, Serialize};

use crate::rng::LearnerRng;

crate::choice::choice! {
    /// Hidden-layer (and actor-output) activation.
    pub enum Activation {
        /// `(1 - e^-z) / (1 + e^-z)` = tanh(z / 2), as in Si & Wang's program.
        BipolarSigmoid = "bipolar_sigmoid": "(1 - e^-z)/(1 + e^-z)",
        /// `tanh(z)`.
        Tanh = "tanh": "tanh(z), the same curve as the bipolar sigmoid of 2z",
    }
}

impl Activation {
    /// The value and the derivative with respect to z.
    #[inline]
    pub fn eval(self, z: f64) -> (f64, f64) {
        match self {
            Self::BipolarSigmoid => {
                // (1 - e^-z) / (1 + e^-z) through e^-|z|, which never overflows: one exp is
                // cheaper than tanh and this is the learner's innermost operation.
                let t = exp_of_minus_abs(z);
                let y = ((1.0 - t) / (1.0 + t)).copysign(z);
                (y, 0.5 * (1.0 - y * y))
            }
            Self::Tanh => {
                let y = libm::tanh(z);
                (y, 1.0 - y * y)
            }
        }
    }
}

/// e^-|z| within 1 ulp, from IEEE additions, multiplications and bit operations only: the same
/// bits on every platform (no libm), and no call, so that a layer's exponentials vectorize.
///
/// |z| is clamped to 40 (NaN passes through): beyond it e^-|z| < 2^-57, so 1 - t and 1 + t both
/// round to 1 and the bipolar sigmoid is +-1 exactly either way. Then e^-a = 2^-k e^r with
/// k = round(a / ln 2) and r = k ln 2 - a in [-ln2/2, ln2/2] (ln 2 in two parts, Cody and Waite,
/// so that k ln2_hi is exact), e^r = 1 + r + r^2/2 + r^3 q(r) from the Taylor series to degree 13
/// (truncation below 2^-60 relative), q by Estrin's scheme for short chains of dependent
/// operations (its rounding errors are scaled by |r|^3 < 0.042), and 2^-k written into the
/// exponent bits.
#[inline(always)]
fn exp_of_minus_abs(z: f64) -> f64 {
    // fdlibm's split: ln2_hi has its low 32 bits zero, so k ln2_hi is exact for k < 2^20.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    // 1.5 * 2^52: adding it rounds to an integer, which then sits in the low mantissa bits.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    // 1/n! for n = 3..=13.
    const C: [f64; 11] = [
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
    ];
    let a = z.abs();
    let a = if a > 40.0 { 40.0 } else { a };
    let shifted = a * std::f64::consts::LOG2_E + ROUND;
    let k = shifted - ROUND;
    let r = (k * LN2_HI - a) + k * LN2_LO;
    let r2 = r * r;
    let r4 = r2 * r2;
    let q0 = (C[0] + C[1] * r) + (C[2] + C[3] * r) * r2;
    let q1 = (C[4] + C[5] * r) + (C[6] + C[7] * r) * r2;
    let q2 = (C[8] + C[9] * r) + C[10] * r2;
    let q = (q0 + q1 * r4) + q2 * (r4 * r4);
    let e_r = 1.0 + (r + (0.5 * r2 + (r2 * r) * q));
    // 2^-k: k (0..=58) is in the low bits of `shifted`; shifted into the exponent field and
    // subtracted from that of 1.0.
    let two_to_minus_k = f64::from_bits((1023u64 << 52).wrapping_sub(shifted.to_bits() << 52));
    e_r * two_to_minus_k
}

/// Si & Wang's renormalisation of one layer: its weights and bias are divided by their largest
/// magnitude when that exceeds `threshold`. The largest magnitude is taken as nalgebra's `amax`
/// takes it (in storage order, `f64::max`), so the bits are those of `amax` and `/=`.
fn renormalize_layer(threshold: f64, weights: &mut [f64], bias: &mut [f64]) {
    let amax = |s: &[f64]| s.iter().skip(1).fold(s.first().map_or(0.0, |v| v.abs()), |m, v| m.max(v.abs()));
    let largest = amax(weights).max(amax(bias));
    if largest > threshold {
        for w in weights.iter_mut().chain(bias.iter_mut()) {
            *w /= largest;
        }
    }
}

/// A layer's activations and their derivatives: [`Activation::eval`] for each unit, written
/// over arrays so that the compiler vectorizes the bipolar sigmoid's whole layer.
#[inline]
fn activate<const N: usize>(act: Activation, z: &SVector<f64, N>) -> (SVector<f64, N>, SVector<f64, N>) {
    let z: [f64; N] = z.data.0[0];
    let mut y = [0.0; N];
    let mut dy = [0.0; N];
    let mut fill = |unit: Activation| {
        for i in 0..N {
            (y[i], dy[i]) = unit.eval(z[i]);
        }
    };
    // One loop per activation, so that the choice is made once per layer, not per unit.
    match act {
        Activation::BipolarSigmoid => fill(Activation::BipolarSigmoid),
        Activation::Tanh => fill(Activation::Tanh),
    }
    (SVector::from(y), SVector::from(dy))
}

/// The action network's weights (or a gradient of the same shape).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Actor<const N: usize> {
    pub w1: SMatrix<f64, N, 4>,
    pub b1: SVector<f64, N>,
    pub w2: SVector<f64, N>,
    pub b2: f64,
}

/// The critic network's weights (or a gradient or trace of the same shape), over `I` inputs:
/// the scaled state and the action (5, adhdp's action-dependent critic J(x, u)) or the scaled state
/// alone (4, hdp's critic J(x)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Critic<const N: usize, const I: usize = 5> {
    pub v1: SMatrix<f64, N, I>,
    pub c1: SVector<f64, N>,
    pub v2: SVector<f64, N>,
    pub c2: f64,
}

/// hdp's model network (or a gradient of the same shape): the scaled state and tau / tau_max in,
/// the predicted scaled state change (or next state) out, through one hidden layer and a linear
/// output layer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelNet<const N: usize> {
    pub w1: SMatrix<f64, N, 5>,
    pub b1: SVector<f64, N>,
    pub w2: SMatrix<f64, 4, N>,
    pub b2: Vector4<f64>,
}

/// One forward pass of the actor, kept for its gradient.
pub struct ActorPass<const N: usize> {
    pub u: f64,
    h: SVector<f64, N>,
    dh: SVector<f64, N>,
    du_dz: f64,
}

/// One forward pass of the critic, kept for its gradients.
pub struct CriticPass<const N: usize, const I: usize = 5> {
    pub j: f64,
    input: SVector<f64, I>,
    g: SVector<f64, N>,
    dg: SVector<f64, N>,
}

/// One forward pass of the model network, kept for its gradients.
pub struct ModelPass<const N: usize> {
    pub out: Vector4<f64>,
    input: Vector5<f64>,
    h: SVector<f64, N>,
    dh: SVector<f64, N>,
}

impl<const N: usize> Actor<N> {
    pub fn zeros() -> Self {
        Self { w1: SMatrix::zeros(), b1: SVector::zeros(), w2: SVector::zeros(), b2: 0.0 }
    }

    /// Uniform weights in [-range, range); biases drawn too (so the weights do not depend on
    /// whether biases are used) and zeroed when `biases` is off.
    pub fn random(rng: &mut LearnerRng, range: f64, biases: bool) -> Self {
        let mut a = Self::zeros();
        a.w1 = SMatrix::from_fn(|_, _| range * rng.symmetric_unit());
        a.b1 = SVector::from_fn(|_, _| range * rng.symmetric_unit());
        a.w2 = SVector::from_fn(|_, _| range * rng.symmetric_unit());
        a.b2 = range * rng.symmetric_unit();
        if !biases {
            a.b1.fill(0.0);
            a.b2 = 0.0;
        }
        a
    }

    pub fn forward(&self, act: Activation, x: &Vector4<f64>) -> ActorPass<N> {
        let (h, dh) = activate(act, &(self.w1 * x + self.b1));
        let (u, du_dz) = act.eval(self.w2.dot(&h) + self.b2);
        ActorPass { u, h, dh, du_dz }
    }

    /// Si & Wang's renormalisation, as for the critic: each layer is divided by its largest
    /// |weight| when that exceeds `threshold`.
    pub fn renormalize(&mut self, threshold: f64) {
        renormalize_layer(threshold, self.w1.as_mut_slice(), self.b1.as_mut_slice());
        renormalize_layer(threshold, self.w2.as_mut_slice(), std::slice::from_mut(&mut self.b2));
    }

    /// du/dW for the pass at input `x`.
    pub fn gradient(&self, pass: &ActorPass<N>, x: &Vector4<f64>) -> Self {
        let dz1 = (self.w2 * pass.du_dz).component_mul(&pass.dh);
        Self { w1: dz1 * x.transpose(), b1: dz1, w2: pass.h * pass.du_dz, b2: pass.du_dz }
    }

    /// `self += k * d`, biases only when `biases`.
    #[inline]
    pub fn add_scaled(&mut self, k: f64, d: &Self, biases: bool) {
        self.w1.zip_apply(&d.w1, |a, b| *a += k * b);
        self.w2.zip_apply(&d.w2, |a, b| *a += k * b);
        if biases {
            self.b1.zip_apply(&d.b1, |a, b| *a += k * b);
            self.b2 += k * d.b2;
        }
    }

    pub fn is_finite(&self) -> bool {
        self.w1.iter().chain(self.b1.iter()).chain(self.w2.iter()).all(|v| v.is_finite()) && self.b2.is_finite()
    }
}

impl<const N: usize, const I: usize> Critic<N, I> {
    pub fn zeros() -> Self {
        Self { v1: SMatrix::zeros(), c1: SVector::zeros(), v2: SVector::zeros(), c2: 0.0 }
    }

    /// As [`Actor::random`].
    pub fn random(rng: &mut LearnerRng, range: f64, biases: bool) -> Self {
        let mut c = Self::zeros();
        c.v1 = SMatrix::from_fn(|_, _| range * rng.symmetric_unit());
        c.c1 = SVector::from_fn(|_, _| range * rng.symmetric_unit());
        c.v2 = SVector::from_fn(|_, _| range * rng.symmetric_unit());
        c.c2 = range * rng.symmetric_unit();
        if !biases {
            c.c1.fill(0.0);
            c.c2 = 0.0;
        }
        c
    }

    /// J at an input vector.
    pub fn evaluate(&self, act: Activation, input: SVector<f64, I>) -> CriticPass<N, I> {
        let (g, dg) = activate(act, &(self.v1 * input + self.c1));
        CriticPass { j: self.v2.dot(&g) + self.c2, input, g, dg }
    }

    /// dJ/dW for the pass.
    pub fn gradient(&self, pass: &CriticPass<N, I>) -> Self {
        let dz = self.v2.component_mul(&pass.dg);
        Self { v1: dz * pass.input.transpose(), c1: dz, v2: pass.g, c2: 1.0 }
    }

    /// dJ/d(input) for the pass: the path from every input through the hidden layer.
    pub fn d_j_d_input(&self, pass: &CriticPass<N, I>) -> SVector<f64, I> {
        self.v1.tr_mul(&self.v2.component_mul(&pass.dg))
    }

    /// `self += k * d`, biases only when `biases`.
    #[inline]
    pub fn add_scaled(&mut self, k: f64, d: &Self, biases: bool) {
        self.v1.zip_apply(&d.v1, |a, b| *a += k * b);
        self.v2.zip_apply(&d.v2, |a, b| *a += k * b);
        if biases {
            self.c1.zip_apply(&d.c1, |a, b| *a += k * b);
            self.c2 += k * d.c2;
        }
    }

    /// `self += k * (a + b)` in one pass, biases only when `biases`.
    #[inline]
    pub fn add_scaled_sum(&mut self, k: f64, a: &Self, b: &Self, biases: bool) {
        self.v1.zip_zip_apply(&a.v1, &b.v1, |w, x, y| *w += k * (x + y));
        self.v2.zip_zip_apply(&a.v2, &b.v2, |w, x, y| *w += k * (x + y));
        if biases {
            self.c1.zip_zip_apply(&a.c1, &b.c1, |w, x, y| *w += k * (x + y));
            self.c2 += k * (a.c2 + b.c2);
        }
    }

    /// Sum of the products of corresponding weights (biases included).
    pub fn dot(&self, other: &Self) -> f64 {
        self.v1.dot(&other.v1) + self.c1.dot(&other.c1) + self.v2.dot(&other.v2) + self.c2 * other.c2
    }

    /// Per weight, `g` where |g| >= |self|, else `self` unchanged (a replacing trace).
    pub fn keep_larger(&mut self, g: &Self) {
        let pick = |a: &mut f64, b: &f64| {
            if b.abs() >= a.abs() {
                *a = *b
            }
        };
        self.v1.zip_apply(&g.v1, |a, b| pick(a, &b));
        self.c1.zip_apply(&g.c1, |a, b| pick(a, &b));
        self.v2.zip_apply(&g.v2, |a, b| pick(a, &b));
        pick(&mut self.c2, &g.c2);
    }

    /// `self = k * self` (trace decay).
    #[inline]
    pub fn scale(&mut self, k: f64) {
        self.v1 *= k;
        self.c1 *= k;
        self.v2 *= k;
        self.c2 *= k;
    }

    /// Si & Wang's renormalisation: each layer is divided by its largest |weight| when that exceeds
    /// `threshold`.
    pub fn renormalize(&mut self, threshold: f64) {
        renormalize_layer(threshold, self.v1.as_mut_slice(), self.c1.as_mut_slice());
        renormalize_layer(threshold, self.v2.as_mut_slice(), std::slice::from_mut(&mut self.c2));
    }

    pub fn is_finite(&self) -> bool {
        self.v1.iter().chain(self.c1.iter()).chain(self.v2.iter()).all(|v| v.is_finite()) && self.c2.is_finite()
    }
}

impl<const N: usize> Critic<N> {
    /// J(x, u): the action-dependent critic at scaled state `x` and action `u`.
    pub fn forward(&self, act: Activation, x: &Vector4<f64>, u: f64) -> CriticPass<N> {
        self.evaluate(act, Vector5::new(x[0], x[1], x[2], x[3], u))
    }

    /// dJ/du for the pass: the path from the action input through the hidden layer.
    pub fn d_j_d_u(&self, pass: &CriticPass<N>) -> f64 {
        self.v2.component_mul(&pass.dg).dot(&self.v1.column(4))
    }
}

impl<const N: usize> ModelNet<N> {
    pub fn zeros() -> Self {
        Self { w1: SMatrix::zeros(), b1: SVector::zeros(), w2: SMatrix::zeros(), b2: Vector4::zeros() }
    }

    /// As [`Actor::random`].
    pub fn random(rng: &mut LearnerRng, range: f64, biases: bool) -> Self {
        let mut m = Self::zeros();
        m.w1 = SMatrix::from_fn(|_, _| range * rng.symmetric_unit());
        m.b1 = SVector::from_fn(|_, _| range * rng.symmetric_unit());
        m.w2 = SMatrix::from_fn(|_, _| range * rng.symmetric_unit());
        m.b2 = Vector4::from_fn(|_, _| range * rng.symmetric_unit());
        if !biases {
            m.b1.fill(0.0);
            m.b2.fill(0.0);
        }
        m
    }

    /// The prediction at (scaled state `x`, torque input `v`).
    pub fn forward(&self, act: Activation, x: &Vector4<f64>, v: f64) -> ModelPass<N> {
        let input = Vector5::new(x[0], x[1], x[2], x[3], v);
        let (h, dh) = activate(act, &(self.w1 * input + self.b1));
        ModelPass { out: self.w2 * h + self.b2, input, h, dh }
    }

    /// The gradient of half the squared prediction error |out - target|^2 / 2 for the pass, given
    /// `e` = out - target.
    pub fn error_gradient(&self, pass: &ModelPass<N>, e: &Vector4<f64>) -> Self {
        let dz = self.w2.tr_mul(e).component_mul(&pass.dh);
        Self { w1: dz * pass.input.transpose(), b1: dz, w2: e * pass.h.transpose(), b2: *e }
    }

    /// d out / d v for the pass: how the prediction moves with the torque input.
    pub fn d_out_d_torque(&self, pass: &ModelPass<N>) -> Vector4<f64> {
        self.w2 * self.w1.column(4).component_mul(&pass.dh)
    }

    /// `self += k * d`, biases only when `biases`.
    pub fn add_scaled(&mut self, k: f64, d: &Self, biases: bool) {
        self.w1.zip_apply(&d.w1, |a, b| *a += k * b);
        self.w2.zip_apply(&d.w2, |a, b| *a += k * b);
        if biases {
            self.b1.zip_apply(&d.b1, |a, b| *a += k * b);
            self.b2.zip_apply(&d.b2, |a, b| *a += k * b);
        }
    }

    pub fn is_finite(&self) -> bool {
        self.w1.iter().chain(self.b1.iter()).chain(self.w2.iter()).chain(self.b2.iter()).all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-6;

    /// A layer is divided by its largest |weight| only when that exceeds the threshold: on it, it stays.
    #[test]
    fn renormalisation_starts_above_its_threshold() {
        let mut c = Critic::<6, 5>::random(&mut rng(), 0.5, false);
        c.v2[0] = 1.5;
        let before = c.clone();
        c.renormalize(1.5);
        assert_eq!(c, before, "a largest weight on the threshold is kept");
        c.v2[0] = 1.5f64.next_up();
        c.renormalize(1.5);
        assert_eq!(c.v2[0], 1.0);
        assert_eq!(c.v2[1], before.v2[1] / 1.5f64.next_up());
    }

    #[test]
    fn a_critic_with_one_non_finite_weight_is_not_finite() {
        let c = Critic::<6, 5>::random(&mut rng(), 0.5, true);
        assert!(c.is_finite());
        for i in 0..4 {
            let mut bad = c.clone();
            match i {
                0 => bad.v1[(2, 3)] = f64::NAN,
                1 => bad.c1[1] = f64::INFINITY,
                2 => bad.v2[5] = f64::NEG_INFINITY,
                _ => bad.c2 = f64::NAN,
            }
            assert!(!bad.is_finite(), "{i}");
        }
    }

    fn rng() -> LearnerRng {
        LearnerRng::from_seed(42)
    }

    fn check(analytic: f64, numeric: f64, what: &str) {
        assert!(
            (analytic - numeric).abs() <= 1e-7 * (1.0 + numeric.abs()),
            "{what}: analytic {analytic} vs numeric {numeric}"
        );
    }

    #[test]
    fn actor_gradient_matches_finite_differences() {
        for act in [Activation::BipolarSigmoid, Activation::Tanh] {
            let mut r = rng();
            let a = Actor::<6>::random(&mut r, 1.0, true);
            let x = Vector4::new(0.3, -0.7, 0.2, 0.9);
            let g = a.gradient(&a.forward(act, &x), &x);
            let u = |a: &Actor<6>| a.forward(act, &x).u;
            for i in 0..6 {
                for k in 0..4 {
                    let (mut p, mut m) = (a.clone(), a.clone());
                    p.w1[(i, k)] += EPS;
                    m.w1[(i, k)] -= EPS;
                    check(g.w1[(i, k)], (u(&p) - u(&m)) / (2.0 * EPS), "dw1");
                }
                let (mut p, mut m) = (a.clone(), a.clone());
                p.b1[i] += EPS;
                m.b1[i] -= EPS;
                check(g.b1[i], (u(&p) - u(&m)) / (2.0 * EPS), "db1");
                let (mut p, mut m) = (a.clone(), a.clone());
                p.w2[i] += EPS;
                m.w2[i] -= EPS;
                check(g.w2[i], (u(&p) - u(&m)) / (2.0 * EPS), "dw2");
            }
            let (mut p, mut m) = (a.clone(), a.clone());
            p.b2 += EPS;
            m.b2 -= EPS;
            check(g.b2, (u(&p) - u(&m)) / (2.0 * EPS), "db2");
        }
    }

    #[test]
    fn critic_gradients_match_finite_differences() {
        for act in [Activation::BipolarSigmoid, Activation::Tanh] {
            let mut r = rng();
            let c = Critic::<6>::random(&mut r, 1.0, true);
            let x = Vector4::new(-0.4, 0.1, 0.8, -0.3);
            let u0 = 0.37;
            let pass = c.forward(act, &x, u0);
            let g = c.gradient(&pass);
            let j = |c: &Critic<6>| c.forward(act, &x, u0).j;
            for i in 0..6 {
                for k in 0..5 {
                    let (mut p, mut m) = (c.clone(), c.clone());
                    p.v1[(i, k)] += EPS;
                    m.v1[(i, k)] -= EPS;
                    check(g.v1[(i, k)], (j(&p) - j(&m)) / (2.0 * EPS), "dv1");
                }
                let (mut p, mut m) = (c.clone(), c.clone());
                p.c1[i] += EPS;
                m.c1[i] -= EPS;
                check(g.c1[i], (j(&p) - j(&m)) / (2.0 * EPS), "dc1");
                let (mut p, mut m) = (c.clone(), c.clone());
                p.v2[i] += EPS;
                m.v2[i] -= EPS;
                check(g.v2[i], (j(&p) - j(&m)) / (2.0 * EPS), "dv2");
            }
            check(g.c2, 1.0, "dc2");
            let dju = (c.forward(act, &x, u0 + EPS).j - c.forward(act, &x, u0 - EPS).j) / (2.0 * EPS);
            check(c.d_j_d_u(&pass), dju, "dJ/du");
        }
    }

    #[test]
    fn state_critic_and_model_gradients_match_finite_differences() {
        for act in [Activation::BipolarSigmoid, Activation::Tanh] {
            let mut r = rng();
            let c = Critic::<5, 4>::random(&mut r, 1.0, true);
            let x = Vector4::new(-0.4, 0.1, 0.8, -0.3);
            let pass = c.evaluate(act, x);
            let g = c.gradient(&pass);
            let dx = c.d_j_d_input(&pass);
            let j = |c: &Critic<5, 4>, x: Vector4<f64>| c.evaluate(act, x).j;
            for i in 0..5 {
                for k in 0..4 {
                    let (mut p, mut m) = (c.clone(), c.clone());
                    p.v1[(i, k)] += EPS;
                    m.v1[(i, k)] -= EPS;
                    check(g.v1[(i, k)], (j(&p, x) - j(&m, x)) / (2.0 * EPS), "dv1");
                }
            }
            for k in 0..4 {
                let mut e = Vector4::zeros();
                e[k] = EPS;
                check(dx[k], (j(&c, x + e) - j(&c, x - e)) / (2.0 * EPS), "dJ/dx");
            }

            let m = ModelNet::<5>::random(&mut r, 1.0, true);
            let v = 0.3;
            let target = Vector4::new(0.1, -0.2, 0.05, 0.4);
            let loss = |m: &ModelNet<5>| 0.5 * (m.forward(act, &x, v).out - target).norm_squared();
            let pass = m.forward(act, &x, v);
            let g = m.error_gradient(&pass, &(pass.out - target));
            for i in 0..5 {
                for k in 0..5 {
                    let (mut p, mut q) = (m.clone(), m.clone());
                    p.w1[(i, k)] += EPS;
                    q.w1[(i, k)] -= EPS;
                    check(g.w1[(i, k)], (loss(&p) - loss(&q)) / (2.0 * EPS), "model dw1");
                }
                let (mut p, mut q) = (m.clone(), m.clone());
                p.b1[i] += EPS;
                q.b1[i] -= EPS;
                check(g.b1[i], (loss(&p) - loss(&q)) / (2.0 * EPS), "model db1");
                for o in 0..4 {
                    let (mut p, mut q) = (m.clone(), m.clone());
                    p.w2[(o, i)] += EPS;
                    q.w2[(o, i)] -= EPS;
                    check(g.w2[(o, i)], (loss(&p) - loss(&q)) / (2.0 * EPS), "model dw2");
                }
            }
            for o in 0..4 {
                let (mut p, mut q) = (m.clone(), m.clone());
                p.b2[o] += EPS;
                q.b2[o] -= EPS;
                check(g.b2[o], (loss(&p) - loss(&q)) / (2.0 * EPS), "model db2");
            }
            let dv = m.d_out_d_torque(&pass);
            let numeric = (m.forward(act, &x, v + EPS).out - m.forward(act, &x, v - EPS).out) / (2.0 * EPS);
            for o in 0..4 {
                check(dv[o], numeric[o], "d out / d v");
            }
        }
    }

    #[test]
    fn activations_are_odd_and_bounded() {
        for act in [Activation::BipolarSigmoid, Activation::Tanh] {
            for z in [-50.0, -1.0, 0.0, 0.5, 30.0] {
                let (y, dy) = act.eval(z);
                assert!(y.abs() < 1.0 || z.abs() > 10.0);
                assert_eq!(y, -act.eval(-z).0);
                let numeric = (act.eval(z + EPS).0 - act.eval(z - EPS).0) / (2.0 * EPS);
                assert!((dy - numeric).abs() < 1e-8);
            }
        }
        // (1 - e^-z) / (1 + e^-z) written out.
        let z: f64 = 0.8;
        assert!((Activation::BipolarSigmoid.eval(z).0 - (1.0 - (-z).exp()) / (1.0 + (-z).exp())).abs() < 1e-15);
    }

    #[test]
    fn own_exponential_is_within_an_ulp_of_the_platform_one() {
        let ulps = |a: f64, b: f64| (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs();
        let n = 400_000;
        let mut worst = 0;
        for i in 0..=n {
            // Even spacing over [0, 40], off the grid of exact multiples of ln 2 / 2.
            let a = 39.99 * i as f64 / n as f64 + 1e-9 * (i % 7) as f64;
            let (own, reference) = (exp_of_minus_abs(a), (-a).exp());
            worst = worst.max(ulps(own, reference));
            assert_eq!(exp_of_minus_abs(-a), own, "even in z");
        }
        // Both are within an ulp of e^-a; they may differ by one where e^-a is near a midpoint.
        assert!(worst <= 1, "worst {worst} ulp against the platform's exp");
        for a in [0.0, 5e-324, 1e-17, std::f64::consts::LN_2, 0.5 * std::f64::consts::LN_2, 1.0, 20.0] {
            assert!(ulps(exp_of_minus_abs(a), (-a).exp()) <= 1, "at {a}");
        }
        assert_eq!(exp_of_minus_abs(0.0), 1.0);
        assert_eq!(exp_of_minus_abs(std::f64::consts::LN_2), 0.5);
        // Clamped beyond 40, where the activation is +-1 exactly either way; NaN passes.
        for a in [40.0, 41.0, 1e300, f64::INFINITY] {
            assert_eq!(exp_of_minus_abs(a), exp_of_minus_abs(40.0));
            assert_eq!(Activation::BipolarSigmoid.eval(a), (1.0, 0.0));
            assert_eq!(Activation::BipolarSigmoid.eval(-a), (-1.0, 0.0));
        }
        assert!(exp_of_minus_abs(f64::NAN).is_nan());
        assert!(Activation::BipolarSigmoid.eval(f64::NAN).0.is_nan(), "divergence stays visible");
    }

    #[test]
    fn a_layer_activates_as_each_unit_does() {
        let z = SVector::<f64, 7>::from([-50.0, -1.3, -1e-9, 0.0, 0.4, 2.7, 39.5]);
        for act in [Activation::BipolarSigmoid, Activation::Tanh] {
            let (y, dy) = activate(act, &z);
            for i in 0..7 {
                assert_eq!((y[i], dy[i]), act.eval(z[i]), "{act:?} at {}", z[i]);
            }
        }
    }

    #[test]
    fn renormalization_bounds_each_layer() {
        let mut c = Critic::<3>::zeros();
        c.v1[(0, 0)] = 3.0;
        c.v1[(1, 2)] = -1.5;
        c.v2[1] = 1.2;
        c.renormalize(1.5);
        assert_eq!(c.v1[(0, 0)], 1.0);
        assert_eq!(c.v1[(1, 2)], -0.5);
        assert_eq!(c.v2[1], 1.2, "the output layer is within the threshold");
    }
}
