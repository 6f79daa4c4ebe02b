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

from wcsph.engine._jit import njit, prange


@njit(inline="always")
def min_image(dx, period):
    """dx folded into [-period/2, period/2] when the domain is periodic in x (period > 0)."""
    if period > 0.0:
        if dx > 0.5 * period:
            return dx - period
        if dx < -0.5 * period:
            return dx + period
    return dx


@dataclass(frozen=True)
class Grid:
    """Cell grid over the domain ``[xmin, xmin + ncx*cell) x [ymin, ymin + ncy*cell)``.

    With ``period > 0`` the grid is periodic in x: ``ncx`` cells of width
    ``period / ncx >= cell`` tile exactly one period.
    """

    xmin: float
    ymin: float
    cell: float
    ncx: int
    ncy: int
    period: float = 0.0
    cellx: float = 0.0

    @classmethod
    def covering(cls, xmin, xmax, ymin, ymax, cell, periodic=False):
        ncy = max(1, int(np.ceil((ymax - ymin) / cell)))
        if periodic:
            period = float(xmax - xmin)
            ncx = int(np.floor(period / cell))
            if ncx < 3:
                raise ValueError(f"a periodic domain needs at least 3 cells of {cell:.4g} m across, has {period:.4g} m")
            return cls(float(xmin), float(ymin), float(cell), ncx, ncy, period, period / ncx)
        ncx = max(1, int(np.ceil((xmax - xmin) / cell)))
        return cls(float(xmin), float(ymin), float(cell), ncx, ncy, 0.0, float(cell))

    @property
    def ncell(self):
        return self.ncx * self.ncy


@njit(parallel=True)
def bin_particles(x, y, xmin, ymin, inv_cellx, inv_cell, ncx, ncy, cell):
    """cell[i] = row-major index of the cell holding particle i (clipped to the grid)."""
    for i in prange(x.shape[0]):
        cx = int(np.floor((x[i] - xmin) * inv_cellx))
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
def build_list(x, y, cell, start, ncx, ncy, radius2, period, nbr, nn):
    """Fill ``nbr[a, :nn[a]]`` with every b != a closer than sqrt(radius2).

    Particles must be sorted by cell.  Returns the largest neighbour count;
    if it exceeds ``nbr.shape[1]`` the list is incomplete and must be rebuilt
    with more columns.  With ``period > 0`` the x direction wraps around.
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
        wrap = period > 0.0 and (cx == 0 or cx == ncx - 1)
        lo = max(cx - 1, 0)
        hi = min(cx + 1, ncx - 1)
        for yy in range(max(cy - 1, 0), min(cy + 1, ncy - 1) + 1):
            row = yy * ncx
            for part in range(3 if wrap else 1):
                if wrap:  # the three cells one at a time, their x index wrapped
                    cc = (cx - 1 + part + ncx) % ncx
                    b0, b1 = start[row + cc], start[row + cc + 1]
                else:
                    b0, b1 = start[row + lo], start[row + hi + 1]
                for b in range(b0, b1):
                    if b == a:
                        continue
                    dx = min_image(xa - x[b], period)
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
        bin_particles(x, y, g.xmin, g.ymin, 1.0 / g.cellx, 1.0 / g.cell, g.ncx, g.ncy, self.cell)
        counting_sort(self.cell, self.start, self.fill, self.perm)
        return self.perm

    def build(self, x, y):
        """Build the neighbour list for sorted particles, growing it if it overflowed."""
        g = self.grid
        while True:
            big = build_list(x, y, self.cell, self.start, g.ncx, g.ncy, self.radius**2, g.period, self.nbr, self.nn)
            if big <= self.nbr.shape[1]:
                return big
            self.nbr = np.zeros((x.shape[0], int(big * 1.25) + 4), np.uint32)
            self.grown += 1
