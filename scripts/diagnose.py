#!/usr/bin/env python3
"""Why the learner fails on the pendubot: recorded runs of a configuration (the defaults unless
--config/--set say otherwise), read four ways. Run it through scripts/diagnose.

1. How trials end: which bound is crossed, and the state in the modal coordinates of the
   linearization at upright (A from Pendubot.fmu itself): the fast and the slow unstable mode.
2. The learned switching surface sign(u(x)) at the end of each run beside the discrete LQR's
   sign(-Kx), on four slices of the state space (the other components 0).
3. The critic's J(t) against the discounted return actually obtained from t.
4. The oracle: at every `--oracle-every`-th step, the plant and the frozen learner are copied and
   played on after +tau_max and after -tau_max; the longer survival is the true better action,
   compared with the sign of dJ/du (the actor's gradient), of J(x,+1) - J(x,-1), and of u.

The runs come from `adhdp-run diagnose` (seeds given by --seeds; the same runs as the benchmark's
for those seeds). Writes results/diagnose/<name>/: the recordings, summary.json and the figures
failures.png, switching.png, critic_return.png and oracle.png."""

import argparse
import json
import subprocess

import numpy as np
from pendubot_adhdp.doc import replace_block
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.lqr import designs, linearize
from pendubot_adhdp.paths import DIST, ROOT, RUNNER
from pendubot_adhdp.report import pyplot, save_figure

Q = np.diag([10.0, 1.0, 10.0, 1.0])
R = np.array([[1.0]])
NAMES = ("q1", "dq1", "q2", "dq2")
UNITS = ("deg", "deg/s", "deg", "deg/s")


def record(args, out):
    cmd = [
        str(RUNNER),
        "diagnose",
        "--seeds",
        ",".join(map(str, args.seeds)),
        "--out",
        str(out),
        "--oracle-every",
        str(args.oracle_every),
        "--horizon",
        str(args.horizon),
    ]
    if args.config:
        cmd += ["--config", args.config]
    for s in args.set:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    return [json.loads((out / f"seed{s}.json").read_text()) for s in args.seeds]


def modes(A):
    """Right eigenvectors V and modal coordinates W = V^-1 of the two unstable modes, fast first."""
    lam, V = np.linalg.eig(A)
    lam, V = lam.real, V.real
    W = np.linalg.inv(V)
    unstable = [i for i in np.argsort(-lam) if lam[i] > 0][:2]
    return lam, V, W, unstable


def trial_ends(recs, V, W, unstable, window=100):
    """Per failed trial: the crossed bound, which unstable mode contributes more to the crossing
    component at the failure, and |z| of both unstable modes over the last `window` steps,
    normalised by each mode's |z| at the failure."""
    crossed = {"q1": 0, "q2": 0}
    dominant = {"fast": 0, "slow": 0}
    traces = []
    for rec in recs:
        q1_max = rec["config"]["plant"]["failure"]["q1_max"]
        x = np.array(rec["steps"]["x"])
        r = np.array(rec["steps"]["r"])
        start = 0
        for t in np.flatnonzero(r < 0):
            trial_start, start = start, t + 1
            xt = x[t]
            crossed["q1" if abs(xt[0]) >= q1_max else "q2"] += 1
            z = W[unstable] @ x[max(0, t - window) : t + 1].T
            zf = np.abs(z[:, -1])
            # The mode whose share of the crossing component is larger at the failure.
            k = 0 if abs(xt[0]) >= q1_max else 2
            fast, slow = (abs(z[m, -1] * V[k, unstable[m]]) for m in (0, 1))
            dominant["fast" if fast >= slow else "slow"] += 1
            if t - window >= trial_start:
                traces.append(np.abs(z) / np.maximum(zf[:, None], 1e-12))
    return crossed, dominant, np.array(traces)


def oracle_table(recs):
    rows = []
    for rec in recs:
        lengths = rec["trial_lengths"]
        n_trials = len(lengths)
        for s in rec["oracle"]:
            adv = s["survive_plus"] - s["survive_minus"]
            if adv == 0 or s["trial"] > n_trials:
                continue
            uc = rec["config"]["learner"]["Uc"]
            push = -(s["j"] - uc) * s["d_j_d_u"]
            rows.append(
                (
                    s["trial"] / max(n_trials, 1),
                    lengths[s["trial"] - 1] - s["step_in_trial"],
                    adv,
                    s["d_j_d_u"],
                    s["j_plus"] - s["j_minus"],
                    s["u"],
                    push,
                    *s["x"],
                )
            )
    return np.array(rows, float).reshape(-1, 11)


