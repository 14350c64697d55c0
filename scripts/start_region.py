#!/usr/bin/env python3
"""How far from upright can the pendubot be brought back with |tau| <= 0.5 N.m?

Runs a continuous LQR design (python-control, Q = diag(10, 1, 10, 1), R = 1, on the analytic
linearization) through dist/Pendubot.fmu from random start states, applied saturated
(clip(-Kx, +-0.5)) and bang-bang (0.5 sign(-Kx)), and prints the share of starts that stay in the
failure box for the whole horizon. The FMU draws the starts itself (q_spread, seed = start index),
so the table describes the plant's own start distribution. Used to choose the default q_spread.

    .venv/bin/python scripts/start_region.py [--starts 100] [--steps 1000]
"""

import argparse
import shutil

import control
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def linearization(theta, g=9.81):
    t1, t2, t3, t4, t5 = theta
    D0 = np.array([[t1 + t2 + 2 * t3, t2 + t3], [t2 + t3, t2]])
    K = np.array([[(t4 + t5) * g, t5 * g], [t5 * g, t5 * g]])
    M = np.linalg.solve(D0, K)
    b = np.linalg.solve(D0, [1.0, 0.0])
    A = np.zeros((4, 4))
    A[0, 1] = A[2, 3] = 1.0
    A[1, [0, 2]], A[3, [0, 2]] = M[0], M[1]
    return A, np.array([[0.0], [b[0]], [0.0], [b[1]]])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu", default="dist/Pendubot.fmu")
    ap.add_argument("--starts", type=int, default=100)
    ap.add_argument("--steps", type=int, default=1000, help="horizon in 10 ms steps")
    ap.add_argument("--spreads", type=float, nargs="+", default=[0.25, 0.5, 1.0, 1.5, 2.0, 3.0], help="degrees")
    args = ap.parse_args()

    md = read_model_description(args.fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(args.fmu)
    x_vr = [vr[n] for n in ("q1", "dq1", "q2", "dq2")]
    print(
        f"{'theta2':>7} {'q_spread':>9} {'saturated LQR':>14} {'bang-bang LQR':>14}   ({args.starts} starts, "
        f"{args.steps} steps)"
    )
    for theta2 in (0.0306, 0.0106):
        theta = (0.0308, theta2, 0.0095, 0.2087, 0.0630)
        A, B = linearization(theta)
        K, _, _ = control.lqr(A, B, np.diag([10.0, 1.0, 10.0, 1.0]), np.array([[1.0]]))
        K = np.asarray(K).ravel()
        for spread in args.spreads:
            survived = {"sat": 0, "bang": 0}
            for law in survived:
                for seed in range(args.starts):
                    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier="Pendubot", instanceName="p")
                    fmu.instantiate()
                    fmu.setupExperiment(startTime=0.0)
                    fmu.enterInitializationMode()
                    fmu.setReal([vr["theta2"], vr["q_spread"]], [theta2, np.radians(spread)])
                    fmu.setInteger([vr["seed"]], [seed])
                    fmu.setBoolean([vr["reset_on_failure"]], [False])
                    fmu.exitInitializationMode()
                    ok, t = True, 0.0
                    for _ in range(args.steps):
                        u = -K @ np.array(fmu.getReal(x_vr))
                        tau = float(np.clip(u, -0.5, 0.5)) if law == "sat" else (0.5 if u > 0 else -0.5)
                        fmu.setReal([vr["tau"]], [tau])
                        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=0.01)
                        t += 0.01
                        if fmu.getBoolean([vr["failed"]])[0]:
                            ok = False
                            break
                    survived[law] += ok
                    fmu.terminate()
                    fmu.freeInstance()
            n = args.starts
            print(f"{theta2:7.4f} {spread:8.2f}° {survived['sat'] / n:14.0%} {survived['bang'] / n:14.0%}", flush=True)
    shutil.rmtree(unzip, ignore_errors=True)


if __name__ == "__main__":
    main()
