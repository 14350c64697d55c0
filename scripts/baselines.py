#!/usr/bin/env python3
"""The learners a reinforcement-learning user would pick instead, through the Gymnasium
environments of the plant FMUs (pendubot_adhdp.envs), under the paper's protocol: one trial is one
episode, a run succeeds when an episode lasts 6000 steps (truncated), and fails after
--max-trials episodes (300). Run k plays seed first_seed + k: the environment is reset with it
(so the trial starts are the FMU's seeded stream, as for every learner of "Learners side by
side") and the method's own random numbers are seeded with it.

  cem   the cross-entropy method over linear switching surfaces tau = tau_max sign(w . x / s),
        s the learner's input scale (40 deg, 4 pi / 3 rad/s, 12 deg, 4 pi / 3 rad/s): each
        candidate w plays one episode and scores its length; after a population, the mean and
        spread of w move to the elite's (the spread kept above sigma_floor). `--search` screens a
        grid of population, elite fraction and initial spread on seeds 0-99 of the printed plant
        and keeps the best for the runs (results/baselines/cem-search.json). The policy depends
        on the direction of w only, so the initial spread matters only against the floor.
  dqn   stable-baselines3's DQN with RL Zoo's tuned CartPole-v1 hyperparameters (DQN_ZOO below),
        trained online until the episode budget is spent or an episode succeeds. Needs torch and
        stable-baselines3: scripts/baselines dqn runs it in .venv-baselines.

Writes results/baselines/<method>-<plant>-<max_trials>.json (every run, its summary and the
settings); scripts/learners reads the 300-trial files into the "Learners side by side" table, and
runs with a larger --max-trials give the budget a method needs (the table's note)."""

import argparse
import json
import math
import multiprocessing as mp
import os
import time
from pathlib import Path

import numpy as np
from pendubot_adhdp.paths import ROOT
from pendubot_adhdp.report import summarize

OUT = ROOT / "results" / "baselines"
PLANTS = ("pendubot", "pendubot_lab")
SPEED_SCALE = 4 * math.pi / 3
INPUT_SCALE = np.array([math.radians(40), SPEED_SCALE, math.radians(12), SPEED_SCALE])

# The cross-entropy method's choices; --search screens CEM_GRID on seeds 0-99 of the printed plant.
CEM_DEFAULT = {"population": 20, "elite_fraction": 0.2, "sigma0": 1.0, "sigma_floor": 0.05}
CEM_GRID = {"population": (10, 20, 50), "elite_fraction": (0.1, 0.2, 0.4), "sigma0": (0.3, 1.0, 3.0)}

# RL Baselines3 Zoo's tuned DQN for CartPole-v1 (hyperparams/dqn.yml), the setting a user starts
# from; its exploration schedule is over the first `exploration_steps` environment steps
# (the Zoo's 16 % of 5e4 steps), since a run here ends on an episode count, not a step count.
DQN_ZOO = {
    "learning_rate": 2.3e-3,
    "batch_size": 64,
    "buffer_size": 100_000,
    "learning_starts": 1000,
    "gamma": 0.99,
    "target_update_interval": 10,
    "train_freq": 256,
    "gradient_steps": 128,
    "exploration_final_eps": 0.04,
    "exploration_steps": 8000,
    "net_arch": [256, 256],
}


def make_env(plant, success_steps):
    from pendubot_adhdp.envs import PlantEnv

    return PlantEnv(plant, success_steps=success_steps)


def cem_run(plant, seed, max_trials, success_steps, settings):
    """One run of the cross-entropy method: its trial lengths until success or the budget."""
    env = make_env(plant, success_steps)
    rng = np.random.default_rng(seed)
    pop, sigma_floor = settings["population"], settings["sigma_floor"]
    elite = max(1, round(settings["elite_fraction"] * pop))
    mean, sigma = np.zeros(4), np.full(4, settings["sigma0"])
    lengths, success = [], False
    obs, _ = env.reset(seed=seed)
    try:
        while not success and len(lengths) < max_trials:
            candidates = mean + sigma * rng.standard_normal((pop, 4))
            scores = []
            for w in candidates:
                if len(lengths) == max_trials:
                    break
                w_scaled = w / INPUT_SCALE
                steps = 0
                while True:
                    obs, _, terminated, truncated, _ = env.step(1 if w_scaled @ obs > 0.0 else 0)
                    steps += 1
                    if terminated or truncated:
                        break
                lengths.append(steps)
                scores.append(steps)
                if truncated:
                    success = True
                    break
                obs, _ = env.reset()
            if success or len(scores) < pop:
                break
            best = candidates[np.argsort(scores, kind="stable")[-elite:]]
            mean, sigma = best.mean(axis=0), np.maximum(best.std(axis=0), sigma_floor)
    finally:
        env.close()
    return {"seed": seed, "success": success, "trials": len(lengths), "steps": sum(lengths), "trial_lengths": lengths}


