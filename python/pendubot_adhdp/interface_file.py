"""A plant interface file (docs/own-plant.md) as Python reads it: through the project's one
reader (crates/plant-interface, by `adhdp-run interface`), never a parser of its own."""

import json
import subprocess

from .paths import RUNNER


def read_interface(path):
    """The interface file as a dict, read and checked by the project's one reader: every field
    with its value, defaults filled in; a file it refuses raises ValueError with its message,
    which names the field."""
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
