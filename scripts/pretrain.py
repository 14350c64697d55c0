#!/usr/bin/env python3
"""The pretrained weights packed in ADHDPController.fmu (`pretrained = true`), one file per
algorithm, regenerated from seeds. Run it through scripts/pretrain.

For each algorithm (adhdp, hdp, model_lqr):

1. Candidates: the runs of seeds 0-99 that succeed under the benchmark protocol with the defaults
   (adhdp and hdp at λ = 0 and λ = 0.85; model_lqr, which has no λ, its first --lqr-candidates
   successful seeds), found with the native runner and trained again through the FMUs with fmpy;
   what was learned at the end of the successful run is the candidate. An algorithm none of whose
   runs succeeds has no candidate, and no pretrained file.
2. Selection: each candidate frozen (learning = false) from the selection starts, plant seeds
   1000-1099 of the benchmark's start distribution (1° spread), played by the native runner from
   the candidate's weights file; a start counts when the arm stays in the box for 60 s. The
   candidate with the most balanced starts is chosen (then the fewest training trials).
3. Held out: the chosen weights from plant seeds 2000-2199, which no candidate was trained or
   chosen on, through the packaged FMU with `pretrained = true`: frozen (learning = false) for
   60 s, and learning (learning = true, the default) under the benchmark protocol — a run that
   balances its first trial for 60 s is one that kept the pendubot up; one that fails is given up
   to 300 trials to balance again. For adhdp also with settle_steps = 0, without the rule that
   holds a settled actor still.

Writes controller-fmu/resources/pretrained-<algorithm>.json (rebuild with scripts/build to pack
it) and results/pretrain/pretrain.json with every candidate's figures."""

import argparse
import json
import shutil
import subprocess
import tempfile
from multiprocessing import Pool
from pathlib import Path

from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import HANDED, Fmu, hand_over
from pendubot_adhdp.params import choices, native_run
from pendubot_adhdp.paths import DIST, ROOT, RUNNER
from pendubot_adhdp.report import wilson

OUT = ROOT / "results" / "pretrain"
RESOURCES = ROOT / "controller-fmu" / "resources"
SELECTION = range(1000, 1100)
HELD_OUT = range(2000, 2200)
BALANCE_STEPS = 6000  # 60 s at 10 ms
ALGORITHMS = {"adhdp": (0.0, 0.85), "hdp": (0.0, 0.85), "model_lqr": (None,)}


def held_out_run(job):
    """The packaged weights of `algorithm` from plant seed `start` through the FMUs: frozen for
    60 s (max_trials 1), or learning under the benchmark protocol (300 trials)."""
    algorithm, start, learning, extra = job
    ctrl_start = {"algorithm": algorithm, "pretrained": True, "learning": learning, **extra}
    max_trials = 300 if learning else 1
    plant, ctrl = HANDED["plant"], HANDED["ctrl"]
    r = coupled_run(plant, ctrl, start, {}, ctrl_start, max_trials=max_trials, success_steps=BALANCE_STEPS)
    return {"start": start, "success": r["success"], "trials": r["trials"]}


def successful_seeds(algorithm, lam, seeds):
    out = []
    sets = [f"algorithm={algorithm}"] + ([f"lambda={lam}"] if lam is not None else [])
    for seed in seeds:
        r = native_run(seed, sets, runner=RUNNER)
        if r["success"]:
            out.append((seed, r["trials"]))
    return out


def frozen_score(algorithm, weights, starts):
    """Starts of `starts` the frozen weights balance for 60 s, by the native runner."""
    with tempfile.TemporaryDirectory() as tmp:
        args = [str(RUNNER), "table", "--runs", str(len(starts)), "--first-seed", str(starts[0]), "--quiet"]
        args += ["--out", tmp]
        for s in (f"algorithm={algorithm}", f"weights_file={weights}", "learning=false", "max_trials=1"):
            args += ["--set", s]
        subprocess.run(args, check=True, capture_output=True)
        cells = json.loads((Path(tmp) / "table1.json").read_text())["cells"]
    return cells[-1]["summary"]["successes"]


def candidates(algorithm, lam, args, plant, ctrl):
    """The candidates of one algorithm and λ: trained through the FMUs, each saved to its file."""
    found = successful_seeds(algorithm, lam, range(args.seeds))
    if lam is None:
        found = found[: args.lqr_candidates]
    code = choices(ctrl.vars["algorithm"])[algorithm]
    out = []
    for seed, trials in found:
        path = OUT / f"candidate-{algorithm}-lambda{lam}-seed{seed}.json"
        path.unlink(missing_ok=True)
        ctrl_start = {"algorithm": code, "weights_file": str(path), **({"lambda": lam} if lam is not None else {})}
        r = coupled_run(plant, ctrl, seed, {}, ctrl_start)
        assert r["success"] and r["trials"] == trials, f"seed {seed}: the FMUs disagree with the native runner"
        out.append({"lambda": lam, "seed": seed, "trials": trials, "weights": str(path.relative_to(ROOT))})
        print(f"candidate {algorithm}, λ = {lam}, seed {seed}: trained in {trials} trials", flush=True)
    return out


