//! `model_lqr`: indirect adaptive control as an adaptive critic. A linear model
//! x(t+1) = A x(t) + b tau(t) is fitted by recursive least squares to every transition the
//! learner sees; the discrete LQR of that model (the quadratic critic J = -x'Xx at its Riccati
//! fixed point, and the greedy actor u = -Kx) is re-solved after each trial and every
//! `lqr_every` steps inside one; the torque is tau_max sign(-Kx). Before the first model the torque
//! follows an exploration rule (`lqr_explore`).
//!
//! The least squares are kept in information form: the exponentially weighted sums of phi phi'
//! and phi x(t+1)' with phi = (x(t), tau(t)), updated at every transition (45 multiply-adds), and
//! solved by Cholesky when a gain is due. That is the recursive least-squares estimate without a
//! prior, and a singular regressor shows as a failed or ill-conditioned factorization instead of
//! a covariance that silently winds up. Every way an update can fail (a singular regressor, a
//! model that is not stabilizable, a Riccati iteration that does not converge, a gain that does
//! not stabilize the model) keeps the last good gain and says why in the step's report.

use nalgebra::{Matrix4, Matrix5, Matrix5x4, RowVector4, Vector4, Vector5};
use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Counters, KeptReason, ModelEvent, Probe, StepReport};
use crate::config::{LearnerConfig, LqrExplore};
use crate::lqr::{self, Design};
use crate::rng::LearnerRng;
use crate::weights::{DesignRows, LinearModelState, WeightsError, WeightsFile, finite, matrix, rows, vector};

/// The regressor counts as singular when, with its diagonal scaled to ones, the reciprocal of
/// its condition number (estimated from the Cholesky factor) is below this: the model's
/// coefficients would then carry fewer than about four significant digits.
const SINGULAR_RCOND: f64 = 1e-12;

/// A fitted model and the LQR designed for it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearDesign {
    pub a: Matrix4<f64>,
    pub b: Vector4<f64>,
    /// The Riccati solution X: the cost-to-go is x'Xx.
    pub x: Matrix4<f64>,
    /// u = -Kx.
    pub k: RowVector4<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelLqrLearner {
    cfg: LearnerConfig,
    /// sum over transitions of forgetting^age phi phi', phi = (x(t), tau(t)).
    info: Matrix5<f64>,
    /// sum over transitions of forgetting^age phi x(t+1)'.
    cross: Matrix5x4<f64>,
    transitions: u64,
    /// The design in use; None until the first good one.
    design: Option<LinearDesign>,
    /// x(t-1) and the torque the plant held after it, within the current trial.
    previous: Option<([f64; 4], f64)>,
    /// The torque sent at the last step (across trials): with `lqr_delay` = 1 the one the plant
    /// holds over the coming step.
    #[serde(default)]
    sent: f64,
    /// The exploration rule's switching surface for the current trial.
    surface: Vector4<f64>,
    /// Steps since a gain update was last due.
    since_update: u32,
    trial: u32,
    trial_steps: u64,
    rng: LearnerRng,
    counters: Counters,
}

fn phi(x: &[f64; 4], tau: f64) -> Vector5<f64> {
    Vector5::new(x[0], x[1], x[2], x[3], tau)
}

impl ModelLqrLearner {
    /// A learner with no data. `cfg` must be valid and select `model_lqr`.
    pub fn new(cfg: LearnerConfig) -> Self {
        let mut rng = LearnerRng::from_seed(cfg.seed);
        let surface = Vector4::from_fn(|_, _| rng.symmetric_unit());
        Self {
            info: Matrix5::zeros(),
            cross: Matrix5x4::zeros(),
            transitions: 0,
            design: None,
            previous: None,
            sent: 0.0,
            surface,
            since_update: 0,
            trial: 1,
            trial_steps: 0,
            rng,
            counters: Counters::default(),
            cfg,
        }
    }

    pub fn design(&self) -> Option<&LinearDesign> {
        self.design.as_ref()
    }

