"""Three inverted pendulums side by side, coupled by springs, written with PythonFMU (not one of
the project's Rust models): six states (each angle and its speed), two motors (on the outer two;
the middle one is held only through the springs), a failure output when any angle leaves its
range. Its start is drawn from `seed`."""

import random

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

# theta_i'' = GRAVITY theta_i + SPRING (theta_{i-1} - 2 theta_i + theta_{i+1}) + GAIN u_i
GRAVITY, SPRING, GAIN = 15.0, 10.0, 5.0


class Chain(Fmi2Slave):
    author = "pendubot-adhdp tests"
    description = "Three inverted pendulums coupled by springs, six states, two motors"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.seed = 0
        self.theta = [0.0, 0.0, 0.0]
        self.omega = [0.0, 0.0, 0.0]
        self.u1 = self.u2 = 0.0
        self.failed = False
        self.theta_max = 0.4
        c, v = Fmi2Causality, Fmi2Variability
        for i in range(3):
            self.register_variable(
                Real(f"th{i + 1}", causality=c.output, variability=v.continuous, getter=self._get(self.theta, i))
            )
            self.register_variable(
                Real(f"w{i + 1}", causality=c.output, variability=v.continuous, getter=self._get(self.omega, i))
            )
        self.register_variable(Real("u1", causality=c.input, variability=v.continuous))
        self.register_variable(Real("u2", causality=c.input, variability=v.continuous))
        self.register_variable(Boolean("failed", causality=c.output, variability=v.discrete))
        self.register_variable(Integer("seed", causality=c.parameter, variability=v.fixed))
        self.register_variable(Real("theta_max", causality=c.parameter, variability=v.fixed))

    @staticmethod
    def _get(values, i):
        return lambda: values[i]

    def exit_initialization_mode(self):
        rng = random.Random(self.seed)
        self.theta[:] = [rng.uniform(-0.05, 0.05) for _ in range(3)]
        self.omega[:] = [0.0, 0.0, 0.0]
        self.failed = False

    def do_step(self, current_time, step_size):
        h = step_size / 10
        th, w = self.theta, self.omega
        for _ in range(10):
            pushes = (GAIN * self.u1, 0.0, GAIN * self.u2)
            acc = [
                GRAVITY * th[i]
                + SPRING * ((th[i - 1] if i > 0 else th[i]) - 2 * th[i] + (th[i + 1] if i < 2 else th[i]))
                + pushes[i]
                for i in range(3)
            ]
            for i in range(3):
                th[i], w[i] = th[i] + h * w[i], w[i] + h * acc[i]
        self.failed = any(abs(t) >= self.theta_max for t in th)
        return True