def agreement(a, truth):
    return float(np.mean(np.sign(a) == np.sign(truth))) if len(a) else float("nan")


def pendubot_readings(recs, args, out, summary, plt):
    """Readings 1 and 2, which need the pendubot's linearization; returns the discrete LQR gain."""
    plant = Fmu(DIST / "Pendubot.fmu")
    # theta1..theta5 by name, as the FMU takes them.
    A, B = linearize(plant, plant_start=recs[0]["config"]["plant"]["params"]["theta"])
    plant.close()
    _, K_d, _ = designs(A, B, Q, R)
    lam, V, W, unstable = modes(A)
    summary.update(
        {
            "eigenvalues": sorted(lam.tolist()),
            "fast_mode": V[:, unstable[0]].tolist(),
            "slow_mode": V[:, unstable[1]].tolist(),
            "lqr_gain": K_d.tolist(),
        }
    )

    # 1. How trials end.
    crossed, dominant, traces = trial_ends(recs, V, W, unstable)
    if len(traces):
        # Growth rate of the median modal amplitude over the last 0.8 s before the failures.
        med = np.median(traces[:, 1, :], axis=0)
        tt = np.arange(-traces.shape[2] + 1, 1) * 0.01
        sel = tt >= -0.8
        summary["closed_loop_growth_rate_per_s"] = float(np.polyfit(tt[sel], np.log(med[sel]), 1)[0])
        summary["growth_rate_trials"] = len(traces)
    summary["crossed"] = crossed
    summary["dominant_mode_at_failure"] = dominant
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    if len(traces):
        steps = np.arange(-traces.shape[2] + 1, 1) * 0.01
        for m, label in enumerate(
            (f"fast mode (λ = {lam[unstable[0]]:.2f} 1/s)", f"slow mode (λ = {lam[unstable[1]]:.2f} 1/s)")
        ):
            med = np.median(traces[:, m, :], axis=0)
            ax[0].semilogy(steps, med, label=label)
        ax[0].set_xlabel("time before the failure (s)")
        ax[0].set_ylabel("median |z| / |z at the failure|")
        ax[0].legend()
        ax[0].set_title(f"Unstable modes before a failure ({len(traces)} trials over {traces.shape[2] - 1} steps)")
    ax[1].bar(
        ["|q1| bound\ncrossed", "|q2| bound\ncrossed", "fast mode\ndominates", "slow mode\ndominates"],
        [crossed["q1"], crossed["q2"], dominant["fast"], dominant["slow"]],
        color=["C0", "C0", "C1", "C1"],
    )
    ax[1].set_title(f"{sum(crossed.values())} failed trials, seeds {args.seeds[0]}–{args.seeds[-1]}")
    save_figure(fig, out / "failures.png", dpi=110)

    # 2. Switching surfaces at the end of each run, against sign(-K x).
    fig, axes = plt.subplots(2, 4, figsize=(16, 7))
    agree = []
    for j, sl in enumerate(recs[0]["slices"]):
        a, b = np.array(sl["a"]), np.array(sl["b"])
        ia, ib = sl["axes"]
        grid = np.zeros((len(b), len(a), 4))
        grid[:, :, ia] = a[None, :]
        grid[:, :, ib] = b[:, None]
        lqr = np.sign(-(grid @ K_d))
        learned = np.mean([np.sign(np.array(r["slices"][j]["u"])) for r in recs], axis=0)
        agree.append(float(np.mean([np.mean(np.sign(np.array(r["slices"][j]["u"])) == lqr) for r in recs])))
        extent = [np.degrees(a[0]), np.degrees(a[-1]), np.degrees(b[0]), np.degrees(b[-1])]
        axes[0, j].imshow(learned, origin="lower", extent=extent, aspect="auto", cmap="coolwarm", vmin=-1, vmax=1)
        axes[0, j].set_title(f"learned: mean sign u over {len(recs)} runs")
        axes[1, j].imshow(lqr, origin="lower", extent=extent, aspect="auto", cmap="coolwarm", vmin=-1, vmax=1)
        axes[1, j].set_title(f"LQR sign(-Kx); agreement {agree[-1]:.0%}")
        for row in range(2):
            axes[row, j].set_xlabel(f"{NAMES[ia]} ({UNITS[ia]})")
            axes[row, j].set_ylabel(f"{NAMES[ib]} ({UNITS[ib]})")
    summary["switching_agreement_with_lqr"] = dict(zip(["q1-q2", "dq1-dq2", "q1-dq1", "q2-dq2"], agree, strict=False))
    save_figure(fig, out / "switching.png", dpi=100)

    return K_d


