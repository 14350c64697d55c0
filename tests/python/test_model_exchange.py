"""Both plants as Model Exchange FMUs in fmpy: integrated by CVODE they follow the Co-Simulation
trajectory of a trial up to its failure, the failure is a state event inside the failing
communication step, and the trials restart from the same seeded starts."""

import ctypes
import zipfile
from xml.etree import ElementTree

import numpy as np
import pytest
from conftest import fmu_file
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model

# (FMU, input, its constant value, the angles compared, the state variables)
PLANTS = [
    ("Pendubot", "tau", 0.1, ("q1", "q2"), ("q1", "dq1", "q2", "dq2")),
    ("CartPole", "F", 1.0, ("theta", "x"), ("theta", "dtheta", "x", "dx")),
]
H = 0.01
# What ME with CVODE at rtol 1e-10 may differ from the FMU's own RK4 by. The pendubot's default
# 2.5 ms substeps give 2e-9 rad here. The cart-pole's RK4 runs at 2.5 ms too (its default, one
# substep per step, is 9e-7 m off); what remains, 2e-7 m, is its Coulomb friction switching sign
# at dx = 0 at the start, which neither integrator resolves exactly.
TOLERANCE = 1e-6
SUBSTEP = {"Pendubot": {}, "CartPole": {"max_step": 0.0025}}


def simulate(name, interface, start, stop_time, outputs):
    kwargs = {"solver": "CVode", "relative_tolerance": 1e-10} if interface == "ModelExchange" else {}
    return simulate_fmu(
        fmu_file(name),
        fmi_type=interface,
        start_values=start,
        stop_time=stop_time,
        output_interval=H,
        output=list(outputs) + ["trial", "failed"],
        **kwargs,
    )


@pytest.mark.parametrize("name, u, value, angles, states", PLANTS)
def test_model_exchange_with_cvode_follows_co_simulation_up_to_the_failure(name, u, value, angles, states):
    start = {u: value, "seed": 3, **SUBSTEP[name]}
    cs = simulate(name, "CoSimulation", start, 10.0, states)
    me = simulate(name, "ModelExchange", start, 10.0, states)
    failing = np.flatnonzero(cs["failed"])[0]
    t_fail_cs = cs["time"][failing]
    assert 0.2 < t_fail_cs < 10.0, "a constant input ends the first trial"
    # Every communication point of trial 1 inside the box, where ME records the same time.
    grid = cs["time"][:failing]
    rows = [np.flatnonzero(np.isclose(me["time"], t, rtol=0, atol=1e-9))[0] for t in grid]
    worst = max(np.max(np.abs(me[a][rows] - cs[a][:failing])) for a in angles)
    assert worst <= TOLERANCE, f"{name}: ME and CS differ by {worst:.3g} rad/m before the failure"
    assert worst > 0, "two integrators cannot agree to the last bit: the comparison must compare"
    # The failure is a state event inside the failing step: after the last point inside the box.
    t_fail_me = me["time"][np.flatnonzero(me["failed"])[0]]
    assert t_fail_cs - H < t_fail_me <= t_fail_cs + 1e-9, (t_fail_me, t_fail_cs)


@pytest.mark.parametrize("name, u, value, angles, states", PLANTS)
def test_trials_restart_from_the_seeded_starts_of_co_simulation(name, u, value, angles, states):
    start = {u: value, "seed": 8}
    cs = simulate(name, "CoSimulation", start, 8.0, states)
    me = simulate(name, "ModelExchange", start, 8.0, states)

    def starts(result):
        first = [np.flatnonzero(result["trial"] == k)[0] for k in range(1, 5)]
        return [[result[s][i] for s in states] for i in first]

    assert me["trial"].max() >= 4, "constant input: several trials in 8 s"
    assert starts(me) == starts(cs), "the same start stream, drawn at the restart events"


@pytest.mark.parametrize("name", ["Pendubot", "CartPole"])
def test_model_description_declares_both_interfaces_and_the_state_structure(name):
    md = read_model_description(fmu_file(name), validate=True)
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfEventIndicators == 2
    assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    derivatives = [d.variable for d in md.derivatives]
    assert [d.name for d in derivatives] == [f"der({s.name})" for s in (d.derivative for d in derivatives)]
    with zipfile.ZipFile(fmu_file(name)) as z:
        xml = ElementTree.fromstring(z.read("modelDescription.xml"))
    reinit = {
        v.get("name"): real.get("reinit") for v in xml.iter("ScalarVariable") if (real := v.find("Real")) is not None
    }
    assert all(reinit[d.derivative.name] == "true" for d in derivatives), "the restart reinitializes every state"
    delay = next(v for v in md.modelVariables if v.name == "restart_delay")
    assert (delay.unit, float(delay.start)) == ("s", 0.01)


def derivatives_at(fmu, input_vr, point):
    """fmi2GetDerivatives at the states point[:4] and the input point[4] (Continuous-Time Mode)."""
    fmu.setContinuousStates((ctypes.c_double * 4)(*point[:4]), 4)
    fmu.setReal([input_vr], [point[4]])
    dx = (ctypes.c_double * 4)()
    fmu.getDerivatives(dx, 4)
    return np.array(dx)


@pytest.mark.parametrize("name, u, value, angles, states", PLANTS)
def test_directional_derivatives_match_differences_of_the_derivatives_under_model_exchange(
    name, u, value, angles, states, tmp_path
):
    md = read_model_description(fmu_file(name))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=extract(fmu_file(name), str(tmp_path)),
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="jacobian",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    unknowns = [vr[f"der({s})"] for s in states]
    knowns = [vr[s] for s in states] + [vr[u]]
    rng = np.random.default_rng(5)
    worst = 0.0
    for _ in range(200):
        x = rng.uniform(-1, 1, 4) * np.array([0.3, 2.0, 0.3, 2.0])
        input_value = rng.uniform(-1, 1) * value * 5
        derivatives_at(fmu, vr[u], np.append(x, input_value))
        for column in range(5):
            exact = np.array(fmu.getDirectionalDerivative(unknowns, knowns, list(np.eye(5)[column])))
            point = np.append(x, input_value)
            h = 1e-6 * (1 + abs(point[column]))
            step = h * np.eye(5)[column]
            numeric = (derivatives_at(fmu, vr[u], point + step) - derivatives_at(fmu, vr[u], point - step)) / (2 * h)
            derivatives_at(fmu, vr[u], point)
            worst = max(worst, np.max(np.abs(exact - numeric)) / max(1.0, np.max(np.abs(exact))))
    fmu.terminate()
    fmu.freeInstance()
    assert 0 < worst < 1e-7, f"{name}: worst relative difference {worst:.3g}"
