"""Where the load gauges sit: a wall's faces, and the boundary particles behind a stretch of one.

``faces(deck)`` lists every face segment (the static walls' polylines, tanks unfolded, and the paddle at
rest) with the deck key that makes it; ``check(deck, d)`` refuses a wall-pressure sensor or a force segment
that is not on a face, before any particle exists; ``behind(...)`` gives, for a force segment, the weight of
every wall particle in its sum (1 behind the segment, 1/2 for a particle in a corner's wedge, which two faces
share), from the particles' rest positions.
"""

from dataclasses import dataclass

import numpy as np

from wcsph.errors import MISSING

#: a point is on a face within this fraction of dx
ON_FACE = 1e-3


@dataclass
class Face:
    label: str  # the deck key of the wall, e.g. "boundaries.walls[0]"
    line: int  # which polyline (index into the walls' lines, the paddle last)
    k: int  # which segment of it
    a: np.ndarray  # its ends, in the polyline's order (the fluid on the left)
    b: np.ndarray
    paddle: bool

    @property
    def length(self):
        return float(np.hypot(*(self.b - self.a)))

    @property
    def tangent(self):
        return (self.b - self.a) / self.length

    @property
    def normal(self):
        """The unit normal into the fluid (the left of a-b)."""
        e = self.tangent
        return np.array([-e[1], e[0]])

    def where(self, p):
        """(t, s): p's position along the face (0 at a, 1 at b) and its distance from the face's line, > 0 on the
        fluid side."""
        r = np.asarray(p, float) - self.a
        return float(r @ self.tangent) / self.length, float(r @ self.normal)

    def name(self):
        return f"{self.label} from {_pt(self.a)} to {_pt(self.b)}"

    def holds(self, p, dx):
        """Whether p lies on this face, within ON_FACE dx."""
        t, s = self.where(p)
        tol = ON_FACE * dx / self.length
        return abs(s) <= ON_FACE * dx and -tol <= t <= 1 + tol


def _pt(p):
    return "[" + ", ".join(f"{float(c):.6g}" for c in p) + "]"


def faces(deck):
    """Every face segment of the walls and of the paddle at rest."""
    from wcsph.scene.build import _labelled_lines

    lines, labels = _labelled_lines(deck)
    out = []
    n_static = len(deck.boundaries.walls)
    for j, (line, label) in enumerate(zip(lines, labels)):
        p = np.asarray(line, float)
        for k in range(len(p) - 1):
            out.append(Face(label, j, k, p[k].copy(), p[k + 1].copy(), j >= n_static))
    return out


def face_of(point, all_faces, dx):
    """The first face the point lies on (within ON_FACE dx of the segment), or None."""
    return next((f for f in all_faces if f.holds(point, dx)), None)


def face_along(seg, all_faces, dx):
    """The first face both ends of a segment lie on, or None."""
    return next((f for f in all_faces if f.holds(seg[0], dx) and f.holds(seg[1], dx)), None)


def _listing(all_faces):
    shown = "; ".join(f.name() for f in all_faces if not f.paddle)
    return shown if len(shown) < 400 else shown[:397] + "..."


def _segment(i, key, seg, all_faces, dx, what):
    """The static face both ends of ``seg`` lie on, or a problem."""
    fa = face_along(seg, all_faces, dx)
    if fa is None:
        return None, (
            f"gauges[{i}].{key}",
            seg,
            f"{what} must lie along one wall face, both ends on it (within "
            f"{ON_FACE:g} dx); the faces are: {_listing(all_faces)}",
        )
    if fa.paddle:
        return None, (
            f"gauges[{i}].{key}",
            seg,
            f"{what} lies on the wavemaker's paddle, which moves: put it on a "
            "static wall face" + ("" if what == "a wall-pressure segment" else ", or set paddle = true"),
        )
    ta, tb = fa.where(seg[0])[0], fa.where(seg[1])[0]
    if abs(tb - ta) * fa.length < 0.5 * dx:
        return None, (f"gauges[{i}].{key}", seg, f"{what} must be at least dx/2 = {0.5 * dx:g} m long")
    return fa, None


