"""Co-simulation master in Python with fmpy: the generator and the plant stepped side by
side at a fixed communication step (default 5 ms).

Scheme (the same as libcosim's fixed-step algorithm, so results are equal):

* initialization mode: parameters are set, then the generator's outputs go to the plant's
  inputs and the plant's outputs (computed from them) to the generator's inputs;
* every step k: both FMUs step from t_k = k h with the inputs of the previous exchange
  (Jacobi: no FMU sees the other's output of the same step), then outputs are read,
  recorded and transferred.

``events``: callables ``f(master, k, t)`` run before step k; they may set non-connected
inputs (``modification.*``) or tunable parameters (the generator's ``plan``) through
``master.generator`` / ``master.plant`` (:class:`model.Instance`).
"""

import time as _time

import numpy as np

from . import connections as _conn
from .model import Fmu, Instance
from .paths import GENERATOR, PLANT, generator_fmu, plant_fmu
from .results import Result

# Outputs not recorded by default: wall-clock measurement (not reproducible).
NOT_RECORDED = {"computeTime", "computeTimeMax"}


def recorded_outputs(fmu, extra_excluded=()):
    """Names of the outputs recorded by default, by type, in model-description order."""
    by_type = {"Real": [], "Integer": [], "Boolean": []}
    for v in fmu.outputs():
        if v.name in NOT_RECORDED or v.name in extra_excluded:
            continue
        if v.type in by_type:
            by_type[v.type].append(v.name)
    return by_type


class FmpyMaster:
    def __init__(self, generator_params=None, plant_params=None, step=0.005, connections=None,
                 generator_path=None, plant_path=None, logging_on=None):
        self.step = float(step)
        if not self.step > 0.0:
            raise ValueError(f"communication step {step}: must be > 0")
        self.fmus = {GENERATOR: Fmu(generator_path or generator_fmu()),
                     PLANT: Fmu(plant_path or plant_fmu())}
        self.connections = list(connections or _conn.table())
        _conn.check(self.connections, self.fmus)
        self.params = {GENERATOR: dict(generator_params or {}), PLANT: dict(plant_params or {})}
        for inst, params in self.params.items():
            for name in params:
                v = self.fmus[inst].var(name)
                if v.causality not in ("parameter", "input"):
                    raise ValueError(f"{inst}.{name} is an {v.causality}, not a parameter or input")
        self.logging_on = logging_on
        self.generator = None
        self.plant = None

    def _instances(self):
        return {GENERATOR: self.generator, PLANT: self.plant}

    def _build_blocks(self):
        inst = self._instances()
        self.rec_names = {}
        self.rec_blocks = {}
        for name, fmu in self.fmus.items():
            by_type = recorded_outputs(fmu)
            for kind, names in by_type.items():
                self.rec_names[(name, kind)] = names
                self.rec_blocks[(name, kind)] = inst[name].block(names, kind)
        # For each (target instance, type): the target block and, per target variable,
        # the (source instance, type, index in the source's recorded block).
        self.targets = {}
        for c in self.connections:
            key = (c.target, c.type)
            src_names = self.rec_names[(c.source, c.type)]
            if c.source_var not in src_names:
                raise ValueError(f"connection {c}: the source output is not recorded")
            self.targets.setdefault(key, []).append(((c.source, c.type), src_names.index(c.source_var), c.target_var))
        self.target_blocks = {key: inst[key[0]].block([t[2] for t in items], key[1])
                              for key, items in self.targets.items()}

    def _read(self, inst_name):
        return {kind: self.rec_blocks[(inst_name, kind)].get() for kind in ("Real", "Integer", "Boolean")}

    def _write(self, inst_name, values):
        """Set the connected inputs of ``inst_name`` from the latest outputs ``values``
        ({instance: {type: list}})."""
        for kind in ("Real", "Integer", "Boolean"):
            key = (inst_name, kind)
            if key in self.targets:
                self.target_blocks[key].set([values[src[0]][src[1]][i] for src, i, _ in self.targets[key]])

    def run(self, stop, events=(), start=0.0):
        """Simulate ``[start, stop]``; return a :class:`results.Result`."""
        h = self.step
        n_steps = round((stop - start) / h)
        if n_steps < 1:
            raise ValueError(f"stop time {stop} gives no step of {h} s after {start}")
        t_wall0 = _time.perf_counter()
        self.generator = Instance(self.fmus[GENERATOR], GENERATOR, self.logging_on)
        self.plant = Instance(self.fmus[PLANT], PLANT, self.logging_on)
        try:
            return self._run(start, n_steps, h, events, t_wall0)
        finally:
            self.plant.close()
            self.generator.close()
            for f in self.fmus.values():
                f.cleanup()  # the unzipped FMUs (a loaded library keeps its mapping)

    def _run(self, start, n_steps, h, events, t_wall0):
        inst = self._instances()
        stop = start + n_steps * h
        for name, i in inst.items():
            i.setup(start, stop)
            for var, value in self.params[name].items():
                i.set(var, value)
        for i in inst.values():
            i.enter_init()
        self._build_blocks()
        values = {GENERATOR: self._read(GENERATOR)}
        self._write(PLANT, values)
        values[PLANT] = self._read(PLANT)
        self._write(GENERATOR, values)
        for i in inst.values():
            i.exit_init()
        rows = []
        values = {name: self._read(name) for name in inst}
        rows.append((start, values))
        self._write(GENERATOR, values)
        self._write(PLANT, values)
        t_loop0 = _time.perf_counter()
        gen, plant = self.generator, self.plant
        for k in range(n_steps):
            t = start + k * h
            for ev in events:
                ev(self, k, t)
            gen.do_step(t, h)
            plant.do_step(t, h)
            values = {GENERATOR: self._read(GENERATOR), PLANT: self._read(PLANT)}
            rows.append((start + (k + 1) * h, values))
            self._write(GENERATOR, values)
            self._write(PLANT, values)
        t_end = _time.perf_counter()
        result = self._result(rows)
        result.meta.update(master="fmpy", step=h, start=start, stop=stop,
                           wall_loop=t_end - t_loop0, wall_total=t_end - t_wall0,
                           params={k: dict(v) for k, v in self.params.items()})
        return result

    def _result(self, rows):
        cols = {"time": np.array([r[0] for r in rows])}
        for name in (GENERATOR, PLANT):
            for kind in ("Real", "Integer", "Boolean"):
                names = self.rec_names[(name, kind)]
                if not names:
                    continue
                data = np.array([r[1][name][kind] for r in rows], dtype=float)
                for j, var in enumerate(names):
                    cols[f"{name}.{var}"] = data[:, j]
        return Result(cols)


def simulate(stop, generator_params=None, plant_params=None, step=0.005, events=(), **kwargs):
    """One co-simulation with fmpy (see :class:`FmpyMaster`)."""
    return FmpyMaster(generator_params, plant_params, step, **kwargs).run(stop, events)
