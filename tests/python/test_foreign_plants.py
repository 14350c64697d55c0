"""Controllers packaged for plants the project did not write, built with PythonFMU: an inverted
pendulum (tests/python/plants/pendulum.py: two states, one torque), a rotary inverted pendulum
(rotary.py: four states) and three pendulums coupled by springs (chain.py: six states, two motors),
each with a Boolean failure output and no restart of its own, coupled through fmpy by pendubot_adhdp.loop
(the plant initialized afresh for each trial), with interface files and the packager as
docs/own-plant.md shows them; each with continuous and with bang-bang actuators."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import DIST, RUNNER
from fmpy.validation import validate_fmu
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.loop import interface_run, interface_runs
from pendubot_adhdp.report import wilson

PLANTS = Path(__file__).resolve().parent / "plants"
# rotary-precise.toml's plant: held to +-0.02 rad, started within a fifth of the default range;
# pendulum-precise.toml's: held to +-0.01 rad from 0.002 rad.
PRECISE = {"alpha_max": 0.02, "start_spread": 0.2}
PRECISE_PENDULUM = {"theta_max": 0.01, "theta0": 0.002}


# Each case: (plant, interface file); "-bang-bang" cases are the file with every actuator bang-bang.
CASES = {
    "pendulum": ("pendulum", "pendulum.toml"),
    "pendulum-bang-bang": ("pendulum", "pendulum.toml"),
    "rotary": ("rotary", "rotary.toml"),
    "rotary-bang-bang": ("rotary", "rotary.toml"),
    "chain": ("chain", "chain.toml"),
    "chain-bang-bang": ("chain", "chain.toml"),
    "rotary-box": ("rotary", "rotary-box.toml"),
    "precise": ("rotary", "rotary-precise.toml"),
    "precise-bang-bang": ("rotary", "rotary-precise.toml"),
    "pendulum-precise": ("pendulum", "pendulum-precise.toml"),
    "pendulum-precise-bang-bang": ("pendulum", "pendulum-precise.toml"),
}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The plants' FMUs and the controllers packaged for each case: ({case: (interface, Fmu)},
    {plant: Fmu})."""
    out = tmp_path_factory.mktemp("foreign")
    pythonfmu = Path(sys.executable).parent / "pythonfmu"
    plants = {}
    for plant in sorted({p for p, _ in CASES.values()}):
        subprocess.run([pythonfmu, "build", "-f", PLANTS / f"{plant}.py", "-d", out], check=True, capture_output=True)
        plants[plant] = Fmu(str(out / f"{plant.capitalize()}.fmu"))
    controllers = {}
    for name, (_, file) in CASES.items():
        interface = out / f"{name}.toml"
        text = (PLANTS / file).read_text()
        interface.write_text(text.replace('kind = "continuous"', 'kind = "bang_bang"') if "bang-bang" in name else text)
        to = out / name
        subprocess.run([RUNNER, "package", interface, "--from", DIST, "--out", to], check=True, capture_output=True)
        controllers[name] = (interface, Fmu(next(str(p) for p in to.glob("*Controller.fmu"))))
    yield controllers, plants
    for fmu in [*plants.values(), *(f for _, f in controllers.values())]:
        fmu.close()
    shutil.rmtree(out, ignore_errors=True)


def rate(built, name, seeds, plant_start=None):
    (controllers, plants), plant = built, CASES[name][0]
    interface, ctrl = controllers[name]
    runs = interface_runs(interface, plants[plant], ctrl, seeds, max_trials=10, plant_start=plant_start)
    k = sum(r["success"] for r in runs)
    lo, hi = wilson(k, len(runs))
    trials = [r["trials"] for r in runs if r["success"]]
    print(f"{name}: {k}/{len(runs)} balanced 30 s within 10 trials (95 % CI {lo:.2f}-{hi:.2f}), trials {trials[:20]}")
    return k, runs


def test_runs_in_parallel_processes_are_the_runs_one_after_another(built):
    (controllers, plants), seeds = built, range(6)
    interface, ctrl = controllers["pendulum"]
    serial = [interface_run(interface, plants["pendulum"], ctrl, s, max_trials=3) for s in seeds]
    assert interface_runs(interface, plants["pendulum"], ctrl, seeds, jobs=2, max_trials=3) == serial
    assert [r["seed"] for r in serial] == list(seeds)


SPAWNED_RUNS = """
import json, multiprocessing, sys
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.loop import interface_runs

if __name__ == "__main__":
    multiprocessing.set_start_method("spawn")
    interface, plant, ctrl = sys.argv[1:]
    with Fmu(plant) as plant, Fmu(ctrl) as ctrl:
        print(json.dumps(interface_runs(interface, plant, ctrl, range(4), jobs=2, max_trials=3)))
"""


