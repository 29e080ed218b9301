"""Figures of the MuJoCo experiments: time series of single runs, and the sweeps' plots made
from their Parquet tables."""

import matplotlib

matplotlib.use("Agg")

import math

import matplotlib.pyplot as plt
import numpy as np

from . import experiments as E

ON, OFF = "tab:blue", "tab:red"


def _save(fig, path, title):
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def flat(res, plan, path):
    """Experiment 1: CoM tracking, CoM and landed heights, torso tilt on the flat floor."""
    t = res.time
    fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True, gridspec_kw={"height_ratios": [1, 1.2, 0.7]})
    err = np.hypot(res.plant("com.x") - res.gen("com.x"), res.plant("com.y") - res.gen("com.y"))
    ax[0].plot(t, 1000 * err, color="k", lw=0.8)
    ax[0].set_ylabel("|plant - generator|\nCoM x/y [mm]")
    ax[1].plot(t, res.gen("com.z"), color="tab:orange", lw=1.2, label="generator CoM height")
    ax[1].plot(t, res.plant("com.z"), color="k", lw=0.8, ls="--", label="plant CoM height")
    ax[1].set_ylabel("CoM height [m]")
    ax2 = ax[1].twinx()
    lh = E.landed_heights(res, plan)
    for j, limb, zg, zm in lh:
        k = int(np.searchsorted(t, next(s.end for s in E.analysis.phase_spans(res) if s.phase == j)))
        ax2.plot(t[min(k, len(t) - 1)], 1000 * zg, "v", color="tab:purple", ms=5)
        ax2.plot(t[min(k, len(t) - 1)], 1000 * zm, "o", color="tab:green", ms=3)
    ax2.plot([], [], "v", color="tab:purple", label="generator's landed contact height")
    ax2.plot([], [], "o", color="tab:green", label="measured limb height")
    ax2.axhline(0.0, color="0.6", lw=0.6)
    ax2.set_ylabel("landing height [mm] (floor = 0)")
    h1, l1 = ax[1].get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax[1].legend(h1 + h2, l1 + l2, fontsize=8, loc="lower left")
    ax[2].plot(t, np.degrees(res.plant("torso.tilt")), color="k", lw=0.8)
    ax[2].set_ylabel("torso tilt [deg]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        a.grid(alpha=0.3)
    note = (
        ""
        if res.meta.get("measured_positions")
        else "\n(generator without measured-position inputs: landed heights from its own references)"
    )
    _save(fig, path, "Experiment 1: default plan on a flat floor, MuJoCo plant" + note)


def pair(res_on, res_off, path, title):
    """A run with timing adjustment beside the same run without: tilt, CoM error and each
    foot's measured normal force with its reference."""
    fig, ax = plt.subplots(4, 1, figsize=(11, 9.5), sharex=True, gridspec_kw={"height_ratios": [1, 1, 1.2, 1.2]})
    for res, color, label in ((res_on, ON, "contactSensing = true"), (res_off, OFF, "contactSensing = false")):
        t = res.time
        ax[0].plot(t, np.degrees(res.plant("torso.tilt")), color=color, lw=0.9, label=label)
        err = np.hypot(res.plant("com.x") - res.gen("com.x"), res.plant("com.y") - res.gen("com.y"))
        ax[1].plot(t, 100 * err, color=color, lw=0.9)
        for a, g in ((ax[2], "leftFoot"), (ax[3], "rightFoot")):
            a.plot(t, res.plant(f"{g}.force.z"), color=color, lw=0.8)
            a.plot(t, res.gen(f"{g}.force.z"), color=color, lw=0.7, ls="--", alpha=0.7)
        if res.meta.get("fell_at"):
            for a in ax:
                a.axvline(res.meta["fell_at"], color=color, lw=0.6, ls="-.")
    ax[0].set_ylabel("torso tilt [deg]")
    ax[0].legend(fontsize=8, loc="upper left")
    ax[1].set_ylabel("CoM error x/y [cm]")
    ax[2].set_ylabel("left foot f_z [N]")
    ax[3].set_ylabel("right foot f_z [N]")
    ax[3].set_xlabel("time [s]   (solid: measured, dashed: the generator's reference; dash-dot: fall)")
    for a in ax:
        a.grid(alpha=0.3)
    _save(fig, path, title)


def single_step(rows, path):
    """Experiment 2 sweep: tilt and CoM error vs the step height under one landing."""
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for sensing, color, label in ((True, ON, "on"), (False, OFF, "off")):
        rs = sorted((r for r in rows if r["sensing"] == sensing and r["status"] == "ok"), key=lambda r: r["dz"])
        dz = [100 * r["dz"] for r in rs]
        ax[0].plot(dz, [r["tilt_max_deg"] for r in rs], "o-", color=color, label=f"timing adjustment {label}")
        ax[1].plot(dz, [100 * r["com_err_xy_max"] for r in rs], "o-", color=color)
        for r in rs:
            if r["fallen"]:
                ax[0].plot(100 * r["dz"], r["tilt_max_deg"], "x", color="k", ms=9)
    ax[0].set_ylabel("max torso tilt [deg] (x: fell)")
    ax[1].set_ylabel("max CoM error x/y [cm]")
    for a in ax:
        a.set_xlabel("floor height under the second right landing [cm] (+ early, - late)")
        a.set_yscale("log")
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    _save(fig, path, "Experiment 2: one mis-timed contact, with and without timing adjustment")


def blocks(rows, path):
    """Experiment 3: success rate vs block height, on and off; landing peaks."""
    heights = sorted({r["height"] for r in rows if r["experiment"] == "blocks"})
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    w = 0.35
    for n, (sensing, color, label) in enumerate(((True, ON, "on"), (False, OFF, "off"))):
        rate, peaks, counts = [], [], []
        for h in heights:
            rs = [
                r
                for r in rows
                if r["experiment"] == "blocks" and r["height"] == h and r["sensing"] == sensing and r["status"] == "ok"
            ]
            counts.append(len(rs))
            rate.append(100.0 * sum(r["success"] for r in rs) / len(rs) if rs else math.nan)
            peaks.append([r["landing_peak_median"] for r in rs if math.isfinite(r["landing_peak_median"])])
        x = np.arange(len(heights)) + (n - 0.5) * w
        ax[0].bar(x, rate, w, color=color, label=f"timing adjustment {label}")
        for xi, r, c in zip(x, rate, counts, strict=True):
            ax[0].text(xi, (r if math.isfinite(r) else 0) + 1, f"{r:.0f}%\nn={c}", ha="center", fontsize=7)
        ax[1].boxplot(
            [p or [math.nan] for p in peaks],
            positions=x,
            widths=w * 0.9,
            patch_artist=True,
            boxprops={"facecolor": color, "alpha": 0.5},
            showfliers=False,
        )
    for a in ax:
        a.set_xticks(range(len(heights)), [f"{100 * h:.0f} cm" for h in heights])
        a.set_xlabel("block height")
        a.grid(alpha=0.3, axis="y")
    ax[0].set_ylim(0, 115)
    ax[0].set_ylabel("success rate [%] (no fall, final CoM within 10 cm)")
    ax[0].legend(fontsize=8, loc="lower left")
    ax[1].set_ylabel("median landing peak of a run [N]")
    _save(fig, path, "Experiment 3: default plan on seeded random blocks")


def pushes(rows, path):
    """Experiment 4: survived / fell vs lateral impulse, on and off, per direction."""
    fig, ax = plt.subplots(figsize=(11, 3.6))
    dirs = sorted({r["direction"] for r in rows})
    labels = []
    for n, d in enumerate(dirs):
        for m, (sensing, color) in enumerate(((True, ON), (False, OFF))):
            y = 2 * n + m
            labels.append((y, f"{'+' if d > 0 else '-'}y, adjustment {'on' if sensing else 'off'}"))
            for r in rows:
                if r["direction"] == d and r["sensing"] == sensing and r["status"] == "ok":
                    ax.plot(r["impulse"], y, "o" if not r["fallen"] else "x", color=color, ms=7)
    ax.set_yticks([y for y, _ in labels], [s for _, s in labels])
    ax.set_xlabel("lateral impulse [N.s] over 0.1 s, mid single support (o: survived, x: fell)")
    ax.grid(alpha=0.3)
    _save(fig, path, "Experiment 4: pushes")