def rate(results):
    hits = sum(r["success"] and r["trials"] == 1 for r in results)
    lo, hi = wilson(hits, len(results))
    return {"balanced_first_60_s": hits, "runs": len(results), "rate": hits / len(results), "ci95": [lo, hi]}


def held_out(pool, algorithm, code):
    """The packaged weights on the held-out starts: frozen, learning, and (adhdp) learning with
    settle_steps = 0."""
    report = {}
    cases = [("frozen", False, {}), ("learning", True, {})]
    if algorithm == "adhdp":
        cases.append(("learning, settle_steps = 0", True, {"settle_steps": 0}))
    for label, learning, extra in cases:
        results = pool.map(held_out_run, [(code, s, learning, extra) for s in HELD_OUT])
        report[label] = rate(results)
        if learning:
            lost = [r for r in results if not (r["success"] and r["trials"] == 1)]
            report[label]["failed_first_trial"] = len(lost)
            report[label]["balanced_again_within_300_trials"] = sum(r["success"] for r in lost)
        print(f"  held out, {label}: {report[label]}", flush=True)
    return report


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=100, help="training seeds 0 .. N-1")
    ap.add_argument("--lqr-candidates", type=int, default=20, help="model_lqr: its first N successful seeds")
    ap.add_argument("--algorithms", default=",".join(ALGORITHMS), help="comma-separated (default: all)")
    ap.add_argument("--jobs", type=int, default=None)
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    previous = OUT / "pretrain.json"
    report = json.loads(previous.read_text()) if previous.exists() else {}
    report.update(
        {
            "selection_starts": [SELECTION[0], SELECTION[-1]],
            "held_out_starts": [HELD_OUT[0], HELD_OUT[-1]],
            "balance_seconds": BALANCE_STEPS * 0.01,
        }
    )
    report.setdefault("algorithms", {})
    chosen = {}
    plant, ctrl = Fmu(DIST / "Pendubot.fmu"), Fmu(DIST / "ADHDPController.fmu")
    for algorithm in args.algorithms.split(","):
        found = [c for lam in ALGORITHMS[algorithm] for c in candidates(algorithm, lam, args, plant, ctrl)]
        for c in found:
            c["selection_balanced"] = frozen_score(algorithm, ROOT / c["weights"], SELECTION)
            c["selection_starts"] = len(SELECTION)
            print(f"  {algorithm}, λ = {c['lambda']}, seed {c['seed']}: {c['selection_balanced']}/100 selection starts")
        packed = RESOURCES / f"pretrained-{algorithm}.json"
        entry = {"candidates": found}
        if found:
            best = max(found, key=lambda c: (c["selection_balanced"], -c["trials"]))
            shutil.copy(ROOT / best["weights"], packed)
            entry["chosen"] = best
            chosen[algorithm] = best
        else:
            packed.unlink(missing_ok=True)
            entry["chosen"] = None
            print(f"{algorithm}: no training run succeeded; nothing to pack", flush=True)
        report["algorithms"][algorithm] = entry
    plant.close()
    ctrl.close()
    # The held-out rates through the FMU as shipped: rebuild so that it packs the new weights.
    subprocess.run([str(ROOT / "scripts" / "build")], check=True, stdout=subprocess.DEVNULL)
    # The workers use the FMUs unpacked here once, which are removed after the runs.
    with (
        Fmu(DIST / "Pendubot.fmu") as plant,
        Fmu(DIST / "ADHDPController.fmu") as ctrl,
        Pool(args.jobs, initializer=hand_over, initargs=(plant, ctrl)) as pool,
    ):
        codes = choices(ctrl.vars["algorithm"])
        for algorithm in chosen:
            print(f"{algorithm}: chosen λ = {chosen[algorithm]['lambda']}, seed {chosen[algorithm]['seed']}")
            report["algorithms"][algorithm]["held_out"] = held_out(pool, algorithm, codes[algorithm])
    previous.write_text(json.dumps(report, indent=1))
    print(f"wrote {', '.join(f'pretrained-{a}.json' for a in chosen)} in {RESOURCES.relative_to(ROOT)} and {previous}")


if __name__ == "__main__":
    main()
