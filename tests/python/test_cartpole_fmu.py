"""CartPole.fmu, the learner's validation plant: it validates, its dynamics equal Gymnasium's
cart-pole without friction, and coupled with ADHDPController.fmu under Si & Wang's settings it gives
the native runner's runs trial for trial, noise included."""

import ctypes
import json
import subprocess

import numpy as np
import pytest
from conftest import ROOT, fmu_file
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu
from gymnasium.envs.classic_control.cartpole import CartPoleEnv
from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import Fmu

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
        run = coupled_run(plant, ctrl, seed, noise, SI_CONTROLLER, max_trials=5, success_steps=2000, h=0.02)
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


def test_dynamics_equal_gymnasiums_cartpole_without_friction(tmp_path):
    """The state derivatives of CartPole.fmu (Model Exchange) against Gymnasium's CartPole-v1
    equations, an independent implementation of Barto et al.'s model, with the frictions at zero:
    over random states, forces and physical parameters, to 1e-12. Gymnasium integrates by Euler;
    with its step tau = 1 one step adds exactly the derivatives to the state, so they are read back
    from it."""
    path = fmu_file("CartPole")
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(path, str(tmp_path))
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(20):
        params = dict(
            zip(["cart_mass", "pole_mass", "half_length"], rng.uniform([0.5, 0.05, 0.2], [2, 0.5, 1]), strict=True)
        )
        fmu = FMU2Model(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.modelExchange.modelIdentifier)
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        frictionless = {**params, "cart_friction": 0.0, "pole_friction": 0.0}
        fmu.setReal([vr[k] for k in frictionless], list(frictionless.values()))
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.newDiscreteStates()
        fmu.enterContinuousTimeMode()
        env = CartPoleEnv()
        env.reset(seed=0)
        env.masscart, env.masspole, env.length = params["cart_mass"], params["pole_mass"], params["half_length"]
        env.total_mass = env.masscart + env.masspole
        env.polemass_length = env.masspole * env.length
        env.tau = 1.0
        for _ in range(50):
            theta, dtheta, x, dx = rng.uniform([-0.3, -2, -2, -2], [0.3, 2, 2, 2])
            force = rng.uniform(1, 20)
            action = int(rng.integers(2))
            fmu.setContinuousStates((ctypes.c_double * 4)(theta, dtheta, x, dx), 4)
            fmu.setReal([vr["F"]], [force if action == 1 else -force])
            derivatives = (ctypes.c_double * 4)()
            fmu.getDerivatives(derivatives, 4)
            ours = np.array(derivatives)
            env.force_mag = force
            env.state = np.array([x, dx, theta, dtheta])
            env.steps_beyond_terminated = None
            env.step(action)
            x1, dx1, theta1, dtheta1 = env.state
            theirs = np.array([theta1 - theta, dtheta1 - dtheta, x1 - x, dx1 - dx])
            worst = max(worst, float(np.max(np.abs(ours - theirs) / (1 + np.abs(theirs)))))
        fmu.terminate()
        fmu.freeInstance()
    assert worst < 1e-12, f"largest relative difference {worst:.2e}"
