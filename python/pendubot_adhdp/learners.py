#!/usr/bin/env python3
"""Every learner side by side under the paper's protocol, on the same seeds and both plants.

Each row is one configuration of ADHDPController.fmu's learner, played by the native runner (the
FMUs through fmpy give the same runs, run for run: tested, and checked by scripts/benchmark) on
the printed pendubot (θ2 = 0.0306) and the lab pendubot (θ2 = 0.0106), 100 runs each on seeds
100-199 by default, which no choice of model_lqr's defaults was made on (ADHDP's defaults were
chosen on seeds 0-99):

  ADHDP, ADHDP(λ)        algorithm = adhdp, λ = 0 and 0.85
  HDP, HDP(λ)            algorithm = hdp, λ = 0 and 0.85
  no learning            the random initial networks, frozen (learning = false)
  model_lqr              algorithm = model_lqr
  model_lqr, no learning its exploration rule alone (learning = false, no model)
  exact bang-bang LQR    model_lqr frozen on the exact linearization's model and LQR (adhdp-run
                         exact-lqr): the ceiling, a controller that knows the plant

Rows for the learners a reinforcement-learning user would pick instead (the cross-entropy method
and stable-baselines3's DQN, through the Gymnasium environments of the plant FMUs) come from the
runs scripts/baselines wrote to results/baselines/ (<method>-<plant>-300.json), with the seeds and
number of runs each played; files of a larger budget give the trials each needs to reach the
best learner's success rate (the table's note). A method without files has no row.

Figures per cell: success with its 95 % Wilson interval, trials to success (mean ± sd and the
worst successful run), and wall time per run on one core (the runs of a cell in one process,
--jobs 1). Writes results/learners/ (learners.json, learners.csv, learners.md,
success_by_trial.png: the share of runs that have succeeded by trial n) and, with --doc, the
table into docs/REPRODUCTION.md and the figure to docs/img/. Run it through scripts/learners."""

import argparse
import csv
import json
import math
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from pendubot_adhdp.doc import replace_block
from pendubot_adhdp.paths import ROOT, RUNNER, results_dir
from pendubot_adhdp.report import cell_text, pyplot, save_figure

PLANTS = (("printed pendubot, θ2 = 0.0306", 0.0306), ("lab pendubot, θ2 = 0.0106", 0.0106))
EXACT = "exact"  # stands for the exact-lqr weights file of the cell's plant
LEARNERS = (
    ("ADHDP", ["algorithm=adhdp", "lambda=0"]),
    ("ADHDP(λ = 0.85)", ["algorithm=adhdp", "lambda=0.85"]),
    ("HDP", ["algorithm=hdp", "lambda=0"]),
    ("HDP(λ = 0.85)", ["algorithm=hdp", "lambda=0.85"]),
    ("no learning (random networks)", ["algorithm=adhdp", "learning=false"]),
    ("model_lqr", ["algorithm=model_lqr"]),
    ("model_lqr, no learning (exploration alone)", ["algorithm=model_lqr", "learning=false"]),
    ("exact bang-bang LQR (the ceiling)", ["algorithm=model_lqr", "learning=false", f"weights_file={EXACT}"]),
)

BASELINES_DIR = results_dir("baselines")
BASELINES = (
    ("cem", "cross-entropy method (linear switching surfaces)"),
    ("dqn", "DQN (stable-baselines3, RL Zoo's CartPole-v1 settings)"),
)
BASELINE_PLANTS = ("pendubot", "pendubot_lab")  # pendubot_adhdp.envs names of PLANTS, in order


def baseline_cells():
    """The cells of scripts/baselines' 300-trial runs, and the larger budgets' runs per method and plant."""
    cells, budgets = [], {}
    for method, label in BASELINES:
        for env_plant, (plant, theta2) in zip(BASELINE_PLANTS, PLANTS, strict=True):
            for path in sorted(BASELINES_DIR.glob(f"{method}-{env_plant}-*.json")):
                doc = json.loads(path.read_text())
                if doc["max_trials"] != 300:
                    budgets.setdefault((method, plant), []).append(doc)
                    continue
                first, last = doc["seeds"]
                name = f"{label}, through Gymnasium; {doc['summary']['runs']} runs, seeds {first}–{last}"
                cells.append(
                    {
                        "learner": name,
                        "method": method,
                        "plant": plant,
                        "theta2": theta2,
                        "settings": doc["settings"],
                        **doc["summary"],
                        "wall_ms_per_run": doc["wall_ms_per_run"],
                        "runs_detail": [{k: r[k] for k in ("seed", "success", "trials", "steps")} for r in doc["runs"]],
                    }
                )
    return cells, budgets