def test_runs_in_spawned_processes_as_on_windows_and_macos_are_the_runs_one_after_another(built, tmp_path):
    (controllers, plants), seeds = built, range(4)
    interface, ctrl = controllers["pendulum"]
    serial = [interface_run(interface, plants["pendulum"], ctrl, s, max_trials=3) for s in seeds]
    script = tmp_path / "spawned_runs.py"
    script.write_text(SPAWNED_RUNS)
    command = [sys.executable, script, interface, plants["pendulum"].path, ctrl.path]
    run = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == serial


@pytest.mark.parametrize("case", [c for c in CASES if "precise" not in c])
def test_model_lqr_balances_unseen_plants_of_2_4_and_6_states_in_95_of_100_runs_within_10_trials(built, case):
    k, _ = rate(built, case, range(100))
    assert k >= 95


@pytest.mark.parametrize("plant", ["precise", "pendulum-precise"])
def test_a_continuous_torque_holds_what_a_bang_bang_one_cannot(built, plant):
    start = PRECISE if plant == "precise" else PRECISE_PENDULUM
    k, _ = rate(built, plant, range(100), start)
    assert k >= 95
    k_bang, runs = rate(built, f"{plant}-bang-bang", range(10), start)
    assert k_bang == 0, [r["trial_lengths"] for r in runs]


def test_a_six_state_two_motor_controller_declares_its_shape_and_applies_its_saturated_gains(built):
    """The packaged chain controller: one action, value and gain row per motor, a cost weight per
    state; at every step after its first model each motor's value is -K x within its limits, with
    the K it outputs at that step."""
    (controllers, plants), limit = built, 3.0
    interface, ctrl_fmu = controllers["chain"]
    assert validate_fmu(ctrl_fmu.path) == []
    assert validate_fmu(ctrl_fmu.path.replace("Controller.fmu", "Controller-fmi3.fmu")) == []
    by_name = {v.name: v for v in ctrl_fmu.md.modelVariables}
    states = ["th1", "w1", "th2", "w2", "th3", "w3"]
    assert [v.name for v in ctrl_fmu.md.modelVariables if v.causality == "input"] == [*states, "failed", "save_weights"]
    gains = {m: [f"gain_{m}_{s}" for s in states] for m in ("u1", "u2")}
    for name in ["u1", "u2", "action_u1", "action_u2", *gains["u1"], *gains["u2"]]:
        assert by_name[name].causality == "output", name
    assert {f"lqr_{s}" for s in states} <= {v.name for v in ctrl_fmu.md.modelVariables if v.causality == "parameter"}
    assert not {"lqr_q1", "scale_q1", "tau_max", "u", "action"} & set(by_name)
    plant = plants["chain"].instance("plant", seed=7)
    ctrl = ctrl_fmu.instance("controller", seed=7)
    checked = 0
    try:
        for step in range(600):
            x = [plant.get(n) for n in states]
            for n, v in zip(states, x, strict=True):
                ctrl.set(n, v)
            ctrl.set("failed", plant.get("failed"))
            ctrl.step(0.01)
            assert not plant.get("failed"), step
            if ctrl.get("designs") > 0:
                for m in ("u1", "u2"):
                    k = [ctrl.get(g) for g in gains[m]]
                    expected = min(max(-sum(a * b for a, b in zip(k, x, strict=True)), -limit), limit)
                    assert abs(ctrl.get(m) - expected) <= 1e-12 * limit, (step, m)
                checked += 1
            for m in ("u1", "u2"):
                plant.set(m, ctrl.get(m))
            plant.step(0.01)
    finally:
        plant.close()
        ctrl.close()
    assert checked > 500


def test_the_controllers_failure_box_fails_exactly_where_the_plants_own_output_does(built):
    """rotary-box.toml gives the controller the plant's own bounds: its output `failed` is the
    plant's `failed` at every step, through failures and restarts, and it has no failure input."""
    (controllers, plants), names = built, ["alpha", "dalpha", "theta", "dtheta"]
    _, ctrl_fmu = controllers["rotary-box"]
    assert validate_fmu(ctrl_fmu.path) == []
    assert [v.name for v in ctrl_fmu.md.modelVariables if v.causality == "input"] == [*names, "save_weights"]
    plant = plants["rotary"].instance("plant", seed=3)
    ctrl = ctrl_fmu.instance("controller", seed=3)
    failures = 0
    try:
        for step in range(3000):
            for n in names:
                ctrl.set(n, plant.get(n))
            ctrl.step(0.01)
            assert bool(ctrl.get("failed")) == bool(plant.get("failed")), step
            if plant.get("failed"):
                failures += 1
                plant.initialize({"seed": 3000 + failures})
                continue
            # Every 400 steps a push the controller cannot hold: a failure to compare.
            plant.set("u", ctrl.get("u") if step % 400 > 50 else 1.0)
            plant.step(0.01)
    finally:
        plant.close()
        ctrl.close()
    assert failures >= 3, failures
