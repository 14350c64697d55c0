"""Controllers packaged for a plant interface file (`adhdp-run package`): fmpy's validation, the
variables the file names and only its algorithm's options, the closed loop with the shipped plants
against the native runner, FMI 2.0 and 3.0, and the refusal of an interface edited after
packaging."""

import json
import shutil
import subprocess
import zipfile

import pytest
from conftest import DIST, ROOT, RUNNER
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import Fmu, FmuError

INTERFACES = ROOT / "interfaces"


@pytest.fixture(scope="module")
def packaged(tmp_path_factory):
    """The packaged controllers of the shipped interfaces: {("Pendubot", 2): path, ...}."""
    out = tmp_path_factory.mktemp("packaged")
    paths = {}
    for plant in ("pendubot", "cartpole"):
        done = subprocess.run(
            [RUNNER, "package", INTERFACES / f"{plant}.toml", "--from", DIST, "--out", out],
            capture_output=True,
            text=True,
            check=True,
        )
        written = [line.removeprefix("wrote ") for line in done.stdout.splitlines()]
        assert len(written) == 2, done.stdout
        name = "Pendubot" if plant == "pendubot" else "CartPole"
        paths[name, 2], paths[name, 3] = written
    return paths


def native_run(seed, *args):
    cmd = [RUNNER, "run", "--seed", str(seed), *args]
    return json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)


@pytest.mark.parametrize("plant", ["Pendubot", "CartPole"])
def test_fmpy_validation_finds_no_problems(packaged, plant):
    assert validate_fmu(packaged[plant, 2]) == []
    assert validate_fmu(packaged[plant, 3]) == []


def test_the_variables_are_the_interfaces_and_the_options_the_algorithms(packaged):
    fmu = Fmu(packaged["CartPole", 2])
    try:
        by_name = {v.name: v for v in fmu.md.modelVariables}
        inputs = [v.name for v in fmu.md.modelVariables if v.causality == "input"]
        assert inputs == ["theta", "dtheta", "x", "dx", "r", "save_weights"]
        assert [by_name[n].unit for n in ("theta", "dtheta", "x", "dx")] == ["rad", "rad/s", "m", "m/s"]
        assert by_name["F"].causality == "output" and by_name["F"].unit == "N"
        parameters = {v.name for v in fmu.md.modelVariables if v.causality == "parameter"}
        # model_lqr's own options, the seed and the learning switch; no network's, no algorithm
        assert {"seed", "learning", "rls_forgetting", "lqr_r", "lqr_explore"} <= parameters
        assert not parameters & {"algorithm", "tau_max", "n_hidden", "lambda", "scale_q1", "pretrained"}
        assert len(parameters) < 20, sorted(parameters)
        assert fmu.md.coSimulation.modelIdentifier == "CartPoleController"
        assert fmu.md.defaultExperiment.stepSize == "0.02"
    finally:
        fmu.close()


@pytest.mark.parametrize("version", [2, 3])
def test_the_packaged_pendubot_controller_plays_the_native_runs(packaged, version):
    suffix = "" if version == 2 else "-fmi3"
    plant, ctrl = Fmu(str(DIST / f"Pendubot{suffix}.fmu")), Fmu(packaged["Pendubot", version])
    try:
        for seed in (0, 1, 2):
            run = coupled_run(plant, ctrl, seed, max_trials=5, success_steps=3000)
            native = native_run(
                seed, "--set", "algorithm=model_lqr", "--set", "max_trials=5", "--set", "success_steps=3000"
            )
            assert run["trial_lengths"] == native["trial_lengths"], f"seed {seed}"
    finally:
        plant.close()
        ctrl.close()


