"""PySPH 1.0b2's WCSPH on wcsph's dam break (Martin & Moyce, a = 5.7 cm): the Pareto chart's competitor.

Run by PySPH's own Python (``make pareto`` installs it into ``.pysph-venv``); it
does not import wcsph.  The case is the one of ``decks/dam_break_martin_moyce.toml``:
a column a wide and 2a high in a tank 4a long, c0 = 10 sqrt(2 g a),
gamma = 7, h = 1.3 dx, the cubic spline, Monaghan viscosity alpha = 0.3, XSPH
0.5, the predictor-corrector integrator with PySPH's adaptive time step,
PySPH's dynamic boundary particles (3 lattice layers outside the walls, their
density from continuity).  The surge front (max x of the fluid + dx/2, as
wcsph's gauge) goes to ``surge_front.csv`` every 1 ms of physical time; the
solve time without PySPH's code generation and compilation to ``pysph.json``.

    python pysph_dambreak.py --dx 0.00285 --out DIR
"""

import argparse
import json
import sys
import time

import numpy as np

A = 0.057
G = 9.81
RHO0 = 1000.0
GAMMA = 7.0
ALPHA = 0.3
T_END = 0.19
LAYERS = 3


def build(dx):
    from pysph.base.utils import get_particle_array

    n = int(round(A / dx))
    g = (np.arange(n) + 0.5) * dx
    xf, yf = np.meshgrid(g, (np.arange(2 * n) + 0.5) * dx)
    xf, yf = xf.ravel(), yf.ravel()
    length, height = 4 * A, 3 * A
    xs, ys = [], []
    for k in range(LAYERS):
        off = (k + 0.5) * dx
        along = np.arange(-off, length + off + 1e-12, dx)
        up = np.arange(-off + dx, height + 1e-12, dx)
        xs += [along, np.full(up.size, -off), np.full(up.size, length + off)]
        ys += [np.full(along.size, -off), up, up]
    xb, yb = np.concatenate(xs), np.concatenate(ys)
    h = 1.3 * dx
    c0 = 10.0 * np.sqrt(2 * G * A)
    B = c0**2 * RHO0 / GAMMA
    p = RHO0 * G * (2 * A - yf)  # hydrostatic start, as wcsph's deck
    rho = RHO0 * (1 + p / B) ** (1 / GAMMA)
    fluid = get_particle_array(name="fluid", x=xf, y=yf, h=h, m=RHO0 * dx * dx, rho=rho)
    boundary = get_particle_array(name="boundary", x=xb, y=yb, h=h, m=RHO0 * dx * dx, rho=RHO0)
    return fluid, boundary, h, c0


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)

    from pysph.base.kernels import CubicSpline
    from pysph.solver.application import Application
    from pysph.sph.integrator import PECIntegrator
    from pysph.sph.scheme import WCSPHScheme

    fluid, boundary, h, c0 = build(args.dx)
    front = []
    state = {"t_first": None, "steps": 0}

    class DamBreak(Application):
        def create_scheme(self):
            return WCSPHScheme(
                ["fluid"],
                ["boundary"],
                dim=2,
                rho0=RHO0,
                c0=c0,
                h0=h,
                hdx=1.3,
                gy=-G,
                alpha=ALPHA,
                beta=0.0,
                gamma=GAMMA,
                hg_correction=True,
                update_h=False,
            )

        def configure_scheme(self):
            self.scheme.configure_solver(
                kernel=CubicSpline(dim=2),
                integrator_cls=PECIntegrator,
                tf=T_END,
                dt=0.125 * h / c0,
                adaptive_timestep=True,
                pfreq=10**9,
            )

        def create_particles(self):
            self.scheme.setup_properties([fluid, boundary])
            return [fluid, boundary]

        def post_step(self, solver):
            if state["t_first"] is None:
                state["t_first"] = time.perf_counter()
            state["steps"] += 1
            if not front or solver.t >= front[-1][0] + 1e-3 - 1e-12:
                front.append((solver.t, float(fluid.x.max()) + 0.5 * args.dx))

    t0 = time.perf_counter()
    app = DamBreak(fname="dam_break", output_dir=args.out)
    app.setup(["--disable-output", "-q"])
    t1 = time.perf_counter()
    app.solve()
    t2 = time.perf_counter()
    with open(f"{args.out}/surge_front.csv", "w") as f:
        f.write("# PySPH 1.0b2 WCSPH dam break, surge front = max x of fluid + dx/2\nt,x_front\n")
        for t, x in front:
            f.write(f"{t:.6g},{x:.6g}\n")
    steps_wall = t2 - (state["t_first"] or t1)
    info = dict(
        code="pysph",
        version=_version(),
        dx=args.dx,
        n_particles=int(fluid.get_number_of_particles() + boundary.get_number_of_particles()),
        n_fluid=int(fluid.get_number_of_particles()),
        steps=state["steps"],
        setup_s=round(t1 - t0, 3),
        solve_s=round(t2 - t1, 3),
        step_wall_s=round(steps_wall, 3),
        particle_steps_per_s=round(
            (fluid.get_number_of_particles() + boundary.get_number_of_particles())
            * max(state["steps"] - 1, 1)
            / max(steps_wall, 1e-9),
            1,
        ),
        finite=bool(np.all(np.isfinite(fluid.x))),
    )
    with open(f"{args.out}/pysph.json", "w") as f:
        json.dump(info, f, indent=1)
    return 0


def _version():
    import pysph

    return getattr(pysph, "__version__", "?")


if __name__ == "__main__":
    sys.exit(main())
