"""How much do your settings damp a wave? A linear progressive wave in a periodic flume, from Python.

    python examples/progressive_wave.py [--depth 4] [--wavelength 25.6] [--amplitude 0.25] [--dx 0.2]
                                        [--periods 5] [--standing] [--set key=value ...] [--json out.json]

This uses wcsph as a library rather than through a deck file: a deck is built as a dict and validated
(``wcsph.deck.load.validate``), the scene is built from it (``wcsph.scene.build.build``), its still water is
reshaped into an Airy wave (columns stretched to eta = a cos kx, the linear velocity and pressure fields),
and the solver is stepped directly (``wcsph.engine.solver.Solver``), measuring as it goes. Nothing is written.

The flume is one wavelength long and periodic in x, with the wave decks' bed (two staggered layers, as
the paper's) and their physics (laminar + SPS, no XSPH, MLS filter every 60 steps, CFL 0.2). The wave's
complex amplitude is read from the fluid's mass, exactly:

    A(t) = (2 / L) sum_i (m_i / rho0) exp(-i k x_i)

whose modulus is the wave's amplitude and whose phase moves at the phase speed. Printed: the phase speed
against linear theory, sqrt(g/k tanh kd), and the amplitude period by period. Linear theory with
viscosity nu damps the amplitude by exp(-2 nu k^2 t), nothing at nu = 1e-6 m^2/s: whatever decay you
see is the method's. ``--standing`` starts the same surface and pressure at rest instead: a standing
wave eta = a cos kx cos wt (two progressive waves, one each way), whose period is read from the zero
crossings of Re A and whose amplitude from its extremes, half a period apart. ``--set`` takes deck
overrides as ``wcsph run`` does, e.g. ``--set physics.density_filter.every=30`` or
``--set physics.viscosity.kind=none``.
"""

import argparse
import json
import math
import sys
import time

import numpy as np

from wcsph.deck.load import validate
from wcsph.engine.physics.eos import density_from_pressure
from wcsph.engine.solver import Solver
from wcsph.engine.state import FIELD_NAMES, State
from wcsph.errors import DeckError
from wcsph.scene.build import build


def deck(depth, wavelength, dx, t_end):
    return {
        "name": "progressive_wave",
        "particles": {"dx": dx, "h_over_dx": 1.3},
        "fluid": [{"kind": "still_water", "x": [0.0, wavelength], "level": depth}],
        "boundaries": {
            "layers": 2,
            "layout": "staggered",
            "walls": [{"kind": "polyline", "points": [[0.0, 0.0], [wavelength, 0.0]]}],
        },
        "domain": {"x": [0.0, wavelength], "y": [-depth / 4, 2.0 * depth], "periodic_x": True},
        "physics": {
            "viscosity": {"kind": "laminar_sps", "nu0": 1e-6},
            "xsph": {"epsilon": 0.0},
            "density_filter": {"kind": "mls", "every": 60},
        },
        "time": {"t_end": t_end, "cfl": 0.2},
        "output": {"every": t_end, "enabled": False},
    }


def airy(scene, depth, wavelength, amplitude, standing=False):
    """Reshape the scene's still water into the linear wave eta = a cos(kx), u and v and p of Airy theory
    (``standing``: at rest, the crest of a standing wave)."""
    s, d = scene.state, scene.derived
    k = 2.0 * math.pi / wavelength
    omega = math.sqrt(d.g * k * math.tanh(k * depth))
    f = {name: getattr(s, name).copy() for name in FIELD_NAMES}
    fluid = f["kind"] == 0
    stretch = np.where(fluid, 1.0 + amplitude * np.cos(k * f["x"]) / depth, 1.0)  # each column to d + eta
    f["y"] = f["y"] * stretch
    f["y_ref"] = f["y"].copy()
    z = np.minimum(f["y"], depth)
    p = d.rho0 * d.g * ((depth - f["y"]) + amplitude * np.cos(k * f["x"]) * np.cosh(k * z) / np.cosh(k * depth))
    rho = np.where(fluid, density_from_pressure(np.maximum(p, 0.0), d.rho0, d.B, d.gamma), f["rho"])
    f["m"] = np.where(fluid, rho * d.dx**2 * stretch, f["m"])
    f["rho"] = rho
    f["u"] = np.where(fluid, amplitude * omega * np.cosh(k * z) / np.sinh(k * depth) * np.cos(k * f["x"]), 0.0)
    f["v"] = np.where(fluid, amplitude * omega * np.sinh(k * z) / np.sinh(k * depth) * np.sin(k * f["x"]), 0.0)
    if standing:
        f["u"][:] = 0.0
        f["v"][:] = 0.0
    scene.state = State(**f)
    return k, omega


def amplitude_of(state, k, length, rho0):
    """Complex amplitude of the wavenumber-k mode of the fluid's mass (see the module docstring)."""
    fl = state.kind == 0
    return 2.0 / length * np.sum(state.m[fl] / rho0 * np.exp(-1j * k * state.x[fl]))


