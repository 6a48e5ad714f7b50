"""Sweeps over speeds as xarray Datasets, and their zarr stores (I/O boundary).

Store format (the interface of ``springlegs sweep`` and the pipeline):

* variables ``steps`` (int16, successful steps) and ``fall`` (int8, fall code);
* dims ``v0`` [m/s], ``k_tilde`` [1], ``alpha0`` [deg];
* attrs: every parameter, ``fall_codes`` (code -> name) and provenance.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from .falls import FALL_NAMES
from .models import check_model_name, leg
from .simulate import MAX_STEPS, Y0, Grid, Integrator, _check_max_steps, cells_at_speeds

REQUIRED_VARS = {"steps": ("v0", "k_tilde", "alpha0"), "fall": ("v0", "k_tilde", "alpha0")}


def git_commit(path: Path | None = None) -> str:
    """Commit hash of the checkout holding ``path`` (default: this package), or 'unknown'."""
    where = Path(path or __file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=where,
            capture_output=True,
            text=True,
            timeout=10,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    h = out.stdout.strip()
    return h if out.returncode == 0 and h else "unknown"


def provenance(config_hash: str = "none") -> dict:
    """Versions, commit and config hash recorded in every store and report."""
    import numba
    import zarr

    from . import __version__

    return {
        "springlegs_version": __version__,
        "git_commit": git_commit(),
        "config_hash": config_hash,
        "python_version": sys.version.split()[0],
        "numpy_version": np.__version__,
        "numba_version": numba.__version__,
        "xarray_version": xr.__version__,
        "zarr_version": zarr.__version__,
    }


def config_hash(obj) -> str:
    """sha256 (first 16 hex) of a JSON-serialisable object, key order independent."""
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:16]


def sweep(
    model: str,
    beta0: float | None,
    v0s: Sequence[float],
    grid: Grid = Grid(),
    max_steps: int = MAX_STEPS,
    y0: float = Y0,
    integrator: Integrator = Integrator(),
    max_compression: float | None = None,
    early_exit: bool = True,
    threads: int | None = None,
    progress: bool | None = None,
    config_hash_: str = "none",
    **leg_kw,
) -> xr.Dataset:
    """Steps-to-fall grids at each first-apex speed in ``v0s`` [m/s].

    ``progress=None`` shows a progress bar only when stderr is a terminal.
    """
    check_model_name(model)
    v0s = np.asarray(v0s, dtype=float)
    if v0s.ndim != 1 or v0s.size == 0:
        raise ValueError("v0 must be a non-empty list of speeds [m/s]")
    if not np.all(np.isfinite(v0s)) or np.any(v0s <= 0):
        raise ValueError(f"v0 must be finite and > 0 m/s, got {v0s.tolist()!r}")
    max_steps = _check_max_steps(max_steps)
    if max_compression is not None:
        leg_kw["max_compression"] = max_compression
    unit = leg(model, 1.0, beta0, **leg_kw)  # validates beta0 etc.
    steps = np.empty((v0s.size, grid.n_k, grid.n_alpha), dtype=np.int16)
    fall = np.empty((v0s.size, grid.n_k, grid.n_alpha), dtype=np.int8)
    if progress is None:
        progress = sys.stderr.isatty()
    # one parallel call per batch of speeds: large batches balance the load, small ones
    # let a progress bar move
    batch = 4 if progress else v0s.size
    starts = range(0, v0s.size, batch)
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=v0s.size, desc=f"sweep {model}", unit="speed", file=sys.stderr)
    for a in starts:
        sl = slice(a, a + batch)
        steps[sl], fall[sl] = cells_at_speeds(
            model,
            beta0,
            v0s[sl],
            grid.k_tilde,
            grid.alpha0,
            max_steps,
            y0,
            integrator,
            early_exit,
            threads,
            **leg_kw,
        )
        if progress:
            bar.update(len(v0s[sl]))
    if progress:
        bar.close()
    attrs = {
        "model": model,
        "beta0": float(unit.beta0) if model != "slip" else None,
        "beta0_units": "deg",
        "m": unit.m,
        "g": unit.g,
        "l0": unit.l0,
        "max_compression": unit.max_compression,
        "reference_compression": unit.reference_compression,
        "j_full_compression": unit.j_full_compression,
        "max_steps": max_steps,
        "y0": y0,
        "rtol": integrator.rtol,
        "atol": integrator.atol,
        "early_exit": bool(early_exit),
        "grid": grid.as_dict(),
        "fall_codes": {str(k): v for k, v in FALL_NAMES.items()},
        **provenance(config_hash_),
    }
    ds = xr.Dataset(
        {
            "steps": (
                ("v0", "k_tilde", "alpha0"),
                steps,
                {"long_name": "successful steps before a fall", "units": "1"},
            ),
            "fall": (
                ("v0", "k_tilde", "alpha0"),
                fall,
                {"long_name": "fall reason code (0: none, see fall_codes)", "units": "1"},
            ),
        },
        coords={
            "v0": ("v0", v0s, {"units": "m/s", "long_name": "horizontal speed at first apex"}),
            "k_tilde": (
                "k_tilde",
                grid.k_tilde,
                {"units": "1", "long_name": "dimensionless reference stiffness"},
            ),
            "alpha0": ("alpha0", grid.alpha0, {"units": "deg", "long_name": "angle of attack"}),
        },
        attrs=attrs,
    )
    return ds


def write_store(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to a zarr store atomically: a temporary sibling, then rename.

    A store that exists at ``path`` is therefore always complete.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    if tmp.exists():
        shutil.rmtree(tmp)
    encoding = {v: {"chunks": ds[v].shape} for v in ds.data_vars}
    ds.to_zarr(tmp, mode="w", zarr_format=3, consolidated=False, encoding=encoding)
    if path.exists():
        shutil.rmtree(path)
    os.replace(tmp, path)
    return path


class StoreError(ValueError):
    """A store that is missing, damaged or not a sweep store."""


def read_store(path: str | os.PathLike) -> xr.Dataset:
    """Open a sweep store and check its variables and dims; load it into memory."""
    path = Path(path)
    if not path.exists():
        raise StoreError(f"{path}: no such store")
    try:
        with warnings.catch_warnings():
            # Snakemake marks directory outputs with this file; it is not part of the store
            warnings.filterwarnings("ignore", message=".*snakemake_timestamp")
            ds = xr.open_zarr(path, consolidated=False).load()
    except Exception as e:  # noqa: BLE001 - any reader failure means a damaged store
        raise StoreError(f"{path}: not a readable zarr store ({type(e).__name__}: {e})") from None
    for var, dims in REQUIRED_VARS.items():
        if var not in ds:
            raise StoreError(f"{path}: missing variable {var!r} (has {sorted(ds.data_vars)})")
        if tuple(ds[var].dims) != dims:
            raise StoreError(f"{path}: variable {var!r} has dims {ds[var].dims}, expected {dims}")
    for attr in ("model", "max_steps", "fall_codes"):
        if attr not in ds.attrs:
            raise StoreError(f"{path}: missing attribute {attr!r}")
    return ds


def merge_stores(paths: Sequence[str | os.PathLike], out: str | os.PathLike) -> Path:
    """Concatenate chunk stores along v0 (sorted) into one store at ``out``."""
    parts = [read_store(p) for p in paths]
    if not parts:
        raise ValueError("merge_stores needs at least one store")
    keys = ("model", "beta0", "max_steps", "grid", "max_compression", "rtol", "atol", "y0")
    for p, ds in zip(paths, parts, strict=True):
        for k in keys:
            if ds.attrs.get(k) != parts[0].attrs.get(k):
                raise StoreError(
                    f"{p}: attribute {k!r} = {ds.attrs.get(k)!r} differs from "
                    f"{paths[0]}: {parts[0].attrs.get(k)!r}"
                )
    ds = xr.concat(parts, dim="v0", combine_attrs="override").sortby("v0")
    if np.unique(ds.v0.values).size != ds.v0.size:
        raise StoreError("merge_stores: the chunk stores overlap in v0")
    return write_store(ds, out)
