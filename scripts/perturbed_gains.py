"""How few switching surfaces balance the pendubot: the exact bang-bang LQR gain (`adhdp-run
exact-lqr`) with each component perturbed by a relative Gaussian error, played frozen by
model_lqr on held-out starts through the native runner, against the unperturbed gain on the same
starts. Prints the share of the unperturbed gain's successes the perturbed gains keep, with a 95 %
bootstrap interval over the draws (seeded), and writes the draws as JSON.

    .venv/bin/python scripts/perturbed_gains.py                 # 40 draws of 5 %, 25 starts (seeds 2000-2024)
    .venv/bin/python scripts/perturbed_gains.py --sigma 0.02 --set theta2=0.0106
"""

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np
from pendubot_adhdp.paths import RUNNER

ROOT = Path(__file__).resolve().parents[1]


def held(weights, args, out):
    """The seeds among the starts the frozen gain of `weights` balances for a whole trial."""
    sets = [f"--set={s}" for s in args.set]
    command = [RUNNER, "table", "--runs", str(args.starts), "--first-seed", str(args.first_seed), "--quiet"]
    command += ["--set=algorithm=model_lqr", "--set=learning=false", f"--set=weights_file={weights}"]
    command += ["--set=max_trials=1", "--out", str(out), *sets]
    subprocess.run(command, check=True, capture_output=True)
    runs = json.loads((out / "table1.json").read_text())["cells"][0]["runs"]
    return {r["seed"] for r in runs if r["success"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sigma", type=float, default=0.05, help="relative standard deviation of each gain entry")
    parser.add_argument("--draws", type=int, default=40)
    parser.add_argument("--starts", type=int, default=25)
    parser.add_argument("--first-seed", type=int, default=2000, help="the starts' seeds (held out from every choice)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the perturbations")
    parser.add_argument("--set", action="append", default=[], help="adhdp-run key=value (repeatable)")
    parser.add_argument("--out", type=Path, default=ROOT / "results" / "perturbed_gains.json")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        exact = tmp / "exact.json"
        sets = [f"--set={s}" for s in args.set]
        subprocess.run([RUNNER, "exact-lqr", "--out", str(exact), *sets], check=True, capture_output=True)
        base = held(exact, args, tmp / "base")
        weights = json.loads(exact.read_text())
        k = np.array(weights["linear_model"]["design"]["k"])
        rng = np.random.default_rng(args.seed)
        draws = []
        for _ in range(args.draws):
            perturbed = k * (1 + args.sigma * rng.standard_normal(4))
            weights["linear_model"]["design"]["k"] = list(perturbed)
            path = tmp / "perturbed.json"
            path.write_text(json.dumps(weights))
            kept = held(path, args, tmp / "draw")
            draws.append({"k": list(perturbed), "held": sorted(kept), "kept": len(kept & base)})
    # The draws are the unit: a draw's starts share its gain.
    shares = np.array([d["kept"] / max(len(base), 1) for d in draws])
    means = np.random.default_rng(args.seed).choice(shares, (10_000, len(shares))).mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    print(
        f"exact gain: holds {len(base)} of {args.starts} starts; perturbed by {100 * args.sigma:g} % "
        f"({args.draws} draws): {100 * shares.mean():.0f} % [{100 * lo:.0f}, {100 * hi:.0f}] of those"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    record = {"sigma": args.sigma, "starts": args.starts, "first_seed": args.first_seed, "seed": args.seed}
    args.out.write_text(json.dumps({**record, "exact_holds": sorted(base), "draws": draws}, indent=1))


if __name__ == "__main__":
    main()
