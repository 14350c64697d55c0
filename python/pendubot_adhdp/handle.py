"""A thin, fast handle on an FMI 2.0 or FMI 3.0 Co-Simulation FMU through fmpy.

fmpy's FMU2Slave or FMU3Slave does the loading, instantiation and error checking; the per-step
calls go to the library's functions directly with preallocated ctypes arrays, so that a coupled
step costs a handful of ctypes calls and no Python lists. `Instance.calls` gives those functions
with FMI 2.0's argument lists whatever the standard, so a master is written once. One instance
setup serves every FMU and both standards: the masters, the Gymnasium environments and the
tools all make their instances here."""

import ctypes
import itertools
import os
import shutil
import weakref

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException, printLogMessage
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi3 import FMU3Slave
from fmpy.logging import addLoggerProxy

_real = ctypes.c_double
_uint = ctypes.c_uint
_int = ctypes.c_int


STATUS = ("ok", "warning", "discard", "error", "fatal", "pending")


class FmuError(RuntimeError):
    """An FMU refused a call; the message names the call and, where they were captured, what the
    FMU logged."""


# The FMI 2.0 FMUs log "%s" with the message as a variadic argument, which only fmpy's native
# logger proxy can format. That proxy forwards to one logger per process (each addLoggerProxy
# replaces it, for fmpy's default callbacks too), so the one logger here lives as long as the
# process and routes by the componentEnvironment each capturing instance was given: its messages to
# its own list, every other instance's to fmpy's default printer, as without this module. FMI 3.0's
# logger is not variadic: each capturing instance has its own.
_MESSAGES = {}  # componentEnvironment -> the messages of that instance
_KEYS = itertools.count(1)


def _label(status):
    return STATUS[status] if 0 <= status < len(STATUS) else f"illegal status {status}"


def _route(env, name, status, category, message):
    messages = _MESSAGES.get(env or 0)
    if messages is None:
        printLogMessage(env, name, status, category, message)
    else:
        messages.append(f"[{_label(status)}] {message.decode(errors='replace')}")


_LOGGER = fmi2CallbackLoggerTYPE(_route)

SEED_MAX = 2**31 - 1  # the largest seed: the FMUs' seed parameter is an FMI Integer

# FMI 3.0's names of the FMI 2.0 functions the masters call.
_FMI3_NAMES = {"GetReal": "GetFloat64", "SetReal": "SetFloat64", "GetInteger": "GetInt32"}


def _remove_unpacked(directory, owner):
    """Removes an FMU's extraction directory, in the process that unpacked it only: a forked
    worker holds its master's `Fmu` objects too, and must not remove what its master still uses."""
    if os.getpid() == owner:
        shutil.rmtree(directory, ignore_errors=True)


def _keep():
    pass


class Fmu:
    """An unpacked FMU: model description, variable references and an extraction directory.

    The directory is removed by `close`, at the end of a `with Fmu(path) as fmu:` block, when the
    object is collected, or when the interpreter exits, whichever comes first; close it before
    that where a long-lived process unpacks many FMUs."""

    def __init__(self, path):
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.dir = extract(self.path)
        self._remove = weakref.finalize(self, _remove_unpacked, self.dir, os.getpid())
        self.vars = {v.name: v for v in self.md.modelVariables}

    def __getstate__(self):
        return {k: v for k, v in self.__dict__.items() if k != "_remove"}

    def __setstate__(self, state):
        # A copy (a spawned worker's, copy.deepcopy's) uses the directory of the Fmu that unpacked
        # it, which alone removes it.
        self.__dict__.update(state)
        self._remove = _keep

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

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

    def instance(self, name="instance", capture_log=False, **start):
        return Instance(self, name, start, capture_log)

    def close(self):
        """Removes the extraction directory (once; its instances must be closed first)."""
        self._remove()


# The FMUs a worker process of a parallel study was handed by its master (`hand_over`), by role.
HANDED = {}


def hand_over(plant, ctrl):
    """A process pool's initializer: keeps the master's unpacked plant and controller FMUs in
    `HANDED` for the worker's runs, so that only the master unpacks (and removes) them."""
    HANDED["plant"], HANDED["ctrl"] = plant, ctrl


