"""Gauges: quantities sampled while the run goes, each written to its own CSV.

Every file starts with ``#`` lines (what the gauge measures, units), then a
header row; each sample is one line, flushed at once, so a crash loses at most
the line being written and the file only ever grows.  Gauge kinds live in
:data:`GAUGES`, a registry keyed by the deck's ``gauges[].kind``.
"""

import numpy as np

from wcsph.driver.loads import Force, WallPressure
from wcsph.driver.sampling import _probe_at
from wcsph.engine._jit import njit
from wcsph.engine.kernels import KERNELS
from wcsph.engine.kinds import FLUID
from wcsph.engine.surface import bed_under, column_surface, connected_surface, crest_near, mass_depth, surface_along
from wcsph.io.rows import open_rows


@njit
def _max_fluid_x(x, kind):
    best = -np.inf
    for i in range(x.shape[0]):
        if kind[i] == FLUID and x[i] > best:
            best = x[i]
    return best


@njit
def _front_particle(x, y, kind):
    """(x, y) of the fluid particle furthest in +x."""
    best = -np.inf
    by = np.nan
    for i in range(x.shape[0]):
        if kind[i] == FLUID and x[i] > best:
            best = x[i]
            by = y[i]
    return best, by


def _wall_ahead(x, y, walls):
    """Distance from (x, y) along +x to the first wall line the ray meets (inf: none)."""
    best = np.inf
    for line in walls:
        for (ax, ay), (bx, by) in zip(line[:-1], line[1:]):
            if ay == by or not min(ay, by) <= y <= max(ay, by):
                continue
            xc = ax + (y - ay) * (bx - ax) / (by - ay)
            if xc >= x - 1e-12:
                best = min(best, xc - x)
    return best


class SurgeFront:
    """Leading edge of the fluid: max x over fluid particles + dx/2 (a particle spans dx); where that particle
    is within dx of a wall line ahead of it (touching it: fluid stops about dx/2 short of a wall's line), the
    wall's line."""

    columns = ("t", "x_front")
    units = ("s", "m")

    def __init__(self, spec, derived, deck=None, level=None, walls=None):
        self.name = spec.name
        self.every = spec.every
        self.dx = derived.dx
        self.half_dx = 0.5 * derived.dx
        self.walls = [np.asarray(w, float) for w in (walls or [])]
        self.describe = (
            "surge front: max x of fluid particles + dx/2, or the line of a wall the front particle "
            "touches (within dx of it) (x from the deck origin)"
        )

    def sample(self, t, state):
        if not self.walls:
            return (t, _max_fluid_x(state.x, state.kind) + self.half_dx)
        x, y = _front_particle(state.x, state.y, state.kind)
        gap = _wall_ahead(x, y, self.walls) if np.isfinite(x) else np.inf
        return (t, x + gap if gap <= self.dx * (1 + 1e-9) else x + self.half_dx)


@njit
def _top_in_window(x, y, kind, x_lo, x_hi):
    """(x, y) of the highest fluid particle with x_lo <= x < x_hi; y = -inf if none."""
    best = -np.inf
    bx = np.nan
    for i in range(x.shape[0]):
        if kind[i] == FLUID and x_lo <= x[i] < x_hi and y[i] > best:
            best = y[i]
            bx = x[i]
    return bx, best


def _theory(derived, deck):
    """eta(x, t) of the wave the wavemaker aims at, or None: the solitary wave, or for regular waves linear
    theory with the dispersive start-up of the ramped motion (``Regular.linear_wave``; computed once per x)."""
    w = derived.wavemaker
    spec = deck.wavemaker if deck is not None else None
    if not w or spec is None:
        return None
    x0, t0 = spec.x0, spec.start
    if w["kind"] == "piston_solitary":
        H, k, c, lam = spec.height, w["k"], w["celerity"], w["lam"]
        return lambda x, t: H / np.cosh(k * (x - (x0 + c * max(t - t0, 0.0) - lam))) ** 2
    if w["kind"] in ("piston_regular", "flap_regular"):
        from wcsph.engine.boundaries.wavemakers import make_law

        law, series = derived.law or make_law(spec, derived.g), {}

        def eta(x, t):
            if x not in series:
                series[x] = law.linear_wave(x - x0, deck.time.t_end)
            return float(np.interp(t, *series[x]))

        return eta
    return None


