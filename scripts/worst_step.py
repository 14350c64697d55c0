"""The most work one learner step may do: every count that sets a step's work at its declared
maximum (Nc, Na, Nm 10 000 cycles, 16 hidden neurons, thresholds 0 so that no loop stops early),
timed through the native learner (tests/src/bin/learner_step) against a step of the defaults in
the same run; and the forward view's 10 passes over a 20 000-step trial at a failure. Prints
figures; asserts nothing (docs/robustness.md quotes them)."""

import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests/python"))
from conftest import learner_step_runner  # noqa: E402

run = learner_step_runner(release=True)


def timed(options, steps):
    start = time.perf_counter()
    run(options, steps)
    return time.perf_counter() - start


x = [0.05, -0.1, 0.02, 0.3, 0.0]
n = 20
startup = timed({}, [x])
default = (timed({}, [x] * 2000) - startup) / 2000
worst = {"n_hidden": 16, "Nc": 10000, "Na": 10000, "Nm": 10000, "Tc": 0.0, "Ta": 0.0, "Tm": 0.0, "biases": True}
figures = {"default_step_ms": 1000 * default}
for algorithm in ("adhdp", "hdp", "model_lqr"):
    for rule in ("gradient", "compare"):
        # model_lqr has no cycle counts: its step is about a default one, timed over as many steps.
        k = 2000 if algorithm == "model_lqr" else n
        t = (timed({**worst, "algorithm": algorithm, "actor_rule": rule}, [x] * k) - startup) / k
        figures[f"{algorithm}_{rule}_ms"] = 1000 * t
        print(f"{algorithm:9s} actor_rule = {rule:8s}: {1000 * t:7.3f} ms a step, {t / default:6.0f} x a default step")
trial = [x] * 20000 + [x[:4] + [-1.0]]
quick = {"n_hidden": 16, "Nc": 1, "Na": 1, "settle_steps": 0}
view = timed({**quick, "forward_view": True, "forward_view_passes": 10}, trial) - timed(quick, trial)
figures["forward_view_failure_ms"] = 1000 * view
print(f"forward view, 10 passes over a 20 000-step trial: {1000 * view:.0f} ms at the failure step")
print(json.dumps(figures))
