"""Co-simulation of MultiContactCoM.fmu with the MuJoCo plant (issue 13).

Modules: ``paths`` (where things are), ``connections`` (the connection table),
``master`` (an fmpy loop that tolerates a generator without the measured-position
inputs), ``experiments`` (experiments 1-4 as data and their numbers), ``sweep`` (the
sweeps as dask.distributed tasks, Parquet), ``plots``. Builds on ``mcc_cosim`` (the
kinematic plant's package in examples/cosim) for FMU instances, plans and results.
"""
