"""Scenario 1 (paper Fig. 8, §III-C): biped walk; the floor is 2 cm higher under the first
right-foot landing and 2 cm lower under the first left-foot landing. The contacts come
from the plant's terrain; the generator must shorten / extend those single supports."""

import pytest

from mcc_cosim import analysis, scenarios

H = scenarios.STEP


@pytest.fixture(scope="module")
def run(timing_run):
    sc, res = timing_run
    return sc, sc.plan(), res


def shifts_by_phase(plan, res):
    return {j: s for j, _, s in analysis.timing_shifts(res, plan)}


def test_early_contact_shortens_the_single_support(run):
    sc, plan, res = run
    shift = shifts_by_phase(plan, res)[sc.notes["early_phase"]]
    expected = -sc.notes["expected_shift"]  # 2 cm higher at 0.2 m/s: 0.1 s early
    # The generator can only learn of the contact after it happened: the debounce
    # (contactDebounce = 2 cycles) and the two transfers of the loop delay it by <= 4 steps.
    assert expected - 1e-9 <= shift <= expected + 4 * H + 1e-9, shift
    assert -0.2 - 1e-9 <= shift < 0


def test_late_contact_extends_the_single_support(run):
    sc, plan, res = run
    shift = shifts_by_phase(plan, res)[sc.notes["late_phase"]]
    expected = sc.notes["expected_shift"]
    assert expected - 1e-9 <= shift <= expected + 4 * H + 1e-9, shift
    assert 0 < shift <= 0.2 + 1e-9


def test_flat_landings_are_on_time_within_the_detection_delay(run):
    sc, plan, res = run
    others = {
        j: s
        for j, s in shifts_by_phase(plan, res).items()
        if j not in (sc.notes["early_phase"], sc.notes["late_phase"])
    }
    assert len(others) == len(plan.landings()) - 2
    for j, s in others.items():
        assert 0 <= s <= 4 * H + 1e-9, (j, s)


def test_the_early_and_late_contacts_are_at_the_terrain_height(run):
    # every contact made where planned in x/y, none missed: tests/cosim/test_every_scenario.py
    _, plan, res = run
    heights = {x.phase: x.position[2] for x in analysis.landings(res, plan)}
    assert heights[1] == pytest.approx(scenarios.EARLY_DZ, abs=1e-12)
    assert heights[3] == pytest.approx(scenarios.LATE_DZ, abs=1e-12)


def test_com_is_continuous(run):
    _, _, res = run
    # |v| < 0.5 m/s and |a| < 5 m/s^2 for this walk: per 5 ms step at most 2.5 mm and
    # 0.025 m/s; a jump of the trajectory would exceed both.
    assert analysis.max_step_change(res, [f"generator.com.{a}" for a in "xyz"]) < 0.5 * H
    assert analysis.max_step_change(res, [f"generator.comVel.{a}" for a in "xyz"]) < 5.0 * H
    assert analysis.max_step_change(res, [f"plant.com.{a}" for a in "xyz"]) < 0.5 * H


def test_the_generator_reports_the_shifts_it_made(run):
    _, plan, res = run
    total = sum(s for _, _, s in analysis.timing_shifts(res, plan))
    assert res.gen("timingShift")[-1] == pytest.approx(total, abs=1e-9)


# No NaN, the QP, the ZMP in the support polygon, friction: tests/cosim/test_every_scenario.py
