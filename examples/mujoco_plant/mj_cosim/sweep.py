"""Sweeps of experiments 2-4 as dask.distributed tasks, gathered into a Parquet table.

    python -m mj_cosim.sweep blocks --heights 0.01,0.02,0.03 --seeds 1-100 --out T.parquet
    python -m mj_cosim.sweep single_step --out T.parquet
    python -m mj_cosim.sweep push --impulses 10,20,30 --out T.parquet
    ... [--scheduler tcp://HOST:PORT] [--workers N] [--retry-failed] [--limit N]

(with the harness installed: ``pip install -e 'examples[mujoco]'``.) Without ``--scheduler`` a
``LocalCluster`` of ``--workers`` processes (one thread each) runs on this machine; with
it the same tasks go to an existing Dask cluster, whose workers need the same Python
packages (``examples/mujoco_plant/requirements.txt`` and the cosim ones): the FMU files
travel with the tasks (scattered once) and the code is uploaded to the workers
(``Client.upload_file``), nothing else of this checkout is needed there.

Each task is self-contained: (task parameters, generator FMU bytes, plant FMU bytes) ->
one row (the task's parameters, ``status`` "ok"/"failed", ``error`` and the numbers of
:func:`mj_cosim.experiments.metrics`). A plant that raises, an FMI call that fails or a
worker process that dies becomes a failure row with its error; the sweep goes on. The
table is rewritten (atomically) as rows arrive, and a rerun skips the rows already in it
that were computed with the same two FMUs (column ``fmus``; a rebuilt FMU reruns its
rows; ``--retry-failed`` also reruns the failed ones).
"""

import argparse
import hashlib
import math
import os
import sys
import tempfile
import time
import traceback
import zipfile
from pathlib import Path

# the row layout: task fields, status, metrics (types fixed so every row, failed or not,
# has the same columns)
TASK_FIELDS = {
    "key": str,
    "experiment": str,
    "sensing": bool,
    "height": float,
    "seed": int,
    "dz": float,
    "impulse": float,
    "direction": float,
}
METRIC_FIELDS = {
    "status": str,
    "error": str,
    "fallen": bool,
    "fell_at": float,
    "simulated": float,
    "finished": bool,
    "success": bool,
    "goal_error": float,
    "tilt_max_deg": float,
    "com_err_xy_max": float,
    "com_err_max": float,
    "com_err_xy_rms": float,
    "contacts_planned": int,
    "contacts_made": int,
    "missed": int,
    "timing_shift_total": float,
    "max_abs_shift": float,
    "landing_peak_median": float,
    "landing_peak_max": float,
    "cop_margin_min": float,
    "slips": int,
    "qp_failures": int,
    "early_shift": float,
    "late_shift": float,
    "early_force_before_plan": float,
    "early_impulse_before_plan": float,
    "early_touch_lead": float,
    "wall": float,
    "cpu": float,
    "rtf_cpu": float,
    "measured_positions": bool,
    "worker": str,
    "fmus": str,
}
FIELDS = {**TASK_FIELDS, **METRIC_FIELDS}
_DEFAULT = {str: "", bool: False, int: -1, float: math.nan}


def fmu_digest(generator_bytes, plant_bytes):
    """Identifies the pair of FMUs a row was computed with: the files inside both archives
    except modelDescription.xml (pythonfmu writes a new GUID and date into it on every
    build; the code and the binaries are what matters)."""
    import io

    h = hashlib.sha256()
    for data in (generator_bytes, plant_bytes):
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            for name in sorted(z.namelist()):
                if name != "modelDescription.xml":
                    h.update(name.encode() + b"\0" + hashlib.sha256(z.read(name)).digest())
    return h.hexdigest()[:16]


def task_key(task):
    parts = [task["experiment"]]
    for k in ("height", "seed", "dz", "impulse", "direction"):
        if k in task:
            parts.append(f"{k}={task[k]!r}")
    parts.append(f"sensing={int(bool(task['sensing']))}")
    if task.get("positions") is False:
        parts.append("positions=0")
    return "/".join(parts)