def budget_note(cells, budgets):
    """For each method and plant with a larger budget: the trials by which its runs reached the best
    learner's success rate, or how many had succeeded when the budget was spent."""
    notes = []
    for (method, plant), docs in sorted(budgets.items()):
        learners = [c for c in cells if c["plant"] == plant and "method" not in c and not c["ceiling"]]
        best = max(learners, key=lambda c: c["success_rate"])
        for doc in sorted(docs, key=lambda d: d["max_trials"]):
            runs, first, last = doc["runs"], *doc["seeds"]
            done = sorted(r["trials"] for r in runs if r["success"])
            need = math.ceil(best["success_rate"] * len(runs) - 1e-9)
            label = dict(BASELINES)[method]
            where = (
                f"{label} on the {plant} ({len(runs)} runs, seeds {first}–{last}, budget {doc['max_trials']} trials)"
            )
            if need and len(done) >= need:
                notes.append(
                    f"{where}: {len(done)} succeeded; {best['learner']}'s rate ({100 * best['success_rate']:.0f} %) "
                    f"was reached by trial {done[need - 1]}."
                )
            else:
                failed = [max(r["trial_lengths"]) for r in runs if not r["success"]]
                longest = f"; the longest episode of a run that failed lasted {max(failed)} steps" if failed else ""
                notes.append(
                    f"{where}: {len(done)} of {len(runs)} succeeded; {best['learner']}'s "
                    f"{100 * best['success_rate']:.0f} % was not reached within the budget{longest}."
                )
    return notes


def play(sets, theta2, runs, first_seed, tmp):
    """One cell on one plant through `adhdp-run sweep` on one core: its summary, runs and wall
    time per run."""
    out = Path(tmp) / "cell"
    args = [str(RUNNER), "sweep", "--runs", str(runs), "--first-seed", str(first_seed), "--jobs", "1", "--quiet"]
    args += ["--out", str(out), "--grid", f"theta2={theta2}"]
    for s in sets:
        args += ["--set", s]
    t = time.perf_counter()
    subprocess.run(args, check=True, capture_output=True)
    wall = time.perf_counter() - t
    cell = json.loads((out / "sweep.json").read_text())["cells"][0]
    return {**cell["summary"], "wall_ms_per_run": 1000 * wall / runs, "runs_detail": cell["runs"]}


def exact_file(theta2, tmp):
    path = Path(tmp) / f"exact-{theta2}.json"
    subprocess.run(
        [str(RUNNER), "exact-lqr", "--set", "algorithm=model_lqr", "--set", f"theta2={theta2}", "--out", str(path)],
        check=True,
        capture_output=True,
    )
    return path


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=100, help="runs per cell (default 100)")
    ap.add_argument("--first-seed", type=int, default=100, help="run k uses seed first_seed + k (default 100)")
    ap.add_argument("--out", type=Path, default=results_dir("learners"))
    ap.add_argument("--doc", action="store_true", help="write the table into docs/REPRODUCTION.md")
    ap.add_argument(
        "--reuse-native",
        action="store_true",
        help="take the native cells from the last results/learners/learners.json (same seeds) instead of playing "
        "them again, and add the current files of scripts/baselines",
    )
    return ap.parse_args()


def run(args):
    from tqdm import tqdm

    cells = []
    with tempfile.TemporaryDirectory() as tmp, tqdm(total=len(LEARNERS) * len(PLANTS), unit="cell") as bar:
        for plant, theta2 in PLANTS:
            exact = exact_file(theta2, tmp)
            for name, sets in LEARNERS:
                ceiling = f"weights_file={EXACT}" in sets
                sets = [s.replace(f"weights_file={EXACT}", f"weights_file={exact}") for s in sets]
                cell = play(sets, theta2, args.runs, args.first_seed, tmp)
                cells.append(
                    {"learner": name, "plant": plant, "theta2": theta2, "sets": sets, "ceiling": ceiling, **cell}
                )
                bar.update()
    return cells


def learner_names(cells):
    """The rows in order: the learners of ADHDPController.fmu, then the baselines that have files."""
    names = [name for name, _ in LEARNERS]
    for c in cells:
        if c["learner"] not in names:
            names.append(c["learner"])
    return names


