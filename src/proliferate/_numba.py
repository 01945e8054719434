"""One place for the project's numba policy.

* float64 everywhere, no ``fastmath`` (it silently disables NaN checks).
* On-disk caching, keyed by a hash of the package's source files: numba only checks the
  timestamp of a kernel's own file, so a change in a helper in another module would
  otherwise leave a stale compiled kernel.  Any source edit selects a fresh cache dir.
* Parallel kernels, and every kernel that calls one, are never cached: a cached caller
  of a ``parallel=True`` function segfaults when loaded from the cache (numba issue
  #8578, open in 0.68; seen here).  Mark such callers ``jit(calls_parallel=True)``.
  ``serial_twin`` makes cached serial copies of them for one-thread processes.
* ``PROLIFERATE_NUMBA_CACHE=0`` turns caching off; ``NUMBA_CACHE_DIR`` moves it.
"""

import hashlib
import os
import pathlib
import types

import numba
from numba.core.registry import CPUDispatcher as Dispatcher

_PACKAGE = pathlib.Path(__file__).resolve().parent


def source_hash():
    """Short hash of every .py file of the package (names and contents)."""
    h = hashlib.sha256()
    for path in sorted(_PACKAGE.rglob("*.py")):
        h.update(path.relative_to(_PACKAGE).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


CACHE = os.environ.get("PROLIFERATE_NUMBA_CACHE", "1") != "0"
if CACHE:
    _base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.path.expanduser("~"), ".cache", "proliferate", "numba"
    )
    numba.config.CACHE_DIR = os.path.join(_base, source_hash())


def jit(*args, calls_parallel=False, twin_globals=None, **kwargs):
    """``numba.njit`` with the project's cache policy (see the module docstring).  The
    dispatcher records ``calls_parallel``, so that ``serial_twin`` knows which kernels
    need twins, and ``twin_globals``: names whose value the serial twin takes instead of
    the kernel's (e.g. an inlined variant of a callee, which only a cached twin can
    afford to compile)."""
    cacheable = CACHE and not kwargs.get("parallel", False) and not calls_parallel
    kwargs.setdefault("cache", cacheable)
    if args and callable(args[0]):
        return _marked(numba.njit(*args, **kwargs), calls_parallel, twin_globals)
    decorate = numba.njit(*args, **kwargs)
    return lambda f: _marked(decorate(f), calls_parallel, twin_globals)


def _marked(dispatcher, calls_parallel, twin_globals=None):
    dispatcher.calls_parallel = calls_parallel
    dispatcher.twin_globals = dict(twin_globals or {})
    return dispatcher


def inlined(kernel):
    """The same law as ``kernel``, compiled to be inlined into its callers (a serial twin's
    ``twin_globals``).  Not cached on its own: it would share ``kernel``'s cache files (same
    function, same line), and inlined code is compiled into its caller's cache anyway."""
    return jit(inline="always", cache=False)(kernel.py_func)


def is_parallel(obj):
    """Whether ``obj`` is a kernel that runs in parallel or calls one (never cached)."""
    return isinstance(obj, Dispatcher) and bool(
        obj.targetoptions.get("parallel", False) or getattr(obj, "calls_parallel", False))


_TWINS = {}


def serial_twin(kernel):
    """A cached serial copy of a parallel kernel, or of a kernel that calls one: its Python
    function compiled without ``parallel`` (``prange`` runs as ``range``), whose calls to
    such kernels go to their twins (its globals are a copy of the original's with the
    twins in their place, and the kernel's ``twin_globals`` over them).  Each pair and each
    particle is computed by the same arithmetic in the same order, so a twin's results are
    the original's to the bit; it loads from the cache instead of compiling in every
    process (``engine.serial``)."""
    if kernel in _TWINS:
        return _TWINS[kernel]
    f = kernel.py_func
    scope = dict(f.__globals__, **getattr(kernel, "twin_globals", {}))
    copy = types.FunctionType(f.__code__, scope, f.__name__, f.__defaults__, f.__closure__)
    copy.__qualname__, copy.__module__, copy.__doc__ = f.__qualname__, f.__module__, f.__doc__
    twin = _TWINS[kernel] = jit()(copy)
    for name, value in f.__globals__.items():  # after registering: kernels may call each other
        if is_parallel(value):
            scope[name] = serial_twin(value)
    return twin


def thread_count(threads):
    """The numba threads a ``threads`` config value asks for (0: every core numba
    may use), capped at ``NUMBA_NUM_THREADS``."""
    cap = numba.config.NUMBA_NUM_THREADS
    return min(int(threads) or cap, cap)


class numba_threads:
    """``with numba_threads(k):`` runs the parallel kernels inside on ``k`` threads (a
    ``threads`` config value) and restores the caller's count after.  The engine's
    results are the same for any count; its speed is not, so the count a config asks
    for is the one every engine call uses (before session 15, ``Engine`` ignored it and
    ran on all cores)."""

    def __init__(self, threads):
        self.threads = thread_count(threads)

    def __enter__(self):
        self.previous = numba.get_num_threads()
        numba.set_num_threads(self.threads)
        return self

    def __exit__(self, *exc):
        numba.set_num_threads(self.previous)
        return False
