#!/usr/bin/env python3
"""The learned controllers against linear designs on the same plant and the same starts.

Linearizes Pendubot.fmu at upright through the FMU itself, designs continuous and discrete LQR
controllers with python-control (Q = diag(10, 1, 10, 1), R = 1), and runs every contestant from the
same seeded start states of the benchmark's start distribution through the same Pendubot.fmu:

  - each LQR design as the learner's actuator, bang-bang 0.5 sign(-Kx), and saturated,
    clip(-Kx, +-0.5);
  - every learner of ADHDPController.fmu trained by the benchmark's protocol and frozen
    (learning = false, loaded from its weights file; trained first when the file is absent):
    ADHDP(λ), ADHDP, HDP(λ) and model_lqr;
  - the pretrained controllers packed in ADHDPController.fmu (pretrained = true, learning = false).

For model_lqr it also sets the gain it learned beside python-control's dlqr of the exact model (the
linearization through the FMU, discretized by zero-order hold) for the same cost (the learner's
lqr_weights and lqr_r), with their relative difference.

Writes results/compare/ (JSON, CSV, Markdown, PNG) and prints the table. Run it through
scripts/compare."""

import argparse
import json
import math
import time
import zipfile
from multiprocessing import Pool
from pathlib import Path

import numpy as np
from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import HANDED, Fmu, hand_over
from pendubot_adhdp.lqr import designs, linearize
from pendubot_adhdp.params import choices
from pendubot_adhdp.paths import DIST, ROOT
from pendubot_adhdp.report import Z95, pyplot, save_figure, wilson

Q = np.diag([10.0, 1.0, 10.0, 1.0])
# Each learner: its name, the controller start values it trains with, its weights file.
LEARNERS = (
    ("ADHDP(λ)", {"algorithm": "adhdp", "lambda": 0.85}, "adhdp_lambda.json"),
    ("ADHDP", {"algorithm": "adhdp", "lambda": 0.0}, "adhdp.json"),
    ("HDP(λ)", {"algorithm": "hdp", "lambda": 0.85}, "hdp_lambda.json"),
    ("model_lqr", {"algorithm": "model_lqr"}, "model_lqr.json"),
)
R = np.array([[1.0]])
TAU_MAX = 0.5
H = 0.01
STATE = ("q1", "dq1", "q2", "dq2")


def mean_ci(values):
    v = np.asarray(values, float)
    if len(v) < 2:
        return float(v.mean()) if len(v) else float("nan"), float("nan")
    return float(v.mean()), float(Z95 * v.std(ddof=1) / math.sqrt(len(v)))


def episode(job):
    """One contestant from one start: the plant's first trial, without reset, for `steps` steps.
    A start is either a seed of the start distribution or explicit (q1_0, q2_0)."""
    contestant, start, steps, record = job
    plant_start = {"reset_on_failure": False}
    codes = choices(HANDED["ctrl"].vars["algorithm"])
    if isinstance(start, int):
        plant_start["seed"] = start
    else:
        plant_start.update(q_spread=0.0, q1_0=start[0], q2_0=start[1])
    plant = HANDED["plant"].instance("plant", **plant_start)
    pv = [plant.fmu.vr(n) for n in STATE]
    tau_vr, failed_vr = plant.fmu.vr("tau"), plant.fmu.vr("failed")
    ctrl = None
    if contestant["kind"] == "learned":
        source = (
            {"pretrained": True} if contestant["weights"] == "pretrained" else {"weights_file": contestant["weights"]}
        )
        algorithm = codes[contestant["algorithm"]]
        ctrl = HANDED["ctrl"].instance("ctrl", learning=False, seed=0, algorithm=algorithm, **source)
        cv = [ctrl.fmu.vr(n) for n in ("q1", "dq1", "q2", "dq2", "r")]
        ctau = ctrl.fmu.vr("tau")
    K = np.array(contestant.get("K", [0, 0, 0, 0]))
    xs, taus, survived = [], [], steps
    for k in range(steps):
        x = plant.slave.getReal(pv)
        if ctrl is not None:
            ctrl.slave.setReal(cv, x + [0.0])
            ctrl.step(H)
            tau = ctrl.slave.getReal([ctau])[0]
        else:
            u = -float(K @ np.array(x))
            tau = (
                float(np.clip(u, -TAU_MAX, TAU_MAX))
                if contestant["actuator"] == "saturated"
                else (TAU_MAX if u > 0 else -TAU_MAX)
            )
        plant.slave.setReal([tau_vr], [tau])
        plant.step(H)
        xs.append(x)
        taus.append(tau)
        if plant.slave.getBoolean([failed_vr])[0]:
            survived = k + 1
            break
    plant.close()
    if ctrl is not None:
        ctrl.close(terminate=False)
    xs, taus = np.array(xs), np.array(taus)
    out = {
        "contestant": contestant["name"],
        "start": start,
        "survived": survived,
        "balanced": survived >= steps and len(xs) == steps,
        "rms_q1": float(np.sqrt(np.mean(xs[:, 0] ** 2))),
        "rms_q2": float(np.sqrt(np.mean(xs[:, 2] ** 2))),
        "switches_per_s": float(np.count_nonzero(np.diff(np.sign(taus))) / (len(taus) * H)) if len(taus) > 1 else 0.0,
    }
    if record:
        out["trajectory"] = np.column_stack([xs[:, 0], xs[:, 2], taus]).tolist()
    return out