class Elevation:
    """Free-surface elevation above still water at x (NaN: dry).

    ``surface = "kernel"`` (the default): where the fluid's kernel-summed volume
    fraction is 1/2 (:mod:`wcsph.engine.surface`); ``"top"``: the highest fluid particle
    within dx of x, + dx/2; ``"mass"``: the kernel surface of the start (``initial``,
    the scene's state) plus the change since then of the fluid mass per unit length
    over rho0 at x (``surface.mass_depth``, radius ``width``, default 4h): for mean
    levels, which the kernel surface lets creep up as the surface layer disorders.
    """

    units = ("s", "m", "m")

    def __init__(self, spec, derived, deck=None, level=None, initial=None):
        self.name, self.every, self.x = spec.name, spec.every, spec.x
        self.dx = derived.dx
        self.level = spec.level if spec.level is not None else level
        self.method, self.h = spec.surface, derived.h
        self.kernel = KERNELS[deck.physics.kernel.kind] if deck is not None else 0
        self.theory = _theory(derived, deck)
        self.columns = ("t", "eta") + (("eta_theory",) if self.theory else ())
        self.units = self.units[: len(self.columns)]
        w = derived.wavemaker
        if self.theory and w.get("kind") == "piston_solitary":  # the time origin, beside the column (docs/waves.md)
            sp = deck.wavemaker
            self.units = self.units[:2] + (
                f"m; the Goring wave, crest at x0 + c (t - start) - lam with "
                f"x0 = {sp.x0:g} m, "
                f"start = {sp.start:g} s, c = {w['celerity']:.6g} m/s, "
                f"lam = {w['lam']:.6g} m",
            )
        how = {
            "kernel": "fluid volume fraction 1/2 (kernel sum)",
            "top": "top fluid particle within dx, + dx/2",
            "connected": "the first volume fraction 1/2 (fluid and walls) stepping up from the bed",
        }
        if self.method == "connected":
            if initial is None:
                raise ValueError("a connected elevation gauge needs the scene's initial state")
            self.bed = bed_under(initial, self.x, derived.dx)
        if self.method == "mass":
            self.width, self.rho0 = getattr(spec, "width", None) or 4.0 * derived.h, derived.rho0
            if initial is None:
                raise ValueError("a mass elevation gauge needs the scene's initial state")
            self.eta0 = self._kernel(initial)
            self.d0 = mass_depth(initial.x, initial.kind, initial.m, self.x, self.width, self.rho0)
            how["mass"] = (
                f"the start's kernel surface {self.eta0:+.6g} m plus the change of the fluid mass per "
                f"unit length / rho0, Wendland-smoothed over {self.width:g} m"
            )
        self.describe = (
            f"free-surface elevation above y = {self.level:g} m at x = {self.x:g} m, "
            f"{how[self.method]} (NaN: dry); surface = {self.method}"
        )

    def _kernel(self, state):
        return (
            column_surface(state.x, state.y, state.m / state.rho, state.kind, self.x, self.h, self.kernel) - self.level
        )

    def sample(self, t, state):
        if self.method == "kernel":
            eta = self._kernel(state)
        elif self.method == "mass":
            eta = self.eta0 + mass_depth(state.x, state.kind, state.m, self.x, self.width, self.rho0) - self.d0
        elif self.method == "connected":
            eta = (
                connected_surface(
                    state.x, state.y, state.m / state.rho, state.kind, self.x, self.h, self.kernel, self.bed
                )
                - self.level
            )
        else:
            _, top = _top_in_window(state.x, state.y, state.kind, self.x - self.dx, self.x + self.dx)
            eta = top + 0.5 * self.dx - self.level if np.isfinite(top) else np.nan
        return (t, eta) + ((self.theory(self.x, t),) if self.theory else ())


