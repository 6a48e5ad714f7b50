"""The readings of a config's ``readings`` section and their design: today's reading,
the one-at-a-time set around it, the full factorial of the knobs that moved a claim, its
chunks (one job each), and a reading as the providers' knobs."""

from __future__ import annotations

import copy
import itertools
import json
import re

from springlegs.models import GRAVITY

from ..providers import STABILITY_RULES
from ..values import plain

#: the knobs, in the order the matrix shows them
KNOBS = ("max_compression", "stability", "integrator", "g", "grid")


class ReadingsError(ValueError):
    """A ``readings`` config section that is malformed or disagrees with the study."""


def _label(v) -> str:
    if v is None:
        return "none"
    return f"{v:g}" if isinstance(v, float) else str(v)


def todays_integrator(config: dict) -> dict:
    """The study's stance integrator as a reading names one (its method spelled out)."""
    return {"method": "dop853", **config["integrator"]}


#: keys of the section that say how the work is split into jobs, never what is computed
LAYOUT_KEYS = ("chunks",)


def without_layout(section: dict) -> dict:
    """The section less its job layout (``chunks``, the factorial's shares): what a job
    that does not split the factorial reads, so that re-splitting it reruns only the
    shares and the matrix (Snakemake reruns a job whose params change)."""
    return {k: v for k, v in section.items() if k not in LAYOUT_KEYS}


def check_readings(config: dict) -> dict:
    """The ``readings`` section with today's reading, the study's own, derived from the
    study (so the default study keeps it, whatever the config says): its compression bound,
    "survive" as the stability rule, its integrator (named ``study`` unless the section
    names it) and g, and its grid (which must be square). Today's values join the knobs'
    values when missing. Returns a new section; ReadingsError names a bad key."""
    r = copy.deepcopy(config["readings"])
    for name, st in r["stability"].items():
        if st["rule"] not in STABILITY_RULES:
            raise ReadingsError(f"config key readings.stability.{name}.rule: unknown")
        if st["rule"] != "survive" and "tol" not in st:
            raise ReadingsError(
                f"config key readings.stability.{name}: rule {st['rule']} needs tol"
            )
    for k in r["factorial_exclude"]:
        if k not in KNOBS:
            raise ReadingsError(f"config key readings.factorial_exclude: unknown knob {k!r}")
    g = config["grid"]
    if g["n_k"] != g["n_alpha"]:
        raise ReadingsError(
            f"config key grid: the readings study refines square grids; the study's is "
            f"{g['n_k']} x {g['n_alpha']}"
        )
    mc = float(config["max_compression"])
    if mc not in [v for v in r["max_compression"] if v != "none"]:
        r["max_compression"] = sorted([v for v in r["max_compression"] if v != "none"] + [mc]) + (
            ["none"] if "none" in r["max_compression"] else []
        )
    survive = [n for n, st in r["stability"].items() if st["rule"] == "survive"]
    if not survive:
        r["stability"] = {"survive": {"rule": "survive"}, **r["stability"]}
        survive = ["survive"]
    study_i = todays_integrator(config)
    same = [n for n, v in r["integrator"].items() if v == study_i]
    if not same:
        if "study" in r["integrator"]:
            raise ReadingsError(
                "config key readings.integrator.study: the name of the study's own "
                f"integrator ({study_i}), which it is not"
            )
        r["integrator"] = {"study": study_i, **r["integrator"]}
        same = ["study"]
    if GRAVITY not in [float(v) for v in r["g"]]:
        r["g"] = [GRAVITY] + list(r["g"])
    if g["n_k"] not in r["grid"]:
        r["grid"] = sorted([g["n_k"]] + list(r["grid"]))
    r["today"] = {
        "max_compression": mc,
        "stability": survive[0],
        "integrator": same[0],
        "g": GRAVITY,
        "grid": g["n_k"],
    }
    return r


def group_readings(config: dict, group: str) -> list[dict]:
    """The readings of ``readings.<group>`` (``noise``: the tolerances; ``explain``: the
    readings a finding tries), as the default run computes them for check_claims: each
    value of each knob the group names, the rest at today's (the study's own: its
    max_compression and integrator, g = 9.81, "survive"); a value equal to today's is left
    out. Each is ``{name, slug, knobs, provider}``: ``knobs`` the moved knob as the config
    names it, ``provider`` the same as ComputeProvider knobs. Only the study's keys and the
    group are read, so a config without the rest of ``readings`` has them too."""
    today = {
        "max_compression": float(config["max_compression"]),
        "stability": {"rule": "survive"},
        "integrator": todays_integrator(config),
        "g": GRAVITY,
    }
    out = []
    for k in KNOBS:
        values = config.get("readings", {}).get(group, {}).get(k, [])
        for v in values:
            if k in ("stability", "integrator"):
                provider = {k: dict(values[v])}
            elif k == "max_compression":
                provider = {k: None if v == "none" else float(v)}
            else:
                provider = {k: float(v)}
            if provider[k] == today[k]:
                continue
            name = f"{k}={_label(v)}"
            slug = re.sub(r"[^a-z0-9.+-]+", "-", name.lower()).strip("-")
            out.append({"name": name, "slug": slug, "knobs": {k: v}, "provider": provider})
    return out