def _episode_budget(max_trials):
    """A stable-baselines3 callback that stops training at the episode budget or at the first
    successful episode, recording each episode's length (imported late: torch lives in its own
    environment)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class EpisodeBudget(BaseCallback):
        def __init__(self):
            super().__init__()
            self.lengths, self.success = [], False

        def _on_step(self):
            for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
                if done:
                    self.lengths.append(info["trial_steps"])
                    self.success = self.success or bool(info.get("TimeLimit.truncated", False))
            return not self.success and len(self.lengths) < max_trials

    return EpisodeBudget()


def dqn_run(plant, seed, max_trials, success_steps, settings):
    """One DQN run (stable-baselines3), seeded, on one core."""
    import torch
    from stable_baselines3 import DQN

    torch.set_num_threads(1)
    env = make_env(plant, success_steps)  # DQN's seed resets it to the FMU's stream of that seed
    s = dict(settings)
    exploration_steps, final_eps, arch = s.pop("exploration_steps"), s["exploration_final_eps"], s.pop("net_arch")
    total = max_trials * success_steps  # an upper bound: the callback ends the run first
    model = DQN("MlpPolicy", env, seed=seed, policy_kwargs={"net_arch": arch}, verbose=0, device="cpu", **s)
    # Exploration over the first exploration_steps steps, whatever the bound on the run's steps.
    model.exploration_schedule = lambda progress: max(
        final_eps, 1.0 - (1.0 - final_eps) * (1.0 - progress) * total / exploration_steps
    )
    budget = _episode_budget(max_trials)
    try:
        model.learn(total_timesteps=total, callback=budget)
    finally:
        env.close()
    lengths = budget.lengths
    return {
        "seed": seed,
        "success": budget.success,
        "trials": len(lengths),
        "steps": sum(lengths),
        "trial_lengths": lengths,
    }


METHODS = {"cem": (cem_run, CEM_DEFAULT), "dqn": (dqn_run, DQN_ZOO)}


def _one(task):
    method, plant, seed, max_trials, success_steps, settings = task
    t = time.perf_counter()
    run = METHODS[method][0](plant, seed, max_trials, success_steps, settings)
    return {**run, "wall_s": time.perf_counter() - t}


def play(method, plant, seeds, max_trials, success_steps, settings, jobs, desc):
    from tqdm import tqdm

    tasks = [(method, plant, s, max_trials, success_steps, settings) for s in seeds]
    with mp.get_context("spawn").Pool(jobs) as pool:
        runs = list(tqdm(pool.imap(_one, tasks), total=len(tasks), desc=desc, unit="run"))
    return sorted(runs, key=lambda r: r["seed"])


def search_cem(args):
    """Screens CEM_GRID on seeds 0-99 of the printed plant (300 trials); the best by successes,
    then by the mean trial length, is returned."""
    import itertools

    screened = []
    keys = list(CEM_GRID)
    for values in itertools.product(*(CEM_GRID[k] for k in keys)):
        settings = {**CEM_DEFAULT, **dict(zip(keys, values, strict=True))}
        runs = play("cem", "pendubot", range(100), 300, args.success_steps, settings, args.jobs, f"screen {values}")
        mean_len = float(np.mean([np.mean(r["trial_lengths"]) for r in runs]))
        screened.append({"settings": settings, **summarize(runs), "mean_trial_length": mean_len})
    screened.sort(key=lambda c: (c["successes"], c["mean_trial_length"]), reverse=True)
    return screened


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("method", choices=sorted(METHODS))
    ap.add_argument("--plants", nargs="+", choices=PLANTS, default=list(PLANTS))
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--first-seed", type=int, default=100, help="run k plays seed first_seed + k (default 100)")
    ap.add_argument("--max-trials", type=int, default=300, help="the episode budget of a run (default 300)")
    ap.add_argument("--success-steps", type=int, default=6000)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="processes (each on one core)")
    ap.add_argument("--search", action="store_true", help="cem: screen CEM_GRID on seeds 0-99 first")
    ap.add_argument("--out", type=Path, default=OUT)
    return ap.parse_args()


def main():
    args = parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    settings = dict(METHODS[args.method][1])
    screened = None
    if args.search:
        if args.method != "cem":
            raise SystemExit("--search screens the cross-entropy method's grid only")
        screened = search_cem(args)
        settings = screened[0]["settings"]
        (args.out / "cem-search.json").write_text(json.dumps(screened, indent=1))
        print("screen (seeds 0-99, printed pendubot, 300 trials), best first:")
        for c in screened[:5]:
            print(f"  {c['settings']}: {c['successes']}/100, mean trial {c['mean_trial_length']:.1f} steps")
    elif args.method == "cem" and (args.out / "cem-search.json").exists():
        settings = json.loads((args.out / "cem-search.json").read_text())[0]["settings"]
    seeds = range(args.first_seed, args.first_seed + args.runs)
    for plant in args.plants:
        runs = play(args.method, plant, seeds, args.max_trials, args.success_steps, settings, args.jobs, plant)
        summary = summarize(runs)
        doc = {
            "method": args.method,
            "plant": plant,
            "settings": settings,
            "seeds": [seeds.start, seeds.stop - 1],
            "max_trials": args.max_trials,
            "success_steps": args.success_steps,
            "summary": summary,
            "wall_ms_per_run": 1000 * float(np.mean([r["wall_s"] for r in runs])),
            "runs": runs,
        }
        path = args.out / f"{args.method}-{plant}-{args.max_trials}.json"
        path.write_text(json.dumps(doc))
        k, n = summary["successes"], summary["runs"]
        print(f"{args.method} on {plant}: {k}/{n} succeeded within {args.max_trials} trials; wrote {path}")


if __name__ == "__main__":
    main()
