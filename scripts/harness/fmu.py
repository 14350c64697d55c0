"""A thin, fast handle on an FMI 2.0 Co-Simulation FMU through fmpy.

fmpy's FMU2Slave does the loading, instantiation and error checking; the per-step calls go to
the library's functions directly with preallocated ctypes arrays, so that a coupled step costs a
handful of ctypes calls and no Python lists."""

import ctypes
import shutil
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"

_real = ctypes.c_double
_uint = ctypes.c_uint
_int = ctypes.c_int


class Fmu:
    """An unpacked FMU: model description, variable references and an extraction directory."""

    def __init__(self, path):
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.dir = extract(self.path)
        self.vars = {v.name: v for v in self.md.modelVariables}

    def vr(self, name):
        return self.vars[name].valueReference

    def instance(self, name="instance", **start):
        return Instance(self, name, start)

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


class Instance:
    """One instance, in Step Complete after construction (start values set in Initialization
    Mode). `start` maps variable names to values; the type comes from the model description."""

    def __init__(self, fmu, name, start):
        self.fmu = fmu
        self.slave = FMU2Slave(
            guid=fmu.md.guid,
            unzipDirectory=fmu.dir,
            modelIdentifier=fmu.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        s = self.slave
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for key, value in start.items():
            self.set(key, value)
        s.exitInitializationMode()
        self.component = s.component
        self.time = 0.0

    def set(self, name, value):
        set_value(self.slave, self.fmu.vars[name], value)

    def get(self, name):
        v = self.fmu.vars[name]
        getter = {
            "Real": self.slave.getReal,
            "Integer": self.slave.getInteger,
            "Enumeration": self.slave.getInteger,
            "Boolean": self.slave.getBoolean,
            "String": self.slave.getString,
        }[v.type]
        return getter([v.valueReference])[0]

    def step(self, h):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def close(self, terminate=True):
        if terminate:
            self.slave.terminate()
        self.slave.freeInstance()


def set_value(slave, v, value):
    """Sets variable `v` (fmpy's model variable) of an FMU2Slave through the setter of its type."""
    if v.type == "Real":
        slave.setReal([v.valueReference], [float(value)])
    elif v.type in ("Integer", "Enumeration"):
        slave.setInteger([v.valueReference], [int(value)])
    elif v.type == "Boolean":
        slave.setBoolean([v.valueReference], [bool(value)])
    else:
        slave.setString([v.valueReference], [str(value)])


def refs(*vrs):
    """A ctypes array of value references."""
    return (_uint * len(vrs))(*vrs)


def reals(n):
    return (_real * n)()


def ints(n):
    return (_int * n)()
