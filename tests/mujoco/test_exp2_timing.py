"""Experiment 2 (paper §III-C, §IV): single mis-timed contacts. With timing adjustment the
robot keeps its balance; without it the plant punishes the early and the late contact."""

import pytest
from conftest import simulate

from mj_cosim import experiments as E


def ratio(a, b):
    return a / b


def test_scenario1_with_adjustment_keeps_balance(timing_runs):
    _, _, on = timing_runs[True]
    assert not on["fallen"] and on["error"] == "" and on["finished"]
    assert on["tilt_max_deg"] < 2.0 and on["com_err_xy_max"] < 0.01
    # the phases really moved: early by about dz / landing speed, late likewise
    assert -0.1 - 1e-9 <= on["early_shift"] <= -0.1 + 0.04
    assert 0.1 - 1e-9 <= on["late_shift"] <= 0.1 + 0.04


def test_scenario1_without_adjustment_is_punished(timing_runs):
    _, _, on = timing_runs[True]
    _, _, off = timing_runs[False]
    assert off["error"] == ""
    assert ratio(off["tilt_max_deg"], on["tilt_max_deg"]) >= 3.0
    assert ratio(off["com_err_xy_max"], on["com_err_xy_max"]) >= 3.0
    # measured: the robot falls (30 deg tilt at 4.4 s, after the late contact)
    assert off["fallen"]
    # the early foot before its planned landing: the reference force is still 0 while the
    # position-controlled foot pushes into the block. The peak is the same in both modes
    # (measured about 660 N: with adjustment it is the landing impact in the ~20 ms until
    # the contact is detected; without it the foot lifts the robot instead of pushing
    # harder), so it is not asserted; the force lasts until the planned landing
    # without adjustment: the impulse tells the modes apart (measured 11 vs 62 N.s).
    assert ratio(off["early_impulse_before_plan"], on["early_impulse_before_plan"]) >= 3.0


@pytest.fixture(scope="module")
def single_steps(fmus):
    out = {}
    for dz in E.SINGLE_STEP_HEIGHTS:
        for sensing in (True, False):
            sc = E.single_step(dz, sensing)
            out[(dz, sensing)] = simulate(sc)[1]
    return out


@pytest.mark.parametrize("dz", E.SINGLE_STEP_HEIGHTS)
def test_one_mis_timed_contact(single_steps, dz):
    on, off = single_steps[(dz, True)], single_steps[(dz, False)]
    assert not on["fallen"] and on["error"] == "" and off["error"] == ""
    assert on["tilt_max_deg"] < 2.0 and on["com_err_xy_max"] < 0.01
    assert ratio(off["tilt_max_deg"], on["tilt_max_deg"]) >= 3.0
    assert ratio(off["com_err_xy_max"], on["com_err_xy_max"]) >= 3.0
    shift = on["early_shift"] if dz > 0 else on["late_shift"]
    expected = -dz / 0.2  # the generator's landing speed
    # the detection lags the reference's arrival at the surface: contactDebounce (2
    # cycles) and the loop's two exchanges, plus the foot's own lag behind its
    # reference (the torso sits a few mm off its target): measured 0.02 .. 0.03 s
    assert expected - 1e-9 <= shift <= expected + 0.04, shift
    if dz > 0:
        assert ratio(off["early_impulse_before_plan"], on["early_impulse_before_plan"]) >= 3.0
