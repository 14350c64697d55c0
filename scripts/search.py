#!/usr/bin/env python3
"""A staged search of the open choices that move the pendubot result most, on the Dask sweep.

Each stage is one sweep (scripts/sweep.py, a LocalCluster unless --scheduler) of 100 runs per
cell on the selection seeds (0-99) on the printed pendubot; the stage keeps the values of its best
cell and the next stage starts from them. The chosen configuration is then confirmed on seeds it
was not chosen on (100-199), on both θ2 values, and written to a preset.

--learner adhdp (the default): every cell for ADHDP (λ = 0) and ADHDP(λ = 0.85); the best
ADHDP(λ) cell (highest success, then fewest trials) wins; written to presets/searched.toml.

  A. speed scales (scale_dq1 x scale_dq2)
  B. angle scales (scale_q1 x scale_q2)
  C. initial weight range x hidden neurons
  D. initial learning rates x schedule (Si & Wang's per trial, once per run, constant)
  E. gamma x lambda

--learner model_lqr: the best cell has the highest success, then the fewest trials to success on
average, then the fewest in its worst run; written to presets/searched-model_lqr.toml.

  A. gain updates: lqr_every x lqr_min_transitions
  B. rls_forgetting x lqr_explore
  C. the cost: angle weights x speed weights x lqr_r

Results: results/search/ (adhdp) or results/search-<learner>/ (every stage's sweep, search.json,
search.md) and the tables in
docs/REPRODUCTION.md. Run it through scripts/search; about 7 minutes (adhdp) and 3 minutes
(model_lqr) on 2 cores.
"""

import argparse
import json
import math
import subprocess
import sys
from pathlib import Path

from pendubot_adhdp import params
from pendubot_adhdp.doc import replace_block
from pendubot_adhdp.paths import RUNNER
from pendubot_adhdp.report import cell_text

ROOT = Path(__file__).resolve().parents[1]

DEG = math.pi / 180

ADHDP_STAGES = [
    (
        "A-speed-scales",
        "speed scales",
        {
            "scale_dq1": [2.0, 3.0, 4.1887902047863905, 6.0],
            "scale_dq2": [2.0, 4.0, 4.1887902047863905, 6.0],
        },
    ),
    (
        "B-angle-scales",
        "angle scales",
        {
            "scale_q1": [20 * DEG, 40 * DEG, 80 * DEG],
            "scale_q2": [6 * DEG, 12 * DEG, 24 * DEG],
        },
    ),
    (
        "C-init-hidden",
        "initial weights and hidden neurons",
        {"init_range": [0.25, 0.5, 1.0, 2.0], "n_hidden": [4, 6, 10]},
    ),
    (
        "D-learning-rates",
        "learning rates and schedule",
        {"rates": [0.1, 0.3, 0.6], "schedule": ["per_trial", "per_run", "constant"]},
    ),
    (
        "E-gamma-lambda",
        "discount and trace decay",
        {"gamma": [0.85, 0.9, 0.95, 0.98], "lambda": [0.0, 0.5, 0.85, 0.95]},
    ),
]
MODEL_LQR_STAGES = [
    (
        "A-updates",
        "gain updates",
        {"lqr_every": [1, 5, 10, 20, 50], "lqr_min_transitions": [5, 10, 20, 50]},
    ),
    (
        "B-forgetting-explore",
        "forgetting and exploration",
        {"rls_forgetting": [1.0, 0.999, 0.99, 0.95], "lqr_explore": ["random_surface", "random_sign"]},
    ),
    (
        "C-cost",
        "the LQR cost",
        {"angle_weight": [1.0, 10.0], "speed_weight": [0.1, 1.0], "lqr_r": [0.1, 1.0, 10.0]},
    ),
]
# Grid entries that stand for several options.
COMPOUND = {
    "rates": lambda v: {"lc0": v, "la0": v},
    "schedule": lambda v: {
        "per_trial": {"lr_reset_each_trial": True, "lr_every": 5},
        "per_run": {"lr_reset_each_trial": False, "lr_every": 5},
        "constant": {"lr_every": 0},
    }[v],
    "angle_weight": lambda v: {"lqr_q1": v, "lqr_q2": v},
    "speed_weight": lambda v: {"lqr_dq1": v, "lqr_dq2": v},
}
LAB_THETA2 = 0.0106


def expand(values):
    out = {}
    for k, v in values.items():
        out.update(COMPOUND[k](v) if k in COMPOUND else {k: v})
    return out


def as_set(chosen):
    return [f"{k}={json.dumps(v)}" for k, v in chosen.items()]


