#!/usr/bin/env python3
"""Parameter sweeps on Dask distributed: every combination of the grid's values is a cell, each
cell runs the same seeds, and batches of seeds go to Dask workers as tasks (a LocalCluster on
this machine by default, or an existing scheduler given by --scheduler).

    scripts/sweep --grid lambda=0,0.5,0.85,1 --grid gamma=0.85,0.95 --runs 100
    scripts/sweep --file grid.toml --scheduler tcp://10.0.0.5:8786

A grid file (TOML) may hold: name, runs, first_seed, batch, config (a preset path), set (a list of
fixed key=value), mode ("native" or "fmpy"), and a [grid] table of key = [values]. Keys are
option names, the same for adhdp-run and the FMUs (`adhdp-run options`, docs/learners.md).

Each finished task appends one line to <out>/tasks.jsonl, so an interrupted sweep resumes where
it stopped: tasks already in the file are not run again. Each line carries the sweep's key, a
hash of the spec, the preset's text and the code that ran (the runner binary, or the FMUs and the
package in fmpy mode); lines of another key (a rebuilt runner, a changed preset or --set) are
ignored, so a resumed sweep never mixes runs of different code or options. The summary (success rate with a 95 %
Wilson interval, trials to success, divergences) goes to <out>/summary.{csv,json,md}, every run to
<out>/runs.csv, and plots to <out>/success_vs_<key>.png (and heatmap.png for two keys)."""

import argparse
import csv
import hashlib
import json
import os
import tomllib
from pathlib import Path

from pendubot_adhdp import params
from pendubot_adhdp.paths import DIST, PACKAGE, RUNNER
from pendubot_adhdp.report import interval_text, pyplot, rate_text, save_figure, summarize, trials_text

ROOT = Path(__file__).resolve().parents[1]
FMU_NAMES = ("Pendubot.fmu", "CartPole.fmu", "ADHDPController.fmu")


def parse_values(text):
    return [params.parse_value(v.strip()) for v in text.split(",")]


def spec_from_args(args):
    spec = {
        "name": None,
        "runs": 100,
        "first_seed": 0,
        "batch": 10,
        "config": None,
        "set": [],
        "mode": "native",
        "grid": {},
    }
    if args.file:
        with open(args.file, "rb") as f:
            spec.update(tomllib.load(f))
    for g in args.grid:
        key, _, values = g.partition("=")
        spec["grid"][key.strip()] = parse_values(values)
    for key in ("runs", "first_seed", "batch", "config", "mode", "name"):
        if getattr(args, key) is not None:
            spec[key] = getattr(args, key)
    spec["set"] = list(spec["set"]) + args.set
    if not spec["grid"]:
        raise SystemExit("sweep: no grid (use --grid key=v1,v2 or a [grid] table in --file)")
    spec["name"] = spec["name"] or "-".join(spec["grid"])
    return spec


def cells(spec):
    return params.grid(spec["grid"])


def cell_name(cell):
    return " ".join(f"{k}={params.as_text(v)}" for k, v in cell.items())


def tasks(spec, grid):
    seeds = list(range(spec["first_seed"], spec["first_seed"] + spec["runs"]))
    batches = [seeds[i : i + spec["batch"]] for i in range(0, len(seeds), spec["batch"])]
    for cell in grid:
        for b, batch in enumerate(batches):
            yield {"cell": cell_name(cell), "values": cell, "batch": b, "seeds": batch}


def code(mode, runner):
    """What a task runs besides its options, read once, as the workers receive it: the runner
    binary, or the FMUs of dist/ and a zip of python/pendubot_adhdp/ (dated 1980, so that its bytes are
    those of the modules alone)."""
    import io
    import zipfile

    if mode == "native":
        if not runner.is_file():
            raise SystemExit(f"sweep: no runner binary at {runner}: run scripts/build")
        return {"runner": runner.read_bytes()}
    package = io.BytesIO()
    with zipfile.ZipFile(package, "w") as z:
        for f in sorted(PACKAGE.glob("*.py")):
            z.writestr(zipfile.ZipInfo(f"pendubot_adhdp/{f.name}", date_time=(1980, 1, 1, 0, 0, 0)), f.read_bytes())
    files = {name: (DIST / name).read_bytes() for name in FMU_NAMES}
    files["pendubot_adhdp.zip"] = package.getvalue()
    return files


def resume_key(spec, code):
    """The hash a task's line must carry to be reused: the spec, the preset's text and the code."""
    digest = hashlib.sha256(json.dumps(spec, sort_keys=True).encode())
    if spec["config"]:
        digest.update(Path(spec["config"]).read_bytes())
    for name in sorted(code):
        digest.update(name.encode())
        digest.update(code[name])
    return digest.hexdigest()[:20]


