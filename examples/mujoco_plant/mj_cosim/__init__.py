"""Co-simulation of MultiContactCoM.fmu with the MuJoCo plant (issue 13).

Modules: ``paths`` (where things are), ``connections`` (the connection table),
``master`` (an fmpy loop that tolerates a generator without the measured-position
inputs), ``experiments`` (experiments 1-4 as data and their numbers), ``sweep`` (the
sweeps as dask.distributed tasks, Parquet), ``plots``. Builds on ``mcc_cosim`` (the
kinematic plant's package in examples/cosim) for FMU instances, plans and results.
"""

import sys as _sys
from pathlib import Path as _Path

# mcc_cosim lives in examples/cosim; make it importable wherever mj_cosim is imported from
# (tests, the main job, dask workers).
_COSIM = str(_Path(__file__).resolve().parents[2] / "cosim")
if _COSIM not in _sys.path:
    _sys.path.insert(0, _COSIM)
