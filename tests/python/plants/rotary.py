"""A rotary inverted pendulum about upright, linearized, written with PythonFMU (not one of the
project's Rust models): four states (pendulum angle and speed, arm angle and speed), a continuous
motor torque, a failure output when the pendulum or the arm leaves its range. Its start is drawn
from `seed`: a master that re-initializes it for each trial passes a new seed each time."""

import random

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

# alpha'' = A_ALPHA alpha + B_ALPHA u, theta'' = A_THETA alpha + B_THETA u - DAMPING theta'
A_ALPHA, B_ALPHA, A_THETA, B_THETA, DAMPING = 60.0, -40.0, -8.0, 50.0, 0.5


class Rotary(Fmi2Slave):
    author = "pendubot-adhdp tests"
    description = "Linearized rotary inverted pendulum, four states, continuous torque"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.seed = 0
        self.alpha = self.dalpha = self.theta = self.dtheta = 0.0
        self.u = 0.0
        self.failed = False
        self.alpha_max, self.theta_max = 0.2, 1.0
        self.start_spread = 1.0  # scales the start's range
        c, v = Fmi2Causality, Fmi2Variability
        for name in ("alpha", "dalpha", "theta", "dtheta"):
            self.register_variable(Real(name, causality=c.output, variability=v.continuous))
        self.register_variable(Real("u", causality=c.input, variability=v.continuous))
        self.register_variable(Boolean("failed", causality=c.output, variability=v.discrete))
        self.register_variable(Integer("seed", causality=c.parameter, variability=v.fixed))
        self.register_variable(Real("alpha_max", causality=c.parameter, variability=v.fixed))
        self.register_variable(Real("theta_max", causality=c.parameter, variability=v.fixed))
        self.register_variable(Real("start_spread", causality=c.parameter, variability=v.fixed))

    def exit_initialization_mode(self):
        rng, k = random.Random(self.seed), self.start_spread
        self.alpha, self.dalpha = k * rng.uniform(-0.05, 0.05), k * rng.uniform(-0.1, 0.1)
        self.theta, self.dtheta = k * rng.uniform(-0.1, 0.1), 0.0
        self.failed = False

    def do_step(self, current_time, step_size):
        h = step_size / 10
        for _ in range(10):
            ddalpha = A_ALPHA * self.alpha + B_ALPHA * self.u
            ddtheta = A_THETA * self.alpha + B_THETA * self.u - DAMPING * self.dtheta
            self.alpha, self.dalpha = self.alpha + h * self.dalpha, self.dalpha + h * ddalpha
            self.theta, self.dtheta = self.theta + h * self.dtheta, self.dtheta + h * ddtheta
        self.failed = abs(self.alpha) >= self.alpha_max or abs(self.theta) >= self.theta_max
        return True
