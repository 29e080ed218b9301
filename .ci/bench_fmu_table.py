"""The timing/QP/FMI table of BENCHMARKS.md and the README (``.ci/bench-fmu``): criterion's
medians of ``benches/timing_qp_fmu.rs``, ``benches/qp.rs`` and ``benches/plan.rs`` and the
lines those benches print (worst-case doSteps, QP shares), with their targets, written
between <!-- bench2:begin --> and <!-- bench2:end -->.

    python3 .ci/bench_fmu_table.py CRITERION_DIR

Standard library only.
"""

import datetime
import json
import os
import platform
import re
import subprocess
import sys
from pathlib import Path

crit = sys.argv[1]


def median_us(group, name):
    p = os.path.join(crit, group, name, "new", "estimates.json")
    with open(p) as f:
        return json.load(f)["median"]["point_estimate"] / 1000.0


cpuinfo = Path("/proc/cpuinfo").read_text().splitlines()
cpu = next((line.split(":", 1)[1].strip() for line in cpuinfo if line.startswith("model name")), platform.processor())
rustc = subprocess.run(["rustc", "--version"], capture_output=True, text=True, check=False).stdout.strip()
lp = Path(crit, "timing_qp_fmu.load")
load = lp.read_text().split() if lp.exists() else ["?"]
v = {
    k: median_us(*k.split("/"))
    for k in [
        "timing/sensing_cycle",
        "timing/extension_cycle",
        "timing/extension_cycle_flat_height",
        "timing/extension_cycle_height_ramp",
        "timing/late_contact_walk_cycle",
        "fmi/do_step_one_cycle",
        "fmi/core_step_one_cycle",
        "fmi/walk_60s",
    ]
}
walk_s = v["fmi/walk_60s"] / 1e6


def read(name):
    p = Path(crit, name)
    return p.read_text() if p.exists() else ""


log, qlog = read("timing_qp_fmu.log"), read("qp.log")


def qp_share(walk):
    m = re.findall(walk + r": QP ran in (\d+) of (\d+) cycles \(([0-9.]+) %\)(?:, mean QP cycle ([0-9.]+) µs)?", log)
    if not m:
        return "?"
    share = f"{m[-1][2]} % of {int(m[-1][1]):,} cycles".replace(",", " ")
    return share + (f" (mean QP cycle {m[-1][3]} µs)" if m[-1][3] else "")


def ok(x):
    return "yes" if x else "**no**"


rows = [
    (
        "cycle with contact sensing, timing adjustment and swing references (F = 320, no QP)",
        v["timing/sensing_cycle"],
        "≤ 8 µs",
        v["timing/sensing_cycle"] <= 8,
    ),
    (
        "every cycle of the default walk with each landing 0.1 s late (Fig. 8 c): ordinary, extension and landing cycles, QP cycles excluded",
        v["timing/late_contact_walk_cycle"],
        "≤ 8 µs",
        v["timing/late_contact_walk_cycle"] <= 8,
    ),
    (
        "late-contact extension cycles alone (phase end moved by ΔT: window shifted; inside a CoM-height ramp also the stretched pendulums recomputed)",
        v["timing/extension_cycle"],
        "–",
        None,
    ),
    ("… of them on a flat CoM-height segment", v["timing/extension_cycle_flat_height"], "–", None),
    ("… of them inside a CoM-height ramp", v["timing/extension_cycle_height_ramp"], "–", None),
    (
        f"how often the QP runs: default walk with planned contacts {qp_share('planned_contact_walk')}; with each landing 0.1 s late {qp_share('late_contact_walk')}",
        None,
        "",
        None,
    ),
    ("`fmi2DoStep` of one control cycle through the C API", v["fmi/do_step_one_cycle"], "", None),
    ("core `Generator::step`, same inputs", v["fmi/core_step_one_cycle"], "", None),
]
out = [
    f"Measured {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC on {cpu} ({os.cpu_count()} cores), {rustc}, release build; load average before the run {' '.join(load)}.",
    "Regenerate with `.ci/bench-fmu` (runs `cargo bench --bench timing_qp_fmu` and `cargo bench --bench qp`).",
    "",
    "| what | median µs | target | met |",
    "|---|---:|---|---|",
]
for name, us, target, met in rows:
    cell = "" if us is None else f"{us:.2f}"
    out.append(f"| {name} | {cell} | {target} | {'' if met is None else ok(met)} |")
