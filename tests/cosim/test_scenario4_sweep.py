"""Scenario 4: scenario 2 for 20 terrain seeds (fmpy master): success rate and the
distribution of the timing shifts."""

import collections

import pytest

from mcc_cosim import evaluate, master_fmpy, scenarios

H = scenarios.STEP


@pytest.fixture(scope="module")
def sweep(fmus):
    out = {}
    for seed in scenarios.SWEEP_SEEDS:
        sc = scenarios.uneven(seed)
        res = master_fmpy.simulate(sc.stop, sc.gen_params(), sc.plant_params, step=H)
        out[seed] = evaluate.summarize(sc.plan(), res)
    return out


def test_all_20_seeds_succeed(sweep):
    failed = {
        seed: {k: v for k, v in s.items() if k not in ("shifts", "landing_heights")}
        for seed, s in sweep.items()
        if not s["success"]
    }
    assert len(sweep) == 20
    assert not failed, failed


def test_timing_shift_distribution(sweep, capsys):
    shifts = [round(x, 3) for s in sweep.values() for x in s["shifts"]]
    hist = collections.Counter(shifts)
    with capsys.disabled():
        ok = sum(s["success"] for s in sweep.values())
        print(
            f"\nscenario 4: success {ok}/20; timing shifts [s] over {len(shifts)} landings: "
            f"{dict(sorted(hist.items()))}"
        )
    # 1 cm blocks at 0.2 m/s: phases end 0.05 s early on blocks, on time on the floor,
    # plus the <= 4-step detection delay: two clusters, both populated.
    early = [x for x in shifts if x < -0.025]
    on_time = [x for x in shifts if x >= -0.025]
    assert all(-0.05 - 1e-9 <= x <= -0.05 + 4 * H + 1e-9 for x in early)
    assert all(-1e-9 <= x <= 4 * H + 1e-9 for x in on_time)
    assert early and on_time
    # the seeds give different terrains
    patterns = {tuple(round(x, 3) for x in s["shifts"]) for s in sweep.values()}
    assert len(patterns) >= 10
