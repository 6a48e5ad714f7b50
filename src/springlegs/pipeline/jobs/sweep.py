"""Stage 1 jobs: steps-to-fall sweeps of a chunk of speeds, merged per configuration."""

from __future__ import annotations

from ...simulate import Grid, Integrator
from ...store import merge_stores, sweep, write_store


def sweep_chunk(out: str, params: dict, speeds: list[float], threads: int = 1) -> None:
    """Sweep one chunk of speeds [m/s] into the zarr store ``out``.

    ``params`` is the configuration's :func:`springlegs.store.sweep_parameters` dict.
    """
    ds = sweep(
        params["model"],
        params["beta0"],
        speeds,
        Grid(**params["grid"]),
        params["max_steps"],
        params["y0"],
        Integrator(**params["integrator"]),
        max_compression=params["max_compression"],
        spring=params.get("spring"),
        threads=threads,
        progress=False,
    )
    write_store(ds, out)


def merge_sweep(chunks: list[str], out: str, params: dict, speeds: list[float]) -> None:
    """Merge the chunk stores of one configuration, each checked against ``params``."""
    merge_stores(chunks, out, expected=params, speeds=speeds)
