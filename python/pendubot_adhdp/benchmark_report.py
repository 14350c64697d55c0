"""The benchmark's report (pendubot_adhdp.benchmark): its Markdown table beside the published
figures, and its plots."""

from pendubot_adhdp.report import (
    interval_text,
    published,
    published_rows,
    pyplot,
    rate_text,
    save_figure,
    trials_text,
)


def markdown_table(summaries, system="pendubot"):
    """The played rows beside their published figures, then the published rows none of them
    played (the paper's Table I beside model_lqr or HDP), as the native runner's table has them."""
    rows = [
        "| algorithm | success | 95 % CI (Wilson) | trials to success (mean ± sd) | published success | published "
        "trials |",
        "|---|---|---|---|---|---|",
    ]
    for name, s in summaries.items():
        ps, pt = published(system, name)
        rows.append(f"| {name} | {rate_text(s)} | {interval_text(s)} | {trials_text(s)} | {ps} | {pt} |")
    for name, source, ps, pt in published_rows(system):
        if name not in summaries:
            rows.append(f"| {name} ({source}) | | | | {ps} | {pt} |")
    return "\n".join(rows) + "\n"


def plots(results, names, out, trajectory, trajectory_label, max_trials, success_steps, setup):
    plt = pyplot()
    import numpy as np

    files = []
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, colour in zip(names, ("tab:blue", "tab:red"), strict=False):
        runs = [r for r in results if r["algorithm"] == name]
        # A run that succeeded at trial k keeps balancing: its later trials count as successes.
        grid = np.array(
            [
                [r["trial_lengths"][k] if k < len(r["trial_lengths"]) else success_steps for k in range(max_trials)]
                for r in runs
            ],
            float,
        )
        k = np.arange(1, max_trials + 1)
        q25, q50, q75 = np.percentile(grid, [25, 50, 75], axis=0)
        ax.plot(k, q50, color=colour, label=f"{name}: median over {len(runs)} runs")
        ax.fill_between(k, q25, q75, color=colour, alpha=0.2, label=f"{name}: quartiles")
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel(f"trial length (steps of {1000 * setup['h']:.0f} ms)")
    ax.axhline(success_steps, color="grey", ls=":", lw=1)
    ax.set_title("Learning curves (fmpy-coupled FMUs)")
    ax.legend(fontsize=8)
    files.append(out / "learning_curves.png")
    save_figure(fig, files[-1], dpi=120)

    if trajectory:
        x = np.array(trajectory)
        t = np.arange(len(x)) * setup["h"]
        fig, ax = plt.subplots(figsize=(8, 4))
        if setup["system"] == "cartpole":
            ax.plot(t, np.degrees(x[:, 0]), label="pole angle theta (deg)")
            ax.plot(t, x[:, 2], label="cart position x (m)")
            ax.set_ylabel("deg, m")
        else:
            ax.plot(t, np.degrees(x[:, 0]), label="angle1 q1")
            ax.plot(t, np.degrees(x[:, 2]), label="angle2 q2")
            ax.set_ylabel("angle (deg)")
        ax.set_xlabel("time (s)")
        ax.set_title(trajectory_label)
        ax.legend()
        files.append(out / "fig3_angles.png")
        save_figure(fig, files[-1], dpi=120)

    fig, ax = plt.subplots(figsize=(8, 4))
    bins = np.linspace(0, max_trials, 31)
    for name, colour in zip(names, ("tab:blue", "tab:red"), strict=False):
        trials = [r["trials"] for r in results if r["algorithm"] == name and r["success"]]
        failed = sum(1 for r in results if r["algorithm"] == name and not r["success"])
        ax.hist(
            trials, bins=bins, alpha=0.5, color=colour, label=f"{name}: {len(trials)} successes, {failed} runs without"
        )
    ax.set_xlabel("trials to success")
    ax.set_ylabel("runs")
    ax.set_title("Distribution of trials to success")
    ax.legend(fontsize=8)
    files.append(out / "trials_to_success.png")
    save_figure(fig, files[-1], dpi=120)
    return files
