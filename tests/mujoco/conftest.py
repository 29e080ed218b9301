"""Fixtures for the MuJoCo plant tests (issue 13): MultiContactCoM.fmu + MujocoPlant.fmu.

The generator FMU must have been built (`cargo run --release -p fmu-build`); the plant FMU
is built here when missing (pythonfmu, about a second). The runs the tests share are
computed once per session.
"""

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples" / "mujoco_plant"))
sys.path.insert(0, str(REPO / "examples" / "plant"))
sys.path.insert(0, str(REPO / "examples" / "cosim"))

from mcc_cosim.exit import exit_now
from mj_cosim import experiments, master, paths

_STATUS = {}


def pytest_sessionfinish(session, exitstatus):
    _STATUS["code"] = int(exitstatus)


def pytest_unconfigure(config):
    # pythonfmu 0.7 can abort a process at exit (see examples/cosim/mcc_cosim/exit.py).
    if "code" in _STATUS:
        exit_now(_STATUS["code"])


@pytest.fixture(scope="session")
def generator_fmu():
    return paths.generator_fmu()


@pytest.fixture(scope="session")
def plant_fmu():
    if not paths.PLANT_FMU.is_file():
        import build_mujoco_plant

        build_mujoco_plant.build(paths.PLANT_FMU)
    return paths.PLANT_FMU


@pytest.fixture(scope="session")
def fmus(generator_fmu, plant_fmu):
    return generator_fmu, plant_fmu


def simulate(sc):
    res = master.simulate(sc.stop, sc.gen_params(), sc.plant_params, note=None)
    return res, experiments.metrics(sc, res)


@pytest.fixture(scope="session")
def flat_run(fmus):
    sc = experiments.flat(True)
    return (sc, *simulate(sc))


@pytest.fixture(scope="session")
def timing_runs(fmus):
    out = {}
    for sensing in (True, False):
        sc = experiments.timing(sensing)
        out[sensing] = (sc, *simulate(sc))
    return out
