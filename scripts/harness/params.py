"""FMU parameter names and the native runner's option keys for the same settings, so that one
`--set name=value` drives both the FMUs and `adhdp-run` on the same seeds."""

# FMU variable name -> (FMU, native key, conversion of the value for the native runner)
_ENUM = {
    "stop_rule": ("half_square", "absolute"),
    "trace_cycles": ("refresh", "frozen", "first_cycle_only"),
    "failure_value": ("critic", "zero"),
    "activation": ("bipolar_sigmoid", "tanh"),
    "critic_rule": ("through_current", "temporal_difference"),
    "critic_action": ("continuous", "applied"),
    "actor_rule": ("gradient", "compare", "random_sign"),
    "trace_kind": ("accumulating", "replacing", "dutch"),
}

CONTROLLER = {
    "lambda": "learner.lambda",
    "gamma": "learner.gamma",
    "n_hidden": "learner.n_hidden",
    "lc0": "learner.schedule.lc0",
    "la0": "learner.schedule.la0",
    "lr_decrement": "learner.schedule.decrement",
    "lr_every": "learner.schedule.every",
    "lr_threshold": "learner.schedule.threshold",
    "lr_floor": "learner.schedule.floor",
    "lr_reset_each_trial": "learner.schedule.reset_each_trial",
    "Nc": "learner.nc",
    "Na": "learner.na",
    "Tc": "learner.tc",
    "Ta": "learner.ta",
    "Uc": "learner.uc",
    "tau_max": "learner.tau_max",
    "learning": "learner.learning",
    "init_range": "learner.init_range",
    "biases": "learner.biases",
    "scale_q1": "learner.input_scale.0",
    "scale_dq1": "learner.input_scale.1",
    "scale_q2": "learner.input_scale.2",
    "scale_dq2": "learner.input_scale.3",
    "stop_rule": "learner.stop_rule",
    "trace_cycles": "learner.trace_cycles",
    "failure_value": "learner.failure_value",
    "gamma_in_critic_gradient": "learner.gamma_in_critic_gradient",
    "critic_renorm": "learner.critic_renorm",
    "stuck_reinit": "learner.stuck.enabled",
    "stuck_trials": "learner.stuck.trials",
    "stuck_tolerance": "learner.stuck.tolerance",
    "activation": "learner.activation",
    "critic_rule": "learner.critic_rule",
    "critic_action": "learner.critic_action",
    "actor_rule": "learner.actor_rule",
    "compare_margin": "learner.compare_margin",
    "trace_kind": "learner.trace_kind",
    "explore_sigma": "learner.exploration.sigma",
    "explore_rho": "learner.exploration.rho",
    "explore_decay": "learner.exploration.decay",
    "forward_view": "learner.forward_view.enabled",
    "forward_view_rate": "learner.forward_view.rate",
    "forward_view_passes": "learner.forward_view.passes",
}

PLANT = {
    **{f"theta{i}": f"plant.params.theta.{i - 1}" for i in range(1, 6)},
    "g": "plant.params.g",
    "q1_0": "plant.start.centre.0",
    "dq1_0": "plant.start.centre.1",
    "q2_0": "plant.start.centre.2",
    "dq2_0": "plant.start.centre.3",
    "q_spread": "plant.start.q_spread",
    "dq_spread": "plant.start.dq_spread",
    "q1_max": "plant.failure.q1_max",
    "q2_max": "plant.failure.q2_max",
    "max_step": "plant.max_step",
}


def parse_value(text):
    """'0.5' -> 0.5, '3' -> 3, 'true' -> True; anything else stays a string."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def split(sets, cartpole=False):
    """Splits `name=value` settings into (plant start values, controller start values)."""
    plant_table = CARTPOLE if cartpole else PLANT
    plant, ctrl = {}, {}
    for item in sets:
        name, sep, raw = item.partition("=")
        if not sep:
            raise SystemExit(f"--set {item}: expected name=value")
        value = parse_value(raw)
        if name in plant_table:
            plant[name] = value
        elif name in CONTROLLER:
            ctrl[name] = value
        else:
            known = ", ".join(sorted(plant_table) + sorted(CONTROLLER))
            raise SystemExit(f"--set {item}: unknown parameter '{name}'; parameters are: {known}")
    return plant, ctrl


def native_sets(plant, ctrl, cartpole=False):
    """The same settings as `adhdp-run --set key=value` arguments."""
    out = []
    for table, values in ((CARTPOLE if cartpole else PLANT, plant), (CONTROLLER, ctrl)):
        for name, value in values.items():
            if name in _ENUM:
                value = _ENUM[name][int(value)]
            elif isinstance(value, bool):
                value = str(value).lower()
            out.append(f"{table[name]}={value}")
    return out


CARTPOLE = {
    "g": "cartpole.params.g",
    "cart_mass": "cartpole.params.cart_mass",
    "pole_mass": "cartpole.params.pole_mass",
    "half_length": "cartpole.params.half_length",
    "cart_friction": "cartpole.params.cart_friction",
    "pole_friction": "cartpole.params.pole_friction",
    "theta_max": "cartpole.theta_max",
    "x_max": "cartpole.x_max",
    "theta_spread": "cartpole.theta_spread",
    "max_step": "cartpole.max_step",
    "actuator_noise": "cartpole.actuator_noise",
    "sensor_noise": "cartpole.sensor_noise",
}


def _flatten(tree, prefix=""):
    for key, value in tree.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from _flatten(value, path + ".")
        elif isinstance(value, list):
            for i, item in enumerate(value):
                yield f"{path}.{i}", item
        else:
            yield path, value


def load_preset(path):
    """A preset TOML (the native runner's format) as FMU start values:
    {"system", "plant": {...}, "controller": {...}, "protocol": {...}}."""
    import tomllib

    with open(path, "rb") as f:
        tree = tomllib.load(f)
    system = tree.get("system", "pendubot")
    plant_table = CARTPOLE if system == "cartpole" else PLANT
    reverse_plant = {v: k for k, v in plant_table.items()}
    reverse_ctrl = {v: k for k, v in CONTROLLER.items()}
    out = {"system": system, "plant": {}, "controller": {}, "protocol": {}}
    for key, value in _flatten(tree):
        if key == "system":
            continue
        if key.startswith("protocol."):
            out["protocol"][key.split(".", 1)[1]] = value
        elif key in reverse_ctrl:
            name = reverse_ctrl[key]
            out["controller"][name] = _ENUM[name].index(value) if name in _ENUM else value
        elif key in reverse_plant:
            out["plant"][reverse_plant[key]] = value
        else:
            raise SystemExit(f"{path}: '{key}' has no FMU parameter")
    return out
