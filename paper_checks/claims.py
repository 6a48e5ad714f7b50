"""Claim measurement: each registry ``kind`` is a function of a data provider.

A provider answers ``stable(config, v0, rows=None)`` (boolean k_tilde x alpha0
map, or only the given k_tilde rows), ``speeds(config)``, ``k_tilde()``,
``d_alpha()``, ``returnmap(name)`` and ``forces()``. :class:`ResultsProvider`
reads only ``results/``; variants use a provider that recomputes.
"""

from __future__ import annotations

import math

import numpy as np

from springlegs import metrics

CLAIM_IDS = tuple(f"C{i}" for i in range(1, 11)) + tuple(f"Q{i}" for i in range(1, 10))

#: kinds whose value is a number per configuration (get a tolerance from the noise variants)
QUANTITATIVE = (
    "speed_range",
    "highest_speed",
    "lowest_speed",
    "alpha_widths",
    "stable_cells",
    "minimum_k_tilde",
)
QUALITATIVE = (
    "force_ordering",
    "smallest_region",
    "largest_region",
    "lowest_k_min",
    "widest_alpha",
    "smaller_beta0_larger_region",
    "returnmap_fig7a",
    "returnmap_fig7b",
    "returnmap_fig8",
)
KINDS = QUANTITATIVE + QUALITATIVE


class RegistryError(ValueError):
    """A claims registry entry that names something that does not exist."""


class NotEvaluated(Exception):
    """The results do not hold what a claim needs (e.g. a smoke run's speeds)."""


def check_entry(cid: str, e: dict, configurations: set[str], returnmaps: set[str]) -> None:
    """Raise RegistryError unless entry ``cid`` is well formed and refers to known things."""
    if cid not in CLAIM_IDS:
        raise RegistryError(
            f"claims registry: unknown claim id {cid!r}; known: {', '.join(CLAIM_IDS)}"
        )
    if not isinstance(e, dict):
        raise RegistryError(f"claims registry {cid}: expected a mapping")
    for key in ("claim", "where", "kind", "published", "rounding", "reason"):
        if key not in e:
            raise RegistryError(f"claims registry {cid}: missing key {key!r}")
    if e["kind"] not in KINDS:
        raise RegistryError(
            f"claims registry {cid}.kind: {e['kind']!r} is not one of {', '.join(KINDS)}"
        )
    names = list(e["published"]) if isinstance(e["published"], dict) else []
    names += list(e.get("configurations", []))
    for n in names:
        if n not in configurations:
            raise RegistryError(
                f"claims registry {cid}: configuration {n!r} does not exist; "
                f"configured: {', '.join(sorted(configurations))}"
            )
    if e["kind"] in QUANTITATIVE and not isinstance(e["published"], dict):
        raise RegistryError(f"claims registry {cid}.published: expected configuration -> value")
    for rm in ([e["returnmap"]] if "returnmap" in e else []) + list(e.get("explorations", [])):
        if rm not in returnmaps:
            raise RegistryError(
                f"claims registry {cid}: return map {rm!r} is not configured "
                f"({', '.join(sorted(returnmaps))})"
            )


def check_registry(registry, config: dict) -> None:
    if not isinstance(registry, dict) or not registry:
        raise RegistryError("claims registry: expected a mapping of claim ids")
    for cid, entry in registry.items():
        check_entry(cid, entry, set(config["configurations"]), set(config["returnmaps"]))


# --------------------------------------------------------------------------- helpers
def _need_speed(p, name, v0):
    if float(v0) not in p.speeds(name):
        raise NotEvaluated(f"{name} has no sweep at v0 = {v0} m/s")


def _row(p, k_tilde) -> int:
    k = p.k_tilde()
    j = int(np.argmin(np.abs(k - float(k_tilde))))
    return j


def _per_speed(p, name, v0) -> dict:
    _need_speed(p, name, v0)
    st = p.stable(name, v0)
    a1c, a2c, a1, a2 = metrics.alpha_widths(st, p.d_alpha())
    ki, kv = metrics.minimum_k_tilde(st, p.k_tilde())
    return {
        "stable_cells": int(st.sum()),
        "alpha1": a1,
        "alpha2": a2,
        "alpha1_cells": a1c,
        "alpha2_cells": a2c,
        "k_min": None if ki < 0 else kv,
        "k_min_index": ki,
    }


