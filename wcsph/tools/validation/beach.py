"""The paper's cases 5 to 7: a solitary wave shoaling and breaking on a 1:15 beach.

From a run of ``decks/solitary_beach.toml`` (gauges ``crest``; frames):
  crest height along the slope  against Green's law H ~ h^(-1/4), anchored at the toe, and against the
                                 crest of the Serre-Green-Naghdi equations (wcsph/tools/validation/sgn.py),
                                 from which Green's law itself strays by ~10 % on this slope
  breaking point x_b, depth h_b  the first frame whose front face is vertical: steeper than 3 (72 deg,
                                 the surface dropping 3 dx per dx ahead of the crest); x_crest_max:
                                 where the crest is highest (flat near breaking, so ill-conditioned)
  breaker type                   plunging if a jet overturns: fluid above still-water level over an air
                                 gap of more than 3 dx, in a column 1.5 dx wide ahead of the crest, in
                                 two frames or more
and compares them with Grilli et al. (1997): S0 = 1.521 s / sqrt(H0/h0) (plunging for
0.025 < S0 < 0.30), Hb/hb = 0.841 exp(6.421 S0)  [constants recalled in ANALYTIC.md; verify].
"""

import json
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from wcsph.engine.kinds import FLUID

ROOT = Path(__file__).resolve().parents[3]
DECK = ROOT / "decks" / "solitary_beach.toml"


def _beach(deck):
    pts = np.asarray(deck.boundaries.walls[0].points, float)
    (x0, y0), (x1, y1) = pts[1], pts[2]
    return float(x0), float((y1 - y0) / (x1 - x0))


def _frame_state(vtu):
    import meshio

    m = meshio.read(vtu)
    fl = m.point_data["kind"] == FLUID
    return m.points[fl, 0], m.points[fl, 1]


def _surface(x, y, dx, xs):
    order = np.argsort(x)
    x, y = x[order], y[order]
    lo, hi = np.searchsorted(x, xs - dx), np.searchsorted(x, xs + dx)
    return np.array([y[a:b].max() if b > a else np.nan for a, b in zip(lo, hi)])


def _overturned(x, y, dx, x_c, bed, level, gap=3.0):
    """True where a column ahead of the crest has fluid above still water over an air gap > ``gap`` dx."""
    for xc in np.arange(x_c, x_c + 0.3, dx):
        sel = np.abs(x - xc) < 0.75 * dx
        ys = np.sort(y[sel])
        ys = ys[ys > bed(xc) + 2 * dx]
        if ys.size > 3:
            gaps = np.diff(ys)
            j = int(np.argmax(gaps))
            if gaps[j] > gap * dx and ys[j + 1] > level:
                return True
    return False


