"""Every numba setting of the package, in one place, and the one way constant data reaches
the compiled kernels without numba's reference counting (:func:`constant_buffer`, :func:`load`).

Set ``SPRINGLEGS_NO_JIT=1`` in the environment to run the kernels as plain
Python (slow; for debugging and coverage). Compiled kernels are cached on disk
(``cache=True``) so that separate processes (e.g. Snakemake jobs) share them.

numba checks a cached function only against its own source file, not against the
functions it calls from other files (the generated DOP853 step, the equations):
editing those would silently reuse stale machine code. So the cache lives in a
directory named after a digest of all the package's top-level modules
(``numba-<digest>``); any edit there compiles afresh.

Where that directory is (:func:`cache_root`): under ``$NUMBA_CACHE_DIR`` when it is
set, else in the per-user cache (``$XDG_CACHE_HOME``, default ``~/.cache``,
``/springlegs``), never inside the installed package, so that a read-only install
works for any user. Where no such directory can be written, the kernels are
compiled in every process instead, and one line on stderr says so.
"""

from __future__ import annotations

import contextlib
import hashlib
import numbers
import os
import sys
import tempfile
import threading
from pathlib import Path

import llvmlite.ir
import numba
import numba.core.caching
import numba.extending
import numpy as np

NO_JIT = os.environ.get("SPRINGLEGS_NO_JIT", "0") not in ("", "0", "false", "False")

_OPTIONS = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")

_PKG = Path(__file__).resolve().parent


def source_digest(pkg: Path = _PKG) -> str:
    """Digest [hex, 16 chars] of a package's top-level modules (names and bytes)."""
    h = hashlib.sha256()
    for f in sorted(pkg.glob("*.py")):
        h.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def cache_root(environ=os.environ) -> Path:
    """Directory that holds the kernel caches: ``$NUMBA_CACHE_DIR/springlegs`` when that
    variable is set, else ``$XDG_CACHE_HOME/springlegs`` (default ``~/.cache``)."""
    if environ.get("NUMBA_CACHE_DIR"):
        return Path(environ["NUMBA_CACHE_DIR"]) / "springlegs"
    if environ.get("XDG_CACHE_HOME"):
        return Path(environ["XDG_CACHE_HOME"]) / "springlegs"
    return Path(environ.get("HOME") or os.path.expanduser("~")) / ".cache" / "springlegs"


def _writable_dir(path: Path) -> str | None:
    """Create ``path`` if needed and prove it writable; the reason when it is not."""
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=path, prefix=".probe-")
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        return f"{e.strerror or e}"
    return None


def _choose_cache_dir() -> Path | None:
    """The kernel cache of this source (``numba-<digest>``), or None (and one line on
    stderr) when it cannot be written."""
    if NO_JIT:
        return None
    d = cache_root() / f"numba-{source_digest()}"
    why = _writable_dir(d)
    if why is None:
        return d
    sys.stderr.write(
        f"springlegs: cannot write the kernel cache {d} ({why}); compiling the kernels in "
        "this process instead (slower start). Set NUMBA_CACHE_DIR to a writable directory "
        "to keep them.\n"
    )
    return None


#: the kernel cache in use (None: no cache, compiled in every process)
CACHE_DIR = _choose_cache_dir()

_OPTIONS = {**_OPTIONS, "cache": CACHE_DIR is not None}


class _DigestCacheLocator(numba.core.caching.UserProvidedCacheLocator):
    """numba's locator for a user cache directory, less the sub-directory it derives from
    the source file's path: CACHE_DIR is already named after a digest of every module, so
    identical copies of the package (a checkout, the copies the tests run, a CI clone)
    share their compiled kernels. numba still checks each file's content hash."""

    def __init__(self, py_func, py_file):
        super().__init__(py_func, py_file)
        self._cache_path = str(CACHE_DIR)

    @classmethod
    def from_function(cls, py_func, py_file):
        if CACHE_DIR is None or Path(py_file).resolve().parent != _PKG:
            return None
        return super().from_function(py_func, py_file)


if CACHE_DIR is not None:
    _locators = numba.core.caching.CacheImpl._locator_classes
    if not any(c.__name__ == "_DigestCacheLocator" for c in _locators):
        _locators.insert(0, _DigestCacheLocator)


@contextlib.contextmanager
def _package_cache_dir():
    """numba's cache locator reads config.CACHE_DIR when a function is decorated."""
    prev = numba.config.CACHE_DIR
    if CACHE_DIR is not None:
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