def train(weights, settings, seeds):
    """Trains a learner (controller start values `settings`) under the benchmark's protocol and
    saves its weights at the end of the first successful run among `seeds` (or of the run with
    the longest trial)."""
    plant, ctrl = Fmu(DIST / "Pendubot.fmu"), Fmu(DIST / "ADHDPController.fmu")
    codes = choices(ctrl.vars["algorithm"])
    settings = {**settings, "algorithm": codes[settings["algorithm"]]}
    best = None
    for seed in seeds:
        tmp = weights.with_suffix(f".seed{seed}.json")
        r = coupled_run(plant, ctrl, seed, {}, {**settings, "weights_file": str(tmp)})
        score = (r["success"], max(r["trial_lengths"]))
        if best is None or score > best[0]:
            best = (score, seed, tmp)
        if r["success"]:
            break
    best[2].replace(weights)
    for f in weights.parent.glob(weights.stem + ".seed*.json"):
        f.unlink()
    plant.close()
    ctrl.close()
    return {"seed": best[1], "success": best[0][0], "longest_trial": best[0][1]}


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--starts", type=int, default=100, help="seeded start states (default 100)")
    ap.add_argument("--steps", type=int, default=6000, help="horizon per start (default 6000 = 60 s)")
    ap.add_argument("--grid", type=int, default=21, help="region-of-attraction grid points per axis (default 21)")
    ap.add_argument("--grid-deg", type=float, default=3.0, help="half-width of the grid in q1 and q2 (deg)")
    ap.add_argument("--grid-steps", type=int, default=1000, help="horizon of each grid point (default 1000 = 10 s)")
    ap.add_argument("--train-seeds", type=int, default=100, help="seeds tried when training the learners")
    ap.add_argument("--jobs", type=int, default=None)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "compare")
    ap.add_argument("--weights", type=Path, default=ROOT / "results" / "weights")
    return ap.parse_args()


