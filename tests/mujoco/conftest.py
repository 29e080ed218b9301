"""Fixtures for the MuJoCo plant tests (issue 13): MultiContactCoM.fmu + MujocoPlant.fmu.

The generator FMU must have been built (`cargo run --release -p fmu-build`); the plant FMU
is built here when missing (pythonfmu, about a second). The runs the tests share are
computed once per session.
"""

import pytest

# pythonfmu 0.7 can abort a process at exit: leave with pytest's status (mcc_cosim.exit).
from mcc_cosim.exit import pytest_sessionfinish, pytest_unconfigure  # noqa: F401
from mcc_cosim.testing import fmu_fixtures
from mj_cosim import experiments, master, paths

generator_fmu, plant_fmu, fmus = fmu_fixtures(paths)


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
