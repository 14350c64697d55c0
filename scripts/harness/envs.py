"""The plant FMUs as Gymnasium environments, through fmpy.

    import gymnasium as gym
    import harness.envs  # registers the ids below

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
returns the FMU to trial 1 of seed s through fmi2Reset. `close()` frees the instance.
"""

import ctypes
import itertools
import math
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np
from fmpy.fmi1 import FMICallException, printLogMessage
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.logging import addLoggerProxy

from .fmu import DIST, Fmu, set_value

STATUS = ("ok", "warning", "discard", "error", "fatal", "pending")
SEED_MAX = 2**31 - 1  # the FMUs' seed parameter is an FMI Integer
_INTEGERS = (int, np.int64, np.int32, np.intp)


# The FMUs log "%s" with the message as a variadic argument, which only fmpy's native logger proxy
# can format. That proxy forwards to one logger per process (each addLoggerProxy replaces it, for
# fmpy's default callbacks too), so the one logger here lives as long as the process and routes
# by the componentEnvironment each environment's instance was given: an environment's messages to
# its own list, every other instance's to fmpy's default printer, as without this module.
_MESSAGES = {}  # componentEnvironment -> the messages of that environment's instance
_KEYS = itertools.count(1)


def _route(env, name, status, category, message):
    messages = _MESSAGES.get(env or 0)
    if messages is None:
        printLogMessage(env, name, status, category, message)
    else:
        messages.append(f"[{STATUS[status] if 0 <= status < 6 else status}] {message.decode(errors='replace')}")


_LOGGER = fmi2CallbackLoggerTYPE(_route)


class PlantFmuError(RuntimeError):
    """A plant FMU refused a call; the message names the call and what the FMU logged."""


@dataclass(frozen=True)
class PlantSpec:
    """What an environment needs to know of a plant FMU."""

    fmu: str  # file name in dist/; its state outputs and actuator come from its model description
    magnitude: float  # the bang-bang amplitude, in the actuator's unit
    unit: str
    step_size: float  # s
    bounds: tuple  # per state output: the parameter bounding it in the failure box, or None
    parameters: dict = field(default_factory=dict)  # start values of the FMU's parameters


