"""Shared fixtures of the Python importer tests: where the built FMUs are, and the native learner
laid bare (tests/src/bin/learner_step.rs)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DIST = Path(os.environ.get("FMU_DIST", ROOT / "dist"))
# The native runner as scripts/build leaves it.
RUNNER = ROOT / "target" / "release" / "adhdp-run"


def fmu_file(name: str) -> str:
    path = DIST / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/build first")
    return str(path)


@pytest.fixture(scope="session")
def pendubot_fmu() -> str:
    return fmu_file("Pendubot")


def learner_step_runner(release=False):
    """Builds learner_step and returns run(options, steps, reports=False): a learner of the default
    configuration with `options` (names as in configuration files; a nested group's options by
    their own names) steps through `steps` ([q1, dq1, q2, dq2, r] each). It answers the last step's
    learner before and after it and its report, or with `reports` every step's report.

    The tests take the build of `cargo test --workspace` (scripts/test runs it first), which holds
    learner_step: after it this is a no-op, where a build of its own (another profile or feature
    set) would compile the workspace again; the learners' arithmetic is IEEE, the same bits in
    every profile. `release` builds the release profile, for timing."""
    if release:
        build = ["cargo", "build", "--release", "--locked", "--quiet", "-p", "importer-tests", "--bin", "learner_step"]
    else:
        build = ["cargo", "test", "--workspace", "--locked", "--no-run", "--quiet"]
    subprocess.run(build, cwd=ROOT, check=True)
    tool = ROOT / "target" / ("release" if release else "debug") / "learner_step"
    defaults = json.loads(subprocess.run([tool, "--defaults"], capture_output=True, check=True, text=True).stdout)

    def run(options, steps, reports=False):
        config = json.loads(json.dumps(defaults))
        for key, value in options.items():
            group = next((g for g, v in config.items() if isinstance(v, dict) and key in v), None)
            assert group or key in config, key
            (config[group] if group else config)[key] = value
        request = {"config": config, "steps": [[float(v) for v in s] for s in steps], "reports": reports}
        out = subprocess.run([tool], input=json.dumps(request), capture_output=True, check=True, text=True).stdout
        return json.loads(out)

    return run


@pytest.fixture(scope="session")
def learner_step():
    return learner_step_runner()


def pytest_terminal_summary(terminalreporter):
    """The docs blocks' tally: how many run as shown, shortened, or not at all."""
    ran = (r for reports in terminalreporter.stats.values() for r in reports if hasattr(r, "nodeid"))
    if not any("test_docs.py" in r.nodeid for r in ran):
        return
    import test_docs

    counts = test_docs.tally()
    terminalreporter.write_line("docs blocks: " + ", ".join(f"{n} {what}" for what, n in counts.items()))


def packaged_fmu_problems(path):
    """What fmpy's validation and libxml2 (lxml, its limits in force) find wrong with the model
    description of the FMU `path`: a list of messages, empty when it loads in both."""
    import zipfile

    from fmpy.validation import validate_fmu
    from lxml import etree

    problems = [str(p) for p in validate_fmu(str(path))]
    with zipfile.ZipFile(path) as z:
        try:
            etree.fromstring(z.read("modelDescription.xml"), etree.XMLParser(huge_tree=False))
        except etree.XMLSyntaxError as e:
            problems.append(f"libxml2: {e}")
    return problems


@pytest.fixture(scope="session", autouse=True)
def every_packaged_fmu_loads(tmp_path_factory):
    """After the session: every controller the tests packaged (an FMU under pytest's temporary
    directories carrying resources/interface.toml) passes fmpy's validation and libxml2, both
    standards; a failure shows as an error at the session's teardown, naming the FMU."""
    yield
    import zipfile

    bad = {}
    for path in sorted(tmp_path_factory.getbasetemp().rglob("*.fmu")):
        try:
            with zipfile.ZipFile(path) as z:
                if "resources/interface.toml" not in z.namelist():
                    continue
        except zipfile.BadZipFile:
            continue
        if problems := packaged_fmu_problems(path):
            bad[str(path)] = problems
    assert not bad, bad
