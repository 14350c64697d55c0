"""Sweeps on Dask: a small grid on a LocalCluster with two workers equals a serial run of the same
seeds, and a resumed sweep runs only the tasks it had not finished; on a real cluster (a `dask
scheduler` and `dask worker` processes started elsewhere) both modes give the serial runs, and a
worker killed mid-sweep costs only its running tasks."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import sweep
from conftest import ROOT, RUNNER

GRID = [
    "--grid",
    "lambda=0,0.85",
    "--grid",
    "theta2=0.0306,0.0106",
    "--runs",
    "4",
    "--batch",
    "2",
    "--set",
    "max_trials=20",
    "--set",
    "success_steps=800",
    "--workers",
    "2",
    "--no-plots",
]


def sweep_cmd(out):
    return subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "sweep.py"), *GRID, "--out", str(out)], capture_output=True, text=True
    )


def serial(lam, theta2):
    runs = []
    for seed in range(4):
        args = [
            RUNNER,
            "run",
            "--seed",
            str(seed),
            "--set",
            "max_trials=20",
            "--set",
            "success_steps=800",
            "--set",
            f"lambda={lam}",
            "--set",
            f"theta2={theta2}",
        ]
        runs.append(json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout))
    return runs


def test_dask_sweep_equals_serial_runs_and_resumes(tmp_path):
    out = tmp_path / "sweep"
    first = sweep_cmd(out)
    assert first.returncode == 0, first.stdout + first.stderr
    assert "Dask dashboard: http" in first.stdout
    summary = {s["cell"]: s for s in json.loads((out / "summary.json").read_text())}
    assert len(summary) == 4
    for lam in (0, 0.85):
        for theta2 in (0.0306, 0.0106):
            expected = sweep.summarize(serial(lam, theta2))
            got = summary[f"lambda={lam} theta2={theta2}"]
            assert {k: got[k] for k in expected} == expected
    lines = (out / "tasks.jsonl").read_text().splitlines()
    assert len(lines) == 8
    # Resumed with nothing left to do: no task runs and the summary is the same.
    again = sweep_cmd(out)
    assert again.returncode == 0 and "8 tasks (8 already done" in again.stdout and "Dask dashboard" not in again.stdout
    # Interrupted after 5 tasks: only the 3 missing ones run.
    (out / "tasks.jsonl").write_text("\n".join(lines[:5]) + "\n")
    resumed = sweep_cmd(out)
    assert resumed.returncode == 0 and "8 tasks (5 already done" in resumed.stdout
    assert len((out / "tasks.jsonl").read_text().splitlines()) == 8
    assert {s["cell"]: s for s in json.loads((out / "summary.json").read_text())} == summary
    # Another fixed option in the same folder is another sweep: none of the lines is reused.
    other = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "sweep.py"), *GRID, "--set", "gamma=0.9", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert other.returncode == 0, other.stdout + other.stderr
    assert "8 tasks (0 already done" in other.stdout and "8 lines of other code or options ignored" in other.stdout


@pytest.fixture()
def cluster(tmp_path):
    """A real Dask cluster: `dask scheduler` and `dask worker --nworkers 2` as separate processes,
    started in another directory with no PYTHONPATH, on loopback. Yields (address, client)."""
    from distributed import Client

    dask = str(Path(sys.executable).with_name("dask"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    where = tmp_path / "elsewhere"
    where.mkdir()
    scheduler_file = tmp_path / "scheduler.json"
    procs = [
        subprocess.Popen(
            [
                dask,
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--dashboard-address",
                "127.0.0.1:0",
                "--scheduler-file",
                str(scheduler_file),
            ],
            cwd=where,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(scheduler_file.read_text())["address"]
        procs.append(
            subprocess.Popen(
                [dask, "worker", address, "--nworkers", "2", "--nthreads", "1", "--host", "127.0.0.1"],
                cwd=where,
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
        )
        client = Client(address, timeout=60)
        client.wait_for_workers(2, timeout=60)
        yield address, client
        client.close()
    finally:
        for p in procs:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def test_a_real_cluster_runs_both_modes_like_serial_runs(cluster, tmp_path):
    address, _ = cluster
    native = tmp_path / "native"
    r = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "sweep.py"), *GRID, "--out", str(native), "--scheduler", address],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    summary = {s["cell"]: s for s in json.loads((native / "summary.json").read_text())}
    for lam in (0, 0.85):
        for theta2 in (0.0306, 0.0106):
            expected = sweep.summarize(serial(lam, theta2))
            assert {k: summary[f"lambda={lam} theta2={theta2}"][k] for k in expected} == expected
    # fmpy mode: the FMUs and the harness reach the workers through Dask; FMU parameter names.
    fmpy = tmp_path / "fmpy"
    r = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "sweep.py"),
            "--mode",
            "fmpy",
            "--grid",
            "lambda=0,0.85",
            "--runs",
            "2",
            "--batch",
            "1",
            "--no-plots",
            "--out",
            str(fmpy),
            "--scheduler",
            address,
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    runs = {}
    for line in (fmpy / "tasks.jsonl").read_text().splitlines():
        row = json.loads(line)
        for run in row["runs"]:
            runs[(row["values"]["lambda"], run["seed"])] = run["trial_lengths"]
    for (lam, seed), lengths in runs.items():
        native_run = json.loads(
            subprocess.run(
                [RUNNER, "run", "--seed", str(seed), "--set", f"lambda={lam}"],
                capture_output=True,
                text=True,
                check=True,
            ).stdout
        )
        assert lengths == native_run["trial_lengths"], (lam, seed)
    assert len(runs) == 4
    # fmpy mode follows the preset: its system picks CartPole.fmu, its options and protocol apply.
    cart = tmp_path / "fmpy-cartpole"
    preset = str(ROOT / "presets" / "cartpole-si.toml")
    r = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "sweep.py"), "--mode", "fmpy", "--config", preset]
        + ["--grid", "lambda=0", "--set", "max_trials=30", "--runs", "2", "--batch", "1", "--no-plots"]
        + ["--out", str(cart), "--scheduler", address],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    for line in (cart / "tasks.jsonl").read_text().splitlines():
        for run in json.loads(line)["runs"]:
            args = [RUNNER, "run", "--seed", str(run["seed"]), "--config", preset, "--set", "lambda=0"]
            native_run = json.loads(
                subprocess.run(args + ["--set", "max_trials=30"], capture_output=True, text=True, check=True).stdout
            )
            assert run["trial_lengths"] == native_run["trial_lengths"], run["seed"]


def test_a_worker_killed_mid_sweep_costs_only_its_running_tasks(cluster, tmp_path):
    address, client = cluster
    grid = ["--grid", "lambda=0,0.5,0.85", "--runs", "24", "--batch", "2", "--set", "max_trials=60", "--no-plots"]
    killed = tmp_path / "killed"
    proc = subprocess.Popen(
        [sys.executable, str(ROOT / "scripts" / "sweep.py"), *grid, "--out", str(killed), "--scheduler", address],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    log = killed / "tasks.jsonl"
    deadline = time.monotonic() + 120
    while (not log.exists() or len(log.read_text().splitlines()) < 4) and time.monotonic() < deadline:
        time.sleep(0.05)
    victim = next(iter(client.run(os.getpid).values()))
    os.kill(victim, signal.SIGKILL)
    done_at_kill = len(log.read_text().splitlines())
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0, out
    lines = [json.loads(line) for line in log.read_text().splitlines()]
    keys = [(row["cell"], row["batch"]) for row in lines]
    assert done_at_kill < 36, "the worker died while tasks were left"
    assert len(keys) == 36 and len(set(keys)) == 36, "every task exactly once"
    # The same sweep on a fresh LocalCluster gives the same runs.
    clean = tmp_path / "clean"
    r = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "sweep.py"), *grid, "--out", str(clean), "--workers", "2"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout + r.stderr

    def runs(path):
        return {
            (row["cell"], run["seed"]): run
            for row in map(json.loads, (path / "tasks.jsonl").read_text().splitlines())
            for run in row["runs"]
        }

    assert runs(killed) == runs(clean)
    assert json.loads((killed / "summary.json").read_text()) == json.loads((clean / "summary.json").read_text())