def set_up(args):
    """The linearization, both LQR designs and the contestants (training the learners if needed)."""
    args.out.mkdir(parents=True, exist_ok=True)
    args.weights.mkdir(parents=True, exist_ok=True)

    plant = Fmu(DIST / "Pendubot.fmu")
    A, B = linearize(plant)
    plant.close()
    K_c, K_d, sys_d = designs(A, B, Q, R, H)
    print(
        f"linearization at upright through Pendubot.fmu:\nA =\n{np.array2string(A, precision=3)}\nB = "
        f"{np.array2string(B.ravel(), precision=3)}"
    )
    print(
        f"continuous LQR K = {np.array2string(K_c, precision=3)}; discrete LQR (ZOH, 10 ms) K = "
        f"{np.array2string(K_d, precision=3)}"
    )

    training = {}
    learned = []
    for name, settings, file in LEARNERS:
        path = args.weights / file
        if not path.exists():
            print(f"training {name} (no {path} yet) ...", flush=True)
            training[name] = train(path, settings, range(args.train_seeds))
            print(f"  {training[name]}")
        learned.append(
            {"name": f"{name} (frozen)", "kind": "learned", "weights": str(path), "algorithm": settings["algorithm"]}
        )
    # The weights packed in ADHDPController.fmu (scripts/pretrain), as a user gets them.
    ctrl = Fmu(DIST / "ADHDPController.fmu")
    packed = [n.removeprefix("resources/pretrained-").removesuffix(".json") for n in names_in(ctrl, "pretrained-")]
    ctrl.close()
    for algorithm in packed:
        label = f"pretrained {algorithm} (packaged, frozen)"
        learned.append({"name": label, "kind": "learned", "weights": "pretrained", "algorithm": algorithm})
    gain = learned_gain(args.weights / "model_lqr.json", A, B)
    contestants = [
        {"name": "LQR bang-bang", "kind": "lqr", "K": K_c.tolist(), "actuator": "bang-bang"},
        {"name": "LQR saturated", "kind": "lqr", "K": K_c.tolist(), "actuator": "saturated"},
        {"name": "discrete LQR bang-bang", "kind": "lqr", "K": K_d.tolist(), "actuator": "bang-bang"},
        {"name": "discrete LQR saturated", "kind": "lqr", "K": K_d.tolist(), "actuator": "saturated"},
    ] + learned

    return {
        "A": A,
        "B": B,
        "K_c": K_c,
        "K_d": K_d,
        "sys_d": sys_d,
        "training": training,
        "contestants": contestants,
        "model_lqr_gain": gain,
    }


def names_in(fmu, prefix):
    """The files of an FMU's resources/ whose names start with `prefix`."""
    with zipfile.ZipFile(fmu.path) as z:
        return sorted(n for n in z.namelist() if n.startswith(f"resources/{prefix}"))


def learned_gain(weights, A, B):
    """model_lqr's learned gain against control.dlqr of the exact model (ZOH at 10 ms of the
    linearization through the FMU) for the learner's own cost, read from the FMU's start values."""
    import control

    ctrl = Fmu(DIST / "ADHDPController.fmu")
    start = {n: float(ctrl.vars[n].start) for n in ("lqr_q1", "lqr_dq1", "lqr_q2", "lqr_dq2", "lqr_r")}
    ctrl.close()
    Q_lqr = np.diag([start["lqr_q1"], start["lqr_dq1"], start["lqr_q2"], start["lqr_dq2"]])
    sys_d = control.c2d(control.ss(A, B, np.eye(4), np.zeros((4, 1))), H, method="zoh")
    K_exact = np.asarray(control.dlqr(sys_d.A, sys_d.B, Q_lqr, [[start["lqr_r"]]])[0]).ravel()
    design = json.loads(weights.read_text())["linear_model"]["design"]
    K = np.array(design["k"])
    out = {
        "learned": K.tolist(),
        "exact_dlqr": K_exact.tolist(),
        "relative_difference": float(np.linalg.norm(K - K_exact) / np.linalg.norm(K_exact)),
        "Q": np.diag(Q_lqr).tolist(),
        "R": start["lqr_r"],
    }
    print(
        f"model_lqr's learned gain K = {np.array2string(K, precision=3)} against control.dlqr of the exact model "
        f"{np.array2string(K_exact, precision=3)} (Q = diag{tuple(out['Q'])}, R = {out['R']}): relative difference "
        f"{out['relative_difference']:.3g}"
    )
    return out


