"""Solitary-wave shoaling on a gentle slope (Grilli et al. 1994's 1:34.7) against the SGN equations.

    python -m wcsph.tools.validation.shoaling [--set KEY=VALUE ...] [--variant d10|d15] [--out DIR] [--runs DIR]
                                        [--score-only]

Runs ``decks/solitary_shoaling_1to34.7.toml`` (or scores a run already there) and compares each elevation gauge
with the Serre-Green-Naghdi equations (``wcsph.tools.validation.sgn``) started from the wavemaker's theoretical wave,
not from the simulated one: the Rayleigh wave of height H0 with its crest on the flat bed at the time the Goring
law puts it there (the crest is at x0 + c (t - start) - lam, lam = k_lambda / k behind the paddle's rest
position; ``resolved.toml``'s ``derived.wavemaker.lam``). Per gauge: the highest elevation (mass and kernel
readings), its time, the SGN crest and time at that point, and the mean level before the wave arrives. A kernel
gauge is compared with SGN's crest at the point, a mass gauge with SGN's wave smoothed as the gauge smooths (its
width): a crest a few widths long reads low through either. Goals (issue 22): the crest within 5 % of SGN at
every slope gauge, the arrival within 0.3 in t sqrt(g/h0). JSON and a figure in --out (docs/validation/).
"""

import json
import math
import sys
from pathlib import Path

import numpy as np

from wcsph.tools.reference import read_csv
from wcsph.tools.validation.common import ROOT, physics_of
from wcsph.tools.validation.solitary import peak_time

DECK = ROOT / "decks" / "solitary_shoaling_1to34.7.toml"
SLOPE_GAUGES = ("g1", "g2", "g3", "g4", "g5")
GOALS = dict(crest=0.05, arrival=0.3)


def bed_of(deck):
    """(x_toe, slope) of the deck's first wall: where its flat part turns up, and the slope beyond."""
    pts = np.asarray(deck.boundaries.walls[0].points, float)
    rise = np.diff(pts[:, 1]) / np.diff(pts[:, 0])
    i = int(np.argmax(rise > 0))
    return float(pts[i, 0]), float(rise[i])


def sgn_reference(deck, derived, xs, dx_sgn=0.01, widths=None):
    """SGN crest height and arrival time (run time) at each of ``xs``, and the time series there; with
    ``widths`` (a mass gauge's smoothing radius per x) also the crest as such a gauge would read SGN's wave."""
    from wcsph.tools.validation.sgn import beach

    w = deck.wavemaker
    H0, h0 = w.height, w.depth
    x_toe, slope = bed_of(deck)
    law = derived.wavemaker
    x_start = x_toe - 0.5 * (x_toe - w.x0)  # on the flat, halfway from the paddle to the toe
    t_offset = w.start + (x_start - w.x0 + law["lam"]) / law["celerity"]
    out = beach(
        H0,
        h0=h0,
        slope=slope,
        x_toe=x_toe,
        x_start=x_start,
        x_stop=max(xs) + 2 * h0,
        dx=dx_sgn,
        probes=np.asarray(xs, float),
        widths=widths,
    )
    ts, series = out[1], out[2]
    crest = series.max(axis=0)
    arrival = np.array([peak_time(ts, series[:, j]) for j in range(len(xs))]) + t_offset
    if widths is not None:
        return crest, arrival, ts + t_offset, series, out[3].max(axis=0)
    return crest, arrival, ts + t_offset, series


def score(run_dir, deck, derived):
    run_dir = Path(run_dir)
    w = deck.wavemaker
    H0, h0, g = w.height, w.depth, math.hypot(*deck.physics.gravity)
    x_toe, slope = bed_of(deck)
    tscale = math.sqrt(g / h0)
    specs = {s.name: s for s in deck.gauges if s.kind == "elevation"}
    names = [n for n in ("g0",) + SLOPE_GAUGES if n in specs]
    xs = [specs[n].x for n in names]
    widths = [float(specs[n].width or 4.0 * derived.h) if specs[n].surface == "mass" else 0.0 for n in names]
    crest_sgn, t_sgn, ts, series, crest_sgn_mass = sgn_reference(deck, derived, xs, widths=widths)
    k, c = derived.wavemaker["k"], derived.wavemaker["celerity"]
    rows = []
    for j, name in enumerate(names):
        row = dict(
            gauge=name,
            x=xs[j],
            depth_over_h0=min(1.0, 1.0 - (xs[j] - x_toe) * slope / h0),
            crest_sgn_over_h0=float(crest_sgn[j] / h0),
            t_sgn=float(t_sgn[j]),
            crest_sgn_mass_over_h0=float(crest_sgn_mass[j] / h0),
        )
        for suffix, label in (("", "mass"), ("_k", "kernel")):
            if name + suffix not in specs:
                continue
            _, data = read_csv(run_dir / f"{name}{suffix}.csv")
            t, eta = data["t"], data["eta"]
            t_arr = peak_time(t, eta)
            before = t < t_arr - 3.0 / (k * c)
            ref = crest_sgn_mass[j] if label == "mass" else crest_sgn[j]  # SGN read as this gauge reads
            row[label] = dict(
                crest_over_h0=float(np.nanmax(eta) / h0),
                crest_vs_sgn=float(np.nanmax(eta) / ref - 1.0),
                arrival=t_arr,
                arrival_lag=float((t_arr - t_sgn[j]) * tscale),
                level_before_over_h0=float(np.nanmean(eta[before]) / h0) if before.any() else None,
            )
        rows.append(row)
    slope_rows = [r for r in rows if r["gauge"] in SLOPE_GAUGES]
    physics = dict(
        physics_of(deck),
        fill=getattr(deck.fluid[0], "fill", None),
        mass_width=float(specs["g1"].width or 4.0 * derived.h) if "g1" in specs else None,
    )
    res = dict(
        H0_over_h0=H0 / h0,
        h0=h0,
        dx=deck.particles.dx,
        h0_over_dx=h0 / deck.particles.dx,
        physics=physics,
        slope=slope,
        x_toe=x_toe,
        gauges=rows,
        goals=GOALS,
        sgn_series=dict(t=ts[::20].tolist(), eta=series[::20].tolist()),
    )
    for label in ("mass", "kernel"):
        got = [r[label] for r in slope_rows if label in r]
        if got:
            res[f"{label}_worst_crest"] = float(max(abs(v["crest_vs_sgn"]) for v in got))
            res[f"{label}_worst_arrival"] = float(max(abs(v["arrival_lag"]) for v in got))
            res[f"{label}_meets"] = bool(
                res[f"{label}_worst_crest"] <= GOALS["crest"] and res[f"{label}_worst_arrival"] <= GOALS["arrival"]
            )
    return res


