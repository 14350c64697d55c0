#!/usr/bin/env python3
"""A straightforward NumPy implementation of one ADHDP network update cycle (critic and actor,
6 hidden neurons, bipolar sigmoid), timed as the baseline for the native learner.

    .venv/bin/python scripts/bench_numpy.py [--cycles 20000] [--json out.json]

The algorithm is the same as crates/learners's: forward pass, analytic gradient, weight update
(critic with per-layer renormalisation; actor through dJ/du)."""

import argparse
import json
import time

import numpy as np


def phi(z):
    y = np.tanh(0.5 * z)  # (1 - e^-z) / (1 + e^-z)
    return y, 0.5 * (1.0 - y * y)


def critic_cycle(V1, v2, x, u, lr, e_c):
    inp = np.append(x, u)
    g, dg = phi(V1 @ inp)
    j = v2 @ g
    dz = v2 * dg
    V1 -= lr * e_c * np.outer(dz, inp)
    v2 -= lr * e_c * g
    for w in (V1, v2):
        m = np.abs(w).max()
        if m > 1.5:
            w /= m
    return j


def actor_cycle(W1, w2, V1, v2, x, lr):
    h, dh = phi(W1 @ x)
    u, du = phi(w2 @ h)
    inp = np.append(x, u)
    g, dg = phi(V1 @ inp)
    j = v2 @ g
    dj_du = (v2 * dg) @ V1[:, 4]
    k = lr * j * dj_du * du
    W1 -= k * np.outer(w2 * dh, x)
    w2 -= k * h
    return j


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycles", type=int, default=20000)
    ap.add_argument("--json")
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    W1, w2 = rng.uniform(-1, 1, (6, 4)), rng.uniform(-1, 1, 6)
    V1, v2 = rng.uniform(-1, 1, (6, 5)), rng.uniform(-1, 1, 6)
    x = np.array([0.1, -0.2, 0.05, 0.3])
    t = time.perf_counter()
    for i in range(args.cycles):
        critic_cycle(V1, v2, x, 0.3, 1e-9, 1.0 + (i & 1))
    critic_us = (time.perf_counter() - t) / args.cycles * 1e6
    t = time.perf_counter()
    for _ in range(args.cycles):
        actor_cycle(W1, w2, V1, v2, x, 1e-9)
    actor_us = (time.perf_counter() - t) / args.cycles * 1e6
    print(f"numpy {np.__version__}: critic cycle {critic_us:.2f} µs, actor cycle {actor_us:.2f} µs")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"numpy": np.__version__, "critic_cycle_us": critic_us, "actor_cycle_us": actor_us}, f, indent=2)


if __name__ == "__main__":
    main()
