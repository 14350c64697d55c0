"""CartPole.fmu, the learner's validation plant: it validates, and coupled with
ADHDPController.fmu under Si & Wang's settings it gives the native runner's runs trial for trial,
noise included."""

import json
import subprocess

import pytest
from conftest import ROOT, fmu_file
from fmpy.validation import validate_fmu
from harness.cosim import CARTPOLE_IO, coupled_run
from harness.fmu import Fmu

# presets/cartpole-si.toml in FMU parameter names.
SI_CONTROLLER = {
    "gamma": 0.95,
    "tau_max": 10.0,
    "scale_q1": 0.20943951023931956,
    "scale_dq1": 2.0943951023931953,
    "scale_q2": 2.4,
    "scale_dq2": 1.5,
    "gamma_in_critic_gradient": True,
    "lambda": 0.0,
    "stuck_reinit": True,
    "stuck_trials": 3,
    "stuck_tolerance": 5,
}


def test_validate_fmu_finds_no_problems():
    assert validate_fmu(fmu_file("CartPole")) == []


@pytest.mark.parametrize("noise", [{}, {"actuator_noise": 0.1, "sensor_noise": 0.05}])
def test_coupled_cartpole_matches_the_native_runner(noise):
    plant, ctrl = Fmu(fmu_file("CartPole")), Fmu(fmu_file("ADHDPController"))
    native_sets = [f"{k}={v}" for k, v in noise.items()] + ["max_trials=5", "success_steps=2000"]
    for seed in (0, 1, 2):
        run = coupled_run(
            plant, ctrl, seed, noise, SI_CONTROLLER, max_trials=5, success_steps=2000, h=0.02, plant_io=CARTPOLE_IO
        )
        args = [
            str(ROOT / "target/release/adhdp-run"),
            "run",
            "--seed",
            str(seed),
            "--config",
            str(ROOT / "presets/cartpole-si.toml"),
            "--set",
            "lambda=0",
        ] + [a for s in native_sets for a in ("--set", s)]
        native = json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)
        assert run["trial_lengths"] == native["trial_lengths"], f"seed {seed}"
    plant.close()
    ctrl.close()