#: ``--modes`` names: contact sensing on (with the plant's measured limb positions
#: connected, the main job's configuration), off, and on with the positions not connected
#: (landings at the generator's own references).
MODES = {"on": {"sensing": True}, "off": {"sensing": False}, "refs": {"sensing": True, "positions": False}}


def _mode(m):
    """A task's mode fields from a ``modes`` entry: True/False (sensing) or a MODES name."""
    if isinstance(m, str):
        return dict(MODES[m])
    return {"sensing": bool(m)}


def make_tasks(experiment, heights=(), seeds=(), dzs=(), impulses=(), directions=(1.0,), modes=(True, False)):
    tasks = []
    if experiment == "blocks":
        for h in heights:
            for s in seeds:
                for m in modes:
                    tasks.append({"experiment": "blocks", "height": float(h), "seed": int(s), **_mode(m)})
    elif experiment == "single_step":
        for dz in dzs:
            for m in modes:
                tasks.append({"experiment": "single_step", "dz": float(dz), **_mode(m)})
    elif experiment == "push":
        for d in directions:
            for imp in impulses:
                for m in modes:
                    tasks.append({"experiment": "push", "impulse": float(imp), "direction": float(d), **_mode(m)})
    elif experiment in ("flat", "timing"):
        tasks = [{"experiment": experiment, **_mode(m)} for m in modes]
    else:
        raise ValueError(f"unknown experiment {experiment!r}")
    for t in tasks:
        t["key"] = task_key(t)
    return tasks


def row_of(task, values):
    """A complete row: every field of FIELDS, typed."""
    row = {}
    for name, kind in FIELDS.items():
        v = values.get(name, task.get(name, _DEFAULT[kind]))
        if v is None:
            v = _DEFAULT[kind]
        row[name] = kind(v)
    return row


def failure_row(task, error):
    return row_of(task, {"status": "failed", "error": str(error)[-2000:]})


# ---- the task (runs on a worker) ---------------------------------------------------------
def _fmu_file(data, name):
    """Write FMU bytes once per process into a cache file named by their hash."""
    digest = hashlib.sha256(data).hexdigest()[:16]
    folder = Path(tempfile.gettempdir()) / f"mj_cosim_fmus_{os.getpid()}"
    folder.mkdir(exist_ok=True)
    path = folder / f"{name}-{digest}.fmu"
    if not path.is_file():
        tmp = path.with_suffix(".part")
        tmp.write_bytes(data)
        tmp.replace(path)
    return path


def run_task(task, generator_fmu, plant_fmu):
    """One co-simulation of ``task``; never raises (a failure is a row)."""
    import socket

    from . import experiments, master

    worker = f"{socket.gethostname()}:{os.getpid()}"
    try:
        if task.get("die"):  # used by the tests: a worker process that dies mid-task
            os._exit(3)
        gen_path = _fmu_file(generator_fmu, "generator")
        experiments.use_default_plan_of(gen_path)
        if task.get("raise"):  # used by the tests: a plant parameter out of its range
            sc = experiments.make(task)
            sc.plant_params["friction"] = -1.0
        else:
            sc = experiments.make(task)
        res = master.simulate(
            sc.stop,
            sc.gen_params(),
            sc.plant_params,
            generator_path=gen_path,
            plant_path=_fmu_file(plant_fmu, "plant"),
            note=None,
        )
        values = experiments.metrics(sc, res)
        values["status"] = "failed" if values["error"] else "ok"
    except Exception as e:  # noqa: BLE001 - a failing run is a result row
        values = {"status": "failed", "error": f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=3)}"}
    values["worker"] = worker
    return row_of(task, values)


# ---- the table ---------------------------------------------------------------------------
def read_table(path):
    import pyarrow.parquet as pq

    if not Path(path).is_file():
        return []
    # rows of an older layout get the missing columns' defaults
    return [row_of({}, r) for r in pq.read_table(path).to_pylist()]