class Probe:
    """Pressure and velocity where the deck puts the probe (never moved), Shepard-interpolated over the fluid
    within 2h; ``support`` is the kernel sum of the fluid volume there (1 inside, ~1/2 on a wall face)."""

    columns = ("t", "p", "u", "v", "support")
    units = ("s", "Pa", "m/s", "m/s", "1")
    fill = ("nan",)  # the support of rows written before it was a column (a resumed older run)

    def __init__(self, spec, derived, deck=None, level=None):
        self.name, self.every = spec.name, spec.every
        self.x, self.y = spec.x, spec.y
        self.h, self.kernel = derived.h, KERNELS[deck.physics.kernel.kind] if deck is not None else 0
        self.describe = (
            f"pressure and velocity at ({self.x:.6g}, {self.y:.6g}) m, where the deck puts the probe: "
            f"Shepard-interpolated over the fluid within the kernel's support 2h = {2 * self.h:.6g} m "
            "(NaN when no fluid is within it); support = kernel sum of the fluid volume m/rho there "
            "(1 inside the fluid, about 1/2 on a wall face or the free surface, 0 dry)"
        )

    def sample(self, t, state):
        return (t,) + tuple(
            _probe_at(
                state.x,
                state.y,
                state.kind,
                state.p,
                state.u,
                state.v,
                state.m,
                state.rho,
                self.x,
                self.y,
                self.h,
                self.kernel,
            )
        )


class Crest:
    """Height above still water and position of the highest crest (within x, if given).

    ``surface = "kernel"`` (the default): the highest point of the kernel surface
    (:mod:`wcsph.engine.surface`) within 2h of the highest fluid particle; ``"top"``: that
    particle, + dx/2.
    """

    columns = ("t", "x_crest", "eta_crest")
    units = ("s", "m", "m")

    def __init__(self, spec, derived, deck=None, level=None):
        self.name, self.every = spec.name, spec.every
        self.dx, self.h = derived.dx, derived.h
        self.method = spec.surface
        self.kernel = KERNELS[deck.physics.kernel.kind] if deck is not None else 0
        self.window = spec.x if spec.x is not None else (-np.inf, np.inf)
        self.level = spec.level if spec.level is not None else level
        what = "the kernel surface's highest point" if self.method == "kernel" else "the highest fluid particle + dx/2"
        self.describe = f"crest: {what}, above y = {self.level:g} m in x = {list(self.window)}; surface = {self.method}"

    def sample(self, t, state):
        xc, top = _top_in_window(state.x, state.y, state.kind, self.window[0], self.window[1])
        if not np.isfinite(top):
            return (t, xc, np.nan)
        if self.method == "kernel":
            xk, yk = crest_near(state.x, state.y, state.m / state.rho, state.kind, xc, self.h, self.kernel, self.dx)
            if np.isfinite(yk):
                return (t, xk, yk - self.level)
        return (t, xc, top + 0.5 * self.dx - self.level)


class Runup:
    """Highest elevation above still water reached by the fluid beyond x_from."""

    columns = ("t", "x", "runup")
    units = ("s", "m", "m")

    def __init__(self, spec, derived, deck=None, level=None):
        self.name, self.every = spec.name, spec.every
        self.dx, self.x_from = derived.dx, spec.x_from
        self.level = spec.level if spec.level is not None else level
        self.describe = f"run-up above y = {self.level:g} m of fluid beyond x = {self.x_from:g} m"

    def sample(self, t, state):
        xr, top = _top_in_window(state.x, state.y, state.kind, self.x_from, np.inf)
        return (t, xr, top + 0.5 * self.dx - self.level if np.isfinite(top) else np.nan)


