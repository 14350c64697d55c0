"""The plant FMUs as Gymnasium environments, through fmpy.

    import gymnasium as gym
    import pendubot_adhdp  # registers the ids below

    env = gym.make("pendubot_adhdp/Pendubot-v0")
    obs, info = env.reset(seed=7)          # trial 1 of Pendubot.fmu with seed = 7
    obs, reward, terminated, truncated, info = env.step(1)   # 1 = +tau_max, 0 = -tau_max

Registered ids (`gym.make` keywords override a spec's: `parameters`, `success_steps`, `fmu_path`):

    pendubot_adhdp/Pendubot-v0     the printed pendubot (theta2 = 0.0306), +-0.5 N.m, 10 ms
    pendubot_adhdp/PendubotLab-v0  the lab pendubot (theta2 = 0.0106), otherwise the same
    pendubot_adhdp/CartPole-v0     Si & Wang's cart-pole, +-10 N, 20 ms

An episode is one trial of the plant FMU. The observation is the plant's four state outputs
(Box(4), float64, rad and rad/s or m and m/s); the action is Discrete(2); the reward is eq. 22
(0 inside the failure box, -1 on the step that leaves it), `terminated` is that failure and
`truncated` comes at `success_steps` steps (6000: the benchmark's success). One FMU instance
serves every episode: `reset()` starts the plant's next trial through its `restart` input, so
the starts follow the FMU's seeded stream exactly as under an fmpy master, and `reset(seed=s)`
returns the FMU to trial 1 of seed s through fmi2Reset (fmi3Reset). `close()` frees the
instance. The FMI 2.0 and FMI 3.0 FMUs (`fmu_path` to a `-fmi3.fmu`) give the same episodes.
"""

import ctypes
import functools
import math
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

from .handle import SEED_MAX, Fmu, FmuError, Instance
from .interface_env import read_interface
from .paths import DIST, INTERFACES
from .registry import PLANT_ENV_IDS as ENV_IDS  # noqa: F401 (the ids of these environments)

_INTEGERS = (int, np.int64, np.int32, np.intp)

PlantFmuError = FmuError  # a plant FMU refused a call; the message names the call and what the FMU logged


@functools.cache
def _actuation(interface):
    """(bang-bang amplitude, its unit, step in s) of a shipped plant, from its interface file."""
    spec = read_interface(INTERFACES / interface)
    (actuator,) = spec["actuators"]
    if actuator["min"] != -actuator["max"]:
        raise ValueError(f"{interface}: the environment's bang-bang action takes limits -max … max")
    return float(actuator["max"]), actuator["unit"], float(spec["plant"]["sample_period"])


@dataclass(frozen=True)
class PlantSpec:
    """What an environment needs to know of a plant FMU; its actuator's amplitude and unit and its
    step are its interface file's."""

    fmu: str  # file name in dist/; its state outputs and actuator come from its model description
    interface: str  # file name in interfaces/
    bounds: tuple  # per state output: the parameter bounding it in the failure box, or None
    parameters: dict = field(default_factory=dict)  # start values of the FMU's parameters

    @property
    def magnitude(self):
        """The bang-bang amplitude, in the actuator's unit."""
        return _actuation(self.interface)[0]

    @property
    def unit(self):
        return _actuation(self.interface)[1]

    @property
    def step_size(self):
        """s"""
        return _actuation(self.interface)[2]


_PENDUBOT = ("Pendubot.fmu", "pendubot.toml", ("q1_max", None, "q2_max", None))
PENDUBOT = PlantSpec(*_PENDUBOT)
PENDUBOT_LAB = PlantSpec(*_PENDUBOT, {"theta2": 0.0106})
CARTPOLE = PlantSpec("CartPole.fmu", "cartpole.toml", ("theta_max", None, "x_max", None))
SPECS = {"pendubot": PENDUBOT, "pendubot_lab": PENDUBOT_LAB, "cartpole": CARTPOLE}


