"""Fluid particles that leave the domain, when ``checks.out_of_domain = "remove"``.

Fluid thrown over a wall, poured off the end of a bed, or sunk through a wall
would otherwise stop the run at the domain check (:mod:`wcsph.checks`).  With
"remove" the driver takes such particles out of the state instead, as
DualSPHysics excludes its "out" particles: each one becomes a row of
``removed.csv`` (time, step, id, its last position, velocity and density, and
whether that position lies through a wall), and ``run.json`` counts them.
Those that went through a wall count against ``checks.leak_stop`` as the
particles still through walls do (:class:`wcsph.health.Health`), so a wall
that leaks still stops the run.  Wall and paddle particles outside the domain
always stop it.
"""
import numpy as np

from wcsph.io.rows import open_rows

NAME = "removed.csv"
COLUMNS = ("t", "step", "id", "x", "y", "u", "v", "rho", "through_wall")
UNITS = ("s", "-", "-", "m", "m", "m/s", "m/s", "kg/m^3", "1 if through a wall, else 0")


def outside(state, domain):
    """Mask of the fluid particles outside ``domain`` = (xmin, xmax, ymin, ymax); a non-finite position is not
    outside (the domain check stops the run on it)."""
    xmin, xmax, ymin, ymax = domain
    s = state
    return (s.kind == 0) & ((s.x < xmin) | (s.x > xmax) | (s.y < ymin) | (s.y > ymax))


class Outflow:
    """``removed.csv`` and the counts of the particles removed so far (restored from a checkpoint on resume)."""

    def __init__(self, path, resume_t=None, counts=None):
        self.f = open_rows(path, 'wcsph: fluid particles removed on leaving the domain (checks.out_of_domain = '
                           '"remove")', COLUMNS, UNITS, resume_t)
        counts = counts or {}
        self.removed = int(counts.get("removed", 0))
        self.through = int(counts.get("through_walls", 0))
        self.mass = float(counts.get("mass", 0.0))

    def take(self, solver, through):
        """Remove the fluid outside the domain from ``solver``; ``through(x, y)``: whether a point lies through a
        wall.  Returns how many went."""
        s = solver.state
        gone = outside(s, solver.d.domain)
        idx = np.flatnonzero(gone)
        for i in idx:
            wall = bool(through(s.x[i], s.y[i]))
            self.through += wall
            self.f.write(f"{solver.t:.9g},{solver.step_no},{s.id[i]},{s.x[i]:.9g},{s.y[i]:.9g},{s.u[i]:.9g},"
                         f"{s.v[i]:.9g},{s.rho[i]:.9g},{int(wall)}\n")
        self.f.flush()
        self.removed += idx.size
        self.mass += float(s.m[idx].sum())
        solver.remove(gone)
        return idx.size

    def counts(self):
        return {"removed": self.removed, "through_walls": self.through, "mass": self.mass}

    def close(self):
        self.f.close()
