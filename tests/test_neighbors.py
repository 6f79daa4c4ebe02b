"""Cell sort and neighbour list against brute force."""

import numpy as np
import pytest

from tests import twins
from wcsph.engine.neighbors import Grid, NeighborSearch, gather
from wcsph.engine.state import FIELD_NAMES, State


def _random(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(0, 1.0, n), rng.uniform(0, 0.5, n)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_list_equals_brute_force(seed):
    x, y = _random(1500, seed)
    radius = 0.05
    ns = NeighborSearch(Grid.covering(0, 1, 0, 0.5, radius * 1.01), len(x), radius, columns=4)
    perm = ns.sort(x, y)
    xs, ys = x[perm], y[perm]
    ns.build(xs, ys)
    assert ns.grown >= 1  # 4 columns overflow: the list grew instead of dropping neighbours
    _, _, _, mask = twins.pairs(xs, ys, radius)
    for a in range(len(xs)):
        got = set(ns.nbr[a, : ns.nn[a]].tolist())
        assert got == set(np.flatnonzero(mask[a]).tolist())


def test_sort_is_by_cell_and_a_permutation():
    x, y = _random(3000, 5)
    grid = Grid.covering(0, 1, 0, 0.5, 0.07)
    ns = NeighborSearch(grid, len(x), 0.07, columns=40)
    perm = ns.sort(x, y)
    assert np.array_equal(np.sort(perm), np.arange(len(x)))
    cells = (np.floor(y[perm] / grid.cell) * grid.ncx + np.floor(x[perm] / grid.cell)).astype(int)
    assert np.all(np.diff(cells) >= 0)
    assert np.array_equal(cells, ns.cell)
    for c in range(grid.ncell):  # start[] brackets each cell
        assert np.all(cells[ns.start[c] : ns.start[c + 1]] == c)


def test_permute_moves_every_field_together():
    x, y = _random(200, 3)
    st = State(x=x, y=y, u=x * 2, v=y * 3, rho=1000 + x, m=y + 1, kind=(x > 0.5).astype(np.int8), id=np.arange(200))
    perm = np.random.default_rng(1).permutation(200)
    st.permute(perm, gather)
    for name in FIELD_NAMES:
        assert getattr(st, name).shape == (200,)
    assert np.allclose(st.u, 2 * st.x) and np.allclose(st.v, 3 * st.y) and np.allclose(st.rho, 1000 + st.x)
    assert np.array_equal(st.id, perm)
    assert np.array_equal(st.kind, (st.x > 0.5).astype(np.int8))
