"""Particle geometry: fluid blocks on the dx lattice, walls of boundary particles.

Fluid blocks are cell-centred: a block [x0, x1] x [y0, y1] holds particles at
``x0 + (i + 1/2) dx``, so its particles represent exactly its area.

Walls are polylines with the fluid on their left.  Layer k of boundary
particles lies at the normal distance ``(k + 1/2) s`` outside the line, where
``s`` is the layer spacing: ``dx`` for the ``lattice`` layout (which continues
the fluid lattice) and ``dx/2`` for the paper's ``staggered`` layout, whose odd
layers are also shifted by half a spacing along the wall.  Each boundary
particle represents the area ``s * (tangential spacing)``, so masses are
consistent with the fluid's and density filters see the right volumes.
Vertices are offset along the miter so the layers close around corners.
"""

import numpy as np


def block_points(x, y, dx):
    """Cell-centred lattice points filling the rectangle x=[x0,x1], y=[y0,y1]."""
    nx = int(round((x[1] - x[0]) / dx))
    ny = int(round((y[1] - y[0]) / dx))
    xs = x[0] + (np.arange(nx) + 0.5) * dx
    ys = y[0] + (np.arange(ny) + 0.5) * dx
    gx, gy = np.meshgrid(xs, ys, indexing="xy")
    return gx.ravel(), gy.ravel()


def tank_polyline(x, y):
    """Left wall down, floor, right wall up: the interior is on the left."""
    return np.array([[x[0], y[1]], [x[0], y[0]], [x[1], y[0]], [x[1], y[1]]], dtype=float)


def _offset(points, dist):
    """The polyline moved ``dist`` to its right (outside the fluid), with miter joints."""
    p = np.asarray(points, float)
    d = np.diff(p, axis=0)
    d /= np.linalg.norm(d, axis=1)[:, None]
    n = np.stack([d[:, 1], -d[:, 0]], axis=1)  # right normals
    out = np.empty_like(p)
    out[0] = p[0] + dist * n[0]
    out[-1] = p[-1] + dist * n[-1]
    for i in range(1, len(p) - 1):
        n1, n2 = n[i - 1], n[i]
        out[i] = p[i] + dist * (n1 + n2) / (1.0 + n1 @ n2)
    return out


def _along(a, b, e, length, lo, hi, dx, phase, origin, tol):
    """Positions t (distance from a along e) that cover the layer's stretch [lo, hi] of segment a-b,
    and their spacing ds, by the three rules of ``wall_points``."""
    axis = int(np.argmax(np.abs(e)))
    if origin is not None and abs(e[axis]) > 1.0 - 1e-12:  # horizontal or vertical: the fluid's lattice
        j = np.arange(
            int(np.floor((min(a[axis], b[axis]) - origin[axis]) / dx)) - 4,
            int(np.ceil((max(a[axis], b[axis]) - origin[axis]) / dx)) + 4,
        )
        return np.sort((origin[axis] + (j + phase) * dx - a[axis]) / e[axis]), dx
    nseg = max(1, int(round(length / dx)))
    whole = abs(length / dx - nseg) < 1e-6
    ds = length / nseg if whole else dx
    j = np.arange(int(np.floor(min(lo, length - hi) / ds)) - 2, int(np.ceil(max(hi, length - lo) / ds)) + 2)
    t = (j + phase) * ds
    if not whole and (b[1] < a[1] - tol or (abs(b[1] - a[1]) <= tol and b[0] < a[0])):
        t = length - t[::-1]  # anchored at the lower (then left) end
    return t, ds


