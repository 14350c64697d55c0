"""The step cost of a packaged controller against ADHDPController.fmu running the same algorithm,
measured in the same process on the same inputs: a recorded closed-loop trajectory of the
pendubot (plant states and rewards of seed 0) is fed to each controller instance through its FMI
2.0 functions (set inputs, doStep, get tau), interleaved over several repeats. Prints the
microseconds per step and the ratio packaged / ADHDPController for each algorithm; writes JSON
with --json. Asserts nothing: the machines are shared."""

import argparse
import ctypes
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from pendubot_adhdp.cosim import coupled_run  # noqa: E402
from pendubot_adhdp.handle import Fmu, refs  # noqa: E402
from pendubot_adhdp.paths import RUNNER  # noqa: E402

ALGORITHMS = {"adhdp": 0, "hdp": 1, "model_lqr": 2}
INPUTS = ("q1", "dq1", "q2", "dq2", "r")


def trajectory(steps):
    """Plant outputs (q1, dq1, q2, dq2, r) of the pendubot under ADHDP, seed 0, with failures."""
    plant, ctrl = Fmu(str(ROOT / "dist/Pendubot.fmu")), Fmu(str(ROOT / "dist/ADHDPController.fmu"))
    try:
        run = coupled_run(plant, ctrl, 0, max_trials=1, success_steps=steps, record_trial=1)
    finally:
        plant.close()
        ctrl.close()
    rows = [(*x, 0.0) for x in run["trajectory"]]
    # Repeat the recorded trial with a failure after each copy, to the wanted length.
    out = []
    while len(out) < steps:
        out.extend(rows)
        out[-1] = (*out[-1][:4], -1.0)
    return out[:steps]


def per_step_us(fmu, start, rows):
    inst = fmu.instance("controller", **start)
    try:
        get_real, set_real, _, do_step = inst.calls()
        c = ctypes.c_void_p(inst.component)
        x_in, tau_out = refs(*(fmu.vr(n) for n in INPUTS)), refs(fmu.vr("tau"))
        x, tau = (ctypes.c_double * 5)(), (ctypes.c_double * 1)()
        five, one, true, h = ctypes.c_size_t(5), ctypes.c_size_t(1), ctypes.c_int(1), ctypes.c_double(0.01)
        t0 = time.perf_counter()
        for k, row in enumerate(rows):
            x[:] = row
            set_real(c, x_in, five, x)
            do_step(c, ctypes.c_double(k * 0.01), h, true)
            get_real(c, tau_out, one, tau)
        return (time.perf_counter() - t0) / len(rows) * 1e6
    finally:
        inst.close()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json")
    args = ap.parse_args()
    rows = trajectory(args.steps)
    runner = RUNNER
    base = Fmu(str(ROOT / "dist/ADHDPController.fmu"))
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for algorithm, code in ALGORITHMS.items():
            interface = Path(tmp) / f"{algorithm}.toml"
            text = (ROOT / "interfaces/pendubot.toml").read_text()
            interface.write_text(text.replace('algorithm = "model_lqr"', f'algorithm = "{algorithm}"'))
            out = Path(tmp) / algorithm
            subprocess.run([runner, "package", interface, "--out", out], check=True, capture_output=True)
            packaged = Fmu(str(out / "PendubotController.fmu"))
            times = {"ADHDPController": [], "packaged": []}
            for _ in range(args.repeats):
                times["ADHDPController"].append(per_step_us(base, {"algorithm": code}, rows))
                times["packaged"].append(per_step_us(packaged, {}, rows))
            packaged.close()
            med = {k: statistics.median(v) for k, v in times.items()}
            ratio = med["packaged"] / med["ADHDPController"]
            results[algorithm] = {**{f"{k}_us": v for k, v in med.items()}, "ratio": ratio, "samples": times}
            print(
                f"{algorithm:9s}: ADHDPController {med['ADHDPController']:7.2f} us/step, packaged "
                f"{med['packaged']:7.2f} us/step, ratio {ratio:.3f} (median of {args.repeats}, {args.steps} steps)"
            )
    base.close()
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
