"""Closed-loop co-simulation of MultiContactCoM.fmu with the RobotPlant.fmu plant.

Modules: ``paths`` (where things are), ``model`` (fmpy FMU instances), ``connections``
(the connection table), ``master_fmpy`` / ``master_libcosim`` / ``ssp`` (masters),
``plan`` (plan files and support polygons), ``scenarios`` (the issue's scenarios),
``analysis`` (checks and numbers), ``results`` (CSV), ``plots`` (paper-like figures).
"""
