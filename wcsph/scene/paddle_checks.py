"""The wavemaker against the scene it moves in: the domain, the walls under its foot, the water before it.

``check_wavemaker`` is part of :func:`wcsph.scene.build.cross_check`: errors for a paddle that would sweep
out of the domain or into a tank wall, whose foot lifts off the bed (water drains under it), whose
motion does not start at 0, or whose wave cannot exist; warnings for a depth unlike the still water's
at the paddle and for regular waves over Miche's breaking limit.
"""

import math

import numpy as np

from wcsph.deck.model import StillWater, Tank
from wcsph.engine.boundaries.wavemakers import make_law
from wcsph.scene import geometry

#: the largest jump of the paddle at t = 0 a motion file may ask for (its first value), in dx
START_JUMP = 0.1


def check_wavemaker(deck, d, warnings, deck_dir, walls, rects):
    """Errors (returned) and warnings (appended) for the wavemaker against the domain, walls and water;
    ``walls``: the static walls' polylines, ``rects``: each fluid region's ([x0, x1], [y0, y1]) as filled."""
    w = deck.wavemaker
    if w is None:
        return []
    problems = []
    xmin, xmax, ymin, ymax = d.domain
    s = d.dx if deck.boundaries.layout == "lattice" else 0.5 * d.dx
    back = deck.boundaries.layers * s + d.dx
    law = d.law if d.law is not None else make_law(w, d.g, deck_dir)
    lo, hi = law.swept()
    start = law.at(0.0)[0]  # the paddle is built at x0 (upright) and moves by the law from its first instant
    shift = start if law.motion == "piston" else (w.y[1] - w.y[0]) * math.sin(start)
    if abs(shift) > START_JUMP * d.dx:  # a smaller jump (a sensor's offset) moves the paddle within a tenth of dx
        what = f"x = {start:g} m" if law.motion == "piston" else f"theta = {start:g} rad"
        problems.append(
            (
                "wavemaker.path" if w.kind == "file" else "wavemaker",
                getattr(w, "path", w.kind),
                f"the motion starts at {what}, moving the paddle {shift:.4g} m from wavemaker.x0 = {w.x0:g} m "
                f"at t = 0, over {START_JUMP:g} dx; it must start at 0 (the paddle is built at x0): subtract "
                f"the first value from the column (and add it to x0 for a piston)",
            )
        )
    if d.wavemaker.get("motion") == "flap":
        if max(abs(lo), abs(hi)) > math.radians(60):
            problems.append(
                (
                    "wavemaker",
                    w.kind,
                    f"the flap would swing to {math.degrees(max(abs(lo), abs(hi))):.0f} deg; at most 60 deg is allowed",
                )
            )
        reach = (w.y[1] - w.y[0]) * math.sin(max(abs(lo), abs(hi)))
        lo, hi = -reach, reach
    if w.x0 + lo - back < xmin or w.x0 + hi > xmax:
        flap = d.wavemaker.get("motion") == "flap"  # its reach grows with its height y, a piston's with the stroke
        problems.append(
            (
                "wavemaker.y" if flap else "wavemaker.x0",
                w.y if flap else w.x0,
                f"the paddle {'(hinged at x0 = ' + format(w.x0, 'g') + ' m) ' if flap else ''}sweeps "
                f"x = {w.x0 + lo - back:.4g}..{w.x0 + hi:.4g} m, outside the domain x = {xmin:.4g}..{xmax:.4g} m",
            )
        )
    else:
        problems += _paddle_foot(deck, d, law, lo, hi, walls)
    for tank in [wall for wall in deck.boundaries.walls if isinstance(wall, Tank)]:
        if tank.x[0] < w.x0 < tank.x[1] and w.x0 + lo - back < tank.x[0]:
            problems.append(
                (
                    "wavemaker.x0",
                    w.x0,
                    f"the paddle (stroke {hi - lo:.4g} m, {back:.3g} m thick) would hit "
                    f"the tank wall at x = {tank.x[0]:g} m",
                )
            )
    for i in range(len(deck.fluid)):
        x_lo = rects[i][0][0]
        if x_lo < w.x0 - 1e-9:
            problems.append((f"fluid[{i}].x", rects[i][0], f"starts behind the paddle at x0 = {w.x0:g} m"))
        top = rects[i][1][1]
        if w.y[1] < top + 0.0:
            warnings.append(f"wavemaker.y: the paddle top {w.y[1]:g} m is below the water surface {top:g} m")
    still = next((f for f in deck.fluid if isinstance(f, StillWater)), None)
    bed = _bed_under(walls, w.x0, still.level) if still is not None else None
    if hasattr(w, "depth") and bed is not None and abs(still.level - bed - w.depth) > 0.01 * w.depth:
        warnings.append(
            f"wavemaker.depth = {w.depth:g} m, but the still water is {still.level - bed:g} m deep at the "
            f"paddle (fluid[{deck.fluid.index(still)}].level = {still.level:g} m over the bed at y = {bed:g} m "
            f"under x0 = {w.x0:g} m): the stroke is designed for wavemaker.depth"
        )
    if w.kind == "piston_solitary" and w.height > 0.83 * w.depth:
        problems.append(
            (
                "wavemaker.height",
                w.height,
                f"H0/h0 = {w.height / w.depth:.3g}: a solitary wave exists only "
                f"up to H0/h0 = 0.83 (Longuet-Higgins & Fenton 1974); wavemaker.depth = {w.depth:g} m",
            )
        )
    elif w.kind in ("piston_regular", "flap_regular"):
        k = law.derived["k"]
        limit = 0.142 * 2 * math.pi / k * math.tanh(k * w.depth)  # Miche (1944): the steepest wave that holds
        if w.height > limit:
            warnings.append(
                f"wavemaker.height = {w.height:g} m is over Miche's breaking limit {limit:.3g} m for "
                f"T = {w.period:g} s in {w.depth:g} m: the waves will break near the paddle"
            )
    return problems


def _paddle_foot(deck, d, law, lo, hi, walls):
    """A paddle whose foot lifts clear of the walls (on the fluid's side) anywhere on its travel lets water under it."""
    w = deck.wavemaker
    foot = np.linspace(w.x0 + lo, w.x0 + hi, 41) if law.motion == "piston" else np.array([w.x0])
    gap, fluid_side, free = geometry.nearest_segment(foot, np.full(foot.shape, w.y[0]), walls)
    gap = np.where(fluid_side, gap, 0.0)  # a foot below the bed (through it) is sealed
    if gap.max() <= d.dx + 1e-9:
        return []
    k = int(np.argmax(gap))
    key, value = ("wavemaker.x0", w.x0) if free[k] else ("wavemaker.y", w.y)  # past a bed's end, or above the bed
    return [
        (
            key,
            value,
            f"the paddle's foot (y = {w.y[0]:g} m) comes {gap[k]:.4g} m from the nearest wall at "
            f"x = {foot[k]:.4g} m{' (past the end of the wall)' if free[k] else ''}: water would drain under it; "
            f"a wall (the bed) must run within dx = {d.dx:g} m of the foot over its whole travel",
        )
    ]


def _bed_under(walls, x, below):
    """The highest wall point at abscissa x that lies below ``below`` (the bed under x), or None."""
    best = None
    for line in walls:
        for (x1, y1), (x2, y2) in zip(line[:-1], line[1:]):
            if min(x1, x2) <= x <= max(x1, x2):
                y = min(y1, y2) if x1 == x2 else y1 + (y2 - y1) * (x - x1) / (x2 - x1)
                if y < below and (best is None or y > best):
                    best = y
    return best