def _speeds_in(p, names, lo, hi) -> list[float]:
    common = sorted(set.intersection(*(set(p.speeds(n)) for n in names)))
    sel = [v for v in common if lo <= v <= hi]
    if not sel:
        raise NotEvaluated(f"no common sweep speed in [{lo}, {hi}] m/s")
    return sel


# --------------------------------------------------------------------------- quantitative
def m_speed_range(p, e, name):
    j = _row(p, e["k_tilde"])
    v = np.array(p.speeds(name))
    if v.size == 0:
        raise NotEvaluated(f"{name}: no speeds to evaluate")
    st = np.stack([p.stable(name, x, rows=[j])[0] for x in v])  # (v0, alpha0)
    lo, hi, contiguous, n = metrics.speed_range(st, v)
    val = None if n == 0 else [lo, hi]
    det = {
        "k_index": j,
        "k_tilde": float(p.k_tilde()[j]),
        "contiguous": contiguous,
        "speeds_swept": [float(v[0]), float(v[-1])],
    }
    if "paper_sweep" in e:
        # the published range was measured on the paper's sweep: compare on the same speeds
        a, b = e["paper_sweep"]
        inside = (v >= a) & (v <= b)
        if not inside.any():
            raise NotEvaluated(f"{name}: no sweep speed inside the paper's {a}-{b} m/s")
        lo2, hi2, _, n2 = metrics.speed_range(st[inside], v[inside])
        full = val
        val = None if n2 == 0 else [lo2, hi2]
        det["paper's sweep [m/s]"] = [a, b]
        if full != val:
            det["note"] = (
                f"over this run's whole sweep ({v[0]:g}-{v[-1]:g} m/s) the range is "
                f"{'none' if full is None else f'{full[0]:g}-{full[1]:g}'} m/s"
            )
    return val, det


def _stable_speeds(p, name):
    v = p.speeds(name)
    if not v:
        raise NotEvaluated(f"{name}: no speeds to evaluate")
    return [x for x in v if p.stable(name, x).any()], v


def m_highest_speed(p, e, name):
    s, v = _stable_speeds(p, name)
    if not s:
        return None, {}
    return s[-1], {"top_of_sweep": s[-1] == v[-1], "speeds_swept": [v[0], v[-1]]}


def m_lowest_speed(p, e, name):
    s, v = _stable_speeds(p, name)
    if not s:
        return None, {}
    return s[0], {"bottom_of_sweep": s[0] == v[0], "speeds_swept": [v[0], v[-1]]}


def m_alpha_widths(p, e, name):
    r = _per_speed(p, name, e["v0"])
    cells = [r["alpha1_cells"], r["alpha2_cells"]]
    return [r["alpha1"], r["alpha2"]], {"cells": cells, "d_alpha": p.d_alpha()}


def m_stable_cells(p, e, name):
    n = _per_speed(p, name, e["v0"])["stable_cells"]
    return n, {"grid_cells": int(p.stable(name, e["v0"]).size)}


def m_minimum_k_tilde(p, e, name):
    r = _per_speed(p, name, e["v0"])
    return r["k_min"], {"k_index": r["k_min_index"]}


# --------------------------------------------------------------------------- qualitative
def _compare_models(p, e, key, better):
    names = e["configurations"]
    lo, hi = e["speeds"]
    fails = []
    for v in _speeds_in(p, names, lo, hi):
        vals = {n: _per_speed(p, n, v) for n in names}
        if not better(vals[names[0]], [vals[n] for n in names[1:]]):
            fails.append({"v0": v, **{n: [vals[n][k] for k in key] for n in names}})
    return not fails, {
        "compared": names,
        "speeds": [lo, hi],
        "counterexamples": fails[:10],
        "n_counterexamples": len(fails),
    }


def q_smallest_region(p, e):
    return _compare_models(
        p, e, ["stable_cells"], lambda a, bs: all(a["stable_cells"] < b["stable_cells"] for b in bs)
    )


