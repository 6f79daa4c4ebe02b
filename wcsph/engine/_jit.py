"""The one jit policy of the project.

Threading: on a shared laptop another process often holds one of the cores.
With OpenMP's default busy-wait a static ``prange`` split then spins on the
descheduled thread (a 20k-particle step went from 3.5 ms to 49 ms in
``PERFORMANCE.md``).  We therefore ask for the passive wait policy and prefer
the OpenMP layer, falling back to numba's own workqueue (which never spins).
Measured by ``make bench`` (20k particles, 2 cores, two runs), in M particle-steps/s
with one core taken by a busy loop: active wait 1.29 / 0.98, passive 1.51 / 1.24,
workqueue 1.50 / 1.50, a bounded spin (``GOMP_SPINCOUNT=20000``, honoured if set)
1.29; quiet, passive is as fast as any (2.0 / 2.7).  The active default is the
worst under load in both runs, so it is not ours.  Everything here is only a
default, set before numba creates its thread pool.

Every kernel is compiled with ``cache=True`` (a second run does not recompile)
and without ``fastmath`` so that results do not depend on the thread count.
"""

import os

if "GOMP_SPINCOUNT" not in os.environ:  # a user's bounded spin (libgomp) is honoured as given
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
os.environ.setdefault("NUMBA_THREADING_LAYER_PRIORITY", "omp workqueue tbb")

import numba  # noqa: E402

_OPTIONS = dict(cache=True, nogil=True, error_model="numpy", boundscheck=False)


#: the fast-math flags that let LLVM vectorise a sum (reassociation, the sign of zero, fused multiply-add) without
#: the approximate functions or the no-NaN assumption of ``fastmath=True``
REASSOC = frozenset({"reassoc", "nsz", "contract"})


def njit(fn=None, *, parallel=False, inline="never", reassoc=False):
    """``numba.njit`` with the project's options; ``parallel`` for prange kernels; ``reassoc`` lets a loop's sums be
    reordered (``REASSOC``: deterministic for one binary, so for any thread count, but not the unflagged sums'
    last bits)."""

    def wrap(f):
        extra = {"fastmath": set(REASSOC)} if reassoc else {}
        return numba.njit(parallel=parallel, inline=inline, **_OPTIONS, **extra)(f)

    return wrap(fn) if fn is not None else wrap


prange = numba.prange


def threading_info():
    """(threading layer, thread count) actually in use; call after a parallel kernel ran."""
    try:
        layer = numba.threading_layer()
    except ValueError:
        layer = "not started"
    return layer, numba.get_num_threads()
