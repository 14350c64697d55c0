#!/usr/bin/env python3
"""Table I through fmpy: Pendubot.fmu and ADHDPController.fmu coupled at 10 ms by the Gauss-Seidel
master of pendubot_adhdp.cosim, the controller's algorithm at lambda = 0 and at its lambda (ADHDP and
ADHDP(lambda) by default; HDP and HDP(lambda); model_lqr alone, which has no trace) on the same
seeds, runs in parallel processes. Prints the table beside the paper's, writes results/ (JSON,
CSV, Markdown, PNG plots) and a speed report against the native runner on the same seeds.

In a checkout, run it through scripts/benchmark, which installs and builds what it needs first;
installed from the wheel, it is the command `pendubot-adhdp-benchmark`."""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pendubot_adhdp import params
from pendubot_adhdp.benchmark_report import markdown_table, plots
from pendubot_adhdp.benchmark_runs import play, run_native, table_rows
from pendubot_adhdp.benchmark_speed import master_overhead, raw_ctypes_cost
from pendubot_adhdp.cosim import MASTERS, coupled_run
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.paths import PRESETS, ROOT, RUNNER, fmu_file, results_dir
from pendubot_adhdp.report import (
    summarize,
)


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=100, help="runs per algorithm (default 100)")
    ap.add_argument("--first-seed", type=int, default=0, help="run k uses seed first_seed + k for plant and controller")
    ap.add_argument(
        "--lambda", dest="lam", type=float, default=0.85, help="lambda of the traced row, ADHDP(lambda) (default 0.85)"
    )
    ap.add_argument("--gamma", type=float, help="discount gamma of both algorithms (default 0.85)")
    ap.add_argument(
        "--preset", help="a preset of presets/ by name (literal, cartpole-si) or a TOML path; default: the defaults"
    )
    ap.add_argument("--max-trials", type=int, help="default 300 (or the preset's)")
    ap.add_argument("--success-steps", type=int, help="default 6000 (or the preset's)")
    ap.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="any plant or controller FMU parameter, e.g. theta2=0.0106 or lc0=0.1 (repeatable)",
    )
    ap.add_argument("--jobs", type=int, default=os.cpu_count(), help="parallel processes (default: all cores)")
    ap.add_argument(
        "--native",
        action="store_true",
        help="also run the same seeds through the native runner and check run-by-run agreement",
    )
    ap.add_argument("--out", type=Path, default=results_dir())
    ap.add_argument("--no-plots", action="store_true")
    ap.add_argument(
        "--fmi-version",
        type=int,
        choices=(2, 3),
        default=2,
        help="couple the FMI 2.0 FMUs (dist/<Model>.fmu, default) or the FMI 3.0 ones (dist/<Model>-fmi3.fmu)",
    )
    ap.add_argument(
        "--master",
        choices=MASTERS,
        default="gauss_seidel",
        help="coupling of the two FMUs: gauss_seidel (default), dependencies (Jacobi ordered by the declared "
        "dependencies; the same runs), jacobi (blind to dependencies: the torque lags one step)",
    )
    return ap.parse_args()


def set_up(args):
    """The study's FMUs, start values, protocol and jobs from the options and the preset."""
    fmi = args.fmi_version
    setup = {
        "plant_fmu": fmu_file("Pendubot", fmi),
        "ctrl_fmu": fmu_file("ADHDPController", fmi),
        "system": "pendubot",
        "h": 0.01,
        "config": None,
        "preset": "defaults",
    }
    preset = {"system": "pendubot", "plant": {}, "controller": {}, "protocol": {}}
    if args.preset:
        path = Path(args.preset) if args.preset.endswith(".toml") else PRESETS / f"{args.preset}.toml"
        preset = params.load_preset(path)
        setup.update(config=path, preset=path.stem)
        plant_name, _ = params.fmu_names(preset["system"])
        setup.update(plant_fmu=fmu_file(plant_name.removesuffix(".fmu"), fmi), system=preset["system"])
        setup["h"] = preset["protocol"].get("step_size", 0.01)
    if args.gamma is not None:
        args.sets.append(f"gamma={args.gamma}")
    set_plant, set_ctrl, set_protocol = params.split(args.sets, preset["system"])
    protocol = {**preset["protocol"], **set_protocol}
    setup["h"] = protocol.get("step_size", setup["h"])
    args.max_trials = args.max_trials or protocol.get("max_trials", 300)
    args.success_steps = args.success_steps or protocol.get("success_steps", 6000)
    plant_start, ctrl_start = {**preset["plant"], **set_plant}, {**preset["controller"], **set_ctrl}
    nsets = params.native_sets(set_plant, set_ctrl)
    if "step_size" in set_protocol:
        nsets.append(f"step_size={setup['h']}")
    seeds = list(range(args.first_seed, args.first_seed + args.runs))
    rows = table_rows(args.lam, nsets, setup["config"])
    names = [name for name, _ in rows]
    jobs = [
        (
            name,
            seed,
            plant_start,
            {**ctrl_start, "lambda": lam},
            args.max_trials,
            args.success_steps,
            setup["h"],
            args.master,
        )
        for name, lam in rows
        for seed in seeds
    ]
    args.out.mkdir(parents=True, exist_ok=True)
    options = {
        "preset": setup["preset"],
        "system": preset["system"],
        "runs": args.runs,
        "seeds": [seeds[0], seeds[-1]],
        "lambda": args.lam,
        "max_trials": args.max_trials,
        "success_steps": args.success_steps,
        "step_size": setup["h"],
        "plant": plant_start,
        "controller": ctrl_start,
        "set": args.sets,
        "master": f"fmpy, {args.master}, plant restarts trials itself",
        **({"fmi_version": "3.0"} if args.fmi_version == 3 else {}),
    }

    return {
        "setup": setup,
        "preset": preset,
        "seeds": seeds,
        "names": names,
        "rows": rows,
        "jobs": jobs,
        "options": options,
        "plant_start": plant_start,
        "ctrl_start": ctrl_start,
        "nsets": nsets,
    }


