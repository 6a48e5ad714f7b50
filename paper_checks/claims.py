"""Claim measurement: each registry ``kind`` is a function of a data provider.

A provider answers ``stable(config, v0, rows=None)`` (boolean k_tilde x alpha0
map, or only the given k_tilde rows), ``speeds(config)``, ``protocol(config)`` (its
``max_steps`` and ``y0``), ``k_tilde()``, ``alpha0()``, ``d_alpha()``, ``returnmap(name)``
and ``forces()``. :class:`ResultsProvider`
reads only ``results/``; the readings use a provider that recomputes.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np

from springlegs import metrics
from springlegs.errors import ParameterError
from springlegs.simulate import Grid


class RegistryError(ValueError):
    """A claims registry entry that is malformed or names something that does not exist."""


class NotEvaluated(Exception):
    """The results do not hold what a claim needs (e.g. a smoke run's speeds)."""


#: a claim id: a letter and a number (the replication's C1-C10 and Q1-Q9)
CLAIM_ID = re.compile(r"^[A-Z][0-9]+$")
#: keys every entry has: the paper's statement (a template, :func:`claim_text`), where
#: it is, how it is measured, the published value, its rounding and the tolerance's reason
COMMON_KEYS = ("claim", "where", "kind", "published", "rounding", "reason")


def _number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _pair(v):
    return isinstance(v, list) and len(v) == 2 and all(map(_number, v)) and v[0] <= v[1]


def _names(v):
    return isinstance(v, list) and len(v) >= 1 and all(isinstance(x, str) for x in v)


#: the keys of a grid (config ``grid``): the fields of springlegs.simulate.Grid
GRID_KEYS = tuple(f.name for f in fields(Grid))


def _grid(v):
    """A grid as config ``grid`` gives it: every key of :class:`Grid`, values it accepts."""
    if not (isinstance(v, dict) and set(v) == set(GRID_KEYS) and all(map(_number, v.values()))):
        return False
    try:
        Grid(**v)
    except ParameterError:
        return False
    return True


#: the keys of a protocol: what a stable cell is (steps survived, §2.3) and where a run
#: starts (the first apex height [m])
PROTOCOL_KEYS = ("max_steps", "y0")


def _protocol(v):
    """A protocol as the config gives it: ``max_steps`` (a whole number >= 1), ``y0`` [m] > 0."""
    return (
        isinstance(v, dict)
        and set(v) == set(PROTOCOL_KEYS)
        and isinstance(v["max_steps"], int)
        and not isinstance(v["max_steps"], bool)
        and v["max_steps"] >= 1
        and _number(v["y0"])
        and v["y0"] > 0
    )


def _spec(v):
    """A return map's coordinates as config ``returnmaps`` gives them: its ``model`` and
    numbers or lists of numbers (beta0, k_tilde, alpha0, energy or v0)."""
    if not (isinstance(v, dict) and isinstance(v.get("model"), str)):
        return False
    return all(
        _number(x) or (isinstance(x, list) and x and all(map(_number, x)))
        for k, x in v.items()
        if k != "model"
    )


#: key -> (test of its value, what the value must be)
KEY_TYPES = {
    "claim": (lambda v: isinstance(v, str) and v.strip() != "", "a text"),
    "where": (lambda v: isinstance(v, str), "a text"),
    "reason": (lambda v: isinstance(v, str), "a text"),
    "units": (lambda v: isinstance(v, str), "a text"),
    "rounding": (
        lambda v: _number(v) or (isinstance(v, dict) and all(map(_number, v.values()))),
        "a number, or configuration -> number",
    ),
    "k_tilde": (_number, "a number"),
    "v0": (_number, "a speed [m/s]"),
    "speeds": (_pair, "[lowest, highest] speed [m/s]"),
    "paper_sweep": (_pair, "[lowest, highest] speed [m/s]"),
    "configurations": (lambda v: _names(v) and len(v) >= 2, "two or more configuration names"),
    "beta0": (lambda v: isinstance(v, list) and v and all(map(_number, v)), "knee angles [deg]"),
    "compression_split": (_number, "a compression dl/l0 [1]"),
    "compression_max": (_number, "a compression dl/l0 [1]"),
    "returnmap": (lambda v: isinstance(v, str), "a return map name"),
    "explorations": (_names, "a list of return map names"),
    "by": (lambda v: v in ("beta0", "v0", "alpha0"), "one of beta0, v0, alpha0"),
    "grid": (_grid, f"a grid ({', '.join(GRID_KEYS)}, as config key grid)"),
    "protocol": (_protocol, "max_steps (a whole number >= 1) and y0 [m] > 0, as the config's"),
    "spec": (_spec, "a return map's model and coordinates, as config key returnmaps gives them"),
}


@dataclass(frozen=True)
class Kind:
    """How a kind of claim is measured: the function, whether its value is a number per
    configuration (quantitative: it gets a tolerance from the noise readings), and the
    entry keys it requires and allows beyond :data:`COMMON_KEYS`."""

    measure: Callable
    quantitative: bool
    required: tuple[str, ...] = ()
    optional: tuple[str, ...] = ()


#: what a study of one's own does about a name the registry reads and its config lacks
_KEEP = (
    " (a study of your own keeps what the claims read and adds its configurations beside "
    "it, or checks no claims: config claims_registry: null)"
)


def names_read(e: dict) -> tuple[list[str], list[str]]:
    """The configurations and the return maps a registry entry reads (its published
    values' and compared configurations; its return map and explorations)."""
    names = list(e["published"]) if isinstance(e["published"], dict) else []
    names += list(e.get("configurations", []))
    maps = ([e["returnmap"]] if "returnmap" in e else []) + list(e.get("explorations", []))
    return names, maps


def beta0s_read(registry: dict, configurations: dict) -> list[float]:
    """The knee angles [deg] of the configurations the claims of ``registry`` read, sorted
    (the paper's; a study's own legs beside them are not)."""
    names = {n for e in registry.values() for n in names_read(e)[0]}
    return sorted(
        {float(configurations[n]["beta0"]) for n in names if "beta0" in configurations[n]}
    )


def explorations_of(registry: dict, returnmap: str) -> list[str]:
    """The return maps the claims of ``registry`` judged on map ``returnmap`` name as its
    ``explorations``, in the registry's order, each once: the panels its figure draws
    beside it (none for a study with no registry)."""
    names = (
        m
        for e in registry.values()
        if e.get("returnmap") == returnmap
        for m in e.get("explorations", [])
    )
    return list(dict.fromkeys(names))


#: a configuration name that names one of the paper's legs: its model and knee angle [deg]
PAPER_LEG = re.compile(r"^(slip|constant|jcurve)(?:-([0-9]+(?:\.[0-9]+)?))?$")


def paper_leg_mismatch(name: str, c: dict) -> str | None:
    """How configuration ``c`` differs from the paper's leg its ``name`` says ("jcurve-115":
    the jcurve model at beta0 = 115 deg, "slip": SLIP), or None (also for a name that
    names no paper leg)."""
    m = PAPER_LEG.match(name)
    if m is None:
        return None
    model, beta0 = m.group(1), m.group(2)
    same = c.get("model") == model and "spring" not in c
    if beta0 is None:
        same = same and "beta0" not in c
    else:
        same = same and "beta0" in c and float(c["beta0"]) == float(beta0)
    if same:
        return None
    have = c.get("model", "?") + (f" at beta0 = {c['beta0']:g} deg" if "beta0" in c else "")
    if "spring" in c:
        have += " with a spring as data"
    want = model + ("" if beta0 is None else f" at beta0 = {float(beta0):g} deg")
    return f"configuration {name!r} is {have}, not the paper's leg its name says ({want})"


def check_entry(
    cid: str, e: dict, configurations: dict, returnmaps: set[str], fig4_beta0: set[float]
) -> None:
    """Raise RegistryError unless entry ``cid`` is well formed (the closed schema of its
    kind, :data:`KINDS`) and refers to configured things: its configurations (name ->
    configuration; a name of one of the paper's legs is that leg, :data:`PAPER_LEG`), its
    return maps and, for Fig. 4's forces, knee angles [deg] of ``fig4_beta0`` (config
    ``figures.fig4_beta0``, the angles the forces table holds)."""
    if not isinstance(cid, str) or not CLAIM_ID.match(cid):
        raise RegistryError(
            f"claims registry: claim id {cid!r} is not a capital letter and a number (e.g. C1, Q7)"
        )
    if not isinstance(e, dict):
        raise RegistryError(f"claims registry {cid}: expected a mapping")
    for key in COMMON_KEYS:
        if key not in e:
            raise RegistryError(f"claims registry {cid}: missing key {key!r}")
    kind = KINDS.get(e["kind"])
    if kind is None:
        raise RegistryError(
            f"claims registry {cid}.kind: {e['kind']!r} is not one of {', '.join(KINDS)}"
        )
    for key in kind.required:
        if key not in e:
            raise RegistryError(f"claims registry {cid}: kind {e['kind']} needs key {key!r}")
    allowed = set(COMMON_KEYS) | {"units"} | set(kind.required) | set(kind.optional)
    unknown = sorted(set(e) - allowed)
    if unknown:
        raise RegistryError(
            f"claims registry {cid}: unknown key(s) {', '.join(map(repr, unknown))} for kind "
            f"{e['kind']}; allowed: {', '.join(sorted(allowed))}"
        )
    for key, value in e.items():
        if key in KEY_TYPES and not KEY_TYPES[key][0](value):
            raise RegistryError(
                f"claims registry {cid}.{key}: expected {KEY_TYPES[key][1]}, got {value!r}"
            )
    if e["kind"] == "force_ordering":
        missing = [b for b in e["beta0"] if float(b) not in fig4_beta0]
        if missing:
            raise RegistryError(
                f"claims registry {cid}: reads Fig. 4's forces at beta0 = {_text(missing)} "
                f"deg, which figures.fig4_beta0 ({_text(sorted(fig4_beta0))}) does not "
                f"draw{_KEEP}"
            )
    names, maps = names_read(e)
    for n in names:
        if n not in configurations:
            raise RegistryError(
                f"claims registry {cid}: configuration {n!r} does not exist; "
                f"configured: {', '.join(sorted(configurations))}{_KEEP}"
            )
        other = paper_leg_mismatch(n, configurations[n])
        if other:
            raise RegistryError(
                f"claims registry {cid}: {other} (a study of your own adds its legs under "
                "names of their own)"
            )
    if kind.quantitative and not isinstance(e["published"], dict):
        raise RegistryError(f"claims registry {cid}.published: expected configuration -> value")
    if not kind.quantitative and not isinstance(e["published"], bool):
        raise RegistryError(f"claims registry {cid}.published: expected true or false")
    for rm in maps:
        if rm not in returnmaps:
            raise RegistryError(
                f"claims registry {cid}: return map {rm!r} is not configured "
                f"({', '.join(sorted(returnmaps))}){_KEEP}"
            )


def check_registry(registry, config: dict) -> None:
    """Raise RegistryError naming the first malformed entry of ``registry`` (its schema,
    the names it uses, and its claim text rendered against ``config``)."""
    if not isinstance(registry, dict) or not registry:
        raise RegistryError("claims registry: expected a mapping of claim ids")
    for cid, entry in registry.items():
        check_entry(
            cid,
            entry,
            config["configurations"],
            set(config["returnmaps"]),
            {float(b) for b in config["figures"]["fig4_beta0"]},
        )
        try:
            claim_text(entry, config)
        except (KeyError, AttributeError, IndexError, ValueError) as ex:
            raise RegistryError(f"claims registry {cid}.claim: bad placeholder ({ex})") from None


def _text(v) -> str:
    """A value as a claim text shows it: numbers with %g, lists joined by '/'."""
    if isinstance(v, (list, tuple)):
        return "/".join(_text(x) for x in v)
    if _number(v):
        return f"{v:g}"
    return str(v)


#: keys whose [low, high] a claim text shows as "low–high"
_RANGES = ("speeds", "paper_sweep")


class _Fields(dict):
    """Placeholder values of a claim text; ``{map.KEY}`` reads the entry's return map."""

    def __init__(self, e: dict, rm: dict | None):
        super().__init__({k: _text(v) for k, v in e.items() if k != "claim"})
        for k in _RANGES:
            if k in e:
                self[k] = f"{_text(e[k][0])}–{_text(e[k][1])}"
        self["map"] = _MapFields(rm or {})


class _MapFields:
    def __init__(self, rm: dict):
        self._rm = rm

    def __getattr__(self, key):
        if key.startswith("_") or key not in self._rm:
            raise AttributeError(f"the entry's return map has no key {key!r}")
        return _text(self._rm[key])


def claim_text(e: dict, config: dict) -> str:
    """An entry's claim as the report prints it: its ``claim`` template with ``{KEY}``
    filled from the entry (``{v0}``, ``{k_tilde}``, ``{configurations}``...) and
    ``{map.KEY}`` from the configured return map the entry names (what the study
    computes; its entry's ``spec`` is what the paper gives, :func:`_need_spec`), so that no
    number the registry or the config holds is typed twice."""
    rm = config["returnmaps"].get(e.get("returnmap")) if "returnmap" in e else None
    return e["claim"].format_map(_Fields(e, rm))


def rendered(registry: dict, config: dict) -> dict:
    """The registry with every claim text rendered (:func:`claim_text`)."""
    return {cid: {**e, "claim": claim_text(e, config)} for cid, e in registry.items()}


# --------------------------------------------------------------------------- helpers
def _need_speed(p, name, v0):
    if float(v0) not in p.speeds(name):
        raise NotEvaluated(f"{name} has no sweep at v0 = {v0} m/s")


def _row(p, k_tilde) -> int:
    try:
        return metrics.grid_row(p.k_tilde(), k_tilde)
    except ValueError as ex:
        raise NotEvaluated(str(ex)) from None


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


def spans(values, units: str = "", most: int = 6) -> str:
    """Sorted whole numbers as runs, "5, 8–10 m/s"; beyond ``most`` runs, the first ``most``
    and how many numbers there are in all."""
    runs = []
    for v in values:
        if runs and v == runs[-1][1] + 1:
            runs[-1][1] = v
        else:
            runs.append([v, v])
    text = ", ".join(f"{a:g}" if a == b else f"{a:g}–{b:g}" for a, b in runs[:most]) + units
    return text if len(runs) <= most else f"{text}, … ({len(values)} in all)"


def unswept(read, lo, hi) -> list[float]:
    """The whole speeds [m/s] from ``lo`` to ``hi`` not in ``read``: where a stable speed
    the sweep does not see may lie (the ``unswept_below`` / ``unswept_above`` details, and
    the speeds beyond a sweep's top or bottom, :func:`paper_checks.verdicts.censored`)."""
    have = set(read)
    return [float(x) for x in range(math.ceil(lo), math.floor(hi) + 1) if float(x) not in have]


def _speeds_in(p, names, lo, hi) -> list[float]:
    """Every whole speed [m/s] from ``lo`` to ``hi``, the paper's sweep being whole m/s: a
    claim over an interval is judged at each, so a study that sweeps only some of them
    (or one configuration's sweep that lacks some) has it not evaluated."""
    want = unswept([], lo, hi)
    if not want:
        raise NotEvaluated(f"no whole speed in [{lo:g}, {hi:g}] m/s")
    for n in names:
        missing = unswept(p.speeds(n), lo, hi)
        if missing:
            raise NotEvaluated(
                f"{n} has no sweep at {spans(missing, ' m/s')}, of the whole speeds "
                f"{lo:g}–{hi:g} m/s the claim is over"
            )
    return want


# --------------------------------------------------------------------------- quantitative
def whole(speeds) -> list[float]:
    """The whole speeds [m/s] of ``speeds``, sorted: the paper swept whole m/s, and its speed
    claims (C1–C5) are read on those alone."""
    return sorted(float(x) for x in speeds if float(x).is_integer())


def _whole_speeds(p, name) -> list[float]:
    """The whole speeds [m/s] swept for ``name``, sorted: the paper swept whole m/s, and its
    speed claims (C1–C5) are read on those alone."""
    v = p.speeds(name)
    if not v:
        raise NotEvaluated(f"{name}: no speeds to evaluate")
    out = whole(v)
    if not out:
        raise NotEvaluated(f"{name}: no whole speed swept (the paper's speeds are whole m/s)")
    return out


def _open_ends(det: dict, below: list, above: list) -> dict:
    """``det`` with the unswept speeds that could hold a lower / upper end (none: no key)."""
    if below:
        det["unswept_below"] = below
    if above:
        det["unswept_above"] = above
    return det


def m_speed_range(p, e, name):
    j = _row(p, e["k_tilde"])
    v = np.array(_whole_speeds(p, name))
    st = np.stack([p.stable(name, x, rows=[j])[0] for x in v])  # (v0, alpha0)
    lo, hi, contiguous, n = metrics.speed_range(st, v)
    val = None if n == 0 else [lo, hi]
    det = {
        "k_index": j,
        "k_tilde": float(p.k_tilde()[j]),
        "contiguous": contiguous,
        "speeds_swept": [float(v[0]), float(v[-1])],
    }
    a, b = float(v[0]), float(v[-1])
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
        if full != val:  # the paper's sweep lies inside the whole one: full is not None
            det["note"] = (
                f"over this run's whole sweep ({v[0]:g}-{v[-1]:g} m/s) the range is "
                f"{full[0]:g}-{full[1]:g} m/s"
            )
    gaps = unswept(v, a, b)
    if val is None:
        return val, _open_ends(det, gaps, gaps)
    return val, _open_ends(det, [g for g in gaps if g < val[0]], [g for g in gaps if g > val[1]])


def _stable_speeds(p, name):
    v = _whole_speeds(p, name)
    return [x for x in v if p.stable(name, x).any()], v


def m_highest_speed(p, e, name):
    s, v = _stable_speeds(p, name)
    gaps = unswept(v, v[0], v[-1])
    if not s:
        return None, _open_ends({"speeds_swept": [v[0], v[-1]]}, [], gaps)
    det = {"top_of_sweep": s[-1] == v[-1], "speeds_swept": [v[0], v[-1]]}
    return s[-1], _open_ends(det, [], [g for g in gaps if g > s[-1]])


def m_lowest_speed(p, e, name):
    s, v = _stable_speeds(p, name)
    gaps = unswept(v, v[0], v[-1])
    if not s:
        return None, _open_ends({"speeds_swept": [v[0], v[-1]]}, gaps, [])
    det = {"bottom_of_sweep": s[0] == v[0], "speeds_swept": [v[0], v[-1]]}
    return s[0], _open_ends(det, [g for g in gaps if g < s[0]], [])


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
    larger = ra["stable_cells"] > rb["stable_cells"]
    det = {a: ra["stable_cells"], b: rb["stable_cells"]}
    det[f"{a} has more stable cells than {b} at v0 = {e['v0']:g} m/s"] = larger
    return larger, det


def q_force_ordering(p, e):
    f = p.forces()
    x = np.asarray(f["compression"])
    split, top = e["compression_split"], e["compression_max"]
    lo = (x > 0) & (x < split)
    hi = (x > split) & (x <= top)
    out = {}
    ok = True

    def where(mask):
        return None if not mask.any() else [float(x[mask].min()), float(x[mask].max())]

    for b in e["beta0"]:
        j, c, s = (np.asarray(f[f"{m}-{b:g}"]) for m in ("jcurve", "constant", "slip"))
        below = bool(np.all(j[lo] < s[lo]) and np.all(j[lo] < c[lo]))
        above = bool(np.all(j[hi] > s[hi]) and np.all(j[hi] > c[hi]))
        out[f"beta0={b:g}: jcurve below slip and constant for dl/l0 < {split:g}"] = below
        if not below:
            out[f"beta0={b:g}: dl/l0 where jcurve >= slip (below {split:g})"] = where(lo & (j >= s))
            out[f"beta0={b:g}: dl/l0 where jcurve >= constant (below {split:g})"] = where(
                lo & (j >= c)
            )
        out[f"beta0={b:g}: jcurve above slip and constant for {split:g} < dl/l0 <= {top:g}"] = above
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


def _without_fixed_point(fps, key, curves) -> dict:
    """The details entries naming the curves with no fixed point and how far up each map
    was searched for one (none: no entry); ``curves`` in the order of ``fps``."""
    lacking = [(v, c) for (fp, v), c in zip(fps, curves, strict=True) if fp is None]
    if not lacking:
        return {}
    return {
        "curves without a fixed point": f"{key} = {', '.join(f'{v:g}' for v, _ in lacking)}",
        "searched for one up to y [m]": {f"{key}={v:g}": c["searched_to"] for v, c in lacking},
    }


#: how a fixed-point ordering is said, per return-map parameter
_ORDER_WORDS = {"beta0": "smaller beta0", "v0": "lower speed", "alpha0": "smaller alpha0"}


def q_returnmap_fixed_points(p, e):
    """Every curve of the map has a fixed point, and the fixed point is higher the smaller
    the curves' parameter ``by`` (Fig. 7a by beta0, Fig. 7b by speed). The maps of
    ``explorations`` (other readings) are reported, never the verdict."""
    by = e["by"]
    rm = p.returnmap(e["returnmap"])
    curves, fps, exist, ordered = _fixed_points_by(rm, by)
    det = {f"{by}={v:g}": fp for fp, v in fps}
    if by != "beta0":
        for c in curves:
            ok = [y for y, yn in zip(c["y"], c["y_next"], strict=True) if yn is not None]
            det[f"{by}={c[by]:g} defined on y"] = [min(ok), max(ok)] if ok else None
        det["max_compression"] = rm["curves"][0]["max_compression"]
    det["all curves have a fixed point"] = exist
    det.update(_without_fixed_point(fps, by, curves))
    det[f"{_ORDER_WORDS[by]}, higher fixed point"] = ordered

    def judge(x, _name):
        _, _, x_exist, x_ordered = _fixed_points_by(x, by)
        return "holds" if x_exist and x_ordered else "does not hold"

    det.update(_explorations(p, e, by, judge))
    return exist and ordered, det


def _explorations(p, e, by, judge) -> dict:
    """The details entries of the entry's ``explorations`` (maps at other readings or
    coordinates, reported beside the verdict, never in it): each curve's fixed point by
    ``by``, and what the claim does on the map (``judge``: map, name -> "holds" or "does
    not hold ...", or :class:`NotEvaluated` for a map the claim cannot be judged on)."""
    det = {}
    for name in e.get("explorations", []):
        x = p.returnmap(name)
        for c in sorted(x["curves"], key=lambda c: c[by]):
            mc = c["max_compression"]  # None: a reading without the bound
            bound = "none" if mc is None else f"{mc:g}"
            det[f"exploration {name} (max_compression {bound}): {by}={c[by]:g}"] = _fixed(c)
        try:
            verdict = judge(x, name)
        except NotEvaluated as why:
            verdict = f"not evaluated ({why})"
        det[f"the claim under exploration {name}"] = verdict
    return det


def _y_next_at(curve, ys) -> np.ndarray:
    """The curve's y_i+1 [m] at apex heights ``ys`` [m]: its own value on a grid point where
    it is defined, linear between two neighbouring defined grid points, NaN elsewhere (a
    fall, or outside the curve's grid)."""
    y = np.asarray(curve["y"], dtype=float)
    yn = np.array([np.nan if v is None else v for v in curve["y_next"]], dtype=float)
    ys = np.asarray(ys, dtype=float)
    i = np.clip(np.searchsorted(y, ys, side="right") - 1, 0, len(y) - 1)
    on = (y[i] == ys) & np.isfinite(yn[i])
    j = np.minimum(i + 1, len(y) - 1)
    inside = (j > i) & (y[i] < ys) & np.isfinite(yn[i]) & np.isfinite(yn[j])
    t = (ys - y[i]) / np.where(j > i, y[j] - y[i], 1.0)
    out = np.full(ys.shape, np.nan)
    out[on] = yn[i][on]
    out[inside] = (yn[i] + t * (yn[j] - yn[i]))[inside]
    return out


def _y_next_falls(c1, c2) -> tuple[int, int]:
    """(apex heights compared, of which y_i+1 is not lower on ``c2``): at every grid point of
    either curve where both are defined (:func:`_y_next_at`), since each curve's grid
    starts at its own touchdown height l0*sin(alpha0) and the grids share no point."""
    ys = np.union1d(c1["y"], c2["y"])
    a, b = _y_next_at(c1, ys), _y_next_at(c2, ys)
    both = np.isfinite(a) & np.isfinite(b)
    return int(both.sum()), int(np.sum(both & ~(b < a)))


def q_returnmap_alpha0_order(p, e):
    """Fig. 8: every curve has a fixed point, the fixed point falls as alpha0 rises, and at
    every apex height where two curves of neighbouring alpha0 are both defined, y_i+1 is
    lower on the larger alpha0. Curves without a fixed point make the claim fail; no apex
    height in common makes it not evaluated. The maps of ``explorations`` (other angles of
    attack, say: the paper names none) are reported, never the verdict."""
    name = e["returnmap"]
    ok, det, _ = _alpha0_order(p.returnmap(name), name)
    det.update(_explorations(p, e, "alpha0", _alpha0_order_on))
    return ok, det


def _alpha0_order_on(rm, name) -> str:
    """Fig. 8's claim on an exploration's map: "holds", or "does not hold" and which parts
    fail (curves without a fixed point, or the fixed points' order; each pair of
    neighbouring curves where y_i+1 is not lower on the larger alpha0)."""
    ok, det, pairs = _alpha0_order(rm, name)
    if ok:
        return "holds"
    parts = []
    if not det["all curves have a fixed point"]:
        parts.append(f"no fixed point at {det['curves without a fixed point']}")
    elif not det["fixed point falls as alpha0 rises"]:
        parts.append("the fixed point does not fall as alpha0 rises")
    parts += [
        f"y_i+1 not lower on alpha0 = {a2:g} than on {a1:g} at {bad} of {n} common apex heights"
        for a1, a2, n, bad in pairs
        if bad
    ]
    return f"does not hold ({'; '.join(parts)})"


def _alpha0_order(rm, name) -> tuple[bool, dict, list]:
    """Whether Fig. 8's claim holds on the return map ``rm`` (named ``name``), its details
    (:func:`q_returnmap_alpha0_order`), and per pair of neighbouring curves (alpha0, the
    next alpha0 [deg], apex heights compared, of which y_i+1 is not lower on the next)."""
    if len(rm["curves"]) < 2:
        raise NotEvaluated(f"{name} has {len(rm['curves'])} curve: no order to compare")
    curves, fps, exist, fp_falls = _fixed_points_by(rm, "alpha0")
    det = {f"alpha0={a:g}": fp for fp, a in fps}
    det["curves with a fixed point"] = f"{sum(fp is not None for fp, _ in fps)} of {len(fps)}"
    det["all curves have a fixed point"] = exist
    det.update(_without_fixed_point(fps, "alpha0", curves))
    det["fixed point falls as alpha0 rises"] = fp_falls
    pairs = [
        (c1["alpha0"], c2["alpha0"], *_y_next_falls(c1, c2))
        for c1, c2 in zip(curves[:-1], curves[1:], strict=True)
    ]
    for a1, a2, n, _ in pairs:
        det[f"alpha0={a1:g} vs {a2:g}: apex heights compared"] = n
    compared, not_lower = sum(x[2] for x in pairs), sum(x[3] for x in pairs)
    if compared == 0:
        raise NotEvaluated("no apex height where two neighbouring curves are both defined")
    det["y_i+1 falls as alpha0 rises (common y_i)"] = not_lower == 0
    det["apex heights where y_i+1 does not fall"] = f"{not_lower} of {compared}"
    return exist and fp_falls and not_lower == 0, det, pairs


_COMPARE = ("speeds", "configurations", "protocol")
#: every kind of claim, its measuring function and its keys (the registry's closed schema);
#: a kind that reads stable cells requires the protocol they were counted under
KINDS = {
    "speed_range": Kind(m_speed_range, True, ("k_tilde", "protocol"), ("paper_sweep",)),
    "highest_speed": Kind(m_highest_speed, True, ("protocol",)),
    "lowest_speed": Kind(m_lowest_speed, True, ("protocol",)),
    "alpha_widths": Kind(m_alpha_widths, True, ("v0", "grid", "protocol")),
    "stable_cells": Kind(m_stable_cells, True, ("v0", "grid", "protocol")),
    "minimum_k_tilde": Kind(m_minimum_k_tilde, True, ("v0", "grid", "protocol")),
    "force_ordering": Kind(
        q_force_ordering, False, ("beta0", "compression_split", "compression_max")
    ),
    "smallest_region": Kind(q_smallest_region, False, _COMPARE),
    "largest_region": Kind(q_largest_region, False, _COMPARE),
    "lowest_k_min": Kind(q_lowest_k_min, False, _COMPARE),
    "widest_alpha": Kind(q_widest_alpha, False, _COMPARE),
    "smaller_beta0_larger_region": Kind(
        q_smaller_beta0_larger_region, False, ("v0", "configurations", "protocol")
    ),
    "returnmap_fixed_points": Kind(
        q_returnmap_fixed_points, False, ("returnmap", "by", "spec"), ("explorations",)
    ),
    "returnmap_alpha0_order": Kind(
        q_returnmap_alpha0_order, False, ("returnmap", "spec"), ("explorations",)
    ),
}
QUANTITATIVE = tuple(k for k, v in KINDS.items() if v.quantitative)
QUALITATIVE = tuple(k for k, v in KINDS.items() if not v.quantitative)


def _grid_text(k_tilde, alpha0) -> str:
    return (
        f"{len(k_tilde)} k~ rows {k_tilde[0]:g}–{k_tilde[-1]:g} x {len(alpha0)} alpha0 "
        f"columns {alpha0[0]:g}–{alpha0[-1]:g} deg"
    )


def _need_grid(p, grid: dict) -> None:
    """A value counted in grid cells or spacings (the kinds whose entries carry ``grid``)
    is judged on the grid its published value was read on, never across grids."""
    g = Grid(**grid)
    k, a = g.k_tilde, g.alpha0
    pk, pa = np.asarray(p.k_tilde(), dtype=float), np.asarray(p.alpha0(), dtype=float)
    if pk.shape == k.shape and pa.shape == a.shape and np.allclose(pk, k) and np.allclose(pa, a):
        return
    raise NotEvaluated(
        f"counted on this run's grid ({_grid_text(pk, pa)}), not on the one its published "
        f"value was read on ({_grid_text(k, a)})"
    )


def _protocol_text(pr: dict) -> str:
    return f"{pr['max_steps']} steps survived from a {pr['y0']:g} m apex"


def _need_protocol(p, e: dict) -> None:
    """A claim on stable cells is judged only on cells counted under the protocol of its
    published value (the entry's ``protocol``): another number of steps, or another first
    apex, is another experiment."""
    want = {"max_steps": int(e["protocol"]["max_steps"]), "y0": float(e["protocol"]["y0"])}
    for name in names_read(e)[0]:
        have = p.protocol(name)  # as the providers give it: an int and a float
        if have != want:
            raise NotEvaluated(
                f"{name}: a stable cell here is {_protocol_text(have)}, not the "
                f"{_protocol_text(want)} its published value was counted with"
            )


def _as_floats(v):
    return [float(x) for x in v] if isinstance(v, list) else float(v)


def _need_spec(p, e: dict) -> None:
    """A claim on a return map is judged only on the map its published value was read on
    (the entry's ``spec``: the model and coordinates the paper gives for its figure). The
    curves' own dimension (the claim's ``by``; alpha0 for Fig. 8) must hold the values the
    paper names and may hold more; every other coordinate is the paper's."""
    have = p.returnmap(e["returnmap"])["spec"]
    along = e.get("by", "alpha0")
    off = []
    for key, want in e["spec"].items():
        got = have.get(key)
        if got is None:
            off.append(f"no {key} (the paper's {_text(want)})")
        elif key == "model":
            if got != want:
                off.append(f"model {got} (the paper's {want})")
        elif key == along:
            lacks = sorted(set(_as_floats(want)) - set(_as_floats(got)))
            if lacks:
                off.append(f"{key} {_text(got)}, without the paper's {_text(lacks)}")
        elif _as_floats(got) != _as_floats(want):
            off.append(f"{key} {_text(got)} (the paper's {_text(want)})")
    if off:
        raise NotEvaluated(
            f"{e['returnmap']} is computed at other coordinates than the paper's figure: "
            + "; ".join(off)
        )


def measure(p, cid: str, e: dict, grid_free: bool = False) -> dict:
    """Measured value(s) of one claim: {"measured": ..., "details": ...} or not evaluated.

    A claim counted on a grid (its entry's ``grid``) is measured only on that grid, unless
    ``grid_free``: the caller compares it in grid-free units (the readings study). A claim
    on stable cells (its entry's ``protocol``) is measured only on cells of that protocol."""
    kind = KINDS[e["kind"]]
    try:
        if "grid" in e and not grid_free:
            _need_grid(p, e["grid"])
        if "protocol" in e:
            _need_protocol(p, e)
        if "spec" in e:
            _need_spec(p, e)
        if kind.quantitative:
            vals, dets = {}, {}
            for name in e["published"]:
                vals[name], dets[name] = kind.measure(p, e, name)
            return {"measured": vals, "details": dets}
        val, det = kind.measure(p, e)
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
