"""Stage 2 jobs: the metrics of a sweep (spec §4) and the Fig. 4 force table."""

from __future__ import annotations

import numpy as np

from ... import metrics
from ...models import leg
from ...store import check_store, read_store


def sweep_metrics(
    store: str, params: dict, speeds: list[float], out_per_speed: str, out_per_k: str
) -> None:
    """Per-speed and per-k_tilde metrics of one sweep store as CSV.

    The store is first checked against the configuration (``params``, ``speeds``).
    """
    ds = check_store(read_store(store), store, params, speeds)
    metrics.write_csv(metrics.per_speed(ds), out_per_speed)
    metrics.write_csv(metrics.per_k_tilde(ds), out_per_k)


def fig4_force_table(
    beta0s, max_compression: float = 0.3, n: int = 301, extra: dict | None = None, **leg_kw
) -> dict:
    """Normalised force F/F10% vs compression dl/l0 in [0, max] for every model and beta0
    [deg]: column name -> values (``compression``, ``{model}-{beta0}``), then one column
    ``config:{name}`` per leg of ``extra`` (name -> model, beta0, spring: the configurations
    those columns do not draw, ``config.fig4_extra_legs``).

    SLIP has no knee: its column is the same for every beta0 (kept per beta0 so that
    each beta0 has its three curves side by side). ``leg_kw``: other leg fields (e.g. g).
    """
    x = np.linspace(0.0, max_compression, n)
    cols = {"compression": x}
    for b in beta0s:
        for model in ("slip", "constant", "jcurve"):
            m = leg(model, 1.0, None if model == "slip" else b, **leg_kw)
            cols[f"{model}-{b:g}"] = m.force(x) / m.force_10
    for name, c in (extra or {}).items():
        m = leg(c["model"], 1.0, c.get("beta0"), spring=c.get("spring"), **leg_kw)
        cols[f"config:{name}"] = m.force(x) / m.force_10
    return cols


def fig4_forces(
    out: str, beta0s, max_compression: float = 0.3, n: int = 301, extra: dict | None = None
) -> None:
    """The Fig. 4 table (:func:`fig4_force_table`) as CSV at ``out``."""
    cols = fig4_force_table(beta0s, max_compression, n, extra)
    rows = [{k: float(v[i]) for k, v in cols.items()} for i in range(n)]
    metrics.write_csv(rows, out)