def run(args, contestants):
    """Every contestant from the seeded starts, on the region-of-attraction grid, and one response."""
    from tqdm import tqdm

    jobs = [(c, s, args.steps, False) for c in contestants for s in range(args.starts)]
    half = math.radians(args.grid_deg)
    axis = np.linspace(-half, half, args.grid)
    grid_jobs = [(c, (float(a), float(b)), args.grid_steps, False) for c in contestants for a in axis for b in axis]
    common = (math.radians(1.0), math.radians(-0.5))
    response_jobs = [(c, common, 500, True) for c in contestants]
    t = time.perf_counter()
    # The workers use the FMUs unpacked here once, which are removed after the runs.
    with (
        Fmu(DIST / "Pendubot.fmu") as plant,
        Fmu(DIST / "ADHDPController.fmu") as ctrl,
        Pool(args.jobs, initializer=hand_over, initargs=(plant, ctrl)) as pool,
    ):
        episodes = list(tqdm(pool.imap(episode, jobs, chunksize=4), total=len(jobs), desc="starts", disable=None))
        grid = list(
            tqdm(pool.imap(episode, grid_jobs, chunksize=8), total=len(grid_jobs), desc="ROA grid", disable=None)
        )
        responses = pool.map(episode, response_jobs)
    wall = time.perf_counter() - t

    return {"episodes": episodes, "grid": grid, "responses": responses, "wall": wall, "axis": axis, "common": common}