def pct(v):
    return "–" if v != v else f"{100 * v:.0f} %"


def write_doc(summary, out):
    """The figures under docs/img/ and a generated block of this diagnosis's numbers in
    docs/REPRODUCTION.md, between markers named after it (added before the study's reading if new)."""
    import shutil

    name = summary["name"]
    img = ROOT / "docs" / "img"
    img.mkdir(parents=True, exist_ok=True)
    for fig in ("failures", "switching", "critic_return", "oracle"):
        if (out / f"{fig}.png").exists():
            shutil.copy(out / f"{fig}.png", img / f"diagnose-{name}-{fig}.png")
    o, c = summary["oracle"], summary["critic_return_correlation"]
    pendubot = summary["system"] == "pendubot"
    what = (
        "the defaults"
        if not summary["config_sets"] and not summary["config"]
        else " ".join(filter(None, [summary["config"], *summary["config_sets"]]))
    )
    lines = [
        f"Configuration: {what} ({summary['system']}); seeds {summary['seeds'][0]}–{summary['seeds'][-1]} "
        f"({summary['successes']} of {len(summary['seeds'])} runs succeeded); "
        f"regenerated by `scripts/diagnose --name {name} --doc`"
        + (f" with `--config {summary['config']}`" if summary["config"] else "")
        + "".join(f" `--set {x}`" for x in summary["config_sets"])
        + ".",
        "",
        "| measure | value |",
        "|---|---|",
    ]
    if pendubot:
        sw = summary["switching_agreement_with_lqr"]
        lines += [
            f"| eigenvalues of A at upright (1/s) | {', '.join(f'{v:.2f}' for v in summary['eigenvalues'])} |",
            f"| failed trials: \\|q1\\| bound crossed / \\|q2\\| bound crossed | {summary['crossed']['q1']} / "
            f"{summary['crossed']['q2']} |",
            "| failed trials where the fast / slow unstable mode carries more of the crossing angle | "
            f"{summary['dominant_mode_at_failure']['fast']} / {summary['dominant_mode_at_failure']['slow']} |",
            "| growth rate of the slow modal coordinate over the last 0.8 s before a failure (1/s; trials of ≥ 1 s) "
            f"| {summary.get('closed_loop_growth_rate_per_s', float('nan')):.2f} "
            f"({summary.get('growth_rate_trials', 0)} trials) |",
            "| learned sign(u) = LQR sign(−Kx) on the slices q1–q2, dq1–dq2, q1–dq1, q2–dq2 | "
            f"{', '.join(pct(sw[k]) for k in ('q1-q2', 'dq1-dq2', 'q1-dq1', 'q2-dq2'))} |",
        ]
    lines += [
        "| correlation of J(t) with the discounted return: all steps / first 10 % / last 10 % of trials | "
        f"{c['all']:.2f} / {c['early']:.2f} / {c['late']:.2f} |",
        f"| oracle states where ±τ differ; median \\|advantage\\| | {o['states_with_a_difference']}; "
        f"{o['median_abs_advantage_steps']:.0f} step(s) |",
        f"| sign dJ/du right (all / first 20 % / last 20 % of the run) | {pct(o['d_j_d_u_agreement'])} / "
        f"{pct(o['d_j_d_u_agreement_early'])} / {pct(o['d_j_d_u_agreement_late'])} |",
        f"| sign of the actor's push −(J − U_c) dJ/du right | {pct(o['push_agreement'])} |",
        f"| sign of J(x, +1) − J(x, −1) right | {pct(o['compare_agreement'])} |",
        "| the actor's action right (all / ≥ 50 steps before the failure / 10–50 steps before) | "
        f"{pct(o['actor_agreement'])} / {pct(o['actor_agreement_over_50_steps_before_failure'])} / "
        f"{pct(o['actor_agreement_10_to_50_steps_before_failure'])} |",
    ]
    if pendubot:
        lines.append(f"| LQR's sign(−Kx) right at the same states | {pct(o['lqr_agreement'])} |")
    if "model_error" in summary:
        m = summary["model_error"]
        lines.append(
            "| the model's one-step prediction error, scaled state (median over the first / last 10 % of "
            f"the transitions) | {m['first_10pct']:.2g} / {m['last_10pct']:.2g} |"
        )
    figures = (("failures", "how trials end"), ("switching", "switching surfaces")) if pendubot else ()
    lines += [""] + [
        f"![{alt}](img/diagnose-{name}-{fig}.png)"
        for fig, alt in figures + (("critic_return", "critic against return"), ("oracle", "oracle"))
    ]
    doc = ROOT / "docs" / "REPRODUCTION.md"
    replace_block(
        doc,
        f"<!-- diagnose:{name}:begin (generated by scripts/diagnose) -->",
        f"<!-- diagnose:{name}:end -->",
        "\n".join(lines),
        heading=f"### Diagnosis: {name}",
    )
    print(f"rewrote the {name} block of {doc.relative_to(ROOT)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--name", default="defaults", help="results/diagnose/<name>")
    ap.add_argument("--config", help="a preset TOML, as for adhdp-run")
    ap.add_argument("--set", action="append", default=[], help="adhdp-run key=value (repeatable)")
    ap.add_argument("--seeds", type=lambda s: [int(v) for v in s.split(",")], default=list(range(10)))
    ap.add_argument("--oracle-every", type=int, default=20)
    ap.add_argument("--horizon", type=int, default=1000)
    ap.add_argument(
        "--doc",
        action="store_true",
        help="also copy the figures to docs/img/ and rewrite this name's block in docs/REPRODUCTION.md",
    )
    args = ap.parse_args()
    out = ROOT / "results" / "diagnose" / args.name
    out.mkdir(parents=True, exist_ok=True)
    recs = record(args, out)

    plt = pyplot()

    system = recs[0]["config"]["system"]
    summary = {
        "name": args.name,
        "system": system,
        "seeds": args.seeds,
        "config_sets": args.set,
        "config": args.config,
        "successes": sum(r["success"] for r in recs),
    }
    K_d = None
    if system == "pendubot":
        K_d = pendubot_readings(recs, args, out, summary, plt)
    # 3. J(t) against the discounted return from t.
    gamma = recs[0]["config"]["learner"]["gamma"]
    J, G, phase = [], [], []
    for rec in recs:
        j = np.array(rec["steps"]["j"])
        r = np.array(rec["steps"]["r"])
        trial = np.array(rec["steps"]["trial"])
        n = max(trial.max(), 1)
        fails = np.flatnonzero(r < 0)
        start = 0
        for t in fails:
            # Steps start..t-1 of the trial; t is the failure, whose reward -1 arrives at step t.
            k = np.arange(start, t)
            J.append(j[k])
            G.append(-(gamma ** (t - k - 1)))
            phase.append(trial[k] / n)
            start = t + 1
    J, G, phase = (np.concatenate(v) if v else np.zeros(0) for v in (J, G, phase))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for sel, label in ((phase <= 0.1, "first 10 % of the trials"), (phase > 0.9, "last 10 %")):
        ax[0].scatter(G[sel], J[sel], s=2, alpha=0.3, label=label)
    ax[0].plot([-1, 0], [-1, 0], "k--", lw=1)
    ax[0].set_xlabel("discounted return from t")
    ax[0].set_ylabel("critic J(t)")
    ax[0].legend(markerscale=5)
    corr = {
        lab: float(np.corrcoef(G[sel], J[sel])[0, 1]) if sel.sum() > 2 else float("nan")
        for sel, lab in ((phase <= 0.1, "early"), (phase > 0.9, "late"), (phase >= 0, "all"))
    }
    ax[0].set_title(f"J against the return (correlation early {corr['early']:.2f}, late {corr['late']:.2f})")
    bins = np.linspace(-1, 0, 21)
    idx = np.digitize(G, bins)
    ax[1].plot(
        [0.5 * (bins[i - 1] + bins[i]) for i in range(1, len(bins)) if np.any(idx == i)],
        [np.mean(J[idx == i]) for i in range(1, len(bins)) if np.any(idx == i)],
        "o-",
    )
    ax[1].plot([-1, 0], [-1, 0], "k--", lw=1)
    ax[1].set_xlabel("discounted return from t (binned)")
    ax[1].set_ylabel("mean J(t)")
    save_figure(fig, out / "critic_return.png", dpi=110)
    summary["critic_return_correlation"] = corr
    # The model's one-step prediction error (hdp's model network, model_lqr's linear model).
    e_m = np.concatenate([np.array(rec["steps"]["e_m"]) for rec in recs])
    e_m = e_m[e_m > 0]
    if len(e_m):
        tenth = max(1, len(e_m) // 10)
        summary["model_error"] = {
            "first_10pct": float(np.median(e_m[:tenth])),
            "last_10pct": float(np.median(e_m[-tenth:])),
        }
    summary["critic_mean_abs_error"] = float(np.mean(np.abs(J - G))) if len(J) else float("nan")

    # 4. The oracle.
    o = oracle_table(recs)
    phase, to_fail, adv, djdu, cmp, u, push = o[:, :7].T
    lqr_u = -(o[:, 7:] @ K_d) if K_d is not None else None
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    edges = np.linspace(0, 1, 6)
    centres = 0.5 * (edges[1:] + edges[:-1])
    series_a = [
        (djdu, "sign dJ/du"),
        (push, "the actor's push -(J - Uc) dJ/du"),
        (cmp, "sign J(x,+1) - J(x,-1)"),
        (u, "the actor's action"),
    ]
    series_b = [(djdu, "sign dJ/du"), (u, "the actor's action")]
    if lqr_u is not None:
        series_a.append((lqr_u, "LQR's sign(-Kx), same states"))
        series_b.append((lqr_u, "LQR's sign(-Kx)"))

    def agreement_panel(axis, xs, series, bins):
        """Each series' agreement with the true better action in each bin (a mask of the states)."""
        for values, label in series:
            axis.plot(xs, [agreement(values[b], adv[b]) for b in bins], "o-", label=label)
        axis.axhline(0.5, color="k", lw=0.8, ls=":")
        axis.set_ylim(0, 1)

    phase_bins = [(phase > lo) & (phase <= hi) for lo, hi in zip(edges[:-1], edges[1:], strict=False)]
    agreement_panel(ax[0], centres, series_a, phase_bins)
    ax[0].set_xlabel("position in the run (trial / trials played)")
    ax[0].set_ylabel("agreement with the true better action")
    ax[0].legend(fontsize=8)
    tf_edges = [0, 10, 20, 50, 100, 200, 10**9]
    labels = ["<10", "10-20", "20-50", "50-100", "100-200", ">200"]
    fail_bins = [(to_fail >= lo) & (to_fail < hi) for lo, hi in zip(tf_edges[:-1], tf_edges[1:], strict=False)]
    agreement_panel(ax[1], labels, series_b, fail_bins)
    ax[1].set_xlabel("steps until the trial's failure")
    ax[1].legend(fontsize=8)
    ax[1].set_title(f"{len(adv)} states; median |advantage| {np.median(np.abs(adv)):.0f} step(s)")
    save_figure(fig, out / "oracle.png", dpi=110)
    early, late = phase <= 0.2, phase > 0.8
    summary["oracle"] = {
        "states_with_a_difference": int(len(adv)),
        "median_abs_advantage_steps": float(np.median(np.abs(adv))) if len(adv) else float("nan"),
        "lqr_agreement": agreement(lqr_u, adv) if lqr_u is not None else None,
        "d_j_d_u_agreement": agreement(djdu, adv),
        "push_agreement": agreement(push, adv),
        "compare_agreement": agreement(cmp, adv),
        "actor_agreement": agreement(u, adv),
        "d_j_d_u_agreement_early": agreement(djdu[early], adv[early]),
        "d_j_d_u_agreement_late": agreement(djdu[late], adv[late]),
        "actor_agreement_early": agreement(u[early], adv[early]),
        "actor_agreement_late": agreement(u[late], adv[late]),
        "actor_agreement_over_50_steps_before_failure": agreement(u[to_fail >= 50], adv[to_fail >= 50]),
        "actor_agreement_10_to_50_steps_before_failure": agreement(
            u[(to_fail >= 10) & (to_fail < 50)], adv[(to_fail >= 10) & (to_fail < 50)]
        ),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    if args.doc:
        write_doc(summary, out)
    print(
        json.dumps(
            {
                k: summary.get(k)
                for k in (
                    "successes",
                    "crossed",
                    "dominant_mode_at_failure",
                    "switching_agreement_with_lqr",
                    "critic_return_correlation",
                    "oracle",
                )
            },
            indent=2,
        )
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
