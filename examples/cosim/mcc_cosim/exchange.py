"""The data exchange of the fmpy masters (:mod:`master_fmpy`, ``mj_cosim.master``): every
instance's recorded outputs read with one FMI call per type, the connected inputs of an
instance set with one call per type, and the rows gathered into a :class:`results.Result`."""

from .results import Result

KINDS = ("Real", "Integer", "Boolean")
# Outputs not recorded by default: wall-clock measurement (not reproducible).
NOT_RECORDED = {"computeTime", "computeTimeMax"}


def recorded_outputs(fmu, extra_excluded=()):
    """Names of the outputs recorded by default, by type, in model-description order."""
    by_type = {kind: [] for kind in KINDS}
    for v in fmu.outputs():
        if v.name in NOT_RECORDED or v.name in extra_excluded:
            continue
        if v.type in by_type:
            by_type[v.type].append(v.name)
    return by_type


class Exchange:
    """The block transfers between ``instances`` ({name: :class:`model.Instance`}) along
    ``connections``, built once the instances are in initialization mode.

    ``rec_names[(instance, type)]``: the recorded outputs; ``targets[(instance, type)]``:
    per connected input of that instance and type, (source (instance, type), index in the
    source's recorded outputs, input name)."""

    @classmethod
    def initialize(cls, instances, params, connections, start, stop):
        """The FMI start of two instances, in their order: setup (``start``, ``stop``), the
        start values ``params[name]``, initialization mode, in which the first instance's
        outputs go to the second's inputs and the second's outputs, computed from them,
        back to the first's. Returns the exchange and the outputs at ``start``, already
        passed on."""
        for name, i in instances.items():
            i.setup(start, stop)
            for var, value in params[name].items():
                i.set(var, value)
        for i in instances.values():
            i.enter_init()
        ex = cls(instances, connections)
        first, second = ex.instances
        values = {first: ex.read(first)}
        ex.write(second, values)
        values[second] = ex.read(second)
        ex.write(first, values)
        for i in instances.values():
            i.exit_init()
        values = ex.read_all()
        ex.write_all(values)
        return ex, values

    def __init__(self, instances, connections):
        self.instances = list(instances)
        self.rec_names = {}
        self.rec_blocks = {}
        for name, inst in instances.items():
            for kind, names in recorded_outputs(inst.fmu).items():
                self.rec_names[(name, kind)] = names
                self.rec_blocks[(name, kind)] = inst.block(names, kind)
        self.targets = {}
        for c in connections:
            src_names = self.rec_names[(c.source, c.type)]
            if c.source_var not in src_names:
                raise ValueError(f"connection {c}: the source output is not recorded")
            self.targets.setdefault((c.target, c.type), []).append(
                ((c.source, c.type), src_names.index(c.source_var), c.target_var)
            )
        self.target_blocks = {
            key: instances[key[0]].block([t[2] for t in items], key[1]) for key, items in self.targets.items()
        }

    def read(self, name):
        """The recorded outputs of instance ``name``: {type: list of values}."""
        return {kind: self.rec_blocks[(name, kind)].get() for kind in KINDS}

    def read_all(self):
        """The recorded outputs of every instance: {instance: {type: list}}."""
        return {name: self.read(name) for name in self.instances}

    def write(self, name, values):
        """Set the connected inputs of ``name`` from the latest outputs ``values``
        ({instance: {type: list}})."""
        for kind in KINDS:
            key = (name, kind)
            if key in self.targets:
                self.target_blocks[key].set([values[src[0]][src[1]][i] for src, i, _ in self.targets[key]])

    def write_all(self, values):
        """Set every instance's connected inputs from ``values`` (:meth:`read_all`)."""
        for name in self.instances:
            self.write(name, values)

    def result(self, rows):
        """The :class:`results.Result` of ``rows`` [(time, {instance: {type: list}})]."""
        return Result.from_rows(rows, self.rec_names, self.instances)
