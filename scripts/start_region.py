#!/usr/bin/env python3
"""How far from upright can the pendubot be brought back with |tau| <= 0.5 N.m?

Runs a continuous LQR design (python-control, Q = diag(10, 1, 10, 1), R = 1, on the FMU's
linearization, pendubot_adhdp.lqr) through dist/Pendubot.fmu from random start states, applied saturated
(clip(-Kx, +-0.5)) and bang-bang (0.5 sign(-Kx)), and prints the share of starts that stay in the
failure box for the whole horizon. The FMU draws the starts itself (q_spread, seed = start index),
so the table describes the plant's own start distribution. Used to choose the default q_spread.

    .venv/bin/python scripts/start_region.py [--starts 100] [--steps 1000]
"""

import argparse

import control
import numpy as np
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.lqr import linearize

STATE = ("q1", "dq1", "q2", "dq2")


def survives(plant, start, K, law, steps):
    """Whether the plant stays in the failure box for `steps` steps of 10 ms under `law`."""
    inst = plant.instance("start-region", **start)
    x_vr = [plant.vr(n) for n in STATE]
    ok = True
    for _ in range(steps):
        u = -K @ np.array(inst.slave.getReal(x_vr))
        inst.set("tau", float(np.clip(u, -0.5, 0.5)) if law == "sat" else (0.5 if u > 0 else -0.5))
        inst.step(0.01)
        if inst.get("failed"):
            ok = False
            break
    inst.close()
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu", default="dist/Pendubot.fmu")
    ap.add_argument("--starts", type=int, default=100)
    ap.add_argument("--steps", type=int, default=1000, help="horizon in 10 ms steps")
    ap.add_argument("--spreads", type=float, nargs="+", default=[0.25, 0.5, 1.0, 1.5, 2.0, 3.0], help="degrees")
    args = ap.parse_args()

    plant = Fmu(args.fmu)
    print(
        f"{'theta2':>7} {'q_spread':>9} {'saturated LQR':>14} {'bang-bang LQR':>14}   ({args.starts} starts, "
        f"{args.steps} steps)"
    )
    for theta2 in (0.0306, 0.0106):
        A, B = linearize(plant, plant_start={"theta2": theta2})
        K, _, _ = control.lqr(A, B, np.diag([10.0, 1.0, 10.0, 1.0]), np.array([[1.0]]))
        K = np.asarray(K).ravel()
        for spread in args.spreads:
            survived = {}
            for law in ("sat", "bang"):
                start = {"theta2": theta2, "q_spread": np.radians(spread), "reset_on_failure": False}
                survived[law] = sum(
                    survives(plant, {**start, "seed": seed}, K, law, args.steps) for seed in range(args.starts)
                )
            n = args.starts
            print(f"{theta2:7.4f} {spread:8.2f}° {survived['sat'] / n:14.0%} {survived['bang'] / n:14.0%}", flush=True)
    plant.close()


if __name__ == "__main__":
    main()
