"""Issue 13's experiments with the MuJoCo plant: runs them, prints their summary, writes
the tables (Parquet) and the plots.

    python examples/mujoco_plant/run_experiments.py [--out DIR] [--plots DIR]
        [--seeds 1-4] [--pushes] [--scheduler tcp://HOST:PORT] [--workers 2]

Defaults: results and plots under ``target/mujoco/`` (never in the checkout), experiment 3
short (seeds 1-4), no push sweep: what the main job runs. ``--seeds 1-100 --pushes
--plots docs/plots`` is the full study that refreshes the committed plots
(``bash .ci/refresh-plots``). Sweeps rerun only the rows missing from their tables.
"""

import argparse
import math
import time
from pathlib import Path

from mcc_cosim.exit import exit_now
from mj_cosim import experiments as E
from mj_cosim import master, paths, plots, sweep

PUSH_IMPULSES = tuple(range(4, 42, 2))


def fell_text(r):
    return f" at {r['fell_at']:.2f} s" if r["fallen"] else ""


def ratio(a, b):
    return a / b if b > 0 else math.inf


def largest_survived(rows, sensing, direction):
    """Largest impulse below the smallest one that fells the robot (pushes are sorted)."""
    rs = sorted(
        (r for r in rows if r["sensing"] == sensing and r["direction"] == direction and r["status"] == "ok"),
        key=lambda r: r["impulse"],
    )
    best = math.nan
    for r in rs:
        if r["fallen"]:
            break
        best = r["impulse"]
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(paths.OUT_DIR))
    ap.add_argument("--plots", default=None, help="plot folder (default OUT/plots)")
    ap.add_argument("--summary", default=None, help="also write the summary to this file")
    ap.add_argument("--seeds", default="1-4", help="experiment 3 seeds (full study: 1-100)")
    ap.add_argument("--heights", default="0.01,0.02,0.03")
    ap.add_argument("--pushes", action="store_true", help="run the push sweep (experiment 4)")
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    out = Path(a.out)
    plot_dir = Path(a.plots) if a.plots else out / "plots"
    out.mkdir(parents=True, exist_ok=True)
    plot_dir.mkdir(parents=True, exist_ok=True)
    gen_fmu, plant_fmu = paths.generator_fmu(), paths.plant_fmu()
    lines = []
    ok = True

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    def sim(sc):
        return master.simulate(sc.stop, sc.gen_params(), sc.plant_params, note=None)

    conn_note = []
    master.Master(note=conn_note.append)
    # ---- experiment 1 ------------------------------------------------------------------
    sc1 = E.flat()
    res1 = sim(sc1)
    m1 = E.metrics(sc1, res1)
    plan1 = sc1.plan()
    zmp, zmp_t = E.measured_zmp_outside(res1, plan1)
    lh = E.landed_heights(res1, plan1)
    ch = E.com_height_errors(res1, plan1)
    say("== MuJoCo plant, experiment 1: default plan on a flat floor, timing adjustment on")
    if conn_note:
        say(conn_note[0])
    say(
        f"fallen: {m1['fallen']}; final phase reached: {m1['finished']}; final CoM to goal "
        f"{1000 * m1['goal_error']:.1f} mm; FMU error: {m1['error'] or 'none'}"
    )
    say(
        f"CoM tracking (plant - generator, x/y): max {1000 * m1['com_err_xy_max']:.1f} mm, rms "
        f"{1000 * m1['com_err_xy_rms']:.1f} mm; torso tilt max {m1['tilt_max_deg']:.2f} deg"
    )
    say(
        f"ZMP of the measured wrenches outside the support polygon: max {1000 * zmp:.2f} mm (t = {zmp_t:.2f} s); "
        f"worst foot CoP margin {1000 * m1['cop_margin_min']:.1f} mm"
    )
    say(
        f"generator's landed contact heights: {min(x[2] for x in lh) * 1000:+.1f} .. "
        f"{max(x[2] for x in lh) * 1000:+.1f} mm (floor 0; measured limb heights "
        f"{min(x[3] for x in lh) * 1000:+.1f} .. {max(x[3] for x in lh) * 1000:+.1f} mm); CoM height - plan: "
        f"generator {min(c[1] for c in ch) * 1000:+.1f} .. {max(c[1] for c in ch) * 1000:+.1f} mm, plant "
        f"{min(c[2] for c in ch) * 1000:+.1f} .. {max(c[2] for c in ch) * 1000:+.1f} mm"
    )
    say(
        f"contacts made {m1['contacts_made']}/{m1['contacts_planned']}, missed {m1['missed']}, total timing "
        f"shift {m1['timing_shift_total']:+.3f} s; speed: {res1.meta['simulated']:.1f} s simulated in "
        f"{res1.meta['cpu_loop']:.2f} s CPU = {m1['rtf_cpu']:.1f}x real time per process "
        f"(wall {res1.meta['wall_loop']:.2f} s)"
    )
    plots.flat(res1, plan1, plot_dir / "mujoco_exp1_flat.png")
    ok &= not m1["fallen"] and not m1["error"]

    # ---- experiment 2 ------------------------------------------------------------------
    say()
    say("== experiment 2: scenario-1 terrain (+2 cm under the first right landing, -2 cm under the first left)")
    r2 = {}
    res2 = {}
    for sensing in (True, False):
        sc = E.timing(sensing)
        res2[sensing] = sim(sc)
        r2[sensing] = E.metrics(sc, res2[sensing])
    on, off = r2[True], r2[False]
    for name, r in (("on ", on), ("off", off)):
        say(
            f"sensing {name}: fallen {r['fallen']}{fell_text(r)}, tilt max "
            f"{r['tilt_max_deg']:.2f} deg, CoM error max {100 * r['com_err_xy_max']:.2f} cm, early foot before its "
            f"planned landing: peak {r['early_force_before_plan']:.0f} N, impulse "
            f"{r['early_impulse_before_plan']:.1f} N.s; shifts early {r['early_shift']:+.3f} s late "
            f"{r['late_shift']:+.3f} s; FMU error {r['error'] or 'none'}"
        )
    say(
        f"off / on: tilt {ratio(off['tilt_max_deg'], on['tilt_max_deg']):.1f}x, CoM error "
        f"{ratio(off['com_err_xy_max'], on['com_err_xy_max']):.1f}x, early-foot peak "
        f"{off['early_force_before_plan'] - on['early_force_before_plan']:+.0f} N, impulse "
        f"{ratio(off['early_impulse_before_plan'], on['early_impulse_before_plan']):.1f}x"
    )
    plots.pair(
        res2[True],
        res2[False],
        plot_dir / "mujoco_exp2_scenario1.png",
        "Experiment 2: scenario-1 terrain with and without timing adjustment",
    )
    ok &= not on["fallen"] and not on["error"]
    tasks = sweep.make_tasks("single_step", dzs=E.SINGLE_STEP_HEIGHTS)
    rows, _ = sweep.run(
        tasks,
        out / "single_step.parquet",
        gen_fmu,
        plant_fmu,
        a.scheduler,
        a.workers,
        progress=not a.no_progress,
        log=say,
    )
    by = {(r["dz"], r["sensing"]): r for r in rows}
    say("single mis-timed contact under the second right landing (dz > 0 early, < 0 late):")
    say(
        "| dz [cm] | fell on/off | tilt on / off [deg] | ratio | CoM err on / off [cm] | ratio | shift on [s] | "
        "early-foot peak on / off [N] | impulse on / off [N.s] |"
    )
    say("|---:|---|---:|---:|---:|---:|---:|---:|---:|")
    for dz in E.SINGLE_STEP_HEIGHTS:
        a_, b_ = by.get((dz, True)), by.get((dz, False))
        if not a_ or not b_ or a_["status"] != "ok" or b_["status"] != "ok":
            say(
                f"| {100 * dz:+.0f} | failed run: {(a_ or {}).get('error', '')[:60]} {(b_ or {}).get('error', '')[:60]} |"
            )
            continue
        sh = a_["early_shift"] if dz > 0 else a_["late_shift"]
        early = (
            (
                f"{a_['early_force_before_plan']:.0f} / {b_['early_force_before_plan']:.0f} | "
                f"{a_['early_impulse_before_plan']:.1f} / {b_['early_impulse_before_plan']:.1f}"
            )
            if dz > 0
            else "– | –"
        )
        say(
            f"| {100 * dz:+.0f} | {'yes' if a_['fallen'] else 'no'} / {'yes' if b_['fallen'] else 'no'} | "
            f"{a_['tilt_max_deg']:.2f} / {b_['tilt_max_deg']:.2f} | {ratio(b_['tilt_max_deg'], a_['tilt_max_deg']):.1f} | "
            f"{100 * a_['com_err_xy_max']:.2f} / {100 * b_['com_err_xy_max']:.2f} | "
            f"{ratio(b_['com_err_xy_max'], a_['com_err_xy_max']):.1f} | {sh:+.3f} | {early} |"
        )
    plots.single_step(rows, plot_dir / "mujoco_exp2_single_step.png")

    # ---- experiment 3 ------------------------------------------------------------------
    say()
    seeds = sweep._ints(a.seeds)
    heights = sweep._floats(a.heights)
    tasks = sweep.make_tasks("blocks", heights=heights, seeds=seeds)
    t0 = time.perf_counter()
    rows, stats = sweep.run(
        tasks, out / "blocks.parquet", gen_fmu, plant_fmu, a.scheduler, a.workers, progress=not a.no_progress, log=say
    )
    keys = {t["key"] for t in tasks}
    rows = [r for r in rows if r["key"] in keys]
    say(
        f"== experiment 3: default plan on random blocks, seeds {a.seeds}, {len(rows)} runs "
        f"({stats['ran']} run now in {time.perf_counter() - t0:.1f} s on {stats['workers']} workers, "
        f"{stats['skipped']} from the table)"
    )
    say(
        "| block | adjustment | runs | success | fell | FMU errors | contacts made / planned | missed | "
        "mean total shift [s] | median landing peak [N] | worst CoP margin [mm] (median over runs) |"
    )
    say("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for h in heights:
        for sensing in (True, False):
            rs = [r for r in rows if r["height"] == h and r["sensing"] == sensing and r["status"] == "ok"]
            failed = sum(1 for r in rows if r["height"] == h and r["sensing"] == sensing and r["status"] != "ok")
            if not rs:
                continue
            import numpy as np

            say(
                f"| {100 * h:.0f} cm | {'on' if sensing else 'off'} | {len(rs)} | "
                f"{sum(r['success'] for r in rs)}/{len(rs)} | {sum(r['fallen'] for r in rs)} | "
                f"{sum(bool(r['error']) for r in rs) + failed} | {sum(r['contacts_made'] for r in rs)} / "
                f"{sum(r['contacts_planned'] for r in rs)} | {sum(r['missed'] for r in rs)} | "
                f"{np.mean([r['timing_shift_total'] for r in rs]):+.3f} | "
                f"{np.nanmedian([r['landing_peak_median'] for r in rs]):.0f} | "
                f"{1000 * np.nanmedian([r['cop_margin_min'] for r in rs]):.1f} |"
            )
    plots.blocks(rows, plot_dir / "mujoco_exp3_blocks.png")
    # one failing run beside its synchronized counterpart (same terrain, adjustment on)
    pairs = [(r["height"], r["seed"]) for r in rows if not r["sensing"] and r["status"] == "ok" and not r["success"]]
    both = {(r["height"], r["seed"]): r for r in rows if r["sensing"] and r["status"] == "ok"}
    pairs = [p for p in pairs if p in both]
    if pairs:
        good = [p for p in pairs if both[p]["success"]]
        h, seed = (good or pairs)[0]
        ron = sim(E.blocks(h, seed, True))
        roff = sim(E.blocks(h, seed, False))
        plots.pair(
            ron,
            roff,
            plot_dir / "mujoco_exp3_failing_pair.png",
            f"Experiment 3: {100 * h:.0f} cm blocks, seed {seed}: fails without timing adjustment"
            + (", succeeds with it" if both[(h, seed)]["success"] else ", and with it"),
        )
        say(
            f"plotted: {100 * h:.0f} cm blocks seed {seed} (off fails; on {'succeeds' if both[(h, seed)]['success'] else 'fails too'})"
        )

    # ---- experiment 4 ------------------------------------------------------------------
    if a.pushes:
        say()
        tasks = sweep.make_tasks("push", impulses=PUSH_IMPULSES, directions=(1.0, -1.0))
        rows, stats = sweep.run(
            tasks, out / "push.parquet", gen_fmu, plant_fmu, a.scheduler, a.workers, progress=not a.no_progress, log=say
        )
        say("== experiment 4: lateral push, 0.1 s, mid first left-foot single support (scenario-1 walk, flat)")
        for d in (1.0, -1.0):
            say(
                f"push along {'+' if d > 0 else '-'}y: largest impulse survived (steps of 2 N.s): on "
                f"{largest_survived(rows, True, d):.0f} N.s, off {largest_survived(rows, False, d):.0f} N.s"
            )
        plots.pushes(rows, plot_dir / "mujoco_exp4_push.png")
    text = "\n".join(lines) + "\n"
    (out / "summary.txt").write_text(text)
    if a.summary:
        Path(a.summary).write_text(text)
    say()
    say(f"tables in {out}, plots in {plot_dir}")
    return 0 if ok else 1


if __name__ == "__main__":
    exit_now(main())
