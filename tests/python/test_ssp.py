"""The shipped SSPs: dist/PendubotADHDP.ssp, the paper's closed loop as an SSP 1.0 system, and
dist/<Plant>Packaged.ssp, each shipped plant with the controller packaged for it. They validate
against the SSP schemas shipped in fmpy, their connectors match the FMUs they pack and wire the loop
by name, no binding names an Enumeration (which libcosim drops), and fmpy's simulate_ssp (a Jacobi
master blind to dependencies) plays the paper's loop."""

import zipfile

import numpy as np
import pytest
from conftest import DIST
from fmpy import read_model_description
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import ParameterSet, read_ssd, read_ssv

SSP = DIST / "PendubotADHDP.ssp"
# Each shipped SSP: its FMUs, the plant's step, its state signals and its actuator.
SHIPPED = {
    "PendubotADHDP": ("Pendubot", "ADHDPController", "0.01", ("q1", "dq1", "q2", "dq2"), "tau"),
    "PendubotPackaged": ("Pendubot", "PendubotController", "0.01", ("q1", "dq1", "q2", "dq2"), "tau"),
    "CartPolePackaged": ("CartPole", "CartPoleController", "0.02", ("theta", "dtheta", "x", "dx"), "F"),
}


@pytest.fixture(scope="module")
def ssp():
    if not SSP.is_file():
        pytest.fail(f"{SSP} is missing: run scripts/build first")
    return str(SSP)


@pytest.mark.parametrize("name", SHIPPED)
def test_ssd_and_ssv_validate_against_the_ssp_schemas(name):
    path = str(DIST / f"{name}.ssp")
    ssd = read_ssd(path, validate=True)
    assert ssd.version == "1.0" and ssd.name == name
    for component in ("plant", "controller"):
        read_ssv(path, resource=f"resources/{component}.ssv", validate=True)


@pytest.mark.parametrize("name", SHIPPED)
def test_connectors_match_the_packed_fmus_and_the_loop_is_wired(name):
    plant, controller, step, states, actuator = SHIPPED[name]
    path = str(DIST / f"{name}.ssp")
    ssd = read_ssd(path)
    with zipfile.ZipFile(path) as z:
        text = z.read("SystemStructure.ssd").decode()
        assert f'oms:FixedStepMaster description="oms-ma" stepSize="{step}"' in text
        assert "String" not in text, "OMSimulator refuses String connectors"
        names = set(z.namelist())
    assert {f"resources/{plant}.fmu", f"resources/{controller}.fmu"} <= names
    kinds = {"input": "input", "output": "output", "parameter": "parameter"}
    for component in ssd.system.elements:
        md = read_model_description(str(DIST / component.source.split("/")[-1]))
        variables = {v.name: v for v in md.modelVariables}
        for c in component.connectors:
            assert kinds[variables[c.name].causality] == c.kind, (component.name, c.name)
            assert variables[c.name].type != "Enumeration", f"libcosim drops the Enumeration {c.name}"
    wired = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    assert wired == {("controller", actuator, "plant", actuator)} | {
        ("plant", n, "controller", n) for n in (*states, "r")
    }


def play(ssp, stop_time):
    """simulate_ssp of the packed system with its packed parameters, and those parameters."""
    # fmpy applies no ParameterBindings itself: hand it the packed parameter files, prefixed, with
    # typed values (its set_value would take the string "false" for true).
    typed = {"Real": float, "Integer": int, "Boolean": lambda v: v == "true"}
    params = ParameterSet(name="packed")
    for name in ("plant", "controller"):
        for p in read_ssv(ssp, resource=f"resources/{name}.ssv").parameters:
            p.name, p.value = f"{name}.{p.name}", typed[p.type](p.value)
            params.parameters.append(p)
    result = simulate_ssp(ssp, stop_time=stop_time, step_size=0.01, parameter_set=params)
    return result, {p.name: p.value for p in params.parameters}


def test_simulate_ssp_plays_the_loop_the_native_learner_computes(ssp, learner_step):
    """The controller in simulate_ssp's loop computes what the native learner of the packed
    parameters computes from the same inputs: fmpy's Jacobi master sets each component's inputs
    from the outputs of the previous step (all 0 before the first), steps it, and reads its
    outputs, so the controller's k-th step sees the plant's outputs recorded at row k - 1."""
    result, packed = play(ssp, 3.0)
    assert len(result) >= 300
    tau = result["controller.tau"]
    assert set(np.unique(tau[1:])) <= {-0.5, 0.5}
    trials = result["plant.trial"]
    assert trials[-1] > trials[0], "trials fail and restart"
    assert np.all(np.abs(result["plant.q2"]) < 0.5)
    names = ("q1", "dq1", "q2", "dq2", "r")
    seen = np.column_stack([result[f"controller.{n}"] for n in names])
    inputs = np.vstack([np.zeros(5), seen[:-1]])
    assert np.array_equal(seen[:, :4], np.column_stack([result[f"plant.{n}"] for n in names[:4]]))
    c = {k.removeprefix("controller."): v for k, v in packed.items() if k.startswith("controller.")}
    assert "algorithm" not in c, "an Enumeration is not bound: the controller runs its default, adhdp"
    assert c.pop("pretrained") is False
    replayed = learner_step({"algorithm": "adhdp", **c}, inputs, reports=True)["reports"]
    assert [r["tau"] for r in replayed] == list(tau), "the torques of the native learner"
    assert [r["u"] for r in replayed] == list(result["controller.u"])
    assert np.count_nonzero(inputs[:, 4]) >= 2, "failures among the replayed steps"
