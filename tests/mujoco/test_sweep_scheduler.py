"""``--scheduler tcp://HOST:PORT``: the same sweep on an existing Dask cluster (a scheduler
and a worker started here as separate processes on the loopback interface, from a folder
outside the checkout: the worker gets the code and the FMUs from the tasks)."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mj_cosim import sweep

DASK = Path(sys.executable).parent / "dask"


def _stop(proc):
    proc.terminate()
    try:
        proc.wait(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=15)


@pytest.mark.skipif(not DASK.is_file(), reason="the dask command line is not installed beside this Python")
def test_sweep_on_an_existing_cluster(tmp_path, fmus):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    sfile = tmp_path / "scheduler.json"
    log = open(tmp_path / "cluster.log", "w")  # noqa: SIM115 - closed below
    sched = subprocess.Popen(
        [
            str(DASK),
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--no-dashboard",
            "--scheduler-file",
            str(sfile),
        ],
        cwd=tmp_path,
        env=env,
        stdout=log,
        stderr=log,
    )
    worker = None
    try:
        deadline = time.monotonic() + 60
        while not sfile.is_file() and time.monotonic() < deadline:
            time.sleep(0.2)
        assert sfile.is_file(), "the scheduler did not start"
        address = json.loads(sfile.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker = subprocess.Popen(
            [str(DASK), "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
            cwd=tmp_path,
            env=env,
            stdout=log,
            stderr=log,
        )
        tasks = sweep.make_tasks("push", impulses=(8.0,), directions=(1.0,))
        out = tmp_path / "push.parquet"
        _, stats = sweep.run(tasks, out, *fmus, scheduler=address, progress=False, log=lambda s: None)
        assert stats["workers"] == 1 and stats["ran"] == 2 and stats["failed"] == 0
        table = sweep.read_table(out)
        assert sorted(r["key"] for r in table) == sorted(t["key"] for t in tasks)
        for r in table:
            assert r["status"] == "ok" and not r["fallen"], r["error"]
            # ran in the worker process, not here
            assert not r["worker"].endswith(f":{os.getpid()}")
    finally:
        if worker is not None:
            _stop(worker)
        _stop(sched)
        log.close()
