"""Pendubot.fmu through fmpy: validation, simulate_fmu, a hand-written master loop, the dynamics
against a tight-tolerance reference, FMU state in a fresh process, and the shared library's
exports."""

import json
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from conftest import ROOT
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu
from pendubot_adhdp.handle import Fmu
from pendubot_reference import derivative, linearization
from scipy.integrate import solve_ivp

H = 0.01


class Slave:
    """Pendubot.fmu through the harness's one FMU instance class, with the state and torque by name."""

    def __init__(self, path, **start):
        self.file = Fmu(path)
        self.inst = self.file.instance("plant", **start)
        self.fmu = self.inst.slave
        self.vr = {name: v.valueReference for name, v in self.file.vars.items()}

    @property
    def t(self):
        return self.inst.time

    @t.setter
    def t(self, value):
        self.inst.time = value

    def state(self):
        return np.array(self.fmu.getReal([self.vr[n] for n in ("q1", "dq1", "q2", "dq2")]))

    def step(self, tau, h=H):
        self.inst.set("tau", tau)
        self.inst.step(h)

    def close(self):
        self.inst.close()
        self.file.close()


def test_validate_fmu_finds_no_problems(pendubot_fmu):
    assert validate_fmu(pendubot_fmu) == []


def test_packaged_model_description_is_the_checked_in_one(pendubot_fmu):
    with zipfile.ZipFile(pendubot_fmu) as z:
        packaged = z.read("modelDescription.xml").decode()
    assert packaged == (ROOT / "modelDescription" / "Pendubot.xml").read_text()


def test_model_description_has_units_and_structure(pendubot_fmu):
    md = read_model_description(pendubot_fmu, validate=True)
    units = {u.name: [d.name for d in u.displayUnits] for u in md.unitDefinitions}
    assert units["rad"] == ["deg"] and units["rad/s"] == ["deg/s"] and "N.m" in units
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["tau"].causality == "input" and by_name["tau"].unit == "N.m"
    assert by_name["q1"].unit == "rad" and by_name["q1"].displayUnit == "deg"
    for name in (
        "theta1",
        "theta2",
        "theta3",
        "theta4",
        "theta5",
        "g",
        "q1_0",
        "dq1_0",
        "q2_0",
        "dq2_0",
        "q_spread",
        "dq_spread",
        "q1_max",
        "q2_max",
        "reset_on_failure",
        "seed",
        "max_step",
    ):
        assert by_name[name].causality == "parameter", name
        assert by_name[name].description, name
    assert [float(by_name[f"theta{i}"].start) for i in range(1, 6)] == [0.0308, 0.0306, 0.0095, 0.2087, 0.0630]
    assert float(by_name["q1_max"].start) == pytest.approx(np.radians(40))
    assert float(by_name["q2_max"].start) == pytest.approx(np.radians(12))
    assert md.defaultExperiment.stepSize == "0.01"
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    outputs = {u.variable.name for u in md.outputs}
    assert outputs == {"q1", "dq1", "q2", "dq2", "r", "failed", "trial", "trial_steps"}
    assert all(u.dependencies == [] for u in md.outputs), "no direct feedthrough from tau"
    q1_initial = next(u for u in md.initialUnknowns if u.variable.name == "q1")
    assert {v.name for v in q1_initial.dependencies} == {"q1_0", "q_spread", "seed"}


def test_simulate_fmu_runs_whole_learning_runs(pendubot_fmu):
    # A generic master with a constant input: the arm falls, and reset_on_failure restarts trials.
    result = simulate_fmu(
        pendubot_fmu,
        stop_time=5.0,
        output_interval=H,
        start_values={"tau": 0.2, "seed": 4},
        output=["q1", "q2", "r", "failed", "trial", "trial_steps"],
    )
    assert len(result) == 501
    assert result["trial"][0] == 1 and result["trial"][-1] > 3
    failed = result["failed"]
    assert np.all(result["r"][failed] == -1.0) and np.all(result["r"][~failed] == 0.0)
    inside = ~failed
    assert np.all(np.abs(result["q1"][inside]) < np.radians(40))
    assert np.all(np.abs(result["q2"][inside]) < np.radians(12))
    # Each failure is followed by a fresh start within 1 degree of upright.
    after = np.flatnonzero(failed[:-1]) + 1
    assert len(after) > 0
    assert np.all(result["trial_steps"][after] == 0)
    assert np.all(np.abs(result["q1"][after]) <= np.radians(1)) and np.all(np.abs(result["q2"][after]) <= np.radians(1))
    other_seed = simulate_fmu(pendubot_fmu, stop_time=0.1, start_values={"tau": 0.2, "seed": 5}, output=["q1"])
    assert other_seed["q1"][0] != result["q1"][0]


