"""The shipped SSPs in libcosim, the Open Simulation Platform's co-simulation engine: each loads
with every parameter binding kept, and the loop of the pendubot with its packaged model_lqr
controller learns there, under libcosim's side-by-side stepping (one step of delay), fastest with
the controller's model of that delay (lqr_delay = 1)."""

import json
import re
import subprocess
import sys
import zipfile

import pytest
from conftest import DIST, ROOT

SSPS = sorted(DIST.glob("*.ssp"))


def play(ssp, seed, seconds, lqr_delay=1):
    """pendubot_adhdp.libcosim.play in its own process (an engine crash fails the test, not pytest)."""
    done = subprocess.run(
        [sys.executable, "-m", "pendubot_adhdp.libcosim", str(ssp), str(seed), str(seconds), str(lqr_delay)],
        capture_output=True,
        text=True,
        cwd=ROOT / "scripts",
        timeout=600,
    )
    assert done.returncode == 0, f"{ssp.name}, seed {seed}:\n{done.stdout[-2000:]}\n{done.stderr[-4000:]}"
    # libcosim logs to stdout: the result is the last line.
    return json.loads(done.stdout.splitlines()[-1]), done.stdout + done.stderr


def bound(ssp):
    """(component, parameter) of every binding in the SSP's parameter files."""
    with zipfile.ZipFile(ssp) as z:
        return [
            (name.removeprefix("resources/").removesuffix(".ssv"), p)
            for name in z.namelist()
            if name.endswith(".ssv")
            for p in re.findall(r'<ssv:Parameter name="([^"]+)"', z.read(name).decode())
        ]


def test_the_shipped_ssps_are_these():
    assert [s.name for s in SSPS] == ["CartPolePackaged.ssp", "PendubotADHDP.ssp", "PendubotPackaged.ssp"]


@pytest.mark.parametrize("ssp", SSPS, ids=[s.name for s in SSPS])
def test_every_ssp_loads_and_keeps_every_binding(ssp):
    _, log = play(ssp, 0, 1.0)
    for component, name in bound(ssp):
        assert f"{component}:{name}" not in log and f"with name {name} will be ignored" not in log, (
            f"libcosim dropped {component}.{name}:\n{log}"
        )


@pytest.mark.parametrize("lqr_delay", [1, 0])
def test_the_packaged_pendubot_loop_learns_in_libcosim(lqr_delay):
    """libcosim delays the torque one step: with lqr_delay = 1 (the model of that delay) model_lqr
    balances within 3 trials; with 0 (the Gauss-Seidel model) it learns more slowly."""
    seeds, seconds = range(10), 120.0
    balanced, within_three = [], []
    for seed in seeds:
        run, _ = play(DIST / "PendubotPackaged.ssp", seed, seconds, lqr_delay)
        assert run["controller_trial"] == run["trial"], f"seed {seed}: plant and controller count other failures"
        assert all(n >= 1 for n in run["trial_lengths"])
        if run["trial_steps"] >= 6000:
            balanced.append(seed)
            if run["trial"] <= 3:
                within_three.append(seed)
    print(
        f"libcosim, lqr_delay = {lqr_delay}, {seconds:.0f} s: balanced (a 60 s trial) {len(balanced)}/10, "
        f"within 3 trials {len(within_three)}/10"
    )
    if lqr_delay == 1:
        assert len(within_three) >= 9, within_three
    else:  # measured 8/10 and 4/10 (docs/other-masters.md)
        assert len(balanced) >= 7, balanced
