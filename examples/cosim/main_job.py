"""The main job: closed-loop co-simulation of MultiContactCoM.fmu with RobotPlant.fmu.

    python examples/cosim/main_job.py [--rust-master EXE] [--out DIR] [--plots DIR] [--summary FILE]

(``bash .ci/main-job`` installs what is needed, builds both FMUs and the Rust master, then
runs this.) Scenario 2 (the default plan on seeded random 1 cm blocks) with the Rust
master (speed, CSV) and the fmpy loop (speed, same numbers); scenarios 1, 3 and 5 (an
S-curve by velocity commands on random blocks) with fmpy; scenario 4 (20 seeds) with the
Rust master. Writes the CSV results to target/cosim/,
the PNG plots to target/cosim/plots/ and the summary to target/cosim/summary.txt (never
into the checkout), and prints the summary. ``bash .ci/refresh-plots`` runs it with
``--plots docs/plots --summary docs/plots/summary.txt`` to refresh the committed plots.
"""

import argparse
import math
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from mcc_cosim import analysis, evaluate, master_fmpy, paths, plots, scenarios
from mcc_cosim import plan as plan_mod
from mcc_cosim.exit import exit_now
from mcc_cosim.model import Fmu
from mcc_cosim.results import Result


def rust_run(exe, sc, out):
    args = [str(exe), "--no-progress", "--python", sys.executable, "--stop", repr(sc.stop), "--out", str(out)]
    for k, v in sc.plant_params.items():
        args += ["--set", f"plant.{k}={v}"]
    t0 = time.perf_counter()
    p = subprocess.run(args, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"main_job: the Rust master failed:\n{p.stderr}")
    m = re.search(r"loop ([0-9.]+) s \(([0-9.]+) us/step\).*total ([0-9.]+) s", p.stdout)
    return {
        "loop": float(m.group(1)),
        "us_per_step": float(m.group(2)),
        "total": float(m.group(3)),
        "process": wall,
        "stdout": p.stdout,
    }


