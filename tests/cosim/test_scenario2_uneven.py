"""Scenario 2 (paper §IV-B): the default plan (biped walk, waist lowered 0.2 m, quadruped
trot, back to biped) on seeded random 1 cm blocks, closed loop through fmpy."""

import numpy as np
import pytest

from mcc_cosim import analysis
from mcc_cosim import plan as plan_mod


@pytest.fixture(scope="module")
def run(uneven_run):
    sc, res = uneven_run
    return sc, sc.plan(), res


# Every planned contact made, none missed: tests/cosim/test_every_scenario.py


def test_the_blocks_make_the_timing_move(run):
    """A phase ends when its last landing limb touches: 1 cm early (0.05 s at 0.2 m/s) when
    every landing limb meets a block, on time when one meets the floor; plus the
    <= 4-step detection delay. The terrain, not a script, drives the timing."""
    _, plan, res = run
    lands = {(x.phase, x.limb): x for x in analysis.landings(res, plan)}
    shifts = analysis.timing_shifts(res, plan)
    assert len(shifts) == len({j for j, _ in plan.landings()})
    kinds = {"block": 0, "floor": 0}
    for j, limbs, s in shifts:
        heights = [lands[(j, lb)].position[2] for lb in limbs]
        assert all(h == pytest.approx(0.0, abs=1e-12) or h == pytest.approx(0.01, abs=1e-12) for h in heights)
        if min(heights) > 0.005:
            kinds["block"] += 1
            assert -0.05 - 1e-9 <= s <= -0.05 + 4 * 0.005 + 1e-9, (j, limbs, s)
        else:
            kinds["floor"] += 1
            assert -1e-9 <= s <= 4 * 0.005 + 1e-9, (j, limbs, s)
    assert kinds["block"] > 0 and kinds["floor"] > 0, kinds


def test_timing_shifts_within_the_margin(run):
    _, plan, res = run
    for j, limbs, s in analysis.timing_shifts(res, plan):
        assert -0.2 - 1e-9 <= s <= 0.2 + 1e-9, (j, limbs, s)


def test_final_com_reaches_the_goal(run):
    _, plan, res = run
    last = plan.phases[-1]
    feet = [c.position for c in last.contacts.values()]
    goal_xy = np.mean([p[:2] for p in feet], axis=0)
    # the generator corrects the CoM height by the landing heights (ratio 0.5 / 0.5)
    ground = np.mean([res.plant(f"{plan_mod.FMI[limb]}.position.z")[-1] for limb in last.contacts])
    height = [p.com_height for p in plan.phases if p.com_height is not None][-1]
    goal = np.array([goal_xy[0], goal_xy[1], height + ground])
    com = np.array([res.plant(f"com.{a}")[-1] for a in "xyz"])
    assert np.linalg.norm(com - goal) < 0.05, (com, goal)


# No NaN, the QP, the ZMP in the support polygon, friction: tests/cosim/test_every_scenario.py
