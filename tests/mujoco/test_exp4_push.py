"""Experiment 4: lateral pushes (0.1 s) in the middle of the first left-foot single support
of the scenario-1 walk on a flat floor: a small impulse is survived, a large one fells the
robot, with timing adjustment on and off. The largest impulse survived is measured by the
push sweep (``run_experiments.py --pushes``), not here."""

import pytest
from conftest import simulate

from mj_cosim import experiments as E


@pytest.mark.parametrize("direction", [1.0, -1.0])
@pytest.mark.parametrize("sensing", [True, False])
def test_small_push_survived_large_push_fells(fmus, direction, sensing):
    _, small = simulate(E.push(8.0, sensing, direction))
    _, large = simulate(E.push(40.0, sensing, direction))
    assert small["error"] == "" and large["error"] == ""
    assert not small["fallen"] and small["success"], small
    assert small["tilt_max_deg"] < 5.0
    assert large["fallen"], large
    # it fell after the push began (2.65 s) and within 2 s
    assert 2.65 < large["fell_at"] < 4.65