def sweep(name, grid, fixed, args, first_seed=0, lambdas=True):
    """Runs one sweep; returns its summary rows. Compound grid keys are expanded per cell by
    sweeping over their option keys in lockstep (one sweep cell per compound value)."""
    out = args.results / name
    spec = {"name": name, "runs": args.runs, "first_seed": first_seed, "batch": args.batch, "set": fixed, "grid": {}}
    compound = {k: v for k, v in grid.items() if k in COMPOUND}
    plain = {k: v for k, v in grid.items() if k not in COMPOUND}
    if lambdas and "lambda" not in grid:
        plain["lambda"] = [0.0, 0.85]
    rows = []
    for combo in params.grid(compound):
        cell_name = name + "".join(f"-{k}={v}" for k, v in combo.items())
        spec_c = {**spec, "name": cell_name, "set": fixed + as_set(expand(combo)), "grid": plain}
        path = args.results / f"{cell_name}.toml"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(toml_dump(spec_c))
        cmd = [
            sys.executable,
            str(ROOT / "scripts" / "sweep.py"),
            "--file",
            str(path),
            "--out",
            str(out / cell_name.removeprefix(name + "-") if combo else out),
            "--no-plots",
        ]
        if args.scheduler:
            cmd += ["--scheduler", args.scheduler]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL if args.quiet else None)
        summary_dir = out / cell_name.removeprefix(name + "-") if combo else out
        for row in json.loads((summary_dir / "summary.json").read_text()):
            rows.append({**row, "values": {**combo, **row["values"]}})
    return rows


def toml_dump(spec):
    def val(v):
        return json.dumps(v)

    lines = [f"{k} = {val(spec[k])}" for k in ("name", "runs", "first_seed", "batch")]
    lines.append("set = [" + ", ".join(val(s) for s in spec["set"]) + "]")
    lines.append("[grid]")
    lines += [f'"{k}" = [{", ".join(val(v) for v in vs)}]' for k, vs in spec["grid"].items()]
    return "\n".join(lines) + "\n"


def best_adhdp(rows, lambda_fixed=True):
    """The best ADHDP(λ) cell: λ = 0.85 where the stage does not vary λ, else any λ > 0."""
    cands = [
        r for r in rows if (r["values"].get("lambda") == 0.85 if lambda_fixed else r["values"].get("lambda", 0) > 0)
    ]
    return max(cands, key=lambda r: (r["successes"], -(r["trials_mean"] or 1e9)))


def best_model_lqr(rows, lambda_fixed=True, incumbent=None):
    """The most successes, then the fewest trials on average (to the tenth of a trial the tables
    show), then the fewest in the worst run; a tie keeps the values in force before the stage."""
    return max(
        rows,
        key=lambda r: (
            r["successes"],
            -round(r["trials_mean"] or 1e9, 1),
            -(r["trials_max"] or 1e9),
            r["values"] == incumbent,
        ),
    )


def incumbent(grid, sets):
    """The values the grid's keys have before the stage (compound keys by their first option)."""
    resolved = runner_options(sets)
    leaf = {key.rpartition(".")[2]: value for key, value in resolved.items()}
    out = {}
    for key, values in grid.items():
        option = next(iter(COMPOUND[key](values[0]))) if key in COMPOUND else key
        out[key] = json.loads(leaf[option])
    return out


# What each learner's search sweeps, on which fixed options, how it picks and where it writes.
LEARNERS = {
    "adhdp": {
        "stages": ADHDP_STAGES,
        "fixed": [],
        "lambdas": True,
        "best": best_adhdp,
        "preset": "searched.toml",
        "marker": "search",
        "heading": "### The systematic search (`scripts/search`)",
    },
    "model_lqr": {
        "stages": MODEL_LQR_STAGES,
        "fixed": ["algorithm=model_lqr"],
        "lambdas": False,
        "best": best_model_lqr,
        "preset": "searched-model_lqr.toml",
        "marker": "search-model_lqr",
        "heading": "### The search of model_lqr's options (`scripts/search --learner model_lqr`)",
    },
}