def score(run_dir, deck):
    from wcsph.tools.reference import read_csv

    run_dir = Path(run_dir)
    dx = deck.particles.dx
    w = deck.wavemaker
    H0, h0 = w.height, w.depth
    level = next(f.level for f in deck.fluid if f.kind == "still_water")
    x_toe, s = _beach(deck)
    bed = lambda x: max(0.0, (x - x_toe) * s)  # noqa: E731
    depth = lambda x: level - bed(x)  # noqa: E731
    entries = _frames(run_dir)
    from wcsph.tools.validation.common import gauge_surface

    notes, cr = read_csv(run_dir / "crest.csv")
    x_face = t_face = None
    overturned = 0
    track = []
    for t, f in entries:
        if t < 0.5:
            continue
        x, y = _frame_state(run_dir / f)
        i = int(np.argmax(np.where(x > w.x0 + 0.5, y, -np.inf)))
        x_c, y_c = float(x[i]), float(y[i])
        if x_c < x_toe:
            continue
        track.append((t, x_c, y_c - level))
        xs = np.arange(x_c, x_c + 0.4, dx)
        eta = _surface(x, y, dx, xs)
        drop = -np.nanmin(np.diff(eta)) / dx if np.isfinite(eta).sum() > 2 else 0.0
        if x_face is None and drop > 3.0:
            x_face, t_face = x_c, t
        if _overturned(x, y, dx, x_c, bed, level):
            overturned += 1
        if depth(x_c) <= 0.0:
            break
    x_peak = t_peak = None
    if track:
        tr = np.array(track)
        k = int(np.argmax(tr[:, 2]))
        t_peak, x_peak = float(tr[k, 0]), float(tr[k, 1])
    # the breaking point: the first vertical front face (the definition); the highest crest otherwise
    x_b, t_b = (x_face, t_face) if x_face is not None else (x_peak, t_peak)
    plunging = overturned >= 2  # an air gap under a jet in two frames or more, not one stray particle
    S0 = 1.521 * s / math.sqrt(H0 / h0)
    grilli_type = "spilling" if S0 < 0.025 else "plunging" if S0 < 0.30 else "surging" if S0 < 0.37 else "none"
    res = dict(
        H0=H0,
        h0=h0,
        slope=s,
        x_toe=x_toe,
        S0=S0,
        grilli_type=grilli_type,
        grilli_Hb_over_hb=0.841 * math.exp(6.421 * S0),
        x_b=x_b,
        t_b=t_b,
        x_face=x_face,
        t_face=t_face,
        x_crest_max=x_peak,
        t_crest_max=t_peak,
        overturned_frames=overturned,
        breaker="plunging" if plunging else ("spilling or surging" if x_b is not None else "no breaking found"),
        crest_surface=gauge_surface(notes),
    )
    # crest height along the slope, Green's law anchored at the toe
    ok = np.isfinite(cr["eta_crest"]) & (cr["x_crest"] > w.x0 + 0.5) & (cr["eta_crest"] > 0.5 * H0)
    if t_b is not None:
        ok &= cr["t"] <= t_b  # the incoming wave only, not the run-up tongue
    xc, hc = cr["x_crest"][ok], cr["eta_crest"][ok]
    order = np.argsort(xc)
    xc, hc = xc[order], hc[order]
    H_toe = float(np.interp(x_toe, xc, hc))
    upto = x_b if x_b is not None else xc.max()
    sel = (xc > x_toe + 0.1) & (xc < upto - 0.1)
    green = H_toe * (np.array([depth(v) for v in xc[sel]]) / depth(x_toe)) ** -0.25
    if sel.any():
        dev = np.abs(hc[sel] / green - 1)
        gradual = np.array([depth(v) for v in xc[sel]]) >= 0.5 * h0  # before rapid shoaling (Synolakis 1993)
        res.update(
            green_max_rel_dev=float(np.max(dev)),
            H_toe=H_toe,
            green_max_rel_dev_gradual=float(np.max(dev[gradual])) if gradual.any() else float("nan"),
        )
        res.update(_against_sgn(xc[sel], hc[sel], gradual, H_toe, H0, h0, s, x_toe))
    if x_b is not None:
        h_b = depth(x_b)
        H_b = float(np.interp(x_b, xc, hc))
        res.update(h_b=h_b, H_b=H_b, Hb_over_hb=H_b / h_b if h_b > 0 else float("inf"))
    res["crest"] = dict(x=xc.tolist(), H=hc.tolist())
    return res


