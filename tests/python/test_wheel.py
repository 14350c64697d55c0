"""The wheel as a user installs it: scripts/wheel builds it from this checkout (in CI a clean
clone), `pip install` puts it into a fresh virtual environment outside the checkout, and there
wheel_uses.py, copied out of the checkout and run with `python -I` (no path from the environment,
the current directory or the user), makes every Gymnasium id and checks it, simulates the plant,
closes the loop with model_lqr against the installed native runner, and runs the benchmark's and
the packager's console scripts. The package data is the checkout's build, byte for byte."""

import json
import os
import shutil
import subprocess
import sys
import zipfile

import fmpy
import numpy as np
from conftest import ROOT, fmu_file


def test_the_installed_wheel_does_what_a_user_needs(tmp_path):
    build = subprocess.run([ROOT / "scripts" / "wheel"], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr[-3000:]
    wheel = ROOT / build.stdout.split()[-1]
    with zipfile.ZipFile(wheel) as z:
        for name in ("Pendubot.fmu", "ADHDPController-fmi3.fmu", "PendubotADHDP.ssp"):
            assert z.read(f"pendubot_adhdp/data/fmus/{name}") == (ROOT / "dist" / name).read_bytes(), name

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", venv], check=True)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV"))}
    pip = subprocess.run(
        [venv / "bin" / "python", "-m", "pip", "install", "-q", wheel], capture_output=True, text=True, env=env
    )
    assert pip.returncode == 0, pip.stdout + pip.stderr
    work = tmp_path / "work"
    work.mkdir()
    shutil.copy(ROOT / "tests" / "python" / "wheel_uses.py", work)
    uses = subprocess.run(
        [venv / "bin" / "python", "-I", "wheel_uses.py", ROOT], cwd=work, capture_output=True, text=True, env=env
    )
    assert uses.returncode == 0, uses.stdout + uses.stderr
    print(uses.stdout)

    mine = fmpy.simulate_fmu(str(fmu_file("Pendubot")), stop_time=1.0, output_interval=0.01)["q1"]
    assert np.array_equal(json.loads((work / "q1.json").read_text()), mine)
