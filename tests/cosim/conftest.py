"""Fixtures for the closed-loop co-simulation tests (MultiContactCoM.fmu + RobotPlant.fmu).

The generator FMU must have been built (`cargo run --release -p fmu-build`, done by
.ci/test before pytest); the plant FMU is built here when missing (pythonfmu, < 1 s).
Scenario results are computed once per session and shared by the tests.
"""

import pytest

from mcc_cosim import master_fmpy, paths, scenarios

# This process loads pythonfmu binaries, and pythonfmu 0.7 can abort a process at exit
# (use-after-free in its exit-time finalizer): leave with pytest's status (mcc_cosim.exit).
from mcc_cosim.exit import pytest_sessionfinish, pytest_unconfigure  # noqa: F401
from mcc_cosim.testing import fmu_fixtures

generator_fmu, plant_fmu, fmus = fmu_fixtures(paths)


@pytest.fixture(scope="session")
def generator_friction(generator_fmu):
    """The generator FMU's default friction coefficient μ (the `friction` start value)."""
    from mcc_cosim.model import Fmu

    fmu = Fmu(generator_fmu)
    try:
        return float(fmu.var("friction").start)
    finally:
        fmu.cleanup()


def _scenario_run(make):
    """A session fixture: the scenario ``make()`` and its fmpy run, (scenario, result)."""

    @pytest.fixture(scope="session")
    def run(fmus):
        sc = make()
        return sc, master_fmpy.simulate(
            sc.stop, sc.gen_params(), sc.plant_params, step=scenarios.STEP, events=sc.events
        )

    return run


timing_run = _scenario_run(scenarios.timing)
uneven_run = _scenario_run(lambda: scenarios.uneven(seed=1))
online_run = _scenario_run(scenarios.online)
scurve_run = _scenario_run(lambda: scenarios.scurve(seed=1))
