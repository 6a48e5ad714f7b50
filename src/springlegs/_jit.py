"""Every numba setting of the package, in one place.

Set ``SPRINGLEGS_NO_JIT=1`` in the environment to run the kernels as plain
Python (slow; for debugging and coverage). Compiled kernels are cached on disk
(``cache=True``) so that separate processes (e.g. Snakemake jobs) share them.

numba checks a cached function only against its own source file, not against the
functions it calls from other files (the generated DOP853 step, the equations):
editing those would silently reuse stale machine code. So the cache lives in a
directory named after a digest of all the package's top-level modules
(``__pycache__/numba-<digest>``); any edit there compiles afresh.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from pathlib import Path

import numba

NO_JIT = os.environ.get("SPRINGLEGS_NO_JIT", "0") not in ("", "0", "false", "False")

_OPTIONS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")

_PKG = Path(__file__).resolve().parent


def source_digest(pkg: Path = _PKG) -> str:
    """Digest [hex, 16 chars] of a package's top-level modules (names and bytes)."""
    h = hashlib.sha256()
    for f in sorted(pkg.glob("*.py")):
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


CACHE_DIR = _PKG / "__pycache__" / f"numba-{source_digest()}"


@contextlib.contextmanager
def _package_cache_dir():
    """numba's cache locator reads config.CACHE_DIR when a function is decorated."""
    prev = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = str(CACHE_DIR)
    try:
        yield
    finally:
        numba.config.CACHE_DIR = prev


def jit(func=None, **extra):
    """Compile ``func`` with the package's numba options (no-op when NO_JIT)."""

    def wrap(f):
        if NO_JIT:
            return f
        with _package_cache_dir():
            return numba.njit(**{**_OPTIONS, **extra})(f)

    return wrap if func is None else wrap(func)


def jit_parallel(func):
    """Compile ``func`` as a parallel kernel (``prange`` over cells)."""
    if NO_JIT:
        return func
    with _package_cache_dir():
        return numba.njit(parallel=True, **_OPTIONS)(func)


prange = range if NO_JIT else numba.prange


def set_threads(n: int | None) -> int:
    """Set the number of numba threads (None: all cores); return the number used."""
    if NO_JIT:
        return 1
    if n is None:
        n = numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(int(n))
    return numba.get_num_threads()
