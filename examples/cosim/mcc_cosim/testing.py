"""What the tests of this project's plant FMUs share (tests/cosim, tests/mujoco): the
session fixtures of the two FMUs, one plant instance driven step by step and a fixture that
makes such instances and frees them. The exit hooks for processes that load pythonfmu FMUs
are in :mod:`exit`."""

import ast
import sys
import zipfile

import pytest

from . import pythonfmu_build
from .model import Fmu, Instance


def fmu_fixtures(paths):
    """The session fixtures ``generator_fmu``, ``plant_fmu`` (built when missing, from
    ``paths.PLANT_MODULES``) and ``fmus`` (both) of a plant's ``paths`` module
    (:mod:`mcc_cosim.paths`, ``mj_cosim.paths``): a conftest takes them with
    ``generator_fmu, plant_fmu, fmus = fmu_fixtures(paths)``."""

    @pytest.fixture(scope="session")
    def generator_fmu():
        return paths.generator_fmu()

    @pytest.fixture(scope="session")
    def plant_fmu():
        if not paths.PLANT_FMU.is_file():
            pythonfmu_build.build(paths.PLANT_MODULES, paths.PLANT_FMU)
        return paths.PLANT_FMU

    @pytest.fixture(scope="session")
    def fmus(generator_fmu, plant_fmu):
        return generator_fmu, plant_fmu

    return generator_fmu, plant_fmu, fmus


class SteppedPlant:
    """A plant FMU instance (name ``plant``) set up at t = 0 with the parameters given,
    stepped by :meth:`step`; ``i`` is its :class:`model.Instance`."""

    def __init__(self, path, **params):
        self.fmu = Fmu(path)
        self.i = Instance(self.fmu, "plant")
        self.i.setup(0.0)
        for k, v in params.items():
            self.i.set(k, v)
        self.t = 0.0

    def init(self):
        self.i.enter_init()
        self.i.exit_init()

    def step(self, n=1, h=0.005):
        for _ in range(n):
            self.i.do_step(self.t, h)
            self.t += h

    def close(self):
        self.i.close()
        self.fmu.cleanup()


def plant_fixture(cls):
    """A fixture ``plant``: ``plant(**params)`` makes a ``cls(plant_fmu, **params)``
    (``plant_fmu``: the conftest's fixture), closed after the test."""

    @pytest.fixture
    def plant(plant_fmu):
        made = []

        def make(**params):
            p = cls(plant_fmu, **params)
            made.append(p)
            return p

        yield make
        for p in made:
            p.close()

    return plant


def uncarried_imports(fmu_path, packages=()):
    """The top-level modules that the Python files of a pythonfmu FMU's ``resources/``
    import but that the FMU does not carry, and that are neither in the standard library
    nor in ``packages`` (the third-party packages its host must have): {module: [files]}.
    Empty for an FMU that runs wherever those packages are, this harness installed or not."""
    with zipfile.ZipFile(fmu_path) as z:
        files = {
            n.removeprefix("resources/"): z.read(n)
            for n in z.namelist()
            if n.startswith("resources/") and n.endswith(".py")
        }
    carried = {name.split("/")[0].removesuffix(".py") for name in files}
    missing = {}
    for name, source in files.items():
        for node in ast.walk(ast.parse(source, name)):
            if isinstance(node, ast.Import):
                modules = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                modules = [node.module]
            else:
                continue
            for m in modules:
                top = m.split(".")[0]
                if top not in carried and top not in sys.stdlib_module_names and top not in packages:
                    missing.setdefault(top, []).append(name)
    return missing
