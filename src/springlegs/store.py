"""Sweeps over speeds as xarray Datasets, and their zarr stores (I/O boundary).

Store format (the interface of ``springlegs sweep`` and the pipeline):

* variables ``steps`` (int16, successful steps) and ``fall`` (int8, fall code);
* dims ``v0`` [m/s], ``k_tilde`` [1], ``alpha0`` [deg];
* attrs: every parameter, ``fall_codes`` (code -> name), provenance, and
  ``sweep_hash``: a digest of the parameters that decide the values
  (:func:`sweep_parameters`), so that a store can be checked against what a
  configuration says it must hold (:func:`check_store`).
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

from ._jit import set_threads
from .falls import FALL_NAMES
from .models import MAX_COMPRESSION, check_model_name, leg
from .simulate import (
    MAX_STEPS,
    Y0,
    Grid,
    Integrator,
    _check_max_steps,
    cells_at_speeds,
    check_cells_fit,
    check_speeds,
    sweep_parameters,
)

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


def provenance() -> dict:
    """Versions and commit recorded in every store, return map and report."""
    import numba
    import zarr

    from . import __version__

    return {
        "springlegs_version": __version__,
        "git_commit": git_commit(),
        "python_version": sys.version.split()[0],
        "numpy_version": np.__version__,
        "numba_version": numba.__version__,
        "xarray_version": xr.__version__,
        "zarr_version": zarr.__version__,
    }


def config_hash(obj) -> str:
    """sha256 (first 16 hex) of a JSON-serialisable object, key order independent."""
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:16]


#: units of the physical attributes of a store (CF style: ``<name>_units`` beside ``<name>``)
ATTR_UNITS = {
    "m_units": "kg",
    "g_units": "m s-2",
    "l0_units": "m",
    "y0_units": "m",
    "max_compression_units": "1 (of l0)",
    "reference_compression_units": "1 (of l0)",
    "j_full_compression_units": "1 (of l0)",
    "rtol_units": "1",
    "atol_units": "m, m/s",
}

#: what a store's ``sweep_hash`` is a digest of (stored beside it)
SWEEP_HASH_COVERS = (
    "sha256 (16 hex) of the sorted JSON of the sweep parameters: model, beta0 "
    "[deg], max_compression, grid, max_steps, y0 [m], integrator (springlegs.store."
    "sweep_parameters); the same for every store of one configuration, whatever the speeds"
)


def sweep(
    model: str,
    beta0: float | None,
    v0s: Sequence[float],
    grid: Grid = Grid(),
    max_steps: int = MAX_STEPS,
    y0: float = Y0,
    integrator: Integrator = Integrator(),
    max_compression: float | None = MAX_COMPRESSION,
    early_exit: bool = True,
    threads: int | None = None,
    progress: bool | None = None,
    **leg_kw,
) -> xr.Dataset:
    """Steps-to-fall grids at each first-apex speed, as a Dataset ready for a store.

    Every argument is checked before any work: speeds finite, > 0 and distinct, the
    grid within the memory available, ``threads`` within the cores.

    Parameters
    ----------
    model : {"slip", "constant", "jcurve"}
    beta0 : float or None
        Knee angle [deg] (None for SLIP).
    v0s : sequence of float
        First-apex speeds [m/s].
    grid, max_steps, y0, integrator, early_exit
        As in :func:`springlegs.simulate.grid_at_speed`.
    max_compression : float or None
        Fall bound on dl/l0 [1] (default 0.3; None: no bound, as in
        :class:`springlegs.models.LegModel`).
    threads : int or None
        numba threads (None: all cores).
    progress : bool or None
        Show a progress bar on stderr; None: only when stderr is a terminal.

    Returns
    -------
    xarray.Dataset
        ``steps`` (int16) and ``fall`` (int8) over (v0, k_tilde, alpha0), with every
        parameter, its units, provenance and ``sweep_hash`` in the attributes.
    """
    check_model_name(model)
    v0s = check_speeds(v0s)
    max_steps = _check_max_steps(max_steps)
    leg_kw["max_compression"] = max_compression
    unit = leg(model, 1.0, beta0, **leg_kw)  # validates beta0 etc.
    check_cells_fit(v0s.size * grid.n_k * grid.n_alpha)
    if threads is not None:
        set_threads(threads)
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
    params = sweep_parameters(
        model, unit.beta0, grid, max_steps, y0, integrator, unit.max_compression, unit.spring
    )
    attrs = {
        "model": model,
        "beta0": params["beta0"],
        "beta0_units": "deg",
        "m": unit.m,
        "g": unit.g,
        "l0": unit.l0,
        "max_compression": unit.max_compression,
        "reference_compression": unit.reference_compression,
        "j_full_compression": unit.j_full_compression,
        "max_steps": max_steps,
        "y0": y0,
        **integrator.as_dict(),  # rtol, atol (and method, dt unless DOP853)
        "early_exit": bool(early_exit),
        "grid": grid.as_dict(),
        **({"spring": params["spring"]} if "spring" in params else {}),
        "fall_codes": {str(k): v for k, v in FALL_NAMES.items()},
        **ATTR_UNITS,
        "sweep_hash": config_hash(params),
        "sweep_hash_covers": SWEEP_HASH_COVERS,
        **provenance(),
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
                {
                    "long_name": "fall reason code (0: none, see flag_meanings)",
                    "units": "1",
                    "flag_values": [int(k) for k in FALL_NAMES],
                    "flag_meanings": " ".join(FALL_NAMES.values()),
                },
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


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink()


def write_store(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to a zarr store atomically: a temporary sibling, then rename.

    A store that exists at ``path`` is therefore always complete, and whatever ends the
    write (an error, Ctrl-C) removes the temporary sibling. Siblings left by a process
    that was killed (``kill -9``) are removed by the next write.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    for old in path.parent.glob(f".{path.name}.tmp-*"):
        pid = old.name.rsplit("-", 1)[-1]
        if pid.isdigit() and not _pid_alive(int(pid)):
            shutil.rmtree(old, ignore_errors=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    if tmp.exists():
        shutil.rmtree(tmp)
    encoding = {v: {"chunks": ds[v].shape} for v in ds.data_vars}
    try:
        with warnings.catch_warnings():
            # consolidated metadata (in the root zarr.json) is an extension of zarr v3 that
            # zarr-python and xarray read; it spares readers a listing of the directory
            warnings.filterwarnings("ignore", message="Consolidated metadata is currently not")
            ds.to_zarr(tmp, mode="w", zarr_format=3, consolidated=True, encoding=encoding)
        if path.exists() or path.is_symlink():
            _remove(path)
        os.replace(tmp, path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return path


class StoreError(ValueError):
    """A store that is missing, damaged or not a sweep store."""


def is_store(path: str | os.PathLike) -> bool:
    """``path`` is a directory holding zarr metadata (a store, perhaps not a sweep's)."""
    p = Path(path)
    return p.is_dir() and any((p / f).is_file() for f in ("zarr.json", ".zgroup", ".zattrs"))


def read_store(path: str | os.PathLike) -> xr.Dataset:
    """Open a sweep store, check it is one (variables, dims, key attributes), load it.

    Parameters
    ----------
    path : str or os.PathLike
        The store's directory (``NAME.zarr``).

    Returns
    -------
    xarray.Dataset
        In memory. Use :func:`check_store` to check it against a configuration.

    Raises
    ------
    StoreError
        Naming the path: missing, unreadable, or not a sweep store.
    """
    path = Path(path)
    if not path.exists():
        raise StoreError(f"{path}: no such store")
    try:
        with warnings.catch_warnings():
            # Snakemake marks directory outputs (the chunk stores) with this file
            warnings.filterwarnings("ignore", message=".*snakemake_timestamp")
            # stores written before consolidated metadata (or by hand) are still read
            warnings.filterwarnings(
                "ignore", message=".*consolidated metadata", category=RuntimeWarning
            )
            ds = xr.open_zarr(path).load()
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


def stored_parameters(ds: xr.Dataset) -> dict:
    """The sweep parameters a store says it holds, in :func:`sweep_parameters` form."""
    a = ds.attrs
    try:
        return sweep_parameters(
            a["model"],
            a.get("beta0"),
            Grid(**a["grid"]),
            a["max_steps"],
            a["y0"],
            Integrator(a["rtol"], a["atol"], a.get("method", "dop853"), a.get("dt")),
            a["max_compression"],
            a.get("spring"),
        )
    except (KeyError, TypeError, ValueError) as e:
        raise StoreError(f"its parameter attributes are incomplete or invalid ({e})") from None


def _first_difference(got, want, prefix=""):
    if isinstance(want, dict) and isinstance(got, dict):
        for k in want:
            d = _first_difference(got.get(k), want[k], f"{prefix}{k}.")
            if d:
                return d
        return None
    return None if got == want else (prefix.rstrip("."), got, want)


def check_store(
    ds: xr.Dataset, path, expected: dict, speeds: Sequence[float] | None = None
) -> xr.Dataset:
    """Check that store ``ds`` (read from ``path``) holds what a configuration says.

    ``expected`` is a :func:`sweep_parameters` dict and ``speeds`` the v0 [m/s] the
    store must hold (None: any). Raises StoreError naming the path and the first
    mismatch: a parameter, the grid coordinates, the speeds, then the ``sweep_hash``.
    """
    try:
        got = stored_parameters(ds)
    except StoreError as e:
        raise StoreError(f"{path}: {e}") from None
    d = _first_difference(got, expected)
    if d:
        key, g, w = d
        raise StoreError(f"{path}: holds {key} = {g!r}, but the configuration says {w!r}")
    grid = Grid(**expected["grid"])
    for coord, values in (("k_tilde", grid.k_tilde), ("alpha0", grid.alpha0)):
        have = ds[coord].values
        if have.shape != values.shape or not np.array_equal(have, values):
            raise StoreError(
                f"{path}: coordinate {coord} is not the configured grid "
                f"({have.size} values from {have.min():g} to {have.max():g}, expected "
                f"{values.size} from {values[0]:g} to {values[-1]:g})"
            )
    if speeds is not None:
        want = [float(v) for v in speeds]
        have = [float(v) for v in ds.v0.values]
        if have != want:
            missing = sorted(set(want) - set(have))
            extra = sorted(set(have) - set(want))
            raise StoreError(
                f"{path}: holds the speeds v0 = {have[:4]}{'...' if len(have) > 4 else ''} "
                f"[m/s], not the configured ones (missing {missing[:6]}, extra {extra[:6]})"
            )
    want_hash = config_hash(expected)
    if ds.attrs.get("sweep_hash") != want_hash:
        raise StoreError(
            f"{path}: sweep_hash {ds.attrs.get('sweep_hash')!r} is not the configured "
            f"parameters' {want_hash!r} (it covers: {SWEEP_HASH_COVERS})"
        )
    return ds


def merge_stores(
    paths: Sequence[str | os.PathLike],
    out: str | os.PathLike,
    expected: dict | None = None,
    speeds: Sequence[float] | None = None,
) -> Path:
    """Concatenate chunk stores along v0 (sorted) into one store at ``out``.

    With ``expected`` (a :func:`sweep_parameters` dict) every chunk is checked against
    it, and the merged speeds against ``speeds``, before anything is written.
    """
    parts = [read_store(p) for p in paths]
    if not parts:
        raise ValueError("merge_stores needs at least one store")
    keys = ("model", "beta0", "max_steps", "grid", "max_compression", "rtol", "atol", "method")
    keys += ("dt", "y0")
    for p, ds in zip(paths, parts, strict=True):
        if expected is not None:
            check_store(ds, p, expected)
        for k in keys:
            if ds.attrs.get(k) != parts[0].attrs.get(k):
                raise StoreError(
                    f"{p}: attribute {k!r} = {ds.attrs.get(k)!r} differs from "
                    f"{paths[0]}: {parts[0].attrs.get(k)!r}"
                )
    ds = xr.concat(parts, dim="v0", combine_attrs="override").sortby("v0")
    if np.unique(ds.v0.values).size != ds.v0.size:
        raise StoreError("merge_stores: the chunk stores overlap in v0")
    if expected is not None:
        check_store(ds, out, expected, speeds)
    return write_store(ds, out)
