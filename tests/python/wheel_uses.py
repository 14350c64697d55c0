"""What a user does with the installed wheel, run by test_wheel.py with the fresh environment's
Python (`python -I wheel_uses.py CHECKOUT`) in a directory outside the checkout. Standard
assertions only; prints one line per use."""

import json
import subprocess
import sys
import sysconfig
import warnings
import zipfile
from pathlib import Path

checkout = Path(sys.argv[1]).resolve()
here = Path.cwd()


def outside(path):
    return not Path(path).resolve().is_relative_to(checkout)


import fmpy  # noqa: E402
import fmpy.validation  # noqa: E402
import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import pendubot_adhdp  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402
from pendubot_adhdp import paths  # noqa: E402
from pendubot_adhdp.cosim import coupled_run  # noqa: E402
from pendubot_adhdp.handle import Fmu  # noqa: E402
from pendubot_adhdp.params import native_run  # noqa: E402

assert paths.INSTALLED and paths.ROOT is None, "the package should know it is installed"
assert outside(pendubot_adhdp.__file__), pendubot_adhdp.__file__
print("version", pendubot_adhdp.__version__)

# 1. Every registered id: gym.make and Gymnasium's checker, warnings as errors.
ids = sorted(i for i in gym.registry if i.startswith("pendubot_adhdp/"))
assert len(ids) == 5, ids
for env_id in ids:
    env = gym.make(env_id)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    env.close()
print("check_env", ids)

# 2. fmpy.simulate_fmu the packaged plant, FMI 2.0 and 3.0: the same trajectory (test_wheel.py
# compares it with the checkout's dist/Pendubot.fmu).
runs = [
    fmpy.simulate_fmu(str(pendubot_adhdp.fmu("Pendubot", fmi=v)), stop_time=1.0, output_interval=0.01) for v in (2, 3)
]
assert len(runs[0]) == 101 and np.array_equal(runs[0]["q1"], runs[1]["q1"]), "FMI 2.0 and 3.0 differ"
(here / "q1.json").write_text(json.dumps(runs[0]["q1"].tolist()))
print("simulate_fmu q1(1 s) =", runs[0]["q1"][-1])

# 3. The closed loop with model_lqr for one seed: the fmpy master and the installed native runner
# give the same trials, and model_lqr balances within 3 trials.
plant, ctrl = Fmu(pendubot_adhdp.fmu("Pendubot")), Fmu(pendubot_adhdp.fmu("ADHDPController"))
coupled = coupled_run(plant, ctrl, seed=4, ctrl_start={"algorithm": 2}, max_trials=10, success_steps=3000)
native = native_run(4, ["algorithm=model_lqr", "max_trials=10", "success_steps=3000"])
assert coupled["success"] and coupled["trials"] <= 3, coupled
assert coupled["trial_lengths"] == native["trial_lengths"], (coupled["trial_lengths"], native["trial_lengths"])
print("model_lqr seed 4:", coupled["trials"], "trials, as the native runner")

# 4. The benchmark's console script for two runs, checked run by run against the native runner.
bin_dir = Path(sysconfig.get_path("scripts"))
out = here / "results"
args = [bin_dir / "pendubot-adhdp-benchmark", "--runs", "2", "--max-trials", "4", "--success-steps", "1000"]
proc = subprocess.run(args + ["--native", "--jobs", "2", "--out", out], capture_output=True, text=True)
assert proc.returncode == 0, proc.stdout + proc.stderr
doc = json.loads((out / "table1.json").read_text())
assert doc["agreement"] == {"runs_compared": 4, "mismatches": []}, doc["agreement"]
print("benchmark: 2 runs of each row, fmpy and native agree")

# 5. The packager's console script on a shipped interface file: a controller FMU that fmpy validates.
pkg = here / "packaged"
subprocess.run([bin_dir / "pendubot-adhdp-package", pendubot_adhdp.interface("cartpole"), "--out", pkg], check=True)
fmu = pkg / "CartPoleController.fmu"
assert fmpy.validation.validate_fmu(str(fmu)) == [], fmpy.validation.validate_fmu(str(fmu))
with zipfile.ZipFile(fmu) as z:
    assert "binaries/linux64/CartPoleController.so" in z.namelist()
print("packaged", fmu.name)

# 6. The one command: its package subcommand is the packager's script (the same model description,
# GUID and all), and its interface subcommand the runner's reading of the file.
again = here / "packaged-again"
cartpole = pendubot_adhdp.interface("cartpole")
subprocess.run([bin_dir / "pendubot-adhdp", "package", cartpole, "--out", again], check=True)
with zipfile.ZipFile(fmu) as a, zipfile.ZipFile(again / fmu.name) as b:
    assert a.read("modelDescription.xml") == b.read("modelDescription.xml")
read = subprocess.run(
    [bin_dir / "pendubot-adhdp", "interface", pendubot_adhdp.interface("cartpole")],
    capture_output=True,
    text=True,
    check=True,
)
assert json.loads(read.stdout)["plant"]["name"] == "CartPole", read.stdout
version = subprocess.run([bin_dir / "pendubot-adhdp", "--version"], capture_output=True, text=True, check=True)
assert version.stdout.strip() == f"pendubot-adhdp {pendubot_adhdp.__version__}", version.stdout
print("pendubot-adhdp package and interface: as the packager and the runner")

# Nothing came from the checkout.
loaded = [m.__file__ for m in list(sys.modules.values()) if getattr(m, "__file__", None)]
assert all(outside(f) for f in loaded), [f for f in loaded if not outside(f)]
assert all(outside(p) for p in sys.path if p), sys.path
print("no module from", checkout)
