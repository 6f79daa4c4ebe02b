"""Fluid particles taken out of a run: with ``checks.out_of_domain = "remove"``, those that leave the
domain; with ``checks.out_of_band = "remove"``, those whose density leaves ``checks.rho_band``.

Fluid thrown over a wall, poured off the end of a bed, or sunk through a wall
would otherwise stop the run at the domain check (:mod:`wcsph.driver.checks`), and a
lone splash particle bouncing off a corner at the density check.  With
"remove" the driver takes such particles out of the state instead, as
DualSPHysics excludes its "out" particles (position, and density outside
RhopOut): each one becomes a row of ``removed.csv`` (time, step, id, its last
position, velocity and density, whether that position lies through a wall, and
whether its density left the band), and ``run.json`` counts them.
Those that went through a wall count against ``checks.leak_stop`` as the
particles still through walls do (:class:`wcsph.driver.health.Health`), so a wall
that leaks still stops the run.  Wall and paddle particles outside the domain
always stop it.
"""

import numpy as np

from wcsph.engine.kinds import FLUID
from wcsph.io.rows import REMOVED, open_rows

NAME = REMOVED  # the file this module writes

COLUMNS = ("t", "step", "id", "x", "y", "u", "v", "rho", "through_wall", "out_of_band")
UNITS = (
    "s",
    "-",
    "-",
    "m",
    "m",
    "m/s",
    "m/s",
    "kg/m^3",
    "1 if through a wall, else 0",
    "1 if its density left checks.rho_band, else 0 (it left the domain)",
)


def outside(state, domain):
    """Mask of the fluid particles outside ``domain`` = (xmin, xmax, ymin, ymax); a non-finite position is not
    outside (the domain check stops the run on it)."""
    xmin, xmax, ymin, ymax = domain
    s = state
    return (s.kind == FLUID) & ((s.x < xmin) | (s.x > xmax) | (s.y < ymin) | (s.y > ymax))


def out_of_band(state, rho_lo, rho_hi):
    """Mask of the fluid particles whose (finite) density lies outside [rho_lo, rho_hi]."""
    s = state
    return (s.kind == FLUID) & ((s.rho < rho_lo) | (s.rho > rho_hi))


class Outflow:
    """``removed.csv`` and the counts of the particles removed so far (restored from a checkpoint on resume)."""

    def __init__(self, path, resume_t=None, counts=None):
        self.f = open_rows(
            path,
            "wcsph: fluid particles removed on leaving the domain (checks.out_of_domain = "
            '"remove") or the density band (checks.out_of_band = "remove")',
            COLUMNS,
            UNITS,
            resume_t,
            fill=("0",),
        )  # a file from before out_of_band: its rows left the domain
        counts = counts or {}
        self.removed = int(counts.get("removed", 0))
        self.through = int(counts.get("through_walls", 0))
        self.mass = float(counts.get("mass", 0.0))
        self.density = int(counts.get("out_of_band", 0))

    def take(self, solver, through, gone=None, why="domain"):
        """Remove the fluid in mask ``gone`` (default: outside the domain) from ``solver``; ``through(x, y)``:
        whether a point lies through a wall; ``why``: "domain" or "density".  Returns how many went."""
        s = solver.state
        if gone is None:
            gone = outside(s, solver.d.domain)
        idx = np.flatnonzero(gone)
        for i in idx:
            wall = bool(through(s.x[i], s.y[i]))
            self.through += wall
            self.f.write(
                f"{solver.t:.9g},{solver.step_no},{s.id[i]},{s.x[i]:.9g},{s.y[i]:.9g},{s.u[i]:.9g},"
                f"{s.v[i]:.9g},{s.rho[i]:.9g},{int(wall)},{int(why == 'density')}\n"
            )
        self.f.flush()
        self.removed += idx.size
        self.density += idx.size if why == "density" else 0
        self.mass += float(s.m[idx].sum())
        solver.remove(gone)
        return idx.size

    def counts(self):
        return {"removed": self.removed, "through_walls": self.through, "mass": self.mass, "out_of_band": self.density}

    def close(self):
        self.f.close()
