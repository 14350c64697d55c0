//! The cart-pole benchmark of Barto, Sutton & Anderson (1983) with cart and pole friction, the
//! system on which Si & Wang (2001) report ADHDP balancing in about 6 trials: the validation case
//! of this project's learner.
//!
//! State `(theta, dtheta, x, dx)`: pole angle from upright (rad) and its rate, cart position (m)
//! and velocity. The force acts on the cart. A trial fails when |theta| > 12° or |x| > 2.4 m.
//! Optional uniform actuator and sensor noise, as in Si & Wang's noisy cases: the applied force is
//! `F (1 + a u)` and each observed state component `x_i (1 + s u_i)`, u uniform in [-1, 1).

#![forbid(unsafe_code)]

use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use serde::{Deserialize, Serialize};

pub use simkit::State;

/// Physical parameters (Barto et al. 1983).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CartPoleParams {
    /// Gravity (m/s2).
    pub g: f64,
    /// Cart mass (kg).
    pub cart_mass: f64,
    /// Pole mass (kg).
    pub pole_mass: f64,
    /// Half the pole length (m).
    pub half_length: f64,
    /// Coefficient of friction of the cart on the track.
    pub cart_friction: f64,
    /// Coefficient of friction of the pole on the cart.
    pub pole_friction: f64,
}

impl Default for CartPoleParams {
    fn default() -> Self {
        Self { g: 9.8, cart_mass: 1.0, pole_mass: 0.1, half_length: 0.5, cart_friction: 5e-4, pole_friction: 2e-6 }
    }
}

impl CartPoleParams {
    pub fn validate(&self) -> Result<(), String> {
        for (name, v) in
            [("cart_mass", self.cart_mass), ("pole_mass", self.pole_mass), ("half_length", self.half_length)]
        {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v} must be finite and > 0"));
            }
        }
        for (name, v) in [("g", self.g), ("cart_friction", self.cart_friction), ("pole_friction", self.pole_friction)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} must be finite and >= 0"));
            }
        }
        Ok(())
    }

    /// Time derivative under force `f` (N) on the cart (Barto et al. 1983, eq. 23-24).
    pub fn derivative(&self, s: &State, f: f64) -> State {
        let (theta, dtheta, _x, dx) = (s[0], s[1], s[2], s[3]);
        let (m, mc, l) = (self.pole_mass, self.cart_mass, self.half_length);
        let total = m + mc;
        let (sin, cos) = (libm::sin(theta), libm::cos(theta));
        let sgn_dx = sign(dx);
        let ddtheta = (self.g * sin
            + cos * ((-f - m * l * dtheta * dtheta * sin + self.cart_friction * sgn_dx) / total)
            - self.pole_friction * dtheta / (m * l))
            / (l * (4.0 / 3.0 - m * cos * cos / total));
        let ddx = (f + m * l * (dtheta * dtheta * sin - ddtheta * cos) - self.cart_friction * sgn_dx) / total;
        State::new(dtheta, ddtheta, dx, ddx)
    }
}