class Profile:
    """eta(x) above still water along a range, one row per sample (NaN where dry): the kernel surface, or the
    connected one (``Elevation``), at every ``spacing`` from x0 to x1."""

    def __init__(self, spec, derived, deck=None, level=None, initial=None):
        self.name, self.every = spec.name, spec.every
        step = spec.spacing or derived.dx
        n = int(np.floor((spec.x[1] - spec.x[0]) / step + 1e-9)) + 1
        self.xs = spec.x[0] + step * np.arange(n)
        self.level = spec.level if spec.level is not None else level
        self.method, self.h = spec.surface, derived.h
        self.kernel = KERNELS[deck.physics.kernel.kind] if deck is not None else 0
        self.columns = ("t",) + tuple(f"{x:.9g}" for x in self.xs)
        self.units = ("s",) + ("m",) * n
        if self.method == "connected":
            self.beds = np.array([bed_under(initial, x, derived.dx) for x in self.xs])
        self.describe = (
            f"free-surface profile above y = {self.level:g} m at {n} positions x = {spec.x[0]:g} .. "
            f"{self.xs[-1]:g} m every {step:g} m (the column names), NaN where dry; surface = {self.method}"
        )

    def sample(self, t, state):
        vol = state.m / state.rho
        if self.method == "connected":
            eta = [
                connected_surface(state.x, state.y, vol, state.kind, x, self.h, self.kernel, b)
                if np.isfinite(b)
                else np.nan
                for x, b in zip(self.xs, self.beds)
            ]
        else:
            eta = surface_along(state.x, state.y, vol, state.kind, self.xs, self.h, self.kernel)
        return (t,) + tuple(np.asarray(eta, float) - self.level)


GAUGES = {
    "surge_front": SurgeFront,
    "elevation": Elevation,
    "profile": Profile,
    "probe": Probe,
    "crest": Crest,
    "runup": Runup,
    "wall_pressure": WallPressure,
    "force": Force,
}


def still_level(deck):
    """The still-water level of the deck's first still_water region as filled (whole lattice rows), if any."""
    from wcsph.scene.build import still_water_level

    return still_water_level(deck)


class GaugeFile:
    """One gauge and its CSV; ``due(t)`` says whether a sample is owed at time t.

    On resume the file keeps its rows up to the checkpoint time (later ones,
    written before a crash, would be duplicated) and is appended to.
    """

    def __init__(self, gauge, path, resume_t=None, next_t=0.0):
        self.gauge = gauge
        self.path = path
        self.next_t = next_t
        self.f = open_rows(
            path,
            f"wcsph gauge '{gauge.name}': {gauge.describe}",
            gauge.columns,
            gauge.units,
            resume_t,
            fill=getattr(gauge, "fill", None),
        )

    def due(self, t):
        return self.gauge.every is None or t >= self.next_t - 1e-12

    def write(self, t, state):
        row = self.gauge.sample(t, state)
        self.f.write(",".join(f"{v:.9g}" for v in row) + "\n")  # NaN prints as nan
        self.f.flush()
        while self.gauge.every is not None and self.next_t <= t + 1e-12:
            self.next_t += self.gauge.every

    def close(self):
        self.f.close()


def make_gauges(deck, derived, out_dir, resume_t=None, next_t=None, initial=None, walls=None):
    """One GaugeFile per deck gauge; ``initial``: the scene's state at t = 0 (what mass elevation gauges measure
    from, on a resume too); ``walls``: the static wall lines (a surge front stops at them)."""
    next_t = next_t or {}
    level = still_level(deck)
    out = []
    for spec in deck.gauges:
        kw = {}
        if spec.kind in ("elevation", "profile", "force"):
            kw["initial"] = initial
        if spec.kind == "surge_front":
            kw["walls"] = walls
        gauge = GAUGES[spec.kind](spec, derived, deck, level, **kw)
        out.append(GaugeFile(gauge, out_dir / f"{spec.name}.csv", resume_t, next_t.get(spec.name, 0.0)))
    return out
