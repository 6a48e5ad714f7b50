"""Every numba setting of the package, in one place, and the one way constant data reaches
the compiled kernels without numba's reference counting (:func:`constant_buffer`, :func:`load`).

Set ``SPRINGLEGS_NO_JIT=1`` in the environment to run the kernels as plain
Python (slow; for debugging and coverage). Compiled kernels are cached on disk
(``cache=True``) so that separate processes (e.g. Snakemake jobs) share them.

numba checks a cached function only against its own source file, not against the
functions it calls from other files (the generated DOP853 step, the equations):
editing those would silently reuse stale machine code. So the cache lives in a
directory named after a digest of all the package's top-level modules
(``numba-<version>-<digest>``); any edit there compiles afresh. The name holds numba's
version too: numba keeps one release's kernels per index file and overwrites another's,
so two environments of one user with other numba releases sharing one directory would
compile afresh at every switch.

Where that directory is (:func:`cache_root`): under ``$NUMBA_CACHE_DIR`` when it is
set, else in the per-user cache (``$XDG_CACHE_HOME``, default ``~/.cache``,
``/springlegs``), never inside the installed package, so that a read-only install
works for any user. It reaches numba the documented way: ``NUMBA_CACHE_DIR`` is set to
it before numba is imported (and so for every process this one starts, e.g. a
Snakemake job). Where no such directory can be written, or numba was imported earlier
with another cache directory, the kernels are compiled in every process instead, and
one line on stderr says so.
"""

from __future__ import annotations

import atexit
import functools
import gc
import hashlib
import inspect
import numbers
import os
import sys
import tempfile
from importlib import metadata
from pathlib import Path

from .errors import ParameterError

NO_JIT = os.environ.get("SPRINGLEGS_NO_JIT", "0") not in ("", "0", "false", "False")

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


def kernel_cache_dir(
    environ=os.environ, digest: str | None = None, numba_version: str | None = None
) -> Path:
    """The kernel cache of this source and numba release (default: the installed one's):
    ``cache_root()/numba-<version>-<digest>``, or ``$NUMBA_CACHE_DIR`` itself when it
    already is one (set by the process that started this one, :data:`CACHE_DIR`)."""
    name = f"numba-{numba_version or metadata.version('numba')}-{digest or source_digest()}"
    given = environ.get("NUMBA_CACHE_DIR")
    if given and Path(given).name == name and Path(given).parent.name == "springlegs":
        return Path(given)
    return cache_root(environ) / name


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
    """The kernel cache of this source, handed to numba as ``NUMBA_CACHE_DIR``; or None
    (and one line on stderr) when it cannot be used."""
    if NO_JIT:
        return None
    d = kernel_cache_dir()
    why = _writable_dir(d)
    if why is None and "numba" in sys.modules:
        # numba reads NUMBA_CACHE_DIR when it is imported; it was, before this package
        seen = sys.modules["numba"].config.CACHE_DIR
        why = None if seen == str(d) else f"numba was imported first, with cache {seen!r}"
    if why is None:
        os.environ["NUMBA_CACHE_DIR"] = str(d)
        return d
    sys.stderr.write(
        f"springlegs: cannot use the kernel cache {d} ({why}); compiling the kernels in "
        "this process instead (slower start). Set NUMBA_CACHE_DIR to a writable directory "
        "to keep them.\n"
    )
    return None


#: the kernel cache in use (None: no cache, compiled in every process)
CACHE_DIR = _choose_cache_dir()

import llvmlite.ir  # noqa: E402 - numba is imported once NUMBA_CACHE_DIR is set
import numba  # noqa: E402
import numba.extending  # noqa: E402
import numpy as np  # noqa: E402

_OPTIONS = dict(cache=CACHE_DIR is not None, fastmath=False, nogil=True, error_model="numpy")


def jit(func=None, **extra):
    """Compile ``func`` with the package's numba options (no-op when NO_JIT)."""

    def wrap(f):
        if NO_JIT:
            return f
        return numba.njit(**{**_OPTIONS, **extra})(f)

    return wrap if func is None else wrap(func)


#: options of the compiled overloads (``overload``): the kernels' own, less the cache
#: (an overload is compiled into the cached kernel that calls it)
JIT_OPTIONS = {k: v for k, v in _OPTIONS.items() if k != "cache"}


def record(x):
    """The record class of an argument: of a value (``type(x)``) in Python, of a numba
    type (its ``instance_class``) in compiled code; None for anything but a record."""
    cls = getattr(x, "instance_class", None) if isinstance(x, numba.types.Type) else type(x)
    return cls if isinstance(cls, type) and issubclass(cls, tuple) else None


def operation(select):
    """An operation on records (legs, integrators) registered once for both paths.

    ``select`` has the operation's signature and returns the implementation for its
    arguments' record classes (:func:`record` of each): a function of the same arguments,
    compiled with :func:`jit`. Called from Python, the operation runs
    ``select(*args)(*args)``; in compiled code it is a numba ``overload`` whose typing
    is ``select`` on the argument types, so a kernel compiled for one record type holds
    no other type's code. Adding a record type (an integrator method, a kind of leg) is
    one entry in the table ``select`` reads."""

    @functools.wraps(select)
    def python(*args):
        return select(*args)(*args)

    if not NO_JIT:

        def typing(*args):
            impl = select(*args)
            return impl.py_func if numba.extending.is_jitted(impl) else impl

        # numba checks the implementation's parameters against the typing function's,
        # which it reads with inspect.signature: the operation's, without annotations
        sig = inspect.signature(select)
        typing.__signature__ = sig.replace(
            parameters=[p.replace(annotation=p.empty) for p in sig.parameters.values()],
            return_annotation=sig.empty,
        )

        numba.extending.overload(python, jit_options=JIT_OPTIONS)(typing)
    return python


