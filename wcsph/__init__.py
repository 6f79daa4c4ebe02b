"""wcsph: 2D weakly-compressible SPH for dam breaks and coastal waves.

Importing the package fixes numba's threading policy before numba starts any
threads (see :mod:`wcsph.engine._jit`), so import ``wcsph`` before anything that
imports numba.
"""

from wcsph.engine import _jit  # noqa: F401  (sets the threading layer / wait policy)

__version__ = "0.1.0"
