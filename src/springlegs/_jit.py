"""Every numba setting of the package, in one place.

Set ``SPRINGLEGS_NO_JIT=1`` in the environment to run the kernels as plain
Python (slow; for debugging and coverage). Compiled kernels are cached on disk
(``cache=True``) so that separate processes (e.g. Snakemake jobs) share them.
"""

from __future__ import annotations

import os

import numba

NO_JIT = os.environ.get("SPRINGLEGS_NO_JIT", "0") not in ("", "0", "false", "False")

_OPTIONS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")


def jit(func=None, **extra):
    """Compile ``func`` with the package's numba options (no-op when NO_JIT)."""

    def wrap(f):
        if NO_JIT:
            return f
        return numba.njit(**{**_OPTIONS, **extra})(f)

    return wrap if func is None else wrap(func)


def jit_parallel(func):
    """Compile ``func`` as a parallel kernel (``prange`` over cells)."""
    if NO_JIT:
        return func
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


class dynamic_schedule:  # noqa: N801 - used as a context manager
    """Hand out parallel loop iterations ``chunk`` at a time (dynamic scheduling)."""

    def __init__(self, chunk: int = 1):
        self.chunk = chunk

    def __enter__(self):
        if not NO_JIT:
            self.prev = numba.get_parallel_chunksize()
            numba.set_parallel_chunksize(self.chunk)
        return self

    def __exit__(self, *exc):
        if not NO_JIT:
            numba.set_parallel_chunksize(self.prev)
        return False