class Instance:
    """One instance, in Step Complete (FMI 3.0: Step Mode) after construction (start values set in
    Initialization Mode). `start` maps variable names to values; the type comes from the model
    description. With `capture_log` the FMU's messages are kept in `messages` and a refused call
    of `call`, the construction or `initialize` raises FmuError with them; otherwise fmpy's
    FMICallException, and the messages go to fmpy's printer."""

    def __init__(self, fmu, name, start, capture_log=False):
        self.fmu = fmu
        self.fmi3 = fmu.md.fmiVersion.startswith("3.")
        self.prefix = "fmi3" if self.fmi3 else "fmi2"
        self.messages = [] if capture_log else None
        self.initialized = False
        self.component = None
        kwargs = dict(
            guid=fmu.md.guid,
            unzipDirectory=fmu.dir,
            modelIdentifier=fmu.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        s = self.slave = FMU3Slave(**kwargs) if self.fmi3 else FMU2Slave(**kwargs)
        self.call("Instantiate", lambda: s.instantiate(**self._logging()))
        self.component = s.component
        try:
            self.initialize(start)
        except BaseException:
            self.close(terminate=False)
            raise

    def _logging(self):
        """The logger arguments of fmpy's instantiate: its default, or this instance's list."""
        if self.messages is None:
            return {}
        if self.fmi3:
            return {"logMessage": lambda env, status, category, message: self._log(status, message)}
        self._log_key = next(_KEYS)
        _MESSAGES[self._log_key] = self.messages
        cb = fmi2CallbackFunctions()
        cb.logger = _LOGGER
        cb.allocateMemory, cb.freeMemory = defaultCallbacks.allocateMemory, defaultCallbacks.freeMemory
        cb.componentEnvironment = self._log_key
        addLoggerProxy(ctypes.byref(cb))  # formats the message, then calls _LOGGER
        self._callbacks = cb  # the instance keeps a pointer to it: alive as long as the instance
        return {"callbacks": cb}

    def _log(self, status, message):
        self.messages.append(f"[{_label(status)}] {message.decode(errors='replace')}")

    def call(self, function, run):
        """Runs an fmpy call named `function` (without the standard's prefix, or a description
        such as "setting q_spread = 0.5"); with `capture_log`, a refusal raises FmuError."""
        if self.messages is None:
            return run()
        self.messages.clear()
        try:
            return run()
        except FMICallException as e:
            raise self.error(function, e.status) from None
        except Exception as e:
            raise FmuError(f"{self.fmu.md.modelName}: {self.name(function)} failed: {e}; {self.logged()}") from None

    def name(self, function):
        """A function's name in this instance's standard ("DoStep" -> "fmi3DoStep", "GetReal" ->
        "fmi3GetFloat64"); a description is kept as it is."""
        if not function[:1].isupper():
            return function
        return self.prefix + (_FMI3_NAMES.get(function, function) if self.fmi3 else function)

    def logged(self):
        if not self.messages:
            return "the FMU logged nothing"
        return "the FMU logged: " + " | ".join(self.messages)

    def error(self, function, status):
        """The FmuError of a call that returned `status`."""
        return FmuError(
            f"{self.fmu.md.modelName}.fmu refused {self.name(function)} (status {status}, {_label(status)}); "
            f"{self.logged()}"
        )

    def initialize(self, start):
        """Initializes with the start values `start`; an initialized instance is reset first
        (fmi2Reset / fmi3Reset), so one instance serves any number of runs."""
        s = self.slave
        if self.initialized:
            self.call("Reset", s.reset)
        if self.fmi3:
            self.call("EnterInitializationMode", lambda: s.enterInitializationMode(startTime=0.0))
        else:
            self.call("SetupExperiment", lambda: s.setupExperiment(startTime=0.0))
            self.call("EnterInitializationMode", s.enterInitializationMode)
        for key, value in start.items():
            self.call(f"setting {key} = {value!r}", lambda k=key, v=value: self.set(k, v))
        self.initialized = True  # from here on a reset applies, even if the exit fails
        self.call("ExitInitializationMode", s.exitInitializationMode)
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
        """Frees the instance (terminating it first if asked and initialized); a second close
        does nothing."""
        if self.component is not None:
            try:
                if terminate and self.initialized:
                    self.slave.terminate()
            except FMICallException:
                if self.messages is None:
                    raise
                # a capturing caller is freeing: a refused terminate loses nothing here
            finally:
                self.slave.freeInstance()
                self.component = None
                self.initialized = False
        _MESSAGES.pop(getattr(self, "_log_key", None), None)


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