def wall_points(points, dx, layers, layout, origin=None):
    """Boundary particles along a polyline: (x, y, area) arrays.

    Layer k lies (k + 1/2) s outside the polyline (s = dx for "lattice", dx/2 for "staggered"), with
    the same positions along a segment in every layer (phase 1/2, or 0 on the odd layers of
    "staggered").  On a horizontal or vertical segment, with ``origin`` (the corner of the fluid's
    lattice), the particles sit at origin + (i + phase) dx along it: a wall continues the fluid's
    lattice exactly (the "lattice" layout) and a fluid row along it feels no sideways force.  On any
    other segment they sit at (i + phase) ds from one end: ds = length / round(length / dx) on a
    segment of whole dx lengths, otherwise ds = dx from its lower (then left) end.  A layer runs on
    past a segment's ends to its miter joints, at the same spacing; a joint with no particle within
    0.6 ds (the layer's median spacing) gets one.
    """
    p = np.asarray(points, float)
    s = dx if layout == "lattice" else 0.5 * dx
    tol = 1e-9 * dx
    xs, ys, areas = [], [], []
    for k in range(layers):
        dist = (k + 0.5) * s
        line = _offset(p, dist)
        phase = 0.5 if (layout == "lattice" or k % 2 == 0) else 0.0
        lx, ly, lds = [], [], []
        last = len(p) - 2
        for i, (a, b) in enumerate(zip(p[:-1], p[1:])):
            length = float(np.linalg.norm(b - a))
            e = (b - a) / length
            n = np.array([e[1], -e[0]])  # right normal (outside the fluid)
            lo = float((line[i] - a - dist * n) @ e)  # where the layer starts and ends, along e
            hi = length + float((line[i + 1] - b - dist * n) @ e)
            t, ds = _along(a, b, e, length, lo, hi, dx, phase, origin, tol)
            t = t[(t >= lo - tol) & ((t <= hi + tol) if i == last else (t < hi - tol))]
            lx.append(a[0] + dist * n[0] + t * e[0])
            ly.append(a[1] + dist * n[1] + t * e[1])
            lds.append(np.full(t.size, ds))
        lx, ly, lds = np.concatenate(lx), np.concatenate(ly), np.concatenate(lds)
        spacing = float(np.median(lds))
        extra = [q for q in line[1:-1] if np.min(np.hypot(lx - q[0], ly - q[1])) > 0.6 * spacing]
        if extra:
            q = np.array(extra)
            lx, ly, lds = np.r_[lx, q[:, 0]], np.r_[ly, q[:, 1]], np.r_[lds, np.full(len(extra), spacing)]
        xs.append(lx), ys.append(ly), areas.append(s * lds)
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(areas)


def wrap_periodic(x, y, area, span, dx):
    """Wall particles of a domain periodic in x, wrapped into [x0, x1) with each position kept once: a wall
    that spans the period puts a particle at both of its ends on a layer whose phase is 0 (the odd layers of
    "staggered"), and those are one periodic position."""
    x = span[0] + np.mod(x - span[0], span[1] - span[0])
    x = np.where(x >= span[1] - 1e-9 * dx, span[0], x)
    _, first = np.unique(np.round(np.column_stack([x, y]) / (1e-6 * dx)), axis=0, return_index=True)
    keep = np.sort(first)
    return x[keep], y[keep], area[keep]


def distance_to_rect(x, y, rx, ry):
    """Euclidean distance from points to the rectangle rx x ry (0 inside)."""
    ddx = np.maximum(np.maximum(rx[0] - x, x - rx[1]), 0.0)
    ddy = np.maximum(np.maximum(ry[0] - y, y - ry[1]), 0.0)
    return np.hypot(ddx, ddy)


def segments_bbox(polylines):
    pts = np.concatenate([np.asarray(p, float) for p in polylines])
    return pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()


def nearest_segment(x, y, polylines):
    """For each point: distance to the nearest wall segment, whether it lies left of it (the fluid
    side), and whether the nearest wall point is a free end of its polyline."""
    best = np.full(x.shape, np.inf)
    left = np.ones(x.shape, bool)
    free = np.zeros(x.shape, bool)
    for line in polylines:
        p = np.asarray(line, float)
        last = len(p) - 2
        for k, (a, b) in enumerate(zip(p[:-1], p[1:])):
            d = b - a
            t_raw = ((x - a[0]) * d[0] + (y - a[1]) * d[1]) / (d @ d)
            t = np.clip(t_raw, 0.0, 1.0)
            dist = np.hypot(x - a[0] - t * d[0], y - a[1] - t * d[1])
            cross = d[0] * (y - a[1]) - d[1] * (x - a[0])  # > 0: left of the segment
            closer = dist < best - 1e-15
            best = np.where(closer, dist, best)
            left = np.where(closer, cross >= 0, left)
            free = np.where(closer, ((k == 0) & (t_raw < 0.0)) | ((k == last) & (t_raw > 1.0)), free)
    return best, left, free


