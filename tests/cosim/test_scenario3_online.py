"""Scenario 3: during scenario 1 the master changes the next landing position and the
next phase's duration through the generator's modification inputs, then swaps in a new
plan through the `plan` parameter (text built from the stance at that instant)."""

import math

import numpy as np
import pytest

from mcc_cosim import analysis, scenarios
from mcc_cosim import plan as plan_mod

H = scenarios.STEP


@pytest.fixture(scope="module")
def run(online_run):
    sc, res = online_run
    ch = sc.notes["changes"]
    assert [e[0] for e in ch.log] == ["modify", "swap"], ch.log
    return sc, sc.plan(), res, ch


def first_touch(res, limb, t_from):
    """(time, x, y, z) of the first touch-down of `limb` (plant) after t_from."""
    t = res.time
    tc = res.plant(f"{limb}.touching") > 0.5
    for k in range(1, len(t)):
        if t[k] > t_from and tc[k] and not tc[k - 1]:
            return t[k], tuple(res.plant(f"{limb}.position.{a}")[k] for a in "xyz")
    raise AssertionError(f"{limb} never touched down after {t_from}")


def test_next_landing_moved_by_the_offset(run):
    _, plan, res, ch = run
    _, t_mod, phase = ch.log[0]
    # phase 5 is the single support in which the right foot swings to x = 0.75
    assert phase == 5 and "right_foot" not in plan.phases[5].contacts
    planned = plan.phases[6].contacts["right_foot"].position
    _, pos = first_touch(res, "rightFoot", t_mod)
    assert pos[0] == pytest.approx(planned[0] + ch.offset[0], abs=1e-9)
    assert pos[1] == pytest.approx(planned[1] + ch.offset[1], abs=1e-9)


def test_next_phase_duration_changed(run):
    _, plan, res, ch = run
    spans = {s.phase: s for s in analysis.phase_spans(res, t_to=ch.log[1][1])}
    # phase 6 (double support, no landing at its end: not timing-adjusted) follows phase 5
    assert spans[6].duration == pytest.approx(plan.phases[6].duration + ch.duration_change, abs=0.5 * H)
    # and the later phases of the old plan keep their durations (within the detection delay)
    assert spans[7].duration - plan.phases[7].duration == pytest.approx(0.0, abs=4 * H + 1e-9)


def test_new_plan_is_executed(run):
    _, _, res, ch = run
    t_swap = ch.log[1][1]
    new = plan_mod.parse(ch.new_plan_text)
    after = analysis.phase_spans(res, t_from=t_swap + 0.5 * H)
    assert [s.phase for s in after] == list(range(len(new.phases)))
    # its first phase starts from the stance the master read
    left, right = ch.stance
    assert new.phases[0].contacts["left_foot"].position == pytest.approx(left)
    assert new.phases[0].contacts["right_foot"].position == pytest.approx(right)
    lands = analysis.landings(res, new, t_from=t_swap + 0.5 * H)
    assert [(x.phase, x.limb) for x in lands] == new.landings()
    for x in lands:
        assert x.touching and x.detected
        assert math.hypot(x.position[0] - x.planned[0], x.position[1] - x.planned[1]) < 1e-9, x
    feet = [c.position for c in new.phases[-1].contacts.values()]
    goal = np.mean([p[:2] for p in feet], axis=0)
    com = np.array([res.plant("com.x")[-1], res.plant("com.y")[-1]])
    assert np.linalg.norm(com - goal) < 0.01
    assert res.gen("missedContacts")[-1] == 0


def test_continuity_across_the_changes(run):
    _, _, res, ch = run
    t = res.time
    steady = max(analysis.max_step_change(res, [f"generator.com.{a}"]) for a in "xyz")
    for _, te, _ in ch.log:
        k = int(np.searchsorted(t, te))
        w = slice(max(k - 2, 1), k + 3)
        for a in "xyz":
            for name, bound in ((f"generator.com.{a}", 0.5 * H), (f"generator.comVel.{a}", 5.0 * H)):
                jump = np.max(np.abs(np.diff(res[name][w])))
                assert jump < bound, (te, name, jump)
    assert steady < 0.5 * H
    # no NaN and the ZMP in the support polygon across the changes, in every cycle:
    # tests/cosim/test_every_scenario.py
