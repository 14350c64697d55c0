"""A declared range is a promise: for every parameter of every FMU in dist/ (the plants, the
controller and the controllers packaged for the shipped plants), FMI 2.0 and 3.0, a value on
a declared bound initializes (the other parameters at their defaults) and a value just beyond it
is refused by the set call itself, with the instance left usable."""

import math

import pytest
from conftest import fmu_file
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

FMUS = [
    (name + suffix, suffix == "-fmi3")
    for name in ("Pendubot", "CartPole", "ADHDPController", "PendubotController", "CartPoleController")
    for suffix in ("", "-fmi3")
]


def bounded(md):
    """(variable, value on the bound, value just beyond it) for every declared bound of a parameter."""
    out = []
    for v in md.modelVariables:
        if v.causality != "parameter" or v.type not in ("Real", "Float64", "Integer", "Int32"):
            continue
        real = v.type in ("Real", "Float64")
        for text, up in ((v.min, False), (v.max, True)):
            if text is None:
                continue
            value = float(text) if real else int(text)
            beyond = math.nextafter(value, math.inf if up else -math.inf) if real else value + (1 if up else -1)
            out.append((v, value, beyond))
    return out


def open_instance(path, md, fmi3, unzipped):
    cls = FMU3Slave if fmi3 else FMU2Slave
    token = md.instantiationToken if fmi3 else md.guid
    inst = cls(guid=token, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier)
    inst.instantiate()
    return inst


def set_value(inst, v, value, fmi3):
    real = v.type in ("Real", "Float64")
    if fmi3:
        (inst.setFloat64 if real else inst.setInt32)([v.valueReference], [value])
    else:
        (inst.setReal if real else inst.setInteger)([v.valueReference], [value])


@pytest.mark.parametrize("name,fmi3", FMUS)
def test_every_declared_bound_initializes_and_just_beyond_is_refused(name, fmi3, tmp_path):
    path = fmu_file(name)
    md = read_model_description(path)
    unzipped = extract(path, str(tmp_path))
    cases = bounded(md)
    assert cases, name
    breaches = []
    for v, value, beyond in cases:
        inst = open_instance(path, md, fmi3, unzipped)
        try:
            try:
                set_value(inst, v, beyond, fmi3)
                breaches.append(f"{v.name} = {beyond!r} beyond its bound {value!r} was accepted")
            except Exception:
                pass
            try:
                set_value(inst, v, value, fmi3)
                if fmi3:
                    inst.enterInitializationMode(startTime=0.0)
                else:
                    inst.setupExperiment(startTime=0.0)
                    inst.enterInitializationMode()
                inst.exitInitializationMode()
            except Exception as e:
                breaches.append(f"{v.name} = {value!r} on its declared bound did not initialize: {e}")
        finally:
            inst.freeInstance()
    assert not breaches, f"{len(breaches)} of {2 * len(cases)} checks:\n" + "\n".join(breaches)
