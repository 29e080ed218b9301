"""Co-simulation master (fmpy) for MultiContactCoM.fmu + MujocoPlant.fmu.

The scheme of ``mcc_cosim.master_fmpy`` (Jacobi, 5 ms communication step, initial
exchange in initialization mode), with what the MuJoCo plant needs:

* the connection table of :mod:`mj_cosim.connections`; the measured-position connections
  are skipped with a note when the generator FMU has no such inputs, and the generator's
  ``measuredPositionsConnected`` parameter is set to true when it has them;
* the measured wrenches go to the generator as the plant measures them: a swing toe
  scraping a block's side reports a negative normal force, which the generator takes as
  "not in contact" (and logs a warning once per contact);
* a run ends early ``after_fall`` s after the plant reports ``fallen``, or at the first
  failing FMI call (the error is kept in ``result.meta["error"]``, the rows so far are
  returned): a sweep records it as a failure instead of aborting;
* FMUs are unzipped once per process and path (:func:`load`), so a worker running many
  tasks loads each binary once.
"""

import os
import time as _time

import numpy as np

from mcc_cosim.exchange import Exchange
from mcc_cosim.model import Fmu, FmuError, Instance
from mcc_cosim.paths import GENERATOR, PLANT

from . import connections as _conn
from .paths import generator_fmu, plant_fmu

_LOADED = {}


def load(path):
    """The :class:`mcc_cosim.model.Fmu` of ``path``, unzipped once per process (keyed by
    path, size and modification time)."""
    st = os.stat(path)
    key = (os.path.abspath(path), st.st_size, st.st_mtime_ns)
    fmu = _LOADED.get(key)
    if fmu is None:
        fmu = _LOADED[key] = Fmu(path)
    return fmu


class Master:
    def __init__(
        self,
        generator_params=None,
        plant_params=None,
        step=0.005,
        generator_path=None,
        plant_path=None,
        connections=None,
        note=print,
        after_fall=0.5,
    ):
        self.step = float(step)
        self.fmus = {GENERATOR: load(generator_path or generator_fmu()), PLANT: load(plant_path or plant_fmu())}
        self.connections, self.measured_positions = _conn.usable(list(connections or _conn.table()), self.fmus, note)
        self.params = {GENERATOR: dict(generator_params or {}), PLANT: dict(plant_params or {})}
        gen = self.fmus[GENERATOR]
        flag = _conn.MEASURED_POSITIONS_PARAMETER
        if self.measured_positions and flag in gen.vars:
            self.params[GENERATOR].setdefault(flag, True)
        elif flag in gen.vars:
            self.params[GENERATOR].setdefault(flag, False)
        self.after_fall = after_fall

    def run(self, stop, events=()):
        """Simulate [0, stop]; return a :class:`mcc_cosim.results.Result` whose ``meta``
        has ``error`` (None or the failing call's message), ``fell_at``, wall and CPU times
        of the loop and ``step_wall``, the wall time of every communication step (both
        doSteps and the transfers) [s]."""
        h = self.step
        n_steps = round(stop / h)
        t_wall0 = _time.perf_counter()
        gen = Instance(self.fmus[GENERATOR], GENERATOR)
        plant = Instance(self.fmus[PLANT], PLANT)
        inst = {GENERATOR: gen, PLANT: plant}
        rows = []
        error = None
        fell_at = None
        t_loop0 = t_wall0
        cpu0 = _time.process_time()
        stamps = []
        try:
            ex, values = Exchange.initialize(inst, self.params, self.connections, 0.0, n_steps * h)
            rows.append((0.0, values))
            t_loop0 = _time.perf_counter()
            cpu0 = _time.process_time()
            stamps = [t_loop0]
            fallen_idx = ex.rec_names[(PLANT, "Boolean")].index("fallen")
            clock = _time.perf_counter
            for k in range(n_steps):
                t = k * h
                for ev in events:
                    ev(self, k, t)
                gen.do_step(t, h)
                plant.do_step(t, h)
                values = ex.read_all()
                rows.append(((k + 1) * h, values))
                if fell_at is None and values[PLANT]["Boolean"][fallen_idx]:
                    fell_at = (k + 1) * h
                if fell_at is not None and (k + 1) * h >= fell_at + self.after_fall - 1e-9:
                    break
                ex.write_all(values)
                stamps.append(clock())
        except FmuError as e:
            error = str(e)
        t_end = _time.perf_counter()
        cpu_loop = _time.process_time() - cpu0
        for i in (plant, gen):
            i.close()
        if not rows:
            raise FmuError(error or "no result")
        result = ex.result(rows)
        sim = rows[-1][0]
        result.meta.update(
            master="mj_cosim",
            step=h,
            stop=stop,
            simulated=sim,
            error=error,
            fell_at=fell_at,
            wall_loop=t_end - t_loop0,
            wall_total=t_end - t_wall0,
            cpu_loop=cpu_loop,
            measured_positions=self.measured_positions,
            step_wall=np.diff(np.array(stamps)) if len(stamps) > 1 else np.zeros(0),
            params={k: dict(v) for k, v in self.params.items()},
        )
        return result


def simulate(stop, generator_params=None, plant_params=None, **kwargs):
    """One co-simulation (see :class:`Master`)."""
    events = kwargs.pop("events", ())
    return Master(generator_params, plant_params, **kwargs).run(stop, events)
