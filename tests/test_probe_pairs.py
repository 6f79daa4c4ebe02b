"""The other loops of ``make bench-pairs`` compute what the gather loop computes (no timing here): the symmetric
loop (each pair once) and the branch-free loop with reassociated sums."""

import numpy as np
import pytest

from wcsph.tools.probe_pairs import rhs_gather, rhs_sym, rhs_vector, setup


@pytest.mark.parametrize("loop", [rhs_sym, rhs_vector], ids=["each_pair_once", "branch_free_reassociated"])
def test_the_loop_gives_the_rates_of_the_gather_loop(loop):
    args = setup(0.0057)
    n = args[0].shape[0]
    g, o = [np.full(n, np.nan) for _ in range(5)], [np.full(n, np.nan) for _ in range(5)]
    rhs_gather(*args, *g)
    loop(*args, *o)
    for name, a, b in zip(("ax", "ay", "drho", "xu", "xv"), g, o):
        assert np.isfinite(a).all() and np.isfinite(b).all(), name
        assert np.abs(a).max() > 0, name
        assert np.abs(a - b).max() <= 1e-9 * np.abs(a).max(), name
