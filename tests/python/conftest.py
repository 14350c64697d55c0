"""Shared fixtures of the Python importer tests: where the built FMUs are."""

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("FMU_DIST", ROOT / "dist"))


def fmu_file(name: str) -> str:
    path = DIST / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/build first")
    return str(path)


@pytest.fixture(scope="session")
def pendubot_fmu() -> str:
    return fmu_file("Pendubot")


def pytest_terminal_summary(terminalreporter):
    """The docs blocks' tally: how many run as shown, shortened, or not at all."""
    ran = (r for reports in terminalreporter.stats.values() for r in reports if hasattr(r, "nodeid"))
    if not any("test_docs.py" in r.nodeid for r in ran):
        return
    import test_docs

    counts = test_docs.tally()
    terminalreporter.write_line("docs blocks: " + ", ".join(f"{n} {what}" for what, n in counts.items()))
