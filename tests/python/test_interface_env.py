"""Gymnasium environments from a plant interface file (pendubot_adhdp.envs.PlantEnv of a file), for
the shipped plants and for a plant the project did not write (an inverted pendulum with two
states and a continuous torque, built with PythonFMU): Gymnasium's checker finds nothing, the
episodes are the existing environment's for the shipped pendubot, the actions reach the FMU as
the file says, an FMU that cannot restart itself is reset and initialized again, and the
packager refuses the pendulum's shape for a network learner by name."""

import math
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from conftest import DIST, ROOT
from gymnasium.utils.env_checker import check_env
from pendubot_adhdp.envs import PlantEnv

PLANTS = Path(__file__).resolve().parent / "plants"
PENDULUM_INTERFACE = (PLANTS / "pendulum.toml").read_text()


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory):
    """(interface file, Pendulum.fmu) of the PythonFMU pendulum, built here."""
    out = tmp_path_factory.mktemp("pendulum")
    pythonfmu = Path(sys.executable).parent / "pythonfmu"
    subprocess.run([pythonfmu, "build", "-f", PLANTS / "pendulum.py", "-d", out], check=True, capture_output=True)
    interface = out / "pendulum.toml"
    interface.write_text(PENDULUM_INTERFACE)
    yield interface, out / "Pendulum.fmu"
    shutil.rmtree(out, ignore_errors=True)


CASES = {
    "pendubot": (ROOT / "interfaces/pendubot.toml", DIST / "Pendubot.fmu", {}),
    "pendubot-fmi3-continuous": (
        ROOT / "interfaces/pendubot.toml",
        DIST / "Pendubot-fmi3.fmu",
        {"actuation": "continuous"},
    ),
    "cartpole": (ROOT / "interfaces/cartpole.toml", DIST / "CartPole.fmu", {}),
}


@pytest.fixture(scope="module")
def chain(tmp_path_factory):
    """(interface file, Chain.fmu) of the PythonFMU plant of six states and two motors."""
    out = tmp_path_factory.mktemp("chain")
    pythonfmu = Path(sys.executable).parent / "pythonfmu"
    subprocess.run([pythonfmu, "build", "-f", PLANTS / "chain.py", "-d", out], check=True, capture_output=True)
    yield PLANTS / "chain.toml", out / "Chain.fmu"
    shutil.rmtree(out, ignore_errors=True)


@pytest.mark.parametrize("case", [*CASES, "pendulum", "chain", "chain-bang-bang"])
def test_gymnasiums_checker_passes_without_warnings(case, pendulum, chain):
    foreign = {
        "pendulum": (*pendulum, {}),
        "chain": (*chain, {}),
        "chain-bang-bang": (*chain, {"actuation": "bang_bang"}),
    }
    interface, fmu, kwargs = CASES[case] if case in CASES else foreign[case]
    env = PlantEnv(interface, fmu, success_steps=300, **kwargs)
    try:
        if case.startswith("chain"):
            # Six observations; two actions: a Box for the motors, or a binary choice for each.
            assert env.observation_space.shape == (6,)
            assert env.action_space.shape == (2,)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env, skip_render_check=True)
    finally:
        env.close()


def test_the_shipped_pendubots_episodes_are_the_plant_environments():
    a = PlantEnv(ROOT / "interfaces/pendubot.toml", DIST / "Pendubot.fmu")
    b = PlantEnv("pendubot")
    rng = np.random.default_rng(5)
    try:
        for episode in range(4):
            seed = 11 if episode == 0 else None
            (oa, _), (ob, _) = a.reset(seed=seed), b.reset(seed=seed)
            assert np.array_equal(oa, ob), episode
            while True:
                action = int(rng.integers(2))
                ra, rb = a.step(action), b.step(action)
                assert np.array_equal(ra[0], rb[0]) and ra[1:4] == rb[1:4], episode
                if ra[2] or ra[3]:
                    break
    finally:
        a.close()
        b.close()