_PENDUBOT = ("Pendubot.fmu", 0.5, "N.m", 0.01, ("q1_max", None, "q2_max", None))
PENDUBOT = PlantSpec(*_PENDUBOT)
PENDUBOT_LAB = PlantSpec(*_PENDUBOT, {"theta2": 0.0106})
CARTPOLE = PlantSpec("CartPole.fmu", 10.0, "N", 0.02, ("theta_max", None, "x_max", None))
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
        self._component = None  # set once the instance exists; fmi2Reset reuses it
        self._initialized = False
        self._seed = None  # the FMU seed of the current stream; None until the first reset
        try:
            if not self.fmu.md.fmiVersion.startswith("2."):
                raise ValueError(
                    f"{self.fmu.path} is an FMI {self.fmu.md.fmiVersion} FMU; the environments load the FMI 2.0 "
                    f"ones ({spec.fmu}), which give the same runs as their FMI 3.0 twins"
                )
            settable = {v.name for v in self.fmu.md.modelVariables if v.causality == "parameter"} - {"seed"}
            unknown = [k for k in self.parameters if k not in settable]
            if unknown:
                raise ValueError(
                    f"{', '.join(unknown)}: not a parameter of {spec.fmu} here; its parameters are {sorted(settable)}"
                )
            self._setup_instance()
            # Initialized once here, so that parameters the FMU refuses fail at construction; the
            # first reset chooses the seed.
            self._initialize(0)
            self._seed = None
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

    def _setup_instance(self):
        self._messages = []
        self._log_key = next(_KEYS)
        _MESSAGES[self._log_key] = self._messages
        cb = fmi2CallbackFunctions()
        cb.logger = _LOGGER
        cb.allocateMemory, cb.freeMemory = defaultCallbacks.allocateMemory, defaultCallbacks.freeMemory
        cb.componentEnvironment = self._log_key
        addLoggerProxy(ctypes.byref(cb))  # formats the message, then calls _LOGGER
        self._callbacks = cb  # the instance keeps a pointer to it: alive as long as the instance
        md = self.fmu.md
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=self.fmu.dir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=f"{md.modelName}Env",
        )
        self._call("fmi2Instantiate", lambda: self.slave.instantiate(callbacks=cb, loggingOn=False))
        self._component = self.slave.component
        lib = ctypes.CDLL(self.slave.dll._name)
        self._c = ctypes.c_void_p(self._component)
        self._set_real, self._get_real, self._do_step = lib.fmi2SetReal, lib.fmi2GetReal, lib.fmi2DoStep
        self._get_int, self._set_bool = lib.fmi2GetInteger, lib.fmi2SetBoolean
        vr = self.fmu.vr
        spec = self.spec_plant
        outputs, actuator = self.fmu.plant_io()
        self._out_vrs = (ctypes.c_uint * 5)(*(vr(n) for n in outputs))
        self._tau_vr = (ctypes.c_uint * 1)(vr(actuator))
        self._restart_vr = (ctypes.c_uint * 1)(vr("restart"))
        self._steps_vr = (ctypes.c_uint * 1)(vr("trial_steps"))
        # Preallocated ctypes arguments: a step is three plain ctypes calls.
        self._out = (ctypes.c_double * 5)()
        self._states = np.frombuffer(self._out, count=4)  # a view of the four states in _out
        self._tau = (ctypes.c_double * 1)()
        self._int = (ctypes.c_int * 1)()
        self._true, self._false = (ctypes.c_int * 1)(1), (ctypes.c_int * 1)(0)
        self._h = ctypes.c_double(spec.step_size)
        self._time = ctypes.c_double(0.0)
        self._n1, self._n5, self._no_prior = ctypes.c_size_t(1), ctypes.c_size_t(5), ctypes.c_int(1)

    def _call(self, function, call):
        """Runs an fmpy call; an error status becomes a PlantFmuError with the FMU's messages."""
        self._messages.clear()
        try:
            return call()
        except FMICallException as e:
            raise self._error(function, e.status) from None
        except Exception as e:
            raise PlantFmuError(f"{self.spec_plant.fmu}: {function} failed: {e}; {self._logged()}") from None

    def _logged(self):
        return "the FMU logged: " + " | ".join(self._messages) if self._messages else "the FMU logged nothing"

    def _error(self, function, status):
        label = STATUS[status] if 0 <= status < 6 else "illegal status"
        return PlantFmuError(f"{self.spec_plant.fmu} refused {function} (status {status}, {label}); {self._logged()}")

    def _initialize(self, seed):
        s = self.slave
        if self._initialized:
            self._call("fmi2Reset", s.reset)
        self._call("fmi2SetupExperiment", lambda: s.setupExperiment(startTime=0.0))
        self._call("fmi2EnterInitializationMode", s.enterInitializationMode)
        for name, value in {**self.parameters, "seed": seed}.items():
            variable = self.fmu.vars[name]
            self._call(f"setting {name} = {value!r}", lambda v=variable, x=value: set_value(s, v, x))
        self._initialized = True  # from here on fmi2Reset applies, even if the exit fails
        self._call("fmi2ExitInitializationMode", s.exitInitializationMode)
        self._tau[0] = math.nan  # the actuator input is back at its start value: set it at the first step
        self._t = 0.0
        self._seed = seed

    def _raw(self, status, function):
        if status > 1:
            raise self._error(function, status)

    def _advance(self):
        self._time.value = self._t
        status = self._do_step(self._c, self._time, self._h, self._no_prior)
        if status > 1:
            raise self._error("fmi2DoStep", status)
        self._t += self._h.value
        status = self._get_real(self._c, self._out_vrs, self._n5, self._out)
        if status > 1:
            raise self._error("fmi2GetReal", status)

    def _plant_trial_steps(self):
        self._raw(self._get_int(self._c, self._steps_vr, self._n1, self._int), "fmi2GetInteger")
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
            self._raw(self._get_real(self._c, self._out_vrs, self._n5, self._out), "fmi2GetReal")
            self._trial = 1
        else:
            # The next trial of the seeded stream: one step with restart set draws its start, as the
            # step after a failure does.
            self._raw(self._set_bool(self._c, self._restart_vr, self._n1, self._true), "fmi2SetBoolean")
            try:
                self._advance()
            finally:
                self._set_bool(self._c, self._restart_vr, self._n1, self._false)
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
        self._messages.clear()
        if torque != self._tau[0]:  # an FMU input keeps its value: set it only when it changes
            self._tau[0] = torque
            status = self._set_real(self._c, self._tau_vr, self._n1, self._tau)
            if status > 1:
                self._tau[0] = math.nan  # unknown now: set it again at the next step
                raise self._error("fmi2SetReal", status)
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
        if self._component is not None:
            try:
                if self._initialized:
                    self.slave.terminate()
            except FMICallException:
                pass  # freeing is what matters; a refused terminate loses nothing here
            self.slave.freeInstance()
            self._component = None
            self._initialized = False
        _MESSAGES.pop(getattr(self, "_log_key", None), None)
        self.fmu.close()
        super().close()


ENV_IDS = {
    "pendubot_adhdp/Pendubot-v0": "pendubot",
    "pendubot_adhdp/PendubotLab-v0": "pendubot_lab",
    "pendubot_adhdp/CartPole-v0": "cartpole",
}


def register():
    """Registers the ids of ENV_IDS with Gymnasium (idempotent; importing this module does it)."""
    for env_id, plant in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="harness.envs:PlantEnv", kwargs={"plant": plant})


register()
