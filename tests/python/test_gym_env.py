"""The plant FMUs as Gymnasium environments (pendubot_adhdp.envs): Gymnasium's own checker passes, seeded
resets give the FMU's seeded trials (the same starts and, under the same policy, the same trial
lengths as the fmpy master), bad actions and refused calls raise errors that name the cause, and
close() frees the instance."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from conftest import fmu_file
from gymnasium.utils.env_checker import check_env
from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.envs import ENV_IDS, SHIPPED, PlantEnv, PlantFmuError
from pendubot_adhdp.handle import Fmu

PLANT_FMU = {"pendubot": "Pendubot", "pendubot_lab": "Pendubot", "cartpole": "CartPole"}


def make(plant, **kw):
    return PlantEnv(plant, fmu_path=fmu_file(PLANT_FMU[plant]), **kw)


@pytest.mark.parametrize("plant", sorted(PLANT_FMU))
def test_gymnasium_env_checker_passes_without_warnings(plant):
    env_id = next(i for i, kw in ENV_IDS.items() if kw == {"plant": plant})
    env = gym.make(env_id, fmu_path=fmu_file(PLANT_FMU[plant]))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()


def test_registered_ids_make_the_plants():
    for env_id, kwargs in ENV_IDS.items():
        env = gym.make(env_id, fmu_path=fmu_file(PLANT_FMU[kwargs["plant"]]))
        obs, info = env.reset(seed=0)
        assert obs.shape == (4,) and obs.dtype == np.float64 and info["trial"] == 1
        assert env.unwrapped.shipped is SHIPPED[kwargs["plant"]]
        continuous = kwargs.get("actuation") == "continuous"
        assert isinstance(env.action_space, gym.spaces.Box if continuous else gym.spaces.Discrete), env_id
        env.close()
    lab = gym.make("pendubot_adhdp/PendubotLab-v0", fmu_path=fmu_file("Pendubot"))
    assert lab.unwrapped.parameters["theta2"] == 0.0106
    lab.close()


def play_controller(env, ctrl_fmu, seed, ctrl_start, max_trials, success_steps):
    """ADHDPController.fmu as the policy of a Gymnasium loop, in the fmpy master's order: the
    controller sees each state and reward (the failing one too) before the plant moves on."""
    ctrl = ctrl_fmu.instance("controller", seed=seed, **ctrl_start)
    tau_max = ctrl.get("tau_max")
    obs, _ = env.reset(seed=seed)
    reward, steps, lengths, starts = 0.0, 0, [], [tuple(obs)]
    while True:
        for name, value in zip(("q1", "dq1", "q2", "dq2", "r"), (*obs, reward), strict=True):
            ctrl.set(name, value)
        ctrl.step(env.unwrapped.step_size)
        tau = ctrl.get("tau")
        if reward < 0.0:
            lengths.append(steps)
            if len(lengths) == max_trials:
                break
            obs, _ = env.reset()
            starts.append(tuple(obs))
            reward, steps = 0.0, 0
            continue
        assert abs(tau) == tau_max, "the controller is bang-bang"
        obs, reward, terminated, truncated, info = env.step(int(tau > 0))
        steps += 1
        assert info["trial_steps"] == steps
        if truncated:
            lengths.append(steps)
            break
    ctrl.close()
    return lengths, starts


@pytest.mark.parametrize(
    "plant, ctrl_start",
    [
        ("pendubot", {}),
        ("pendubot_lab", {"algorithm": 2}),
        (
            "cartpole",
            {"tau_max": 10.0, "gamma": 0.95, "scale_q1": 0.20943951023931956, "scale_dq1": 2.0943951023931953},
        ),
    ],
)
def test_seeded_resets_replay_the_fmpy_masters_trials(plant, ctrl_start):
    noise = {"actuator_noise": 0.1, "sensor_noise": 0.05, "theta_spread": 0.02} if plant == "cartpole" else {}
    env = make(plant, success_steps=3000, parameters=noise)
    plant_fmu, ctrl_fmu = Fmu(fmu_file(PLANT_FMU[plant])), Fmu(fmu_file("ADHDPController"))
    io = {"h": 0.02} if plant == "cartpole" else {}
    for seed in (0, 5, 11):
        master = coupled_run(
            plant_fmu,
            ctrl_fmu,
            seed,
            env.unwrapped.parameters,
            ctrl_start,
            max_trials=25,
            success_steps=3000,
            record_starts=True,
            **io,
        )
        lengths, starts = play_controller(env, ctrl_fmu, seed, ctrl_start, 25, 3000)
        assert lengths == master["trial_lengths"], f"seed {seed}"
        assert starts == master["trial_starts"], f"seed {seed}"
    env.close()
    plant_fmu.close()
    ctrl_fmu.close()


@pytest.mark.parametrize("plant, parameters", [("pendubot", {}), ("cartpole", {"theta_spread": 0.05})])
def test_reset_after_truncation_draws_the_next_start_of_the_stream(plant, parameters):
    short = make(plant, success_steps=3, parameters=parameters)
    obs, _ = short.reset(seed=4)
    for _ in range(3):
        obs, reward, terminated, truncated, _ = short.step(int(obs[0] < 0))
    assert truncated and not terminated and reward == 0.0
    after_truncation, info = short.reset()
    assert info["trial"] == 2
    # The same stream, the first trial ended by a failure instead.
    full = make(plant, parameters=parameters)
    full.reset(seed=4)
    terminated = False
    while not terminated:
        _, _, terminated, _, _ = full.step(1)
    after_failure, _ = full.reset()
    np.testing.assert_array_equal(after_truncation, after_failure)
    assert after_truncation[0] != 0.0
    with pytest.raises(RuntimeError, match="reset"):
        full.reset()
        for _ in range(10_000):
            full.step(1)
    short.close()
    full.close()


def test_seeded_reset_returns_to_trial_one_of_that_seed_through_the_same_instance():
    env = make("pendubot")
    first, _ = env.reset(seed=9)
    component = env._component
    for seed in (3, 9):
        obs, info = env.reset(seed=seed)
        assert info == {"trial": 1, "seed": seed}
    assert env._component == component, "reset went through fmi2Reset, not a new instance"
    np.testing.assert_array_equal(obs, first)
    env.reset()
    env.reset()
    assert env.reset()[1]["trial"] == 4
    env.close()


@pytest.mark.parametrize("action", [2, -1, 0.5, 1.0, "1", None, np.array([0, 1])])
def test_actions_outside_the_space_are_refused_by_name(action):
    env = make("pendubot")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"not in Discrete\(2\): 0 = -0.5 N.m, 1 = \+0.5 N.m"):
        env.step(action)
    obs, reward, *_ = env.step(np.int64(1))  # the environment is still usable
    assert reward == 0.0
    env.step(np.array(0))
    env.close()


def test_a_refused_fmu_call_raises_with_the_fmus_message():
    with pytest.raises(PlantFmuError, match=r"refused fmi2ExitInitializationMode.*failure box"):
        make("pendubot", parameters={"q_spread": 0.5})
    with pytest.raises(PlantFmuError, match=r"q_spread.*below its minimum"):
        make("pendubot", parameters={"q_spread": -1.0})  # refused by the set call: q_spread declares min 0
    with pytest.raises(PlantFmuError, match=r"theta2 = -1 must be > 0"):
        make("pendubot", parameters={"theta2": -1.0})  # > 0 is not declared (FMI bounds are inclusive)
    with pytest.raises(ValueError, match="gravity: not a parameter of Pendubot.fmu"):
        make("pendubot", parameters={"gravity": 9.81})
    with pytest.raises(ValueError, match="q1: not a parameter of Pendubot.fmu"):
        make("pendubot", parameters={"q1": 0.1})  # an output, not a parameter
    with pytest.raises(PlantFmuError, match=r"refused fmi3ExitInitializationMode.*failure box"):
        PlantEnv("pendubot", fmu_path=fmu_file("Pendubot-fmi3"), parameters={"q_spread": 0.5})
    env = make("pendubot")
    with pytest.raises(ValueError, match="seeds 0 .. 2147483647"):
        env.reset(seed=2**40)
    env.reset(seed=1)
    env.close()


@pytest.mark.parametrize("plant, parameters", [("pendubot", {}), ("cartpole", {"sensor_noise": 0.05})])
def test_the_fmi3_fmus_give_the_fmi2_fmus_episodes_through_the_same_instance_setup(plant, parameters):
    """The same seeds, actions and resets: every observation, reward and flag is the same bit for bit."""
    envs = [
        PlantEnv(plant, fmu_path=fmu_file(PLANT_FMU[plant] + suffix), parameters=parameters, success_steps=400)
        for suffix in ("", "-fmi3")
    ]
    assert [e.instance.fmi3 for e in envs] == [False, True]
    runs = []
    for env in envs:
        rng = np.random.default_rng(3)
        seen = [env.reset(seed=21)[0]]
        for _ in range(3):
            done = False
            while not done:
                obs, reward, terminated, truncated, info = env.step(int(rng.integers(2)))
                seen.append((obs, reward, terminated, truncated, info["trial_steps"]))
                done = terminated or truncated
            seen.append(env.reset()[0])
        runs.append(seen)
        env.close()
    assert len(runs[0]) > 20
    for a, b in zip(*runs, strict=True):
        np.testing.assert_equal(a, b)


def test_close_frees_the_instance_and_its_extraction():
    from pathlib import Path

    env = make("cartpole")
    env.reset(seed=0)
    unpacked = Path(env.fmu.dir)
    assert unpacked.is_dir()
    env.close()
    assert env._component is None and not unpacked.exists()
    env.close()  # a second close does nothing
    for _ in range(50):  # instances do not pile up
        e = make("pendubot")
        e.reset(seed=0)
        e.close()


def test_other_fmpy_instances_log_as_before_after_an_environment_is_gone():
    """The environments share fmpy's one native logger proxy; after one is closed and collected,
    an instance on fmpy's default callbacks still prints its messages (a dangling logger would
    crash the process, so this runs in a child)."""
    import subprocess
    import sys

    script = f"""
import gc
from pendubot_adhdp.envs import PlantEnv
from pendubot_adhdp.handle import Fmu
env = PlantEnv("pendubot", fmu_path={fmu_file("Pendubot")!r})
env.reset(seed=1)
env.close()
del env
gc.collect()
fmu = Fmu({fmu_file("Pendubot")!r})
try:
    fmu.instance("plain", q_spread=0.5)
except Exception as e:
    print("refused:", type(e).__name__)
"""
    child = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert child.returncode == 0, child.stderr[-2000:]
    assert "refused: FMICallException" in child.stdout
    assert "failure box" in child.stdout, "fmpy's default printer got the FMU's message"
