"""Figures like the paper's: CoM / ZMP vs time in the sagittal and frontal planes with the
support phases shaded (Fig. 8), CoM height and landing heights (Fig. 10), top view of
CoM and ZMP with the contact polygons (Fig. 11); the sweep's timing shifts."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Polygon

from . import analysis
from .plan import FMI, LIMBS

COLORS = {"left_foot": "tab:blue", "right_foot": "tab:red", "left_hand": "tab:cyan", "right_hand": "tab:pink"}


def wrench_zmp_series(res):
    n = len(res)
    out = np.full((n, 2), np.nan)
    for k in range(n):
        x, y, fz = analysis.wrench_zmp(res, k)
        if fz > 0:
            out[k] = (x, y)
    return out


def _contact_count(res):
    return sum((res.gen(f"{FMI[limb]}.inContact") > 0.5).astype(int) for limb in LIMBS)


def _shade(ax, res):
    """Shade the support phases: light = one limb, darker = two, darkest = three or more."""
    t = res.time
    n = _contact_count(res)
    shades = {1: None, 2: "0.88", 3: "0.8", 4: "0.72"}
    k0 = 0
    for k in range(1, len(t) + 1):
        if k == len(t) or n[k] != n[k0]:
            c = shades.get(int(n[k0]))
            if c:
                ax.axvspan(t[k0], t[k - 1], color=c, lw=0)
            k0 = k


def fig8(res, path, title, events=()):
    """CoM and ZMP vs time, sagittal (x) and frontal (y) planes."""
    z = wrench_zmp_series(res)
    t = res.time
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
    for ax, a, j, label in ((axes[0], "x", 0, "sagittal x [m]"), (axes[1], "y", 1, "frontal y [m]")):
        _shade(ax, res)
        ax.plot(t, res.gen(f"plannedZmp.{a}"), color="0.45", lw=1.0, ls="--", label="planned ZMP")
        ax.plot(t, res.gen(f"zmp.{a}"), color="tab:orange", lw=1.0, label="generated ZMP (short term)")
        ax.plot(t, z[:, j], color="tab:green", lw=0.8, alpha=0.8, label="ZMP of the measured wrenches")
        ax.plot(t, res.gen(f"com.{a}"), color="k", lw=1.4, label="CoM")
        for te, name in events:
            ax.axvline(te, color="tab:purple", lw=0.8)
            if a == "x":
                ax.text(te, ax.get_ylim()[1], " " + name, color="tab:purple", va="top", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=8, ncol=2)
    axes[1].set_xlabel("time [s]  (shading: double / multi-contact support)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig10(res, plan, path, title):
    """CoM height (generator reference and plant), limb heights and landing heights."""
    t = res.time
    lands = analysis.landings(res, plan)
    fig, axes = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True, gridspec_kw={"height_ratios": [1.3, 1]})
    ax = axes[0]
    _shade(ax, res)
    ax.plot(t, res.gen("com.z"), color="k", lw=1.4, label="CoM height reference (generator)")
    ax.plot(t, res.plant("com.z"), color="tab:orange", lw=0.8, ls="--", label="plant CoM height")
    ends = plan.starts()[1:]
    heights = [(p.com_height, s) for p, s in zip(plan.phases, ends, strict=True) if p.com_height is not None]
    if heights:
        ax.plot(
            [0.0] + [s for _, s in heights],
            [plan.initial_com_height] + [h for h, _ in heights],
            "o",
            color="0.5",
            ms=4,
            label="plan waypoints (nominal time)",
        )
    ax.set_ylabel("height [m]")
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    ax = axes[1]
    _shade(ax, res)
    for limb in LIMBS:
        g = FMI[limb]
        ax.plot(t, res.gen(f"{g}.position.z"), color=COLORS[limb], lw=0.7, alpha=0.6)
    for x in lands:
        ax.plot(x.time, x.position[2], "v", color=COLORS[x.limb], ms=6)
        ax.plot(x.time, x.planned[2], "_", color="k", ms=8)
    ax.set_ylim(-0.04, 0.09)
    ax.set_ylabel("limb height [m]")
    ax.set_xlabel("time [s]   (lines: limb references; triangles: landing height on the terrain; bars: planned)")
    ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def contacts_of(res, plan, t_from=None, t_to=None):
    """(limb, xy) of every contact: the initial ones and every landing (plant position)."""
    out = []
    first = plan.phases[0]
    for limb, c in first.contacts.items():
        out.append((limb, c.position[:2]))
    for x in analysis.landings(res, plan, t_from=t_from, t_to=t_to):
        out.append((x.limb, x.position[:2]))
    return out


def fig11(res, plan, path, title, extra_contacts=(), t_from=None, t_to=None):
    """Top view: CoM and ZMP paths with the contact polygons (sole rectangles, finger
    triangles)."""
    z = wrench_zmp_series(res)
    fig, ax = plt.subplots(figsize=(11, 4.8))
    for limb, xy in list(contacts_of(res, plan, t_from, t_to)) + list(extra_contacts):
        poly = analysis.polygon_world(xy, plan.vertices[limb])
        ax.add_patch(Polygon(poly, closed=True, fill=False, ec=COLORS[limb], lw=1.0))
    ax.plot(res.gen("zmp.x"), res.gen("zmp.y"), color="tab:orange", lw=0.8, label="generated ZMP")
    ax.plot(z[:, 0], z[:, 1], color="tab:green", lw=0.6, alpha=0.7, label="ZMP of the measured wrenches")
    ax.plot(res.gen("com.x"), res.gen("com.y"), color="k", lw=1.4, label="CoM")
    for limb in LIMBS:
        ax.plot([], [], color=COLORS[limb], label=limb.replace("_", " "))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8, ncol=3)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def sweep(summaries, path, title):
    """Timing shifts of all landings of all seeds, and success per seed."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), gridspec_kw={"width_ratios": [2, 1]})
    shifts = np.array([x for s in summaries.values() for x in s["shifts"]])
    bins = np.arange(-0.2025, 0.2026, 0.005)
    axes[0].hist(shifts, bins=bins, color="tab:blue")
    axes[0].axvline(-0.2, color="r", ls="--", lw=0.8)
    axes[0].axvline(0.2, color="r", ls="--", lw=0.8)
    axes[0].set_xlabel("timing shift of a landing phase [s] (actual - nominal duration; limits +-0.2 s)")
    axes[0].set_ylabel("landings")
    seeds = sorted(summaries)
    ok = [1 if summaries[s]["success"] else 0 for s in seeds]
    axes[1].bar(
        range(len(seeds)),
        [summaries[s]["total_shift"] for s in seeds],
        color=["tab:green" if o else "tab:red" for o in ok],
    )
    axes[1].set_xticks(range(len(seeds)), [str(s) for s in seeds], fontsize=7)
    axes[1].set_xlabel("seed (green: all criteria met)")
    axes[1].set_ylabel("total timing shift [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def top_view_command(res, vertices, path, title, events=()):
    """Top view of a walk by velocity command: every footprint (and hand print) at its
    landing, turned by the generator's orientation of the limb, the initial stance, the CoM,
    the generated ZMP and the ZMP of the measured wrenches; markers where the commands
    changed."""
    z = wrench_zmp_series(res)
    fig, ax = plt.subplots(figsize=(9, 7.5))
    prints = [(limb, 0) for limb in LIMBS if res.gen(f"{FMI[limb]}.inContact")[0] > 0.5]
    t = res.time
    for x in analysis.command_landings(res):
        prints.append((x.limb, int(np.searchsorted(t, x.time))))
    for limb, k in prints:
        g = FMI[limb]
        c = (res.gen(f"{g}.position.x")[k], res.gen(f"{g}.position.y")[k])
        poly = analysis.polygon_world(c, vertices[limb], analysis.orientation(res, g, k))
        ax.add_patch(Polygon(poly, closed=True, fill=False, ec=COLORS[limb], lw=0.9))
    ax.plot(res.gen("zmp.x"), res.gen("zmp.y"), color="tab:orange", lw=0.8, label="generated ZMP")
    ax.plot(z[:, 0], z[:, 1], color="tab:green", lw=0.6, alpha=0.7, label="ZMP of the measured wrenches")
    ax.plot(res.gen("com.x"), res.gen("com.y"), color="k", lw=1.4, label="CoM")
    for te, name in events:
        k = int(np.searchsorted(t, te))
        ax.plot(res.gen("com.x")[k], res.gen("com.y")[k], "o", color="tab:purple", ms=6)
        ax.annotate(
            name,
            (res.gen("com.x")[k], res.gen("com.y")[k]),
            textcoords="offset points",
            xytext=(6, 6),
            color="tab:purple",
            fontsize=8,
        )
    for limb in LIMBS[:2]:
        ax.plot([], [], color=COLORS[limb], label=limb.replace("_", " ") + " (turned sole at landing)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