def run(args, study):
    """The fmpy runs, the native comparison and speed figures, and the replay for Fig. 3."""
    setup, preset, seeds, names, jobs = (study[k] for k in ("setup", "preset", "seeds", "names", "jobs"))
    plant_start, ctrl_start, nsets = study["plant_start"], study["ctrl_start"], study["nsets"]
    print(
        f"Table I through fmpy ({preset['system']}, preset: {setup['preset']}, master: "
        f"{args.master}{', set ' + ' '.join(args.sets) if args.sets else ''}): "
        f"{args.runs} runs per algorithm, seeds {seeds[0]}..{seeds[-1]}, {args.jobs} processes"
    )
    t = time.perf_counter()
    results = play(jobs, args.jobs, "fmpy runs", setup["plant_fmu"], setup["ctrl_fmu"], names)
    fmpy_wall = time.perf_counter() - t
    summaries = {name: summarize([r for r in results if r["algorithm"] == name]) for name in names}
    steps = sum(r["steps"] for r in results)

    report = {"fmpy_wall_s": fmpy_wall, "steps": steps, "fmpy_steps_per_s": steps / fmpy_wall, "jobs": args.jobs}
    agreement = None
    if args.native:
        native, native_wall = run_native(
            seeds, args.lam, nsets, args.max_trials, args.success_steps, args.jobs, args.out / "native", setup["config"]
        )
        mismatches = [
            (r["algorithm"], r["seed"])
            for r in results
            if native[(r["algorithm"], r["seed"])]["trial_lengths"] != r["trial_lengths"]
        ]
        agreement = {"runs_compared": len(results), "mismatches": mismatches}
        report.update(
            {
                "native_wall_s": native_wall,
                "native_steps_per_s": steps / native_wall,
                "fmpy_over_native": fmpy_wall / native_wall,
            }
        )
        probe = seeds[:2]
        report["master_overhead"] = master_overhead(
            probe, args.lam, study["rows"], plant_start, ctrl_start, nsets, args.max_trials, args.success_steps, setup
        )
        report["raw_ctypes_us_per_6_calls"] = raw_ctypes_cost()
        if not args.preset and not args.sets:
            # The Table I workload's native cost per step, split into learner and plant (one core).
            with tempfile.TemporaryDirectory() as tmp:
                subprocess.run(
                    [
                        str(RUNNER),
                        "bench",
                        "--workload-only",
                        "--workload-runs",
                        str(args.runs),
                        "--out",
                        tmp,
                    ],
                    check=True,
                    capture_output=True,
                )
                report["table_i_workload"] = json.loads((Path(tmp) / "bench.json").read_text())["table_i_workload"]

    # Fig. 3: replay a successful run (of the last row, the traced one, first) and record its
    # successful trial; without any success, the longest trial of all runs.
    succ = [r for r in results if r["success"]]
    pick = (
        sorted(succ, key=lambda r: (r["algorithm"] != names[-1], r["trials"]))[0]
        if succ
        else max(results, key=lambda r: max(r["trial_lengths"]))
    )
    trial_no = pick["trials"] if pick["success"] else 1 + pick["trial_lengths"].index(max(pick["trial_lengths"]))
    lam = dict(study["rows"])[pick["algorithm"]]
    plant_fmu, ctrl_fmu = Fmu(setup["plant_fmu"]), Fmu(setup["ctrl_fmu"])
    replay = coupled_run(
        plant_fmu,
        ctrl_fmu,
        pick["seed"],
        plant_start,
        {**ctrl_start, "lambda": lam},
        args.max_trials,
        args.success_steps,
        setup["h"],
        record_trial=trial_no,
    )
    plant_fmu.close()
    ctrl_fmu.close()
    label = (
        f"{pick['algorithm']}, seed {pick['seed']}, trial {trial_no} "
        f"({'successful' if pick['success'] else 'longest trial, no run succeeded'})"
    )

    return {
        "results": results,
        "summaries": summaries,
        "steps": steps,
        "report": report,
        "agreement": agreement,
        "replay": replay,
        "label": label,
        "fmpy_wall": fmpy_wall,
        "native_wall": native_wall if args.native else None,
    }


