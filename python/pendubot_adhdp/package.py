"""`pendubot-adhdp-package INTERFACE [--out DIR] [--force]`: a learning controller FMU for your own
plant, packaged from a plant interface file (docs/own-plant.md) with the library of the
ADHDPController FMUs this package carries. Writes <DIR>/<plant>Controller.fmu (FMI 2.0) and
<plant>Controller-fmi3.fmu, both or neither; the native runner `adhdp-run package` does the work."""

import argparse
import subprocess
import sys
from pathlib import Path

from .paths import DIST, RUNNER


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("interface", type=Path, help="the plant interface file (TOML)")
    ap.add_argument("--out", type=Path, default=Path.cwd(), help="where the FMUs go (default: this directory)")
    ap.add_argument("--force", action="store_true", help="write over files that are not controllers it packaged")
    args = ap.parse_args(argv)
    if not RUNNER.is_file():
        raise SystemExit(f"pendubot-adhdp-package: no native runner at {RUNNER}: build the project (scripts/build)")
    # The runner creates --out, and only once both FMUs are complete.
    cmd = [str(RUNNER), "package", str(args.interface), "--from", str(DIST), "--out", str(args.out)]
    cmd += ["--force"] if args.force else []
    sys.exit(subprocess.run(cmd).returncode)


if __name__ == "__main__":
    main()
