"""The Rust master (examples/rust_master/): same numbers as the fmpy loop, from the
connection table and from the SSP; clear errors."""

import os
import subprocess
import sys

import numpy as np
import pytest

from mcc_cosim import scenarios, ssp
from mcc_cosim.paths import REPO
from mcc_cosim.results import Result


@pytest.fixture(scope="module")
def master():
    exe = os.environ.get("RUST_MASTER")
    if not exe:
        subprocess.run(["cargo", "build", "--release", "-q", "--example", "rust_master"], cwd=REPO, check=True)
        target = os.environ.get("CARGO_TARGET_DIR", str(REPO / "target"))
        exe = os.path.join(target, "release", "examples", "rust_master")
    return exe


def run(master, *args, check=True):
    p = subprocess.run(
        [master, "--no-progress", "--python", sys.executable, *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        check=False,
    )
    if check:
        assert p.returncode == 0, p.stderr
    return p


def scenario_args(sc):
    out = ["--stop", repr(sc.stop)]
    for k, v in sc.plant_params.items():
        out += ["--set", f"plant.{k}={v}"]
    return out


def assert_same(res, ref):
    assert res.names() == ref.names()
    assert len(res) == len(ref)
    worst = max(float(np.max(np.abs(res[n] - ref[n]))) for n in ref.names())
    assert worst <= 1e-12, worst


def test_connection_table_run_equals_fmpy(master, uneven_run, tmp_path, fmus):
    sc, ref = uneven_run
    out = tmp_path / "rust.csv"
    p = run(master, *scenario_args(sc), "--out", str(out))
    assert "libpython" in p.stdout and "real-time factor" in p.stdout, p.stdout
    assert p.stderr == ""
    assert_same(Result.read_csv(out), ref)


def test_ssp_run_equals_fmpy(master, uneven_run, tmp_path, fmus):
    sc, ref = uneven_run
    path = ssp.build(tmp_path / "robot.ssp", sc.gen_params(), sc.plant_params, stop=sc.stop)
    out = tmp_path / "rust_ssp.csv"
    run(master, "--ssp", str(path), "--stop", repr(sc.stop), "--out", str(out))
    assert_same(Result.read_csv(out), ref)


def test_online_plan_parameter_from_the_command_line(master, timing_run, tmp_path, fmus):
    sc, ref = timing_run
    plan = tmp_path / "walk.toml"
    plan.write_text(sc.plan_text)
    out = tmp_path / "timing.csv"
    run(master, *scenario_args(sc), "--set", f"generator.plan={plan}", "--out", str(out))
    assert_same(Result.read_csv(out), ref)


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--plant", "/nonexistent/Plant.fmu"], "FMU /nonexistent/Plant.fmu does not exist"),
        (["--set", "plant.nosuch=1"], "no variable named `nosuch`"),
        (["--set", "plant.seed=1.5"], 'plant.seed = "1.5": not an integer'),
        (["--set", "plant.terrain=7"], "parameter `terrain` = 7: must be one of"),
        (["--set", "generator.plan=/nonexistent/plan.toml"], "cannot read plan file `/nonexistent/plan.toml`"),
        (["--set", "generator.com.x=1"], "generator.com.x is an output, not a parameter or input"),
        (["--step", "0"], "--step 0: must be a positive number"),
        (["--bogus"], 'unknown argument "--bogus"'),
    ],
)
def test_errors_name_the_cause(master, fmus, args, needle):
    p = run(master, "--stop", "0.01", "--out", "-", *args, check=False)
    assert p.returncode == 1
    assert needle in p.stderr, p.stderr


def test_missing_python_is_reported(master, fmus):
    p = subprocess.run(
        [master, "--no-progress", "--python", "/nonexistent/python3", "--stop", "0.01", "--out", "-"],
        capture_output=True,
        text=True,
        cwd=REPO,
        check=False,
        env={k: v for k, v in os.environ.items() if k != "PYTHON"},
    )
    assert p.returncode == 1
    assert "needs libpython" in p.stderr and "--python" in p.stderr, p.stderr


def test_bad_connection_table(master, fmus, tmp_path):
    bad = tmp_path / "c.csv"
    bad.write_text("from,to\n")
    p = run(master, "--connections", str(bad), "--stop", "0.01", "--out", "-", check=False)
    assert p.returncode == 1 and "the first line must be" in p.stderr, p.stderr
    bad.write_text("source,source_variable,target,target_variable,type\ngenerator,com.x,plant,com.y,Real\n")
    p = run(master, "--connections", str(bad), "--stop", "0.01", "--out", "-", check=False)
    assert p.returncode == 1
    assert "connection generator.com.x -> plant.com.y: the target is output, not an input" in p.stderr, p.stderr
    bad.write_text("source,source_variable,target,target_variable,type\ngenerator,com.q,plant,com.ref.x,Real\n")
    p = run(master, "--connections", str(bad), "--stop", "0.01", "--out", "-", check=False)
    assert p.returncode == 1 and "no variable named `com.q`" in p.stderr, p.stderr


def test_scenario_timing_is_known():
    # guards the argument builder above: every plant parameter of the scenarios is passed
    assert "steps" in scenarios.timing().plant_params
