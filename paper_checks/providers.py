"""Data providers for the claims: stored results, or a recomputation with one knob moved."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from springlegs import metrics
from springlegs.falls import Fall
from springlegs.models import GRAVITY
from springlegs.simulate import Integrator, cells_at_speed


class ResultsProvider:
    """Reads only the files it is given: sweep stores, return-map JSON, the Fig. 4 table.

    ``stores`` and ``returnmaps`` map names to paths. With ``expected`` (name -> sweep
    parameters) every store is checked against the configuration (and ``speeds``).
    """

    def __init__(self, stores: dict, returnmaps: dict, forces, expected=None, speeds=None):
        # xarray and zarr only where stores are read (the workflow imports this module's
        # callers at every Snakemake start, where none is)
        from springlegs.store import check_store, read_store

        self.ds = {n: read_store(p) for n, p in stores.items()}
        if expected is not None:
            for n, d in self.ds.items():
                check_store(d, stores[n], expected[n], speeds)
        self._returnmaps = {n: Path(p) for n, p in returnmaps.items()}
        self._forces = Path(forces)
        first = self.ds[next(iter(self.ds))]
        self._k = first.k_tilde.values
        self._a = first.alpha0.values
        self._da = metrics.d_alpha(first)
        self._stable = {n: metrics.stable_mask(d).values for n, d in self.ds.items()}
        self._v = {n: [float(v) for v in d.v0.values] for n, d in self.ds.items()}

    def speeds(self, name):
        return self._v[name]

    def protocol(self, name):
        """What a stable cell of ``name``'s store is: ``max_steps`` survived from ``y0`` [m]."""
        a = self.ds[name].attrs
        return {"max_steps": int(a["max_steps"]), "y0": float(a["y0"])}

    def k_tilde(self):
        return self._k

    def alpha0(self):
        return self._a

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


#: how a cell that completed max_steps counts as stable (a reading's ``stability``):
#: "survive" (today), "period1" (its last two apex heights within ``tol`` [m]), or
#: "period12" (the last two, or the last and the one before it, within ``tol``)
STABILITY_RULES = ("survive", "period1", "period12")


def stability_rule(stability: dict | None) -> str:
    """The rule of a stability criterion (``STABILITY_RULES``); none given: survival."""
    return "survive" if not stability else stability["rule"]


def stable_cells(steps, conv, max_steps: int, stability: dict | None):
    """Boolean map of the stable cells under a stability criterion (``STABILITY_RULES``).

    ``steps``: steps-to-fall; ``conv``: the kernel's period-1 / period-2 distances of the
    final apex [m] (``simulate.cells_at_speeds(convergence=True)``), last axis 2."""
    done = np.asarray(steps) == max_steps
    rule = stability_rule(stability)
    if rule == "survive":
        return done
    d1, d2 = conv[..., 0], conv[..., 1]
    if rule == "period1":
        return done & (d1 <= stability["tol"])
    if rule == "period12":
        return done & ((d1 <= stability["tol"]) | (d2 <= stability["tol"]))
    raise ValueError(f"stability rule must be one of {', '.join(STABILITY_RULES)}, got {rule!r}")


def simulation_knobs(params: dict, knobs: dict) -> tuple:
    """The knobs that decide a recomputation of one configuration, one spelling per
    simulation: integrator (``simulate.Integrator.as_dict``: DOP853 named or by default
    is one), max_compression (None: no bound) and g [m/s^2] (the model's, 9.81, when not
    set). ``knobs`` (a reading's) replace the configuration's."""
    integ = Integrator(**{**params["integrator"], **knobs.get("integrator", {})})
    mc = knobs.get("max_compression", params["max_compression"])
    return (
        tuple(sorted(integ.as_dict().items())),
        mc,
        float(knobs.get("g", GRAVITY)),
    )


