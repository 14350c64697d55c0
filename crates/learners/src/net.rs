//! The one-hidden-layer networks of ADHDP and HDP and their analytic gradients.
//!
//! - Action network 4-N-1: `u = phi(w2 . phi(W1 x + b1) + b2)`, u in (-1, 1).
//! - Critic network 5-N-1: `J = v2 . phi(V1 [x; u] + c1) + c2`, linear output (adhdp); 4-N-1 over
//!   the state alone (hdp).
//! - Model network 5-N-4 (hdp): `dx = W2 phi(W1 [x; tau / tau_max] + b1) + b2`, linear output.
//!
//! `phi` is the hidden activation ([`Activation`]). Weights are nalgebra static matrices, so the
//! hidden size is a const generic; [`crate::AnyLearner`] picks it at run time.

use std::marker::PhantomData;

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

/// The output unit of a network that squashes it through the activation: the action network's,
/// u in (-1, 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Squashed;

/// The output unit of a network that passes it on: the critic's linear output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linear;

/// A network of one hidden layer of `N` units over `I` inputs and one output of kind `O` ([`Squashed`]
/// or [`Linear`]), or a gradient or trace of the same shape. `w1` and `b1` are the hidden layer's
/// weights and biases, `w2` and `b2` the output's (Si & Wang write the critic's as V1, c1, v2, c2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Net<const N: usize, const I: usize, O> {
    pub w1: SMatrix<f64, N, I>,
    pub b1: SVector<f64, N>,
    pub w2: SVector<f64, N>,
    pub b2: f64,
    #[serde(skip)]
    output: PhantomData<O>,
}

/// The action network 4-N-1, its output squashed: u in (-1, 1).
pub type Actor<const N: usize> = Net<N, 4, Squashed>;

/// The critic network I-N-1 with a linear output, over the scaled state and the action (5,
/// adhdp's action-dependent critic J(x, u)) or the scaled state alone (4, hdp's critic J(x)).
pub type Critic<const N: usize, const I: usize = 5> = Net<N, I, Linear>;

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

impl<const N: usize, const I: usize, O> Net<N, I, O> {
    pub fn new(w1: SMatrix<f64, N, I>, b1: SVector<f64, N>, w2: SVector<f64, N>, b2: f64) -> Self {
        Self { w1, b1, w2, b2, output: PhantomData }
    }