def test_manual_master_loop_with_bang_bang_torque(pendubot_fmu):
    plant = Slave(pendubot_fmu, seed=7)
    trials = []
    for _ in range(3000):
        x = plant.state()
        plant.step(-0.5 if x[0] + 0.3 * x[1] > 0 else 0.5)
        trials.append(plant.fmu.getInteger([plant.vr["trial"]])[0])
    assert trials[0] == 1 and trials == sorted(trials)
    assert plant.fmu.getRealStatus(2) == pytest.approx(30.0)  # fmi2LastSuccessfulTime
    plant.close()


def test_dynamics_match_a_tight_tolerance_reference(pendubot_fmu):
    # 1 s of torque alternating +-0.5 N.m every step, from a start near upright; the plant keeps
    # integrating outside the box so that the whole second is compared.
    plant = Slave(pendubot_fmu, q_spread=0.0, q1_0=0.01, q2_0=-0.005, reset_on_failure=False)
    x_ref = plant.state()
    worst = 0.0
    for k in range(100):
        tau = 0.5 if k % 2 == 0 else -0.5
        plant.step(tau)
        sol = solve_ivp(
            lambda t, x, tau=tau: derivative(x, tau), (0.0, H), x_ref, method="DOP853", rtol=1e-12, atol=1e-12
        )
        x_ref = sol.y[:, -1]
        x = plant.state()
        worst = max(worst, abs(x[0] - x_ref[0]), abs(x[2] - x_ref[2]))
    assert worst < 1e-6, f"largest angle error {worst:.3e} rad"
    assert np.abs(x_ref[[0, 2]]).max() > 0.01, "the test trajectory moves"
    plant.close()


def test_linearization_through_the_fmu_matches_analytic(pendubot_fmu):
    # The plant's 10 ms step map linearized at upright by central differences through the FMU
    # must equal the zero-order-hold discretization of the analytic A, B: Ad = e^{Ah},
    # Bd = int_0^h e^{As} ds B, both read off one matrix exponential.
    from scipy.linalg import expm

    A, B = linearization()
    aug = np.zeros((5, 5))
    aug[:4, :4], aug[:4, 4] = A, B
    phi = expm(aug * H)
    Ad, Bd = phi[:4, :4], phi[:4, 4]

    eps = 1e-6
    centre = ("q1_0", "dq1_0", "q2_0", "dq2_0")

    def step_from(j, sign):
        # Start exactly at +-eps along state j (no random offset), one step with zero torque.
        start = {"q_spread": 0.0, "dq_spread": 0.0, "reset_on_failure": False, centre[j]: sign * eps}
        plant = Slave(pendubot_fmu, **start)
        plant.step(0.0)
        x = plant.state()
        plant.close()
        return x

    Ad_fd = np.column_stack([(step_from(j, 1) - step_from(j, -1)) / (2 * eps) for j in range(4)])
    assert np.allclose(Ad_fd, Ad, rtol=1e-6, atol=1e-8), Ad_fd - Ad

    # The input column from one saved state at upright, restored for each torque.
    plant = Slave(pendubot_fmu, q_spread=0.0, reset_on_failure=False)
    saved = plant.fmu.getFMUstate()

    def step_with(tau):
        plant.fmu.setFMUstate(saved)
        plant.t = 0.0
        plant.step(tau)
        return plant.state()

    Bd_fd = (step_with(eps) - step_with(-eps)) / (2 * eps)
    assert np.allclose(Bd_fd, Bd, rtol=1e-6, atol=1e-10), Bd_fd - Bd
    plant.fmu.freeFMUstate(saved)
    plant.close()


RESTORE_SCRIPT = r"""
import json, sys
from pendubot_adhdp.handle import Fmu
path, blob_file, t0 = sys.argv[1], sys.argv[2], float(sys.argv[3])
plant = Fmu(path)
inst = plant.instance("restored")
inst.slave.setFMUstate(inst.slave.deSerializeFMUstate(open(blob_file, "rb").read()))
x_vr = [plant.vr(n) for n in ("q1", "dq1", "q2", "dq2")]
inst.time, rows = t0, []
for _ in range(500):
    x = inst.slave.getReal(x_vr)
    inst.set("tau", -0.5 if x[0] + 0.2 * x[1] > 0 else 0.5)
    inst.step(0.01)
    rows.append([v.hex() for v in x] + [inst.get("trial")])
print(json.dumps(rows))
"""