class PlantEnv(gym.Env):
    """One plant FMU as a Gymnasium environment (module docstring).

    `plant` names a spec of SPECS; `parameters` overrides its parameter start values (any
    parameter of the FMU by name, say {"theta2": 0.0106, "q_spread": 0.01}; `seed` is set by
    `reset`); `fmu_path` defaults to dist/ of this checkout; `success_steps` truncates an episode."""

    metadata = {"render_modes": []}

    def __init__(self, plant="pendubot", parameters=None, success_steps=6000, fmu_path=None, render_mode=None):
        if plant not in SPECS:
            raise ValueError(f"plant {plant!r}: choose one of {', '.join(SPECS)}")
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        if not (isinstance(success_steps, int) and success_steps >= 1):
            raise ValueError(f"success_steps = {success_steps!r} must be an integer >= 1")
        self.spec_plant = spec = SPECS[plant]
        self.success_steps = success_steps
        self.parameters = {**spec.parameters, **(parameters or {})}
        self.fmu = Fmu(fmu_path or DIST / spec.fmu)
        self.instance = None
        self._seed = None  # the FMU seed of the current stream; None until the first reset
        try:
            settable = {v.name for v in self.fmu.md.modelVariables if v.causality == "parameter"} - {"seed"}
            unknown = [k for k in self.parameters if k not in settable]
            if unknown:
                raise ValueError(
                    f"{', '.join(unknown)}: not a parameter of {spec.fmu} here; its parameters are {sorted(settable)}"
                )
            # Initialized once here, so that parameters the FMU refuses fail at construction; the
            # first reset chooses the seed.
            name = f"{self.fmu.md.modelName}Env"
            self.instance = Instance(self.fmu, name, {**self.parameters, "seed": 0}, capture_log=True)
            self._setup_calls()
        except BaseException:
            self.close()
            raise
        m = spec.magnitude
        self.torques = (-m, m)
        self._torque_of = {0: -m, 1: m}
        self.action_space = gym.spaces.Discrete(2)
        bounds = self._bounds()
        self.observation_space = gym.spaces.Box(-bounds, bounds, dtype=np.float64)
        self._steps = 0  # steps of the current trial
        self._trial = 0
        self._ended = True  # no trial is under way until the first reset

    def _bounds(self):
        """Twice the failure box for the bounded outputs (a trial ends on the step that leaves the box,
        as Gymnasium's CartPole bounds its positions), the largest float for the speeds."""
        big = np.finfo(np.float64).max
        return np.array(
            [
                big if p is None else 2 * float(self.parameters.get(p, self.fmu.vars[p].start))
                for p in self.spec_plant.bounds
            ]
        )

    # -- the FMU instance ------------------------------------------------------------------------

    def _setup_calls(self):
        """The per-step calls, with preallocated ctypes arguments: a step is three plain ctypes calls."""
        inst = self.instance
        self._get_real, self._set_real, self._get_int, self._do_step = inst.calls()
        self._c = ctypes.c_void_p(inst.component)
        vr = self.fmu.vr
        outputs, actuator = self.fmu.plant_io()
        self._out_vrs = (ctypes.c_uint * 5)(*(vr(n) for n in outputs))
        self._tau_vr = (ctypes.c_uint * 1)(vr(actuator))
        self._steps_vr = (ctypes.c_uint * 1)(vr("trial_steps"))
        self._out = (ctypes.c_double * 5)()
        self._states = np.frombuffer(self._out, count=4)  # a view of the four states in _out
        self._tau = (ctypes.c_double * 1)()
        self._tau[0] = math.nan  # the actuator input is at its start value: set it at the first step
        self._int = (ctypes.c_int * 1)()
        self._h = ctypes.c_double(self.spec_plant.step_size)
        self._time = ctypes.c_double(0.0)
        self._n1, self._n5, self._no_prior = ctypes.c_size_t(1), ctypes.c_size_t(5), ctypes.c_int(1)
        self._t = 0.0

    @property
    def _component(self):
        """The FMU instance's address; None once closed."""
        return None if self.instance is None else self.instance.component

    def _initialize(self, seed):
        self.instance.initialize({**self.parameters, "seed": seed})
        self._tau[0] = math.nan  # the actuator input is back at its start value: set it at the first step
        self._t = 0.0
        self._seed = seed

    def _raw(self, status, function):
        if status > 1:
            raise self.instance.error(function, status)

    def _advance(self):
        self._time.value = self._t
        self._raw(self._do_step(self._c, self._time, self._h, self._no_prior), "DoStep")
        self._t += self._h.value
        self._raw(self._get_real(self._c, self._out_vrs, self._n5, self._out), "GetReal")

    def _plant_trial_steps(self):
        self._raw(self._get_int(self._c, self._steps_vr, self._n1, self._int), "GetInteger")
        return self._int[0]

    # -- Gymnasium -------------------------------------------------------------------------------

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options:
            raise ValueError(f"options {options!r}: this environment takes none")
        if seed is not None or self._seed is None:
            if seed is None:  # Gymnasium's convention: an unseeded first reset draws from entropy
                seed = int(self.np_random.integers(0, SEED_MAX + 1))
            if not (isinstance(seed, int | np.integer) and 0 <= seed <= SEED_MAX):
                raise ValueError(f"seed = {seed!r}: the plant FMU takes seeds 0 .. {SEED_MAX}")
            self._initialize(int(seed))
            self._raw(self._get_real(self._c, self._out_vrs, self._n5, self._out), "GetReal")
            self._trial = 1
        else:
            # The next trial of the seeded stream: one step with restart set draws its start, as the
            # step after a failure does.
            inst = self.instance
            inst.call("SetBoolean", lambda: inst.set("restart", True))
            try:
                self._advance()
            finally:
                inst.call("SetBoolean", lambda: inst.set("restart", False))
            self._trial += 1
        self._steps, self._ended = 0, False
        return self._observation(), {"trial": self._trial, "seed": self._seed}

    def _observation(self):
        return self._states.copy()

    def step(self, action):
        if self._ended:
            raise RuntimeError("step() after the episode ended: call reset() first")
        # A plain or NumPy integer takes the fast path; anything else goes through the space's check.
        torque = self._torque_of.get(action) if type(action) in _INTEGERS else None
        if torque is None:
            if not self.action_space.contains(action):
                t0, t1 = self.torques
                unit = self.spec_plant.unit
                raise ValueError(f"action {action!r} is not in Discrete(2): 0 = {t0:g} {unit}, 1 = +{t1:g} {unit}")
            torque = self.torques[int(action)]
        self.instance.messages.clear()
        if torque != self._tau[0]:  # an FMU input keeps its value: set it only when it changes
            self._tau[0] = torque
            status = self._set_real(self._c, self._tau_vr, self._n1, self._tau)
            if status > 1:
                self._tau[0] = math.nan  # unknown now: set it again at the next step
                raise self.instance.error("SetReal", status)
        self._advance()
        self._steps += 1
        reward = self._out[4]
        terminated = reward < 0.0
        truncated = not terminated and self._steps >= self.success_steps
        if terminated:
            plant_steps = self._plant_trial_steps()
            if plant_steps != self._steps:
                raise PlantFmuError(
                    f"the plant reports a trial of {plant_steps} steps, the environment counted {self._steps}"
                )
        self._ended = terminated or truncated
        return self._observation(), reward, terminated, truncated, {"trial": self._trial, "trial_steps": self._steps}

    def close(self):
        if self.instance is not None:
            self.instance.close()
            self.instance = None
        self.fmu.close()
        super().close()