def check(deck, d):
    """The problems (key, value, what is allowed) of the wall_pressure and force gauges' positions."""
    problems = []
    all_faces = faces(deck)
    dx, h = d.dx, d.h
    for i, g in enumerate(deck.gauges):
        if g.kind == "wall_pressure":
            if (g.at is None) == (g.segment is None):
                problems.append(
                    (
                        f"gauges[{i}].at",
                        MISSING if g.at is None else g.at,
                        "give one of at = [x, y] (a point sensor) or segment = [[x0, y0], [x1, y1]] (the "
                        "mean over a sensor face), on a wall face",
                    )
                )
                continue
            if g.spacing is not None and g.segment is None:
                problems.append((f"gauges[{i}].spacing", g.spacing, "only used with segment"))
            if g.offset is not None and g.offset > 2.0 * h:
                problems.append(
                    (
                        f"gauges[{i}].offset",
                        g.offset,
                        f"at most 2h = {2 * h:.4g} m: the sample point's kernel must reach the wall's face",
                    )
                )
            if g.at is not None:
                f = face_of(g.at, all_faces, dx)
                if f is None:
                    problems.append(
                        (
                            f"gauges[{i}].at",
                            g.at,
                            f"must lie on a wall face (its line, within "
                            f"{ON_FACE:g} dx); the faces are: {_listing(all_faces)}",
                        )
                    )
                elif f.paddle:
                    problems.append(
                        (
                            f"gauges[{i}].at",
                            g.at,
                            "lies on the wavemaker's paddle, which moves: a "
                            "sensor goes on a static wall face (a force gauge with paddle = true gives the "
                            "paddle's load)",
                        )
                    )
            else:
                _, bad = _segment(i, "segment", g.segment, all_faces, dx, "a wall-pressure segment")
                if bad:
                    problems.append(bad)
        elif g.kind == "force":
            if (g.segment is None) == (not g.paddle):
                problems.append(
                    (
                        f"gauges[{i}].segment",
                        MISSING if g.segment is None else g.segment,
                        "give one of segment = [[x0, y0], [x1, y1]] (along a static wall face) or paddle = true",
                    )
                )
            elif g.paddle and deck.wavemaker is None:
                problems.append((f"gauges[{i}].paddle", True, "the deck has no [wavemaker] (no paddle)"))
            elif g.segment is not None:
                _, bad = _segment(i, "segment", g.segment, all_faces, dx, "a force segment")
                if bad:
                    problems.append(bad)
    return problems


def sensor_points(g, all_faces, d, offset):
    """(points on the face, sample points) of a wall_pressure gauge: its point, or points every ``spacing``
    along its segment (centred on it, at least one); each sample point ``offset`` off the face into the fluid
    and, near a corner, as far off the other faces too (a floor's compressed first layer is no side-wall
    load)."""
    if g.at is not None:
        f = face_of(g.at, all_faces, d.dx)
        pts = np.array([g.at], float)
    else:
        a, b = (np.asarray(p, float) for p in g.segment)
        f = face_along(g.segment, all_faces, d.dx)
        n = max(1, int(round(float(np.hypot(*(b - a))) / (g.spacing or d.dx))))
        pts = a + ((np.arange(n) + 0.5) / n)[:, None] * (b - a)
    samples = pts + offset * f.normal
    for other in all_faces:
        if other is f or other.paddle:
            continue
        for q in samples:
            t, s = other.where(q)
            if 0.0 <= t <= 1.0 and -ON_FACE * d.dx <= s < offset:
                q += (offset - s) * other.normal
    return pts, samples


def behind(seg, deck, d, x, y, kind_wall):
    """The weight of each particle in a force segment's sum, from rest positions (x, y) (``kind_wall``: the mask
    of static wall particles): a wall particle counts for the face whose strip (the band behind the face, as
    long as it) holds it, split evenly where strips overlap; one in no strip (a corner's wedge) is shared by the
    faces that meet at the nearest corner. It counts for the segment where its position along the face lies
    within the segment's, the segment's ends at the face's ends open to the wedges beyond."""
    static = [f for f in faces(deck) if not f.paddle]
    dx = d.dx
    depth = (deck.boundaries.layers + 1) * dx  # deeper than any wall's layers
    xw, yw = x[kind_wall], y[kind_wall]
    share = np.zeros((len(static), xw.size))
    t_of = np.zeros((len(static), xw.size))
    for j, f in enumerate(static):
        e, n = f.tangent, f.normal
        rx, ry = xw - f.a[0], yw - f.a[1]
        t = (rx * e[0] + ry * e[1]) / f.length
        s = rx * n[0] + ry * n[1]
        t_of[j] = t
        share[j] = (t >= -1e-9) & (t <= 1 + 1e-9) & (s < 0) & (s > -depth)
    count = share.sum(axis=0)
    share[:, count > 0] /= count[count > 0]
    lonely = np.nonzero(count == 0)[0]
    for q in lonely:
        best, near = np.inf, []
        for j, f in enumerate(static):
            for end in (f.a, f.b):
                dist = float(np.hypot(xw[q] - end[0], yw[q] - end[1]))
                if dist < best - 1e-9 * dx:
                    best, near = dist, [j]
                elif abs(dist - best) <= 1e-9 * dx:
                    near.append(j)
        if best < depth * 1.5:
            for j in near:
                share[j, q] = 1.0 / len(near)
    a, b = (np.asarray(p, float) for p in seg)
    f = face_along(seg, static, dx)
    j = static.index(f)
    ta, tb = sorted((f.where(a)[0], f.where(b)[0]))
    tol = ON_FACE * dx / f.length
    lo = -np.inf if ta <= tol else ta
    hi = np.inf if tb >= 1 - tol else tb
    inside = (t_of[j] >= lo) & (t_of[j] < hi)
    out = np.zeros(x.shape)
    out[np.nonzero(kind_wall)[0]] = np.where(inside, share[j], 0.0)
    return out
