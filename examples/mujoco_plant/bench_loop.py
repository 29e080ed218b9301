"""Speed of the coupled loop (MultiContactCoM.fmu + MujocoPlant.fmu, the fmpy master of
``mj_cosim.master``): experiment 1 (the default plan on a flat floor, 30 s) ``--runs``
times in this process; per communication step (5 ms: both doSteps, reads and writes) the
wall time's mean, p99 and max, the real-time factor from wall and from CPU time, and the
machine's load. A measurement to report, not a test.

    python examples/mujoco_plant/bench_loop.py [--runs 3]
"""

import argparse
import datetime
import os
import platform
from pathlib import Path

import numpy as np

from mcc_cosim.exit import exit_now
from mj_cosim import experiments, master


def cpu_name():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args(argv)
    sc = experiments.flat()
    load0 = os.getloadavg()
    steps, rtf_wall, rtf_cpu = [], [], []
    for _ in range(a.runs):
        res = master.simulate(sc.stop, sc.gen_params(), sc.plant_params, note=None)
        m = res.meta
        steps.append(m["step_wall"])
        rtf_wall.append(m["simulated"] / m["wall_loop"])
        rtf_cpu.append(m["simulated"] / m["cpu_loop"])
    dt = np.concatenate(steps) * 1e6
    h = sc.stop / len(steps[0]) * 1e6
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    print(
        f"Measured {now} on {cpu_name()} ({os.cpu_count()} cores), Python {platform.python_version()}, "
        f"load average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, after "
        f"{' '.join(f'{v:.2f}' for v in os.getloadavg())}; `python examples/mujoco_plant/bench_loop.py "
        f"--runs {a.runs}`"
    )
    print(f"| coupled loop, {a.runs} x {sc.stop:.0f} s, {len(dt)} steps of {h / 1000:.0f} ms | mean | p99 | max |")
    print("|---|---:|---:|---:|")
    print(f"| wall time per step [us] | {dt.mean():.0f} | {np.percentile(dt, 99):.0f} | {dt.max():.0f} |")
    print(
        f"| real-time factor (wall) | {h / dt.mean():.1f}x | {h / np.percentile(dt, 99):.1f}x | {h / dt.max():.1f}x |"
    )
    print(f"| real-time factor of a run, wall / CPU time | {np.mean(rtf_wall):.1f}x / {np.mean(rtf_cpu):.1f}x | | |")
    return 0


if __name__ == "__main__":
    exit_now(main())
