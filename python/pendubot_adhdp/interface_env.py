"""A Gymnasium environment for any Co-Simulation FMU (FMI 2.0 or 3.0), described by a plant
interface file (docs/own-plant.md), the same file a controller is packaged from:

    from pendubot_adhdp.interface_env import InterfaceEnv

    env = InterfaceEnv("interfaces/cartpole.toml", "dist/CartPole.fmu")
    obs, info = env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(1)

- observation: the file's states, read from the FMU's outputs of those names (Box, float64),
  bounded at twice their `failure_bound` where they have one;
- action: the file's actuators, set on the FMU's inputs of those names: Discrete(2) for one
  bang-bang actuator (0 = min, 1 = max), MultiDiscrete for several, Box(-1, 1) when they are
  continuous (u applies min + (u + 1) (max - min) / 2: the learners' action tau_max u for
  symmetric limits); `actuation` overrides the file's kind, so the shipped plants take Box
  actions too;
- reward and termination from `failure.source`: the plant's reward output (0, or -1 on the step
  that fails: terminated when negative), its Boolean failure output (reward -1 and terminated when
  true, else 0), or the box on the states with a `failure_bound` (the same, when |state| reaches
  its bound);
- one step is one `plant.sample_period`; `truncated` comes after `success_steps` steps.

Episodes: one FMU instance serves them all. Where the FMU restarts itself (a Boolean input
`restart`, as the project's plants have), `reset()` starts its next trial through it and the starts
follow the FMU's own seeded stream; elsewhere `reset()` resets the instance (fmi2Reset, fmi3Reset)
and initializes it again with the same parameters. `reset(seed=s)` sets the FMU's `seed`
parameter to s where it has one (and resets); an FMU without one replays the same episode."""

import json
import subprocess

import gymnasium as gym
import numpy as np

from .handle import SEED_MAX, Fmu, FmuError, Instance
from .paths import RUNNER
from .registry import INTERFACE_ENV_IDS as ENV_IDS  # noqa: F401 (the ids of these environments)

ACTUATIONS = ("bang_bang", "continuous")


def read_interface(path):
    """The interface file as a dict, read and checked by the project's one reader
    (crates/plant-interface, through `adhdp-run interface`): every field with its value, defaults
    filled in; a file it refuses raises ValueError with its message, which names the field."""
    if not RUNNER.is_file():
        raise FileNotFoundError(f"no native runner at {RUNNER} to read {path}: build the project (scripts/build)")
    done = subprocess.run([str(RUNNER), "interface", str(path)], capture_output=True, text=True)
    if done.returncode != 0:
        raise ValueError(done.stderr.strip().removeprefix("adhdp-run: "))
    return json.loads(done.stdout)


def failure_signal(interface):
    """(failure.source, the plant's output it reads, or None for the box) of an interface."""
    failure = interface["failure"]
    return failure["source"], failure.get("input")


