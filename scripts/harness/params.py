"""One name per option: an FMU parameter and the native runner's option have the same name
(`lc0`, `theta2`, `stop_rule`), so a `--set name=value` drives the FMUs and `adhdp-run` alike.
Which FMU a name belongs to is read from the packaged modelDescription.xml; so are the codes of
a choice, listed in its description ("0 = half_square (...), 1 = absolute (...)")."""

import re
import tomllib
from functools import cache

from fmpy import read_model_description

from harness.fmu import DIST

_ITEM = re.compile(r"(\d+) = (\w+)")


@cache
def parameters(fmu_path):
    """{name: variable} of an FMU's parameters."""
    md = read_model_description(str(fmu_path))
    return {v.name: v for v in md.modelVariables if v.causality == "parameter"}


def choices(variable):
    """{item name: code} of a choice parameter, empty for any other."""
    if variable.type != "Integer" or not variable.description:
        return {}
    return {name: int(code) for code, name in _ITEM.findall(variable.description)}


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


def _fmus(cartpole):
    return DIST / ("CartPole.fmu" if cartpole else "Pendubot.fmu"), DIST / "ADHDPController.fmu"


def fmu_value(variable, value):
    """A value as the FMU takes it: a choice's name becomes its code."""
    items = choices(variable)
    if isinstance(value, str) and items:
        if value not in items:
            raise SystemExit(f"{variable.name}={value}: choose one of {', '.join(items)} (or their codes)")
        return items[value]
    return value


def assign(values, cartpole=False, fmus=None):
    """Splits {name: value} into (plant start values, controller start values) by the FMU that has
    the parameter; `fmus` = (plant, controller) paths, by default those in dist/."""
    plant_fmu, ctrl_fmu = fmus or _fmus(cartpole)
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


def split(sets, cartpole=False, fmus=None):
    """Splits `name=value` settings into (plant start values, controller start values)."""
    values = {}
    for item in sets:
        name, sep, raw = item.partition("=")
        if not sep:
            raise SystemExit(f"--set {item}: expected name=value")
        values[name.strip()] = parse_value(raw)
    return assign(values, cartpole, fmus)


def native_sets(plant, ctrl, cartpole=False):
    """The same settings as `adhdp-run --set name=value` arguments: the same names and values."""
    return [f"{name}={str(v).lower() if isinstance(v, bool) else v}" for name, v in {**plant, **ctrl}.items()]


def _leaves(tree, prefix=""):
    for key, value in tree.items():
        if isinstance(value, dict):
            yield from _leaves(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", key, value


def load_preset(path):
    """A preset TOML (the native runner's format) as FMU start values:
    {"system", "plant": {...}, "controller": {...}, "protocol": {...}}."""
    with open(path, "rb") as f:
        tree = tomllib.load(f)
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
    out["plant"], out["controller"] = assign(values, cartpole=system == "cartpole")
    return out