def q_largest_region(p, e):
    return _compare_models(
        p, e, ["stable_cells"], lambda a, bs: all(a["stable_cells"] > b["stable_cells"] for b in bs)
    )


def q_lowest_k_min(p, e):
    inf = math.inf

    def km(r):
        return inf if r["k_min"] is None else r["k_min"]

    return _compare_models(
        p, e, ["k_min"], lambda a, bs: km(a) < inf and all(km(a) < km(b) for b in bs)
    )


def q_widest_alpha(p, e):
    return _compare_models(
        p,
        e,
        ["alpha1", "alpha2"],
        lambda a, bs: all(a["alpha1"] >= b["alpha1"] and a["alpha2"] >= b["alpha2"] for b in bs),
    )


def q_smaller_beta0_larger_region(p, e):
    a, b = e["configurations"]
    ra, rb = _per_speed(p, a, e["v0"]), _per_speed(p, b, e["v0"])
    return ra["stable_cells"] > rb["stable_cells"], {a: ra["stable_cells"], b: rb["stable_cells"]}


def q_force_ordering(p, e):
    f = p.forces()
    x = np.asarray(f["compression"])
    lo = (x > 0) & (x < 0.1)
    hi = (x > 0.1) & (x <= 0.3)
    out = {}
    ok = True

    def where(mask):
        return None if not mask.any() else [float(x[mask].min()), float(x[mask].max())]

    for b in e["beta0"]:
        j, c, s = (np.asarray(f[f"{m}-{b:g}"]) for m in ("jcurve", "constant", "slip"))
        below = bool(np.all(j[lo] < s[lo]) and np.all(j[lo] < c[lo]))
        above = bool(np.all(j[hi] > s[hi]) and np.all(j[hi] > c[hi]))
        out[f"beta0={b:g}: jcurve below slip and constant for dl/l0 < 0.1"] = below
        if not below:
            out[f"beta0={b:g}: dl/l0 where jcurve >= slip (below 0.1)"] = where(lo & (j >= s))
            out[f"beta0={b:g}: dl/l0 where jcurve >= constant (below 0.1)"] = where(lo & (j >= c))
        out[f"beta0={b:g}: jcurve above slip and constant for 0.1 < dl/l0 <= 0.3"] = above
        ok = ok and below and above
    js = [np.asarray(f[f"jcurve-{b:g}"]) for b in sorted(e["beta0"])]
    dec_lo = all(bool(np.all(js[i][lo] >= js[i + 1][lo])) for i in range(len(js) - 1))
    dec_hi = all(bool(np.all(js[i][hi] >= js[i + 1][hi])) for i in range(len(js) - 1))
    inc_hi = all(bool(np.all(js[i][hi] <= js[i + 1][hi])) for i in range(len(js) - 1))
    out["§3.1/§3.2 first subinterval: larger beta0, smaller force"] = dec_lo
    out["§3.1 second subinterval: smaller beta0, larger force"] = dec_hi
    out["§3.2 second subinterval: larger beta0, larger force"] = inc_hi
    return ok and dec_lo and (dec_hi or inc_hi), out


def _fixed(curve):
    fps = curve["fixed_points"]
    return max(fps, key=lambda fp: fp["y"]) if fps else None


def _fixed_points_by(rm, key):
    """Curves sorted by ``key``, their fixed points, whether every curve has one and whether
    the fixed point falls strictly as ``key`` rises."""
    curves = sorted(rm["curves"], key=lambda c: c[key])
    fps = [(_fixed(c), c[key]) for c in curves]
    exist = all(fp is not None for fp, _ in fps)
    falling = exist and all(fps[i][0]["y"] > fps[i + 1][0]["y"] for i in range(len(fps) - 1))
    return curves, fps, exist, falling


def q_returnmap_fig7a(p, e):
    _, fps, exist, ordered = _fixed_points_by(p.returnmap(e["returnmap"]), "beta0")
    det = {f"beta0={b:g}": fp for fp, b in fps}
    det["all curves have a fixed point"] = exist
    det["smaller beta0, higher fixed point"] = ordered
    return exist and ordered, det


