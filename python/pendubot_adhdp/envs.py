"""Plant FMUs as Gymnasium environments, through fmpy: the shipped plants by name, and any
Co-Simulation FMU (FMI 2.0 or 3.0) by the plant interface file a controller is packaged from
(docs/own-plant.md). One class, `PlantEnv`, serves both.

    import gymnasium as gym
    import pendubot_adhdp  # registers the ids below

    env = gym.make("pendubot_adhdp/Pendubot-v0")
    obs, info = env.reset(seed=7)          # trial 1 of Pendubot.fmu with seed = 7
    obs, reward, terminated, truncated, info = env.step(1)   # 1 = max (+0.5 N.m), 0 = min

    env = PlantEnv("interfaces/cartpole.toml", "dist/CartPole.fmu")   # any FMU, by its interface file

Registered ids (`gym.make` keywords override a spec's: `parameters`, `success_steps`, `fmu_path`,
`actuation`): registry.ENV_IDS.

- observation: the file's states, the FMU's outputs of those names (Box, float64), bounded at
  twice their failure bound where they have one (for the shipped plants the FMU's parameter that
  bounds the box, so that a changed box moves the bound) and by the largest float elsewhere;
- action: the file's actuators, set on the FMU's inputs of those names: Discrete(2) for one
  bang-bang actuator (0 = min, 1 = max), MultiDiscrete for several, Box(-1, 1) when they are
  continuous (u applies min + (u + 1) (max - min) / 2); `actuation` overrides the file's kind;
- reward and termination from `failure.source`: the plant's reward output (terminated when
  negative), its Boolean failure output (reward -1 and terminated when true, else 0), or the box
  on the states with a `failure_bound` (the same, when |state| reaches its bound);
- a step is the file's `plant.sample_period`; `truncated` comes after `success_steps` steps.

Episodes: one FMU instance serves them all. Where the FMU restarts itself (a Boolean input
`restart`, as the shipped plants have), `reset()` starts its next trial through it and the starts
follow the FMU's own seeded stream exactly as under an fmpy master; elsewhere `reset()` resets the
instance (fmi2Reset, fmi3Reset) and initializes it again with the same parameters. `reset(seed=s)`
returns the FMU to trial 1 of seed s where it has a `seed` parameter; an FMU without one replays
the same episode. `close()` frees the instance. The FMI 2.0 and FMI 3.0 FMUs give the same episodes.
"""

import ctypes
import math
from dataclasses import dataclass, field
from pathlib import Path

import gymnasium as gym
import numpy as np

from .handle import SEED_MAX, Fmu, FmuError, Instance
from .interface_file import failure_signal, read_interface
from .paths import DIST, INTERFACES
from .registry import ENV_IDS  # noqa: F401 (the ids of these environments)

ACTUATIONS = ("bang_bang", "continuous")
_INTEGERS = (int, np.int64, np.int32, np.intp)
_REAL = ("Real", "Float64")

PlantFmuError = FmuError  # a plant FMU refused a call; the message names the call and what the FMU logged


@dataclass(frozen=True)
class ShippedPlant:
    """A plant FMU this project ships, by name: its FMU and interface file, the FMU parameters that
    bound its failure box (by state name), and parameter start values that make a variant."""

    fmu: str  # file name in dist/
    interface: str  # file name in interfaces/
    bounds: dict  # state name -> the FMU parameter bounding it in the failure box
    parameters: dict = field(default_factory=dict)


_PENDUBOT = ("Pendubot.fmu", "pendubot.toml", {"q1": "q1_max", "q2": "q2_max"})
SHIPPED = {
    "pendubot": ShippedPlant(*_PENDUBOT),
    "pendubot_lab": ShippedPlant(*_PENDUBOT, {"theta2": 0.0106}),
    "cartpole": ShippedPlant("CartPole.fmu", "cartpole.toml", {"theta": "theta_max", "x": "x_max"}),
}


