#!/usr/bin/env python3
"""Plays dist/PendubotADHDP.ssp in OMSimulator for several seeds and learners (ADHDP, ADHDP(λ),
model_lqr) and checks that every trial ended within the simulated time has the native runner's
length. OMSimulator is not a dependency of the project (CI cannot install it); give the path of an
OMSimulator binary:

    scripts/check-omsimulator /opt/OMSimulator/bin/OMSimulator --seeds 0,1,2,3 --stop-time 60

For each (seed, learner) a copy of the SSP gets those values in resources/plant.ssv and
resources/controller.ssv; OMSimulator writes a CSV result file, and a trial's length is the
plant's trial_steps at each sample with r = -1. Exits non-zero on any difference."""

import argparse
import csv
import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from pendubot_adhdp.params import native_run
from pendubot_adhdp.paths import RUNNER

ROOT = Path(__file__).resolve().parents[1]
SSP = ROOT / "dist" / "PendubotADHDP.ssp"
# The learners checked: (algorithm, lambda); the SSP's controller.ssv takes the algorithm's code.
LEARNERS = {"adhdp": ("adhdp", 0.0), "adhdp_lambda": ("adhdp", 0.85), "model_lqr": ("model_lqr", 0.85)}
ALGORITHM_CODES = {"adhdp": 0, "hdp": 1, "model_lqr": 2}


def with_values(src, dst, values):
    """A copy of the SSP whose .ssv files carry `values` ({(component, name): text}). A parameter
    the SSP does not bind (the shipped SSPs bind no Enumeration, which libcosim drops) is added as
    an Integer, with its connector in the SSD: OMSimulator sets an Enumeration through it."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            text = zin.read(item.filename).decode() if item.filename.endswith((".ssv", ".ssd")) else None
            for (component, name), value in values.items():
                if text is not None and item.filename == f"resources/{component}.ssv":
                    text, n = re.subn(
                        rf'(<ssv:Parameter name="{name}"><ssv:\w+ value=")[^"]*"', rf'\g<1>{value}"', text
                    )
                    if n == 0:
                        added = f'    <ssv:Parameter name="{name}"><ssv:Integer value="{value}"/></ssv:Parameter>\n'
                        text = text.replace("  </ssv:Parameters>", added + "  </ssv:Parameters>")
                if text is not None and item.filename == "SystemStructure.ssd":
                    start = text.index(f'<ssd:Component name="{component}"')
                    end = text.index("        </ssd:Connectors>", start)
                    if f'<ssd:Connector name="{name}"' not in text[start:end]:
                        connector = (
                            f'          <ssd:Connector name="{name}" kind="parameter"><ssc:Integer/></ssd:Connector>\n'
                        )
                        text = text[:end] + connector + text[end:]
            zout.writestr(item, text.encode() if text is not None else zin.read(item.filename))


def oms_lengths(oms, ssp, stop_time, workdir):
    result = workdir / "result.csv"
    proc = subprocess.run(
        [oms, str(ssp), f"--stopTime={stop_time}", f"--resultFile={result}"],
        capture_output=True,
        text=True,
        cwd=workdir,
    )
    if proc.returncode != 0 or not result.exists():
        raise SystemExit(f"OMSimulator failed:\n{proc.stdout}\n{proc.stderr}")
    with open(result) as f:
        rows = list(csv.DictReader(f))
    last = {}
    for r in rows:  # OMSimulator may write a point twice; keep its last row
        last[r["time"]] = r
    prefix = next(k for k in rows[0] if k.endswith("plant.trial_steps"))[: -len("trial_steps")]
    points = sorted(last.values(), key=lambda r: float(r["time"]))
    return [int(float(r[prefix + "trial_steps"])) for r in points if float(r[prefix + "r"]) < 0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("omsimulator", help="path of the OMSimulator binary")
    ap.add_argument("--seeds", type=lambda s: [int(v) for v in s.split(",")], default=[0, 1, 2, 3])
    ap.add_argument("--stop-time", type=float, default=60.0)
    ap.add_argument(
        "--learners",
        type=lambda s: s.split(","),
        default=list(LEARNERS),
        help=f"comma-separated, of {', '.join(LEARNERS)} (default all)",
    )
    args = ap.parse_args()
    failures = 0
    for learner in args.learners:
        algorithm, lam = LEARNERS[learner]
        for seed in args.seeds:
            with tempfile.TemporaryDirectory() as tmp:
                tmp = Path(tmp)
                ssp = tmp / "PendubotADHDP.ssp"
                values = {("plant", "seed"): seed, ("controller", "seed"): seed, ("controller", "lambda"): lam}
                with_values(SSP, ssp, {**values, ("controller", "algorithm"): ALGORITHM_CODES[algorithm]})
                got = oms_lengths(args.omsimulator, ssp, args.stop_time, tmp)
            run = native_run(seed, [f"algorithm={algorithm}", f"lambda={lam}"], runner=RUNNER)
            # The native run stops after 300 trials or at its successful trial, which never fails;
            # the co-simulation goes on until the stop time. Compare the trials both ended.
            native = run["trial_lengths"][:-1] if run["success"] else run["trial_lengths"]
            n = min(len(got), len(native))
            same = got[:n] == native[:n] and (not run["success"] or len(got) == n or got[n] >= run["trial_lengths"][-1])
            failures += not same
            ended = "succeeded" if run["success"] else "failed"
            print(
                f"{learner}, seed {seed}: {len(got)} trials ended in {args.stop_time:g} s; the first {n} identical "
                "to the native run "
                f"(which {ended} after {run['trials']} trials)"
                if same
                else f"{learner}, seed {seed}: DIFFERENT: {got[:8]} against {native[:8]}",
                flush=True,
            )
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