def signed_distance(x, y, polylines):
    """Distance from each point to the nearest wall segment, positive on the fluid (left) side."""
    dist, left, _ = nearest_segment(x, y, polylines)
    return np.where(left, dist, -dist)


def through_walls(x, y, polylines, depth):
    """True where a point lies more than ``depth`` on the wall side (right) of the nearest wall segment.

    A point whose nearest wall point is a free end of a polyline (fluid thrown
    over the top of a tank wall) is not through the wall.  At a corner the
    nearest segment is the first one found; inside the wedge outside a convex
    corner both agree.
    """
    dist, left, free = nearest_segment(x, y, polylines)
    return ~left & (dist > depth) & ~free


def lattice_rows(y_base, level, dx):
    """How many lattice rows of spacing dx fill y_base to ``level``: the whole number nearest (level - y_base) / dx.

    (Rounding down would drop a row whenever dx is given rounded: 4 m at dx = 0.266667 m is 14.99998 rows.)"""
    return int(round((level - y_base) / dx))


def lattice_top(y_base, level, dx):
    """The free surface of those rows, y_base + rows * dx; ``level`` itself where that is within 1e-6 dx of it."""
    top = y_base + lattice_rows(y_base, level, dx) * dx
    return level if abs(top - level) <= 1e-6 * dx else top


def still_water_points(x_span, level, dx, y_base, polylines):
    """Lattice points from x0 to x1 in the rows below ``level`` (``lattice_rows``), on the fluid side of every
    wall, dx/2 clear of it."""
    nx = int(round((x_span[1] - x_span[0]) / dx))
    ny = lattice_rows(y_base, level, dx)
    xs = x_span[0] + (np.arange(nx) + 0.5) * dx
    ys = y_base + (np.arange(ny) + 0.5) * dx
    gx, gy = (a.ravel() for a in np.meshgrid(xs, ys, indexing="xy"))
    keep = signed_distance(gx, gy, polylines) >= 0.5 * dx * (1 - 1e-9)
    return gx[keep], gy[keep]


def _crossings(xs, polylines):
    """For vertical lines at ``xs``: every wall segment they cross, as (column index, y, faces_up, cos) where
    faces_up means the fluid (on the segment's left) lies above it: a bed; else below it: a ceiling."""
    cols, ys, up, cos = [], [], [], []
    for line in polylines:
        p = np.asarray(line, float)
        for a, b in zip(p[:-1], p[1:]):
            d = b - a
            if d[0] == 0.0:
                continue  # vertical: no crossing, only the dx/2 rule
            lo, hi = min(a[0], b[0]), max(a[0], b[0])
            i = np.flatnonzero((xs >= lo) & (xs < hi))
            if i.size:
                cols.append(i)
                ys.append(a[1] + (xs[i] - a[0]) * d[1] / d[0])
                up.append(np.full(i.size, d[0] > 0.0))
                cos.append(np.full(i.size, abs(d[0]) / float(np.hypot(*d))))
    if not cols:
        return (np.zeros(0, np.int64),) + (np.zeros(0),) * 3
    return np.concatenate(cols), np.concatenate(ys), np.concatenate(up), np.concatenate(cos)