over = v["fmi/do_step_one_cycle"] - v["fmi/core_step_one_cycle"]
out.append(f"| fmi2DoStep overhead over the core step | {over:.2f} | ≤ 1 µs | {ok(over <= 1)} |")
out.append(
    f"| 60 s walk through the C API (12 000 doSteps of 5 ms, 24 inputs set and 6 outputs read per step) | {v['fmi/walk_60s']:.0f} | ≥ 1000× real time | {ok(60 / walk_s >= 1000)}: {60 / walk_s:.0f}× |"
)
# Worst case: every doStep of whole walks, timed one by one.
out += [
    "",
    "Every `fmi2DoStep` of three walks of the default plan (5 ms steps, 3 repetitions each, each doStep timed; targets: mean ≤ 5 µs, p99 ≤ 30 µs, max ≤ 100 µs):",
    "",
    "| run | doSteps | QP cycles | mean µs | p99 µs | max µs | met |",
    "|---|---:|---:|---:|---:|---:|---|",
]
names = {
    "planned": "contacts as planned (sensing off)",
    "late_0.1s": "every landing 0.1 s late",
    "no_contact_force": "no contact forces at all (every landing missed)",
}
for run, n, mean, p99, mx, share in re.findall(
    r"worst/(\S+): (\d+) doSteps, mean ([0-9.]+) us, p99 ([0-9.]+) us, max ([0-9.]+) us, QP in ([0-9.]+) %", log
):
    met = float(mean) <= 5 and float(p99) <= 30 and float(mx) <= 100
    out.append(
        f"| {names.get(run, run)} | {int(n):,} | {share} % | {float(mean):.2f} | {float(p99):.2f} | {float(mx):.1f} | {ok(met)} |".replace(
            ",", " "
        )
    )
# The QP alone.
out += [
    "",
    "Feasible-ZMP QP alone (`benches/qp.rs`: 240 consecutive 5 ms cycles of a desired ZMP sweeping beyond the support, each solve timed; warm = the previous cycle's active set, cold = a fresh distributor per solve, clarabel = the reference interior-point solver on the same problems):",
    "",
    "| case | solver | median µs | p95 µs | p99 µs | max µs | target | met |",
    "|---|---|---:|---:|---:|---:|---|---|",
]
targets = {
    ("2_soles", "warm"): ("median ≤ 3 µs", lambda md, p95, p99, mx: md <= 3),
    ("2_soles_2_hands", "warm"): ("median ≤ 5 µs, p95 ≤ 15 µs", lambda md, p95, p99, mx: md <= 5 and p95 <= 15),
    ("4_soles", "warm"): ("median ≤ 5 µs, p95 ≤ 15 µs", lambda md, p95, p99, mx: md <= 5 and p95 <= 15),
    ("2_soles_2_hands", "cold"): ("≤ 40 µs (p99)", lambda md, p95, p99, mx: p99 <= 40),
    ("4_soles", "cold"): ("≤ 40 µs (p99)", lambda md, p95, p99, mx: p99 <= 40),
}
for case, what, limbs, md, p95, p99, mx in re.findall(
    r"qp/(\S+)/(warm|cold|clarabel) \((\d) limbs, \d+ solves\): median ([0-9.]+) µs, p95 ([0-9.]+) µs, p99 ([0-9.]+) µs, max ([0-9.]+) µs",
    qlog,
):
    md, p95, p99, mx = map(float, (md, p95, p99, mx))
    t, check = targets.get((case, what), ("", None))
    out.append(
        f"| {case.replace('_', ' ')} ({limbs} limbs) | {what} | {md:.2f} | {p95:.2f} | {p99:.2f} | {mx:.1f} | {t} | {'' if check is None else ok(check(md, p95, p99, mx))} |"
    )
for line in re.findall(r"qp/\S+: active-set least-squares solves per QP: .*", qlog):
    out.append("")
    out.append(f"`{line}`")
# Plan loading and replanning.
out += [
    "",
    "Plan loading and replanning (`benches/plan.rs`, a biped walk of N phases; target: 10 000 phases ≤ 50 ms):",
    "",
    "| N phases | parse + validate TOML ms | the toml crate alone ms | `Generator::new` ms | `replan` ms |",
    "|---:|---:|---:|---:|---:|",
]


def pms(name, n):
    try:
        return f"{median_us('plan', name + '/' + str(n)) / 1000.0:.3f}"
    except OSError:
        return "–"


for n in (11, 101, 1001, 9999):
    out.append(f"| {n} | {pms('parse', n)} | {pms('toml_crate_alone', n)} | {pms('new', n)} | {pms('replan', n)} |")
text = "\n".join(out)
print(text)
b, e = "<!-- bench2:begin -->", "<!-- bench2:end -->"
# The same table stands in BENCHMARKS.md and in the README.
for path in ("BENCHMARKS.md", "README.md"):
    md = Path(path).read_text()
    if b in md:
        md = md[: md.index(b) + len(b)] + "\n" + text + "\n" + md[md.index(e) :]
    else:
        md += "\n" + b + "\n" + text + "\n" + e + "\n"
    Path(path).write_text(md)