def test_serialized_state_continues_bit_identically_in_a_fresh_process(pendubot_fmu, tmp_path):
    plant = Slave(pendubot_fmu, seed=21)
    for _ in range(300):
        plant.step(0.3)
    state = plant.fmu.getFMUstate()
    blob = plant.fmu.serializeFMUstate(state)
    (tmp_path / "state.bin").write_bytes(bytes(blob))
    t0, rows = plant.t, []
    for _ in range(500):
        x = plant.state()
        plant.step(-0.5 if x[0] + 0.2 * x[1] > 0 else 0.5)
        rows.append([float(v).hex() for v in x] + [plant.fmu.getInteger([plant.vr["trial"]])[0]])
    plant.close()
    out = subprocess.run(
        [sys.executable, "-c", RESTORE_SCRIPT, pendubot_fmu, str(tmp_path / "state.bin"), repr(t0)],
        capture_output=True,
        text=True,
        check=True,
    )
    assert json.loads(out.stdout) == rows


def test_shared_library_exports_only_fmi2_and_needs_only_the_c_runtime(pendubot_fmu, tmp_path):
    with zipfile.ZipFile(pendubot_fmu) as z:
        z.extract("binaries/linux64/Pendubot.so", tmp_path)
    so = tmp_path / "binaries/linux64/Pendubot.so"
    symbols = subprocess.run(
        ["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True
    ).stdout.split("\n")
    names = [line.split()[-1] for line in symbols if line.strip()]
    # One library serves Pendubot.fmu and Pendubot-fmi3.fmu: the 44 FMI 2.0 functions and the 75 of FMI 3.0.
    fmi2, fmi3 = ([n for n in names if n.startswith(prefix)] for prefix in ("fmi2", "fmi3"))
    assert (len(fmi2), len(fmi3), len(names)) == (44, 75, 119), names
    deps = subprocess.run(["ldd", str(so)], capture_output=True, text=True, check=True).stdout
    libraries = {line.split()[0] for line in deps.strip().split("\n")}
    allowed = ("linux-vdso", "libc.so", "libm.so", "libgcc_s.so", "ld-linux", "/lib64/ld-linux")
    assert all(lib.startswith(allowed) for lib in libraries), libraries


def test_directional_derivatives_are_the_exact_jacobian_along_runs(pendubot_fmu):
    """fmi2GetDirectionalDerivative of der(x) in (x, tau) against central differences of the
    independent NumPy eq. 21, at the states of runs under random torques, both plants."""
    from pendubot_reference import derivative

    fmu = Fmu(pendubot_fmu)
    unknowns = [fmu.vr(n) for n in ("der(q1)", "der(dq1)", "der(q2)", "der(dq2)")]
    knowns = [fmu.vr(n) for n in ("q1", "dq1", "q2", "dq2", "tau")]
    rng = np.random.default_rng(5)
    worst, states = 0.0, 0
    for theta2 in (0.0306, 0.0106):
        theta = (0.0308, theta2, 0.0095, 0.2087, 0.0630)
        inst = fmu.instance("jacobian", theta2=theta2, q_spread=0.15, dq_spread=1.0, seed=int(rng.integers(1000)))
        for _ in range(300):
            tau = float(rng.uniform(-1, 1))
            inst.set("tau", tau)
            inst.step(0.01)
            x = np.array(inst.slave.getReal(knowns[:4]))
            exact = np.column_stack([inst.slave.getDirectionalDerivative(unknowns, knowns, list(e)) for e in np.eye(5)])
            z, h = np.append(x, tau), 1e-6
            numeric = np.column_stack(
                [
                    (
                        derivative(z[:4] + h * e[:4], z[4] + h * e[4], theta)
                        - derivative(z[:4] - h * e[:4], z[4] - h * e[4], theta)
                    )
                    / (2 * h)
                    for e in np.eye(5)
                ]
            )
            scale = np.maximum(np.abs(exact).max(axis=0), 1.0)
            worst = max(worst, float((np.abs(exact - numeric).max(axis=0) / scale).max()))
            states += 1
        inst.close()
    fmu.close()
    assert states == 600 and worst < 1e-7, worst