def write(args, study, outcome):
    """table1.md, .json, .csv, benchmark.json and the plots; returns the table and the files written."""
    preset, options, names, setup = study["preset"], study["options"], study["names"], study["setup"]
    results, summaries, report, agreement = (outcome[k] for k in ("results", "summaries", "report", "agreement"))
    replay, label = outcome["replay"], outcome["label"]
    table = markdown_table(summaries, preset["system"])
    (args.out / "table1.md").write_text(
        f"# Table I through fmpy\n\n{table}\nOptions: `{json.dumps(options, ensure_ascii=False)}`\n"
    )
    (args.out / "table1.json").write_text(
        json.dumps(
            {"options": options, "summaries": summaries, "agreement": agreement, "runs": results},
            indent=1,
            ensure_ascii=False,
        )
    )
    with open(args.out / "table1.csv", "w") as f:
        f.write("algorithm,seed,success,trials,steps,trial_lengths\n")
        for r in results:
            lengths = ";".join(map(str, r["trial_lengths"]))
            f.write(f"{r['algorithm']},{r['seed']},{r['success']},{r['trials']},{r['steps']},{lengths}\n")
    (args.out / "benchmark.json").write_text(json.dumps(report, indent=1))
    files = [args.out / n for n in ("table1.md", "table1.json", "table1.csv", "benchmark.json")]
    if not args.no_plots:
        files += plots(
            results, names, args.out, replay.get("trajectory"), label, args.max_trials, args.success_steps, setup
        )

    return table, files


def tell(args, study, outcome, table, files):
    """Prints the table, the options, the speed figures and the agreement."""
    options, results, report, agreement = study["options"], outcome["results"], outcome["report"], outcome["agreement"]
    steps, fmpy_wall, native_wall = outcome["steps"], outcome["fmpy_wall"], outcome["native_wall"]
    print()
    print(table)
    print(f"options: {json.dumps(options, ensure_ascii=False)}")
    print(
        f"fmpy-coupled: {fmpy_wall:.1f} s wall for {steps} coupled steps ({steps / fmpy_wall:,.0f} steps/s on "
        f"{args.jobs} processes)"
    )
    if args.native:
        o = report["master_overhead"]
        print(
            f"native runner, same seeds: {native_wall:.1f} s wall ({steps / native_wall:,.0f} steps/s): fmpy/native "
            f"= {report['fmpy_over_native']:.2f}"
        )
        print(
            f"per coupled step, one process, seeds {o['seeds']}: fmpy {o['fmpy_us_per_step']:.2f} µs, native "
            f"{o['native_us_per_step']:.2f} µs, "
            f"master overhead {o['overhead_us_per_step']:.2f} µs (the 6 ctypes calls of a step cost "
            f"{report['raw_ctypes_us_per_6_calls']:.2f} µs here on their own)"
        )
        for w in report.get("table_i_workload", []):
            print(
                f"Table I workload, native, one core, {w['algorithm']}: {w['cycles_per_step']:.2f} cycles/step, "
                f"learner {w['learner_us_per_step']:.2f} µs, "
                f"plant {w['plant_us_per_step']:.2f} µs, native step {w['step_us']:.2f} µs"
            )
        bad = agreement["mismatches"]
        print(
            f"agreement with the native runner: {len(results) - len(bad)}/{len(results)} runs with identical "
            "per-trial lengths" + (f"; differing: {bad}" if bad else "")
        )
    print("wrote " + ", ".join(str(p.relative_to(ROOT)) if ROOT and p.is_relative_to(ROOT) else str(p) for p in files))
    if agreement and agreement["mismatches"]:
        sys.exit(1)


def main():
    args = parse_args()
    study = set_up(args)
    outcome = run(args, study)
    table, files = write(args, study, outcome)
    tell(args, study, outcome, table, files)


if __name__ == "__main__":
    main()
