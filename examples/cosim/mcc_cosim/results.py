"""A co-simulation result: one row per communication point, columns named
``time``, ``generator.<variable>``, ``plant.<variable>``; CSV in and out."""

import csv
import math

import numpy as np


class Result:
    """Columns (numpy arrays) by name, plus ``meta`` (master, wall time, parameters...)."""

    def __init__(self, columns, meta=None):
        self.columns = dict(columns)
        self.meta = dict(meta or {})
        n = {len(v) for v in self.columns.values()}
        if len(n) > 1:
            raise ValueError(f"columns of different lengths: {sorted(n)}")

    def __getitem__(self, name):
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r} in the result") from None

    def __contains__(self, name):
        return name in self.columns

    def __len__(self):
        return len(self.columns["time"])

    @property
    def time(self):
        return self.columns["time"]

    def gen(self, name):
        return self[f"generator.{name}"]

    def plant(self, name):
        return self[f"plant.{name}"]

    def names(self):
        return list(self.columns)

    def write_csv(self, path):
        names = self.names()
        cols = [self.columns[n] for n in names]
        with open(path, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(names)
            for row in zip(*cols, strict=True):
                w.writerow([_fmt(v) for v in row])

    @classmethod
    def from_rows(cls, rows, names, instances):
        """A master's rows [(time, {instance: {type: values}})] as columns: ``time``, then
        per instance (in the order of ``instances``) its ``names[(instance, type)]`` by
        type, Real, Integer, Boolean."""
        cols = {"time": np.array([r[0] for r in rows])}
        for inst in instances:
            for kind in ("Real", "Integer", "Boolean"):
                names_ = names[(inst, kind)]
                if not names_:
                    continue
                data = np.array([r[1][inst][kind] for r in rows], dtype=float)
                for j, var in enumerate(names_):
                    cols[f"{inst}.{var}"] = data[:, j]
        return cls(cols)

    @classmethod
    def read_csv(cls, path, meta=None):
        with open(path, newline="") as f:
            r = csv.reader(f)
            names = next(r)
            rows = [[float(v) for v in row] for row in r if row]
        data = np.array(rows, dtype=float).reshape(len(rows), len(names))
        return cls({n: data[:, i] for i, n in enumerate(names)}, meta)


def _fmt(v):
    """Shortest text that reads back to the same double (booleans/integers as integers)."""
    if isinstance(v, (bool, np.bool_)):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    f = float(v)
    if math.isfinite(f) and f.is_integer() and abs(f) < 1e15:
        return str(int(f))
    return repr(f)
