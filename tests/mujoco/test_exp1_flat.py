"""Experiment 1: the bundled default plan (biped, waist drop 0.2 m, trot, biped) on a
flat floor with the MuJoCo plant, timing adjustment on."""

import numpy as np
import pytest

from mj_cosim import experiments as E


@pytest.fixture(scope="module")
def run(flat_run):
    sc, res, m = flat_run
    return sc, sc.plan(), res, m


def test_walks_the_whole_plan_without_falling(run):
    _, plan, res, m = run
    assert not m["fallen"] and m["error"] == ""
    assert m["finished"] and int(res.gen("phase")[-1]) == len(plan.phases) - 1
    assert m["contacts_made"] == m["contacts_planned"] == len(plan.landings())
    assert m["missed"] == 0 and m["qp_failures"] == 0
    assert m["goal_error"] < 0.01
    assert m["tilt_max_deg"] < 1.0  # measured 0.47 deg


def test_com_tracks_the_generator(run):
    _, _, _, m = run
    # the probe's bound; measured max 3.2 mm, rms 1.2 mm (x/y)
    assert m["com_err_xy_max"] < 0.005
    assert m["com_err_xy_rms"] < 0.002


def test_zmp_of_the_measured_wrenches_inside_the_support_polygon(run):
    _, plan, res, m = run
    outside, _ = E.measured_zmp_outside(res, plan)
    assert outside < 1e-3  # measured 0.34 mm (contact points on the sole's edges)
    assert m["cop_margin_min"] > -1e-3


def test_the_plant_stays_on_the_floor_and_the_plan_height(run):
    """The plant's own numbers: measured limb heights at the landings and its CoM height
    at the plan's waypoints."""
    _, plan, res, _ = run
    lh = E.landed_heights(res, plan)
    assert len(lh) == len(plan.landings())
    assert max(abs(z) for _, _, _, z in lh) < 3e-3
    assert max(abs(p) for _, _, p in E.com_height_errors(res, plan)) < 3e-3


def test_landed_heights_and_generator_com_height_within_3mm(run):
    """Issue 13: landed contact heights within +-3 mm of the floor, CoM height within
    +-3 mm of the plan. Needs the generator's measured-position inputs (change (b))."""
    _, plan, res, _ = run
    landed = np.array([zg for _, _, zg, _ in E.landed_heights(res, plan)])
    com = np.array([g for _, g, _ in E.com_height_errors(res, plan)])
    ok = np.max(np.abs(landed)) <= 3e-3 and np.max(np.abs(com)) <= 3e-3
    if not ok and not res.meta["measured_positions"]:
        pytest.xfail(
            f"needs the generator inputs <limb>.measured.position.* (issue 13 (b)): landed contact heights "
            f"{1000 * landed.min():+.1f} .. {1000 * landed.max():+.1f} mm, generator CoM height - plan "
            f"{1000 * com.min():+.1f} .. {1000 * com.max():+.1f} mm"
        )
    assert ok, (landed, com)