def tabulate(args, contestants, episodes):
    """The summary rows, their Markdown table and its note."""
    rows = []
    for c in contestants:
        es = [e for e in episodes if e["contestant"] == c["name"]]
        k = sum(e["balanced"] for e in es)
        ttf = [e["survived"] for e in es if not e["balanced"]]
        rows.append(
            {
                "contestant": c["name"],
                "balanced": k,
                "starts": len(es),
                "balanced_ci95": wilson(k, len(es)),
                "time_to_failure_s": mean_ci([s * H for s in ttf]) if ttf else (None, None),
                "failures": len(ttf),
                "rms_q1_deg": mean_ci([math.degrees(e["rms_q1"]) for e in es]),
                "rms_q2_deg": mean_ci([math.degrees(e["rms_q2"]) for e in es]),
                "switches_per_s": mean_ci([e["switches_per_s"] for e in es]),
            }
        )

    def fmt(m, digits=2):
        if m[0] is None:
            return "–"
        return f"{m[0]:.{digits}f}" if math.isnan(m[1]) else f"{m[0]:.{digits}f} ± {m[1]:.{digits}f}"

    table = [
        "| contestant | balanced 60 s (95 % CI) | mean time to failure (s, failures only) | RMS q1 (deg) | RMS q2 "
        "(deg) | torque switches per s |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lo, hi = r["balanced_ci95"]
        table.append(
            f"| {r['contestant']} | {r['balanced']}/{r['starts']} [{100 * lo:.0f} %, {100 * hi:.0f} %] | "
            f"{fmt(r['time_to_failure_s'])} ({r['failures']}) | {fmt(r['rms_q1_deg'], 3)} | "
            f"{fmt(r['rms_q2_deg'], 3)} | {fmt(r['switches_per_s'], 1)} |"
        )
    table = "\n".join(table) + "\n"
    note = (
        f"{args.starts} seeded starts (seeds 0–{args.starts - 1} of the plant's start distribution, q_spread = 1°, "
        "zero speed), "
        f"horizon {args.steps} steps of 10 ms; ± are 95 % intervals of the mean over starts. Q = diag(10, 1, 10, 1), "
        "R = 1."
    )
    print()
    print(table)
    print(note)

    return rows, table, note


def write(args, study, played, rows, table, note):
    """The plots, compare.json, compare.md and compare.csv."""
    A, B, K_c, K_d, sys_d, training, contestants = (
        study[k] for k in ("A", "B", "K_c", "K_d", "sys_d", "training", "contestants")
    )
    episodes, grid, responses, wall, axis, common = (
        played[k] for k in ("episodes", "grid", "responses", "wall", "axis", "common")
    )
    plt = pyplot()

    cols = 3
    nrow = math.ceil(len(contestants) / cols)
    fig, axes = plt.subplots(nrow, cols, figsize=(4 * cols, 3.8 * nrow), squeeze=False, layout="constrained")
    extent = [-args.grid_deg, args.grid_deg, -args.grid_deg, args.grid_deg]
    for ax, c in zip(axes.flat, contestants, strict=False):
        img = np.array(
            [
                [
                    next(
                        g["survived"]
                        for g in grid
                        if g["contestant"] == c["name"] and g["start"] == (float(a), float(b))
                    )
                    for a in axis
                ]
                for b in axis
            ]
        )
        im = ax.imshow(img, origin="lower", extent=extent, vmin=0, vmax=args.grid_steps, cmap="viridis", aspect="auto")
        ax.set_title(c["name"], fontsize=9)
        ax.set_xlabel("q1(0) (deg)")
        ax.set_ylabel("q2(0) (deg)")
    for ax in list(axes.flat)[len(contestants) :]:
        ax.axis("off")
    fig.colorbar(im, ax=axes.ravel().tolist(), label=f"steps survived (of {args.grid_steps})")
    fig.suptitle("Region of attraction: initial q1 × q2, zero speed")
    roa = args.out / "roa_maps.png"
    save_figure(fig, roa, dpi=110, tight=False)

    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for r in responses:
        tr = np.array(r["trajectory"])
        tt = np.arange(len(tr)) * H
        a1.plot(tt, np.degrees(tr[:, 0]), label=r["contestant"], lw=1)
        a2.plot(tt, np.degrees(tr[:, 1]), lw=1)
        a3.plot(tt, tr[:, 2], lw=0.6)
    a1.set_ylabel("q1 (deg)"), a2.set_ylabel("q2 (deg)"), a3.set_ylabel("tau (N.m)"), a3.set_xlabel("time (s)")
    a1.legend(fontsize=7, ncol=2)
    fig.suptitle(
        f"Time responses from q1 = {math.degrees(common[0]):.1f}°, q2 = {math.degrees(common[1]):.1f}°, zero speed"
    )
    resp = args.out / "time_responses.png"
    save_figure(fig, resp, dpi=110)

    doc = {
        "A": A.tolist(),
        "B": B.ravel().tolist(),
        "Ad": sys_d.A.tolist(),
        "Bd": np.asarray(sys_d.B).ravel().tolist(),
        "Q": Q.tolist(),
        "R": R.tolist(),
        "K_continuous": K_c.tolist(),
        "K_discrete": K_d.tolist(),
        "training": training,
        "model_lqr_gain": study["model_lqr_gain"],
        "rows": rows,
        "episodes": episodes,
        "grid": grid,
        "wall_s": wall,
    }
    (args.out / "compare.json").write_text(json.dumps(doc, indent=1, ensure_ascii=False))
    g = study["model_lqr_gain"]
    gain = (
        f"model_lqr's learned gain K = {fmt_vector(g['learned'])} against control.dlqr of the exact model "
        f"{fmt_vector(g['exact_dlqr'])} for its cost (Q = diag{tuple(g['Q'])}, R = {g['R']}): relative difference "
        f"{g['relative_difference']:.3g}."
    )
    (args.out / "compare.md").write_text(f"# Learned vs linear controllers\n\n{table}\n{note}\n\n{gain}\n")
    with open(args.out / "compare.csv", "w") as f:
        f.write("contestant,start_seed,survived_steps,balanced,rms_q1_rad,rms_q2_rad,switches_per_s\n")
        for e in episodes:
            f.write(
                f"{e['contestant']},{e['start']},{e['survived']},{e['balanced']},{e['rms_q1']},{e['rms_q2']},{e['switches_per_s']}\n"
            )
    print(
        f"{wall:.0f} s; wrote "
        + ", ".join(
            str(p) for p in (args.out / "compare.md", args.out / "compare.json", args.out / "compare.csv", roa, resp)
        )
    )


def fmt_vector(v):
    return "(" + ", ".join(f"{x:.2f}" for x in v) + ")"


def main():
    args = parse_args()
    study = set_up(args)
    played = run(args, study["contestants"])
    rows, table, note = tabulate(args, study["contestants"], played["episodes"])
    write(args, study, played, rows, table, note)


if __name__ == "__main__":
    main()