class PlantEnv(gym.Env):
    """A plant FMU as a Gymnasium environment (module docstring).

    `plant`: a shipped plant's name (SHIPPED: its FMU in dist/ unless `fmu_path` names another
    build) or the path of an interface file (`fmu_path` then names the plant FMU); `parameters`:
    start values of the FMU's parameters by name (`seed` is set by `reset`); `success_steps`: steps
    after which an episode is truncated; `actuation`: None (the file's kinds), "bang_bang" or
    "continuous"."""

    metadata = {"render_modes": []}

    def __init__(
        self, plant="pendubot", fmu_path=None, *, parameters=None, success_steps=6000, actuation=None, render_mode=None
    ):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        if actuation not in (None, *ACTUATIONS):
            raise ValueError(f"actuation {actuation!r}: choose one of {', '.join(ACTUATIONS)} or None")
        if not (isinstance(success_steps, int) and success_steps >= 1):
            raise ValueError(f"success_steps = {success_steps!r} must be an integer >= 1")
        self.shipped = SHIPPED.get(plant) if isinstance(plant, str) else None
        if self.shipped is not None:
            interface, fmu_path = INTERFACES / self.shipped.interface, fmu_path or DIST / self.shipped.fmu
        elif not Path(plant).is_file():
            raise ValueError(f"plant {plant!r}: name a shipped plant ({', '.join(SHIPPED)}) or an interface file")
        elif fmu_path is None:
            raise ValueError(f"fmu_path: name the plant FMU that {plant} describes")
        else:
            interface = Path(plant)
        self.interface = read_interface(interface)
        self.success_steps = success_steps
        self.parameters = {**(self.shipped.parameters if self.shipped else {}), **(parameters or {})}
        self.fmu = Fmu(fmu_path)
        self.instance = None
        try:
            self._bind(actuation)
            self.instance = Instance(self.fmu, f"{self.fmu.md.modelName}Env", self._start(0), capture_log=True)
            self._setup_calls()
        except BaseException:
            self.close()
            raise
        bounds = self._bounds()
        self.observation_space = gym.spaces.Box(-bounds, bounds, dtype=np.float64)
        self._seed, self._steps, self._trial, self._ended = None, 0, 0, True

    # -- the interface against the FMU -----------------------------------------------------------

    def _variable(self, name, causalities, types, what):
        v = self.fmu.vars.get(name)
        if v is None or v.causality not in causalities or v.type not in types:
            found = "none" if v is None else f"a {v.causality} {v.type}"
            raise ValueError(
                f"{what} '{name}': {self.fmu.path} needs a {'/'.join(causalities)} {'/'.join(types)} of that name "
                f"(it has {found})"
            )
        return v

    def _bind(self, actuation):
        states = self.interface["states"]
        self.state_names = [s["name"] for s in states]
        for name in self.state_names:
            self._variable(name, ("output",), _REAL, "state")
        actuators = self.interface["actuators"]
        self.actuator_names = [a["name"] for a in actuators]
        for name in self.actuator_names:
            self._variable(name, ("input",), _REAL, "actuator")
        self.units = [a["unit"] for a in actuators]
        self.low = np.array([float(a["min"]) for a in actuators])
        self.high = np.array([float(a["max"]) for a in actuators])
        kinds = {actuation} if actuation else {a["kind"] for a in actuators}
        if len(kinds) != 1 or not kinds <= set(ACTUATIONS):
            raise ValueError(f"actuator kinds {sorted(kinds)}: all bang_bang or all continuous")
        self.continuous = kinds == {"continuous"}
        m = len(actuators)
        if self.continuous:
            # Normalized, as Gymnasium's checker asks: u in [-1, 1] applies min + (u + 1) (max - min) / 2.
            self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(m,), dtype=np.float64)
        else:
            self.action_space = gym.spaces.Discrete(2) if m == 1 else gym.spaces.MultiDiscrete([2] * m)
        self.source, self.failure_input = failure_signal(self.interface)
        if self.source == "reward":
            self._variable(self.failure_input, ("output",), _REAL, "failure.input")
        elif self.source == "failure":
            self._variable(self.failure_input, ("output",), ("Boolean",), "failure.input")
        self._box = [s.get("failure_bound") for s in states]
        self.step_size = float(self.interface["plant"]["sample_period"])
        self.restarts_itself = "restart" in self.fmu.vars and self.fmu.vars["restart"].causality == "input"
        self.has_seed = "seed" in self.fmu.vars and self.fmu.vars["seed"].causality == "parameter"
        # The plant's own count of a trial's steps, where it keeps one: checked against the episode's.
        counted = self.fmu.vars.get("trial_steps")
        self.counts_steps = self.restarts_itself and counted is not None and counted.causality == "output"
        settable = {v.name for v in self.fmu.md.modelVariables if v.causality == "parameter"}
        settable -= {"seed"} if self.has_seed else set()
        unknown = [k for k in self.parameters if k not in settable]
        if unknown:
            raise ValueError(
                f"{', '.join(unknown)}: not a parameter of {Path(self.fmu.path).name} here; "
                f"its parameters are {sorted(settable)}"
            )

    def _bounds(self):
        """Twice the failure box for the bounded states (a trial ends on the step that leaves the box,
        as Gymnasium's CartPole bounds its positions), the largest float for the others."""
        big = np.finfo(np.float64).max
        by_parameter = self.shipped.bounds if self.shipped else {}
        bounds = []
        for s in self.interface["states"]:
            p = by_parameter.get(s["name"])
            bound = float(self.parameters.get(p, self.fmu.vars[p].start)) if p else s.get("failure_bound")
            bounds.append(big if bound is None else 2.0 * float(bound))
        return np.array(bounds)

    def _start(self, seed):
        start = dict(self.parameters)
        if self.has_seed:
            start["seed"] = seed
        if "reset_on_failure" in self.fmu.vars:
            start["reset_on_failure"] = False  # the environment starts each trial itself, at reset()
        return start

    # -- the FMU instance ------------------------------------------------------------------------

    def _setup_calls(self):
        """The per-step calls, with preallocated ctypes arguments: a step is at most three plain
        ctypes calls (set the actuators where they changed, step, get the states and the reward)."""
        inst = self.instance
        self._get_real, self._set_real, self._get_int, self._do_step = inst.calls()
        self._c = ctypes.c_void_p(inst.component)
        vr = self.fmu.vr
        n, m = len(self.state_names), len(self.actuator_names)
        outputs = [*self.state_names, *([self.failure_input] if self.source == "reward" else [])]
        self._out_vrs = (ctypes.c_uint * len(outputs))(*(vr(name) for name in outputs))
        self._n_out = ctypes.c_size_t(len(outputs))
        self._out = (ctypes.c_double * len(outputs))()
        self._states = np.frombuffer(self._out, count=n)  # a view of the states in _out
        self._act_vrs = (ctypes.c_uint * m)(*(vr(name) for name in self.actuator_names))
        self._n_act = ctypes.c_size_t(m)
        self._act = (ctypes.c_double * m)()
        self._act_view = np.frombuffer(self._act, count=m)
        # The ctypes array of the values last set on the actuators (None: not known, set them at
        # the next step): the inputs keep their values, so a step sets them only when they change.
        self._held = None
        # One bang-bang actuator: the two values of Discrete(2) as ready arguments, looked up
        # without a space check.
        one = not self.continuous and m == 1
        self._choice = {k: (ctypes.c_double * 1)(v[0]) for k, v in ((0, self.low), (1, self.high))} if one else {}
        self._reward_at = n if self.source == "reward" else None
        self._check_finite = self.shipped is None
        self._steps_vr = (ctypes.c_uint * 1)(vr("trial_steps")) if self.counts_steps else None
        self._int = (ctypes.c_int * 1)()
        self._h = ctypes.c_double(self.step_size)
        self._time = ctypes.c_double(0.0)
        self._n1, self._no_prior = ctypes.c_size_t(1), ctypes.c_int(1)
        self._t = 0.0

    @property
    def _component(self):
        """The FMU instance's address; None once closed."""
        return None if self.instance is None else self.instance.component

    def _raw(self, status, function):
        if status > 1:
            raise self.instance.error(function, status)

    def _read(self):
        self._raw(self._get_real(self._c, self._out_vrs, self._n_out, self._out), "GetReal")

    def _advance(self):
        self._time.value = self._t
        self._raw(self._do_step(self._c, self._time, self._h, self._no_prior), "DoStep")
        self._t += self._h.value
        # _read, written out: one call fewer on the per-step path.
        self._raw(self._get_real(self._c, self._out_vrs, self._n_out, self._out), "GetReal")

    def _plant_trial_steps(self):
        self._raw(self._get_int(self._c, self._steps_vr, self._n1, self._int), "GetInteger")
        return self._int[0]

    # -- Gymnasium -------------------------------------------------------------------------------

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options:
            raise ValueError(f"options {options!r}: this environment takes none")
        inst = self.instance
        inst.messages.clear()
        explicit = seed is not None
        if explicit or self._seed is None or not self.restarts_itself:
            if seed is None:  # Gymnasium's convention: an unseeded first reset draws from entropy
                seed = self._seed if self._seed is not None else int(self.np_random.integers(0, SEED_MAX + 1))
            if not (isinstance(seed, int | np.integer) and 0 <= seed <= SEED_MAX):
                raise ValueError(f"seed = {seed!r}: the FMU takes seeds 0 .. {SEED_MAX}")
            # A seed given, or the first reset, starts trial 1 of that seed's stream; otherwise
            # (an FMU that does not restart itself) the next episode replays the same start.
            first = self._seed is None or explicit
            inst.initialize(self._start(int(seed)))
            self._held = None  # the actuator inputs are back at their start values
            self._t = 0.0
            self._read()
            self._seed = int(seed)
            self._trial = 1 if first else self._trial + 1
        else:
            # The FMU's next trial: one step with restart set draws its start, as the step after a
            # failure does.
            inst.call("SetBoolean", lambda: inst.set("restart", True))
            try:
                self._advance()
            finally:
                inst.call("SetBoolean", lambda: inst.set("restart", False))
            self._trial += 1
        self._steps, self._ended = 0, False
        return self._states.copy(), {"trial": self._trial, "seed": self._seed}

    def _values(self, action):
        """The actuators' values for an action, in their units."""
        if self.continuous:
            u = np.asarray(action, dtype=np.float64)
            if not self.action_space.contains(u):
                raise ValueError(f"action {action!r} is not in {self.action_space}")
            return self.low + (np.clip(u.reshape(-1), -1.0, 1.0) + 1.0) * (self.high - self.low) / 2.0
        if not self.action_space.contains(action):
            if len(self.low) == 1:
                lo, hi, unit = self.low[0], self.high[0], self.units[0]
                raise ValueError(f"action {action!r} is not in Discrete(2): 0 = {lo:g} {unit}, 1 = {hi:+g} {unit}")
            raise ValueError(f"action {action!r} is not in {self.action_space}")
        return np.where(np.asarray(action).reshape(-1) == 1, self.high, self.low)

    def _failed(self):
        """(reward, terminated) of a failure output or the box."""
        if self.source == "failure":
            failed = bool(self.instance.get(self.failure_input))
        else:
            failed = any(b is not None and abs(v) >= b for v, b in zip(self._states, self._box, strict=True))
        return (-1.0 if failed else 0.0), failed

    def step(self, action):
        if self._ended:
            raise RuntimeError("step() after the episode ended: call reset() first")
        # A plain or NumPy integer of Discrete(2) takes the fast path; anything else goes through
        # the space's check.
        values = self._choice.get(action) if type(action) in _INTEGERS else None
        if values is None:
            u = self._values(action)
            if self._held is not self._act or not np.array_equal(u, self._act_view):
                self._act_view[:] = u
                self._held = None
            values = self._act
        self.instance.messages.clear()
        if values is not self._held:
            status = self._set_real(self._c, self._act_vrs, self._n_act, values)
            if status > 1:
                self._held = None  # unknown now: set them again at the next step
                raise self.instance.error("SetReal", status)
            self._held = values
        self._advance()
        self._steps += 1
        # The shipped plants refuse a step to a non-finite state themselves; of other FMUs one sum finds
        # a non-finite output (inf - inf is NaN too), and the exact check runs only when it fires.
        if self._check_finite and not math.isfinite(sum(self._out)) and not np.all(np.isfinite(self._out)):
            raise FmuError(f"the FMU's outputs are not finite after step {self._steps}: {list(self._out)}")
        if self._reward_at is not None:
            reward = self._out[self._reward_at]
            terminated = reward < 0.0
        else:
            reward, terminated = self._failed()
        truncated = not terminated and self._steps >= self.success_steps
        if terminated and self.counts_steps:
            plant_steps = self._plant_trial_steps()
            if plant_steps != self._steps:
                raise PlantFmuError(
                    f"the plant reports a trial of {plant_steps} steps, the environment counted {self._steps}"
                )
        self._ended = terminated or truncated
        return self._states.copy(), reward, terminated, truncated, {"trial": self._trial, "trial_steps": self._steps}

    def close(self):
        if getattr(self, "instance", None) is not None:
            self.instance.close()
            self.instance = None
        if getattr(self, "fmu", None) is not None:
            self.fmu.close()
        super().close()