def test_continuous_actions_reach_the_plant_scaled_to_its_limits():
    env = gym.make("pendubot_adhdp/PendubotContinuous-v0").unwrapped
    try:
        env.reset(seed=0)
        for u, tau in ((0.5, 0.25), (-1.0, -0.5), (0.0, 0.0), (1.0, 0.5)):
            env.step(np.array([u]))
            assert env.instance.get("tau") == pytest.approx(tau, abs=1e-15), u
    finally:
        env.close()


def test_a_plant_that_cannot_restart_is_reset_and_replays_against_its_equations(pendulum):
    interface, fmu = pendulum
    env = PlantEnv(interface, fmu, success_steps=2000)
    try:
        assert not env.restarts_itself and not env.has_seed
        for episode in range(2):
            obs, info = env.reset(seed=0 if episode == 0 else None)
            assert info["trial"] == episode + 1
            theta, omega, steps = 0.05, 0.0, 0
            assert list(obs) == [theta, omega]
            while True:
                obs, reward, terminated, truncated, _ = env.step(np.array([0.0]))  # u = 0: no torque
                h = 0.01 / 10
                for _ in range(10):  # the pendulum's own equations, integrated as it does
                    theta, omega = theta + h * omega, omega + h * (19.62 * math.sin(theta))
                steps += 1
                assert obs == pytest.approx([theta, omega], rel=1e-12, abs=1e-15), steps
                if terminated or truncated:
                    break
            assert terminated and reward == -1.0 and abs(theta) >= math.radians(30), (steps, theta)
        # A PD law holds it upright for the whole episode.
        obs, _ = env.reset()
        for k in range(2000):
            u = np.clip(-(8.0 * obs[0] + 1.5 * obs[1]) * 5 / 4 / 2.0, -1.0, 1.0)
            obs, reward, terminated, truncated, _ = env.step(np.array([u]))
            assert not terminated, k
        assert truncated and abs(obs[0]) < 1e-6
    finally:
        env.close()


def test_the_packager_refuses_the_pendulums_shape_for_a_network_learner_by_name(pendulum, tmp_path):
    interface, _ = pendulum
    adhdp = tmp_path / "pendulum-adhdp.toml"
    adhdp.write_text(interface.read_text().replace('algorithm = "model_lqr"', 'algorithm = "adhdp"'))
    done = subprocess.run(
        [ROOT / "target/release/adhdp-run", "package", adhdp, "--out", tmp_path], capture_output=True, text=True
    )
    assert done.returncode != 0
    assert "2 states and 1 actuators: adhdp takes 4 states and 1 actuator" in done.stderr, done.stderr


def test_the_environment_reads_the_file_through_the_packagers_reader(tmp_path):
    """What the packager refuses, the environment refuses with the same message; what the file
    leaves out comes with the reader's defaults (the failure input `r`)."""
    from pendubot_adhdp.interface_file import read_interface

    text = (ROOT / "interfaces/pendubot.toml").read_text()
    bare = tmp_path / "bare.toml"
    bare.write_text(text.replace('input = "r"\n', ""))
    spec = read_interface(bare)
    assert spec["failure"] == {"source": "reward", "input": "r"}
    assert [s["scale"] for s in spec["states"]][0] == 0.6981317007977318
    tiny = tmp_path / "tiny.toml"
    tiny.write_text(text.replace("scale = 0.6981317007977318", "scale = 5e-324", 1))
    with pytest.raises(ValueError, match=r"tiny.toml: states\[0\] \(q1\).scale = 5e-324 is outside 1e-6 … 1e6"):
        PlantEnv(tiny, DIST / "Pendubot.fmu")
    boxed = tmp_path / "boxed.toml"
    boxed.write_text(text.replace('source = "reward"\ninput = "r"', 'source = "box"\ninput = "r"'))
    with pytest.raises(ValueError, match="unknown field `input`"):
        PlantEnv(boxed, DIST / "Pendubot.fmu")
