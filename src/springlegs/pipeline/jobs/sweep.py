"""Stage 1 jobs: steps-to-fall sweeps of a chunk of speeds (of one or a few configurations per
job), merged per configuration."""

from __future__ import annotations

from pathlib import Path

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


def chunk_store(chunk_dir: str, name: str) -> str:
    """The store of configuration ``name`` in the output directory of a sweep job."""
    return str(Path(chunk_dir) / f"{name}.zarr")


def sweep_batch(out_dir: str, parts: list[dict], threads: int = 1) -> None:
    """One sweep job: for each part (``name``, ``sweep``: its :func:`sweep_chunk` params,
    ``speeds`` [m/s]) the store :func:`chunk_store` ``(out_dir, name)``, one after another."""
    for part in parts:
        sweep_chunk(chunk_store(out_dir, part["name"]), part["sweep"], part["speeds"], threads)


def merge_sweep(chunks: list[str], out: str, params: dict, speeds: list[float]) -> None:
    """Merge the chunk stores of one configuration, each checked against ``params``."""
    merge_stores(chunks, out, expected=params, speeds=speeds)