class InterfaceEnv(gym.Env):
    """A plant FMU as an environment, by its interface file (module docstring).

    `interface`: path of the interface file; `fmu_path`: the plant FMU; `parameters`: start values
    of the FMU's parameters by name; `success_steps`: steps after which an episode is truncated;
    `actuation`: None (the file's kinds), "bang_bang" or "continuous"."""

    metadata = {"render_modes": []}

    def __init__(self, interface, fmu_path, parameters=None, success_steps=6000, actuation=None, render_mode=None):
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment does not render")
        if actuation not in (None, *ACTUATIONS):
            raise ValueError(f"actuation {actuation!r}: choose one of {', '.join(ACTUATIONS)} or None")
        if not (isinstance(success_steps, int) and success_steps >= 1):
            raise ValueError(f"success_steps = {success_steps!r} must be an integer >= 1")
        self.interface = read_interface(interface)
        self.success_steps = success_steps
        self.parameters = dict(parameters or {})
        self.fmu = Fmu(fmu_path)
        self.instance = None
        try:
            self._bind(actuation)
            self.instance = Instance(self.fmu, f"{self.fmu.md.modelName}Env", self._start(0), capture_log=True)
        except BaseException:
            self.close()
            raise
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
        real = ("Real", "Float64")
        states = self.interface["states"]
        self.state_names = [s["name"] for s in states]
        for s in states:
            self._variable(s["name"], ("output",), real, "state")
        self.bounds = [s.get("failure_bound") for s in states]
        actuators = self.interface["actuators"]
        for a in actuators:
            self._variable(a["name"], ("input",), real, "actuator")
        self.actuator_names = [a["name"] for a in actuators]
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
        big = np.finfo(np.float64).max
        limit = np.array([big if b is None else 2.0 * float(b) for b in self.bounds])
        self.observation_space = gym.spaces.Box(-limit, limit, dtype=np.float64)
        self.source, self.failure_input = failure_signal(self.interface)
        if self.source == "reward":
            self._variable(self.failure_input, ("output",), real, "failure.input")
        elif self.source == "failure":
            self._variable(self.failure_input, ("output",), ("Boolean",), "failure.input")
        self.step_size = float(self.interface["plant"]["sample_period"])
        self.restarts_itself = "restart" in self.fmu.vars and self.fmu.vars["restart"].causality == "input"
        self.has_seed = "seed" in self.fmu.vars and self.fmu.vars["seed"].causality == "parameter"
        settable = {v.name for v in self.fmu.md.modelVariables if v.causality == "parameter"}
        unknown = [k for k in self.parameters if k not in settable]
        if unknown:
            raise ValueError(f"{', '.join(unknown)}: not a parameter of {self.fmu.path}")

    def _start(self, seed):
        start = dict(self.parameters)
        if self.has_seed:
            start["seed"] = seed
        if "reset_on_failure" in self.fmu.vars:
            start["reset_on_failure"] = False  # the environment starts each trial itself, at reset()
        return start

    # -- Gymnasium -------------------------------------------------------------------------------

    def _observation(self):
        return np.array([self.instance.get(n) for n in self.state_names], dtype=np.float64)

    def _failed(self, x):
        if self.source == "reward":
            r = float(self.instance.get(self.failure_input))
            return r, r < 0.0
        if self.source == "failure":
            failed = bool(self.instance.get(self.failure_input))
        else:
            failed = any(b is not None and abs(v) >= b for v, b in zip(x, self.bounds, strict=True))
        return (-1.0 if failed else 0.0), failed

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        if options:
            raise ValueError(f"options {options!r}: this environment takes none")
        inst = self.instance
        inst.messages.clear()
        explicit = seed is not None
        if explicit or self._seed is None or not self.restarts_itself:
            if seed is None:
                seed = self._seed if self._seed is not None else int(self.np_random.integers(0, SEED_MAX + 1))
            if not (isinstance(seed, int | np.integer) and 0 <= seed <= SEED_MAX):
                raise ValueError(f"seed = {seed!r}: the FMU takes seeds 0 .. {SEED_MAX}")
            # A seed given, or the first reset, starts trial 1 of that seed's stream; otherwise
            # (an FMU that does not restart itself) the next episode replays the same start.
            first = self._seed is None or explicit
            inst.initialize(self._start(int(seed)))
            self._seed = int(seed)
            self._trial = 1 if first else self._trial + 1
        else:
            # The FMU's next trial: one step with restart set draws its start.
            inst.call("SetBoolean", lambda: inst.set("restart", True))
            try:
                inst.call("DoStep", lambda: inst.step(self.step_size))
            finally:
                inst.call("SetBoolean", lambda: inst.set("restart", False))
            self._trial += 1
        self._steps, self._ended = 0, False
        return self._observation(), {"trial": self._trial, "seed": self._seed}

    def _values(self, action):
        if not self.action_space.contains(action if not self.continuous else np.asarray(action, dtype=np.float64)):
            raise ValueError(f"action {action!r} is not in {self.action_space}")
        if self.continuous:
            u = np.clip(np.asarray(action, dtype=np.float64).reshape(-1), -1.0, 1.0)
            return self.low + (u + 1.0) * (self.high - self.low) / 2.0
        chosen = np.asarray(action).reshape(-1)
        return np.where(chosen == 1, self.high, self.low)

    def step(self, action):
        if self._ended:
            raise RuntimeError("step() after the episode ended: call reset() first")
        values = self._values(action)
        inst = self.instance
        inst.messages.clear()
        for name, value in zip(self.actuator_names, values, strict=True):
            inst.call("SetReal", lambda n=name, v=value: inst.set(n, float(v)))
        inst.call("DoStep", lambda: inst.step(self.step_size))
        self._steps += 1
        x = self._observation()
        if not np.all(np.isfinite(x)):
            raise FmuError(f"the FMU's states are not finite after step {self._steps}: {x}")
        reward, terminated = self._failed(x)
        truncated = not terminated and self._steps >= self.success_steps
        self._ended = terminated or truncated
        return x, reward, terminated, truncated, {"trial": self._trial, "trial_steps": self._steps}

    def close(self):
        if getattr(self, "instance", None) is not None:
            self.instance.close()
            self.instance = None
        if getattr(self, "fmu", None) is not None:
            self.fmu.close()
        super().close()
