"""Fixtures for the fmpy tests of MultiContactCoM.fmu.

The FMU is taken from $MULTICONTACT_FMU when set; otherwise it is built once per session
with `cargo run --release -p fmu-build` (which prints the path of the .fmu).
"""

import os
import pathlib
import subprocess
from ctypes import byref

import pytest
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]

# fmpy's native logger proxy (it formats the "%s" message) keeps ONE Python logger per
# process, so all instances share one callback and one message list; entries carry the
# instance name.
MESSAGES = []


def _log(env, instance_name, status, category, message):
    MESSAGES.append(
        (instance_name.decode(), status, category.decode(), message.decode("utf-8", "replace"))
    )


CALLBACKS = fmi2CallbackFunctions()
CALLBACKS.logger = fmi2CallbackLoggerTYPE(_log)
CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(CALLBACKS))


def build_fmu():
    path = os.environ.get("MULTICONTACT_FMU")
    if path:
        return path
    out = subprocess.run(
        ["cargo", "run", "-q", "--release", "-p", "fmu-build"],
        cwd=ROOT,
        check=True,
        stdout=subprocess.PIPE,
        text=True,
    ).stdout
    return out.strip().splitlines()[-1]


class Harness:
    """The unzipped FMU and helpers to make instances."""

    def __init__(self, fmu_path):
        self.path = fmu_path
        self.md = read_model_description(fmu_path)
        self.dir = extract(fmu_path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.dt = float(self.md.defaultExperiment.stepSize)
        self.stop = float(self.md.defaultExperiment.stopTime)
        self._count = 0

    def slave(self, name=None, logging_on=False):
        self._count += 1
        name = name or f"py{self._count}"
        s = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        s.instantiate(callbacks=CALLBACKS, loggingOn=logging_on)
        return s

    def messages(self, slave):
        return [m for m in MESSAGES if m[0] == slave.instanceName]

    def clear(self):
        MESSAGES.clear()

    def outputs(self, kind):
        return [
            v.valueReference
            for v in self.md.modelVariables
            if v.causality == "output" and v.type == kind and v.name != "computeTime"
        ]

    def snapshot(self, s):
        """All outputs except computeTime, Reals as exact floats."""
        return (
            tuple(s.getReal(self.outputs("Real")))
            + tuple(s.getInteger(self.outputs("Integer")))
            + tuple(s.getBoolean(self.outputs("Boolean")))
        )

    def feed_back(self, s):
        """Ideal plant: measured wrench = the FMU's last reference wrench."""
        names = [
            (f"{limb}.measured.{part}.{ax}", f"{limb}.{part}.{ax}")
            for limb in ("leftFoot", "rightFoot", "leftHand", "rightHand")
            for part in ("force", "moment")
            for ax in "xyz"
        ]
        values = s.getReal([self.vr[o] for _, o in names])
        s.setReal([self.vr[i] for i, _ in names], values)


@pytest.fixture(scope="session")
def fmu():
    return Harness(build_fmu())
