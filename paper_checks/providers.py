"""Data providers for the claims: stored results, or a recomputation with one knob moved."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from springlegs import metrics
from springlegs.simulate import Integrator, cells_at_speed
from springlegs.store import check_store, read_store


class ResultsProvider:
    """Reads only the files it is given: sweep stores, return-map JSON, the Fig. 4 table.

    ``stores`` and ``returnmaps`` map names to paths. With ``expected`` (name -> sweep
    parameters) every store is checked against the configuration (and ``speeds``).
    """

    def __init__(self, stores: dict, returnmaps: dict, forces, expected=None, speeds=None):
        self.ds = {n: read_store(p) for n, p in stores.items()}
        if expected is not None:
            for n, d in self.ds.items():
                check_store(d, stores[n], expected[n], speeds)
        self._returnmaps = {n: Path(p) for n, p in returnmaps.items()}
        self._forces = Path(forces)
        first = self.ds[next(iter(self.ds))]
        self._k = first.k_tilde.values
        self._da = metrics.d_alpha(first)
        self._stable = {n: metrics.stable_mask(d).values for n, d in self.ds.items()}
        self._v = {n: [float(v) for v in d.v0.values] for n, d in self.ds.items()}

    def speeds(self, name):
        return self._v[name]

    def k_tilde(self):
        return self._k

    def d_alpha(self):
        return self._da

    def stable(self, name, v0, rows=None):
        st = self._stable[name][self._v[name].index(float(v0))]
        return st if rows is None else st[list(rows)]

    def returnmap(self, name):
        with open(self._returnmaps[name]) as fh:
            return json.load(fh)

    def forces(self):
        with open(self._forces, newline="") as fh:
            rows = list(csv.DictReader(fh))
        return {k: [float(r[k]) for r in rows] for k in rows[0]}


class ComputeProvider:
    """Recomputes stable maps on demand with a variant's knobs, on given speeds only."""

    def __init__(self, sweep_params: dict, variant: dict, k_tilde, alpha0, speeds):
        self.params = sweep_params  # name -> springlegs.pipeline.config.sweep_params(...)
        self.variant = variant
        self._k = np.asarray(k_tilde, dtype=float)
        self._a = np.asarray(alpha0, dtype=float)
        self._speeds = speeds  # name -> list of speeds visible to the claim
        self._cache = {}

    def with_speeds(self, speeds):
        p = ComputeProvider(self.params, self.variant, self._k, self._a, speeds)
        p._cache = self._cache
        return p

    def speeds(self, name):
        return sorted(self._speeds.get(name, []))

    def k_tilde(self):
        return self._k

    def d_alpha(self):
        return metrics.spacing(self._a)

    def stable(self, name, v0, rows=None):
        rows = tuple(range(self._k.size)) if rows is None else tuple(rows)
        missing = [j for j in rows if (name, float(v0), j) not in self._cache]
        if missing:
            p = self.params[name]
            integ = {**p["integrator"], **self.variant.get("integrator", {})}
            steps, _ = cells_at_speed(
                p["model"],
                p["beta0"],
                float(v0),
                self._k[missing],
                self._a,
                p["max_steps"],
                p["y0"],
                Integrator(integ["rtol"], integ["atol"]),
                max_compression=self.variant.get("max_compression", p["max_compression"]),
            )
            for r, j in enumerate(missing):
                self._cache[(name, float(v0), j)] = steps[r] == p["max_steps"]
        return np.stack([self._cache[(name, float(v0), j)] for j in rows])
