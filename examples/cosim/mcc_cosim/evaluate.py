"""One summary of a run against the scenario-2 criteria (used by the sweep and the main
job): contacts, timing shifts, goal, NaN, ZMP feasibility, friction."""

import math

import numpy as np

from . import analysis

MARGIN = 0.2  # the generator's timingMargin [s]
GOAL_TOLERANCE = 0.05  # [m]
ZMP_TOLERANCE = 1e-6  # [m]


def goal_error(plan, res):
    """Distance of the plant's final CoM from the goal: the midpoint of the final contacts
    (ratio-weighted) at the last CoM height waypoint above the feet's terrain height."""
    last = plan.phases[-1]
    w = []
    pts = []
    for c in last.contacts.values():
        r = c.ratio if isinstance(c.ratio, (int, float)) else c.ratio[2]
        w.append(float(r))
        pts.append(c.position)
    w = np.array(w) / sum(w)
    xy = np.sum([wi * np.array(p[:2]) for wi, p in zip(w, pts, strict=True)], axis=0)
    ground = sum(
        wi * res.plant(f"{analysis.FMI_NAMES[limb]}.position.z")[-1] for wi, limb in zip(w, last.contacts, strict=True)
    )
    heights = [p.com_height for p in plan.phases if p.com_height is not None]
    z = (heights[-1] if heights else plan.initial_com_height) + ground
    com = np.array([res.plant(f"com.{a}")[-1] for a in "xyz"])
    return float(np.linalg.norm(com - np.array([xy[0], xy[1], z])))


def _every_cycle(res, vertices, mu, lands):
    """The entries both summaries have: the checks of every cycle (NaN, the ZMP and CoPs of
    the measured wrenches in their polygons, friction, slips, QP failures) and the landing
    heights; ``cycles_ok``: those checks all passed. Returns (entries, ZMP check)."""
    z = analysis.zmp_check(res, vertices)
    friction, _ = analysis.friction_excess(res, mu)
    nan = analysis.nan_columns(res)
    qp_failures = int(np.sum(res.gen("qpStatus") >= 2))
    entries = {
        "nan_columns": nan,
        "zmp_max_outside": z.max_outside,
        "cop_max_outside": z.max_cop_outside,
        "generated_zmp_max_outside": z.max_generated_outside,
        "friction_excess": friction,
        "slips": int(res.plant("slips")[-1]),
        "qp_failures": qp_failures,
        "landing_heights": [x.position[2] for x in lands],
        "cycles_ok": (
            not nan
            and z.max_outside <= ZMP_TOLERANCE
            and z.max_cop_outside <= ZMP_TOLERANCE
            and friction <= 1e-9
            and qp_failures == 0
        ),
    }
    return entries, z


def summarize(plan, res, mu=0.7):
    lands = analysis.landings(res, plan)
    planned = plan.landings()
    made = sum(1 for x in lands if x.touching and x.detected)
    shifts = analysis.timing_shifts(res, plan)
    cycles, z = _every_cycle(res, plan.vertices, mu, lands)
    s = {
        "contacts_planned": len(planned),
        "contacts_made": made,
        "missed": int(res.gen("missedContacts")[-1]),
        "final_phase_reached": int(res.gen("phase")[-1]) == len(plan.phases) - 1,
        "shifts": [sh for _, _, sh in shifts],
        "max_abs_shift": max((abs(sh) for _, _, sh in shifts), default=0.0),
        "total_shift": float(res.gen("timingShift")[-1]),
        "goal_error": goal_error(plan, res),
        **cycles,
        "feasible_vs_generated_zmp": z.max_feasible_vs_generated,
        "generated_vs_planned_zmp": z.max_generated_vs_planned,
    }
    s["success"] = (
        s["contacts_made"] == s["contacts_planned"]
        and s["missed"] == 0
        and s["final_phase_reached"]
        and s["max_abs_shift"] <= MARGIN + 1e-9
        and s["goal_error"] < GOAL_TOLERANCE
        and s["cycles_ok"]
        and math.isfinite(s["goal_error"])
    )
    return s


def summarize_command(sc, res, plan_vertices, mu=0.7):
    """Scenario 5 (steps generated from velocity commands): the scenario-2 criteria without a
    plan to compare with: every landing made (the plant's limb touched and the generator
    detected it when it took the contact), none missed, single supports within the timing
    margin of their nominal 0.9 s, the final CoM at rest over the stop pose (the commands
    integrated, :meth:`scenarios.CommandScript.base_pose`), the base yaw the commanded one,
    the ZMP of the measured wrenches inside the turned support polygon and every force in its
    friction pyramid, no NaN, no QP failure."""
    script = sc.notes["script"]
    lands = analysis.command_landings(res)
    singles = analysis.single_supports(res)
    cycles, _ = _every_cycle(res, plan_vertices, mu, lands)
    gx, gy, gyaw = script.base_pose(sc.notes["t2"])
    com = np.array([res.plant(f"com.{a}")[-1] for a in "xy"])
    vel = np.array([res.gen(f"comVel.{a}")[-1] for a in "xy"])
    s = {
        "landings": len(lands),
        "contacts_made": sum(1 for x in lands if x.touching and x.detected),
        "missed": int(res.gen("missedContacts")[-1]),
        "single_supports": singles,
        "max_abs_shift": max((abs(d - 0.9) for d in singles), default=0.0),
        "total_shift": float(res.gen("timingShift")[-1]),
        "goal": (gx, gy, gyaw),
        "goal_error": float(np.hypot(com[0] - gx, com[1] - gy)),
        "final_speed": float(np.hypot(*vel)),
        "yaw_error": float(res.gen("base.yaw")[-1] - gyaw),
        **cycles,
        "turned": max(abs(x.yaw) for x in lands) if lands else 0.0,
    }
    s["success"] = (
        s["landings"] > 0
        and s["contacts_made"] == s["landings"]
        and s["missed"] == 0
        and s["max_abs_shift"] <= MARGIN + 1e-9
        and s["goal_error"] < GOAL_TOLERANCE
        and abs(s["yaw_error"]) < 1e-6
        and s["cycles_ok"]
    )
    return s
