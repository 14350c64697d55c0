"""The benchmark's speed figures (pendubot_adhdp.benchmark): the fmpy master's time per coupled
step against the native runner's on the same seeds, and the cost of the ctypes calls a step makes."""

import time

from pendubot_adhdp.benchmark_runs import run_native
from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import Fmu, reals, refs
from pendubot_adhdp.paths import DIST, results_dir


def raw_ctypes_cost(n=200_000):
    """µs for the 6 ctypes calls a coupled step makes, made the master's way, each to a trivial
    FMU function (fmi2GetReal of one value)."""
    import ctypes

    plant = Fmu(DIST / "Pendubot.fmu")
    inst = plant.instance("probe")
    get = ctypes.CDLL(inst.slave.dll._name).fmi2GetReal
    vr, buf, c, one = refs(plant.vr("q1")), reals(1), ctypes.c_void_p(inst.component), ctypes.c_size_t(1)
    t = time.perf_counter()
    for _ in range(n):
        get(c, vr, one, buf)
        get(c, vr, one, buf)
        get(c, vr, one, buf)
        get(c, vr, one, buf)
        get(c, vr, one, buf)
        get(c, vr, one, buf)
    us = (time.perf_counter() - t) / n * 1e6
    inst.close()
    plant.close()
    return us


def master_overhead(seeds, lam, rows, plant_start, ctrl_start, sets, max_trials, success_steps, setup):
    """Single process, same seeds: fmpy-coupled vs native time per coupled step."""
    plant, ctrl = Fmu(setup["plant_fmu"]), Fmu(setup["ctrl_fmu"])
    steps, t = 0, time.perf_counter()
    for _, algo_lambda in rows:
        for seed in seeds:
            r = coupled_run(
                plant,
                ctrl,
                seed,
                plant_start,
                {**ctrl_start, "lambda": algo_lambda},
                max_trials,
                success_steps,
                setup["h"],
            )
            steps += r["steps"]
    fmpy_s = time.perf_counter() - t
    plant.close()
    ctrl.close()
    out = results_dir("native-overhead")
    _, native_s = run_native(seeds, lam, sets, max_trials, success_steps, 1, out, setup["config"])
    return {
        "seeds": seeds,
        "steps": steps,
        "fmpy_us_per_step": fmpy_s / steps * 1e6,
        "native_us_per_step": native_s / steps * 1e6,
        "overhead_us_per_step": (fmpy_s - native_s) / steps * 1e6,
    }