def plot(res, run_dir, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h0 = res["h0"]
    ts = np.asarray(res["sgn_series"]["t"])
    ser = np.asarray(res["sgn_series"]["eta"])
    tscale = math.sqrt(9.81 / h0)
    fig, axes = plt.subplots(len(res["gauges"]), 1, figsize=(8, 1.9 * len(res["gauges"])), sharex=False)
    for j, (ax, r) in enumerate(zip(np.atleast_1d(axes), res["gauges"])):
        ax.plot(ts * tscale, ser[:, j] / h0, "k-", lw=1.2, label="SGN (theoretical wave)")
        for suffix, style, label in (("", "C0-", "wcsph, mass"), ("_k", "C1--", "wcsph, kernel")):
            f = Path(run_dir) / f"{r['gauge']}{suffix}.csv"
            if f.exists():
                _, d = read_csv(f)
                ax.plot(d["t"] * tscale, d["eta"] / h0, style, lw=1, label=label)
        ax.set_xlim((r["t_sgn"] * tscale - 8, r["t_sgn"] * tscale + 8))
        ax.set_ylabel(f"{r['gauge']}: eta/h0")
        ax.set_title(f"x = {r['x']:.2f} m, still depth {r['depth_over_h0']:.3f} h0", fontsize=8)
    np.atleast_1d(axes)[0].legend(fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel("t sqrt(g/h0)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    from wcsph.tools.validation.common import case_args, existing_run, fresh_run

    def extra(ap):
        ap.add_argument("--variant", default=None, help="the deck's variant (d10, d15; default h0/20)")
        ap.add_argument("--score-only", action="store_true", help="score the run already in --runs")
        ap.add_argument("--tag", default=None, help="name of the run folder and outputs (default: the variant)")

    args = case_args(__doc__, argv, extra=extra)
    runner = existing_run if args.score_only else fresh_run
    sets = list(args.sets)
    if args.variant:
        from wcsph.deck.load import read_toml

        sets = [f"{k}={v!r}" for k, v in read_toml(DECK)["variants"][args.variant].items()] + sets
    tag = args.tag or args.variant or "d20"
    out = args.runs / f"solitary_shoaling_{tag}"
    deck, scene, info = runner(DECK, sets, out)
    res = score(out, deck, scene.derived)
    res.update(wall_s=info.get("wall_s"), n_particles=info.get("n_particles"), status=info.get("status"), sets=sets)
    plot(res, out, args.out / f"solitary_shoaling_{tag}.png")
    (args.out / f"solitary_shoaling_{tag}.json").write_text(json.dumps(res, indent=1))
    for r in res["gauges"]:
        m, kk = r.get("mass", {}), r.get("kernel", {})
        print(
            f"{r['gauge']} x = {r['x']:.2f} m, depth {r['depth_over_h0']:.3f} h0: "
            f"SGN {r['crest_sgn_over_h0']:.4f} h0; "
            f"mass {m.get('crest_over_h0', math.nan):.4f} ({100 * m.get('crest_vs_sgn', math.nan):+.1f} %, "
            f"lag {m.get('arrival_lag', math.nan):+.2f}), kernel {kk.get('crest_over_h0', math.nan):.4f} "
            f"({100 * kk.get('crest_vs_sgn', math.nan):+.1f} %, lag {kk.get('arrival_lag', math.nan):+.2f}); "
            f"level before: mass {m.get('level_before_over_h0') or math.nan:+.4f} h0"
        )
    for label in ("mass", "kernel"):
        if f"{label}_worst_crest" in res:
            print(
                f"{label}: worst crest {100 * res[f'{label}_worst_crest']:.1f} % (goal 5 %), worst arrival "
                f"{res[f'{label}_worst_arrival']:.2f} (goal 0.3): {'met' if res[f'{label}_meets'] else 'NOT met'}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