def done_tasks(path, key):
    """The tasks of `path` run under `key`, and how many lines of other keys were ignored."""
    done, stale = {}, 0
    if path.exists():
        for line in path.read_text().splitlines():
            if line.strip():
                row = json.loads(line)
                if row.get("key") == key:
                    done[(row["cell"], row["batch"])] = row
                else:
                    stale += 1
    return done, stale


def plots(spec, summary, out):
    plt = pyplot()

    files = []
    keys = list(spec["grid"])
    for key in keys:
        others = [k for k in keys if k != key]
        fig, ax = plt.subplots(figsize=(7, 4))
        groups = {}
        for row in summary:
            label = " ".join(f"{k}={row['values'][k]}" for k in others) or "all"
            groups.setdefault(label, []).append(row)
        for label, rows in groups.items():
            rows = sorted(rows, key=lambda r: spec["grid"][key].index(r["values"][key]))
            xs = (
                list(range(len(rows)))
                if any(isinstance(r["values"][key], str) for r in rows)
                else [r["values"][key] for r in rows]
            )
            y = [100 * r["success_rate"] for r in rows]
            lo = [max(0.0, 100 * (r["success_rate"] - r["success_ci95"][0])) for r in rows]
            hi = [max(0.0, 100 * (r["success_ci95"][1] - r["success_rate"])) for r in rows]
            ax.errorbar(xs, y, yerr=[lo, hi], marker="o", capsize=3, label=label)
        ax.set_xlabel(key)
        ax.set_ylabel("success rate (%), 95 % Wilson interval")
        ax.set_title(f"{spec['name']}: success against {key} ({spec['runs']} runs per cell)")
        if len(groups) > 1:
            ax.legend(fontsize=7)
        files.append(out / f"success_vs_{key.replace('.', '_')}.png")
        save_figure(fig, files[-1], dpi=110)
    if len(keys) == 2:
        a, b = keys
        grid = [
            [
                next(r["success_rate"] for r in summary if r["values"][a] == va and r["values"][b] == vb) * 100
                for va in spec["grid"][a]
            ]
            for vb in spec["grid"][b]
        ]
        fig, ax = plt.subplots(figsize=(6, 4.5))
        im = ax.imshow(grid, origin="lower", cmap="viridis", aspect="auto", vmin=0, vmax=100)
        ax.set_xticks(range(len(spec["grid"][a])), [str(v) for v in spec["grid"][a]])
        ax.set_yticks(range(len(spec["grid"][b])), [str(v) for v in spec["grid"][b]])
        ax.set_xlabel(a)
        ax.set_ylabel(b)
        for i, row in enumerate(grid):
            for j, v in enumerate(row):
                ax.text(j, i, f"{v:.0f}", ha="center", va="center", color="w" if v < 50 else "k", fontsize=8)
        fig.colorbar(im, label="success rate (%)")
        ax.set_title(f"{spec['name']}: success rate")
        files.append(out / "heatmap.png")
        save_figure(fig, files[-1], dpi=110)
    return files


