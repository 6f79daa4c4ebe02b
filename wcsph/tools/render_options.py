"""What ``wcsph render`` accepts: the fields, the colour range, the size and the window, checked."""

import math

from wcsph.errors import DeckError

#: field name -> (label on the scalar bar)
FIELDS = {
    "pressure": "pressure [Pa]",
    "density": "density [kg/m^3]",
    "velocity": "velocity [m/s]",
    "kind": "kind",  # 0 fluid, 1 wall, 2 paddle
    "id": "id",
}
MAX_SIZE = 8192


def check_options(field, clim, size):
    if field not in FIELDS:
        raise DeckError(("--field", field, "one of " + ", ".join(FIELDS)))
    if clim is not None:
        try:
            lo, hi = (float(v) for v in clim)
        except (TypeError, ValueError):
            raise DeckError(("--clim", clim, "two numbers LO HI")) from None
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise DeckError(("--clim", [lo, hi], "two finite numbers with LO < HI")) from None
        clim = (lo, hi)
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError):
        raise DeckError(("--size", size, "two whole numbers W H (pixels)")) from None
    if not (16 <= w <= MAX_SIZE and 16 <= h <= MAX_SIZE):
        raise DeckError(("--size", [w, h], f"W and H from 16 to {MAX_SIZE} pixels"))
    return clim, (w, h)


def check_window(window):
    if window is None:
        return None
    try:
        x0, x1, y0, y1 = (float(v) for v in window)
    except (TypeError, ValueError):
        raise DeckError(("--window", window, "four numbers X0 X1 Y0 Y1 [m]")) from None
    if not all(math.isfinite(v) for v in (x0, x1, y0, y1)) or not (x0 < x1 and y0 < y1):
        raise DeckError(("--window", [x0, x1, y0, y1], "finite, with X0 < X1 and Y0 < Y1"))
    return (x0, x1, y0, y1)