#: options of the compiled overloads (``overload``): the kernels' own, less the cache
#: (an overload is compiled into the cached kernel that calls it)
JIT_OPTIONS = {k: v for k, v in _OPTIONS.items() if k != "cache"}
#: numba's ``overload``: a compiled implementation per argument type (unused when NO_JIT)
overload = None if NO_JIT else numba.extending.overload


#: every buffer handed to the kernels by address (:func:`constant_buffer`), by address;
#: kept for the life of the process, so an address never dangles
_BUFFERS: dict[int, np.ndarray] = {}
_BUFFER_OF: dict[bytes, int] = {}
_BUFFER_LOCK = threading.Lock()


def constant_buffer(values) -> int:
    """The address of a read-only float64 copy of ``values`` that lives as long as the
    process (equal contents share one copy), for :func:`load` in the kernels.

    Why an address and not an array: numba reference-counts every array in a record
    each time the record is passed or taken apart (an atomic add on each), and a leg
    with its spring curve is passed a dozen times per integrator step; measured, 20-30 %
    of a data-defined spring's stance time went to ``NRT_incref``/``NRT_decref``. An
    address is a plain integer. Buffers are few and small (a spring curve's pieces)."""
    a = np.array(values, dtype=np.float64).ravel()
    if a.size == 0:
        raise ValueError("constant_buffer: no values")
    key = a.tobytes()
    with _BUFFER_LOCK:
        addr = _BUFFER_OF.get(key)
        if addr is None:
            a.flags.writeable = False
            addr = int(a.ctypes.data)
            _BUFFERS[addr] = a
            _BUFFER_OF[key] = addr
    return addr


if NO_JIT:

    def load(address: int, i: int) -> float:
        """Element ``i`` of the buffer at ``address`` (:func:`constant_buffer`)."""
        return float(_BUFFERS[address][i])

else:

    @numba.extending.intrinsic
    def _load(typingctx, address, i):
        if not (isinstance(address, numba.types.Integer) and isinstance(i, numba.types.Integer)):
            return None

        def codegen(context, builder, sig, args):
            addr = context.cast(builder, args[0], sig.args[0], numba.types.int64)
            idx = context.cast(builder, args[1], sig.args[1], numba.types.int64)
            ptr = builder.inttoptr(addr, llvmlite.ir.DoubleType().as_pointer())
            return builder.load(builder.gep(ptr, [idx]))

        return numba.types.float64(address, i), codegen

    @numba.njit(inline="always", **{k: v for k, v in _OPTIONS.items() if k != "cache"})
    def load(address, i):
        """Element ``i`` of the buffer at ``address`` (:func:`constant_buffer`)."""
        return _load(address, i)


def jit_parallel(func):
    """Compile ``func`` as a parallel kernel (``prange`` over cells)."""
    if NO_JIT:
        return func
    with _package_cache_dir():
        return numba.njit(parallel=True, **_OPTIONS)(func)


prange = range if NO_JIT else numba.prange

_LAUNCH = threading.Lock()


def one_thread() -> bool:
    """Whether this thread's kernels run on one thread (numba's count is per thread)."""
    return NO_JIT or numba.get_num_threads() == 1


def call_kernel(parallel, serial, *args):
    """``parallel(*args)``, or its one-thread twin ``serial(*args)`` where this thread's
    kernels run on one thread (the workflow's jobs: no parallel kernel to compile, 0.5-1 s
    less of a cold start per kernel)."""
    if one_thread():
        return serial(*args)
    with parallel_launch():
        return parallel(*args)


@contextlib.contextmanager
def parallel_launch():
    """Around a call of a parallel kernel: Python threads calling parallel kernels side by
    side (the workflow's jobs) is safe with numba's ``tbb`` and ``omp`` threading layers
    but not with ``workqueue`` (numba aborts the process); so the calls take turns unless
    the layer is known to be one of the first two. The first call (which picks the layer)
    always takes its turn."""
    try:
        layer = None if NO_JIT else numba.threading_layer()
    except ValueError:  # no parallel kernel has run yet
        layer = None
    if NO_JIT or layer in ("tbb", "omp"):
        yield
        return
    with _LAUNCH:
        yield


def set_threads(n: int | None) -> int:
    """Set the number of numba threads (None: all cores); return the number used.

    Raises ValueError naming ``threads`` unless 1 <= n <= the number of cores numba has.
    """
    most = numba.config.NUMBA_NUM_THREADS
    if n is None:
        n = most
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 1 <= n <= most:
        raise ValueError(f"threads must be an integer in [1, {most}] (the cores), got {n!r}")
    if NO_JIT:
        return 1
    numba.set_num_threads(int(n))
    return numba.get_num_threads()