    /// The least-squares model of the transitions so far, or why there is none.
    fn fit(&self) -> Result<(Matrix4<f64>, Vector4<f64>), KeptReason> {
        let singular = |rcond| KeptReason::SingularRegressor { rcond };
        let d = Vector5::from_fn(|i, _| self.info[(i, i)].sqrt());
        if !d.iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err(singular(0.0));
        }
        let scaled = Matrix5::from_fn(|i, k| self.info[(i, k)] / (d[i] * d[k]));
        let chol = scaled.cholesky().ok_or(singular(0.0))?;
        let diag = chol.l_dirty().diagonal();
        let (lo, hi) = diag.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let rcond = (lo / hi).powi(2);
        if rcond.is_nan() || rcond < SINGULAR_RCOND {
            return Err(singular(rcond));
        }
        let rhs = Matrix5x4::from_fn(|i, k| self.cross[(i, k)] / d[i]);
        let solved = chol.solve(&rhs);
        // theta' = [A b]: row i of theta' predicts state i.
        let theta = Matrix5x4::from_fn(|i, k| solved[(i, k)] / d[i]);
        let a = Matrix4::from_fn(|i, k| theta[(k, i)]);
        let b = Vector4::from_fn(|i, _| theta[(4, i)]);
        Ok((a, b))
    }

    /// Fits and designs; on success the new design is in use.
    fn update(&mut self) -> ModelEvent {
        let l = &self.cfg.model_lqr;
        let q = Vector4::from(l.q.0);
        let result = self
            .fit()
            .and_then(|(a, b)| lqr::dlqr(&a, &b, &q, l.r).map(|d: Design| (a, b, d)).map_err(KeptReason::Design));
        match result {
            Ok((a, b, d)) => {
                self.design = Some(LinearDesign { a, b, x: d.x, k: d.k });
                self.counters.designs += 1;
                ModelEvent::Designed { transitions: self.transitions, closed_loop_radius: d.closed_loop_radius }
            }
            Err(reason) => {
                self.counters.kept_gains += 1;
                ModelEvent::Kept(reason)
            }
        }
    }

    fn torque(&self, u: f64) -> f64 {
        self.cfg.actuation.torque(u, self.cfg.tau_max)
    }

    /// The continuous action: -Kx / tau_max with a design, else the exploration rule's (the sign
    /// of w . x / input_scale, or +-1 at random when `random` is given).
    fn action(&self, x: &[f64; 4], random: Option<f64>) -> f64 {
        match (&self.design, self.cfg.model_lqr.explore, random) {
            (Some(d), ..) if self.cfg.model_lqr.delay == 1 => {
                // The torque sent now acts from the next step on: the gain acts on the state the
                // model predicts for then, under the torque the plant holds until then.
                -(d.k * (d.a * Vector4::from(*x) + d.b * self.sent))[0] / self.cfg.tau_max
            }
            (Some(d), ..) => -(d.k * Vector4::from(*x))[0] / self.cfg.tau_max,
            (None, LqrExplore::RandomSign, Some(draw)) => draw,
            (None, ..) => {
                let s = &self.cfg.input_scale;
                self.surface.dot(&Vector4::new(x[0] / s[0], x[1] / s[1], x[2] / s[2], x[3] / s[3]))
            }
        }
    }

    /// -x'Xx of the model's next state after torque `tau` from `x`, and its derivative in tau.
    fn next_value(&self, x: &[f64; 4], tau: f64) -> (f64, f64) {
        match &self.design {
            Some(d) => {
                let next = d.a * Vector4::from(*x) + d.b * tau;
                let xn = d.x * next;
                (-next.dot(&xn), -2.0 * d.b.dot(&xn))
            }
            None => (0.0, 0.0),
        }
    }

    /// The model's prediction error on a transition, in the networks' input scaling.
    fn prediction_error(&self, before: &[f64; 4], tau: f64, after: &[f64; 4]) -> f64 {
        let Some(d) = &self.design else { return 0.0 };
        let predicted = d.a * Vector4::from(*before) + d.b * tau;
        let s = &self.cfg.input_scale;
        (0..4).map(|i| ((predicted[i] - after[i]) / s[i]).powi(2)).sum::<f64>().sqrt()
    }
}

impl Agent for ModelLqrLearner {
    fn step(&mut self, x: &[f64; 4], r: f64) -> StepReport {
        let failure = r < 0.0;
        let learning = self.cfg.learning;
        let mut rep = StepReport { failure, ..StepReport::default() };
        if let Some((before, tau)) = self.previous {
            rep.e_m = self.prediction_error(&before, tau, x);
            if learning && x.iter().all(|v| v.is_finite()) {
                let p = phi(&before, tau);
                let mu = self.cfg.model_lqr.forgetting;
                self.info = self.info * mu + p * p.transpose();
                self.cross = self.cross * mu + p * Vector4::from(*x).transpose();
                self.transitions += 1;
            }
        }
        self.since_update += 1;
        let l = &self.cfg.model_lqr;
        // Due after a failure, every lqr_every steps, and once at the step that brings the
        // lqr_min_transitions-th transition; an update that fails is retried on that schedule.
        let first = self.design.is_none() && self.transitions == l.min_transitions as u64;
        let due = failure || first || self.since_update >= l.every;
        if learning && due && self.transitions >= l.min_transitions as u64 {
            rep.model_event = self.update();
            self.since_update = 0;
        }
        let random = (self.design.is_none() && self.cfg.model_lqr.explore == LqrExplore::RandomSign)
            .then(|| if self.rng.symmetric_unit() < 0.0 { -1.0 } else { 1.0 });
        rep.u = self.action(x, random);
        rep.tau = self.torque(rep.u);
        rep.j = self.design.as_ref().map_or(0.0, |d| -Vector4::from(*x).dot(&(d.x * Vector4::from(*x))));
        self.counters.steps += 1;
        if failure {
            self.previous = None;
            self.trial += 1;
            self.trial_steps = 0;
            self.surface = Vector4::from_fn(|_, _| self.rng.symmetric_unit());
        } else {
            // The torque the plant holds over the next step: this one, or with a delay the last.
            let held = if self.cfg.model_lqr.delay == 1 { self.sent } else { rep.tau };
            self.previous = Some((*x, held));
            self.trial_steps += 1;
        }
        self.sent = rep.tau;
        rep
    }

