"""A thin, fast handle on an FMI 2.0 or FMI 3.0 Co-Simulation FMU through fmpy.

fmpy's FMU2Slave or FMU3Slave does the loading, instantiation and error checking; the per-step
calls go to the library's functions directly with preallocated ctypes arrays, so that a coupled
step costs a handful of ctypes calls and no Python lists. `Instance.calls` gives those functions
with FMI 2.0's argument lists whatever the standard, so a master is written once."""

import ctypes
import shutil
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"

_real = ctypes.c_double
_uint = ctypes.c_uint
_int = ctypes.c_int


def dist_fmu(model, fmi_version=2):
    """The built FMU of `model` for FMI 2.0 (dist/<model>.fmu) or FMI 3.0 (dist/<model>-fmi3.fmu)."""
    return DIST / (f"{model}.fmu" if fmi_version == 2 else f"{model}-fmi3.fmu")


class Fmu:
    """An unpacked FMU: model description, variable references and an extraction directory."""

    def __init__(self, path):
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.dir = extract(self.path)
        self.vars = {v.name: v for v in self.md.modelVariables}

    def vr(self, name):
        return self.vars[name].valueReference

    def plant_io(self):
        """A plant FMU's coupling, from its model description: ((the four state outputs in
        order, "r"), the actuator input). The state outputs are its continuous Real outputs in
        the order of the variable table, the reward is the output `r`, the actuator its one
        continuous Real input."""
        real = ("Real", "Float64")
        continuous = [v for v in self.md.modelVariables if v.type in real and v.variability == "continuous"]
        states = tuple(v.name for v in continuous if v.causality == "output")
        inputs = [v.name for v in continuous if v.causality == "input"]
        if len(states) != 4 or len(inputs) != 1 or "r" not in self.vars:
            raise ValueError(
                f"{self.path} is not a plant of this project: it needs four continuous Real outputs, "
                f"one continuous Real input and a reward r (it has outputs {states}, inputs {inputs})"
            )
        return (*states, "r"), inputs[0]

    def instance(self, name="instance", **start):
        return Instance(self, name, start)

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


class Instance:
    """One instance, in Step Complete (FMI 3.0: Step Mode) after construction (start values set in
    Initialization Mode). `start` maps variable names to values; the type comes from the model
    description."""

    def __init__(self, fmu, name, start):
        self.fmu = fmu
        self.fmi3 = fmu.md.fmiVersion.startswith("3.")
        kwargs = dict(
            guid=fmu.md.guid,
            unzipDirectory=fmu.dir,
            modelIdentifier=fmu.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        s = self.slave = FMU3Slave(**kwargs) if self.fmi3 else FMU2Slave(**kwargs)
        s.instantiate()
        if self.fmi3:
            s.enterInitializationMode(startTime=0.0)
        else:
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
        s = self.slave
        getter = {
            "Real": s.getReal if not self.fmi3 else None,
            "Float64": getattr(s, "getFloat64", None),
            "Integer": getattr(s, "getInteger", None),
            "Int32": getattr(s, "getInt32", None),
            "Enumeration": s.getInt64 if self.fmi3 else getattr(s, "getInteger", None),
            "Boolean": s.getBoolean,
            "String": s.getString,
        }[v.type]
        return getter([v.valueReference])[0]

    def step(self, h):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def calls(self):
        """(get_real, set_real, get_int, do_step) of the library, called with FMI 2.0's argument
        lists (instance, refs, n, values) and (instance, t, h, flag) in either standard."""
        dll = ctypes.CDLL(self.slave.dll._name)
        if not self.fmi3:
            return dll.fmi2GetReal, dll.fmi2SetReal, dll.fmi2GetInteger, dll.fmi2DoStep
        get_real, set_real, get_int, do_step = dll.fmi3GetFloat64, dll.fmi3SetFloat64, dll.fmi3GetInt32, dll.fmi3DoStep
        flags, last = (ctypes.c_bool * 3)(), ctypes.c_double()
        event, stop, early = (ctypes.byref(flags, i) for i in range(3))
        return (
            lambda c, vr, n, v: get_real(c, vr, n, v, n),
            lambda c, vr, n, v: set_real(c, vr, n, v, n),
            lambda c, vr, n, v: get_int(c, vr, n, v, n),
            lambda c, t, h, flag: do_step(c, t, h, flag, event, stop, early, ctypes.byref(last)),
        )

    def close(self, terminate=True):
        if terminate:
            self.slave.terminate()
        self.slave.freeInstance()


def set_value(slave, v, value):
    """Sets variable `v` (fmpy's model variable) of an FMU2Slave or FMU3Slave through the setter
    of its type (FMI 3.0 sets Enumerations as Int64)."""
    fmi3 = isinstance(slave, FMU3Slave)
    if v.type in ("Real", "Float64"):
        (slave.setFloat64 if fmi3 else slave.setReal)([v.valueReference], [float(value)])
    elif v.type in ("Integer", "Int32"):
        (slave.setInt32 if fmi3 else slave.setInteger)([v.valueReference], [int(value)])
    elif v.type == "Enumeration":
        (slave.setInt64 if fmi3 else slave.setInteger)([v.valueReference], [int(value)])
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
