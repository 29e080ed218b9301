"""The MuJoCo plant's connection table: the kinematic plant's core table
(``mcc_cosim.connections.core_table()``, every row applies unchanged; not the feet's
orientations: the MuJoCo feet do not yaw, so this plant cannot walk turned steps) plus the reference
velocities in x/y and of the CoM, and the measured limb positions for the generator's
``<limb>.measured.position.*`` inputs (issue 13, generator change (b)).

``examples/mujoco_plant/connections.csv`` holds the same table (``python -m
mj_cosim.connections`` rewrites it; a test checks they agree).
"""

import sys

from mcc_cosim import connections as base
from mcc_cosim.connections import Connection, read_csv  # noqa: F401
from mcc_cosim.paths import GENERATOR, PLANT

from .paths import CONNECTIONS_CSV

LIMBS = base.LIMBS
AXES = base.AXES

# Generator inputs that may not exist yet (the generator change (b) of issue 13): their
# connections are skipped, with a note, when the generator FMU lacks them.
OPTIONAL_PREFIX = tuple(f"{limb}.measured.position." for limb in LIMBS)
# The Boolean parameter that says the measured positions are connected.
MEASURED_POSITIONS_PARAMETER = "measuredPositionsConnected"


def table():
    out = list(base.core_table())
    for limb in LIMBS:
        for ax in ("x", "y"):
            out.append(Connection(GENERATOR, f"{limb}.velocity.{ax}", PLANT, f"{limb}.ref.velocity.{ax}", "Real"))
    for ax in AXES:
        out.append(Connection(GENERATOR, f"comVel.{ax}", PLANT, f"comVel.ref.{ax}", "Real"))
    for limb in LIMBS:
        for ax in AXES:
            out.append(Connection(PLANT, f"{limb}.position.{ax}", GENERATOR, f"{limb}.measured.position.{ax}", "Real"))
    return out


def is_optional(c):
    return c.target == GENERATOR and c.target_var.startswith(OPTIONAL_PREFIX)


def usable(connections, fmus, note=print):
    """The connections whose variables exist; optional ones missing from the generator are
    dropped with one note. Everything else is checked by ``mcc_cosim.connections.check``
    (a missing non-optional variable is an error)."""
    gen = fmus[GENERATOR]
    missing = [c for c in connections if is_optional(c) and c.target_var not in gen.vars]
    if missing and note is not None:
        note(
            f"note: {gen.md.modelName} has no input {missing[0].target_var} (and {len(missing) - 1} more "
            "measured-position inputs): those connections are skipped; landed contact heights use the "
            "generator's own references"
        )
    keep = [c for c in connections if c not in missing]
    base.check(keep, fmus)
    return keep, not missing and any(is_optional(c) for c in keep)


if __name__ == "__main__":
    base.write_csv(sys.argv[1] if len(sys.argv) > 1 else CONNECTIONS_CSV, table())
