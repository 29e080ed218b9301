"""Numbers and checks computed from a co-simulation result and its plan: phase timing and
shifts, landings, the ZMP of the measured contact wrenches against the support polygon,
friction pyramids, continuity."""

import math
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from .plan import FMI, LIMBS

G_LIMBS = [FMI[limb] for limb in LIMBS]
FMI_NAMES = FMI


def convex_hull(points):
    """Convex hull (counter-clockwise, no repeated end point) of 2-D points."""
    pts = sorted(set(map(tuple, points)))
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def outside_distance(point, hull):
    """Distance from ``point`` to the convex polygon ``hull`` (0 inside or on it)."""
    x, y = point
    n = len(hull)
    if n == 0:
        return math.inf
    if n == 1:
        return math.hypot(x - hull[0][0], y - hull[0][1])
    inside = True
    best = math.inf
    for k in range(n):
        (x0, y0), (x1, y1) = hull[k], hull[(k + 1) % n]
        ex, ey = x1 - x0, y1 - y0
        if n > 2 and ex * (y - y0) - ey * (x - x0) < 0:
            inside = False
        L2 = ex * ex + ey * ey
        t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((x - x0) * ex + (y - y0) * ey) / L2))
        best = min(best, math.hypot(x - (x0 + t * ex), y - (y0 + t * ey)))
    return 0.0 if (inside and n > 2) else best


def polygon_world(center, vertices, q=None):
    """Contact polygon of a limb at ``center``, turned by the unit quaternion ``q`` = (w, x,
    y, z) of the limb's orientation (the generator's ``<limb>.orientation.*``; ``None``: the
    limb frame has the world axes) and projected on the ground."""
    if q is None:
        return [(center[0] + vx, center[1] + vy) for vx, vy in vertices]
    w, qx, qy, qz = q
    r00, r01 = 1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy - w * qz)
    r10, r11 = 2.0 * (qx * qy + w * qz), 1.0 - 2.0 * (qx * qx + qz * qz)
    return [(center[0] + r00 * vx + r01 * vy, center[1] + r10 * vx + r11 * vy) for vx, vy in vertices]


def orientation(res, g, k):
    """The generator's orientation quaternion of limb ``g`` at row ``k``, or ``None`` when
    the result has no orientation outputs (an older generator)."""
    if f"generator.{g}.orientation.w" not in res.columns:
        return None
    return tuple(float(res.gen(f"{g}.orientation.{c}")[k]) for c in "wxyz")


def heading(q):
    """The heading of an orientation quaternion (w, x, y, z): its x axis in the ground plane [rad]."""
    w, x, y, z = q
    return math.atan2(2.0 * (x * y + w * z), 1.0 - 2.0 * (y * y + z * z))


@dataclass
class PhaseSpan:
    phase: int
    start: float  # when the phase began (the generator's phaseStart: a landing is taken at
    #               the first sample of its contact)
    end: float
    switch: float = None  # the first sample whose phase output is this phase

    @property
    def duration(self):
        return self.end - self.start


def phase_spans(res, t_from=None, t_to=None):
    """Spans of the generator's ``phase`` output: each phase from when it began (the
    generator's ``phaseStart`` output, which the contact-timing adjustment may put before
    the cycle in which the phase output changed) to when the next began; ``switch`` is the
    first sample showing the phase. A plan swap shows as a drop of the phase index."""
    t = res.time
    ph = res.gen("phase").astype(int)
    starts = res.gen("phaseStart") if "generator.phaseStart" in res.columns else t
    m = np.ones(len(t), bool)
    if t_from is not None:
        m &= t >= t_from
    if t_to is not None:
        m &= t < t_to
    idx = np.nonzero(m)[0]
    runs = []
    first = idx[0]
    for k in idx[1:]:
        if ph[k] != ph[first]:
            runs.append((first, k))
            first = k
    runs.append((first, None))
    spans = []
    for n, (a, b) in enumerate(runs):
        start = float(starts[a]) if n > 0 else float(t[a])
        end = float(starts[b]) if b is not None else float(t[idx[-1]])
        spans.append(PhaseSpan(int(ph[a]), start, end, float(t[a])))
    return spans


