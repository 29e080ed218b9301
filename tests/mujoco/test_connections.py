"""The MuJoCo plant's connection table and the master's handling of a generator without
the measured-position inputs (issue 13 (b)) and of negative normal forces (issue 13 (a))."""

import pytest

from mcc_cosim import connections as base
from mcc_cosim.exchange import Exchange
from mcc_cosim.model import Fmu
from mcc_cosim.paths import GENERATOR, PLANT
from mj_cosim import connections
from mj_cosim.paths import CONNECTIONS_CSV


@pytest.fixture
def loaded(fmus):
    f = {GENERATOR: Fmu(fmus[0]), PLANT: Fmu(fmus[1])}
    yield f
    for x in f.values():
        x.cleanup()


def test_csv_matches_the_code_and_extends_the_kinematic_table():
    table = connections.table()
    assert connections.read_csv(CONNECTIONS_CSV) == table
    assert table[: len(base.core_table())] == base.core_table()
    extra = table[len(base.core_table()) :]
    assert sum(connections.is_optional(c) for c in extra) == 12
    assert len(extra) == 8 + 3 + 12


def test_missing_measured_position_inputs_are_skipped_with_a_note(loaded):
    notes = []
    keep, connected = connections.usable(connections.table(), loaded, notes.append)
    has = "leftFoot.measured.position.x" in loaded[GENERATOR].vars
    if has:  # the generator change (b) has landed: everything is connected
        assert keep == connections.table() and connected and notes == []
    else:
        assert len(keep) == len(connections.table()) - 12 and not connected
        assert len(notes) == 1 and "leftFoot.measured.position.x" in notes[0] and "skipped" in notes[0]


def test_other_missing_variables_are_errors(loaded):
    bad = connections.Connection(PLANT, "com.x", GENERATOR, "nonexistent.input", "Real")
    with pytest.raises(ValueError, match="has no variable 'nonexistent.input'"):
        connections.usable([bad], loaded, None)


class _Block:
    def __init__(self):
        self.values = None

    def set(self, values):
        self.values = list(values)


def test_negative_normal_forces_reach_the_generator_unchanged():
    # The generator takes a finite pulling force as "not in contact": the master must not
    # alter what the plant measures.
    # (the master's transfers: mcc_cosim.exchange.Exchange)
    m = Exchange.__new__(Exchange)
    src = (PLANT, "Real")
    m.targets = {
        (GENERATOR, "Real"): [
            (src, 0, "leftFoot.measured.force.x"),
            (src, 1, "leftFoot.measured.force.z"),
            (src, 2, "rightFoot.measured.force.z"),
        ]
    }
    m.target_blocks = {(GENERATOR, "Real"): _Block()}
    m.write(GENERATOR, {PLANT: {"Real": [-5.0, -12.5, 30.0]}})
    assert m.target_blocks[(GENERATOR, "Real")].values == [-5.0, -12.5, 30.0]