def ship(client, mode, code):
    """Makes the task and its inputs reach the workers through Dask alone. The task module
    (pendubot_adhdp/sweeptask.py) is loaded under a name no other process can import, so its function is
    pickled by value with each task: neither the scheduler, which unpickles the task graph, nor
    the workers need any of this repository. The code (see `code`: the runner binary, or in fmpy
    mode the FMUs and a zip of the package) is scattered to every worker once (a worker that joins
    later fetches it from a peer). Returns the module and the scattered payload."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("pendubot_adhdp_sweeptask", PACKAGE / "sweeptask.py")
    task = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(task)
    payload = {"runner": None, "files": None}
    if mode == "native":
        payload["runner"] = client.scatter(code["runner"], broadcast=True)
    else:
        payload["files"] = client.scatter(code, broadcast=True)
    return task, payload


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grid", action="append", default=[], metavar="KEY=V1,V2,...")
    ap.add_argument("--file", type=Path, help="a TOML grid file")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="fixed for every cell")
    ap.add_argument("--runs", type=int)
    ap.add_argument("--first-seed", dest="first_seed", type=int)
    ap.add_argument("--batch", type=int, help="seeds per task (default 10)")
    ap.add_argument("--config", help="a preset for every cell (presets/*.toml)")
    ap.add_argument("--mode", choices=["native", "fmpy"])
    ap.add_argument("--name")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=os.cpu_count(), help="LocalCluster workers (default: all cores)")
    ap.add_argument(
        "--runner",
        default=str(RUNNER),
        help="the runner binary to ship to the workers (native mode)",
    )
    ap.add_argument("--out", type=Path)
    ap.add_argument("--no-plots", action="store_true")
    return ap.parse_args()


def run(args, spec, code, key, todo, done, log, total):
    """Sends the tasks not yet done to Dask and appends each finished one to `log` (and `done`)."""
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)
    print(f"Dask dashboard: {client.dashboard_link}")
    task, payload = ship(client, spec["mode"], code)
    config = Path(spec["config"]).read_text() if spec["config"] else None
    futures = {}
    for t in todo:
        sets = list(spec["set"]) + [f"{k}={params.as_text(v)}" for k, v in t["values"].items()]
        f = client.submit(
            task.run_batch, payload["runner"], config, sets, t["seeds"], spec["mode"], payload["files"], pure=False
        )
        futures[f] = t
    with open(log, "a") as sink, tqdm(total=total, initial=len(done), unit="task", disable=None) as bar:
        for f in as_completed(futures):
            t = futures[f]
            row = {
                "key": key,
                "cell": t["cell"],
                "values": t["values"],
                "batch": t["batch"],
                "seeds": t["seeds"],
                "runs": f.result(),
            }
            sink.write(json.dumps(row) + "\n")
            sink.flush()
            done[(t["cell"], t["batch"])] = row
            bar.update()
    client.close()


def write(args, spec, grid, done, out, log):
    """runs.csv, summary.json, summary.csv, summary.md and the plots, from every finished task."""
    summary = []
    for cell in grid:
        name = cell_name(cell)
        runs = sorted((r for (c, _), row in done.items() if c == name for r in row["runs"]), key=lambda r: r["seed"])
        summary.append({"cell": name, "values": cell, **summarize(runs)})
    with open(out / "runs.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["cell", "seed", "success", "trials", "steps", "divergences", "trial_lengths"])
        for (c, _), row in sorted(done.items()):
            for r in row["runs"]:
                w.writerow(
                    [
                        c,
                        r["seed"],
                        r["success"],
                        r["trials"],
                        r["steps"],
                        r.get("divergences"),
                        ";".join(map(str, r["trial_lengths"])),
                    ]
                )
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    with open(out / "summary.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            [
                "cell",
                "runs",
                "successes",
                "success_rate",
                "ci95_low",
                "ci95_high",
                "trials_mean",
                "trials_sd",
                "divergences",
            ]
        )
        for s in summary:
            w.writerow(
                [
                    s["cell"],
                    s["runs"],
                    s["successes"],
                    s["success_rate"],
                    *s["success_ci95"],
                    s["trials_mean"],
                    s["trials_sd"],
                    s["divergences"],
                ]
            )
    lines = [
        "| cell | success | 95 % CI (Wilson) | trials to success (mean ± sd) | divergences |",
        "|---|---|---|---|---|",
    ]
    for s in summary:
        lines.append(f"| {s['cell']} | {rate_text(s)} | {interval_text(s)} | {trials_text(s)} | {s['divergences']} |")
    table = "\n".join(lines) + "\n"
    (out / "summary.md").write_text(f"# Sweep {spec['name']}\n\n{table}")
    print()
    print(table)
    files = [] if args.no_plots else plots(spec, summary, out)
    print(
        "wrote "
        + ", ".join(
            str(p)
            for p in [log, out / "runs.csv", out / "summary.csv", out / "summary.json", out / "summary.md", *files]
        )
    )


def main():
    args = parse_args()
    spec = spec_from_args(args)
    out = args.out or ROOT / "results" / "sweep" / spec["name"]
    out.mkdir(parents=True, exist_ok=True)
    (out / "spec.json").write_text(json.dumps(spec, indent=1))
    log = out / "tasks.jsonl"
    shipped = code(spec["mode"], Path(args.runner))
    key = resume_key(spec, shipped)
    done, stale = done_tasks(log, key)
    grid = cells(spec)
    todo = [t for t in tasks(spec, grid) if (t["cell"], t["batch"]) not in done]
    total = len(todo) + len(done)
    ignored = f"; {stale} lines of other code or options ignored" if stale else ""
    print(
        f"sweep {spec['name']}: {total} tasks ({len(done)} already done in {log}{ignored}), {spec['runs']} runs "
        f"per cell in batches of {spec['batch']}"
    )
    if todo:
        run(args, spec, shipped, key, todo, done, log, total)
    write(args, spec, grid, done, out, log)


if __name__ == "__main__":
    main()