    pub fn zeros() -> Self {
        Self::new(SMatrix::zeros(), SVector::zeros(), SVector::zeros(), 0.0)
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

    /// The hidden layer's activations and their derivatives at an input.
    fn hidden(&self, act: Activation, input: &SVector<f64, I>) -> (SVector<f64, N>, SVector<f64, N>) {
        activate(act, &(self.w1 * input + self.b1))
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

    /// `self += k * (a + b)` in one pass, biases only when `biases`.
    #[inline]
    pub fn add_scaled_sum(&mut self, k: f64, a: &Self, b: &Self, biases: bool) {
        self.w1.zip_zip_apply(&a.w1, &b.w1, |w, x, y| *w += k * (x + y));
        self.w2.zip_zip_apply(&a.w2, &b.w2, |w, x, y| *w += k * (x + y));
        if biases {
            self.b1.zip_zip_apply(&a.b1, &b.b1, |w, x, y| *w += k * (x + y));
            self.b2 += k * (a.b2 + b.b2);
        }
    }

    /// Sum of the products of corresponding weights (biases included).
    pub fn dot(&self, other: &Self) -> f64 {
        self.w1.dot(&other.w1) + self.b1.dot(&other.b1) + self.w2.dot(&other.w2) + self.b2 * other.b2
    }

    /// Per weight, `g` where |g| >= |self|, else `self` unchanged (a replacing trace).
    pub fn keep_larger(&mut self, g: &Self) {
        let pick = |a: &mut f64, b: &f64| {
            if b.abs() >= a.abs() {
                *a = *b
            }
        };
        self.w1.zip_apply(&g.w1, |a, b| pick(a, &b));
        self.b1.zip_apply(&g.b1, |a, b| pick(a, &b));
        self.w2.zip_apply(&g.w2, |a, b| pick(a, &b));
        pick(&mut self.b2, &g.b2);
    }

    /// `self = k * self` (trace decay).
    #[inline]
    pub fn scale(&mut self, k: f64) {
        self.w1 *= k;
        self.b1 *= k;
        self.w2 *= k;
        self.b2 *= k;
    }

    /// Si & Wang's renormalisation: each layer is divided by its largest |weight| when that exceeds
    /// `threshold`.
    pub fn renormalize(&mut self, threshold: f64) {
        renormalize_layer(threshold, self.w1.as_mut_slice(), self.b1.as_mut_slice());
        renormalize_layer(threshold, self.w2.as_mut_slice(), std::slice::from_mut(&mut self.b2));
    }

    pub fn is_finite(&self) -> bool {
        self.w1.iter().chain(self.b1.iter()).chain(self.w2.iter()).all(|v| v.is_finite()) && self.b2.is_finite()
    }
}

impl<const N: usize> Actor<N> {
    pub fn forward(&self, act: Activation, x: &Vector4<f64>) -> ActorPass<N> {
        let (h, dh) = self.hidden(act, x);
        let (u, du_dz) = act.eval(self.w2.dot(&h) + self.b2);
        ActorPass { u, h, dh, du_dz }
    }

    /// du/dW for the pass at input `x`.
    pub fn gradient(&self, pass: &ActorPass<N>, x: &Vector4<f64>) -> Self {
        let dz1 = (self.w2 * pass.du_dz).component_mul(&pass.dh);
        Self::new(dz1 * x.transpose(), dz1, pass.h * pass.du_dz, pass.du_dz)
    }
}

impl<const N: usize, const I: usize> Critic<N, I> {
    /// J at an input vector.
    pub fn evaluate(&self, act: Activation, input: SVector<f64, I>) -> CriticPass<N, I> {
        let (g, dg) = self.hidden(act, &input);
        CriticPass { j: self.w2.dot(&g) + self.b2, input, g, dg }
    }

    /// dJ/dW for the pass.
    pub fn gradient(&self, pass: &CriticPass<N, I>) -> Self {
        let dz = self.w2.component_mul(&pass.dg);
        Self::new(dz * pass.input.transpose(), dz, pass.g, 1.0)
    }

    /// dJ/d(input) for the pass: the path from every input through the hidden layer.
    pub fn d_j_d_input(&self, pass: &CriticPass<N, I>) -> SVector<f64, I> {
        self.w1.tr_mul(&self.w2.component_mul(&pass.dg))
    }
}

impl<const N: usize> Critic<N> {
    /// J(x, u): the action-dependent critic at scaled state `x` and action `u`.
    pub fn forward(&self, act: Activation, x: &Vector4<f64>, u: f64) -> CriticPass<N> {
        self.evaluate(act, Vector5::new(x[0], x[1], x[2], x[3], u))
    }

    /// dJ/du for the pass: the path from the action input through the hidden layer.
    pub fn d_j_d_u(&self, pass: &CriticPass<N>) -> f64 {
        self.w2.component_mul(&pass.dg).dot(&self.w1.column(4))
    }
}

impl<const N: usize> ModelNet<N> {
    pub fn new(w1: SMatrix<f64, N, 5>, b1: SVector<f64, N>, w2: SMatrix<f64, 4, N>, b2: Vector4<f64>) -> Self {
        Self { w1, b1, w2, b2 }
    }

    pub fn zeros() -> Self {
        Self { w1: SMatrix::zeros(), b1: SVector::zeros(), w2: SMatrix::zeros(), b2: Vector4::zeros() }
    }

    /// As [`Net::random`].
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
        c.w2[0] = 1.5;
        let before = c.clone();
        c.renormalize(1.5);
        assert_eq!(c, before, "a largest weight on the threshold is kept");
        c.w2[0] = 1.5f64.next_up();
        c.renormalize(1.5);
        assert_eq!(c.w2[0], 1.0);
        assert_eq!(c.w2[1], before.w2[1] / 1.5f64.next_up());
    }

    #[test]
    fn a_critic_with_one_non_finite_weight_is_not_finite() {
        let c = Critic::<6, 5>::random(&mut rng(), 0.5, true);
        assert!(c.is_finite());
        for i in 0..4 {
            let mut bad = c.clone();
            match i {
                0 => bad.w1[(2, 3)] = f64::NAN,
                1 => bad.b1[1] = f64::INFINITY,
                2 => bad.w2[5] = f64::NEG_INFINITY,
                _ => bad.b2 = f64::NAN,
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

    /// Every weight of a network, in one order, for finite differences.
    trait EachWeight: Clone {
        fn each_weight(&mut self) -> Vec<&mut f64>;
    }

    impl<const N: usize, const I: usize, O: Clone> EachWeight for Net<N, I, O> {
        fn each_weight(&mut self) -> Vec<&mut f64> {
            let output = std::iter::once(&mut self.b2);
            self.w1.iter_mut().chain(self.b1.iter_mut()).chain(self.w2.iter_mut()).chain(output).collect()
        }
    }

    impl<const N: usize> EachWeight for ModelNet<N> {
        fn each_weight(&mut self) -> Vec<&mut f64> {
            self.w1.iter_mut().chain(self.b1.iter_mut()).chain(self.w2.iter_mut()).chain(self.b2.iter_mut()).collect()
        }
    }

    /// Each weight of `gradient` against the central difference of `f` at `net` in that weight.
    fn check_gradient<W: EachWeight>(net: &W, gradient: &W, f: impl Fn(&W) -> f64, what: &str) {
        let analytic: Vec<f64> = gradient.clone().each_weight().into_iter().map(|g| *g).collect();
        assert_eq!(analytic.len(), net.clone().each_weight().len());
        for (k, g) in analytic.into_iter().enumerate() {
            let (mut p, mut m) = (net.clone(), net.clone());
            *p.each_weight()[k] += EPS;
            *m.each_weight()[k] -= EPS;
            check(g, (f(&p) - f(&m)) / (2.0 * EPS), &format!("{what}, weight {k}"));
        }
    }

    #[test]
    fn actor_gradient_matches_finite_differences() {
        for act in [Activation::BipolarSigmoid, Activation::Tanh] {
            let a = Actor::<6>::random(&mut rng(), 1.0, true);
            let x = Vector4::new(0.3, -0.7, 0.2, 0.9);
            let g = a.gradient(&a.forward(act, &x), &x);
            check_gradient(&a, &g, |a| a.forward(act, &x).u, "du/dW");
        }
    }

    #[test]
    fn critic_gradients_match_finite_differences() {
        for act in [Activation::BipolarSigmoid, Activation::Tanh] {
            let c = Critic::<6>::random(&mut rng(), 1.0, true);
            let x = Vector4::new(-0.4, 0.1, 0.8, -0.3);
            let u0 = 0.37;
            let pass = c.forward(act, &x, u0);
            check_gradient(&c, &c.gradient(&pass), |c| c.forward(act, &x, u0).j, "dJ/dW");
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
            let j = |c: &Critic<5, 4>, x: Vector4<f64>| c.evaluate(act, x).j;
            check_gradient(&c, &c.gradient(&pass), |c| j(c, x), "state critic dJ/dW");
            let dx = c.d_j_d_input(&pass);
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
            check_gradient(&m, &m.error_gradient(&pass, &(pass.out - target)), loss, "model loss gradient");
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
        c.w1[(0, 0)] = 3.0;
        c.w1[(1, 2)] = -1.5;
        c.w2[1] = 1.2;
        c.renormalize(1.5);
        assert_eq!(c.w1[(0, 0)], 1.0);
        assert_eq!(c.w1[(1, 2)], -0.5);
        assert_eq!(c.w2[1], 1.2, "the output layer is within the threshold");
    }
}
