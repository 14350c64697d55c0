#!/usr/bin/env python3
"""Merges the dist/ folders that scripts/build wrote on several platforms into one release folder:
each FMU with every platform's binaries (`fmu-pack merge`: its model description and resources
must be the same on every platform), each SSP packed again from the merged FMUs it holds
(`ssp-pack`), and every wheel of dist/wheels/. Run by scripts/release-merge; the release workflow
(.github/workflows/release.yml) calls it with the folders of its platform jobs.

    scripts/release-merge OUT DIST...
"""

import argparse
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXE = ".exe" if sys.platform == "win32" else ""
FMU_PACK = ROOT / "target" / "release" / f"fmu-pack{EXE}"
SSP_PACK = ROOT / "target" / "release" / f"ssp-pack{EXE}"


def ssp_components(ssp):
    """The FMU files an SSP holds, plant first, as ssp-pack takes them (its resources/ order)."""
    with zipfile.ZipFile(ssp) as z:
        return [Path(n).name for n in z.namelist() if n.startswith("resources/") and n.endswith(".fmu")]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="the release folder to write")
    ap.add_argument("dists", type=Path, nargs="+", help="the dist/ folder of each platform's build")
    args = ap.parse_args(argv)
    for tool in (FMU_PACK, SSP_PACK):
        if not tool.is_file():
            raise SystemExit(f"release-merge: {tool} is missing: run scripts/build")
    names = [sorted(p.name for p in d.glob("*.fmu")) for d in args.dists]
    for d, n in zip(args.dists[1:], names[1:], strict=True):
        if n != names[0]:
            raise SystemExit(f"release-merge: {d} holds {n}, {args.dists[0]} holds {names[0]}")
    if not names[0]:
        raise SystemExit(f"release-merge: no FMU in {args.dists[0]}")
    args.out.mkdir(parents=True, exist_ok=True)
    for name in names[0]:
        inputs = [str(d / name) for d in args.dists]
        subprocess.run([FMU_PACK, "merge", args.out / name, *inputs], check=True, stdout=subprocess.DEVNULL)
    for ssp in sorted(args.dists[0].glob("*.ssp")):
        fmus = [args.out / f for f in ssp_components(ssp)]
        subprocess.run([SSP_PACK, args.out / ssp.name, *fmus], check=True, stdout=subprocess.DEVNULL)
    wheels = [w for d in args.dists for w in sorted((d / "wheels").glob("*.whl"))]
    if wheels:
        (args.out / "wheels").mkdir(exist_ok=True)
        for w in wheels:
            shutil.copy2(w, args.out / "wheels" / w.name)
    print(f"release-merge: {len(names[0])} FMUs of {len(args.dists)} platforms and {len(wheels)} wheels in {args.out}")


if __name__ == "__main__":
    main()
