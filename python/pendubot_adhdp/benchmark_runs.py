"""The Table I runs of the benchmark (pendubot_adhdp.benchmark): the fmpy-coupled runs in parallel
processes, and the native runner's table on the same seeds."""

import json
import subprocess
import time
from multiprocessing import Pool

from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import HANDED, Fmu, hand_over
from pendubot_adhdp.paths import RUNNER


def _run_job(job):
    algorithm, seed, plant_start, ctrl_start, max_trials, success_steps, h, master = job
    t = time.perf_counter()
    r = coupled_run(
        HANDED["plant"],
        HANDED["ctrl"],
        seed,
        plant_start,
        ctrl_start,
        max_trials,
        success_steps,
        h,
        master=master,
    )
    r["algorithm"], r["wall_s"] = algorithm, time.perf_counter() - t
    return r


def play(jobs, workers, label, plant_path, ctrl_path, names):
    from tqdm import tqdm

    results, successes = [], 0
    # The workers use the FMUs unpacked here once, which are removed after the runs.
    with (
        Fmu(plant_path) as plant,
        Fmu(ctrl_path) as ctrl,
        Pool(workers, initializer=hand_over, initargs=(plant, ctrl)) as pool,
        tqdm(total=len(jobs), desc=label, unit="run", disable=None) as bar,
    ):
        for r in pool.imap_unordered(_run_job, jobs):
            results.append(r)
            successes += r["success"]
            bar.set_postfix(successes=successes)
            bar.update()
    return sorted(results, key=lambda r: (names.index(r["algorithm"]), r["seed"]))


def table_rows(lam, sets, config=None):
    """The rows the native runner's table plays for these settings: [(name, lambda)]."""
    args = [str(RUNNER), "rows", "--lambda", str(lam)] + (["--config", str(config)] if config else [])
    args += [a for s in sets for a in ("--set", s)]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return [(row["name"], row["lambda"]) for row in json.loads(out)]


def run_native(seeds, lam, sets, max_trials, success_steps, jobs, out, config=None):
    args = (
        [str(RUNNER), "table", "--runs", str(len(seeds)), "--first-seed", str(seeds[0]), "--lambda", str(lam)]
        + (["--config", str(config)] if config else [])
        + [
            "--jobs",
            str(jobs),
            "--out",
            str(out),
            "--quiet",
            "--set",
            f"max_trials={max_trials}",
            "--set",
            f"success_steps={success_steps}",
        ]
        + [a for s in sets for a in ("--set", s)]
    )
    t = time.perf_counter()
    subprocess.run(args, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t
    doc = json.loads((out / "table1.json").read_text())
    return {(c["name"], r["seed"]): r for c in doc["cells"] for r in c["runs"]}, wall