def timing_shifts(res, plan, t_from=None, t_to=None):
    """Actual minus nominal duration of every completed phase that ends with a landing:
    list of (phase, limbs, shift [s])."""
    spans = phase_spans(res, t_from, t_to)
    landing = {}
    for j, limb in plan.landings():
        landing.setdefault(j, []).append(limb)
    out = []
    for s, nxt in pairwise(spans):
        if nxt.phase == s.phase + 1 and s.phase in landing:
            out.append((s.phase, landing[s.phase], s.duration - plan.phases[s.phase].duration))
    return out


@dataclass
class Landing:
    phase: int
    limb: str
    time: float  # when the phase after the landing began
    detected: bool  # the generator's contactDetected was on when the phase ended
    touching: bool  # the plant's limb touched the terrain then
    position: tuple  # the plant's actual limb position then
    planned: tuple  # the plan's contact position


def landings(res, plan, t_from=None, t_to=None):
    """Every landing of the plan that the run reached (in [t_from, t_to), the span of that
    plan when plans were swapped), with what the plant and the generator saw at the phase
    change."""
    spans = phase_spans(res, t_from, t_to)
    t = res.time
    out = []
    want = {}
    for j, limb in plan.landings():
        want.setdefault(j, []).append(limb)
    for s, nxt in pairwise(spans):
        if nxt.phase != s.phase + 1 or s.phase not in want:
            continue
        k = int(np.searchsorted(t, nxt.switch))
        for limb in want[s.phase]:
            g = FMI[limb]
            # row k: the cycle in which the generator switched phase (its contact flag) and
            # the plant's state at that instant
            out.append(
                Landing(
                    s.phase,
                    limb,
                    nxt.start,
                    bool(res.gen(f"{g}.contactDetected")[k] > 0.5),
                    bool(res.plant(f"{g}.touching")[k] > 0.5),
                    tuple(res.plant(f"{g}.position.{a}")[k] for a in "xyz"),
                    plan.phases[s.phase + 1].contacts[limb].position,
                )
            )
    return out


def wrench_zmp(res, k, limbs=None):
    """ZMP of the plant's measured contact wrenches at row k on the plane z = generator
    zmp.z; (x, y, total normal force). Moments are about the limb reference positions."""
    zp = res.gen("zmp.z")[k]
    fz_sum = mx = my = 0.0
    for g in limbs or G_LIMBS:
        fx, fy, fz = (res.plant(f"{g}.force.{a}")[k] for a in "xyz")
        nx, ny = res.plant(f"{g}.moment.x")[k], res.plant(f"{g}.moment.y")[k]
        px, py, pz = (res.gen(f"{g}.position.{a}")[k] for a in "xyz")
        fz_sum += fz
        mx += px * fz - (pz - zp) * fx - ny
        my += py * fz - (pz - zp) * fy + nx
    if fz_sum <= 0.0:
        return (math.nan, math.nan, fz_sum)
    return (mx / fz_sum, my / fz_sum, fz_sum)


@dataclass
class ZmpCheck:
    max_outside: float  # largest distance of the wrench ZMP outside the support polygon [m]
    worst_time: float
    max_cop_outside: float  # largest distance of a limb's CoP outside its own polygon [m]
    max_generated_outside: float  # the generator's zmp output outside the polygon [m]
    max_feasible_vs_generated: float  # |wrench ZMP - generated ZMP| [m]
    max_generated_vs_planned: float  # |zmp - plannedZmp| [m]
    cycles: int
    airborne: int  # rows with no normal force at all


