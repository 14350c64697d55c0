"""scripts/baselines.py's cross-entropy method through the Gymnasium environment: seeded runs
repeat exactly, the episode budget is the run's trial count, and a run's episodes are the plant
FMU's seeded trials (DQN needs torch, which scripts/test does not install)."""

import sys

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import baselines  # noqa: E402


def test_cem_runs_repeat_from_their_seed_and_keep_the_budget():
    settings = {**baselines.CEM_DEFAULT, "population": 5}
    first = baselines.cem_run("pendubot", 3, 12, 6000, settings)
    again = baselines.cem_run("pendubot", 3, 12, 6000, settings)
    other = baselines.cem_run("pendubot", 4, 12, 6000, settings)
    assert first == again
    assert first["trial_lengths"] != other["trial_lengths"]
    assert (first["trials"], first["success"]) == (12, False)
    assert first["steps"] == sum(first["trial_lengths"]) and min(first["trial_lengths"]) >= 1


def test_a_cem_run_succeeds_at_an_episode_of_success_steps():
    run = baselines.cem_run("pendubot_lab", 0, 300, 20, {**baselines.CEM_DEFAULT, "population": 4})
    assert run["success"] and run["trial_lengths"][-1] == 20
    assert all(n < 20 for n in run["trial_lengths"][:-1])