def write_table(path, rows):
    import pyarrow as pa
    import pyarrow.parquet as pq

    types = {str: pa.string(), bool: pa.bool_(), int: pa.int64(), float: pa.float64()}
    schema = pa.schema([(k, types[v]) for k, v in FIELDS.items()])
    table = pa.Table.from_pylist([row_of({}, r) for r in rows], schema=schema)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".parquet.part")
    pq.write_table(table, tmp)
    tmp.replace(path)


def _code_zip(folder):
    """A zip of the packages a worker needs (mj_cosim and mcc_cosim), with the bundled
    default plan that mcc_cosim reads its limbs and polygons from (a remote worker has no
    checkout: see mcc_cosim.paths.DEFAULT_PLAN)."""
    from mcc_cosim import paths

    here = Path(__file__).resolve().parent
    out = Path(folder) / "mj_cosim_code.zip"
    with zipfile.ZipFile(out, "w") as z:
        for pkg in (here, here.parents[1] / "cosim" / "mcc_cosim"):
            for f in sorted(pkg.glob("*.py")):
                z.write(f, f"{pkg.name}/{f.name}")
        z.write(paths.DEFAULT_PLAN, f"mcc_cosim/{paths.DEFAULT_PLAN.name}")
    return out


def run(
    tasks,
    out,
    generator_path,
    plant_path,
    scheduler=None,
    workers=2,
    retry_failed=False,
    progress=True,
    flush_every=5.0,
    log=print,
):
    """Run the tasks not yet in the table ``out``; return (all rows, stats)."""
    from dask import config as dask_config
    from distributed import Client, LocalCluster, as_completed

    gen_bytes = Path(generator_path).read_bytes()
    plant_bytes = Path(plant_path).read_bytes()
    fmus = fmu_digest(gen_bytes, plant_bytes)
    rows = read_table(out)
    # a row is done when it was computed with these FMUs (a rebuilt plant reruns its rows)
    done = {r["key"]: r for r in rows if r["fmus"] == fmus}
    todo = [t for t in tasks if t["key"] not in done or (retry_failed and done[t["key"]]["status"] != "ok")]
    redo = {t["key"] for t in todo}
    rows = [r for r in rows if r["key"] not in redo]
    skipped = len(tasks) - len(todo)
    stats = {"tasks": len(tasks), "skipped": skipped, "ran": 0, "failed": 0, "wall": 0.0, "workers": 0}
    if not todo:
        log(f"sweep: all {len(tasks)} rows already in {out}")
        return rows, stats
    t0 = time.perf_counter()
    cluster = None
    # A task whose worker dies is not retried on another worker: it is a failure row. With
    # allowed-failures 0, every task queued on the dying worker would be marked failed too;
    # worker-saturation 1.0 keeps exactly one task per worker thread (the running one), so a
    # crash costs only its own row (the default 1.1 queued a second one: a flaky extra
    # failure in tests/mujoco/test_exp3_sweep.py).
    with dask_config.set({"distributed.scheduler.allowed-failures": 0, "distributed.scheduler.worker-saturation": 1.0}):
        if scheduler:
            client = Client(scheduler, timeout=30)
            client.wait_for_workers(1, timeout=120)
        else:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
        try:
            nworkers = len(client.scheduler_info()["workers"])
            stats["workers"] = nworkers
            with tempfile.TemporaryDirectory(prefix="mj_cosim_") as tmp:
                client.upload_file(str(_code_zip(tmp)))
            g = client.scatter(gen_bytes, broadcast=True)
            p = client.scatter(plant_bytes, broadcast=True)
            log(f"sweep: {len(todo)} tasks on {nworkers} workers ({skipped} rows already in {out})")
            futures = [
                client.submit(run_task, t, g, p, key=f"mj-{hashlib.sha1(t['key'].encode()).hexdigest()}", pure=False)
                for t in todo
            ]
            by_future = dict(zip(futures, todo, strict=True))
            bar = None
            if progress:
                from tqdm import tqdm

                bar = tqdm(total=len(futures), unit="run", file=sys.stderr, dynamic_ncols=True)
            last = time.perf_counter()
            for fut in as_completed(futures):
                task = by_future[fut]
                try:
                    row = fut.result()
                except Exception as e:  # noqa: BLE001 - e.g. KilledWorker: the process died
                    row = failure_row(
                        task, f"{type(e).__name__}: {e} (the worker process died or the task could not run)"
                    )
                row["fmus"] = fmus
                rows.append(row)
                stats["ran"] += 1
                stats["failed"] += row["status"] != "ok"
                if bar is not None:
                    bar.update(1)
                    bar.set_postfix(failed=stats["failed"])
                if time.perf_counter() - last > flush_every:
                    write_table(out, rows)
                    last = time.perf_counter()
            if bar is not None:
                bar.close()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    write_table(out, rows)
    stats["wall"] = time.perf_counter() - t0
    return rows, stats


