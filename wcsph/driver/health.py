"""How healthy a run is, measured by the solver itself: stable, noisy, leaking or blown up.

Sampled on the frame schedule (every ``output.every`` seconds, with or without
frames written), two measures beside the per-step checks of :mod:`wcsph.driver.checks`:

pressure noise
    the median over fluid particles of ``|p_a - <p>_a|``, the particle's
    pressure minus the kernel (Shepard) average of its fluid neighbours'
    pressures, divided by the pressure scale ``rho0 v_max^2`` (``rho0 g H``,
    the hydrostatic pressure at the bed of the deck's reference depth).  A
    smooth field has a small value whatever its gradient; the particle-scale
    checkerboard of an unfiltered, inviscid WCSPH run has a large one.  The
    median, unlike an RMS, is not moved by the few particles of an impact or a
    splash.  On the a/12 dam break the default deck's samples have medians of
    0.01-0.09 (mean 0.035), the same deck without viscosity, filter or XSPH
    0.09-0.88 (mean 0.45).
particles through a wall
    fluid particles farther than half the wall's thickness on the wall side of
    a wall polyline (:func:`wcsph.scene.geometry.through_walls`), and those removed
    on leaving the domain after going through one (:mod:`wcsph.driver.outflow`).

The class of a run (``run.json["health"]["class"]``), worst first:
  leaking   fluid particles went through a wall, whether or not the run then
            stopped (more than ``checks.leak_stop`` of them stop it; a leaked
            particle usually goes on to leave the domain or its density band)
  blown_up  stopped by a check without a leak before (non-finite value,
            density band, domain, too much pressure noise, step count): exit 3
  noisy     the mean pressure noise of the samples exceeded ``checks.noisy``
  stable    none of these
"""

import math

import numpy as np

from wcsph.engine._jit import njit, prange
from wcsph.engine.kernels import kernel_w
from wcsph.engine.kinds import FLUID
from wcsph.engine.neighbors import min_image
from wcsph.scene import geometry
from wcsph.scene.build import wall_lines

CLASSES = ("stable", "noisy", "leaking", "blown_up")
LEAK = "particles through a wall"


@njit(parallel=True)
def noise_terms(x, y, p, m, rho, kind, nbr, nn, h, kernel, period, out):
    """out[a] = p_a - sum_b V_b p_b W_ab / sum_b V_b W_ab over fluid b (a included); 0 for non-fluid a."""
    w0 = kernel_w(kernel, 0.0, h)
    support2 = 4.0 * h * h
    for a in prange(x.shape[0]):
        if kind[a] != FLUID:
            out[a] = 0.0
            continue
        va = m[a] / rho[a] * w0
        num = va * p[a]
        den = va
        for k in range(nn[a]):
            b = nbr[a, k]
            if kind[b] != FLUID:
                continue
            dx = min_image(x[a] - x[b], period)
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            vb = m[b] / rho[b] * kernel_w(kernel, math.sqrt(r2) / h, h)
            num += vb * p[b]
            den += vb
        out[a] = p[a] - num / den


def pressure_noise(state, search, h, kernel, period, p_scale):
    """The dimensionless pressure noise of the present state (see the module text)."""
    s = state
    noise_terms(s.x, s.y, s.p, s.m, s.rho, s.kind, search.nbr, search.nn, h, kernel, period, s.tmp)
    fluid = s.kind == FLUID
    return float(np.median(np.abs(s.tmp[fluid])) / p_scale) if fluid.any() else 0.0


class Health:
    """Samples noise and leaks during a run and classifies it at the end."""

    def __init__(self, scene):
        deck, d = scene.deck, scene.derived
        self.noisy = deck.checks.noisy
        self.noise_stop = deck.checks.noise_stop
        self.leak_stop = deck.checks.leak_stop
        self.walls = wall_lines(deck)
        b = deck.boundaries
        self.depth = 0.5 * b.layers * (d.dx if b.layout == "lattice" else 0.5 * d.dx)
        self.p_scale = d.rho0 * d.v_max**2
        self.n_fluid = d.n_fluid
        self.noise = []
        self.leaked = []
        self.outflow = (
            None  # the removed particles (wcsph.driver.outflow), with checks.out_of_domain or out_of_band "remove"
        )

    def sample(self, solver):
        """Measure the present state; returns (particle id, quantity, value, detail) of a stop, or None."""
        s = solver.state
        noise = pressure_noise(s, solver.search, solver.h, solver.kernel, solver.period, self.p_scale)
        fluid = s.kind == FLUID
        through = geometry.through_walls(s.x[fluid], s.y[fluid], self.walls, self.depth)
        n_through = int(np.count_nonzero(through))
        gone = self.outflow.through if self.outflow is not None else 0  # removed after going through a wall
        self.noise.append(noise)
        self.leaked.append(n_through + gone)
        if n_through + gone > self.leak_stop * self.n_fluid:  # the first such particle still here is named
            first = int(s.id[np.flatnonzero(fluid)[np.argmax(through)]]) if n_through else -1
            return (
                first,
                LEAK,
                n_through + gone,
                (
                    f"{n_through + gone} of {self.n_fluid} fluid particles"
                    + (f" ({gone} of them removed)" if gone else "")
                    + f", over checks.leak_stop = {self.leak_stop:g} of them"
                ),
            )
        if not math.isfinite(noise) or noise > self.noise_stop:
            worst = int(s.id[np.argmax(np.where(fluid, np.abs(s.tmp), -1.0))])  # s.tmp: p - <p> from the measure
            return (
                worst,
                "pressure noise",
                noise,
                (
                    f"median |p - <p>| over fluid particles / (rho0 v_max^2), over checks.noise_stop = "
                    f"{self.noise_stop:g}; "
                    f"the particle named deviates most"
                ),
            )
        return None

    def through(self, x, y):
        """Whether the point (x, y) lies through a wall, by the test ``sample`` counts leaks with."""
        return bool(geometry.through_walls(np.array([x], float), np.array([y], float), self.walls, self.depth)[0])

    def summary(self, stopped_by=None):
        """The run's class and measures; ``stopped_by`` is the quantity of the check that stopped it."""
        noise = np.asarray(self.noise, float)
        mean = float(np.mean(noise)) if noise.size else 0.0
        leaked_max = max(self.leaked, default=0)
        if stopped_by == LEAK or leaked_max > 0:  # what went through a wall is what then blows up
            cls = "leaking"
        elif stopped_by is not None:
            cls = "blown_up"
        elif mean > self.noisy:
            cls = "noisy"
        else:
            cls = "stable"
        return {
            "class": cls,
            "pressure_noise_mean": round(mean, 6),
            "pressure_noise_max": round(float(noise.max()), 6) if noise.size else 0.0,
            "noisy_threshold": self.noisy,
            "leaked_max": leaked_max,
            "leaked_final": self.leaked[-1] if self.leaked else 0,
            "samples": int(noise.size),
            **(
                {
                    "removed": self.outflow.removed,
                    "removed_through_walls": self.outflow.through,
                    "removed_mass": self.outflow.mass,
                    "removed_out_of_band": self.outflow.density,
                }
                if self.outflow is not None
                else {}
            ),
        }