#: every buffer handed to the kernels by address (:func:`constant_buffer`), by address;
#: kept for the life of the process, so an address never dangles
_BUFFERS: dict[int, np.ndarray] = {}
_BUFFER_OF: dict[bytes, int] = {}


def constant_buffer(values) -> int:
    """The address of a read-only float64 copy of ``values`` that lives as long as the
    process (equal contents share one copy), for :func:`load` in the kernels.

    Why an address and not an array: numba reference-counts every array in a record
    each time the record is passed or taken apart, and a leg with its spring curve is
    passed a dozen times per integrator step (BENCHMARKS.md). An address is a plain
    integer, valid only in this process: a record holding one refuses to be pickled
    (:class:`ProcessLocal`). Buffers are few and small (a spring curve's pieces)."""
    a = np.array(values, dtype=np.float64).ravel()
    if a.size == 0:
        raise ValueError("constant_buffer: no values")
    key = a.tobytes()
    addr = _BUFFER_OF.get(key)
    if addr is None:
        a.flags.writeable = False
        addr = int(a.ctypes.data)
        _BUFFERS[addr] = a
        _BUFFER_OF[key] = addr
    return addr


class ProcessLocal:
    """Mixin of a record that holds a :func:`constant_buffer` address: pickling it (the
    way a record reaches another process, where the address means nothing) raises
    TypeError instead of handing that process a dangling address. A forked child shares
    the buffers and may use the record as it is."""

    __slots__ = ()

    def __reduce__(self):
        raise TypeError(
            f"a {type(self).__name__} holds the address of a buffer of the process that "
            "built it and cannot be sent to another process; send the LegModel (or its "
            "parameters) and build the record there (LegModel.kernel_leg())"
        )

    def __copy__(self):
        return self

    def __deepcopy__(self, memo):
        return self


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

    @numba.njit(inline="always", **JIT_OPTIONS)
    def load(address, i):
        """Element ``i`` of the buffer at ``address`` (:func:`constant_buffer`)."""
        return _load(address, i)


def jit_parallel(func):
    """Compile ``func`` as a parallel kernel (``prange`` over cells)."""
    if NO_JIT:
        return func
    return numba.njit(parallel=True, **_OPTIONS)(func)


prange = range if NO_JIT else numba.prange


def one_thread() -> bool:
    """Whether this thread's kernels run on one thread."""
    return NO_JIT or numba.get_num_threads() == 1


#: what a kernel's first compile takes on the 2-core machine of BENCHMARKS.md [s]
FIRST_COMPILE = "10-20 s"
_announced: set[str] = set()


def announce_first_compile(kernel, stream=None) -> bool:
    """One line on stderr before ``kernel`` (a numba dispatcher) compiles for the first
    time on this machine: not yet compiled in this process (``kernel.signatures``) and no
    index of it in the kernel cache. An index of the same function from another copy of
    the source counts too, so the line may be missing there. Returns whether it spoke."""
    if NO_JIT or CACHE_DIR is None or kernel.signatures:
        return False  # no cache: the line of _choose_cache_dir said so already
    f = kernel.py_func
    name = f"{f.__module__.rsplit('.', 1)[-1]}.{f.__qualname__}"
    if name in _announced or any(CACHE_DIR.glob(f"*/{name}-*.nbi")):
        return False
    _announced.add(name)
    (stream or sys.stderr).write(
        f"springlegs: compiling the simulation kernel {f.__qualname__} (first run of this "
        f"source on this machine: about {FIRST_COMPILE}; cached in {CACHE_DIR} after)\n"
    )
    return True


def call_kernel(parallel, serial, *args):
    """``parallel(*args)``, or its one-thread twin ``serial(*args)`` where the kernels run
    on one thread (a one-thread job then has no parallel kernel to compile)."""
    kernel = serial if one_thread() else parallel
    announce_first_compile(kernel)
    return kernel(*args)


def max_threads() -> int:
    """The most numba threads this process can use (its cores, or NUMBA_NUM_THREADS)."""
    return numba.config.NUMBA_NUM_THREADS


def end_without_final_collection() -> None:
    """Let this process end without the interpreter's final garbage collection.

    After numba has loaded the kernels, that collection walks its typing and registry
    objects for nothing, at the end of every process that ends after its work (the CLI,
    each Snakemake job; BENCHMARKS.md). ``gc.freeze`` in an atexit hook, which runs
    before it, leaves them out. For a process's entry point only, not for a library call.
    """
    atexit.register(gc.freeze)


def set_threads(n: int | None) -> int:
    """Set the number of numba threads (None: all cores); return the number used.

    Raises ValueError naming ``threads`` unless 1 <= n <= the number of cores numba has.
    """
    most = max_threads()
    if n is None:
        n = most
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 1 <= n <= most:
        raise ParameterError("threads", f"must be an integer in [1, {most}] (the cores), got {n!r}")
    if NO_JIT:
        return 1
    numba.set_num_threads(int(n))
    return numba.get_num_threads()
