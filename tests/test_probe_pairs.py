"""The symmetric pair loop of ``make bench-pairs`` computes what the gather loop computes (no timing here)."""

import numpy as np

from wcsph.tools.probe_pairs import rhs_gather, rhs_sym, rhs_vector, setup


def test_each_pair_once_gives_the_rates_of_each_pair_twice():
    args = setup(0.0057)
    n = args[0].shape[0]
    g, s = [np.full(n, np.nan) for _ in range(5)], [np.full(n, np.nan) for _ in range(5)]
    rhs_gather(*args, *g)
    rhs_sym(*args, *s)
    for name, a, b in zip(("ax", "ay", "drho", "xu", "xv"), g, s):
        assert np.isfinite(a).all() and np.isfinite(b).all(), name
        assert np.abs(a).max() > 0, name
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name


def test_the_branch_free_reassociated_loop_gives_the_rates_of_the_gather_loop():
    args = setup(0.0057)
    n = args[0].shape[0]
    g, v = [np.full(n, np.nan) for _ in range(5)], [np.full(n, np.nan) for _ in range(5)]
    rhs_gather(*args, *g)
    rhs_vector(*args, *v)
    for name, a, b in zip(("ax", "ay", "drho", "xu", "xv"), g, v):
        assert np.isfinite(b).all(), name
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
