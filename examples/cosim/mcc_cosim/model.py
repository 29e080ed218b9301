"""FMU instances in fmpy, with typed access by name, fast block transfers and errors that
carry the FMU's own log message."""

import math
import shutil
from ctypes import byref, c_double, c_int, c_uint

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

try:
    from fmpy.logging import addLoggerProxy
except ImportError:  # pragma: no cover - older fmpy
    addLoggerProxy = None

STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]

# fmpy's logger proxy formats the variadic message and keeps one Python logger per
# process: all instances share these callbacks; messages carry the instance name.
MESSAGES = []


def _text(b):
    return b.decode("utf-8", "replace") if b else ""


def _log(env, instance_name, status, category, message):
    MESSAGES.append((_text(instance_name), int(status), _text(category), _text(message)))


CALLBACKS = fmi2CallbackFunctions()
CALLBACKS.logger = fmi2CallbackLoggerTYPE(_log)
CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
if addLoggerProxy is not None:
    addLoggerProxy(byref(CALLBACKS))


class FmuError(RuntimeError):
    """An FMI call failed; the message names the instance, the call and the FMU's log."""


class Fmu:
    """A model description and the unzipped FMU (shared by its instances)."""

    def __init__(self, path):
        self.path = str(path)
        self.md = read_model_description(self.path, validate=False)
        if self.md.coSimulation is None:
            raise ValueError(f"{self.path}: not a co-simulation FMU")
        self.dir = extract(self.path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.is_pythonfmu = "pythonfmu" in (self.md.generationTool or "").lower()

    def var(self, name):
        try:
            return self.vars[name]
        except KeyError:
            raise KeyError(f"{self.md.modelName}: no variable named {name!r}") from None

    def outputs(self):
        return [v for v in self.md.modelVariables if v.causality == "output"]

    def cleanup(self):
        shutil.rmtree(self.dir, ignore_errors=True)


_CTYPE = {"Real": c_double, "Integer": c_int, "Boolean": c_int}


class Block:
    """Pre-built value-reference and value arrays for getting/setting many variables of
    one type in one FMI call."""

    def __init__(self, inst, names, kind):
        self.inst = inst
        self.names = list(names)
        self.kind = kind
        self.n = len(self.names)
        vrs = []
        for name in self.names:
            v = inst.fmu.var(name)
            if v.type != kind:
                raise TypeError(f"{inst.name}.{name} is {v.type}, not {kind}")
            vrs.append(v.valueReference)
        self.vr = (c_uint * self.n)(*vrs)
        self.values = (_CTYPE[kind] * self.n)()
        s = inst.slave
        self._get = {"Real": s.fmi2GetReal, "Integer": s.fmi2GetInteger, "Boolean": s.fmi2GetBoolean}[kind]
        self._set = {"Real": s.fmi2SetReal, "Integer": s.fmi2SetInteger, "Boolean": s.fmi2SetBoolean}[kind]

    def get(self):
        """Read the variables; returns a list of floats / ints."""
        if self.n:
            self.inst.call(self._get, self.vr, self.n, self.values)
        return self.values[:]

    def set(self, values):
        if self.n:
            self.values[:] = values
            self.inst.call(self._set, self.vr, self.n, self.values)


class Instance:
    """One FMI 2.0 co-simulation instance of an :class:`Fmu`."""

    def __init__(self, fmu, name, logging_on=None):
        self.fmu = fmu
        if logging_on is None:
            # pythonfmu passes no message at all to the logger, not even the text of an
            # error, unless logging is on: switch it on for pythonfmu FMUs.
            logging_on = fmu.is_pythonfmu
        self.name = name
        self.slave = FMU2Slave(
            guid=fmu.md.guid,
            unzipDirectory=fmu.dir,
            modelIdentifier=fmu.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fatal = False
        self.free = False
        self.guard("fmi2Instantiate", self.slave.instantiate, callbacks=CALLBACKS, loggingOn=logging_on)

    # ---- error handling ---------------------------------------------------------------
    def guard(self, what, f, *args, **kwargs):
        start = len(MESSAGES)
        try:
            return f(*args, **kwargs)
        except FMICallException as e:
            self._note(e.status)
            raise FmuError(self._message(what, STATUS[e.status] if e.status < 6 else e.status, start)) from None
        except Exception as e:
            if "Failed to instantiate" in str(e):
                raise FmuError(self._message(what, "failure", start)) from None
            raise

    def call(self, f, *args):
        start = len(MESSAGES)
        try:
            return f(self.slave.component, *args)
        except FMICallException as e:
            self._note(e.status)
            raise FmuError(self._message(getattr(f, "__name__", "FMI call"), STATUS[e.status], start)) from None

    def _note(self, status):
        if status == 4:  # fmi2Fatal: the instance must not be called again
            self.fatal = True

    def _message(self, what, status, start):
        logs = [m[3] for m in MESSAGES[start:] if m[0] == self.name and m[1] >= 2]
        detail = ("; FMU log: " + " | ".join(logs)) if logs else " (the FMU logged no message)"
        return f"{self.name} ({self.fmu.md.modelName}): {what} returned {status}{detail}"

    # ---- typed access by name -----------------------------------------------------------
    def set(self, name, value):
        v = self.fmu.var(name)
        vr = [v.valueReference]
        s = self.slave
        if v.type == "Real":
            value = float(value)
            self.guard(f"fmi2SetReal({name})", s.setReal, vr, [value])
        elif v.type in ("Integer", "Enumeration"):
            if isinstance(value, float) and not value.is_integer():
                raise ValueError(f"{self.name}.{name} is an Integer: {value} is not an integer")
            self.guard(f"fmi2SetInteger({name})", s.setInteger, vr, [int(value)])
        elif v.type == "Boolean":
            self.guard(f"fmi2SetBoolean({name})", s.setBoolean, vr, [bool(value)])
        elif v.type == "String":
            self.guard(f"fmi2SetString({name})", s.setString, vr, [str(value)])
        else:
            raise TypeError(f"{self.name}.{name}: unsupported type {v.type}")

    def get(self, name):
        v = self.fmu.var(name)
        vr = [v.valueReference]
        s = self.slave
        if v.type == "Real":
            return self.guard(f"fmi2GetReal({name})", s.getReal, vr)[0]
        if v.type in ("Integer", "Enumeration"):
            return self.guard(f"fmi2GetInteger({name})", s.getInteger, vr)[0]
        if v.type == "Boolean":
            return bool(self.guard(f"fmi2GetBoolean({name})", s.getBoolean, vr)[0])
        if v.type == "String":
            return self.guard(f"fmi2GetString({name})", s.getString, vr)[0].decode()
        raise TypeError(f"{self.name}.{name}: unsupported type {v.type}")

    def block(self, names, kind):
        return Block(self, names, kind)

    # ---- life cycle ---------------------------------------------------------------------
    def setup(self, start, stop=None):
        self.guard("fmi2SetupExperiment", self.slave.setupExperiment, startTime=start, stopTime=stop)

    def enter_init(self):
        self.guard("fmi2EnterInitializationMode", self.slave.enterInitializationMode)

    def exit_init(self):
        self.guard("fmi2ExitInitializationMode", self.slave.exitInitializationMode)

    def do_step(self, t, h):
        self.call(self.slave.fmi2DoStep, t, h, 1)

    def terminate(self):
        self.guard("fmi2Terminate", self.slave.terminate)

    def close(self):
        """Terminate and free the instance; after fmi2Fatal nothing may be called (FMI 2.0),
        so a dead instance is left alone (and its memory leaked)."""
        if self.free:
            return
        self.free = True
        if self.fatal:
            return
        try:
            self.slave.terminate()
        except FMICallException:
            pass  # e.g. after an Error: freeing is still allowed and is what matters here
        self.slave.freeInstance()


def finite(name, value):
    """Reject a non-finite parameter value early, naming it."""
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"parameter {name} = {value}: not finite")
    return value
