"""Fixtures for the fmpy tests of MultiContactCoM.fmu.

The FMU is taken from $MULTICONTACT_FMU when set; otherwise it is built once per session
with `cargo run --release -p fmu-build` (which prints the path of the .fmu). Instances come
from the co-simulation's fmpy layer (examples/cosim/mcc_cosim/model.py: callbacks, logger,
instantiation); the tests drive their raw `FMU2Slave`, whose calls raise fmpy's
`FMICallException`.
"""

import os
import pathlib
import subprocess

import pytest

from mcc_cosim import model

ROOT = pathlib.Path(__file__).resolve().parents[2]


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
        self.fmu = model.Fmu(fmu_path)
        self.md = self.fmu.md
        self.dir = self.fmu.dir
        self.vars = self.fmu.vars
        self.vr = {name: v.valueReference for name, v in self.vars.items()}
        self.dt = float(self.md.defaultExperiment.stepSize)
        self.stop = float(self.md.defaultExperiment.stopTime)
        # Ideal plant: every measured-wrench input `<limb>.measured.<x>` gets the FMU's
        # reference output `<limb>.<x>` (the limbs as the modelDescription names them).
        self.wrench = [
            (name, name.replace(".measured.", ".", 1))
            for name, v in self.vars.items()
            if v.causality == "input" and (".measured.force." in name or ".measured.moment." in name)
        ]
        self._count = 0

    def slave(self, name=None, logging_on=False):
        self._count += 1
        name = name or f"py{self._count}"
        return model.Instance(self.fmu, name, logging_on=logging_on).slave

    def messages(self, slave):
        return [m for m in model.MESSAGES if m[0] == slave.instanceName]

    def clear(self):
        model.MESSAGES.clear()

    def outputs(self, kind):
        return [
            v.valueReference
            for v in self.md.modelVariables
            if v.causality == "output" and v.type == kind and not v.name.startswith("computeTime")
        ]

    def snapshot(self, s):
        """All outputs except the wall-clock computeTime(Max), Reals as exact floats."""
        return (
            tuple(s.getReal(self.outputs("Real")))
            + tuple(s.getInteger(self.outputs("Integer")))
            + tuple(s.getBoolean(self.outputs("Boolean")))
        )

    def feed_back(self, s):
        """Ideal plant: measured wrench = the FMU's last reference wrench."""
        values = s.getReal([self.vr[o] for _, o in self.wrench])
        s.setReal([self.vr[i] for i, _ in self.wrench], values)


@pytest.fixture(scope="session")
def fmu():
    h = Harness(build_fmu())
    # 4 limbs x (force, moment) x 3 axes, each input paired with an output
    assert len(h.wrench) == 24 and all(h.vars[o].causality == "output" for _, o in h.wrench)
    return h
