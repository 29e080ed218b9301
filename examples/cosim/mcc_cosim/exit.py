"""Leaving a process that has loaded a pythonfmu FMU.

pythonfmu 0.7's binary is never unloaded (its STB_GNU_UNIQUE symbols make the dynamic
linker mark it NODELETE, so fmpy's dlclose does not unload it) and at process exit its
``finalizePythonInterpreter`` destructor reads the interpreter state that its own static
destructor has already freed: a use-after-free (valgrind: "Invalid read ... inside a block
... free'd by __run_exit_handlers") that, depending on the heap, aborts the process with
"corrupted double-linked list" after all the work is done. Processes of ours that loaded
the plant therefore leave through :func:`exit_now` (``os._exit`` after flushing), which
skips the C exit handlers.
"""

import os
import sys


def exit_now(code=0):
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(int(code))


# pytest hooks for a test directory whose tests load pythonfmu FMUs: its conftest.py
# imports both (``from mcc_cosim.exit import pytest_sessionfinish, pytest_unconfigure``).
# pytest has printed its summary by unconfigure time: the process leaves there with
# pytest's exit status, skipping the C exit handlers. Such a directory needs a pytest run
# of its own (this ends the process).
_SESSION = {}


def pytest_sessionfinish(session, exitstatus):
    _SESSION["status"] = int(exitstatus)


def pytest_unconfigure(config):
    if "status" in _SESSION:
        exit_now(_SESSION["status"])