def q_returnmap_fig7b(p, e):
    rm = p.returnmap(e["returnmap"])
    curves, fps, exist, ordered = _fixed_points_by(rm, "v0")
    det = {f"v0={v:g}": fp for fp, v in fps}
    for c in curves:
        ok = [y for y, yn in zip(c["y"], c["y_next"], strict=True) if yn is not None]
        det[f"v0={c['v0']:g} defined on y"] = [min(ok), max(ok)] if ok else None
    det["max_compression"] = rm["curves"][0]["max_compression"]
    det["all curves have a fixed point"] = exist
    det["lower speed, higher fixed point"] = ordered
    for name in e.get("explorations", []):  # other readings: reported, never the verdict
        x = p.returnmap(name)
        for c in sorted(x["curves"], key=lambda c: c["v0"]):
            det[
                f"exploration {name} (max_compression {c['max_compression']:g}): v0={c['v0']:g}"
            ] = _fixed(c)
    return exist and ordered, det


def q_returnmap_fig8(p, e):
    rm = p.returnmap(e["returnmap"])
    curves = sorted(rm["curves"], key=lambda c: c["alpha0"])
    fps = [(_fixed(c), c["alpha0"]) for c in curves]
    with_fp = [(fp, a) for fp, a in fps if fp is not None]
    fp_falls = len(with_fp) >= 2 and all(
        with_fp[i][0]["y"] > with_fp[i + 1][0]["y"] for i in range(len(with_fp) - 1)
    )
    # y_{i+1} falls with alpha0 at every y_i where consecutive curves are both defined
    map_falls = True
    for c1, c2 in zip(curves[:-1], curves[1:], strict=True):
        a = dict(zip(np.round(c1["y"], 9), c1["y_next"], strict=True))
        for y, yn in zip(np.round(c2["y"], 9), c2["y_next"], strict=True):
            if y in a and a[y] is not None and yn is not None and not yn < a[y]:
                map_falls = False
    det = {f"alpha0={a:g}": fp for fp, a in fps}
    det["fixed point falls as alpha0 rises"] = fp_falls
    det["y_i+1 falls as alpha0 rises (common y_i)"] = map_falls
    det["curves with a fixed point"] = len(with_fp)
    return fp_falls and map_falls, det


QUANT_FUNCS = {
    "speed_range": m_speed_range,
    "highest_speed": m_highest_speed,
    "lowest_speed": m_lowest_speed,
    "alpha_widths": m_alpha_widths,
    "stable_cells": m_stable_cells,
    "minimum_k_tilde": m_minimum_k_tilde,
}
QUAL_FUNCS = {
    "force_ordering": q_force_ordering,
    "smallest_region": q_smallest_region,
    "largest_region": q_largest_region,
    "lowest_k_min": q_lowest_k_min,
    "widest_alpha": q_widest_alpha,
    "smaller_beta0_larger_region": q_smaller_beta0_larger_region,
    "returnmap_fig7a": q_returnmap_fig7a,
    "returnmap_fig7b": q_returnmap_fig7b,
    "returnmap_fig8": q_returnmap_fig8,
}


def measure(p, cid: str, e: dict) -> dict:
    """Measured value(s) of one claim: {"measured": ..., "details": ...} or not evaluated."""
    try:
        if e["kind"] in QUANT_FUNCS:
            vals, dets = {}, {}
            for name in e["published"]:
                vals[name], dets[name] = QUANT_FUNCS[e["kind"]](p, e, name)
            return {"measured": vals, "details": dets}
        val, det = QUAL_FUNCS[e["kind"]](p, e)
        return {"measured": bool(val), "details": det}
    except NotEvaluated as ex:
        return {"measured": None, "details": {}, "not_evaluated": str(ex)}


def difference(a, b) -> float:
    """Largest elementwise |a - b| of two claim values (None: no value)."""
    if a is None and b is None:
        return 0.0
    if a is None or b is None:
        return math.inf
    a = np.atleast_1d(np.asarray(a, dtype=float))
    b = np.atleast_1d(np.asarray(b, dtype=float))
    if a.shape != b.shape:
        return math.inf
    return float(np.max(np.abs(a - b))) if a.size else 0.0
