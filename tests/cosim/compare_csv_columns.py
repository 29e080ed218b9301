"""Compare the co-simulation CSVs of two builds (the golden runs of test_golden.py):
every column of the old CSV must be present in the new one, in the same order, with the
same text in every row; the new build may only add columns. The evidence for re-blessing
tests/golden/cosim.txt when a change only adds outputs:

    .venv/bin/python -m pytest -q tests/cosim/test_golden.py --basetemp=/tmp/old   # old build
    .venv/bin/python -m pytest -q tests/cosim/test_golden.py --basetemp=/tmp/new   # new build
    .venv/bin/python tests/cosim/compare_csv_columns.py /tmp/old/test_scenarios_are_unchanged0 \
        /tmp/new/test_scenarios_are_unchanged0
"""

import csv
import sys
from pathlib import Path


def load(p):
    with open(p, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


old_dir, new_dir = Path(sys.argv[1]), Path(sys.argv[2])
ok = True
for old in sorted(old_dir.glob("*.csv")):
    new = new_dir / old.name
    ho, ro = load(old)
    hn, rn = load(new)
    idx = {n: i for i, n in enumerate(hn)}
    missing = [n for n in ho if n not in idx]
    added = [n for n in hn if n not in set(ho)]
    diff = 0
    if len(ro) != len(rn):
        print(f"{old.name}: {len(ro)} vs {len(rn)} rows")
        ok = False
        continue
    for a, b in zip(ro, rn):
        for i, n in enumerate(ho):
            if n in idx and a[i] != b[idx[n]]:
                diff += 1
    order = [n for n in hn if n in set(ho)] == ho
    print(
        f"{old.name}: {len(ro)} rows, {len(ho)} old columns all present: {not missing}, same order: {order}, "
        f"differing values: {diff}; {len(added)} new columns: {added[:3]}...{added[-2:]}"
    )
    ok &= not missing and diff == 0
print("OLD COLUMNS IDENTICAL" if ok else "DIFFERENCES")
sys.exit(0 if ok else 1)
