"""Which speeds a claim is recomputed at under other knobs (any reading).

One policy for every reading (those check_claims computes and the readings study's): the claim's own
speed for the per-speed claims; one k~ row at every speed for a speed range; and for the
highest / lowest stable speed a walk in the study's speed step from the study's value to
the boundary under the new knobs (outward while stable, inward until stable), so a
boundary that moves by any number of steps is found, never only one step either side. The
walks step through whole speeds alone, the only ones those claims read
(``paper_checks.claims``: the paper swept whole m/s), whatever else the study sweeps.
"""

from __future__ import annotations

from springlegs import metrics

from .claims import whole


def study_start(registry: dict, per_speed: dict) -> dict:
    """Claim -> configuration -> the study's own highest / lowest stable speed, where a
    walk starts (``per_speed``: configuration -> the study's per-speed metrics CSV); empty
    for the other claims."""
    out = {}
    for cid, e in registry.items():
        out[cid] = {}
        if e["kind"] not in ("highest_speed", "lowest_speed"):
            continue
        for name in e["published"]:
            rows = metrics.read_csv(per_speed[name])
            stable = whole(r["v0"] for r in rows if r["stable_cells"] > 0)
            if stable:
                out[cid][name] = stable[-1] if e["kind"] == "highest_speed" else stable[0]
    return out


def walk(p, name, start, allowed, up):
    """Speeds from ``start`` towards the reading's highest (``up``) or lowest stable speed:
    outward while stable, inward until stable. Returns the speeds visited."""
    v = sorted(allowed)
    i = v.index(start) if start in v else (len(v) - 1 if up else 0)
    step = 1 if up else -1
    seen = [v[i]]
    if p.stable(name, v[i]).any():
        while 0 <= i + step < len(v):
            i += step
            seen.append(v[i])
            if not p.stable(name, v[i]).any():
                break
    else:
        while 0 <= i - step < len(v):
            i -= step
            seen.append(v[i])
            if p.stable(name, v[i]).any():
                break
    return sorted(seen)


def probes(entry: dict, p, base: dict, allowed: list[float]) -> dict:
    """Speeds per configuration a claim needs under other knobs (module docstring): ``p``
    the provider computing under them, ``base`` the claim's value per configuration under
    the study's own knobs (the walks' start; None: from the far end of ``allowed``)."""
    out = {}
    for name in entry["published"]:
        if "v0" in entry:
            out[name] = [float(entry["v0"])] if float(entry["v0"]) in allowed else []
        elif entry["kind"] == "speed_range":
            out[name] = list(allowed)
        else:
            up = entry["kind"] == "highest_speed"
            speeds = whole(allowed)
            if not speeds:  # the claim says so (no whole speed swept)
                out[name] = []
                continue
            start = base.get(name)
            start = (speeds[-1] if up else speeds[0]) if start is None else float(start)
            out[name] = walk(p, name, start, speeds, up)
    return out