/// The sign of the cart's velocity in its Coulomb friction: 0 at rest.
fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl CartPoleParams {
    /// The exact Jacobian of [`CartPoleParams::derivative`]: columns d/d(theta, dtheta, x, dx, F) of
    /// the rows (dtheta, theta'', dx, x''), analytic from Barto et al.'s eq. 23-24. The cart's
    /// Coulomb friction `cart_friction sgn(dx)` is piecewise constant in dx: its derivative is 0
    /// wherever it exists (everywhere but dx = 0).
    pub fn jacobian(&self, s: &State, f: f64) -> nalgebra::Matrix4x5<f64> {
        let (theta, dtheta) = (s[0], s[1]);
        let (m, l) = (self.pole_mass, self.half_length);
        let total = m + self.cart_mass;
        let (sin, cos) = (libm::sin(theta), libm::cos(theta));
        let ddtheta = self.derivative(s, f)[1];
        // theta'' = n / d with a = (-F - m l dtheta^2 sin + friction) / total, n = g sin + cos a -
        // pole_friction dtheta / (m l) and d = l (4/3 - m cos^2 / total).
        let friction = self.cart_friction * sign(s[3]);
        let a = (-f - m * l * dtheta * dtheta * sin + friction) / total;
        let d = l * (4.0 / 3.0 - m * cos * cos / total);
        let (da_dtheta, da_ddtheta, da_df) =
            (-m * l * dtheta * dtheta * cos / total, -2.0 * m * l * dtheta * sin / total, -1.0 / total);
        let dn_dtheta = self.g * cos - sin * a + cos * da_dtheta;
        let dn_ddtheta = cos * da_ddtheta - self.pole_friction / (m * l);
        let dd_dtheta = 2.0 * l * m * cos * sin / total;
        let row = [(dn_dtheta - ddtheta * dd_dtheta) / d, dn_ddtheta / d, cos * da_df / d];
        let mut j = nalgebra::Matrix4x5::zeros();
        j[(0, 1)] = 1.0;
        j[(2, 3)] = 1.0;
        (j[(1, 0)], j[(1, 1)], j[(1, 4)]) = (row[0], row[1], row[2]);
        // x'' = (F + m l (dtheta^2 sin - theta'' cos) - friction) / total.
        j[(3, 0)] = m * l * (dtheta * dtheta * cos - row[0] * cos + ddtheta * sin) / total;
        j[(3, 1)] = m * l * (2.0 * dtheta * sin - row[1] * cos) / total;
        j[(3, 4)] = (1.0 - m * l * cos * row[2]) / total;
        j
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CartPoleConfig {
    pub params: CartPoleParams,
    /// Failure bounds: |theta| > theta_max (rad) or |x| > x_max (m).
    pub theta_max: f64,
    pub x_max: f64,
    /// Half-width of a uniform random offset of theta at each trial start (rad); Si & Wang start
    /// every trial at zero.
    pub theta_spread: f64,
    /// Longest RK4 substep inside a step (s).
    pub max_step: f64,
    /// Relative amplitude of uniform actuator noise.
    pub actuator_noise: f64,
    /// Relative amplitude of uniform sensor noise on each observed component.
    pub sensor_noise: f64,
    pub seed: u64,
}

impl Default for CartPoleConfig {
    fn default() -> Self {
        Self {
            params: CartPoleParams::default(),
            theta_max: 12f64.to_radians(),
            x_max: 2.4,
            theta_spread: 0.0,
            max_step: 0.02,
            actuator_noise: 0.0,
            sensor_noise: 0.0,
            seed: 0,
        }
    }
}

impl CartPoleConfig {
    pub fn validate(&self) -> Result<(), String> {
        self.params.validate()?;
        for (name, v) in [("theta_max", self.theta_max), ("x_max", self.x_max), ("max_step", self.max_step)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v} must be finite and > 0"));
            }
        }
        for (name, v) in [
            ("theta_spread", self.theta_spread),
            ("actuator_noise", self.actuator_noise),
            ("sensor_noise", self.sensor_noise),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} must be finite and >= 0"));
            }
        }
        if self.theta_spread >= self.theta_max {
            return Err(format!("theta_spread = {} must be below theta_max = {}", self.theta_spread, self.theta_max));
        }
        Ok(())
    }
}

use simkit::random::symmetric_unit;
use simkit::{Progress, Trials};
pub use simkit::{StepOutcome, TrialPlant};

/// Why a step was refused; the state is kept as it was.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CartPoleError {
    #[error("the cart-pole state became non-finite under force {force} N; the previous state is kept")]
    NonFinite { force: f64 },
}

/// A cart-pole run: trials restart on the step after a failure, as the pendubot's with
/// reset_on_failure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CartPole {
    config: CartPoleConfig,
    /// Trial starts (stream 0) and noise (stream 2) are separate, so noise does not move starts.
    starts: ChaCha8Rng,
    noise: ChaCha8Rng,
    progress: Progress,
}

impl CartPole {
    /// A start at rest with the pole at a uniform random angle within theta_spread (inside the bounds).
    fn start_state(&mut self) -> State {
        State::new(self.config.theta_spread * symmetric_unit(&mut self.starts), 0.0, 0.0, 0.0)
    }

    /// [`TrialPlant::step`] with its error typed: one step with force `f` (N) held over `h`;
    /// after a failure, starts the next trial instead.
    pub fn step(&mut self, f: f64, h: f64) -> Result<StepOutcome, CartPoleError> {
        if self.failed() {
            self.start_next_trial();
            return Ok(StepOutcome::Restarted);
        }
        let a = self.config.actuator_noise;
        let force = if a == 0.0 { f } else { f * (1.0 + a * symmetric_unit(&mut self.noise)) };
        let p = self.config.params;
        let x = simkit::rk4::integrate(|x| p.derivative(x, force), &self.progress.state, h, self.config.max_step);
        if !x.iter().all(|v| v.is_finite()) {
            return Err(CartPoleError::NonFinite { force });
        }
        Ok(self.advance_to(x))
    }
}

impl TrialPlant for CartPole {
    type Config = CartPoleConfig;