    fn act(&self, x: &[f64; 4]) -> (f64, f64) {
        let u = self.action(x, None);
        (u, self.torque(u))
    }

    fn probe(&self, x: &[f64; 4]) -> Probe {
        let (u, tau_max) = (self.action(x, None), self.cfg.tau_max);
        let (j, d_j_d_tau) = self.next_value(x, tau_max * u);
        Probe {
            u,
            j,
            d_j_d_u: d_j_d_tau * tau_max,
            j_plus: self.next_value(x, tau_max).0,
            j_minus: self.next_value(x, -tau_max).0,
        }
    }

    fn config(&self) -> &LearnerConfig {
        &self.cfg
    }
    fn trial(&self) -> u32 {
        self.trial
    }
    fn trial_steps(&self) -> u64 {
        self.trial_steps
    }
    fn counters(&self) -> Counters {
        self.counters
    }
    fn learning_rates(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn set_learning(&mut self, on: bool) {
        self.cfg.learning = on;
    }

    fn weights(&self) -> WeightsFile {
        let l = &self.cfg.model_lqr;
        let state = LinearModelState {
            transitions: self.transitions,
            info: crate::weights::rows(&self.info),
            cross: crate::weights::rows(&self.cross),
            design: self.design.as_ref().map(Into::into),
            lqr_weights: l.q.0,
            lqr_r: l.r,
        };
        WeightsFile::linear_model(self.trial - 1, state)
    }

    fn load_weights(&mut self, file: &WeightsFile) -> Result<(), WeightsError> {
        let (info, cross, transitions, design) = file.to_linear_model(&self.cfg)?;
        self.info = info;
        self.cross = cross;
        self.transitions = transitions;
        self.design = design;
        self.previous = None;
        self.since_update = 0;
        Ok(())
    }

    fn gain(&self) -> Option<[f64; 4]> {
        self.design.as_ref().map(|d| [d.k[0], d.k[1], d.k[2], d.k[3]])
    }
}

/// The weights file's form of model_lqr's learned state: this learner writes and reads it.
impl From<&LinearDesign> for DesignRows {
    fn from(d: &LinearDesign) -> Self {
        Self { a: rows(&d.a), b: d.b.iter().copied().collect(), x: rows(&d.x), k: d.k.iter().copied().collect() }
    }
}

impl WeightsFile {
    /// A model_lqr learner's statistics, transition count and design, if the file fits.
    #[allow(clippy::type_complexity)]
    pub fn to_linear_model(
        &self,
        cfg: &LearnerConfig,
    ) -> Result<(Matrix5<f64>, Matrix5x4<f64>, u64, Option<LinearDesign>), WeightsError> {
        self.check(cfg)?;
        let state = self.linear_model.as_ref().ok_or(WeightsError::Mismatch("it holds no linear model".into()))?;
        let l = &cfg.model_lqr;
        if state.lqr_weights != l.q.0 || state.lqr_r != l.r {
            return Err(WeightsError::Mismatch(format!(
                "its gain was designed for lqr_weights {:?}, lqr_r {}; the learner has {:?}, {}",
                state.lqr_weights, state.lqr_r, l.q.0, l.r
            )));
        }
        let info: Matrix5<f64> = matrix("linear_model.info", &state.info)?;
        let cross: Matrix5x4<f64> = matrix("linear_model.cross", &state.cross)?;
        finite(info.iter().chain(&cross).all(|v| v.is_finite()))?;
        let design = match &state.design {
            None => None,
            Some(d) => {
                let design = LinearDesign {
                    a: matrix::<4, 4>("design.a", &d.a)?,
                    b: vector::<4>("design.b", &d.b)?,
                    x: matrix::<4, 4>("design.x", &d.x)?,
                    k: RowVector4::from(vector::<4>("design.k", &d.k)?.transpose()),
                };
                finite(design.a.iter().chain(&design.b).chain(&design.x).chain(&design.k).all(|v| v.is_finite()))?;
                Some(design)
            }
        };
        Ok((info, cross, state.transitions, design))
    }

    /// A model_lqr file holding only a model and the LQR designed for it (no statistics): what
    /// a frozen learner needs to play that design, such as the exact linearization's.
    pub fn from_design(
        cfg: &LearnerConfig,
        a: Matrix4<f64>,
        b: Vector4<f64>,
        x: Matrix4<f64>,
        k: RowVector4<f64>,
    ) -> Self {
        let l = &cfg.model_lqr;
        let state = LinearModelState {
            transitions: 0,
            info: rows(&Matrix5::<f64>::zeros()),
            cross: rows(&Matrix5x4::<f64>::zeros()),
            design: Some((&LinearDesign { a, b, x, k }).into()),
            lqr_weights: l.q.0,
            lqr_r: l.r,
        };
        Self::linear_model(0, state)
    }
}