def test_the_packaged_cartpole_controller_plays_the_native_runs(packaged):
    plant, ctrl = Fmu(str(DIST / "CartPole.fmu")), Fmu(packaged["CartPole", 2])
    try:
        for seed in (0, 1, 2):
            run = coupled_run(plant, ctrl, seed, max_trials=5, success_steps=2000, h=0.02)
            native = native_run(
                seed,
                "--config",
                ROOT / "presets/cartpole-si.toml",
                "--set",
                "algorithm=model_lqr",
                "--set",
                "max_trials=5",
                "--set",
                "success_steps=2000",
            )
            assert run["trial_lengths"] == native["trial_lengths"], f"seed {seed}"
            assert run["success"] and run["trials"] <= 3, run["trial_lengths"]
    finally:
        plant.close()
        ctrl.close()


def test_an_interface_edited_after_packaging_is_refused_at_instantiation(packaged, tmp_path):
    edited = tmp_path / "Edited.fmu"
    with zipfile.ZipFile(packaged["Pendubot", 2]) as src, zipfile.ZipFile(edited, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "resources/interface.toml":
                data = data.replace(b'name = "q1"', b'name = "angle1"')
            dst.writestr(item, data)
    fmu = Fmu(str(edited))
    try:
        with pytest.raises(FmuError, match="different packagings"):
            fmu.instance("controller", capture_log=True)
    finally:
        fmu.close()


def test_a_broken_interface_is_refused_at_packaging_by_name(tmp_path):
    text = (INTERFACES / "pendubot.toml").read_text().replace('name = "tau"', 'name = "trial"')
    broken = tmp_path / "broken.toml"
    broken.write_text(text)
    done = subprocess.run(
        [RUNNER, "package", broken, "--from", DIST, "--out", tmp_path], capture_output=True, text=True
    )
    assert done.returncode != 0
    assert "'trial' is taken twice" in done.stderr, done.stderr
    shutil.rmtree(tmp_path, ignore_errors=True)


def test_an_option_the_learner_does_not_read_is_packaged_with_a_warning_that_names_it(tmp_path):
    """model_lqr reads no discount: an interface that sets gamma is packaged, and told so; the
    packaged controller declares no gamma."""
    text = (INTERFACES / "pendubot.toml").read_text().replace("[learner.options]\n", "[learner.options]\ngamma = 0.9\n")
    interface = tmp_path / "pendubot-gamma.toml"
    interface.write_text(text)
    done = subprocess.run(
        [RUNNER, "package", interface, "--from", DIST, "--out", tmp_path], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "learner.options.gamma has no effect: model_lqr does not read it" in done.stderr, done.stderr
    assert "learner.options.seed" not in done.stderr
    names = {v.name for v in read_model_description(str(tmp_path / "PendubotController.fmu")).modelVariables}
    assert "gamma" not in names and "lqr_r" in names


def test_a_continuous_actuator_applies_the_saturated_gain_and_plays_the_native_runs(tmp_path):
    interface = tmp_path / "pendubot-continuous.toml"
    text = (INTERFACES / "pendubot.toml").read_text()
    interface.write_text(text.replace('kind = "bang_bang"', 'kind = "continuous"', 1))
    subprocess.run([RUNNER, "package", interface, "--from", DIST, "--out", tmp_path], check=True, capture_output=True)
    plant, ctrl = Fmu(str(DIST / "Pendubot.fmu")), Fmu(str(tmp_path / "PendubotController.fmu"))
    try:
        assert "within [-0.5, 0.5]" in ctrl.vars["tau"].description
        for seed in (0, 1, 2):
            run = coupled_run(plant, ctrl, seed, max_trials=5, success_steps=3000, keep_controller=True)
            sets = ("algorithm=model_lqr", "actuation=continuous", "max_trials=5", "success_steps=3000")
            native = native_run(seed, *(a for s in sets for a in ("--set", s)))
            assert run["trial_lengths"] == native["trial_lengths"], f"seed {seed}"
            inst = run["controller"]
            tau = inst.get("tau")
            gain = [inst.get(f"gain_{n}") for n in ("q1", "dq1", "q2", "dq2")]
            inst.close()
            assert 0 < abs(tau) < 0.5, "a balancing continuous torque is inside its limits"
            assert all(k < 0 for k in gain), gain
    finally:
        plant.close()
        ctrl.close()