def _against_sgn(xc, hc, gradual, H_toe, H0, h0, slope, x_toe):
    """The crest track against the SGN equations' (wcsph/tools/validation/sgn.py): both anchored at the toe
    (``sgn_max_rel_dev_gradual``), and as SGN computes it from the wavemaker's theoretical wave of height H0,
    unscaled (``sgn_theory_max_rel_dev``: where h >= h0/2, and over the slope as far as SGN goes, to 0.45 h0 or
    the breaking point); and how far the SGN crest itself strays from Green's law where h >= h0/2."""
    from wcsph.tools.validation.sgn import crest_along_slope

    xg, Hg = crest_along_slope(H0, h0, slope, x_toe)
    ref = np.interp(xc, xg, Hg) / np.interp(x_toe, xg, Hg) * H_toe
    dg = h0 - np.clip(xg - x_toe, 0.0, None) * slope
    on = (xg > x_toe + 0.1) & (dg >= 0.5 * h0)
    green_g = np.interp(x_toe, xg, Hg) * (dg[on] / h0) ** -0.25
    keep = slice(None, None, max(1, xg.size // 200))
    theory = np.interp(xc, xg, Hg)
    reach = xc <= xg.max()
    return dict(
        sgn_max_rel_dev_gradual=float(np.max(np.abs(hc[gradual] / ref[gradual] - 1)))
        if gradual.any()
        else float("nan"),
        sgn_theory_max_rel_dev_gradual=float(np.max(np.abs(hc[gradual] / theory[gradual] - 1)))
        if gradual.any()
        else float("nan"),
        sgn_theory_max_rel_dev=float(np.max(np.abs(hc[reach] / theory[reach] - 1))) if reach.any() else float("nan"),
        sgn_green_max_rel_dev_gradual=float(np.max(np.abs(Hg[on] / green_g - 1))),
        sgn=dict(x=xg[keep].tolist(), H=(Hg[keep] / np.interp(x_toe, xg, Hg) * H_toe).tolist()),
    )


def plot(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    for r in results:
        x, H = np.array(r["crest"]["x"]), np.array(r["crest"]["H"])
        (line,) = ax.plot(
            x,
            H / r["h0"],
            label=f"H0/h0 = {r['H0'] / r['h0']:.1f}" + (f", breaks at x = {r['x_b']:.2f} m" if r["x_b"] else ""),
        )
        if r["x_b"]:
            ax.axvline(r["x_b"], color=line.get_color(), ls="-.", lw=0.8)
        toe = r["x_toe"]
        xg = np.linspace(toe, r["x_b"] or x.max(), 50)
        d = r["h0"] - (xg - toe) * r["slope"]
        ax.plot(xg, r.get("H_toe", r["H0"]) * (d / r["h0"]) ** -0.25 / r["h0"], "--", color=line.get_color(), lw=0.8)
        if r.get("sgn"):
            ax.plot(r["sgn"]["x"], np.array(r["sgn"]["H"]) / r["h0"], ":", color=line.get_color(), lw=1.2)
    ax.axvline(results[0]["x_toe"], color="0.5", lw=0.8)
    ax.plot([], [], "k--", lw=0.8, label="Green's law from the toe")
    ax.plot([], [], "k:", lw=1.2, label="SGN equations (sgn.py)")
    ax.plot([], [], "k-.", lw=0.8, label="x_b")
    ax.set(
        xlabel="x [m] (toe of the 1:15 slope at the grey line)",
        ylabel="crest height / h0",
        title="Cases 5 and 7: crest height along the slope",
    )
    _finish(fig, ax, path)


def _finish(fig, ax, path):
    from wcsph.io.atomic import save_figure

    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)


def jet_tip(run_dir, deck, res):
    """Horizontal velocity of the plunging jet's tip (the paper's figure 10).

    In each frame from t_b on, the crest is the highest fluid particle; the jet is the fluid ahead of
    it (within 0.5 m) higher than H0/4 above still water, and its tip the mean of its 5 foremost
    particles, whose mean u is the tip velocity.  The track runs from t_b to the last frame in which
    the breaker analysis still finds an air gap under the jet (:func:`_overturned`), however many
    frames after t_b the gap first opens: the jet is only a few particles thick at dx = 1 cm, so the
    gap is the surer sign that it still flies.
    """
    import meshio

    if res.get("t_b") is None:
        return []
    level = next(f.level for f in deck.fluid if f.kind == "still_water")
    w, dx = deck.wavemaker, deck.particles.dx
    x_toe, slope = _beach(deck)
    bed = lambda v: max(0.0, (v - x_toe) * slope)  # noqa: E731
    out, last_gap = [], -1
    for t, f in _frames(run_dir):
        if t < res["t_b"] - 1e-9:
            continue
        m = meshio.read(run_dir / f)
        fl = m.point_data["kind"] == FLUID
        x, y = m.points[fl, 0], m.points[fl, 1]
        u = m.point_data["velocity"][fl, 0]
        i = int(np.argmax(np.where(x > w.x0 + 0.5, y, -np.inf)))
        jet = np.flatnonzero((x >= x[i]) & (x < x[i] + 0.5) & (y > level + 0.25 * w.height))
        if jet.size < 5:
            break
        tip = jet[np.argsort(x[jet])[-5:]]
        out.append(dict(t=t, x_tip=float(np.mean(x[tip])), y_tip=float(np.mean(y[tip])), u_tip=float(np.mean(u[tip]))))
        if _overturned(x, y, dx, float(x[i]), bed, level):
            last_gap = len(out) - 1
        elif last_gap >= 0 and len(out) - 1 - last_gap > 5:  # 5 frames without a gap: the jet has landed
            break
        elif last_gap < 0 and len(out) > 50:  # a face that never overturns
            break
    return out[: last_gap + 1]


def _frames(run_dir):
    return [
        (float(d.get("timestep")), d.get("file"))
        for d in ET.parse(Path(run_dir) / "particles.pvd").getroot().iter("DataSet")
    ]


def plot_jet(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    for r in results:
        jet = r.get("jet") or []
        if not jet or not r.get("h_b"):
            continue
        c = math.sqrt(9.81 * r["h_b"])
        ax.plot(
            [(j["x_tip"] - r["x_b"]) / r["h_b"] for j in jet],
            [j["u_tip"] / c for j in jet],
            "o-",
            label=f"H0/h0 = {r['H0'] / r['h0']:.1f} (dx = {r['dx']:g} m)",
        )
    ax.set(
        xlabel="(x_tip - x_b) / h_b",
        ylabel="u_tip / sqrt(g h_b)",
        title="Case 6: horizontal velocity of the plunging jet tip",
    )
    _finish(fig, ax, path)


def snapshots(run_dir, res, out):
    """Particle pictures of the breaking zone, before, at and after the breaking point (the paper's figure 9)."""
    from wcsph.tools.render import render_frames

    for old in out.parent.glob(f"{out.stem}_t*.png"):  # an earlier scoring's pictures
        old.unlink()
    if res.get("t_b") is None:
        return []
    last = _frames(run_dir)[-1][0]
    times = sorted({min(round(res["t_b"] + dt, 3), last) for dt in (-0.2, 0.0, 0.15, 0.3)})
    x_b = res["x_b"]
    bed = (x_b - 0.6 - res["x_toe"]) * res["slope"]
    window = (x_b - 0.6, x_b + 0.9, max(0.0, bed - 0.02), res["h0"] + 1.6 * res["H0"])
    paths = render_frames(run_dir, times, field="velocity", fluid_only=True, out=out, size=(1000, 330), window=window)
    return [p.name for p in paths]


def merge(out):
    """solitary_beach.json and the figures from every solitary_beach_<H0/h0>.json in ``out``."""
    store = out / "solitary_beach.json"
    known = {round(r["H0"] / r["h0"], 3): r for r in json.loads(store.read_text())} if store.exists() else {}
    for f in out.glob("solitary_beach_*.json"):
        r = json.loads(f.read_text())
        known[round(r["H0"] / r["h0"], 3)] = r
    results = [known[k] for k in sorted(known)]
    if results:
        plot(results, out / "solitary_beach.png")
        plot_jet(results, out / "solitary_beach_jet.png")
        store.write_text(json.dumps(results, indent=2))
    return results


def main(argv=None):
    from wcsph.tools.validation.common import case_args, existing_run, fresh_run

    def extra(ap):
        ap.add_argument("--heights", type=float, nargs="*", default=[0.2, 0.3, 0.4], help="H0/h0 [0.2 0.3 0.4]")
        ap.add_argument("--score-only", action="store_true", help="score the runs already in --runs, run nothing")

    args = case_args(__doc__, argv, extra=extra)
    for ratio in args.heights:  # each height its own JSON, so heights may run in parallel processes
        sets = [f"wavemaker.height={ratio * 0.2!r}"] + (["time.t_end=7.0"] if ratio < 0.25 else []) + list(args.sets)
        # (the lowest wave is the slowest: it breaks after the deck's t_end = 6 s)
        run_dir = args.runs / f"solitary_beach_{ratio:g}"
        deck, _, info = (existing_run if args.score_only else fresh_run)(DECK, sets, run_dir)
        res = score(run_dir, deck)
        res["jet"] = jet_tip(run_dir, deck, res) if res["breaker"] == "plunging" else []
        res.update(
            wall_s=info["wall_s"],
            n_particles=info["n_particles"],
            dx=deck.particles.dx,
            frame_every=deck.output.every,
            layers=deck.boundaries.layers,
            threads=info.get("threads"),
            leaked_max=info.get("health", {}).get("leaked_max"),
        )
        res["snapshots"] = snapshots(run_dir, res, args.out / f"solitary_beach_{ratio:g}.png")
        (args.out / f"solitary_beach_{ratio:g}.json").write_text(json.dumps(res, indent=2))
        print(json.dumps({k: v for k, v in res.items() if k not in ("crest", "jet", "sgn")}, indent=2), flush=True)
        merge(args.out)
    merge(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
