"""Plan files (TOML) as the generator reads them: phases, contacts, contact polygons; and
small plan texts for the scenarios (a biped walk; a replacement plan from a stance)."""

import tomllib
from dataclasses import dataclass, field

from .paths import DEFAULT_PLAN, default_plan_bytes


def _fmi_name(limb):
    """The FMU's name of a limb: its plan name in camelCase (`left_foot` -> `leftFoot`)."""
    first, *rest = limb.split("_")
    return first + "".join(w.capitalize() for w in rest)


# The limbs (plan names, in order) and their built-in polygons (the 0.24 x 0.14 sole and
# the finger triangle), as the bundled default plan states them in its [limbs] tables
# ("these equal the built-in defaults").
BUILTIN_VERTICES = {limb: t["vertices"] for limb, t in tomllib.loads(default_plan_bytes().decode())["limbs"].items()}
LIMBS = tuple(BUILTIN_VERTICES)
FMI = {limb: _fmi_name(limb) for limb in LIMBS}


@dataclass
class Contact:
    position: tuple
    ratio: object
    vertices: list
    yaw: float = 0.0  # [rad] rotation about the normal (issue 12)


@dataclass
class Phase:
    duration: float
    min: float
    max: float
    com_height: object
    contacts: dict = field(default_factory=dict)  # limb (plan name) -> Contact


@dataclass
class Plan:
    initial_com_height: float
    step_height: float
    phases: list
    vertices: dict  # limb -> polygon in the limb frame

    def starts(self):
        """Nominal start time of every phase, and the end of the plan (len + 1 values)."""
        out = [0.0]
        for p in self.phases:
            out.append(out[-1] + p.duration)
        return out

    def landings(self):
        """(phase j, limb): limbs not in contact in phase j and in contact in phase j + 1."""
        out = []
        for j in range(len(self.phases) - 1):
            for limb in LIMBS:
                if limb not in self.phases[j].contacts and limb in self.phases[j + 1].contacts:
                    out.append((j, limb))
        return out


def parse(text):
    d = tomllib.loads(text)
    margin = float(d.get("default_margin", 0.2))
    verts = {limb: BUILTIN_VERTICES[limb] for limb in LIMBS}
    for limb, t in d.get("limbs", {}).items():
        if "vertices" in t:
            verts[limb] = t["vertices"]
    phases = []
    for p in d["phase"]:
        dur = float(p["duration"])
        contacts = {}
        for limb, c in p.get("contacts", {}).items():
            contacts[limb] = Contact(
                tuple(float(v) for v in c["position"]),
                c.get("ratio"),
                c.get("vertices", verts[limb]),
                float(c.get("yaw", 0.0)),
            )
        phases.append(
            Phase(
                dur, float(p.get("min", dur - margin)), float(p.get("max", dur + margin)), p.get("com_height"), contacts
            )
        )
    return Plan(float(d["initial_com_height"]), float(d.get("step_height", 0.05)), phases, verts)


def load(path=DEFAULT_PLAN):
    with open(path, "rb") as f:
        return parse(f.read().decode())


def _polygons_toml():
    """The [limbs.*] tables of the bundled default plan (the sole and finger polygons)."""
    plan = load()
    lines = []
    for limb in LIMBS:
        v = ", ".join(f"[{x!r}, {y!r}]" for x, y in plan.vertices[limb])
        lines += [f"[limbs.{limb}]", f"vertices = [{v}]"]
    return lines


class PlanWriter:
    """Builds a plan TOML text phase by phase."""

    def __init__(self, com_height=0.8, step_height=0.05, margin=0.2):
        self.lines = [
            f"initial_com_height = {com_height!r}",
            f"step_height = {step_height!r}",
            f"default_margin = {margin!r}",
        ] + _polygons_toml()

    def phase(self, duration, contacts, com_height=None):
        """contacts: limb -> (position xyz, ratio)."""
        self.lines += ["", "[[phase]]", f"duration = {duration!r}"]
        if com_height is not None:
            self.lines.append(f"com_height = {com_height!r}")
        for limb in LIMBS:
            if limb in contacts:
                pos, ratio = contacts[limb]
                self.lines += [
                    f"[phase.contacts.{limb}]",
                    f"position = [{pos[0]!r}, {pos[1]!r}, {pos[2]!r}]",
                    f"ratio = {ratio!r}",
                ]

    def text(self):
        return "\n".join(self.lines) + "\n"


def biped_walk(steps=5, length=0.25, single=0.9, double=0.35, foot_y=0.1, stand=1.0, final=1.5):
    """A biped walk along +x (the paper's Fig. 8 setting): standing, ``steps`` steps of
    ``length`` (right foot first), a closing step, final standing. CoM height 0.8 m."""
    w = PlanWriter()
    pos = {"left_foot": (0.0, foot_y, 0.0), "right_foot": (0.0, -foot_y, 0.0)}
    w.phase(stand, {k: (v, 0.5) for k, v in pos.items()})
    swing = "right_foot"
    x = 0.0
    for k in range(steps + 1):
        support = "left_foot" if swing == "right_foot" else "right_foot"
        w.phase(single, {support: (pos[support], 1.0)})
        if k < steps:
            x += length
        y = foot_y if swing == "left_foot" else -foot_y
        pos[swing] = (x, y, 0.0)
        w.phase(double if k < steps else final, {k2: (v, 0.5) for k2, v in pos.items()})
        swing = support
    return w.text()


def replacement_walk(left, right, first=0.3, steps=((0.15, 0.0),) * 2, single=0.7, double=0.3, final=1.5, foot_y=0.1):
    """A new plan starting now from the stance ``left``/``right`` (xyz): double support for
    ``first`` s, then steps ``(dx, dy)`` of the midpoint (right foot first), a closing step
    and final standing."""
    w = PlanWriter()
    pos = {"left_foot": tuple(left), "right_foot": tuple(right)}
    w.phase(first, {k: (v, 0.5) for k, v in pos.items()})
    mid = [(left[0] + right[0]) / 2, (left[1] + right[1]) / 2]
    swing = "right_foot"
    moves = list(steps) + [None]
    for m in moves:
        support = "left_foot" if swing == "right_foot" else "right_foot"
        w.phase(single, {support: (pos[support], 1.0)})
        if m is not None:
            mid[0] += m[0]
            mid[1] += m[1]
            target_x = mid[0]
        else:
            target_x = pos[support][0]
        y = mid[1] + (foot_y if swing == "left_foot" else -foot_y)
        pos[swing] = (target_x, y, 0.0)
        w.phase(double if m is not None else final, {k2: (v, 0.5) for k2, v in pos.items()})
        swing = support
    return w.text()
