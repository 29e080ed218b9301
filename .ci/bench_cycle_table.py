"""The control-cycle table of BENCHMARKS.md and the README (``.ci/bench``): criterion's
medians of ``cargo bench --bench cycle`` per method and F, their ratios and the targets,
written between <!-- bench:begin --> and <!-- bench:end -->.

Reads ``$BENCH_CRIT`` (criterion's folder), ``$BENCH_LOG`` (the bench run's output) and the
run's conditions ``$BENCH_DATE``, ``$BENCH_CPU``, ``$BENCH_NPROC``, ``$BENCH_RUSTC``,
``$BENCH_LOAD``, ``$BENCH_BUSY`` (set by ``.ci/bench``). Standard library only.
"""

import glob
import json
import os
import re
import sys

crit = os.environ["BENCH_CRIT"]
methods = ["generator", "long_term", "product_form", "preview_control", "mpc_clarabel"]
fs = [40, 80, 160, 320, 640, 1280]

# method -> F -> (median ns, lower ns, upper ns)
res = {m: {} for m in methods}
for bj in glob.glob(os.path.join(crit, "cycle_*", "*", "new", "benchmark.json")):
    with open(bj) as fh:
        b = json.load(fh)
    group = b.get("group_id", "")
    if not group.startswith("cycle/"):
        continue
    m = group.split("/", 1)[1]
    if m not in res:
        continue
    with open(os.path.join(os.path.dirname(bj), "estimates.json")) as fh:
        # The median of the samples: robust against other jobs on this shared machine.
        e = json.load(fh)["median"]
    ci = e["confidence_interval"]
    res[m][int(b["value_str"])] = (e["point_estimate"], ci["lower_bound"], ci["upper_bound"])

if not any(res.values()):
    sys.exit(f"no criterion results under {crit}/cycle_*: run `cargo bench --bench cycle` first")


def us(ns):
    v = ns / 1000.0
    if v >= 1000:
        return f"{v:,.0f}".replace(",", " ")
    if v >= 100:
        return f"{v:.0f}"
    if v >= 10:
        return f"{v:.1f}"
    return f"{v:.2f}"


def get(m, f):
    return res[m].get(f, (None,))[0]


skipped = []  # log lines of the MPC probe
skipped_f = {}  # F -> seconds of the probe cycle
qp_share = {}  # F -> share of the walk's cycles that ran the feasible-ZMP QP [%]
try:
    with open(os.environ["BENCH_LOG"]) as fh:
        for line in fh:
            mt = re.match(r"^mpc_clarabel/(\d+): one cycle took ([0-9.]+) s .*skipped", line)
            if mt:
                skipped.append(line.strip())
                skipped_f[int(mt.group(1))] = float(mt.group(2))
            mq = re.match(r"^generator/(\d+): QP ran in \d+ of \d+ cycles \(([0-9.]+) %\)", line)
            if mq:
                qp_share[int(mq.group(1))] = mq.group(2)
except OSError:
    pass

out = []
out.append(
    f"Measured {os.environ['BENCH_DATE']} on {os.environ['BENCH_CPU'] or 'unknown CPU'} "
    f"({os.environ['BENCH_NPROC']} cores), {os.environ['BENCH_RUSTC']}, release build; "
    f"load average before the run: {os.environ['BENCH_LOAD']}; busy cores during the run "
    f"(build included): {os.environ['BENCH_BUSY']}, of which the benchmark keeps one busy."
)
try:
    busy = float(os.environ["BENCH_BUSY"].split()[0])
except (ValueError, IndexError):
    busy = None
if busy is not None and busy > 1.2:
    out.append("")
    out.append(
        f"**Warning: other jobs ran during this run ({busy:.2f} busy cores); on this 2-core machine "
        "that can slow every column, the MPC most. Rerun `.ci/bench` on an idle machine.**"
    )
    out.append("")
