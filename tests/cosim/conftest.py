"""Fixtures for the closed-loop co-simulation tests (MultiContactCoM.fmu + RobotPlant.fmu).

The generator FMU must have been built (`cargo run --release -p fmu-build`, done by
.ci/test before pytest); the plant FMU is built here when missing (pythonfmu, < 1 s).
Scenario results are computed once per session and shared by the tests.
"""

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "examples" / "cosim"))
sys.path.insert(0, str(REPO / "examples" / "plant"))

from mcc_cosim import master_fmpy, paths, scenarios  # noqa: E402
from mcc_cosim.exit import exit_now  # noqa: E402

_STATUS = {}


def pytest_sessionfinish(session, exitstatus):
    _STATUS["code"] = int(exitstatus)


def pytest_unconfigure(config):
    # This process has loaded pythonfmu binaries; pythonfmu 0.7 can abort a process at
    # exit (use-after-free in its exit-time finalizer, see mcc_cosim/exit.py). pytest has
    # printed its summary by now: leave with its exit status, skipping the C exit handlers.
    if "code" in _STATUS:
        exit_now(_STATUS["code"])


@pytest.fixture(scope="session")
def generator_fmu():
    return paths.generator_fmu()


@pytest.fixture(scope="session")
def generator_friction(generator_fmu):
    """The generator FMU's default friction coefficient μ (the `friction` start value)."""
    from mcc_cosim.model import Fmu

    fmu = Fmu(generator_fmu)
    try:
        return float(fmu.var("friction").start)
    finally:
        fmu.cleanup()


@pytest.fixture(scope="session")
def plant_fmu():
    if not paths.PLANT_FMU.is_file():
        import build_plant

        build_plant.build(paths.PLANT_FMU)
    return paths.PLANT_FMU


@pytest.fixture(scope="session")
def fmus(generator_fmu, plant_fmu):
    return generator_fmu, plant_fmu


def _run(scenario):
    return master_fmpy.simulate(scenario.stop, scenario.gen_params(), scenario.plant_params,
                                step=scenarios.STEP, events=scenario.events)


@pytest.fixture(scope="session")
def timing_run(fmus):
    sc = scenarios.timing()
    return sc, _run(sc)


@pytest.fixture(scope="session")
def uneven_run(fmus):
    sc = scenarios.uneven(seed=1)
    return sc, _run(sc)


@pytest.fixture(scope="session")
def online_run(fmus):
    sc = scenarios.online()
    return sc, _run(sc)


@pytest.fixture(scope="session")
def scurve_run(fmus):
    sc = scenarios.scurve(seed=1)
    return sc, _run(sc)