def _fill(lo, hi, g_lo, g_hi, dx):
    """Heights and volumes per unit width of the particles of one column interval [lo, hi]: ``g_lo`` above the
    bed to the lowest particle, ``g_hi`` below a ceiling to the highest (None: a free surface, the top
    particle half a spacing below it), evenly spaced, each taking the interval up to the midpoints."""
    if g_hi is None:
        n = int(round((hi - lo - g_lo) / dx + 0.5))
        if n < 1:  # shallower than about dx: dry, as the lattice
            return np.zeros(0), np.zeros(0)
        s = (hi - lo - g_lo) / (n - 0.5)
        y = lo + g_lo + np.arange(n) * s
        vol = np.full(n, s)
        vol[0] = g_lo + 0.5 * s
        return y, vol
    n = int(round((hi - lo - g_lo - g_hi) / dx)) + 1
    if n < 1 or hi - lo < 0.5 * dx:
        return np.zeros(0), np.zeros(0)
    if n == 1:
        return np.array([0.5 * (lo + hi)]), np.array([hi - lo])
    s = (hi - lo - g_lo - g_hi) / (n - 1)
    y = lo + g_lo + np.arange(n) * s
    vol = np.full(n, s)
    vol[0], vol[-1] = g_lo + 0.5 * s, g_hi + 0.5 * s
    return y, vol


def still_water_columns(x_span, level, dx, y_base, polylines):
    """Still water that follows its bed: (x, y, area) of particles in the lattice's columns x0 + (i + 1/2) dx.

    Each column is cut by the walls into intervals of water between a bed below and a ceiling (or the free
    surface ``lattice_top(y_base, level, dx)``) above. An interval holds the whole number of particles nearest
    its depth, evenly spaced: the lowest dx / (2 cos theta) above the bed (dx/2 from a bed of slope theta), the
    highest half a spacing below the surface, or that far below a ceiling; each particle's area is dx times
    its share of the depth, so the column holds its depth exactly and no void is left over a sloping bed.
    Where the bed is flat and the depth a whole number of dx this is the lattice, to the last bit. Points
    within dx/2 of a wall (side walls, corners) are dropped, as ``still_water_points`` does."""
    nx = int(round((x_span[1] - x_span[0]) / dx))
    xs = x_span[0] + (np.arange(nx) + 0.5) * dx
    top = lattice_top(y_base, level, dx)
    col, yc, up, cos = _crossings(xs, polylines)
    out_x, out_y, out_a = [], [], []
    for i in range(nx):
        here = col == i
        order = np.argsort(yc[here], kind="stable")
        cy, cu, cc = yc[here][order], up[here][order], cos[here][order]
        for j in range(cy.size):
            if not cu[j] or cy[j] >= top - 1e-9 * dx:
                continue
            lo = cy[j]
            ceil = cy[j + 1] if j + 1 < cy.size and not cu[j + 1] and cy[j + 1] < top else None
            if j + 1 < cy.size and cu[j + 1] and cy[j + 1] < top:
                continue  # another bed above: inside a wall's solid
            g_lo = min(0.5 * dx / max(cc[j], 1e-12), 2.0 * dx)  # exactly dx/2 on a flat bed (cos = 1)
            if ceil is None:
                y, vol = _fill(lo, top, g_lo, None, dx)
                if abs(lo - y_base) <= 1e-9 * dx and abs(g_lo - 0.5 * dx) <= 1e-12 * dx:
                    n = lattice_rows(y_base, level, dx)  # the flat base: the lattice itself
                    y, vol = y_base + (np.arange(n) + 0.5) * dx, np.full(n, dx)
            else:
                g_hi = min(0.5 * dx / max(cc[j + 1], 1e-12), 2.0 * dx)
                y, vol = _fill(lo, ceil, g_lo, g_hi, dx)
            out_x.append(np.full(y.size, xs[i])), out_y.append(y), out_a.append(vol * dx)
    if not out_x:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    x, y, area = np.concatenate(out_x), np.concatenate(out_y), np.concatenate(out_a)
    keep = signed_distance(x, y, polylines) >= 0.5 * dx * (1 - 1e-6)
    return x[keep], y[keep], area[keep]


def paddle_polyline(x0, y):
    """The paddle face at x0 from top to bottom: the fluid (at x > x0) is on its left."""
    return np.array([[x0, y[1]], [x0, y[0]]], dtype=float)
