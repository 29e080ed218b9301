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

from . import connections as _conn
from .exchange import Exchange
from .model import Fmu, Instance
from .paths import GENERATOR, PLANT, generator_fmu, plant_fmu


class FmpyMaster:
    def __init__(
        self,
        generator_params=None,
        plant_params=None,
        step=0.005,
        connections=None,
        generator_path=None,
        plant_path=None,
        logging_on=None,
    ):
        self.step = float(step)
        if not self.step > 0.0:
            raise ValueError(f"communication step {step}: must be > 0")
        self.fmus = {GENERATOR: Fmu(generator_path or generator_fmu()), PLANT: Fmu(plant_path or plant_fmu())}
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
        gen, plant = self.generator, self.plant
        stop = start + n_steps * h
        ex, values = Exchange.initialize({GENERATOR: gen, PLANT: plant}, self.params, self.connections, start, stop)
        rows = [(start, values)]
        t_loop0 = _time.perf_counter()
        for k in range(n_steps):
            t = start + k * h
            for ev in events:
                ev(self, k, t)
            gen.do_step(t, h)
            plant.do_step(t, h)
            values = ex.read_all()
            rows.append((start + (k + 1) * h, values))
            ex.write_all(values)
        t_end = _time.perf_counter()
        result = ex.result(rows)
        result.meta.update(
            master="fmpy",
            step=h,
            start=start,
            stop=stop,
            wall_loop=t_end - t_loop0,
            wall_total=t_end - t_wall0,
            params={k: dict(v) for k, v in self.params.items()},
        )
        return result


def simulate(stop, generator_params=None, plant_params=None, step=0.005, events=(), **kwargs):
    """One co-simulation with fmpy (see :class:`FmpyMaster`)."""
    return FmpyMaster(generator_params, plant_params, step, **kwargs).run(stop, events)
