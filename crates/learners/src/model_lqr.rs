//! `model_lqr`: indirect adaptive control as an adaptive critic. A linear model
//! x(t+1) = A x(t) + B tau(t) is fitted by recursive least squares to every transition the
//! learner sees; the discrete LQR of that model (the quadratic critic J = -x'Xx at its Riccati
//! fixed point, and the greedy actor u = -Kx) is re-solved after each trial and every
//! `lqr_every` steps inside one; the torque is tau_max sign(-Kx) (or -Kx within the actuator's
//! limits). Before the first model the torque follows an exploration rule (`lqr_explore`). The
//! pendubot has four states and one actuator; a plant shape ([`crate::PlantShape`]) gives any
//! other: n states and m actuators.
//!
//! The least squares are kept in information form: the exponentially weighted sums of phi phi'
//! and phi x(t+1)' with phi = (x(t), tau(t)), updated at every transition (45 multiply-adds for
//! the pendubot), and
//! solved by Cholesky when a gain is due. That is the recursive least-squares estimate without a
//! prior, and a singular regressor shows as a failed or ill-conditioned factorization instead of
//! a covariance that silently winds up. Every way an update can fail (a singular regressor, a
//! model that is not stabilizable, a Riccati iteration that does not converge, a gain that does
//! not stabilize the model) keeps the last good gain and says why in the step's report.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::agent::{Agent, Counters, KeptReason, ModelEvent, Probe, StepReport};
use crate::config::{LearnerConfig, LqrExplore};
use crate::lqr::{self, Design, dot};
use crate::rng::LearnerRng;
use crate::weights::{
    DesignRows, LinearModelState, WeightsError, WeightsFile, dynamic_matrix, finite, flat_matrix, rows,
};

/// The regressor counts as singular when, with its diagonal scaled to ones, the reciprocal of
/// its condition number (estimated from the Cholesky factor) is below this: the model's
/// coefficients would then carry fewer than about four significant digits.
const SINGULAR_RCOND: f64 = 1e-12;

/// A fitted model and the LQR designed for it, for n states and m actuators.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearDesign {
    /// n x n.
    pub a: DMatrix<f64>,
    /// n x m.
    pub b: DMatrix<f64>,
    /// The Riccati solution X: the cost-to-go is x'Xx.
    pub x: DMatrix<f64>,
    /// m x n: tau = -Kx before the actuators' limits.
    pub k: DMatrix<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelLqrLearner {
    cfg: LearnerConfig,
    /// sum over transitions of forgetting^age phi phi', phi = (x(t), tau(t)).
    info: DMatrix<f64>,
    /// sum over transitions of forgetting^age phi x(t+1)'.
    cross: DMatrix<f64>,
    transitions: u64,
    /// The design in use; None until the first good one.
    design: Option<LinearDesign>,
    /// x(t-1) and the torques the plant held after it, within the current trial.
    previous: Option<(DVector<f64>, DVector<f64>)>,
    /// The torques sent at the last step (across trials): with `lqr_delay` = 1 those the plant
    /// holds over the coming step.
    sent: DVector<f64>,
    /// The actions u of the last step, one per actuator.
    actions: DVector<f64>,
    /// The exploration rule's switching surfaces for the current trial, one row per actuator.
    surface: DMatrix<f64>,
    /// Steps since a gain update was last due.
    since_update: u32,
    trial: u32,
    trial_steps: u64,
    rng: LearnerRng,
    counters: Counters,
}

fn phi(x: &DVector<f64>, tau: &DVector<f64>) -> DVector<f64> {
    DVector::from_iterator(x.len() + tau.len(), x.iter().chain(tau.iter()).copied())
}

