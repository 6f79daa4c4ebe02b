"""Does a solitary wave keep its height? Crest, celerity, volume and trailing shelf every 5 h0 over a flat bed.

    python -m wcsph.tools.validation.travel [--deck decks/solitary_flat.toml] [--height 0.2] [--dx 0.02]
        [--start paddle|initial] [--variant NAME] [--set KEY=VALUE ...] [--length L] [--tag NAME]
        [--out docs/validation/travel]
    python -m wcsph.tools.validation.travel --chart [--out DIR]      # every JSON in DIR: chart, docs/waves.md tables

Over a flat bed the Rayleigh / Serre solitary wave, eta = H0 sech^2(k (x - c t)), k = sqrt(3 H0 / (4 h0^2
(h0 + H0))), c = sqrt(g (h0 + H0)), is a steady solution of the equations SPH approximates, so whatever it
loses is numerical. Two starts tell generation from propagation:

- ``paddle``: the deck as it is, a Goring piston making the wave from still water;
- ``initial``: no paddle (a wall at x = 0); the still water's columns filled to h0 + eta at t = 0 (as many
  particles as the depth holds whole dx, evenly spread: ``impose``), with the
  SGN velocity (u = c eta / (h0 + eta) uniform over the depth, w = -z u_x) and pressure (hydrostatic plus
  rho A (zeta^2 - z^2) / 2, A = u_x^2 + (c - u) u_xx the vertical acceleration over z), the crest at 4/k.

What is measured comes from the fluid's volume, not from where its surface particles are: the water depth along
the flume is sum_i (m_i / rho_i) W(x - x_i) with a 1D cubic spline W of smoothing length 0.1 h0 (at least 2 dx),
sampled every ``--sample`` s. At each sample the crest is its highest point (a parabola through three grid
points), the volume under the wave its integral within 4/k of the crest, and the shelf its mean from 14/k to 6/k
behind the crest (where the wave's own sech^2 is below 1e-4 H0). Every 5 h0 of the crest's path (to 10 h0 short of
the far wall): its height over
the theory's (the theoretical profile smoothed by the same W), its celerity over sqrt(g (h0 + H0)) (a line
through the positions of the crest's centroid, that of its part above half its height, within 2.5 h0 of the
station; NaN where they do not reach 2 h0 on both sides), the volume over 2 H0 / k and the shelf over h0. The
track also holds the RMS fluid velocity ahead of the wave (beyond 6/k, clear of the far wall) over c: the still
water's own motion. Nothing is written but the JSON and, with --chart, the PNG.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from wcsph.deck.load import read_toml, validate
from wcsph.engine.kinds import FLUID
from wcsph.engine.solver import Solver
from wcsph.errors import DeckError, InstabilityError
from wcsph.scene.build import build, still_water_level
from wcsph.tools.validation.common import physics_of
from wcsph.tools.validation.travel_start import impose, rayleigh_k

DECK = Path(__file__).resolve().parents[3] / "decks" / "solitary_flat.toml"
OUT = Path(__file__).resolve().parents[3] / "docs" / "validation" / "travel"


def flume_deck(path, height, start, sets=(), length=None):
    """The deck's data, the wave height set to ``height`` h0; ``length``: the flume (the water, the bed and the
    far wall) ended ``length`` h0 from the paddle instead; ``initial``: the paddle replaced by a wall at x0, and
    v_max fixed at sqrt(g (h0 + H0)) so that c0 is the paddle run's.  (``sets`` are applied last: a set that
    replaces the walls replaces the wall put at x0 too.)"""
    data = read_toml(path)
    w = data["wavemaker"]
    h0 = float(w["depth"])
    if length is not None:
        far = max(float(f["x"][1]) for f in data["fluid"])
        new = float(w["x0"]) + length * h0
        for f in data["fluid"]:
            f["x"][1] = new if float(f["x"][1]) == far else f["x"][1]
        for wall in data["boundaries"]["walls"]:
            wall["points"] = [[new if float(p[0]) == far else p[0], p[1]] for p in wall["points"]]
    if height is not None:
        w["height"] = height * h0
    if start == "initial":
        data.pop("wavemaker")
        x0, top = float(w["x0"]), float(w["y"][1])
        walls = data["boundaries"]["walls"]
        bed = walls[0]["points"]
        walls[0]["points"] = [[x0, top], [x0, bed[0][1]]] + [p for p in bed[1:]]
        g = math.hypot(*data.get("physics", {}).get("gravity", [0.0, -9.81]))
        data.setdefault("physics", {}).setdefault("eos", {}).setdefault("v_max", math.sqrt(g * (h0 + w["height"])))
    data["gauges"] = []
    data.setdefault("output", {})["enabled"] = False
    return validate(data, list(sets)), h0, float(w["height"]), float(w["x0"])


def _w1(q):
    """1D cubic spline of unit integral for q = |x| / hs (support 2 hs), times hs."""
    return (2.0 / 3.0) * np.where(
        q < 1.0, 1.0 - 1.5 * q * q + 0.75 * q**3, np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0)
    )


class Profile:
    """Depth sum_i V_i W(x - x_i) on a grid of spacing hs/4 from x0 to x1."""

    def __init__(self, x0, x1, hs):
        self.hs, self.dg = hs, hs / 4.0
        self.x = np.arange(x0, x1 + 0.5 * self.dg, self.dg)
        self.reach = int(math.ceil(2.0 * hs / self.dg)) + 1

    def of(self, x, vol):
        n = self.x.size
        base = np.floor((x - self.x[0]) / self.dg).astype(np.int64)
        out = np.zeros(n)
        for off in range(-self.reach, self.reach + 2):
            j = base + off
            ok = (j >= 0) & (j < n)
            q = np.abs(self.x[j[ok]] - x[ok]) / self.hs
            out += np.bincount(j[ok], vol[ok] * _w1(q) / self.hs, minlength=n)
        return out

    def smooth(self, f, fine=16):
        """A function of x smoothed by the same W (the theory as the measurement sees it)."""
        xs = np.arange(self.x[0] - 2 * self.hs, self.x[-1] + 2 * self.hs, self.dg / fine)
        return self.of(xs, f(xs) * self.dg / fine)


def _crest(x, e):
    i = int(np.argmax(e))
    if 0 < i < x.size - 1:
        a, b, c = e[i - 1], e[i], e[i + 1]
        den = a - 2.0 * b + c
        off = 0.5 * (a - c) / den if den < 0 else 0.0
        return x[i] + off * (x[1] - x[0]), b - 0.25 * (a - c) * off
    return x[i], e[i]


def physics_label(p):
    """``physics_of``'s record as a table cell."""
    return (
        f"{p['kernel']} h={p['h_over_dx']:g}dx, {'KGC' if p['gradient_correction'] == 'kgc' else 'plain'}, "
        f"XSPH {p['xsph']:g}, "
        f"{p['layers']} {p['layout']} layers"
    )


