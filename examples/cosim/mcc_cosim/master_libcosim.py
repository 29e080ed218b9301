"""Co-simulation master through libcosim (Open Simulation Platform) via libcosimpy: the
same two FMUs and connection table as :mod:`master_fmpy`, run by libcosim's fixed-step
algorithm (``CosimExecution``), or a whole system from an SSP file (``from_ssp_file``).

Times in libcosim are integer nanoseconds. Outputs are read after every step with a
last-value observer, so the result has the rows of the fmpy master's except the one at the
start time (libcosim initializes inside its first step, so there is nothing to observe
before it).
"""

import time as _time

from . import connections as _conn
from .exchange import recorded_outputs
from .model import Fmu
from .paths import GENERATOR, PLANT, generator_fmu, plant_fmu
from .results import Result

try:
    from libcosimpy.CosimEnums import CosimExecutionState  # noqa: F401
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
except ImportError as e:  # pragma: no cover - reported when used
    CosimExecution = None
    _IMPORT_ERROR = e
else:
    _IMPORT_ERROR = None

NS = 1_000_000_000


def _need_libcosim():
    if CosimExecution is None:
        raise RuntimeError(f"libcosimpy is not installed (pip install libcosimpy==0.0.6): {_IMPORT_ERROR}")
    log_output_level(CosimLogLevel.ERROR)


def to_ns(seconds):
    ns = round(seconds * NS)
    if abs(ns - seconds * NS) > 1e-3 * NS:
        raise ValueError(f"{seconds} s is not representable in nanoseconds")
    return int(ns)


class _Recorder:
    """Reads every recorded output of both slaves after each step."""

    def __init__(self, execution, slaves, fmus):
        self.obs = CosimObserver.create_last_value()
        execution.add_observer(self.obs)
        self.slaves = slaves
        self.names = {}
        self.vrs = {}
        for inst, fmu in fmus.items():
            for kind, names in recorded_outputs(fmu).items():
                self.names[(inst, kind)] = names
                self.vrs[(inst, kind)] = [fmu.var(n).valueReference for n in names]
        self.rows = []

    def read(self, t):
        row = {}
        for (inst, kind), vrs in self.vrs.items():
            out = row.setdefault(inst, {})
            if not vrs:
                out[kind] = []
                continue
            s = self.slaves[inst]
            if kind == "Real":
                out[kind] = list(self.obs.last_real_values(s, vrs))
            elif kind == "Integer":
                out[kind] = list(self.obs.last_integer_values(s, vrs))
            else:
                out[kind] = [bool(v) for v in self.obs.last_boolean_values(s, vrs)]
        self.rows.append((t, row))

    def result(self):
        return Result.from_rows(self.rows, self.names, (GENERATOR, PLANT))


def _set_initial(execution, slave, fmu, name, value):
    v = fmu.var(name)
    vr = v.valueReference
    if v.type == "Real":
        ok = execution.real_initial_value(slave, vr, float(value))
    elif v.type == "Integer":
        ok = execution.integer_initial_value(slave, vr, int(value))
    elif v.type == "Boolean":
        ok = execution.boolean_initial_value(slave, vr, bool(value))
    elif v.type == "String":
        ok = execution.string_initial_value(slave, vr, str(value))
    else:
        raise TypeError(f"{name}: unsupported type {v.type}")
    if not ok:
        raise RuntimeError(f"libcosim refused the initial value {name} = {value!r}")


def _run(execution, slaves, fmus, step, n_steps, master, t0):
    """Run ``n_steps`` steps of ``step`` s from 0, every output recorded; the result with
    the wall times (``t0``: when the set-up began)."""
    recorder = _Recorder(execution, slaves, fmus)
    step_ns = to_ns(step)
    t1 = _time.perf_counter()
    # libcosim initializes the system in its first step() call, so the observer holds no
    # values at the start time: rows begin at h.
    for k in range(n_steps):
        if not execution.step():
            raise RuntimeError(f"libcosim step {k} (t = {k * step_ns / NS} s) failed")
        recorder.read((k + 1) * step_ns / NS)
    t2 = _time.perf_counter()
    result = recorder.result()
    result.meta.update(master=master, step=step, stop=n_steps * step, wall_loop=t2 - t1, wall_total=t2 - t0)
    return result


def _simulate(fmus, build, step, stop, master):
    """Run the execution ``build(step_ns)`` makes, (execution, {instance: slave index}), to
    ``stop``, every output of ``fmus`` recorded; the unzipped ``fmus`` are removed after."""
    n_steps = round(stop / step)
    try:
        t0 = _time.perf_counter()
        ex, slaves = build(to_ns(step))
        result = _run(ex, slaves, fmus, step, n_steps, master, t0)
        del ex
        return result
    finally:
        for f in fmus.values():
            f.cleanup()


def simulate(
    stop, generator_params=None, plant_params=None, step=0.005, connections=None, generator_path=None, plant_path=None
):
    """The coupled system built with libcosim's API; returns a :class:`results.Result`."""
    _need_libcosim()
    paths = {GENERATOR: str(generator_path or generator_fmu()), PLANT: str(plant_path or plant_fmu())}
    fmus = {k: Fmu(p) for k, p in paths.items()}

    def build(step_ns):
        conns = list(connections or _conn.table())
        _conn.check(conns, fmus)
        ex = CosimExecution.from_step_size(step_size=step_ns)
        slaves = {}
        for inst in (GENERATOR, PLANT):
            idx = ex.add_local_slave(CosimLocalSlave(fmu_path=paths[inst], instance_name=inst))
            if idx < 0:
                raise RuntimeError(f"libcosim could not load {paths[inst]}")
            slaves[inst] = idx
        for inst, params in ((GENERATOR, generator_params or {}), (PLANT, plant_params or {})):
            for name, value in params.items():
                _set_initial(ex, slaves[inst], fmus[inst], name, value)
        connect = {
            "Real": ex.connect_real_variables,
            "Integer": ex.connect_integer_variables,
            "Boolean": ex.connect_boolean_variables,
        }
        for c in conns:
            status = connect[c.type](
                slaves[c.source],
                fmus[c.source].var(c.source_var).valueReference,
                slaves[c.target],
                fmus[c.target].var(c.target_var).valueReference,
            )
            if status != 0:
                raise RuntimeError(f"libcosim refused the connection {c}")
        return ex, slaves

    return _simulate(fmus, build, step, stop, "libcosim")


def simulate_ssp(ssp_path, stop, step=0.005):
    """Run an SSP file with libcosim (``CosimExecution.from_ssp_file``)."""
    _need_libcosim()
    from .ssp import read_components

    components = read_components(ssp_path)  # instance -> Fmu (extracted from the .ssp)

    def build(step_ns):
        ex = CosimExecution.from_ssp_file(str(ssp_path), step_ns)
        slaves = {}
        for inst in components:
            idx = ex.slave_index_from_instance_name(inst)
            if idx is None:
                raise RuntimeError(f"{ssp_path}: libcosim has no instance named {inst!r}")
            slaves[inst] = idx
        return ex, slaves

    return _simulate(components, build, step, stop, "libcosim-ssp")
