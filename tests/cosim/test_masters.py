"""The same coupled system through other masters: libcosim's CosimExecution (same
connection table), an SSP file run by libcosim (from_ssp_file) and by fmpy
(simulate_ssp). Every master must give the fmpy loop's numbers."""

import zipfile

import numpy as np
import pytest

from mcc_cosim import connections, master_libcosim, scenarios, ssp
from mcc_cosim.model import Fmu
from mcc_cosim.paths import CONNECTIONS_CSV, GENERATOR, PLANT


def max_diff(a, b, names, a_from=0, b_from=0):
    n = min(len(a) - a_from, len(b) - b_from)
    assert n > 0
    return max(float(np.max(np.abs(a[c][a_from : a_from + n] - b[c][b_from : b_from + n]))) for c in names)


def data_columns(res):
    return [n for n in res.names() if n != "time"]


def test_connection_table_csv_matches_the_code_and_the_fmus(fmus):
    assert connections.read_csv(CONNECTIONS_CSV) == connections.table()
    loaded = {GENERATOR: Fmu(fmus[0]), PLANT: Fmu(fmus[1])}
    try:
        connections.check(connections.table(), loaded)
        bad = connections.Connection(GENERATOR, "com.x", PLANT, "leftFoot.force.x", "Real")
        with pytest.raises(ValueError, match="leftFoot.force.x is output, not input"):
            connections.check([bad], loaded)
    finally:
        for f in loaded.values():
            f.cleanup()


@pytest.fixture(scope="module")
def ssp_file(tmp_path_factory, fmus):
    sc = scenarios.uneven(seed=1)
    return ssp.build(tmp_path_factory.mktemp("ssp") / "robot.ssp", sc.gen_params(), sc.plant_params, stop=sc.stop)


def test_libcosim_equals_fmpy(uneven_run):
    sc, ref = uneven_run
    res = master_libcosim.simulate(sc.stop, sc.gen_params(), sc.plant_params, step=scenarios.STEP)
    # libcosim initializes inside its first step: its rows start at t = h
    assert len(res) == len(ref) - 1
    assert np.max(np.abs(res.time - ref.time[1:])) < 1e-12
    assert set(data_columns(res)) == set(data_columns(ref))
    assert max_diff(ref, res, data_columns(res), a_from=1) <= 1e-12


def test_ssp_file_layout(ssp_file):
    with zipfile.ZipFile(ssp_file) as z:
        names = set(z.namelist())
    assert {"SystemStructure.ssd", "resources/MultiContactCoM.fmu", "resources/RobotPlant.fmu"} <= names
    comps, conns, params = ssp.read_ssd(ssp_file)
    assert comps == {GENERATOR: "resources/MultiContactCoM.fmu", PLANT: "resources/RobotPlant.fmu"}
    assert conns == [tuple(c[:4]) for c in connections.table()]
    assert params[PLANT] == {"terrain": ("Integer", "2"), "seed": ("Integer", "1")}


def test_ssp_with_libcosim_equals_fmpy(ssp_file, uneven_run):
    sc, ref = uneven_run
    res = master_libcosim.simulate_ssp(ssp_file, sc.stop, step=scenarios.STEP)
    assert len(res) == len(ref) - 1
    assert max_diff(ref, res, data_columns(res), a_from=1) <= 1e-12


def test_ssp_with_fmpy_simulate_ssp(ssp_file, uneven_run):
    sc, ref = uneven_run
    res = ssp.simulate_fmpy(ssp_file, sc.stop, step=scenarios.STEP)
    cols = data_columns(res)
    # the connectors: every connected variable of both instances
    assert len(cols) == len(
        {(c.source, c.source_var) for c in connections.table()}
        | {(c.target, c.target_var) for c in connections.table()}
    )
    assert np.max(np.abs(res.time - ref.time[1 : len(res) + 1])) < 1e-9
    # fmpy's loop starts from connectors at 0 instead of exchanging the initial outputs,
    # so its first step differs; from the second step on it is the same system.
    outputs = [c for c in cols if c in ref.columns]  # (the fmpy master records outputs only)
    assert len(outputs) == len({(c.source, c.source_var) for c in connections.table()})
    assert max_diff(ref, res, outputs, a_from=3, b_from=2) <= 1e-12
    assert len(res) >= len(ref) - 2