def run(
    deck_path=DECK,
    height=0.2,
    dx=None,
    start="paddle",
    sets=(),
    sample=0.02,
    stations=None,
    fill="rows",
    length=None,
):
    """One run (module docstring). ``stations``: x / h0 from the paddle; default every 5 h0 up to 10 h0 short of
    the far wall (a 75 h0 flume takes a wave started from theory 50 h0 on)."""
    sets = list(sets) + ([f"particles.dx={dx}"] if dx is not None else [])
    deck, h0, H, x_paddle = flume_deck(deck_path, height, start, sets, length)
    k = rayleigh_k(H, h0)
    scene = build(deck, Path(deck_path).parent)
    d = scene.derived
    c_th = math.sqrt(d.g * (h0 + H))  # the theory's celerity
    level = still_water_level(deck)
    bed = level - h0
    x_far = max(f.x[1] for f in deck.fluid)
    if stations is None:
        stations = tuple(np.arange(5.0, 5.0 * math.floor((x_far - x_paddle) / h0 / 5.0 - 2.0) + 1e-9, 5.0))
    x_c0 = x_paddle + 4.0 / k if start == "initial" else None
    lam = d.wavemaker.get("lam", 0.0)  # the Goring crest starts lam behind the paddle
    x_start = x_c0 if start == "initial" else x_paddle - lam  # the theoretical crest at t = 0
    if start == "initial":
        impose(scene, H, h0, bed, x_c0, fill)
    # until the theoretical crest is 1 h0 past the last station (5 % slack for a slower wave); a paddle wave is
    # stopped first, with its crest 4/k short of the far wall (so its last station is 45 h0)
    t_end = min(
        (x_paddle + (stations[-1] + 1.0) * h0 - x_start) / c_th * 1.05, (x_far - x_paddle - 4.0 / k + lam) / c_th
    )
    prof = Profile(x_paddle - 0.5 * h0, x_far, max(0.1 * h0, 2.0 * d.dx))
    theory = prof.smooth(lambda xs: H / np.cosh(k * (xs - 0.5 * (prof.x[0] + prof.x[-1]))) ** 2)
    H_seen = float(theory.max())  # the theory's crest as the smoothing sees it
    solver = Solver(scene)
    x_min = x_paddle + (d.wavemaker.get("stroke", 0.0) if start == "paddle" else 0.0) + 2.0 * h0
    track, stop, wall0 = [], None, time.perf_counter()
    while True:
        s = solver.state
        if not track or solver.t >= track[-1][0] + sample - 1e-12:
            fl = s.kind == FLUID
            eta = prof.of(s.x[fl], s.m[fl] / s.rho[fl]) - h0
            eta[prof.x < s.x[fl].min() + 2 * prof.hs] = np.nan  # the end wall or paddle: the kernel cut by it
            x_th = x_c0 + c_th * solver.t if start == "initial" else x_paddle + c_th * solver.t - d.wavemaker["lam"]
            look = (prof.x > x_th - 0.2 * (x_th - x_paddle) - 3.0 / k) & (prof.x < x_th + 3.0 / k)
            xc, hc = _crest(prof.x, np.where(look, np.nan_to_num(eta, nan=-1.0), -1.0))
            top = (np.abs(prof.x - xc) <= 2.0 / k) & (eta >= 0.5 * hc)  # the crest's upper half: its centroid
            xm = float(np.sum(prof.x[top] * eta[top]) / np.sum(eta[top])) if top.any() else xc
            under = np.abs(prof.x - xc) <= 4.0 / k
            behind = (prof.x >= max(xc - 14.0 / k, x_min)) & (prof.x <= xc - 6.0 / k)
            vol = float(np.trapezoid(eta[under], prof.x[under]))
            shelf = float(np.mean(eta[behind])) if behind.sum() > 3 else math.nan
            ahead = fl & (s.x > xc + 6.0 / k) & (s.x < x_far - 2.0 * h0)
            noise = float(np.sqrt(np.mean(s.u[ahead] ** 2 + s.v[ahead] ** 2))) if ahead.any() else math.nan
            track.append((solver.t, xc, hc, vol, shelf, xm, noise))
        if solver.t >= t_end:
            break
        try:
            solver.step()
        except InstabilityError as e:
            stop = str(e)
            break
    wall = time.perf_counter() - wall0
    tr = np.array(track)
    tr = tr[tr[:, 2] > 0.3 * H]  # a wave has formed (the paddle's first moments)
    origin = x_c0 if start == "initial" else x_paddle
    rows = []
    for xs in stations:
        x_s = x_paddle + xs * h0
        if x_s <= origin + 2.5 * h0 or tr[-1, 1] < x_s + 2.5 * h0 and tr[-1, 1] < x_s:
            continue
        i = int(np.argmax(tr[:, 1] >= x_s))
        if i == 0:
            continue
        a = (x_s - tr[i - 1, 1]) / (tr[i, 1] - tr[i - 1, 1])
        at = tr[i - 1] + a * (tr[i] - tr[i - 1])
        near = np.abs(tr[:, 5] - x_s) <= 2.5 * h0
        both = near.any() and tr[near, 5].min() < x_s - 2.0 * h0 and tr[near, 5].max() > x_s + 2.0 * h0
        cel = float(np.polyfit(tr[near, 0], tr[near, 5], 1)[0]) if both else math.nan
        rows.append(
            dict(
                x_over_h0=xs,
                travelled_over_h0=(x_s - origin) / h0,
                t=float(at[0]),
                crest=float(at[2] / H_seen),
                celerity=cel / c_th,
                celerity_own=cel / math.sqrt(d.g * (h0 + at[2])),
                volume=float(at[3] * k / (2.0 * H)),
                shelf_over_h0=float(at[4] / h0),
            )
        )
    return dict(
        deck=str(Path(deck_path).name),
        start=start,
        fill=fill if start == "initial" else None,
        height=H / h0,
        h0=h0,
        dx=d.dx,
        h0_over_dx=h0 / d.dx,
        length_over_h0=(x_far - x_paddle) / h0,
        sets=[s for s in sets if not s.startswith("particles.dx=")],
        physics=physics_of(deck),
        k=k,
        celerity_theory=c_th,
        crest_theory_smoothed=H_seen / H,
        smoothing_hs=prof.hs,
        n_particles=int(solver.state.n),
        steps=int(solver.step_no),
        t_end=float(solver.t),
        wall_s=wall,
        stopped=stop,
        stations=rows,
        track=dict(
            t=tr[:, 0].tolist(),
            x=tr[:, 1].tolist(),
            crest=(tr[:, 2] / H_seen).tolist(),
            volume=(tr[:, 3] * k / (2 * H)).tolist(),
            shelf=(tr[:, 4] / h0).tolist(),
            noise_ahead=(tr[:, 6] / c_th).tolist(),
        ),
    )


