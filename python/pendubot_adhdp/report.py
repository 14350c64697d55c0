"""The one report module of the scripts: summary statistics of runs as the native runner computes
them (crates/experiment/src/stats.rs: the 95 % Wilson interval of a success rate, trials to
success over the successful runs), their text in tables, Markdown tables, JSON files, figures, and
the published figures results are set beside (crates/experiment/published.json)."""

import json
import math
from functools import cache
from pathlib import Path

Z95 = 1.959963984540054


def wilson(k, n):
    """95 % Wilson score interval for k successes out of n."""
    if n == 0:
        return 0.0, 1.0
    p, z2 = k / n, Z95 * Z95
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def summarize(runs):
    """Success rate, its interval, and the mean and sample sd of trials over successful runs;
    divergences summed when every run reports them."""
    trials = [r["trials"] for r in runs if r["success"]]
    n, k = len(runs), len(trials)
    mean = sum(trials) / k if k else None
    sd = math.sqrt(sum((t - mean) ** 2 for t in trials) / (k - 1)) if k > 1 else None
    div = [r.get("divergences") for r in runs]
    return {
        "runs": n,
        "successes": k,
        "success_rate": k / n if n else 0.0,
        "success_ci95": list(wilson(k, n)),
        "trials_mean": mean,
        "trials_sd": sd,
        "trials_max": max(trials) if trials else None,
        "divergences": None if None in div else sum(div),
    }


from .paths import PUBLISHED  # noqa: E402


@cache
def _published():
    return json.loads(PUBLISHED.read_text())


def published(system, name):
    """(success, trials) as text beside a result, or ("", ""): the one file adhdp-run reads too."""
    entry = _published().get(system, {}).get(name)
    return (entry["success"], entry["trials_text"]) if entry else ("", "")


def published_rows(system):
    """Every published row of a system: (name, source, success, trials), in adhdp-run's order."""
    entries = _published().get(system, {})
    return [(name, e["source"], e["success"], e["trials_text"]) for name, e in sorted(entries.items())]


def trials_text(s, sd=True):
    """Trials to success over the successful runs: "mean ± sd", "mean" or "–"."""
    if s["trials_mean"] is None:
        return "–"
    if not sd or s["trials_sd"] is None:
        return f"{s['trials_mean']:.1f}"
    return f"{s['trials_mean']:.1f} ± {s['trials_sd']:.1f}"


def rate_text(s):
    """ "16 % (16/100)"."""
    return f"{100 * s['success_rate']:.0f} % ({s['successes']}/{s['runs']})"


def interval_text(s, unit=" %"):
    """The 95 % Wilson interval: "[10 %, 24 %]" (or "[10, 24]" with unit="")."""
    lo, hi = s["success_ci95"]
    return f"[{100 * lo:.0f}{unit}, {100 * hi:.0f}{unit}]"


def cell_text(s, sd=True, diverged=True):
    """One cell of a study table: "16 % [10, 24] · 150.2 ± 60.1", with diverged steps if any."""
    diverged = f" · {s['divergences']} diverged steps" if diverged and s.get("divergences") else ""
    return f"{100 * s['success_rate']:.0f} % {interval_text(s, unit='')} · {trials_text(s, sd)}{diverged}"


def markdown(header, rows):
    """A Markdown table: a header row, the rule, then the rows (lists of cells)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def write_json(path, doc, indent=1):
    Path(path).write_text(json.dumps(doc, indent=indent, ensure_ascii=False))


def pyplot():
    """matplotlib's pyplot on the file-only Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path, dpi=110, tight=True):
    """Lays the figure out (unless `tight` is False), writes it to `path` and closes it."""
    import matplotlib.pyplot as plt

    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
