"""The FMI 3.0 FMUs (dist/<Model>-fmi3.fmu, the same libraries as the FMI 2.0 ones) through fmpy's
FMI 3 API: they validate, the packed model descriptions are the checked-in ones, and the closed
loop, plain simulations, enumerations and derivatives give what the FMI 2.0 FMUs give."""

import zipfile

import numpy as np
import pytest
from conftest import ROOT, fmu_file
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu
from pendubot_adhdp.cosim import coupled_run
from pendubot_adhdp.handle import Fmu

MODELS = ["Pendubot", "CartPole", "ADHDPController"]


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_fmus_validate_and_pack_the_checked_in_model_description(model):
    path = fmu_file(f"{model}-fmi3")
    assert validate_fmu(path) == []
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
        packaged = z.read("modelDescription.xml").decode()
    assert packaged == (ROOT / "modelDescription" / "fmi3" / f"{model}.xml").read_text()
    assert f"binaries/x86_64-linux/{model}.so" in names


@pytest.fixture(scope="module")
def fmus():
    files = {
        (m, v): Fmu(fmu_file(m if v == 2 else f"{m}-fmi3")) for m in ("Pendubot", "ADHDPController") for v in (2, 3)
    }
    yield files
    for f in files.values():
        f.close()


@pytest.mark.parametrize("lam", [0.0, 0.85])
def test_the_fmi3_closed_loop_gives_the_fmi2_runs(fmus, lam):
    """Seeds 0-9 of both Table I rows, whole runs of up to 300 trials."""
    for seed in range(10):
        runs = [
            coupled_run(fmus["Pendubot", v], fmus["ADHDPController", v], seed, ctrl_start={"lambda": lam})
            for v in (2, 3)
        ]
        assert runs[0]["trial_lengths"] == runs[1]["trial_lengths"], f"seed {seed}, lambda {lam}"
        assert runs[0]["steps"] > 1000


@pytest.mark.parametrize("interface", ["CoSimulation", "ModelExchange"])
@pytest.mark.parametrize("model, start", [("Pendubot", {"tau": 0.1, "seed": 3}), ("CartPole", {"F": 1.0, "seed": 3})])
def test_plain_simulations_are_those_of_fmi2(model, start, interface):
    kwargs = dict(fmi_type=interface, stop_time=3.0, output_interval=0.01, start_values=start)
    if interface == "ModelExchange":
        kwargs.update(solver="CVode", relative_tolerance=1e-8)
    fmi2 = simulate_fmu(fmu_file(model), **kwargs)
    fmi3 = simulate_fmu(fmu_file(f"{model}-fmi3"), **kwargs)
    assert fmi2.dtype.names == fmi3.dtype.names
    for name in fmi2.dtype.names:
        assert np.array_equal(fmi2[name], fmi3[name]), name
    assert fmi3["trial"][-1] > 1


def test_enumerations_are_int64_and_the_independent_variable_is_time(fmus):
    ctrl = fmus["ADHDPController", 3]
    inst = ctrl.instance("enumerations", stop_rule=1)
    try:
        assert inst.get("stop_rule") == 1
        s, vr = inst.slave, ctrl.vr("stop_rule")
        with pytest.raises(FMICallException):
            s.setInt64([vr], [7])  # not an item's value: fmi3Error
        with pytest.raises(FMICallException):
            s.getInt32([vr])  # an Enumeration is not an Int32 variable
        inst.step(0.01)
        assert s.getFloat64([ctrl.vr("time")]) == [pytest.approx(0.01)]
    finally:
        inst.close()


def test_adjoint_derivatives_are_the_transposed_directional_ones(fmus):
    plant = fmus["Pendubot", 3]
    inst = plant.instance("partials", seed=4, q_spread=0.01)
    try:
        unknowns = [plant.vr(f"der({s})") for s in ("q1", "dq1", "q2", "dq2")]
        knowns = [plant.vr(s) for s in ("q1", "dq1", "q2", "dq2", "tau")]
        s = inst.slave
        jacobian = np.array([s.getDirectionalDerivative(unknowns, knowns, list(np.eye(5)[j])) for j in range(5)]).T
        seed = [0.3, -1.0, 2.0, 0.5]
        # One sensitivity per known (FMI 3.0, fmi3GetAdjointDerivative); fmpy's default is one per unknown.
        adjoint = np.array(s.getAdjointDerivative(unknowns, knowns, seed, nSensitivity=len(knowns)))
        assert np.allclose(adjoint, np.array(seed) @ jacobian, rtol=1e-12, atol=1e-12)
        assert jacobian[0, 1] == 1.0 and jacobian[2, 3] == 1.0
    finally:
        inst.close()