def _floats(text):
    return [float(v) for v in text.split(",") if v.strip()]


def _ints(text):
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        elif part.strip():
            out.append(int(part))
    return out


def main(argv=None):
    from . import paths

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiment", choices=("blocks", "single_step", "push", "flat", "timing"))
    ap.add_argument("--out", required=True, help="Parquet table (created or extended)")
    ap.add_argument("--heights", default="0.01,0.02,0.03", help="block heights [m] (blocks)")
    ap.add_argument("--seeds", default="1-100", help="seeds, e.g. 1-100 or 1,2,5 (blocks)")
    ap.add_argument(
        "--dz",
        default=",".join(repr(v) for v in (-0.03, -0.02, -0.01, 0.01, 0.02, 0.03)),
        help="step heights [m] (single_step)",
    )
    ap.add_argument("--impulses", default="10,20,30,40,50,60,70,80", help="push impulses [N.s] (push)")
    ap.add_argument("--directions", default="1,-1", help="push directions along y (push)")
    ap.add_argument(
        "--modes",
        default="on,off",
        help="modes: on (sensing, measured positions connected), off (no sensing), "
        "refs (sensing, landings at the generator's references)",
    )
    ap.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of an existing Dask scheduler")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--retry-failed", action="store_true")
    ap.add_argument("--limit", type=int, default=None, help="run only the first N tasks")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--generator", default=str(paths.GENERATOR_FMU))
    ap.add_argument("--plant", default=str(paths.PLANT_FMU))
    a = ap.parse_args(argv)
    modes = [m.strip() for m in a.modes.split(",")]
    tasks = make_tasks(
        a.experiment,
        _floats(a.heights),
        _ints(a.seeds),
        _floats(a.dz),
        _floats(a.impulses),
        _floats(a.directions),
        modes,
    )
    if a.limit is not None:
        tasks = tasks[: a.limit]
    rows, stats = run(
        tasks,
        a.out,
        paths.require(a.generator, "cargo run --release -p fmu-build"),
        paths.require(a.plant, paths.BUILD),
        a.scheduler,
        a.workers,
        a.retry_failed,
        not a.no_progress,
    )
    sim = sum(r["simulated"] for r in rows if r["key"] in {t["key"] for t in tasks} and r["status"] == "ok")
    cores = stats["workers"] or 1
    if stats["ran"]:
        per_min = stats["ran"] / stats["wall"] * 60.0
        print(
            f"sweep: ran {stats['ran']} tasks ({stats['failed']} failed, {stats['skipped']} skipped) in "
            f"{stats['wall']:.1f} s on {cores} workers: {per_min:.1f} runs/min = {per_min / cores:.1f} runs/min "
            f"per worker; {sim:.0f} s simulated in the table's rows of this sweep"
        )
    print(f"sweep: {len(rows)} rows in {a.out}")
    return 0


if __name__ == "__main__":
    from mcc_cosim.exit import exit_now

    exit_now(main())
