"""The one command `pendubot-adhdp` (pendubot_adhdp.cli): each subcommand runs the command it
names with the arguments given (the packager's FMUs are those `adhdp-run package` writes, the
interface subcommand prints the runner's reading of the file), an unknown command is refused by
name with the list, and the wheel installs it (tests/python/wheel_uses.py)."""

import json
import subprocess
import sys
import zipfile

from conftest import DIST, ROOT

INTERFACE = ROOT / "interfaces" / "cartpole.toml"


def cli(*args):
    return subprocess.run([sys.executable, "-m", "pendubot_adhdp.cli", *map(str, args)], capture_output=True, text=True)


def test_package_writes_the_fmus_the_runner_writes(tmp_path):
    done = cli("package", INTERFACE, "--out", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    runner = ROOT / "target/release/adhdp-run"
    direct = tmp_path / "runner"
    subprocess.run([runner, "package", INTERFACE, "--from", DIST, "--out", direct], check=True, capture_output=True)
    for name in ("CartPoleController.fmu", "CartPoleController-fmi3.fmu"):
        with zipfile.ZipFile(tmp_path / "cli" / name) as a, zipfile.ZipFile(direct / name) as b:
            assert a.namelist() == b.namelist(), name
            for entry in a.namelist():
                assert a.read(entry) == b.read(entry), (name, entry)


def test_interface_prints_the_runners_reading_and_refuses_as_it_does(tmp_path):
    done = cli("interface", INTERFACE)
    assert done.returncode == 0, done.stderr
    runner = subprocess.run([ROOT / "target/release/adhdp-run", "interface", INTERFACE], capture_output=True, text=True)
    assert json.loads(done.stdout) == json.loads(runner.stdout)
    bad = tmp_path / "bad.toml"
    bad.write_text(INTERFACE.read_text().replace('name = "theta"', 'name = "time"', 1))
    refused = cli("interface", bad)
    runner_refused = subprocess.run(
        [ROOT / "target/release/adhdp-run", "interface", bad], capture_output=True, text=True
    )
    assert refused.returncode != 0 and "states[0]" in refused.stderr and "time" in refused.stderr, refused.stderr
    assert refused.stderr == runner_refused.stderr


def test_help_lists_the_commands_and_an_unknown_one_is_refused_by_name():
    shown = cli("--help")
    assert shown.returncode == 0
    for name in ("benchmark", "learners", "package", "interface"):
        assert f"  {name}" in shown.stdout, name
    assert cli().returncode == 2
    unknown = cli("trian")
    assert unknown.returncode == 2
    assert "unknown command 'trian': choose one of benchmark, learners, package, interface" in unknown.stderr
    sub = cli("benchmark", "--help")
    assert sub.returncode == 0 and sub.stdout.startswith("usage: pendubot-adhdp benchmark"), sub.stdout[:200]
