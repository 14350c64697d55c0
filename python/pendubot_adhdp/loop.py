"""A Gauss-Seidel master for any plant FMU and the controller packaged for its interface file
(docs/own-plant.md), for plants that do not restart themselves: the plant is initialized afresh
for each trial (fmi2Reset / fmi3Reset, then initialization, with the seed `trial_seed(seed, k)`
where it has a `seed` parameter), the controller runs on across trials and learns.

    at each communication point t:
        x(t), failure(t)     <- plant outputs (the file's states and failure input; with
                                failure.source = "box" failure(t) is the controller's
                                output `failed`, its box on x(t))
        controller inputs    <- x(t), failure(t)
        controller.doStep(t, h)
        if failure(t): the trial ends; the plant is initialized for the next one
        else: plant actuators <- controller actuators; plant.doStep(t, h)

A run ends after `max_trials` failed trials, or at a trial of `success_steps` steps (a success)."""

import multiprocessing
import os
from functools import partial

from .handle import HANDED, Fmu, hand_over
from .interface_file import failure_signal, read_interface


def trial_seed(seed, k):
    """The plant's seed for trial k (1, 2, ...) of the run with `seed`."""
    return seed * 1000 + k


def interface_run(interface, plant_fmu: Fmu, ctrl_fmu: Fmu, seed, max_trials=10, success_steps=3000, plant_start=None):
    """One run; returns {"seed", "success", "trials", "trial_lengths"}."""
    spec = read_interface(interface)
    states = [s["name"] for s in spec["states"]]
    actuators = [a["name"] for a in spec["actuators"]]
    source, failure_input = failure_signal(spec)
    h = float(spec["plant"]["sample_period"])
    has_seed = "seed" in plant_fmu.vars
    start = lambda k: {**(plant_start or {}), **({"seed": trial_seed(seed, k)} if has_seed else {})}  # noqa: E731
    plant = plant_fmu.instance("plant", **start(1))
    ctrl = ctrl_fmu.instance("controller", seed=seed)
    lengths, steps, success = [], 0, False
    try:
        while True:
            x = [plant.get(n) for n in states]
            for n, v in zip(states, x, strict=True):
                ctrl.set(n, v)
            if source == "box":
                # The controller's own box says whether this state failed.
                failed = bool(ctrl.get("failed"))
            else:
                signal = plant.get(failure_input)
                failed = signal < 0.0 if source == "reward" else bool(signal)
                ctrl.set(failure_input, signal)
            ctrl.step(h)
            if failed:
                lengths.append(steps)
                if len(lengths) >= max_trials:
                    break
                plant.initialize(start(len(lengths) + 1))
                steps = 0
                continue
            for n in actuators:
                plant.set(n, ctrl.get(n))
            plant.step(h)
            steps += 1
            if steps >= success_steps:
                lengths.append(steps)
                success = True
                break
    finally:
        plant.close()
        ctrl.close()
    return {"seed": seed, "success": success, "trials": len(lengths), "trial_lengths": lengths}


def _run_in_worker(interface, options, seed):
    return interface_run(interface, HANDED["plant"], HANDED["ctrl"], seed, **options)


def interface_runs(interface, plant_fmu: Fmu, ctrl_fmu: Fmu, seeds, jobs=None, **options):
    """`interface_run` for each of `seeds`, in `jobs` processes (default: every core), in the
    order of `seeds`; `options` are interface_run's (max_trials, success_steps, plant_start).

    The runs are independent and seeded, so the results are those of the runs one after another,
    for any `jobs`. The processes use the FMUs as unpacked here. Where the platform starts
    processes by spawning them (Windows, macOS), call this from under `if __name__ == "__main__":`."""
    seeds = list(seeds)
    jobs = min(jobs or os.cpu_count() or 1, len(seeds))
    if jobs <= 1:
        return [interface_run(interface, plant_fmu, ctrl_fmu, s, **options) for s in seeds]
    run = partial(_run_in_worker, str(interface), options)
    with multiprocessing.Pool(jobs, initializer=hand_over, initargs=(plant_fmu, ctrl_fmu)) as pool:
        return pool.map(run, seeds, chunksize=1)
