"""An inverted pendulum on a motor, written with PythonFMU (not one of the project's Rust models):
two states (angle from upright, angular velocity), a continuous torque, a failure output when the
angle leaves +-theta_max (30 deg by default). Bang-bang torque of its limit cannot hold it still:
it chatters, and held to a narrow theta_max with a strong torque the chatter leaves the range."""

import math

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class Pendulum(Fmi2Slave):
    author = "pendubot-adhdp tests"
    description = "Inverted pendulum with a continuous torque, two states"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.theta0 = 0.05  # rad
        self.theta = self.theta0
        self.omega = 0.0
        self.torque = 0.0
        self.failed = False
        self.theta_max = math.radians(30)
        self.register_variable(Real("theta", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))
        self.register_variable(Real("omega", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))
        self.register_variable(Real("torque", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
        self.register_variable(Boolean("failed", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))
        self.register_variable(Real("theta0", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("theta_max", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))

    def exit_initialization_mode(self):
        self.theta, self.omega, self.failed = self.theta0, 0.0, False

    def do_step(self, current_time, step_size):
        # theta'' = (g / l) sin(theta) + torque / (m l^2), m = 1 kg, l = 0.5 m; 10 Euler substeps.
        h = step_size / 10
        for _ in range(10):
            alpha = 19.62 * math.sin(self.theta) + 4.0 * self.torque
            self.theta, self.omega = self.theta + h * self.omega, self.omega + h * alpha
        self.failed = abs(self.theta) >= self.theta_max
        return True
