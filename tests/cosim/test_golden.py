"""Golden co-simulation results: the §IV scenarios through the Rust master (scenarios 1, 2
and three seeds of 4) and through the fmpy loop (scenarios 3 and 5, whose online events and
velocity commands only the Python masters drive), pinned bit for bit as SHA-256 of the CSV (every value in shortest
round-trip form), so that a refactoring can prove it changed nothing (issue 9).

A deliberate behaviour change regenerates tests/golden/cosim.txt with
``GOLDEN_BLESS=1 .venv/bin/python -m pytest tests/cosim/test_golden.py`` and says why in
its commit.
"""

import hashlib
import os

from test_rust_master import master, run, scenario_args  # noqa: F401  (fixture)

from mcc_cosim import master_fmpy, scenarios
from mcc_cosim.paths import REPO

GOLDEN = REPO / "tests" / "golden" / "cosim.txt"


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _rust(master, sc, out):  # noqa: F811
    run(master, *scenario_args(sc), "--out", str(out))
    return _sha(out)


def test_scenarios_are_unchanged(master, fmus, tmp_path):  # noqa: F811
    got = {}
    got["scenario1_timing_rust"] = _rust(master, scenarios.timing(), tmp_path / "s1.csv")
    got["scenario2_uneven_seed1_rust"] = _rust(master, scenarios.uneven(1), tmp_path / "s2.csv")
    for seed in (2, 3, 4):
        got[f"scenario4_uneven_seed{seed}_rust"] = _rust(master, scenarios.uneven(seed), tmp_path / f"s4_{seed}.csv")
    sc = scenarios.online()
    res = master_fmpy.simulate(sc.stop, sc.gen_params(), sc.plant_params, step=scenarios.STEP, events=sc.events)
    res.write_csv(tmp_path / "s3.csv")
    got["scenario3_online_fmpy"] = _sha(tmp_path / "s3.csv")
    sc = scenarios.scurve(1)
    res = master_fmpy.simulate(sc.stop, sc.gen_params(), sc.plant_params, step=scenarios.STEP, events=sc.events)
    res.write_csv(tmp_path / "s5.csv")
    got["scenario5_scurve_fmpy"] = _sha(tmp_path / "s5.csv")
    text = "".join(f"{k} {v}\n" for k, v in got.items())
    if os.environ.get("GOLDEN_BLESS"):
        GOLDEN.write_text(text)
        return
    want = dict(line.split() for line in GOLDEN.read_text().splitlines())
    assert want == got
