"""One place for the project's numba policy.

* float64 everywhere, no ``fastmath`` (it silently disables NaN checks).
* On-disk caching, keyed by a hash of the package's source files: numba only checks the
  timestamp of a kernel's own file, so a change in a helper in another module would
  otherwise leave a stale compiled kernel.  Any source edit selects a fresh cache dir.
* Parallel kernels, and every kernel that calls one, are never cached: a cached caller
  of a ``parallel=True`` function segfaults when loaded from the cache (numba issue
  #8578, open in 0.68; seen here).  Mark such callers ``jit(calls_parallel=True)``.
* ``PROLIFERATE_NUMBA_CACHE=0`` turns caching off; ``NUMBA_CACHE_DIR`` moves it.
"""

import hashlib
import os
import pathlib

import numba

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


def jit(*args, calls_parallel=False, **kwargs):
    """``numba.njit`` with the project's cache policy (see the module docstring)."""
    cacheable = CACHE and not kwargs.get("parallel", False) and not calls_parallel
    kwargs.setdefault("cache", cacheable)
    return numba.njit(*args, **kwargs)


def serial_twin(kernel):
    """A cached serial copy of a parallel kernel: its Python function compiled without
    ``parallel`` (``prange`` runs as ``range``), for callers that would otherwise compile
    the parallel one in every short process (``engine.serial``)."""
    return jit()(kernel.py_func)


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