def fmt_shifts(shifts):
    values, counts = np.unique(np.round(shifts, 3), return_counts=True)
    return ", ".join(f"{v:+.3f} s x{c}" for v, c in zip(values, counts, strict=True))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rust-master", default=str(paths.RUST_MASTER))
    ap.add_argument("--out", default=str(paths.OUT_DIR))
    ap.add_argument("--plots", default=None, help="plot folder (default OUT/plots)")
    ap.add_argument("--summary", default=None, help="summary file (default OUT/summary.txt)")
    ap.add_argument("--seed", type=int, default=1, help="terrain seed of scenario 2")
    args = ap.parse_args(argv)
    out = Path(args.out)
    plot_dir = Path(args.plots) if args.plots else out / "plots"
    summary = Path(args.summary) if args.summary else out / "summary.txt"
    out.mkdir(parents=True, exist_ok=True)
    plot_dir.mkdir(parents=True, exist_ok=True)
    exe = Path(args.rust_master)
    if not exe.is_file():
        raise SystemExit(f"main_job: {exe} does not exist; build it with: cargo build --release --example rust_master")
    gen = Fmu(paths.generator_fmu())
    mu = float(gen.var("friction").start)
    gen.cleanup()
    paths.plant_fmu()
    lines = []

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    # ---- scenario 2: Rust master (speed + CSV) and fmpy (speed + same numbers) --------
    sc2 = scenarios.uneven(args.seed)
    plan2 = sc2.plan()
    rust = [rust_run(exe, sc2, out / "scenario2_rust.csv") for _ in range(3)]
    res_rust = Result.read_csv(out / "scenario2_rust.csv")
    res2 = master_fmpy.simulate(sc2.stop, sc2.gen_params(), sc2.plant_params, step=scenarios.STEP)
    res2.write_csv(out / "scenario2_fmpy.csv")
    diff = max(float(np.max(np.abs(res2[n] - res_rust[n]))) for n in res2.names())
    s2 = evaluate.summarize(plan2, res2, mu)
    sim = sc2.stop
    best = min(r["loop"] for r in rust)
    say(f"== scenario 2: default plan on random 1 cm blocks (seed {args.seed}), {sim} s simulated, 5 ms steps")
    say(
        f"contacts made: {s2['contacts_made']}/{s2['contacts_planned']}, missed: {s2['missed']}, "
        f"final phase reached: {s2['final_phase_reached']}"
    )
    say(
        f"timing shifts: {fmt_shifts(s2['shifts'])}; max |shift| {s2['max_abs_shift']:.3f} s; "
        f"total {s2['total_shift']:+.3f} s"
    )
    say(
        f"landing heights: {sum(1 for h in s2['landing_heights'] if h > 0.005)} on a block, "
        f"{sum(1 for h in s2['landing_heights'] if h <= 0.005)} on the floor"
    )
    say(
        "max ZMP error: ZMP of the measured wrenches outside the support polygon "
        f"{s2['zmp_max_outside'] * 1e3:.3f} mm; "
        f"limb CoP outside its polygon {s2['cop_max_outside'] * 1e3:.3f} mm; generated ZMP outside "
        f"{s2['generated_zmp_max_outside'] * 1e3:.3f} mm; |generated - planned ZMP| max "
        f"{s2['generated_vs_planned_zmp'] * 1e3:.1f} mm; |measured-wrench - generated ZMP| max "
        f"{s2['feasible_vs_generated_zmp'] * 1e3:.1f} mm"
    )
    say(
        f"final CoM to goal: {s2['goal_error'] * 1e3:.1f} mm; friction pyramids (mu = {mu}): max excess "
        f"{s2['friction_excess']:.3g} N; slips {s2['slips']}; QP failures {s2['qp_failures']}; "
        f"NaN columns {len(s2['nan_columns'])}"
    )
    say(
        f"Rust master: loop {rust[0]['loop']:.3f} s ({rust[0]['us_per_step']:.1f} us/step) = "
        f"{sim / rust[0]['loop']:.0f}x real time (best of 3: {sim / best:.0f}x); "
        f"with unzip, Python start-up and CSV: {rust[0]['total']:.3f} s = {sim / rust[0]['total']:.0f}x"
    )
    say(
        f"fmpy loop: {res2.meta['wall_loop']:.3f} s = {sim / res2.meta['wall_loop']:.0f}x real time "
        f"(with loading: {res2.meta['wall_total']:.3f} s = {sim / res2.meta['wall_total']:.0f}x)"
    )
    say(f"Rust master vs fmpy: max |difference| over all {len(res2.names())} columns = {diff:.3g}")
    say(f"success: {s2['success']}")
    plots.fig8(
        res2,
        plot_dir / "scenario2_fig8_com_zmp.png",
        f"Scenario 2: CoM / ZMP, default plan on random 1 cm blocks (seed {args.seed})",
    )
    plots.fig10(
        res2,
        plan2,
        plot_dir / "scenario2_fig10_heights.png",
        "Scenario 2: CoM height (waist lowered 0.2 m, then quadruped) and landing heights",
    )
    plots.fig11(
        res2,
        plan2,
        plot_dir / "scenario2_fig11_top_view.png",
        "Scenario 2: top view of CoM / ZMP with the sole and finger polygons",
    )

    # ---- scenario 1 ------------------------------------------------------------------------
    sc1 = scenarios.timing()
    plan1 = sc1.plan()
    res1 = master_fmpy.simulate(sc1.stop, sc1.gen_params(), sc1.plant_params, step=scenarios.STEP)
    res1.write_csv(out / "scenario1_fmpy.csv")
    s1 = evaluate.summarize(plan1, res1, mu)
    sh = {j: x for j, _, x in analysis.timing_shifts(res1, plan1)}
    say()
    say("== scenario 1: biped walk, +2 cm under the first right step, -2 cm under the first left step")
    say(
        f"early contact: single support {plan1.phases[1].duration:.2f} s -> {plan1.phases[1].duration + sh[1]:.3f} s "
        f"({sh[1]:+.3f} s); late contact: {plan1.phases[3].duration:.2f} s -> "
        f"{plan1.phases[3].duration + sh[3]:.3f} s ({sh[3]:+.3f} s)"
    )
    say(
        f"contacts made {s1['contacts_made']}/{s1['contacts_planned']}, ZMP outside "
        f"{s1['zmp_max_outside'] * 1e3:.3f} mm, success {s1['success']}"
    )
    plots.fig8(
        res1, plot_dir / "scenario1_fig8_timing.png", "Scenario 1: early (+2 cm) and late (-2 cm) contact: CoM / ZMP"
    )

    # ---- scenario 3 --------------------------------------------------------------------------
    sc3 = scenarios.online()
    res3 = master_fmpy.simulate(sc3.stop, sc3.gen_params(), sc3.plant_params, step=scenarios.STEP, events=sc3.events)
    res3.write_csv(out / "scenario3_fmpy.csv")
    ch = sc3.notes["changes"]
    new_plan = plan_mod.parse(ch.new_plan_text)
    say()
    say(
        f"== scenario 3: at t = {ch.t_modify} s next landing offset {ch.offset[:2]} m and next phase "
        f"+{ch.duration_change} s; at t = {ch.t_swap} s a new plan ({len(new_plan.phases)} phases) through `plan`"
    )
    s3 = evaluate.summarize(new_plan, _after(res3, ch.t_swap), mu)
    say(
        f"new plan: contacts made {s3['contacts_made']}/{s3['contacts_planned']}, final CoM to goal "
        f"{s3['goal_error'] * 1e3:.1f} mm, missed {s3['missed']}"
    )
    plots.fig8(
        res3,
        plot_dir / "scenario3_fig8_online.png",
        "Scenario 3: landing offset + longer double support, then a new plan",
        events=[(ch.t_modify, "modification.*"), (ch.t_swap, "plan swapped")],
    )
    plots.fig11(
        res3,
        sc3.plan(),
        plot_dir / "scenario3_fig11_top_view.png",
        "Scenario 3: top view (old plan up to the swap, then the new plan)",
        t_to=ch.t_swap,
        extra_contacts=[(x.limb, x.position[:2]) for x in analysis.landings(res3, new_plan, t_from=ch.t_swap)],
    )

    # ---- scenario 5 --------------------------------------------------------------------------
    sc5 = scenarios.scurve(args.seed)
    res5 = master_fmpy.simulate(sc5.stop, sc5.gen_params(), sc5.plant_params, step=scenarios.STEP, events=sc5.events)
    res5.write_csv(out / "scenario5_fmpy.csv")
    vertices = plan_mod.load().vertices
    s5 = evaluate.summarize_command(sc5, res5, vertices, mu)
    t1, t2 = sc5.notes["t1"], sc5.notes["t2"]
    gx, gy, gyaw = s5["goal"]
    say()
    say(
        f"== scenario 5: S-curve by velocity commands on random 1 cm blocks (seed {args.seed}): "
        f"{scenarios.S_SPEED} m/s turning left at {scenarios.S_YAW_RATE} rad/s, right from t = {t1} s, "
        f"stop at t = {t2} s"
    )
    say(
        f"landings {s5['contacts_made']}/{s5['landings']} made, missed {s5['missed']}; single supports "
        f"{min(s5['single_supports']):.3f}..{max(s5['single_supports']):.3f} s (nominal 0.9 s); "
        f"landing heights: {sum(1 for h in s5['landing_heights'] if h > 0.005)} on a block, "
        f"{sum(1 for h in s5['landing_heights'] if h <= 0.005)} on the floor; feet turned up to "
        f"{math.degrees(s5['turned']):.0f} deg"
    )
    say(
        f"stop pose (commands integrated) ({gx:.3f}, {gy:.3f}) m, yaw {gyaw:.3f} rad: final CoM "
        f"{s5['goal_error'] * 1e3:.3f} mm from it, base yaw error {s5['yaw_error']:.2e} rad"
    )
    say(
        f"ZMP of the measured wrenches outside the turned support polygon {s5['zmp_max_outside'] * 1e3:.3f} mm, "
        f"limb CoP outside its polygon {s5['cop_max_outside'] * 1e3:.3f} mm; friction excess "
        f"{s5['friction_excess']:.3g} N; slips {s5['slips']}; QP failures {s5['qp_failures']}; "
        f"success {s5['success']}"
    )
    plots.top_view_command(
        res5,
        vertices,
        plot_dir / "scenario5_scurve_top_view.png",
        "Scenario 5: S-curve by velocity commands on random 1 cm blocks (turned soles)",
        events=[(t1, "turn right"), (t2, "stop")],
    )
    plots.fig8(
        res5,
        plot_dir / "scenario5_fig8_com_zmp.png",
        "Scenario 5: CoM / ZMP of the S-curve (world x, y)",
        events=[(t1, "turn right"), (t2, "stop")],
    )

    # ---- scenario 4 --------------------------------------------------------------------------
    summaries = {}
    t0 = time.perf_counter()
    for seed in scenarios.SWEEP_SEEDS:
        sc = scenarios.uneven(seed)
        path = out / f"scenario4_seed{seed:02d}.csv"
        rust_run(exe, sc, path)
        summaries[seed] = evaluate.summarize(sc.plan(), Result.read_csv(path), mu)
    sweep_wall = time.perf_counter() - t0
    ok = sum(1 for s in summaries.values() if s["success"])
    allshifts = [x for s in summaries.values() for x in s["shifts"]]
    say()
    say(f"== scenario 4: scenario 2 for {len(summaries)} seeds (Rust master, {sweep_wall:.1f} s with analysis)")
    say(f"success rate: {ok}/{len(summaries)}")
    say(f"timing shifts over {len(allshifts)} landings: {fmt_shifts(allshifts)}")
    say(
        f"max |shift| {max(abs(x) for x in allshifts):.3f} s; total shift per run: min "
        f"{min(s['total_shift'] for s in summaries.values()):+.3f} s, max "
        f"{max(s['total_shift'] for s in summaries.values()):+.3f} s"
    )
    plots.sweep(summaries, plot_dir / "scenario4_sweep.png", f"Scenario 4: 20 terrain seeds, {ok}/20 succeed")
    summary.write_text("\n".join(lines) + "\n")
    say()
    say(f"CSV in {out}, plots in {plot_dir}, summary in {summary}")
    return 0 if (s2["success"] and s1["success"] and s5["success"] and ok == len(summaries)) else 1


def _after(res, t0):
    m = res.time > t0
    return Result({k: v[m] for k, v in res.columns.items()})


if __name__ == "__main__":
    exit_now(main())
