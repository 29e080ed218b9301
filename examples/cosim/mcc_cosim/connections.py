"""The connection table of the coupled system (one source of truth for every master).

generator -> plant, per limb: reference position and vertical velocity, commanded force
and moment, planned contact flag; and the CoM reference. plant -> generator, per limb: the measured contact
force and moment. Last, generator -> plant: the feet's orientation quaternions (the plant
turns the soles for the terrain contact; not in :func:`core_table`, which the MuJoCo plant,
whose feet do not yaw, extends). ``examples/cosim/connections.csv`` holds the same table for the Rust
master (``python -m mcc_cosim.connections`` rewrites it; a test checks they agree).
"""

import csv
import sys
from collections import namedtuple

from .paths import CONNECTIONS_CSV, GENERATOR, PLANT

LIMBS = ("leftFoot", "rightFoot", "leftHand", "rightHand")
AXES = ("x", "y", "z")

Connection = namedtuple("Connection", "source source_var target target_var type")
HEADER = ["source", "source_variable", "target", "target_variable", "type"]


FEET = ("leftFoot", "rightFoot")
QUAT = ("w", "x", "y", "z")


def table():
    """All connections, in a fixed order: :func:`core_table` and the feet's orientations."""
    out = core_table()
    for foot in FEET:
        for c in QUAT:
            out.append(Connection(GENERATOR, f"{foot}.orientation.{c}", PLANT, f"{foot}.ref.orientation.{c}", "Real"))
    return out


def core_table():
    """The connections every plant of this project takes (positions, wrenches, contact flags,
    CoM, vertical velocities; measured wrenches back)."""
    out = []
    for limb in LIMBS:
        for what in ("position", "force", "moment"):
            for ax in AXES:
                out.append(Connection(GENERATOR, f"{limb}.{what}.{ax}", PLANT, f"{limb}.ref.{what}.{ax}", "Real"))
        out.append(Connection(GENERATOR, f"{limb}.inContact", PLANT, f"{limb}.ref.inContact", "Boolean"))
    for ax in AXES:
        out.append(Connection(GENERATOR, f"com.{ax}", PLANT, f"com.ref.{ax}", "Real"))
    for limb in LIMBS:
        out.append(Connection(GENERATOR, f"{limb}.velocity.z", PLANT, f"{limb}.ref.velocity.z", "Real"))
    for limb in LIMBS:
        for what in ("force", "moment"):
            for ax in AXES:
                out.append(Connection(PLANT, f"{limb}.{what}.{ax}", GENERATOR, f"{limb}.measured.{what}.{ax}", "Real"))
    return out


def read_csv(path=CONNECTIONS_CSV):
    """Read a connection table CSV (header: source, source_variable, target,
    target_variable, type)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or rows[0] != HEADER:
        raise ValueError(f"{path}: the first line must be {','.join(HEADER)}")
    out = []
    for n, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != 5:
            raise ValueError(f"{path} line {n}: expected 5 fields, got {len(row)}")
        if row[4] not in ("Real", "Integer", "Boolean"):
            raise ValueError(f"{path} line {n}: type {row[4]!r} is not Real, Integer or Boolean")
        out.append(Connection(*row))
    return out


def write_csv(path=CONNECTIONS_CSV, connections=None):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(HEADER)
        for c in connections or table():
            w.writerow(list(c))


def check(connections, fmus):
    """Check every connection against the model descriptions (``fmus``: instance name ->
    :class:`model.Fmu`); raise ValueError naming the first bad one."""
    seen = set()
    for c in connections:
        for inst, var, causality in ((c.source, c.source_var, "output"), (c.target, c.target_var, "input")):
            if inst not in fmus:
                raise ValueError(f"connection {c}: unknown instance {inst!r}")
            v = fmus[inst].vars.get(var)
            if v is None:
                raise ValueError(f"connection {c}: {inst} has no variable {var!r}")
            if v.causality != causality:
                raise ValueError(f"connection {c}: {inst}.{var} is {v.causality}, not {causality}")
            if v.type != c.type:
                raise ValueError(f"connection {c}: {inst}.{var} is {v.type}, not {c.type}")
        if (c.target, c.target_var) in seen:
            raise ValueError(f"connection {c}: input {c.target}.{c.target_var} is connected twice")
        seen.add((c.target, c.target_var))


if __name__ == "__main__":
    write_csv(sys.argv[1] if len(sys.argv) > 1 else CONNECTIONS_CSV)