    fn new(config: CartPoleConfig) -> Self {
        let starts = ChaCha8Rng::seed_from_u64(config.seed);
        let mut noise = ChaCha8Rng::seed_from_u64(config.seed);
        noise.set_stream(2);
        let mut c =
            Self { config, starts, noise, progress: Progress { state: State::zeros(), trials: Trials::first(false) } };
        c.progress.state = c.start_state();
        c
    }
    simkit::trial_plant_accessors!();
    /// Whether the true state is outside the bounds.
    fn outside(&self) -> bool {
        self.progress.state[0].abs() > self.config.theta_max || self.progress.state[2].abs() > self.config.x_max
    }
    fn restarts_on_failure(&self) -> bool {
        true
    }
    fn step(&mut self, f: f64, h: f64) -> Result<StepOutcome, String> {
        CartPole::step(self, f, h).map_err(|e| e.to_string())
    }
    fn start_next_trial(&mut self) {
        self.progress.state = self.start_state();
        self.progress.trials.next(false);
    }
    fn derivative(&self, f: f64) -> State {
        self.config.params.derivative(&self.progress.state, f)
    }
    fn jacobian(&self, f: f64) -> nalgebra::Matrix4x5<f64> {
        self.config.params.jacobian(&self.progress.state, f)
    }
    /// Draws fresh sensor noise when it is on.
    fn observe(&mut self) -> State {
        let s = self.config.sensor_noise;
        if s == 0.0 {
            return self.progress.state;
        }
        let state = self.progress.state;
        State::from_fn(|i, _| state[i] * (1.0 + s * symmetric_unit(&mut self.noise)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upright_is_an_unstable_equilibrium() {
        let p = CartPoleParams::default();
        assert_eq!(p.derivative(&State::zeros(), 0.0), State::zeros());
        let d = p.derivative(&State::new(0.01, 0.0, 0.0, 0.0), 0.0);
        assert!(d[1] > 0.0, "the pole falls the way it leans");
        let push = p.derivative(&State::zeros(), 10.0);
        assert!(push[3] > 0.0 && push[1] < 0.0, "pushing the cart right tips the pole left");
    }

    #[test]
    fn the_exact_jacobian_matches_central_differences_over_random_states() {
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let mut worst: f64 = 0.0;
        for n in 0..10_000 {
            let p = CartPoleParams { pole_friction: if n % 2 == 0 { 2e-6 } else { 0.05 }, ..CartPoleParams::default() };
            let mut u = |scale: f64| scale * symmetric_unit(&mut rng);
            // Away from dx = 0, where the Coulomb friction jumps.
            let dx = u(3.0);
            let x = State::new(u(1.5), u(10.0), u(3.0), if dx.abs() < 1e-3 { 0.5 } else { dx });
            let f = u(10.0);
            let exact = p.jacobian(&x, f);
            for c in 0..5 {
                let h = 1e-6 * (1.0 + if c < 4 { x[c].abs() } else { f.abs() });
                let numeric = central_difference(&p, &x, f, c, h);
                let err = (exact.column(c) - numeric).amax() / exact.column(c).amax().max(1.0);
                worst = worst.max(err);
                assert!(err < 1e-7, "state {n} {x:?}, force {f}, column {c}: relative error {err:e}");
            }
        }
        assert!(worst > 0.0, "the differences are real numbers, not a copy");
    }

    /// Column `c` of the Jacobian by central differences of step `h`: in the state's item `c`, or
    /// in the force for `c` = 4.
    fn central_difference(p: &CartPoleParams, x: &State, f: f64, c: usize, h: f64) -> State {
        let (mut xp, mut xm, mut fp, mut fm) = (*x, *x, f, f);
        if c < 4 {
            (xp[c], xm[c]) = (x[c] + h, x[c] - h);
        } else {
            (fp, fm) = (f + h, f - h);
        }
        (p.derivative(&xp, fp) - p.derivative(&xm, fm)) / (2.0 * h)
    }

    /// At the cart at rest the Coulomb friction is 0 and so is its derivative: the Jacobian's
    /// columns in theta, dtheta and F (which keep the cart at rest) are still the differences'.
    #[test]
    fn the_exact_jacobian_holds_with_the_cart_at_rest() {
        let p = CartPoleParams::default();
        let (x, f) = (State::new(0.1, -0.4, 0.3, 0.0), 2.0);
        let exact = p.jacobian(&x, f);
        for c in [0, 1, 4] {
            let numeric = central_difference(&p, &x, f, c, 1e-6);
            assert!((exact.column(c) - numeric).amax() < 1e-7 * exact.column(c).amax().max(1.0), "column {c}");
        }
    }

    #[test]
    fn meaningless_parameters_are_refused_by_name() {
        CartPoleConfig::default().validate().unwrap();
        let params = |p: CartPoleParams| CartPoleConfig { params: p, ..Default::default() }.validate();
        let d = CartPoleParams::default();
        assert!(params(CartPoleParams { cart_mass: 0.0, ..d }).unwrap_err().contains("cart_mass"));
        assert!(params(CartPoleParams { half_length: f64::NAN, ..d }).unwrap_err().contains("half_length"));
        assert!(params(CartPoleParams { cart_friction: -1e-3, ..d }).unwrap_err().contains("cart_friction"));
        params(CartPoleParams { g: 0.0, cart_friction: 0.0, pole_friction: 0.0, ..d }).unwrap();
        let config = |c: CartPoleConfig| c.validate();
        let c = CartPoleConfig::default();
        assert!(config(CartPoleConfig { theta_max: 0.0, ..c }).unwrap_err().contains("theta_max"));
        assert!(config(CartPoleConfig { max_step: -0.01, ..c }).unwrap_err().contains("max_step"));
        // The failure bounds and the substep are > 0: 0 itself is refused, the least positive value not.
        let tiny = f64::MIN_POSITIVE;
        for (name, at) in [
            ("theta_max", CartPoleConfig { theta_max: 0.0, theta_spread: 0.0, ..c }),
            ("x_max", CartPoleConfig { x_max: 0.0, ..c }),
            ("max_step", CartPoleConfig { max_step: 0.0, ..c }),
        ] {
            assert!(config(at).unwrap_err().contains(&format!("{name} = 0 must be finite and > 0")), "{name}");
        }
        config(CartPoleConfig { theta_max: tiny, theta_spread: 0.0, x_max: tiny, max_step: tiny, ..c }).unwrap();
        config(CartPoleConfig { sensor_noise: 0.0, theta_spread: 0.0, ..c }).unwrap();
        assert!(config(CartPoleConfig { sensor_noise: -0.1, ..c }).unwrap_err().contains("sensor_noise"));
    }

    /// The failure box is open: a state on its bound is still inside.
    #[test]
    fn the_bounds_are_strict() {
        let mut c = CartPole::new(CartPoleConfig::default());
        let (theta_max, x_max) = (c.config.theta_max, c.config.x_max);
        for (state, outside) in [
            (State::new(theta_max, 0.0, 0.0, 0.0), false),
            (State::new(0.0, 0.0, -x_max, 0.0), false),
            (State::new(theta_max * (1.0 + 1e-12), 0.0, 0.0, 0.0), true),
            (State::new(0.0, 0.0, x_max + 1e-9, 0.0), true),
        ] {
            c.set_state(state);
            assert_eq!(c.outside(), outside, "{state:?}");
        }
    }

    #[test]
    fn trials_fail_and_restart_at_zero() {
        let mut c = CartPole::new(CartPoleConfig::default());
        let mut n = 0;
        while !c.failed() {
            assert_eq!(c.reward(), 0.0, "no failure, no penalty");
            c.step(10.0, 0.02).unwrap();
            n += 1;
            assert!(n < 1000);
        }
        assert_eq!(c.trial_steps(), n);
        assert_eq!(c.reward(), -1.0);
        c.step(10.0, 0.02).unwrap();
        assert_eq!((c.trial(), c.trial_steps(), *c.state()), (2, 0, State::zeros()));
    }

    #[test]
    fn noise_is_seeded_and_bounded() {
        let cfg = CartPoleConfig { sensor_noise: 0.1, actuator_noise: 0.1, seed: 4, ..Default::default() };
        let (mut a, mut b) = (CartPole::new(cfg), CartPole::new(cfg));
        for _ in 0..20 {
            a.step(10.0, 0.02).unwrap();
            b.step(10.0, 0.02).unwrap();
            let (oa, ob) = (a.observe(), b.observe());
            assert_eq!(oa, ob);
            for i in 0..4 {
                assert!((oa[i] - a.state()[i]).abs() <= 0.1 * a.state()[i].abs() + 1e-15);
            }
        }
        let mut noisy = CartPole::new(cfg);
        let mut q = CartPole::new(CartPoleConfig { seed: 4, ..Default::default() });
        for _ in 0..5 {
            noisy.step(10.0, 0.02).unwrap();
            q.step(10.0, 0.02).unwrap();
        }
        assert!(!q.failed() && q.state() != noisy.state(), "actuator noise changes the trajectory");
    }
}
