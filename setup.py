"""The wheel's build steps beyond pyproject.toml: the version from the cargo workspace,
setuptools-rust for the native runner (`adhdp-run`, a command of the environment), and the FMUs,
SSPs, interface files and presets as package data (pendubot_adhdp/data/) from scripts/build."""

import importlib.util
import shutil
import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.bdist_wheel import bdist_wheel
from setuptools.command.build_py import build_py
from setuptools_rust import RustBin

ROOT = Path(__file__).resolve().parent
# The package's own reading of the one version (Cargo.toml), without importing the package.
_spec = importlib.util.spec_from_file_location("paths", ROOT / "python" / "pendubot_adhdp" / "paths.py")
_paths = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_paths)
VERSION = _paths.version()


class BuildPyWithFmus(build_py):
    """Runs scripts/build (the FMUs and SSPs of dist/) and copies what the package carries."""

    def run(self):
        super().run()
        subprocess.run(["bash", str(ROOT / "scripts" / "build")], check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
        data = Path(self.build_lib) / "pendubot_adhdp" / "data"
        shutil.rmtree(data, ignore_errors=True)
        (data / "fmus").mkdir(parents=True)
        for pattern in ("*.fmu", "*.ssp"):
            for f in sorted((ROOT / "dist").glob(pattern)):
                shutil.copy2(f, data / "fmus" / f.name)
        for folder in ("interfaces", "presets"):
            shutil.copytree(ROOT / folder, data / folder, ignore=shutil.ignore_patterns("*.md"))
        shutil.copy2(ROOT / "crates" / "experiment" / "published.json", data / "published.json")
        (data / "VERSION").write_text(VERSION + "\n")


class PlatformWheel(bdist_wheel):
    """A wheel for any Python 3 of one platform: the package is pure Python beside binaries that
    no Python links (the runner, the FMUs' libraries)."""

    def get_tag(self):
        return "py3", "none", super().get_tag()[2]


setup(
    version=VERSION,
    rust_extensions=[RustBin("adhdp-run", path="runner/Cargo.toml", args=["--locked"])],
    cmdclass={"build_py": BuildPyWithFmus, "bdist_wheel": PlatformWheel},
    zip_safe=False,
)
