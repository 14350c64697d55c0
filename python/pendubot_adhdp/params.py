"""One name per option: an FMU parameter and the native runner's option have the same name
(`lc0`, `theta2`, `stop_rule`), so a `--set name=value` drives the FMUs and `adhdp-run` alike.
Which FMU a name belongs to is read from the packaged modelDescription.xml; so are the items of
a choice, an FMI Enumeration whose SimpleType names its values (half_square = 0, absolute = 1)."""

import json
import subprocess
import tomllib
from functools import cache

from fmpy import read_model_description

from pendubot_adhdp.paths import DIST, RUNNER

# The run protocol's options: the master's, not an FMU's.
PROTOCOL = ("max_trials", "success_steps", "step_size")


@cache
def parameters(fmu_path):
    """{name: variable} of an FMU's parameters."""
    md = read_model_description(str(fmu_path))
    return {v.name: v for v in md.modelVariables if v.causality == "parameter"}


def choices(variable):
    """{item name: value} of a choice parameter (an Enumeration), empty for any other."""
    if variable.type != "Enumeration":
        return {}
    return {item.name: int(item.value) for item in variable.declaredType.items}


def parse_value(text):
    """The one parser of `name=value` values: 'true'/'false' (any case) -> bool, then int, then
    float; anything else stays a string (a choice's name)."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


# A preset's `system` (the native runner's plants) -> its plant FMU's file name; every system runs
# with ADHDPController.fmu.
SYSTEM_FMUS = {"pendubot": "Pendubot.fmu", "cartpole": "CartPole.fmu"}
CONTROLLER_FMU = "ADHDPController.fmu"


def fmu_names(system):
    """(plant, controller) FMU file names of a preset's `system`."""
    if system not in SYSTEM_FMUS:
        raise SystemExit(f"system = {system!r}: choose one of {', '.join(SYSTEM_FMUS)}")
    return SYSTEM_FMUS[system], CONTROLLER_FMU


def _fmus(system):
    return tuple(DIST / name for name in fmu_names(system))


def fmu_value(variable, value):
    """A value as the FMU takes it: a choice's name becomes its code."""
    items = choices(variable)
    if isinstance(value, str) and items:
        if value not in items:
            raise SystemExit(f"{variable.name}={value}: choose one of {', '.join(items)} (or their codes)")
        return items[value]
    return value


def assign(values, system="pendubot", fmus=None):
    """Splits {name: value} into (plant start values, controller start values) by the FMU that has
    the parameter; `fmus` = (plant, controller) paths, by default those in dist/."""
    plant_fmu, ctrl_fmu = fmus or _fmus(system)
    plant_params, ctrl_params = parameters(plant_fmu), parameters(ctrl_fmu)
    plant, ctrl = {}, {}
    for name, value in values.items():
        owners = [(table, out) for table, out in ((plant_params, plant), (ctrl_params, ctrl)) if name in table]
        if not owners:
            known = ", ".join(sorted(set(plant_params) | set(ctrl_params)))
            raise SystemExit(f"unknown parameter '{name}'; parameters are: {known}")
        if len(owners) > 1:
            raise SystemExit(f"'{name}' is a parameter of both FMUs; runs set the seeds themselves")
        table, out = owners[0]
        out[name] = fmu_value(table[name], value)
    return plant, ctrl


def split(sets, system="pendubot", fmus=None):
    """Splits `name=value` settings into (plant start values, controller start values, protocol)."""
    values, protocol = {}, {}
    for item in sets:
        name, sep, raw = item.partition("=")
        if not sep:
            raise SystemExit(f"--set {item}: expected name=value")
        name = name.strip()
        (protocol if name in PROTOCOL else values)[name] = parse_value(raw)
    return (*assign(values, system, fmus), protocol)


def native_sets(plant, ctrl):
    """The same settings as `adhdp-run --set name=value` arguments: the same names and values."""
    return [f"{name}={str(v).lower() if isinstance(v, bool) else v}" for name, v in {**plant, **ctrl}.items()]


def _leaves(tree, prefix=""):
    for key, value in tree.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", key, value


def load_preset(path, fmus=None):
    """A preset TOML file (the native runner's format) as FMU start values:
    {"system", "plant": {...}, "controller": {...}, "protocol": {...}}."""
    with open(path, "rb") as f:
        return preset_values(tomllib.load(f), fmus)


def preset_values(tree, fmus=None):
    """A parsed preset as FMU start values (see `load_preset`); `fmus` picks the FMU files as in
    `assign`, a function of the preset's system."""
    system = tree.get("system", "pendubot")
    out = {"system": system, "plant": {}, "controller": {}, "protocol": {}}
    values = {}
    for path_, name, value in _leaves(tree):
        if path_ == "system":
            continue
        if path_.startswith("protocol."):
            out["protocol"][name] = value
        else:
            values[name] = value
    out["plant"], out["controller"] = assign(values, system, fmus(system) if fmus else None)
    return out


def as_text(value):
    """A value as `--set` and `--grid` take it."""
    return str(value).lower() if isinstance(value, bool) else value if isinstance(value, str) else json.dumps(value)


def grid(axes, runner=RUNNER):
    """Every combination of the value lists of `axes` ({key: [values]}), the last key fastest, as
    {key: value} dicts: the one grid expansion, `adhdp-run grid`, which also parses the values."""
    if not axes:
        return [{}]
    args = [str(runner), "grid"]
    for key, values in axes.items():
        args += ["--grid", f"{key}=" + ",".join(as_text(v) for v in values)]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return [dict(cell) for cell in json.loads(out)]


def native_run(seed, sets=(), config=None, runner=RUNNER):
    """One run of `adhdp-run run` (the native runner) as its JSON result."""
    args = [str(runner), "run", "--seed", str(seed)] + (["--config", str(config)] if config else [])
    for s in sets:
        args += ["--set", s]
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
