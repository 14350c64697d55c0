"""Summary statistics of runs, as the native runner computes them (crates/experiment/src/stats.rs):
the 95 % Wilson interval of a success rate, and trials to success over the successful runs."""

import math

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
        "divergences": None if None in div else sum(div),
    }