def standing_measures(t, re):
    """Period from the zero crossings of Re A (linearly interpolated) and the amplitude at each extreme."""
    s = np.sign(re)
    i = np.nonzero(s[1:] * s[:-1] < 0)[0]
    tz = t[i] - re[i] * (t[i + 1] - t[i]) / (re[i + 1] - re[i])
    extremes = [float(np.abs(re[(t > a) & (t < b)]).max()) for a, b in zip(np.r_[0.0, tz[:-1]], tz)]
    return 2.0 * float(np.mean(np.diff(tz))) if tz.size > 1 else math.nan, extremes


def run(depth=4.0, wavelength=25.6, amplitude=0.25, dx=0.2, periods=5.0, sets=(), sample=None, standing=False):
    """Run the wave; return a dict of what was measured (phase speed or period, amplitude per period, ...)."""
    g = 9.81
    k0 = 2.0 * math.pi / wavelength
    period = 2.0 * math.pi / math.sqrt(g * k0 * math.tanh(k0 * depth))
    data = deck(depth, wavelength, dx, periods * period)
    scene = build(validate(data, list(sets)))
    k, omega = airy(scene, depth, wavelength, amplitude, standing)
    solver = Solver(scene)
    sample = sample or period / 40.0
    times, amps = [], []
    start = time.perf_counter()
    while True:
        if not times or solver.t >= times[-1] + sample:
            times.append(solver.t)
            amps.append(amplitude_of(solver.state, k, wavelength, scene.derived.rho0))
        if solver.t >= periods * period:
            break
        solver.step()
    wall = time.perf_counter() - start
    t, a = np.array(times), np.array(amps)
    common = dict(
        depth=depth,
        wavelength=wavelength,
        amplitude=amplitude,
        dx=dx,
        kd=k * depth,
        period=period,
        n_particles=int(solver.state.n),
        steps=int(solver.step_no),
        wall_s=wall,
        amplitude_start=float(abs(a[0])),
    )
    if standing:
        measured, extremes = standing_measures(t, a.real)
        per = extremes[0::2]  # the crests at t = 0, T, 2T, ...: one per period
        res = dict(
            common, standing=True, period_measured=measured, period_error=measured / period - 1.0, extremes=extremes
        )
    else:
        phase = np.unwrap(np.angle(a))
        c = -np.polyfit(t, phase, 1)[0] / k  # exp(-i k (x - c t)): the phase falls at k c
        # |A| per period: the mean over each period (a reflected part would beat at twice the frequency)
        per = [float(np.abs(a[(t >= i * period) & (t < (i + 1) * period)]).mean()) for i in range(int(periods))]
        res = dict(common, celerity=float(c), celerity_linear=omega / k, celerity_error=float(c * k / omega - 1.0))
    return dict(
        res, amplitude_per_period=per, decay_per_period=[1.0 - per[i + 1] / per[i] for i in range(len(per) - 1)]
    )


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depth", type=float, default=4.0, help="still-water depth d [m]")
    ap.add_argument("--wavelength", type=float, default=25.6, help="wavelength = flume length [m]")
    ap.add_argument("--amplitude", type=float, default=0.25, help="amplitude a [m]")
    ap.add_argument("--dx", type=float, default=0.2, help="particle spacing [m]")
    ap.add_argument("--periods", type=float, default=5.0, help="how long to run, in wave periods")
    ap.add_argument("--standing", action="store_true", help="a standing wave, started at rest")
    ap.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="a deck override, as for wcsph run (repeatable)",
    )
    ap.add_argument("--json", default=None, help="also write the results to this JSON file")
    args = ap.parse_args(argv)
    try:
        res = run(args.depth, args.wavelength, args.amplitude, args.dx, args.periods, args.sets, standing=args.standing)
    except DeckError as e:
        sys.exit(f"error: {e}")
    print(
        f"kd = {res['kd']:.3f}, T = {res['period']:.3f} s, {res['n_particles']} particles, {res['steps']} steps "
        f"in {res['wall_s']:.1f} s"
    )
    if args.standing:
        print(
            f"period {res['period_measured']:.4f} s, linear theory {res['period']:.4f} s "
            f"({100 * res['period_error']:+.2f} %)"
        )
        print("amplitude at each extreme [m]: " + " ".join(f"{v:.4f}" for v in res["extremes"]))
    else:
        print(
            f"phase speed {res['celerity']:.4f} m/s, linear theory {res['celerity_linear']:.4f} m/s "
            f"({100 * res['celerity_error']:+.2f} %)"
        )
        print(
            "amplitude, mean over each period [m]: "
            + " ".join(f"{v:.4f}" for v in res["amplitude_per_period"])
            + f"  (start {res['amplitude_start']:.4f})"
        )
    print("lost per period: " + " ".join(f"{100 * v:.1f} %" for v in res["decay_per_period"]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=2)


if __name__ == "__main__":
    main()
