"""Cell-linked list with a counting sort, and a stored neighbour list.

Every step the particles are binned into square cells of side ``>= 2h + skin``,
counting-sorted by cell (row-major: ``cell = cy * ncx + cx``) and every particle
field is permuted into that order.  After the sort the three cells of a stencil
row are one contiguous index range, so a particle's candidates are three
ranges.  The neighbour list stores, for every particle, the indices of all
particles within ``2h + skin`` (itself excluded) as ``uint32`` (unsigned
indices let LLVM drop the negative-index wrap-around).  Both right-hand-side
evaluations of a predictor-corrector step reuse it; the skin covers the motion
between them and the driver checks that it does.

If a particle has more neighbours than the list has columns, ``build_list``
reports the true maximum and the driver grows the list and rebuilds (the
JAX-MD overflow idea): nothing is silently dropped.
"""
from dataclasses import dataclass

import numpy as np

from wcsph._jit import njit, prange


@dataclass(frozen=True)
class Grid:
    """Cell grid over the domain ``[xmin, xmin + ncx*cell) x [ymin, ymin + ncy*cell)``."""

    xmin: float
    ymin: float
    cell: float
    ncx: int
    ncy: int

    @classmethod
    def covering(cls, xmin, xmax, ymin, ymax, cell):
        ncx = max(1, int(np.ceil((xmax - xmin) / cell)))
        ncy = max(1, int(np.ceil((ymax - ymin) / cell)))
        return cls(float(xmin), float(ymin), float(cell), ncx, ncy)

    @property
    def ncell(self):
        return self.ncx * self.ncy


@njit(parallel=True)
def bin_particles(x, y, xmin, ymin, inv_cell, ncx, ncy, cell):
    """cell[i] = row-major index of the cell holding particle i (clipped to the grid)."""
    for i in prange(x.shape[0]):
        cx = int(np.floor((x[i] - xmin) * inv_cell))
        cy = int(np.floor((y[i] - ymin) * inv_cell))
        cx = min(max(cx, 0), ncx - 1)
        cy = min(max(cy, 0), ncy - 1)
        cell[i] = cy * ncx + cx


@njit
def counting_sort(cell, start, fill, perm):
    """Stable counting sort by cell.

    ``start`` (ncell + 1) receives the first sorted index of every cell,
    ``perm[k]`` the old index of the particle that goes to position ``k``;
    ``fill`` (ncell) is scratch.  Afterwards ``cell`` is the sorted cell index.
    """
    ncell = start.shape[0] - 1
    for c in range(ncell + 1):
        start[c] = 0
    for i in range(cell.shape[0]):
        start[cell[i] + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    for c in range(ncell):
        fill[c] = start[c]
    for i in range(cell.shape[0]):
        c = cell[i]
        perm[fill[c]] = i
        fill[c] += 1
    for c in range(ncell):
        for k in range(start[c], start[c + 1]):
            cell[k] = c


@njit(parallel=True)
def gather(src, perm, dst):
    """dst[k] = src[perm[k]] (works for any dtype; one compiled version per dtype)."""
    for k in prange(perm.shape[0]):
        dst[k] = src[perm[k]]


@njit(parallel=True)
def build_list(x, y, cell, start, ncx, ncy, radius2, nbr, nn):
    """Fill ``nbr[a, :nn[a]]`` with every b != a closer than sqrt(radius2).

    Particles must be sorted by cell.  Returns the largest neighbour count;
    if it exceeds ``nbr.shape[1]`` the list is incomplete and must be rebuilt
    with more columns.
    """
    n = x.shape[0]
    kmax = nbr.shape[1]
    for a in prange(n):
        c = cell[a]
        cy = c // ncx
        cx = c - cy * ncx
        xa = x[a]
        ya = y[a]
        cnt = 0
        lo = max(cx - 1, 0)
        hi = min(cx + 1, ncx - 1)
        for yy in range(max(cy - 1, 0), min(cy + 1, ncy - 1) + 1):
            row = yy * ncx
            for b in range(start[row + lo], start[row + hi + 1]):
                if b == a:
                    continue
                dx = xa - x[b]
                dy = ya - y[b]
                if dx * dx + dy * dy < radius2:
                    if cnt < kmax:
                        nbr[a, cnt] = b
                    cnt += 1
        nn[a] = cnt
    big = 0
    for a in range(n):
        if nn[a] > big:
            big = nn[a]
    return big


class NeighborSearch:
    """Owns the cell grid, the sort scratch and the neighbour list of one run."""

    def __init__(self, grid: Grid, n: int, radius: float, columns: int):
        if grid.cell < radius:
            raise ValueError("cell side must be at least the search radius")
        self.grid = grid
        self.radius = float(radius)
        self.cell = np.empty(n, np.int64)
        self.start = np.empty(grid.ncell + 1, np.int64)
        self.fill = np.empty(grid.ncell, np.int64)
        self.perm = np.empty(n, np.int64)
        self.nbr = np.zeros((n, columns), np.uint32)
        self.nn = np.zeros(n, np.int64)
        self.grown = 0

    def sort(self, x, y):
        """Bin and counting-sort; returns the permutation to apply to every field."""
        g = self.grid
        bin_particles(x, y, g.xmin, g.ymin, 1.0 / g.cell, g.ncx, g.ncy, self.cell)
        counting_sort(self.cell, self.start, self.fill, self.perm)
        return self.perm

    def build(self, x, y):
        """Build the neighbour list for sorted particles, growing it if it overflowed."""
        g = self.grid
        while True:
            big = build_list(x, y, self.cell, self.start, g.ncx, g.ncy, self.radius ** 2, self.nbr, self.nn)
            if big <= self.nbr.shape[1]:
                return big
            self.nbr = np.zeros((x.shape[0], int(big * 1.25) + 4), np.uint32)
            self.grown += 1
