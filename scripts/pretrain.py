#!/usr/bin/env python3
"""The pretrained weights packed in ADHDPController.fmu (`pretrained = true`), regenerated from
seeds. Run it through scripts/pretrain.

1. Candidates: every run of seeds 0-99 that succeeds under the benchmark protocol with the
   defaults, for ADHDP (λ = 0) and ADHDP(λ = 0.85) (found with the native runner), trained again
   through the FMUs with fmpy; the weights at the end of the successful run are the candidate.
2. Selection: each candidate frozen (learning = false) from the selection starts, plant seeds
   1000-1099 of the benchmark's start distribution (1° spread); a start counts when the arm stays
   in the box for 60 s. The candidate with the most balanced starts is chosen (then the fewest
   training trials).
3. Held out: the chosen weights from plant seeds 2000-2199, which no candidate was trained or
   chosen on, through the packaged FMU with `pretrained = true, learning = false`.

Writes controller-fmu/resources/pretrained.json (rebuild with scripts/build to pack it) and
results/pretrain/pretrain.json with every candidate's figures."""

import argparse
import json
import shutil
import subprocess
import tempfile
from multiprocessing import Pool
from pathlib import Path

from harness.cosim import coupled_run
from harness.fmu import DIST, ROOT, Fmu
from harness.params import native_run
from harness.report import wilson

RUNNER = ROOT / "target" / "release" / "adhdp-run"
OUT = ROOT / "results" / "pretrain"
PACKED = ROOT / "controller-fmu" / "resources" / "pretrained-adhdp.json"
SELECTION = range(1000, 1100)
HELD_OUT = range(2000, 2200)
BALANCE_STEPS = 6000  # 60 s at 10 ms

_w = {}


def _init():
    _w["plant"], _w["ctrl"] = Fmu(DIST / "Pendubot.fmu"), Fmu(DIST / "ADHDPController.fmu")


def balanced(job):
    """Whether the frozen controller holds the plant started from `start` for 60 s: from a
    weights file (a private copy, since terminating saves it) or from the packaged weights."""
    weights, start = job
    ctrl_start = {"learning": False}
    with tempfile.TemporaryDirectory() as tmp:
        if weights == "packaged":
            ctrl_start["pretrained"] = True
        else:
            ctrl_start["weights_file"] = shutil.copy(weights, Path(tmp) / "w.json")
        r = coupled_run(_w["plant"], _w["ctrl"], start, {}, ctrl_start, max_trials=1, success_steps=BALANCE_STEPS)
    return r["success"]


def successful_seeds(lam, seeds):
    out = []
    for seed in seeds:
        r = native_run(seed, [f"lambda={lam}"], runner=RUNNER)
        if r["success"]:
            out.append((seed, r["trials"]))
    return out


def rate(pool, weights, starts):
    hits = pool.map(balanced, [(weights, s) for s in starts])
    return sum(hits), len(hits)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=100, help="training seeds 0 .. N-1")
    ap.add_argument("--jobs", type=int, default=None)
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    plant, ctrl = Fmu(DIST / "Pendubot.fmu"), Fmu(DIST / "ADHDPController.fmu")
    candidates = []
    for lam in (0.0, 0.85):
        for seed, trials in successful_seeds(lam, range(args.seeds)):
            path = OUT / f"candidate-lambda{lam}-seed{seed}.json"
            path.unlink(missing_ok=True)
            r = coupled_run(plant, ctrl, seed, {}, {"lambda": lam, "weights_file": str(path)})
            assert r["success"] and r["trials"] == trials, f"seed {seed}: the FMUs disagree with the native runner"
            candidates.append({"lambda": lam, "seed": seed, "trials": trials, "weights": str(path.relative_to(ROOT))})
            print(f"candidate λ = {lam}, seed {seed}: trained in {trials} trials", flush=True)
    plant.close()
    ctrl.close()
    if not candidates:
        raise SystemExit("pretrain: no training run succeeded; nothing to pack")
    with Pool(args.jobs, initializer=_init) as pool:
        for c in candidates:
            c["selection_balanced"], c["selection_starts"] = rate(pool, ROOT / c["weights"], SELECTION)
            print(
                f"  λ = {c['lambda']}, seed {c['seed']}: {c['selection_balanced']}/{c['selection_starts']} selection "
                "starts balanced for 60 s",
                flush=True,
            )
        chosen = max(candidates, key=lambda c: (c["selection_balanced"], -c["trials"]))
        PACKED.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / chosen["weights"], PACKED)
        # The held-out rate through the FMU as shipped: rebuild so that it packs the new weights.
        subprocess.run([str(ROOT / "scripts" / "build")], check=True, stdout=subprocess.DEVNULL)
    with Pool(args.jobs, initializer=_init) as pool:
        hits, n = rate(pool, "packaged", HELD_OUT)
    lo, hi = wilson(hits, n)
    report = {
        "candidates": candidates,
        "chosen": chosen,
        "selection_starts": [SELECTION[0], SELECTION[-1]],
        "held_out_starts": [HELD_OUT[0], HELD_OUT[-1]],
        "held_out_balanced": hits,
        "held_out_total": n,
        "held_out_rate": hits / n,
        "held_out_ci95": [lo, hi],
        "balance_seconds": BALANCE_STEPS * 0.01,
    }
    (OUT / "pretrain.json").write_text(json.dumps(report, indent=1))
    print(
        f"chosen: λ = {chosen['lambda']}, seed {chosen['seed']} "
        f"({chosen['selection_balanced']}/{chosen['selection_starts']} selection starts)"
    )
    print(
        f"held out (plant seeds {HELD_OUT[0]}-{HELD_OUT[-1]}), packaged FMU, pretrained = true, learning = false: "
        f"{hits}/{n} = {100 * hits / n:.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] balanced for 60 s"
    )
    print(f"wrote {PACKED.relative_to(ROOT)} and {(OUT / 'pretrain.json').relative_to(ROOT)}")


if __name__ == "__main__":
    main()