out.append("Regenerate with `.ci/bench` (runs `cargo bench --bench cycle` and rewrites this table).")
out.append("")
out.append("Time per control cycle in µs (criterion median over the samples; both horizontal axes in every column):")
out.append("")
out.append("| F | " + " | ".join(f"`{m}`" for m in methods) + " |")
out.append("|---:|" + "---:|" * len(methods))
for f in fs:
    cells = []
    for m in methods:
        v = get(m, f)
        if v is None:
            if m == "mpc_clarabel" and f in skipped_f:
                cells.append(f"skipped ({skipped_f[f]:.1f} s)")
            elif m == "mpc_clarabel" and f > 640:
                cells.append("not run")
            else:
                cells.append("–")
        else:
            cells.append(us(v))
    out.append(f"| {f} | " + " | ".join(cells) + " |")
out.append("")
out.append("Ratios:")
out.append("")
out.append("| ratio | " + " | ".join(f"`{m}`" for m in methods) + " |")
out.append("|---|" + "---:|" * len(methods))
for a, b in [(640, 320), (1280, 640), (320, 160)]:
    cells = []
    for m in methods:
        x, y = get(m, a), get(m, b)
        cells.append("–" if x is None or y is None else f"{x / y:.2f}")
    out.append(f"| time({a}) / time({b}) | " + " | ".join(cells) + " |")
out.append("")


def check(name, value, ok, fmt):
    if value is None:
        return f"| {name} | not measured | – |"
    return f"| {name} | {fmt(value)} | {'met' if ok(value) else '**missed**'} |"


g320, g640 = get("generator", 320), get("generator", 640)
m320 = get("mpc_clarabel", 320)
l320, p320 = get("long_term", 320), get("product_form", 320)
out.append("| target | measured | |")
out.append("|---|---:|---|")
out.append(check("`generator` at F = 320 ≤ 6 µs", g320, lambda v: v <= 6000.0, lambda v: f"{v / 1000:.2f} µs"))
r = None if g320 is None or g640 is None else g640 / g320
out.append(check("`generator` time(640) / time(320) ≤ 2.2", r, lambda v: v <= 2.2, lambda v: f"{v:.2f}"))
r = None if g320 is None or m320 is None else m320 / g320
out.append(
    check(
        "`mpc_clarabel`(320) / `generator`(320) ≥ 50", r, lambda v: v >= 50.0, lambda v: f"{v:,.0f}×".replace(",", " ")
    )
)
r = None if l320 is None or p320 is None else p320 / l320
out.append(check("`product_form`(320) / `long_term`(320) (ours faster)", r, lambda v: v > 1.0, lambda v: f"{v:.2f}×"))
if qp_share:
    out.append("")
    out.append(
        "Share of the bundled walk's cycles in which `generator` ran the feasible-ZMP QP: "
        + ", ".join(f"F = {f}: {qp_share[f]} %" for f in sorted(qp_share))
        + "."
    )
if skipped:
    out.append("")
    for s in skipped:
        out.append(f"Skipped: `{s}` (one MPC cycle must take < 2 s to be benchmarked; F = 1280 is not attempted).")

table = "\n".join(out)
print()
print(table)

begin, end = "<!-- bench:begin -->", "<!-- bench:end -->"
# The same table stands in BENCHMARKS.md and in the README.
for path in ("BENCHMARKS.md", "README.md"):
    try:
        with open(path) as fh:
            doc = fh.read()
    except FileNotFoundError:
        doc = f"# Benchmarks\n\n{begin}\n{end}\n"
    if begin not in doc or end not in doc:
        doc = doc.rstrip("\n") + f"\n\n{begin}\n{end}\n"
    pre, rest = doc.split(begin, 1)
    _, post = rest.split(end, 1)
    with open(path, "w") as fh:
        fh.write(pre + begin + "\n" + table + "\n" + end + post)
    print(f"\nwrote {path}")
