"""Controllers packaged for plants the project did not write: a rotary inverted pendulum built
with PythonFMU (tests/python/plants/rotary.py: four states, a continuous torque, a Boolean failure
output, no restart of its own), coupled through fmpy by harness.loop (the plant initialized afresh
for each trial), with interface files and the packager as docs/own-plant.md shows them."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import DIST, ROOT
from harness.fmu import Fmu
from harness.loop import interface_run
from harness.report import wilson

PLANTS = Path(__file__).resolve().parent / "plants"
RUNNER = ROOT / "target/release/adhdp-run"
# rotary-precise.toml's plant: held to +-0.02 rad, started within a fifth of the default range.
PRECISE = {"alpha_max": 0.02, "start_spread": 0.2}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """Rotary.fmu and the controllers packaged for rotary.toml, rotary-precise.toml and
    rotary-precise.toml with a bang-bang actuator: {name: (interface, Fmu)}, and the plant."""
    out = tmp_path_factory.mktemp("rotary")
    pythonfmu = Path(sys.executable).parent / "pythonfmu"
    subprocess.run([pythonfmu, "build", "-f", PLANTS / "rotary.py", "-d", out], check=True, capture_output=True)
    bang_bang = out / "rotary-precise-bang-bang.toml"
    bang_bang.write_text(
        (PLANTS / "rotary-precise.toml").read_text().replace('kind = "continuous"', 'kind = "bang_bang"')
    )
    controllers = {}
    for name, interface in (
        ("rotary", PLANTS / "rotary.toml"),
        ("precise", PLANTS / "rotary-precise.toml"),
        ("precise-bang-bang", bang_bang),
    ):
        to = out / name
        subprocess.run([RUNNER, "package", interface, "--from", DIST, "--out", to], check=True, capture_output=True)
        controllers[name] = (interface, Fmu(next(str(p) for p in to.glob("*Controller.fmu"))))
    plant = Fmu(str(out / "Rotary.fmu"))
    yield controllers, plant
    plant.close()
    for _, fmu in controllers.values():
        fmu.close()
    shutil.rmtree(out, ignore_errors=True)


def rate(controllers, plant, name, seeds, plant_start=None):
    interface, ctrl = controllers[name]
    runs = [interface_run(interface, plant, ctrl, s, max_trials=10, plant_start=plant_start) for s in seeds]
    k = sum(r["success"] for r in runs)
    lo, hi = wilson(k, len(runs))
    trials = [r["trials"] for r in runs if r["success"]]
    print(f"{name}: {k}/{len(runs)} balanced 30 s within 10 trials (95 % CI {lo:.2f}-{hi:.2f}), trials {trials[:20]}")
    return k, runs


def test_model_lqr_balances_an_unseen_plant_in_95_of_100_runs_within_10_trials(built):
    controllers, plant = built
    k, _ = rate(controllers, plant, "rotary", range(100))
    assert k >= 95


def test_a_continuous_torque_holds_what_a_bang_bang_one_cannot(built):
    controllers, plant = built
    k, _ = rate(controllers, plant, "precise", range(100), PRECISE)
    assert k >= 95
    k_bang, runs = rate(controllers, plant, "precise-bang-bang", range(10), PRECISE)
    assert k_bang == 0, [r["trial_lengths"] for r in runs]