class ComputeProvider:
    """Recomputes stable maps on demand with a reading's knobs, on given
    speeds only.

    ``knobs`` may set ``integrator`` (rtol, atol, method, dt), ``max_compression``
    (None: no over-compression bound), ``g`` [m/s^2] and ``stability`` (``{rule, tol}``,
    :func:`stable_cells`). Maps are cached per (configuration, simulation knobs, v0,
    k_tilde row) in ``cache`` (shared by :meth:`with_speeds` and by readings that differ
    only in their stability criterion: the kernels return what every criterion needs); the
    key holds the grid's values, so providers of two grids of one size never share a map.
    """

    def __init__(
        self, sweep_params: dict, knobs: dict, k_tilde, alpha0, speeds, cache=None, base=None
    ):
        self.params = sweep_params  # name -> springlegs.pipeline.config.sweep_params(...)
        self.knobs = knobs
        self._k = np.asarray(k_tilde, dtype=float)
        self._a = np.asarray(alpha0, dtype=float)
        self._speeds = speeds  # name -> list of speeds visible to the claim
        self._cache = {} if cache is None else cache
        #: name -> the path of the configuration's own store (the study's), whose cells a
        #: looser compression bound may reuse (:meth:`_reuses_base`); opened when first needed
        self._base = base or {}
        #: number of cells computed by this provider and those sharing its cache
        self.cells = self._cache.setdefault("__cells__", [0])

    def with_speeds(self, speeds):
        return ComputeProvider(
            self.params, self.knobs, self._k, self._a, speeds, self._cache, self._base
        )

    def _reuses_base(self, name: str):
        """The configuration's own store (read and checked against it) when cells may be
        taken from it, else None: the knobs differ from the configuration's only by a looser
        compression bound, and the stability criterion is survival (the store holds no
        convergence distances).

        Exact, not an approximation: the bound enters a run only as the over-compression
        event (``kernels.stance``), which never changes a step, so a cell that did not fall
        by over-compression under the tighter bound runs the same steps under the looser
        one, to the same end. Only the cells that fell by over-compression are computed
        again (``tests/test_readings.py`` compares with computing every cell)."""
        path = self._base.get(name)
        if path is None or stability_rule(self.knobs.get("stability")) != "survive":
            return None
        p = self.params[name]
        own = simulation_knobs(p, {})
        integ, mc, g = simulation_knobs(p, self.knobs)
        if (integ, g) != (own[0], own[2]) or own[1] is None or not (mc is None or mc > own[1]):
            return None
        stores = self._cache.setdefault("__stores__", {})
        if name not in stores:
            from springlegs.store import check_store, read_store

            stores[name] = check_store(read_store(path), path, p)
        ds = stores[name]
        same_grid = np.array_equal(ds.k_tilde.values, self._k) and np.array_equal(
            ds.alpha0.values, self._a
        )
        return ds if same_grid else None

    def speeds(self, name):
        return sorted(self._speeds.get(name, []))

    def protocol(self, name):
        """What a stable cell of ``name`` is: ``max_steps`` survived from ``y0`` [m] (the
        study's: no reading moves them)."""
        p = self.params[name]
        return {"max_steps": int(p["max_steps"]), "y0": float(p["y0"])}

    def k_tilde(self):
        return self._k

    def alpha0(self):
        return self._a

    def d_alpha(self):
        return metrics.spacing(self._a)

    def stable(self, name, v0, rows=None):
        rows = tuple(range(self._k.size)) if rows is None else tuple(rows)
        p = self.params[name]
        sim = simulation_knobs(p, self.knobs)
        base = self._reuses_base(name)
        # reused cells have no convergence distances: their entries are kept apart
        key = (name, sim, self._k.tobytes(), self._a.tobytes(), float(v0), base is not None)
        missing = [j for j in rows if key + (j,) not in self._cache]
        if missing:
            integ, mc, g = sim
            leg_kw = {"max_compression": mc, "g": g}
            if p.get("spring") is not None:
                leg_kw["spring"] = p["spring"]

            def compute(k_rows, alphas):
                steps, _fall, conv = cells_at_speed(
                    p["model"],
                    p["beta0"],
                    float(v0),
                    k_rows,
                    alphas,
                    p["max_steps"],
                    p["y0"],
                    Integrator(**dict(integ)),
                    convergence=True,
                    **leg_kw,
                )
                self.cells[0] += steps.size
                return steps, conv

            if base is not None:
                if float(v0) not in base.v0.values:
                    from springlegs.store import StoreError

                    raise StoreError(
                        f"{self._base[name]}: no sweep at v0 = {float(v0):g} m/s, which the "
                        f"claims probe (the store has {base.v0.values.min():g}-"
                        f"{base.v0.values.max():g} m/s)"
                    )
                ds = base.sel(v0=float(v0))
                steps = ds.steps.values[missing].copy()
                conv = np.full(steps.shape + (2,), np.nan)
                again = ds.fall.values[missing] == int(Fall.OVER_COMPRESSION)
                for r, j in enumerate(missing):
                    if again[r].any():
                        s, c = compute(self._k[[j]], self._a[again[r]])
                        steps[r, again[r]], conv[r, again[r]] = s[0], c[0]
            else:
                steps, conv = compute(self._k[missing], self._a)
            for r, j in enumerate(missing):
                self._cache[key + (j,)] = (steps[r], conv[r])
        st = [self._cache[key + (j,)] for j in rows]
        return stable_cells(
            np.stack([s for s, _ in st]),
            np.stack([c for _, c in st]),
            p["max_steps"],
            self.knobs.get("stability"),
        )
