"""The issue's scenarios as data: plan, plant terrain, stop time, online events.

1. ``timing``: a biped walk on a flat floor that is 2 cm higher under the first right-foot
   landing (early contact) and 2 cm lower under the first left-foot landing (late
   contact) — the paper's Fig. 8 setting, with contacts from the plant, not a script.
2. ``uneven``: the bundled default plan (biped, waist lowered 0.2 m, quadruped trot, back
   to biped; §IV-B) on seeded random 1 cm blocks.
3. ``online``: scenario 1 with, during the walk, a change of the next landing position and
   of the next phase's duration through the ``modification.*`` inputs, and a new plan
   swapped in through the ``plan`` parameter.
4. ``sweep``: scenario 2 for 20 terrain seeds.
5. ``scurve``: an S-curve walked by velocity commands from the master on seeded random 1 cm
   blocks (issue 12): from standing, 0.2 m/s forward turning left, at ``t1`` turning right,
   at ``t2`` stop; the generator generates every step (turned feet: the plant turns the
   soles for the terrain contact).
"""

import math
from dataclasses import dataclass, field
from itertools import pairwise

from . import plan as _plan

STEP = 0.005
LANDING_SPEED = 0.2  # the generator's default landingSpeed [m/s]

# Scenario 1 terrain: +2 cm under the first right-foot landing (x = 0.25, y = -0.1),
# -2 cm under the first left-foot landing (x = 0.5, y = 0.1); regions cover the sole and
# no other contact.
EARLY_DZ = 0.02
LATE_DZ = -0.02
EARLY_REGION = (0.10, 0.40, -0.25, 0.0, EARLY_DZ)
LATE_REGION = (0.35, 0.65, 0.0, 0.25, LATE_DZ)


def steps_text(*regions):
    return "; ".join(" ".join(repr(v) for v in r) for r in regions)


@dataclass
class Scenario:
    name: str
    plan_text: str  # "" = the generator's bundled default plan
    plant_params: dict
    stop: float
    generator_params: dict = field(default_factory=dict)
    events: list = field(default_factory=list)
    notes: dict = field(default_factory=dict)

    def plan(self):
        return _plan.parse(self.plan_text) if self.plan_text else _plan.load()

    def gen_params(self):
        p = dict(self.generator_params)
        if self.plan_text:
            p["plan"] = self.plan_text
        return p


def timing():
    text = _plan.biped_walk(steps=5)
    plan = _plan.parse(text)
    return Scenario(
        "timing",
        text,
        {"terrain": 1, "steps": steps_text(EARLY_REGION, LATE_REGION)},
        stop=round(plan.starts()[-1] + 0.5, 3),
        notes={
            # the single support phases that end with those landings (phases 1 and 3)
            "early_phase": 1,
            "late_phase": 3,
            "expected_shift": abs(EARLY_DZ) / LANDING_SPEED,
        },
    )


def uneven(seed=1):
    plan = _plan.load()
    return Scenario(
        "uneven", "", {"terrain": 2, "seed": int(seed)}, stop=round(plan.starts()[-1] + 1.15, 3), notes={"seed": seed}
    )


class OnlineChanges:
    """Events for scenario 3 (called by the masters before each step)."""

    def __init__(self, offset=(0.05, -0.03, 0.0), duration_change=0.15, t_modify=3.6, t_swap=5.9):
        self.offset = offset
        self.duration_change = duration_change
        self.t_modify = t_modify
        self.t_swap = t_swap
        self.log = []
        self.new_plan_text = None
        self.stance = None

    def __call__(self, master, k, t):
        g = master.generator
        if abs(t - self.t_modify) < 0.5 * STEP:
            for a, v in zip("xyz", self.offset, strict=True):
                g.set(f"modification.nextLandingOffset.{a}", v)
            g.set("modification.nextDurationChange", self.duration_change)
            self.log.append(("modify", t, g.get("phase")))
        if abs(t - self.t_swap) < 0.5 * STEP:
            left = tuple(g.get(f"leftFoot.position.{a}") for a in "xyz")
            right = tuple(g.get(f"rightFoot.position.{a}") for a in "xyz")
            self.stance = (left, right)
            self.new_plan_text = _plan.replacement_walk(left, right)
            self.log.append(("swap", t, g.get("phase")))
            g.set("plan", self.new_plan_text)


def online():
    base = timing()
    ev = OnlineChanges()
    s = Scenario("online", base.plan_text, dict(base.plant_params), stop=11.0, events=[ev], notes=dict(base.notes))
    s.notes["changes"] = ev
    return s


SWEEP_SEEDS = tuple(range(1, 21))


class CommandScript:
    """Velocity commands set by the master before given steps (scenario 5): ``changes`` is a
    list of (time, mode, vx, vy, yaw rate); the first is in force from the start (also set
    as generator inputs before initialization, :meth:`initial`)."""

    def __init__(self, changes):
        self.changes = list(changes)
        self.log = []

    def initial(self):
        _, mode, vx, vy, w = self.changes[0]
        return {"command.mode": mode, "command.velocity.x": vx, "command.velocity.y": vy, "command.yawRate": w}

    def __call__(self, master, k, t):
        for tc, mode, vx, vy, w in self.changes[1:]:
            if abs(t - tc) < 0.5 * STEP:
                g = master.generator
                g.set("command.mode", mode)
                g.set("command.velocity.x", vx)
                g.set("command.velocity.y", vy)
                g.set("command.yawRate", w)
                self.log.append((t, mode, vx, vy, w))

    def base_pose(self, t_end, start=(0.0, 0.0, 0.0)):
        """The commanded base pose (x, y, yaw) at ``t_end``: the commands integrated exactly
        along circular arcs while walking (mode 1) from the cycle each one arrives; frozen
        when stopped (what the generator's stop closes the feet about)."""
        x, y, psi = start
        spans = self.changes + [(t_end, None, 0.0, 0.0, 0.0)]
        for (t0, mode, vx, vy, w), (t1, *_) in pairwise(spans):
            if mode != 1 or t1 <= t0:
                continue
            tau = t1 - t0
            a = w * tau
            if abs(a) < 1e-12:
                dx, dy = vx * tau, vy * tau
            else:
                s_, c_ = math.sin(a) / w, (1.0 - math.cos(a)) / w
                dx, dy = s_ * vx - c_ * vy, c_ * vx + s_ * vy
            x += math.cos(psi) * dx - math.sin(psi) * dy
            y += math.sin(psi) * dx + math.cos(psi) * dy
            psi += a
        return x, y, psi


S_SPEED = 0.2  # [m/s]
S_YAW_RATE = 0.25  # [rad/s]
S_TIMES = (9.0, 17.0)  # command changes [s]: turn right, stop


def scurve(seed=1, t1=S_TIMES[0], t2=S_TIMES[1], settle=5.0):
    script = CommandScript(
        [
            (0.0, 1, S_SPEED, 0.0, S_YAW_RATE),
            (t1, 1, S_SPEED, 0.0, -S_YAW_RATE),
            (t2, 2, 0.0, 0.0, 0.0),
        ]
    )
    s = Scenario(
        "scurve",
        "",
        {"terrain": 2, "seed": int(seed)},
        stop=round(t2 + settle, 3),
        generator_params=script.initial(),
        events=[script],
        notes={"seed": seed, "script": script, "t1": t1, "t2": t2},
    )
    return s
