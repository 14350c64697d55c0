"""Where the package finds what the project builds: the FMUs and SSPs, the interface files and
presets, the published figures and the native runner `adhdp-run`.

Installed from the wheel, the files are package data under `pendubot_adhdp/data/` and the runner
is a command of the environment; in a checkout (`scripts/setup` puts `python/` on the path of
.venv) they are the checkout's `dist/`, `interfaces/`, `presets/`,
`crates/experiment/published.json` and `target/release/adhdp-run`. Standard library only: the
sweep workers import it without fmpy."""

import shutil
import sysconfig
import tomllib
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
DATA = PACKAGE / "data"
# The wheel's build writes data/; a checkout has none (it is ignored by git).
INSTALLED = (DATA / "fmus").is_dir()
# The checkout's root, or None in an installed package (which knows no checkout).
ROOT = None if INSTALLED else PACKAGE.parents[1]

if INSTALLED:
    DIST = DATA / "fmus"
    INTERFACES = DATA / "interfaces"
    PRESETS = DATA / "presets"
    PUBLISHED = DATA / "published.json"
    _runner = Path(sysconfig.get_path("scripts")) / "adhdp-run"
    RUNNER = _runner if _runner.exists() else Path(shutil.which("adhdp-run") or _runner)
else:
    DIST = ROOT / "dist"
    INTERFACES = ROOT / "interfaces"
    PRESETS = ROOT / "presets"
    PUBLISHED = ROOT / "crates" / "experiment" / "published.json"
    RUNNER = ROOT / "target" / "release" / "adhdp-run"


def fmu_file(name, fmi=2):
    """Where the build puts the FMU `name` for FMI 2.0 (<name>.fmu) or FMI 3.0 (<name>-fmi3.fmu)."""
    return DIST / (f"{name}.fmu" if fmi == 2 else f"{name}-fmi3.fmu")


def built(suffix):
    """The names of the built files with `suffix` (FMI 3.0's twins of the FMUs left out)."""
    return tuple(sorted(p.stem for p in DIST.glob(f"*{suffix}") if not p.stem.endswith("-fmi3")))


def version():
    """The project's one version: the wheel's in an installed package, the cargo workspace's in a
    checkout (the wheel's is read from there when it is built); "unknown" for the modules alone,
    as a sweep's workers receive them."""
    if INSTALLED:
        return (DATA / "VERSION").read_text().strip()
    try:
        with open(ROOT / "Cargo.toml", "rb") as f:
            return tomllib.load(f)["workspace"]["package"]["version"]
    except (OSError, KeyError):
        return "unknown"


def results_dir(*parts):
    """Where a tool writes its results by default: the checkout's results/, or results/ in the
    current directory for an installed package."""
    return (ROOT / "results" if ROOT is not None else Path.cwd() / "results").joinpath(*parts)
