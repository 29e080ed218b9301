"""What holds in every closed-loop scenario through fmpy (1 timing, 2 uneven, 3 online
changes, 5 S-curve by commands), in every cycle: no NaN, the QP never fails, the ZMP of the
measured wrenches and every loaded limb's CoP inside the support polygon (never airborne),
the measured forces inside the friction pyramids and no slip."""

import math

import numpy as np
import pytest

from mcc_cosim import analysis


@pytest.fixture(scope="module", params=["timing_run", "uneven_run", "online_run", "scurve_run"])
def run(request):
    return request.getfixturevalue(request.param)


@pytest.mark.parametrize("name", ["timing_run", "uneven_run"])
def test_every_planned_contact_is_made_where_planned_and_none_missed(request, name):
    """Scenarios 1 and 2 walk their plan to its end (3 and 5 change or generate theirs)."""
    sc, res = request.getfixturevalue(name)
    plan = sc.plan()
    lands = analysis.landings(res, plan)
    assert [(x.phase, x.limb) for x in lands] == plan.landings()
    for x in lands:
        assert x.touching and x.detected, x
        # landed where planned in x/y (in z at the terrain height)
        assert math.hypot(x.position[0] - x.planned[0], x.position[1] - x.planned[1]) < 1e-9, x
    assert res.gen("missedContacts")[-1] == 0
    assert int(res.gen("phase")[-1]) == len(plan.phases) - 1


def test_no_nan_and_the_qp_never_fails(run):
    _, res = run
    assert analysis.nan_columns(res) == []
    assert np.all(res.gen("qpStatus") < 2)


def test_zmp_inside_the_support_polygon_every_cycle(run):
    sc, res = run
    # the soles and finger polygons are the default plan's in every scenario (scenario 3's
    # new plan too)
    z = analysis.zmp_check(res, sc.plan().vertices)
    assert z.airborne == 0
    assert z.max_outside <= 1e-6, z
    assert z.max_cop_outside <= 1e-6, z


def test_forces_inside_the_friction_pyramids(run, generator_friction):
    _, res = run
    excess, loaded = analysis.friction_excess(res, generator_friction)
    assert loaded > len(res)  # at least one loaded limb per cycle
    assert excess <= 1e-9, excess
    assert res.plant("slips")[-1] == 0
