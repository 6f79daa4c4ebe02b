"""The one jit policy of the project.

Threading: on a shared laptop another process often holds one of the cores.
With OpenMP's default busy-wait a static ``prange`` split then spins on the
descheduled thread (a 20k-particle step went from 3.5 ms to 49 ms in
``PERFORMANCE.md``).  We therefore ask for the passive wait policy and prefer
the OpenMP layer, falling back to numba's own workqueue (which never spins).
Measured here by ``make bench`` (20k particles, 2 cores): passive keeps about
75 % of its quiet speed with one core taken by another process, while the
active default drops to about half; a bounded spin (``GOMP_SPINCOUNT=20000``,
honoured if you set it) is ~30 % faster on a quiet machine but loses more
under load.  Robustness under load wins the default.  Everything here is only
a default, set before numba creates its thread pool.

Every kernel is compiled with ``cache=True`` (a second run does not recompile)
and without ``fastmath`` so that results do not depend on the thread count.
"""
import os

if "GOMP_SPINCOUNT" not in os.environ:  # a user's bounded spin (libgomp) is honoured as given
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
os.environ.setdefault("NUMBA_THREADING_LAYER_PRIORITY", "omp workqueue tbb")

import numba  # noqa: E402

_OPTIONS = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)


def njit(fn=None, *, parallel=False, inline="never"):
    """``numba.njit`` with the project's options; ``parallel`` for prange kernels."""

    def wrap(f):
        return numba.njit(parallel=parallel, inline=inline, **_OPTIONS)(f)

    return wrap(fn) if fn is not None else wrap


prange = numba.prange


def threading_info():
    """(threading layer, thread count) actually in use; call after a parallel kernel ran."""
    try:
        layer = numba.threading_layer()
    except ValueError:
        layer = "not started"
    return layer, numba.get_num_threads()
