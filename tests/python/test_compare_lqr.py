"""The linear-controller comparison: the linearization through Pendubot.fmu against the analytic
A, B, the python-control designs, and a short comparison run end to end."""

import json
import subprocess
import sys

import numpy as np
from conftest import ROOT, fmu_file
from pendubot_adhdp.handle import Fmu
from pendubot_adhdp.lqr import designs, linearize, linearize_by_differences
from pendubot_reference import linearization


def test_linearization_through_the_fmu_matches_the_analytic_one():
    plant = Fmu(fmu_file("Pendubot"))
    for theta2 in (0.0306, 0.0106):
        A, B = linearize(plant, plant_start={"theta2": theta2})
        A_ref, B_ref = linearization((0.0308, theta2, 0.0095, 0.2087, 0.0630))
        assert np.allclose(A, A_ref, rtol=1e-6, atol=1e-8), A - A_ref
        assert np.allclose(B.ravel(), B_ref, rtol=1e-6, atol=1e-8), B.ravel() - B_ref
    plant.close()


def test_the_exact_linearization_gives_the_lqr_gains_of_the_finite_differences():
    plant = Fmu(fmu_file("Pendubot"))
    Q, R = np.diag([1.0, 0.1, 1.0, 0.1]), np.array([[1.0]])
    for theta2 in (0.0306, 0.0106):
        A, B = linearize(plant, plant_start={"theta2": theta2})
        A_fd, B_fd = linearize_by_differences(plant, plant_start={"theta2": theta2})
        A_ref, B_ref = linearization((0.0308, theta2, 0.0095, 0.2087, 0.0630))
        assert np.abs(A - A_ref).max() < 1e-12 * np.abs(A_ref).max() and np.abs(B.ravel() - B_ref).max() < 1e-12
        for exact, by_differences in zip(designs(A, B, Q, R)[:2], designs(A_fd, B_fd, Q, R)[:2], strict=True):
            rel = np.abs(exact - by_differences).max() / np.abs(exact).max()
            assert rel < 1e-6, (theta2, rel)
    plant.close()


def test_lqr_designs_stabilize_the_linear_model():
    A, B = linearization()
    K_c, K_d, sys_d = designs(A, B.reshape(4, 1), np.diag([10.0, 1, 10, 1]), np.array([[1.0]]))
    assert np.all(np.linalg.eigvals(A - B.reshape(4, 1) @ K_c.reshape(1, 4)).real < 0)
    assert np.all(np.abs(np.linalg.eigvals(sys_d.A - sys_d.B @ K_d.reshape(1, 4))) < 1)
    assert np.any(np.linalg.eigvals(A).real > 0), "the open loop is unstable"


def test_a_short_comparison_runs_end_to_end(tmp_path):
    out, weights = tmp_path / "compare", tmp_path / "weights"
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "compare_lqr.py"),
            "--starts",
            "4",
            "--steps",
            "300",
            "--grid",
            "3",
            "--grid-steps",
            "100",
            "--train-seeds",
            "2",
            "--jobs",
            "2",
            "--out",
            str(out),
            "--weights",
            str(weights),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    doc = json.loads((out / "compare.json").read_text())
    rows = {r["contestant"]: r for r in doc["rows"]}
    assert set(rows) == {
        "LQR bang-bang",
        "LQR saturated",
        "discrete LQR bang-bang",
        "discrete LQR saturated",
        "ADHDP(λ) (frozen)",
        "ADHDP (frozen)",
        "HDP(λ) (frozen)",
        "model_lqr (frozen)",
        "pretrained adhdp (packaged, frozen)",
        "pretrained model_lqr (packaged, frozen)",
    }
    # From 1° starts the saturated continuous LQR holds the plant (docs/pendubot-fmu.md's start-region table),
    # and so does model_lqr, which succeeds within the two training seeds.
    assert rows["LQR saturated"]["balanced"] >= 3
    assert rows["model_lqr (frozen)"]["balanced"] >= 3
    for name in ("adhdp_lambda", "adhdp", "hdp_lambda", "model_lqr"):
        assert (weights / f"{name}.json").exists(), name
    # Its learned gain beside python-control's dlqr of the exact model, for the learner's cost: the
    # model fitted from 1-degree starts is the linearization to within 1 % in the gain.
    gain = doc["model_lqr_gain"]
    assert gain["Q"] == [1.0, 1.0, 1.0, 1.0] and gain["R"] == 1.0
    assert 0 <= gain["relative_difference"] < 0.01, gain
    for name in ("compare.md", "compare.csv", "roa_maps.png", "time_responses.png"):
        assert (out / name).stat().st_size > 0