def markdown(cells, args):
    head = "| learner | " + " | ".join(f"{p}: success · trials | worst run | ms per run" for p, _ in PLANTS) + " |"
    rows = [head, "|---|" + "---|---|---|" * len(PLANTS)]
    for name in learner_names(cells):
        parts = []
        for plant, _ in PLANTS:
            c = next((c for c in cells if c["learner"] == name and c["plant"] == plant), None)
            if c is None:
                parts.append("not run | | ")
                continue
            worst = "–" if c["trials_max"] is None else str(c["trials_max"])
            parts.append(f"{cell_text(c, diverged=False)} | {worst} | {c['wall_ms_per_run']:.1f}")
        rows.append(f"| {name} | " + " | ".join(parts) + " |")
    seeds = f"seeds {args.first_seed}–{args.first_seed + args.runs - 1}"
    note = (
        f"{args.runs} runs per cell ({seeds}; the Gymnasium rows: as their label says), at most 300 trials, "
        "success = a trial of 6000 steps of 10 ms; each cell shows success [95 % Wilson interval] · trials to "
        "success (mean ± sd over the successful runs), the most trials a successful run needed, and the wall time "
        "per run on one core of this machine: the native runner's, or for the rows through Gymnasium the method's "
        "own process with the plant FMU through fmpy. Regenerated by `scripts/learners --doc` (the Gymnasium rows "
        "from the files of `scripts/baselines`; `--reuse-native` keeps the native cells of the last full run)."
    )
    budgets = "".join(f"\n- {n}" for n in budget_note(cells, args.budgets))
    if budgets:
        note += "\n\nWithout the 300-trial budget:" + budgets
    return "\n".join(rows) + "\n\n" + note + "\n"


def figure(cells, args):
    """The share of runs that have succeeded by trial n, per learner, on each plant."""
    plt = pyplot()
    fig, axes = plt.subplots(1, len(PLANTS), figsize=(11, 4.8), sharey=True)
    trials = range(1, 301)
    for ax, (plant, _) in zip(axes, PLANTS, strict=True):
        for name in learner_names(cells):
            c = next((c for c in cells if c["learner"] == name and c["plant"] == plant), None)
            if c is None:
                continue
            done = [r["trials"] for r in c["runs_detail"] if r["success"]]
            share = [100 * sum(t <= n for t in done) / len(c["runs_detail"]) for n in trials]
            label = name.split(";")[0]  # a Gymnasium row's label without its seeds
            ax.plot(trials, share, label=label, lw=1.4, ls="--" if "method" in c else "-")
        ax.set_xscale("log")
        ax.set_xlabel("trial n")
        ax.set_title(plant, fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("runs that have succeeded by trial n (%)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=3, frameon=False)
    seeds = f"seeds {args.first_seed}–{args.first_seed + args.runs - 1}"
    fig.suptitle(f"Learners side by side, {seeds} (dashed: through Gymnasium; the runs of each row as in the table)")
    fig.tight_layout(rect=(0, 0.17, 1, 1))
    path = args.out / "success_by_trial.png"
    save_figure(fig, path, dpi=110, tight=False)
    return path


def write(cells, args):
    args.out.mkdir(parents=True, exist_ok=True)
    table = markdown(cells, args)
    (args.out / "learners.md").write_text(f"# Learners side by side\n\n{table}")
    slim = [{k: v for k, v in c.items() if k != "runs_detail"} | {"runs": c["runs_detail"]} for c in cells]
    (args.out / "learners.json").write_text(json.dumps(slim, indent=1, ensure_ascii=False))
    with open(args.out / "learners.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["learner", "theta2", "seed", "success", "trials", "steps"])
        for c in cells:
            for r in c["runs_detail"]:
                w.writerow([c["learner"], c["theta2"], r["seed"], r["success"], r["trials"], r["steps"]])
    png = figure(cells, args)
    if args.doc:
        shutil.copy(png, ROOT / "docs" / "img" / "success_by_trial.png")
        replace_block(
            ROOT / "docs" / "REPRODUCTION.md",
            "<!-- learners:begin (generated by scripts/learners) -->",
            "<!-- learners:end -->",
            table + "\n![share of runs that have succeeded by trial n](img/success_by_trial.png)",
            heading="## Learners side by side",
            anchor="## Method",
        )
    return table


def reused(args):
    """The native cells of the last full run, checked against this run's seeds and learners."""
    cells = json.loads((args.out / "learners.json").read_text())
    native = [c for c in cells if "method" not in c]
    seeds = list(range(args.first_seed, args.first_seed + args.runs))
    for c in native:
        c["runs_detail"] = c.pop("runs")
        c["runs"] = len(c["runs_detail"])
        c["ceiling"] = any("weights_file=" in s for s in c["sets"])
        if [r["seed"] for r in c["runs_detail"]] != seeds:
            raise SystemExit(f"{c['learner']}: the saved cell has other seeds; run without --reuse-native")
    if sorted({c["learner"] for c in native}) != sorted(name for name, _ in LEARNERS):
        raise SystemExit("the saved cells are of other learners; run without --reuse-native")
    return native


def main():
    args = parse_args()
    if args.doc and ROOT is None:
        raise SystemExit("--doc writes docs/REPRODUCTION.md of a checkout; this package is installed")
    cells = reused(args) if args.reuse_native else run(args)
    more, args.budgets = baseline_cells()
    cells += more
    table = write(cells, args)
    print(table)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
