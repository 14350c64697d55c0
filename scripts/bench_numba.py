#!/usr/bin/env python3
"""A numba implementation of the same ADHDP update cycles as scripts/bench_numpy.py and
`adhdp-run bench` (critic and actor, 6 hidden neurons, bipolar sigmoid): scalar loops compiled
with @njit, no allocation in a cycle, `math.tanh`, and the timing loop itself compiled, as the
native one is. The compiled peer for the native learner.

    .venv/bin/python scripts/bench_numba.py [--cycles 2000000] [--json out.json]"""

import argparse
import json
import time

import numba
import numpy as np
from numba import njit

H = 6


@njit(cache=False, fastmath=False)
def critic_cycles(V1, v2, x, u, lr, n):
    inp = np.empty(5)
    g = np.empty(H)
    dg = np.empty(H)
    j = 0.0
    for i in range(n):
        for k in range(4):
            inp[k] = x[k]
        inp[4] = u
        j = 0.0
        for r in range(H):
            z = 0.0
            for c in range(5):
                z += V1[r, c] * inp[c]
            y = np.tanh(0.5 * z)
            g[r] = y
            dg[r] = 0.5 * (1.0 - y * y)
            j += v2[r] * y
        e_c = 1.0 + (i & 1)
        k = -lr * (j + e_c)
        m1 = 0.0
        for r in range(H):
            dz = v2[r] * dg[r]
            for c in range(5):
                V1[r, c] += k * dz * inp[c]
                m1 = max(m1, abs(V1[r, c]))
        m2 = 0.0
        for r in range(H):
            v2[r] += k * g[r]
            m2 = max(m2, abs(v2[r]))
        if m1 > 1.5:
            V1 /= m1
        if m2 > 1.5:
            v2 /= m2
    return j


@njit(cache=False, fastmath=False)
def actor_cycles(W1, w2, V1, v2, x, lr, n):
    h = np.empty(H)
    dh = np.empty(H)
    j = 0.0
    for _ in range(n):
        a = 0.0
        for r in range(H):
            z = 0.0
            for c in range(4):
                z += W1[r, c] * x[c]
            y = np.tanh(0.5 * z)
            h[r] = y
            dh[r] = 0.5 * (1.0 - y * y)
            a += w2[r] * y
        u = np.tanh(0.5 * a)
        du = 0.5 * (1.0 - u * u)
        j = 0.0
        dj_du = 0.0
        for r in range(H):
            z = V1[r, 4] * u
            for c in range(4):
                z += V1[r, c] * x[c]
            y = np.tanh(0.5 * z)
            j += v2[r] * y
            dj_du += v2[r] * 0.5 * (1.0 - y * y) * V1[r, 4]
        k = lr * j * dj_du * du
        for r in range(H):
            d = w2[r] * dh[r]
            for c in range(4):
                W1[r, c] -= k * d * x[c]
            w2[r] -= k * h[r]
    return j


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cycles", type=int, default=2_000_000)
    ap.add_argument("--json")
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    W1, w2 = rng.uniform(-1, 1, (H, 4)), rng.uniform(-1, 1, H)
    V1, v2 = rng.uniform(-1, 1, (H, 5)), rng.uniform(-1, 1, H)
    x = np.array([0.1, -0.2, 0.05, 0.3])
    critic_cycles(V1.copy(), v2.copy(), x, 0.3, 1e-9, 10)  # compile outside the timing
    actor_cycles(W1.copy(), w2.copy(), V1.copy(), v2.copy(), x, 1e-9, 10)
    t = time.perf_counter()
    critic_cycles(V1, v2, x, 0.3, 1e-9, args.cycles)
    critic_ns = (time.perf_counter() - t) / args.cycles * 1e9
    t = time.perf_counter()
    actor_cycles(W1, w2, V1, v2, x, 1e-9, args.cycles)
    actor_ns = (time.perf_counter() - t) / args.cycles * 1e9
    print(f"numba {numba.__version__}: critic cycle {critic_ns:.0f} ns, actor cycle {actor_ns:.0f} ns")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(
                {"numba": numba.__version__, "critic_cycle_ns": critic_ns, "actor_cycle_ns": actor_ns}, f, indent=2
            )


if __name__ == "__main__":
    main()