def knob_values(section: dict, knob: str) -> list:
    """A knob's values as the readings name them (names for stability and integrator)."""
    return list(section[knob])


def _key(reading: dict) -> tuple:
    return tuple(_label(reading[k]) for k in KNOBS)


def reading_name(reading: dict, today: dict) -> str:
    """A reading's name: the knobs it moves from today's, ``today`` when none."""
    moved = [f"{k}={_label(reading[k])}" for k in KNOBS if reading[k] != today[k]]
    return ", ".join(moved) if moved else "today"


def one_at_a_time(section: dict) -> list[dict]:
    """Today's reading, then each other value of each knob with the rest at today's."""
    today = dict(section["today"])
    out = [today]
    for k in KNOBS:
        for v in knob_values(section, k):
            if v != today[k]:
                out.append({**today, k: v})
    return out


def sensitivity(readings: list[dict]) -> dict:
    """Claim -> the knobs whose one-at-a-time readings change its grid-free value from
    today's (in :data:`KNOBS` order). ``readings``: today's and one-at-a-time readings
    (others are ignored)."""
    today = next(r for r in readings if r["name"] == "today")
    out = {cid: [] for cid in today["claims"]}
    for r in readings:
        moved = [k for k in KNOBS if r["knobs"][k] != today["knobs"][k]]
        if r.get("design", "one-at-a-time") != "one-at-a-time" or len(moved) != 1:
            continue
        for cid, c in today["claims"].items():
            if moved[0] not in out[cid] and _values_key(r["claims"][cid]) != _values_key(c):
                out[cid].append(moved[0])
    return {cid: [k for k in KNOBS if k in ks] for cid, ks in out.items()}


def _values_key(c: dict) -> str:
    """A claim's grid-free values under one reading, as a comparable text."""
    return json.dumps({n: x["gridfree"] for n, x in c.items()}, sort_keys=True, default=plain)


def moving_knobs(oat_doc: dict) -> list[str]:
    """Knobs whose one-at-a-time readings change some claim's value (grid-free units)."""
    moved = {k for ks in sensitivity(oat_doc["readings"]).values() for k in ks}
    return [k for k in KNOBS if k in moved]


def factorial(section: dict, knobs: list[str]) -> list[dict]:
    """Every combination of the given knobs' values (less ``factorial_exclude``), the rest
    at today's value; readings of the one-at-a-time set are left out (computed there)."""
    today = dict(section["today"])
    ks = [k for k in knobs if k not in section["factorial_exclude"]]
    oat = {_key(r) for r in one_at_a_time(section)}
    out = []
    for combo in itertools.product(*(knob_values(section, k) for k in ks)):
        r = {**today, **dict(zip(ks, combo, strict=True))}
        if _key(r) not in oat:
            out.append(r)
    return out


def simulation_key(reading: dict) -> tuple:
    """What a reading recomputes (all but the stability criterion, which the kernels'
    outputs decide for every criterion at once)."""
    return tuple(_label(reading[k]) for k in KNOBS if k != "stability")


def chunk(readings: list[dict], i: int, n: int) -> list[dict]:
    """The ``i``-th of ``n`` shares of ``readings``, whole simulations per share (readings
    that differ only in their stability criterion stay together)."""
    sims = sorted({simulation_key(r) for r in readings})
    mine = {s for j, s in enumerate(sims) if j % n == i}
    return [r for r in readings if simulation_key(r) in mine]


def as_provider_knobs(section: dict, reading: dict) -> dict:
    """A reading as ComputeProvider knobs. Today's compression bound is left to each
    configuration (one may set its own), so that today's reading is the study's."""
    mc = reading["max_compression"]
    out = {
        "integrator": dict(section["integrator"][reading["integrator"]]),
        "g": float(reading["g"]),
        "stability": dict(section["stability"][reading["stability"]]),
    }
    if mc != section["today"]["max_compression"]:
        out["max_compression"] = None if mc == "none" else float(mc)
    return out
