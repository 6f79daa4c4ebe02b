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


def wall_points(points, dx, layers, layout):
    """Boundary particles along a polyline: (x, y, area) arrays."""
    s = dx if layout == "lattice" else 0.5 * dx
    xs, ys, areas = [], [], []
    for k in range(layers):
        line = _offset(points, (k + 0.5) * s)
        phase = 0.5 if (layout == "lattice" or k % 2 == 0) else 0.0
        for a, b in zip(line[:-1], line[1:]):
            length = float(np.linalg.norm(b - a))
            nseg = max(1, int(round(length / dx)))
            t = (np.arange(nseg) + phase) / nseg
            xs.append(a[0] + t * (b[0] - a[0]))
            ys.append(a[1] + t * (b[1] - a[1]))
            areas.append(np.full(nseg, s * length / nseg))
        if phase == 0.0:  # closing point of an unshifted layer
            xs.append(line[-1:, 0])
            ys.append(line[-1:, 1])
            areas.append(np.array([s * dx]))
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(areas)


def distance_to_rect(x, y, rx, ry):
    """Euclidean distance from points to the rectangle rx x ry (0 inside)."""
    ddx = np.maximum(np.maximum(rx[0] - x, x - rx[1]), 0.0)
    ddy = np.maximum(np.maximum(ry[0] - y, y - ry[1]), 0.0)
    return np.hypot(ddx, ddy)


def segments_bbox(polylines):
    pts = np.concatenate([np.asarray(p, float) for p in polylines])
    return pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()