def zmp_check(res, plan_vertices, k_from=1):
    """Check the ZMP of the measured wrenches every row (from ``k_from``: row 0 is the
    initial exchange) against the convex hull of the contact polygons of the limbs that
    carry a normal force, at the generator's limb positions."""
    n = len(res)
    worst = (0.0, 0.0)
    cop_worst = gen_worst = fvg = gvp = 0.0
    airborne = 0
    for k in range(k_from, n):
        pts = []
        loaded = []
        for limb, g in zip(LIMBS, G_LIMBS, strict=True):
            fz = res.plant(f"{g}.force.z")[k]
            if fz > 0.0:
                c = (res.gen(f"{g}.position.x")[k], res.gen(f"{g}.position.y")[k])
                poly = polygon_world(c, plan_vertices[limb], orientation(res, g, k))
                pts += poly
                loaded.append(g)
                cop = (c[0] - res.plant(f"{g}.moment.y")[k] / fz, c[1] + res.plant(f"{g}.moment.x")[k] / fz)
                cop_worst = max(cop_worst, outside_distance(cop, convex_hull(poly)))
        if not loaded:
            airborne += 1
            continue
        hull = convex_hull(pts)
        zx, zy, _ = wrench_zmp(res, k, loaded)
        d = outside_distance((zx, zy), hull)
        if d > worst[0]:
            worst = (d, float(res.time[k]))
        gz = (res.gen("zmp.x")[k], res.gen("zmp.y")[k])
        gen_worst = max(gen_worst, outside_distance(gz, hull))
        fvg = max(fvg, math.hypot(zx - gz[0], zy - gz[1]))
        gvp = max(gvp, math.hypot(gz[0] - res.gen("plannedZmp.x")[k], gz[1] - res.gen("plannedZmp.y")[k]))
    return ZmpCheck(worst[0], worst[1], cop_worst, gen_worst, fvg, gvp, n - k_from, airborne)


@dataclass
class CommandLanding:
    """A landing of a walk by velocity command (the steps are the generator's, not a plan's)."""

    limb: str  # plan name
    time: float  # the cycle in which the generator took the contact (inContact turned on)
    detected: bool  # the generator's contactDetected then
    touching: bool  # the plant's limb touched the terrain then
    position: tuple  # the plant's actual limb position then
    reference: tuple  # the generator's contact position (after the landing correction)
    yaw: float  # heading of the generator's orientation of the limb then [rad]


def command_landings(res):
    """Every landing of a run: a limb whose ``inContact`` turns on, with what the plant and
    the generator saw in that row."""
    out = []
    t = res.time
    for limb, g in zip(LIMBS, G_LIMBS, strict=True):
        on = res.gen(f"{g}.inContact") > 0.5
        for k in np.nonzero(on[1:] & ~on[:-1])[0] + 1:
            q = orientation(res, g, k)
            out.append(
                CommandLanding(
                    limb,
                    float(t[k]),
                    bool(res.gen(f"{g}.contactDetected")[k] > 0.5),
                    bool(res.plant(f"{g}.touching")[k] > 0.5),
                    tuple(float(res.plant(f"{g}.position.{a}")[k]) for a in "xyz"),
                    tuple(float(res.gen(f"{g}.position.{a}")[k]) for a in "xyz"),
                    heading(q) if q is not None else 0.0,
                )
            )
    return sorted(out, key=lambda x: x.time)


def single_supports(res, t_from=None, t_to=None):
    """Durations [s] of the completed phases in which exactly one foot stands (the biped
    swing phases), from the generator's phase spans."""
    out = []
    spans = phase_spans(res, t_from, t_to)
    for s, nxt in pairwise(spans):
        k = int(np.searchsorted(res.time, s.switch))
        feet = sum(res.gen(f"{g}.inContact")[k] > 0.5 for g in G_LIMBS[:2])
        if feet == 1 and nxt.phase == s.phase + 1:
            out.append(s.duration)
    return out


def friction_excess(res, mu, k_from=1):
    """Largest max(|f_x|, |f_y|) - mu f_z over limbs with f_z > 0 (<= 0: inside the
    pyramids), and the number of loaded limb-samples."""
    worst = -math.inf
    count = 0
    for g in G_LIMBS:
        fz = res.plant(f"{g}.force.z")[k_from:]
        fx = np.abs(res.plant(f"{g}.force.x")[k_from:])
        fy = np.abs(res.plant(f"{g}.force.y")[k_from:])
        m = fz > 0
        count += int(m.sum())
        if m.any():
            worst = max(worst, float(np.max(np.maximum(fx[m], fy[m]) - mu * fz[m])))
    return worst, count


def max_step_change(res, names, k_from=1):
    """Largest |x(k+1) - x(k)| over the named columns (continuity)."""
    return max(float(np.max(np.abs(np.diff(res[n][k_from:])))) for n in names)


def nan_columns(res):
    return [n for n in res.names() if not np.all(np.isfinite(res[n]))]