impl ModelLqrLearner {
    /// A learner with no data. `cfg` must be valid and select `model_lqr`.
    pub fn new(cfg: LearnerConfig) -> Self {
        let (n, m) = (cfg.states(), cfg.actuators());
        let mut rng = LearnerRng::from_seed(cfg.seed);
        let surface = DMatrix::from_fn(m, n, |_, _| rng.symmetric_unit());
        Self {
            info: DMatrix::zeros(n + m, n + m),
            cross: DMatrix::zeros(n + m, n),
            transitions: 0,
            design: None,
            previous: None,
            sent: DVector::zeros(m),
            actions: DVector::zeros(m),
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
    fn fit(&self) -> Result<(DMatrix<f64>, DMatrix<f64>), KeptReason> {
        let (n, p) = (self.cfg.states(), self.info.nrows());
        let singular = |rcond| KeptReason::SingularRegressor { rcond };
        let d = DVector::from_fn(p, |i, _| self.info[(i, i)].sqrt());
        if !d.iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err(singular(0.0));
        }
        let scaled = DMatrix::from_fn(p, p, |i, k| self.info[(i, k)] / (d[i] * d[k]));
        let chol = scaled.cholesky().ok_or(singular(0.0))?;
        let diag = chol.l_dirty().diagonal();
        let (lo, hi) = diag.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let rcond = (lo / hi).powi(2);
        if rcond.is_nan() || rcond < SINGULAR_RCOND {
            return Err(singular(rcond));
        }
        let rhs = DMatrix::from_fn(p, n, |i, k| self.cross[(i, k)] / d[i]);
        let solved = chol.solve(&rhs);
        // theta' = [A B]: row i of theta' predicts state i.
        let theta = DMatrix::from_fn(p, n, |i, k| solved[(i, k)] / d[i]);
        let a = DMatrix::from_fn(n, n, |i, k| theta[(k, i)]);
        let b = DMatrix::from_fn(n, p - n, |i, k| theta[(n + k, i)]);
        Ok((a, b))
    }

    /// Fits and designs; on success the new design is in use.
    fn update(&mut self) -> ModelEvent {
        let q = DVector::from_vec(self.cfg.cost_weights());
        let r = self.cfg.model_lqr.r;
        let result = self
            .fit()
            .and_then(|(a, b)| lqr::dlqr(&a, &b, &q, r).map(|d: Design| (a, b, d)).map_err(KeptReason::Design));
        match result {
            Ok((a, b, d)) => {
                let radius = d.closed_loop_radius;
                self.design = Some(LinearDesign { a, b, x: d.x, k: d.k });
                self.counters.designs += 1;
                ModelEvent::Designed { transitions: self.transitions, closed_loop_radius: radius }
            }
            Err(reason) => {
                self.counters.kept_gains += 1;
                ModelEvent::Kept(reason)
            }
        }
    }

    /// The actuators' values for actions `u`.
    fn torques(&self, u: &DVector<f64>) -> DVector<f64> {
        DVector::from_fn(u.len(), |j, _| self.cfg.actuator(j).apply(u[j]))
    }

    /// The continuous actions: -Kx over each actuator's max with a design, else the exploration
    /// rule's (w . x / scale per actuator, or +-1 at random when `random` is given).
    fn action(&self, x: &DVector<f64>, random: Option<DVector<f64>>) -> DVector<f64> {
        let per_max = |tau: DVector<f64>| DVector::from_fn(tau.len(), |j, _| tau[j] / self.cfg.actuator(j).max);
        match (&self.design, self.cfg.model_lqr.explore, random) {
            (Some(d), ..) if self.cfg.model_lqr.delay == 1 => {
                // The torque sent now acts from the next step on: the gain acts on the state the
                // model predicts for then, under the torque the plant holds until then.
                per_max(-(&d.k * ((&d.a * x) + (&d.b * &self.sent))))
            }
            (Some(d), ..) => per_max(-(&d.k * x)),
            (None, LqrExplore::RandomSign, Some(draw)) => draw,
            (None, ..) => {
                let scaled = DVector::from_fn(x.len(), |i, _| x[i] / self.cfg.state_scale(i));
                let rows = self.surface.nrows();
                DVector::from_fn(rows, |j, _| dot(self.surface.row(j).transpose().as_slice(), scaled.as_slice()))
            }
        }
    }

    /// -x'Xx of the model's next state after torques `tau` from `x`, and its derivative in the
    /// first actuator's torque.
    fn next_value(&self, x: &DVector<f64>, tau: &DVector<f64>) -> (f64, f64) {
        match &self.design {
            Some(d) => {
                let next = (&d.a * x) + (&d.b * tau);
                let xn = &d.x * &next;
                (-dot(next.as_slice(), xn.as_slice()), -2.0 * dot(d.b.column(0).as_slice(), xn.as_slice()))
            }
            None => (0.0, 0.0),
        }
    }

    /// The model's prediction error on a transition, in the states' scales.
    fn prediction_error(&self, before: &DVector<f64>, tau: &DVector<f64>, after: &DVector<f64>) -> f64 {
        let Some(d) = &self.design else { return 0.0 };
        let predicted = (&d.a * before) + (&d.b * tau);
        (0..after.len()).map(|i| ((predicted[i] - after[i]) / self.cfg.state_scale(i)).powi(2)).sum::<f64>().sqrt()
    }

    /// The state as the learner holds it: the first n entries of `x`, missing ones NaN.
    fn state(&self, x: &[f64]) -> DVector<f64> {
        DVector::from_fn(self.cfg.states(), |i, _| x.get(i).copied().unwrap_or(f64::NAN))
    }
}

impl Agent for ModelLqrLearner {
    fn step(&mut self, x: &[f64], r: f64) -> StepReport {
        let x = self.state(x);
        let mut rep = StepReport::of_reward(r);
        let failure = rep.failure;
        let learning = self.cfg.learning;
        if let Some((before, tau)) = &self.previous {
            rep.e_m = self.prediction_error(before, tau, &x);
            if learning && x.iter().all(|v| v.is_finite()) {
                let p = phi(before, tau);
                let mu = self.cfg.model_lqr.forgetting;
                // In place, as info mu + p p' and cross mu + p x' (the same products and sums).
                self.info.scale_mut(mu);
                self.info.ger(1.0, &p, &p, 1.0);
                self.cross.scale_mut(mu);
                self.cross.ger(1.0, &p, &x, 1.0);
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
        let random = (self.design.is_none() && self.cfg.model_lqr.explore == LqrExplore::RandomSign).then(|| {
            DVector::from_fn(self.cfg.actuators(), |_, _| if self.rng.symmetric_unit() < 0.0 { -1.0 } else { 1.0 })
        });
        let u = self.action(&x, random);
        let tau = self.torques(&u);
        (rep.u, rep.tau) = (u[0], tau[0]);
        rep.j = self.design.as_ref().map_or(0.0, |d| -dot(x.as_slice(), (&d.x * &x).as_slice()));
        self.counters.steps += 1;
        if failure {
            self.previous = None;
            self.trial += 1;
            self.trial_steps = 0;
            let (m, n) = self.surface.shape();
            self.surface = DMatrix::from_fn(m, n, |_, _| self.rng.symmetric_unit());
        } else {
            // The torques the plant holds over the next step: these, or with a delay the last.
            let held = if self.cfg.model_lqr.delay == 1 { self.sent.clone() } else { tau.clone() };
            self.previous = Some((x, held));
            self.trial_steps += 1;
        }
        self.sent = tau;
        self.actions = u;
        rep
    }

    fn act(&self, x: &[f64]) -> (f64, f64) {
        let u = self.action(&self.state(x), None);
        (u[0], self.torques(&u)[0])
    }

    fn probe(&self, x: &[f64]) -> Probe {
        let x = self.state(x);
        let u = self.action(&x, None);
        let max = self.cfg.actuator(0).max;
        let with_first = |tau0: f64| {
            let mut tau = DVector::from_fn(u.len(), |j, _| self.cfg.actuator(j).max * u[j]);
            tau[0] = tau0;
            self.next_value(&x, &tau)
        };
        let (j, d_j_d_tau) = with_first(max * u[0]);
        Probe { u: u[0], j, d_j_d_u: d_j_d_tau * max, j_plus: with_first(max).0, j_minus: with_first(-max).0 }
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
        let state = LinearModelState {
            transitions: self.transitions,
            info: rows(&self.info),
            cross: rows(&self.cross),
            design: self.design.as_ref().map(Into::into),
            lqr_weights: self.cfg.cost_weights(),
            lqr_r: self.cfg.model_lqr.r,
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

    fn gain(&self) -> Option<&DMatrix<f64>> {
        self.design.as_ref().map(|d| &d.k)
    }

    fn last_actions(&self) -> Option<(&[f64], &[f64])> {
        Some((self.actions.as_slice(), self.sent.as_slice()))
    }
}

/// The weights file's form of model_lqr's learned state: this learner writes and reads it.
impl From<&LinearDesign> for DesignRows {
    fn from(d: &LinearDesign) -> Self {
        Self { a: rows(&d.a), b: rows(&d.b).concat(), x: rows(&d.x), k: rows(&d.k).concat() }
    }
}

impl WeightsFile {
    /// A model_lqr learner's statistics, transition count and design, if the file fits.
    #[allow(clippy::type_complexity)]
    pub fn to_linear_model(
        &self,
        cfg: &LearnerConfig,
    ) -> Result<(DMatrix<f64>, DMatrix<f64>, u64, Option<LinearDesign>), WeightsError> {
        self.check(cfg)?;
        let state = self.linear_model.as_ref().ok_or(WeightsError::Mismatch("it holds no linear model".into()))?;
        let (n, m) = (cfg.states(), cfg.actuators());
        let weights = cfg.cost_weights();
        let r = cfg.model_lqr.r;
        if state.lqr_weights != weights || state.lqr_r != r {
            return Err(WeightsError::Mismatch(format!(
                "its gain was designed for lqr_weights {:?}, lqr_r {}; the learner has {weights:?}, {r}",
                state.lqr_weights, state.lqr_r
            )));
        }
        let info = dynamic_matrix("linear_model.info", &state.info, n + m, n + m)?;
        let cross = dynamic_matrix("linear_model.cross", &state.cross, n + m, n)?;
        finite(info.iter().chain(&cross).all(|v| v.is_finite()))?;
        let design = match &state.design {
            None => None,
            Some(d) => {
                let design = LinearDesign {
                    a: dynamic_matrix("design.a", &d.a, n, n)?,
                    b: flat_matrix("design.b", &d.b, n, m)?,
                    x: dynamic_matrix("design.x", &d.x, n, n)?,
                    k: flat_matrix("design.k", &d.k, m, n)?,
                };
                finite(design.a.iter().chain(&design.b).chain(&design.x).chain(&design.k).all(|v| v.is_finite()))?;
                Some(design)
            }
        };
        Ok((info, cross, state.transitions, design))
    }

    /// A model_lqr file holding only a model and the LQR designed for it (no statistics): what
    /// a frozen learner needs to play that design, such as the exact linearization's.
    pub fn from_design(cfg: &LearnerConfig, design: LinearDesign) -> Self {
        let (n, m) = (cfg.states(), cfg.actuators());
        let state = LinearModelState {
            transitions: 0,
            info: rows(&DMatrix::zeros(n + m, n + m)),
            cross: rows(&DMatrix::zeros(n + m, n)),
            design: Some((&design).into()),
            lqr_weights: cfg.cost_weights(),
            lqr_r: cfg.model_lqr.r,
        };
        Self::linear_model(0, state)
    }
}