#: the flat-bed goals (issue 22): crest within 2 % of H0 and celerity within 1 % of sqrt(g (h0 + H0)) at every
#: station to 50 h0, the trailing shelf below 0.005 h0
GOALS = dict(crest=0.02, celerity=0.01, shelf=0.005)


def goals(res):
    """Worst crest and celerity error and highest shelf over the stations, and whether each meets its goal."""
    st = res["stations"]
    crest = max((abs(s["crest"] - 1.0) for s in st), default=math.nan)
    cel = max((abs(s["celerity"] - 1.0) for s in st if s["celerity"] == s["celerity"]), default=math.nan)
    shelf = max((s["shelf_over_h0"] for s in st if s["shelf_over_h0"] == s["shelf_over_h0"]), default=math.nan)
    return dict(
        worst_crest=crest,
        worst_celerity=cel,
        highest_shelf=shelf,
        crest_met=crest <= GOALS["crest"],
        celerity_met=cel <= GOALS["celerity"],
        shelf_met=shelf <= GOALS["shelf"],
    )


def summary(res):
    lines = [
        f"{res['start']} H0/h0 = {res['height']:g}, h0/dx = {res['h0_over_dx']:.0f}, {' '.join(res['sets'])}: "
        f"{res['n_particles']} particles, {res['steps']} steps, {res['wall_s']:.0f} s"
        + (f"; STOPPED: {res['stopped']}" if res["stopped"] else "")
    ]
    lines.append("   x/h0  travelled  crest/H0  c/c_th  c/c(own H)  volume  shelf/h0")
    for r in res["stations"]:
        lines.append(
            f"  {r['x_over_h0']:5.0f}  {r['travelled_over_h0']:9.1f}  {r['crest']:8.4f}  {r['celerity']:6.4f}"
            f"  {r['celerity_own']:10.4f}  {r['volume']:6.3f}  {r['shelf_over_h0']:8.4f}"
        )
    g = res.get("goals") or goals(res)
    lines.append(
        f"  goals: crest {100 * g['worst_crest']:.1f} % (2 %: {'met' if g['crest_met'] else 'NOT met'}), "
        f"celerity {100 * g['worst_celerity']:.1f} % (1 %: {'met' if g['celerity_met'] else 'NOT met'}), "
        f"shelf {g['highest_shelf']:.4f} h0 (0.005: {'met' if g['shelf_met'] else 'NOT met'})"
    )
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--deck", default=str(DECK))
    ap.add_argument("--height", type=float, default=0.2, help="H0 / h0")
    ap.add_argument("--dx", type=float, default=None, help="particle spacing [m] (default: the deck's)")
    ap.add_argument("--start", choices=("paddle", "initial"), default="paddle")
    ap.add_argument("--variant", default=None, help="the deck's [variants.NAME] (before any --set)")
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--sample", type=float, default=0.02, help="sampling interval [s]")
    ap.add_argument("--fill", choices=("rows", "stretch"), default="rows", help="how --start initial fills the wave")
    ap.add_argument(
        "--length",
        type=float,
        default=None,
        help="the flume's length in h0 (default: the deck's; "
        "the far wall reflects the wave's front into its last 10 h0)",
    )
    ap.add_argument("--tag", default=None, help="the JSON's name (default from the options)")
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument(
        "--chart",
        action="store_true",
        help="only chart and tabulate the JSON already in --out (docs/waves.md's tables)",
    )
    args = ap.parse_args(argv)
    if args.chart:
        from wcsph.tools.validation.travel_report import charts, render

        print(*charts(args.out), render(args.out))
        return
    try:
        sets = list(args.sets)
        if args.variant:
            from wcsph.deck.load import variant_overrides

            sets = variant_overrides(read_toml(args.deck), args.variant) + sets
        res = run(args.deck, args.height, args.dx, args.start, sets, args.sample, fill=args.fill, length=args.length)
    except DeckError as e:
        sys.exit(f"deck error: {e}")
    res["goals"] = goals(res)
    print(summary(res))
    tag = args.tag or f"{args.start}_H{args.height:g}_d{res['h0_over_dx']:.0f}"
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{tag}.json").write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