def fmt(row):
    return cell_text(row, sd=False, diverged=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--learner", choices=sorted(LEARNERS), default="adhdp", help="whose options to search")
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--batch", type=int, default=25)
    ap.add_argument("--scheduler")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()
    learner = LEARNERS[args.learner]
    args.results = ROOT / "results" / ("search" if args.learner == "adhdp" else f"search-{args.learner}")
    chosen = {}
    report = {
        "learner": args.learner,
        "stages": [],
        "selection_seeds": [0, args.runs - 1],
        "confirmation_seeds": [100, 100 + args.runs - 1],
    }
    subject = "ADHDP(λ) cell" if learner["lambdas"] else "cell"
    md = [
        f"| stage | cells | best {subject} (seeds 0–99) | its success · trials"
        + (" | ADHDP (λ = 0) with the same values |" if learner["lambdas"] else " | worst run's trials |"),
        "|---|---|---|---|---|",
    ]
    for name, title, grid in learner["stages"]:
        fixed = learner["fixed"] + as_set(chosen)
        rows = sweep(name, grid, fixed, args, lambdas=learner["lambdas"])
        if learner["lambdas"]:
            top = learner["best"](rows, lambda_fixed="lambda" not in grid)
        else:
            top = learner["best"](rows, incumbent=incumbent(grid, fixed))
        values = {k: v for k, v in top["values"].items() if k in grid or k == "lambda" and "lambda" in grid}
        chosen.update(expand(values))
        report["stages"].append({"stage": name, "title": title, "grid": grid, "rows": rows, "chosen": values})
        if learner["lambdas"]:
            twin = next((r for r in rows if r["values"] == {**top["values"], "lambda": 0.0}), None)
            last = fmt(twin) if twin else "–"
        else:
            last = str(top["trials_max"])
        md.append(
            f"| {name} ({title}) | {len(rows)} | {', '.join(f'{k}={v}' for k, v in values.items())} | {fmt(top)} | "
            f"{last} |"
        )
        print(f"{name}: best {values} -> {fmt(top)}", flush=True)
    confirm = confirmation(chosen, learner, args)
    report["chosen"] = chosen
    report["confirmation"] = {str(k): v for k, v in confirm.items()}
    (args.results / "search.json").write_text(json.dumps(report, indent=1))
    md += ["", "Confirmation on seeds 100–199 (not used for any choice):", ""]
    if learner["lambdas"]:
        lam = chosen.get("lambda", 0.85)
        md += [f"| plant | ADHDP (λ = 0) | ADHDP(λ = {lam}) |", "|---|---|---|"]
        for theta2, rows in confirm.items():
            by = {r["values"]["lambda"]: r for r in rows}
            md.append(f"| θ2 = {theta2} | {fmt(by[0.0])} | {fmt(by[lam])} |")
    else:
        md += ["| plant | success · trials | worst run's trials |", "|---|---|---|"]
        for theta2, rows in confirm.items():
            md.append(f"| θ2 = {theta2} | {fmt(rows[0])} | {rows[0]['trials_max']} |")
    (args.results / "search.md").write_text("\n".join(md) + "\n")
    write_preset(chosen, learner)
    write_doc(md, args, learner)
    print("\n".join(md))


def confirmation(chosen, learner, args):
    """The chosen values on seeds 100-199 on both plants: for λ = 0 and its λ where the learner
    has a trace."""
    confirm = {}
    lam = chosen.get("lambda", 0.85)
    for theta2 in (0.0306, LAB_THETA2):
        fixed = learner["fixed"] + as_set({k: v for k, v in chosen.items() if k != "lambda"})
        grid = {"theta2": [theta2], **({"lambda": [0.0, lam]} if learner["lambdas"] else {})}
        rows = sweep(f"confirm-theta2={theta2}", grid, fixed, args, first_seed=100, lambdas=False)
        confirm[theta2] = [{**r, "values": {k: v for k, v in r["values"].items() if k != "theta2"}} for r in rows]
    return confirm


def write_doc(md, args, learner):
    """The search's tables in docs/REPRODUCTION.md, between their markers."""
    where = f"{args.results.relative_to(ROOT)}/<stage>/summary.md"
    body = "\n".join([f"{args.runs} runs per cell; every stage's full grid is in {where}.", "", *md])
    replace_block(
        ROOT / "docs" / "REPRODUCTION.md",
        f"<!-- {learner['marker']}:begin (generated by scripts/search) -->",
        f"<!-- {learner['marker']}:end -->",
        body,
        heading=learner["heading"],
    )


def runner_options(sets):
    """Every option of the runner's configuration with `sets` applied, as key -> value text."""
    cmd = [str(RUNNER), "options"]
    for item in sets:
        cmd += ["--set", item]
    lines = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.splitlines()
    return dict(line.split("=", 1) for line in lines)


def write_preset(chosen, learner):
    """The learner's preset: the options the chosen values change, as adhdp-run resolves them."""
    default, mine = runner_options([]), runner_options(learner["fixed"] + as_set(chosen))
    tables = {}
    for key, value in mine.items():
        if default[key] != value:
            table, _, leaf = key.rpartition(".")
            tables.setdefault(table, []).append(f"{leaf} = {value}")
    lines = [
        "# The configuration chosen by scripts/search (a staged sweep on seeds 0-99, confirmed on seeds",
        "# 100-199) and rewritten by it. Only the options that differ from the defaults are set.",
    ]
    for table in sorted(tables):
        lines += ["", f"[{table}]", *tables[table]]
    (ROOT / "presets" / learner["preset"]).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
