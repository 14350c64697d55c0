"""The unit of work of a sweep: one batch of seeds of one cell, run by the native runner (or by
the fmpy master). Self-contained (standard library only at import), so that workers started
anywhere can run it: scripts/sweep.py loads this file under a name no other process can import,
so that Dask pickles `run_batch` by value with each task; the runner binary, a preset's text and,
in fmpy mode, the FMUs and a zip of the package arrive as bytes through Dask and are cached per
worker under their content hash. A worker needs only Python with `dask[distributed]` (and fmpy and numpy for the
fmpy mode), the same Python version as the client; nothing of the repository."""

import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

CACHE = Path(tempfile.gettempdir()) / "pendubot-adhdp-sweep"


def cached(name, data, executable=False):
    """`data` as a file of this worker, written once per content (atomically, so that
    concurrent tasks of one worker never see a partial file)."""
    path = CACHE / hashlib.sha256(data).hexdigest()[:20] / name
    if not path.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{name}.{os.getpid()}.tmp")
        tmp.write_bytes(data)
        if executable:
            tmp.chmod(0o755)
        os.replace(tmp, path)
    return path


def run_batch(runner, config, sets, seeds, mode="native", files=None):
    """Runs `seeds` of one cell; returns one dict per run (seed, success, trials, trial_lengths,
    steps, divergences). `runner` is the adhdp-run binary's bytes, `config` a preset's TOML text
    or None; in fmpy mode `files` maps "Pendubot.fmu", "CartPole.fmu", "ADHDPController.fmu" and
    "pendubot_adhdp.zip" to their bytes, and the preset's system picks the plant FMU."""
    if mode == "native":
        exe = cached("adhdp-run", runner, executable=True)
        args = [str(exe), "run"] + (["--config", str(cached("preset.toml", config.encode()))] if config else [])
        for s in sets:
            args += ["--set", s]
        return [
            json.loads(subprocess.run(args + ["--seed", str(seed)], check=True, capture_output=True, text=True).stdout)
            for seed in seeds
        ]
    paths = {name: cached(name, data) for name, data in files.items()}
    if str(paths["pendubot_adhdp.zip"]) not in sys.path:
        sys.path.insert(0, str(paths["pendubot_adhdp.zip"]))
    import tomllib

    from pendubot_adhdp import params
    from pendubot_adhdp.cosim import coupled_run
    from pendubot_adhdp.handle import Fmu

    def fmus(system):
        return tuple(paths[name] for name in params.fmu_names(system))

    try:
        preset = params.preset_values(tomllib.loads(config) if config else {}, fmus)
        system = preset["system"]
        plant_sets, ctrl_sets, protocol_sets = params.split(sets, system, fmus(system))
    except SystemExit as e:  # a bad name must fail the task, not end the worker process
        raise ValueError(str(e)) from None
    plant_start, ctrl_start = {**preset["plant"], **plant_sets}, {**preset["controller"], **ctrl_sets}
    protocol = {**preset["protocol"], **protocol_sets}
    run = {
        "max_trials": protocol.get("max_trials", 300),
        "success_steps": protocol.get("success_steps", 6000),
        "h": protocol.get("step_size", 0.01),
    }
    plant, ctrl = (Fmu(p) for p in fmus(system))
    try:
        return [
            {**coupled_run(plant, ctrl, seed, plant_start, ctrl_start, **run), "divergences": None} for seed in seeds
        ]
    finally:
        plant.close()
        ctrl.close()
