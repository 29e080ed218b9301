"""Issue 13's experiments as data (plan, terrain, generator parameters) and the numbers
measured from a run (one flat row per run, the row the sweeps store).

1. ``flat``: the bundled default plan (biped, waist drop, trot, biped) on a flat floor,
   timing adjustment on.
2. ``timing``: the project's scenario-1 walk (``mcc_cosim.scenarios.timing``: biped, 5
   steps) on the scenario-1 terrain, +2 cm under the first right landing (early contact)
   and -2 cm under the first left landing (late contact), contact sensing on and off; and
   ``single_step``: one region of dz in +-1..3 cm under the second right landing.
   The regions differ from the kinematic plant's (which samples the terrain at 5 points of
   the sole's reference): the raised one starts at x = 0.15 instead of 0.10 (the initial
   right foot's toe is at x = 0.12, and a swing toe must clear the block's side), the
   lowered one ends at x = 0.85 instead of 0.65 (the foot lifting off out of the hole
   would hit its wall); both still cover only the one landing each.
3. ``blocks``: the default plan on seeded random blocks (the kinematic plant's generator:
   0.2 m cells, fill 0.3, from x = 0.15 m) of height 1, 2 or 3 cm, sensing on and off.
4. ``push``: the scenario-1 walk on a flat floor with a lateral push (along +y or -y) of
   0.1 s in the middle of the first left-foot single support; the impulse is the
   parameter.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from mcc_cosim import analysis, evaluate
from mcc_cosim import plan as _plan
from mcc_cosim import scenarios as kin

STEP = 0.005
TAIL = 1.15  # [s] simulated after the plan's nominal end (as the kinematic scenario 2)

EARLY_REGION = (0.15, 0.45, -0.25, 0.0, 0.02)
LATE_REGION = (0.35, 0.85, 0.0, 0.25, -0.02)
# under the second right-foot landing of the scenario-1 walk (x = 0.75, y = -0.1)
SINGLE_STEP_X = (0.55, 1.05)
SINGLE_STEP_Y = (-0.25, 0.0)
SINGLE_STEP_PHASE = 5  # the single support that ends with that landing
SINGLE_STEP_HEIGHTS = (-0.03, -0.02, -0.01, 0.01, 0.02, 0.03)
BLOCK_HEIGHTS = (0.01, 0.02, 0.03)
# push: the first left-foot single support of the scenario-1 walk is phase 3
# (2.25 .. 3.15 s nominal); a 0.1 s push centred in it
PUSH_PHASE = 3
PUSH_DURATION = 0.1
SUCCESS_GOAL = 0.10  # [m] success: no fall and the final CoM within 10 cm of the goal


_DEFAULT_PLAN_TEXT = None


def use_default_plan_of(generator_fmu):
    """Take the bundled default plan from the generator FMU's resources (a sweep worker
    has the FMU, not this checkout)."""
    import zipfile

    global _DEFAULT_PLAN_TEXT
    with zipfile.ZipFile(generator_fmu) as z:
        _DEFAULT_PLAN_TEXT = text = z.read("resources/default_plan.toml").decode()
    # mcc_cosim.plan's writers take the contact polygons from the default plan file
    original = getattr(_plan.load, "original", _plan.load)

    def load(path=None):
        return _plan.parse(text) if path is None else original(path)

    load.original = original
    _plan.load = load


def default_plan():
    return _plan.parse(_DEFAULT_PLAN_TEXT) if _DEFAULT_PLAN_TEXT is not None else _plan.load()


def steps_text(*regions):
    return "; ".join(" ".join(repr(float(v)) for v in r) for r in regions)


@dataclass
class Scenario:
    name: str
    plan_text: str  # "" = the bundled default plan
    plant_params: dict
    stop: float
    sensing: bool = True
    generator_params: dict = field(default_factory=dict)
    notes: dict = field(default_factory=dict)

    def plan(self):
        return _plan.parse(self.plan_text) if self.plan_text else default_plan()

    def gen_params(self):
        p = dict(self.generator_params)
        p["contactSensing"] = bool(self.sensing)
        if self.plan_text:
            p["plan"] = self.plan_text
        return p


def _stop(plan):
    return round(plan.starts()[-1] + TAIL, 3)


def flat(sensing=True):
    plan = default_plan()
    return Scenario("flat", "", {"terrain": 0}, _stop(plan), sensing)


def timing(sensing=True):
    text = kin.timing().plan_text
    return Scenario(
        "timing",
        text,
        {"terrain": 1, "steps": steps_text(EARLY_REGION, LATE_REGION)},
        _stop(_plan.parse(text)),
        sensing,
        notes={"early_phase": 1, "late_phase": 3},
    )


def single_step(dz, sensing=True):
    text = kin.timing().plan_text
    region = (*SINGLE_STEP_X, *SINGLE_STEP_Y, float(dz))
    return Scenario(
        "single_step",
        text,
        {"terrain": 1, "steps": steps_text(region)},
        _stop(_plan.parse(text)),
        sensing,
        notes={"dz": float(dz), ("early_phase" if dz > 0 else "late_phase"): SINGLE_STEP_PHASE},
    )


def blocks(height, seed, sensing=True):
    plan = default_plan()
    return Scenario(
        "blocks",
        "",
        {"terrain": 2, "seed": int(seed), "blockHeight": float(height)},
        _stop(plan),
        sensing,
        notes={"height": float(height), "seed": int(seed)},
    )


def push(impulse, sensing=True, direction=1.0):
    """Lateral push of ``impulse`` N.s along +y (direction +1) or -y, 0.1 s long, centred in
    the first left-foot single support of the scenario-1 walk on a flat floor."""
    text = kin.timing().plan_text
    plan = _plan.parse(text)
    starts = plan.starts()
    mid = 0.5 * (starts[PUSH_PHASE] + starts[PUSH_PHASE + 1])
    force = direction * float(impulse) / PUSH_DURATION
    return Scenario(
        "push",
        text,
        {
            "terrain": 0,
            "pushForceY": force,
            "pushStart": round(mid - 0.5 * PUSH_DURATION, 3),
            "pushDuration": PUSH_DURATION,
        },
        _stop(plan),
        sensing,
        notes={"impulse": float(impulse), "direction": direction},
    )


def make(task):
    """Scenario of a sweep task (a dict with ``experiment`` and its parameters; ``positions``
    False: the generator's ``measuredPositionsConnected`` off)."""
    sc = _make(task)
    if task.get("positions") is False:
        sc.generator_params["measuredPositionsConnected"] = False
    return sc


def _make(task):
    kind = task["experiment"]
    sensing = bool(task.get("sensing", True))
    if kind == "flat":
        return flat(sensing)
    if kind == "timing":
        return timing(sensing)
    if kind == "single_step":
        return single_step(task["dz"], sensing)
    if kind == "blocks":
        return blocks(task["height"], task["seed"], sensing)
    if kind == "push":
        return push(task["impulse"], sensing, task.get("direction", 1.0))
    raise ValueError(f"unknown experiment {kind!r}")


# ---------------------------------------------------------------------------------------
# numbers of a run

G = analysis.G_LIMBS  # leftFoot, rightFoot, leftHand, rightHand
FEET = G[:2]


def _plan_limb(g):
    return {v: k for k, v in _plan.FMI.items()}[g]


def cop_margins(res, plan, min_force=50.0):
    """Per row, the smallest signed distance [m] of a loaded foot's measured CoP inside its
    sole (negative: outside; NaN: no foot loaded with more than ``min_force``)."""
    out = np.full(len(res), np.nan)
    for g in FEET:
        verts = np.array(plan.vertices[_plan_limb(g)])
        x0, x1 = verts[:, 0].min(), verts[:, 0].max()
        y0, y1 = verts[:, 1].min(), verts[:, 1].max()
        fz = res.plant(f"{g}.force.z")
        m = fz > min_force
        with np.errstate(invalid="ignore", divide="ignore"):
            cx = -res.plant(f"{g}.moment.y") / fz
            cy = res.plant(f"{g}.moment.x") / fz
        margin = np.minimum.reduce([cx - x0, x1 - cx, cy - y0, y1 - cy])
        margin = np.where(m, margin, np.nan)
        out = np.fmin(out, margin)
    return out


def measured_zmp_outside(res, plan, k_from=1, min_force=20.0):
    """Largest distance [m] of the ZMP of the measured wrenches (on the plane of the lowest
    loaded limb) outside the convex hull of the loaded limbs' polygons at their measured
    positions, and the row where it happens."""
    worst, at = 0.0, 0
    pos = {g: np.stack([res.plant(f"{g}.position.{a}") for a in "xyz"], 1) for g in G}
    f = {g: np.stack([res.plant(f"{g}.force.{a}") for a in "xyz"], 1) for g in G}
    mo = {g: np.stack([res.plant(f"{g}.moment.{a}") for a in "xyz"], 1) for g in G}
    for k in range(k_from, len(res)):
        loaded = [g for g in G if f[g][k, 2] > min_force]
        if not loaded:
            continue
        zp = min(pos[g][k, 2] for g in loaded)
        fz = mx = my = 0.0
        pts = []
        for g in loaded:
            p, fk, mk = pos[g][k], f[g][k], mo[g][k]
            fz += fk[2]
            mx += p[0] * fk[2] - (p[2] - zp) * fk[0] - mk[1]
            my += p[1] * fk[2] - (p[2] - zp) * fk[1] + mk[0]
            pts += analysis.polygon_world(p[:2], plan.vertices[_plan_limb(g)])
        d = analysis.outside_distance((mx / fz, my / fz), analysis.convex_hull(pts))
        if d > worst:
            worst, at = d, k
    return worst, float(res.time[at])


def landed_heights(res, plan):
    """Per landing: (phase, limb, generator's landed contact height - the terrain height
    under the measured limb at that time, measured limb height)."""
    out = []
    for x in analysis.landings(res, plan):
        k = int(np.searchsorted(res.time, x.time))
        k2 = min(k + 4, len(res) - 1)  # the landed reference holds through the stance
        g = _plan.FMI[x.limb]
        out.append((x.phase, x.limb, float(res.gen(f"{g}.position.z")[k2]), float(res.plant(f"{g}.position.z")[k2])))
    return out


def com_height_errors(res, plan, ground=0.0):
    """Generator and plant CoM height minus the plan's waypoint (+ ``ground``) at the end of
    every phase that has one, and at the end of the run (the last waypoint)."""
    spans = analysis.phase_spans(res)
    ends = {s.phase: s.end for s in spans}
    out = []
    height = plan.initial_com_height
    for j, p in enumerate(plan.phases):
        if p.com_height is not None:
            height = p.com_height
            if j in ends and j + 1 < len(plan.phases):
                k = int(np.searchsorted(res.time, ends[j]))
                out.append(
                    (j, float(res.gen("com.z")[k]) - height - ground, float(res.plant("com.z")[k]) - height - ground)
                )
    out.append(
        (
            len(plan.phases),
            float(res.gen("com.z")[-1]) - height - ground,
            float(res.plant("com.z")[-1]) - height - ground,
        )
    )
    return out


def first_touch(res, g, t_start, t_end=math.inf):
    """Time of the first touch of limb ``g`` in [t_start, t_end] after it was seen off the
    ground there (a limb lifting off at the start of a swing is not landing), or None."""
    t = res.time
    touch = res.plant(f"{g}.touching") > 0.5
    m = (t >= t_start) & (t <= t_end)
    idx = np.nonzero(m)[0]
    if not len(idx):
        return None
    off = idx[~touch[idx]]
    if not len(off):
        return None
    after = idx[(idx > off[0]) & touch[idx]]
    return float(t[after[0]]) if len(after) else None


def contacts_made(res, plan, after=0.1):
    """Landings of the plan the run reached in which the landing limb touched the terrain
    (from its swing phase's start until ``after`` s past the phase's end)."""
    made = 0
    for s in analysis.phase_spans(res):
        for j, limb in plan.landings():
            if j == s.phase and s.phase + 1 < len(plan.phases) and s.end < res.time[-1]:
                made += first_touch(res, _plan.FMI[limb], s.start, s.end + after) is not None
    return made


def landing_peaks(res, plan, window=0.1):
    """Peak normal force [N] of each landing limb from its first touch in the landing phase
    until ``window`` s later (the impact, before much weight moves onto it)."""
    t = res.time
    peaks = []
    for s in analysis.phase_spans(res):
        if s.phase + 1 >= len(plan.phases):
            continue
        for j, limb in plan.landings():
            if j != s.phase:
                continue
            g = _plan.FMI[limb]
            t0 = first_touch(res, g, s.start, s.end + 0.5)
            if t0 is None:
                continue
            w = (t >= t0) & (t <= t0 + window)
            peaks.append(float(res.plant(f"{g}.force.z")[w].max()))
    return peaks


def early_force(res, plan, phase):
    """For the landing that ends ``phase``: the largest normal force [N] of the landing
    limb between its first touch and the planned end of the phase (its start in this run
    plus the nominal duration), the impulse of that force [N.s] over the same interval and
    how long before the planned end it touched [s]."""
    t = res.time
    span = [s for s in analysis.phase_spans(res) if s.phase == phase]
    if not span:
        return math.nan, math.nan, math.nan
    start = span[0].start
    planned_end = start + plan.phases[phase].duration
    limbs = [lb for j, lb in plan.landings() if j == phase]
    worst, lead, impulse = 0.0, math.nan, 0.0
    for limb in limbs:
        g = _plan.FMI[limb]
        t0 = first_touch(res, g, start, planned_end + 0.5)
        if t0 is None:
            continue
        lead = planned_end - t0
        w = (t >= t0) & (t <= planned_end)
        if w.any():
            fz = res.plant(f"{g}.force.z")[w]
            worst = max(worst, float(fz.max()))
            impulse += float(np.sum(np.maximum(fz, 0.0))) * STEP
    return worst, impulse, lead


def metrics(sc, res):
    """The flat row of numbers of one run (see the module docstring and README)."""
    plan = sc.plan()
    meta = res.meta
    t = res.time
    com = np.stack([res.plant(f"com.{a}") for a in "xyz"], 1)
    ref = np.stack([res.gen(f"com.{a}") for a in "xyz"], 1)
    err_xy = np.hypot(com[:, 0] - ref[:, 0], com[:, 1] - ref[:, 1])
    err = np.linalg.norm(com - ref, axis=1)
    fallen = bool(res.plant("fallen")[-1] > 0.5)
    # before a fall (the numbers after it describe the fall, not the walk)
    upto = t <= (meta["fell_at"] if meta.get("fell_at") else t[-1])
    shifts = analysis.timing_shifts(res, plan)
    margins = cop_margins(res, plan)
    peaks = landing_peaks(res, plan)
    try:
        goal = evaluate.goal_error(plan, res)
    except (IndexError, ValueError):
        goal = math.nan
    finished = int(res.gen("phase")[-1]) == len(plan.phases) - 1 and meta["simulated"] >= sc.stop - 1e-9
    row = {
        "scenario": sc.name,
        "sensing": bool(sc.sensing),
        "error": meta.get("error") or "",
        "fallen": fallen,
        "fell_at": float(meta["fell_at"]) if meta.get("fell_at") else math.nan,
        "simulated": float(meta["simulated"]),
        "finished": bool(finished),
        "goal_error": float(goal),
        "tilt_max_deg": float(np.degrees(res.plant("torso.tilt")[upto].max())),
        "com_err_xy_max": float(err_xy[upto].max()),
        "com_err_max": float(err[upto].max()),
        "com_err_xy_rms": float(np.sqrt(np.mean(err_xy[upto] ** 2))),
        "contacts_planned": len(plan.landings()),
        "contacts_made": contacts_made(res, plan),
        "missed": int(res.gen("missedContacts")[-1]),
        "timing_shift_total": float(res.gen("timingShift")[-1]),
        "max_abs_shift": float(max((abs(s) for _, _, s in shifts), default=0.0)),
        "landing_peak_median": float(np.median(peaks)) if peaks else math.nan,
        "landing_peak_max": float(max(peaks)) if peaks else math.nan,
        "cop_margin_min": float(np.nanmin(margins[upto])) if np.isfinite(margins[upto]).any() else math.nan,
        "slips": int(res.plant("slips")[-1]),
        "qp_failures": int(np.sum(res.gen("qpStatus") >= 2)),
        "wall": float(meta["wall_total"]),
        "cpu": float(meta.get("cpu_loop", math.nan)),
        "rtf_cpu": float(meta["simulated"] / meta["cpu_loop"]) if meta.get("cpu_loop") else math.nan,
        "measured_positions": bool(meta.get("measured_positions")),
    }
    row["success"] = bool(not fallen and not row["error"] and finished and goal < SUCCESS_GOAL)
    for key in ("early_phase", "late_phase"):
        if key in sc.notes:
            j = sc.notes[key]
            row[f"{key.split('_')[0]}_shift"] = float({p: s for p, _, s in shifts}.get(j, math.nan))
            if key == "early_phase":
                f, impulse, lead = early_force(res, plan, j)
                row["early_force_before_plan"] = f
                row["early_impulse_before_plan"] = impulse
                row["early_touch_lead"] = lead
    return row
