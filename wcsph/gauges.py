"""Gauges: quantities sampled while the run goes, each written to its own CSV.

Every file starts with ``#`` lines (what the gauge measures, units), then a
header row; each sample is one line, flushed at once, so a crash loses at most
the line being written and the file only ever grows.  Gauge kinds live in
:data:`GAUGES`, a registry keyed by the deck's ``gauges[].kind``.
"""
import numpy as np

from wcsph.io import atomic

from wcsph._jit import njit


@njit
def _max_fluid_x(x, kind):
    best = -np.inf
    for i in range(x.shape[0]):
        if kind[i] == 0 and x[i] > best:
            best = x[i]
    return best


class SurgeFront:
    """Leading edge of the fluid: max x over fluid particles + dx/2 (a particle spans dx)."""

    columns = ("t", "x_front")
    units = ("s", "m")

    def __init__(self, spec, derived):
        self.name = spec.name
        self.every = spec.every
        self.half_dx = 0.5 * derived.dx
        self.describe = "surge front: max x of fluid particles + dx/2 (x from the deck origin)"

    def sample(self, t, state):
        return (t, _max_fluid_x(state.x, state.kind) + self.half_dx)


GAUGES = {"surge_front": SurgeFront}


class GaugeFile:
    """One gauge and its CSV; ``due(t)`` says whether a sample is owed at time t.

    On resume the file keeps its rows up to the checkpoint time (later ones,
    written before a crash, would be duplicated) and is appended to.
    """

    def __init__(self, gauge, path, resume_t=None, next_t=0.0):
        self.gauge = gauge
        self.path = path
        self.next_t = next_t
        if resume_t is not None and path.exists():
            keep = []
            for line in path.read_text(encoding="utf-8").splitlines(keepends=True):
                if not line.endswith("\n"):
                    continue  # a partial last line, cut by a crash
                try:
                    t = float(line.split(",", 1)[0])
                except ValueError:
                    keep.append(line)  # '#' lines and the header row
                    continue
                if t <= resume_t * (1.0 + 1e-8) + 1e-12:  # rows carry 9 significant digits
                    keep.append(line)
            atomic.write_text(path, "".join(keep))
            self.f = open(path, "a", encoding="utf-8")
            return
        self.f = open(path, "w", encoding="utf-8")
        self.f.write(f"# wcsph gauge '{gauge.name}': {gauge.describe}\n")
        self.f.write("# units: " + ", ".join(f"{c} [{u}]" for c, u in zip(gauge.columns, gauge.units)) + "\n")
        self.f.write(",".join(gauge.columns) + "\n")
        self.f.flush()

    def due(self, t):
        return t >= self.next_t - 1e-12

    def write(self, t, state):
        row = self.gauge.sample(t, state)
        self.f.write(",".join(f"{v:.9g}" for v in row) + "\n")
        self.f.flush()
        while self.next_t <= t + 1e-12:
            self.next_t += self.gauge.every

    def close(self):
        self.f.close()


def make_gauges(deck, derived, out_dir, resume_t=None, next_t=None):
    next_t = next_t or {}
    return [GaugeFile(GAUGES[spec.kind](spec, derived), out_dir / f"{spec.name}.csv", resume_t,
                      next_t.get(spec.name, 0.0)) for spec in deck.gauges]
