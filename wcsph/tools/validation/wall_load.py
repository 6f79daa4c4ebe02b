"""A breaking wave's load on a wall (issue 25, item 5): ``decks/solitary_beach_wall.toml`` at three resolutions.

    python -m wcsph.tools.validation.wall_load [--variant coarse --variant medium --variant default]
                                               [--set KEY=VALUE ...] [--out DIR] [--runs DIR] [--score-only]

No experiment ships for this case, so the run is scored on itself. Per resolution, from the ``force`` gauge on the
wall's face (``fn``: the component pushing into the wall, per unit width) and the ``wall_pressure`` segment sensor
over the same face (its mean, a dry point reading 0, times the face's length: the pressure force):

- the peak force and its time, from the signals averaged over bins of ``BIN`` s (an every-step signal's one-step
  spikes are no load a structure feels), in rho g h0^2 / 2 (the still water's thrust on a wall h0 high);
- the impulse, the integral of the force over the run;
- the pressure force against the force: the ratio of their impulses and the RMS of their difference over the
  impact (while the force is above a tenth of its peak), over the peak;
- the peak of each point sensor, in rho g h0.

Across resolutions: the spread of the peak force and of the impulse, and whether each converges (the change from
the medium to the fine run smaller than from the coarse to the medium). JSON and a figure in --out.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np

from wcsph.tools.reference import read_csv
from wcsph.tools.validation.common import ROOT

DECK = ROOT / "decks" / "solitary_beach_wall.toml"
VARIANTS = ("coarse", "medium", "default")
BIN = 0.005  # [s] averaging bins of the every-step signals


def binned(t, f, width=BIN):
    """(bin centres, bin means) of the finite samples of f(t)."""
    t, f = np.asarray(t, float), np.asarray(f, float)
    ok = np.isfinite(t) & np.isfinite(f)
    k = np.floor(t[ok] / width).astype(int)
    keys, inv = np.unique(k, return_inverse=True)
    return (keys + 0.5) * width, np.bincount(inv, f[ok]) / np.bincount(inv)


def score(run_dir, deck):
    run_dir = Path(run_dir)
    w = deck.wavemaker
    h0, g, rho0 = w.depth, math.hypot(*deck.physics.gravity), deck.particles.rho0
    f_scale, p_scale = 0.5 * rho0 * g * h0 * h0, rho0 * g * h0
    gauges = {s.name: s for s in deck.gauges}
    seg = np.asarray(gauges["p_face"].segment, float)
    length = float(np.hypot(*(seg[1] - seg[0])))
    _, f = read_csv(run_dir / "f_wall.csv")
    _, p = read_csv(run_dir / "p_face.csv")
    tf, fn = binned(f["t"], f["fn"])
    tp, fp = binned(p["t"], np.nan_to_num(p["p"]) * length)
    i = int(np.argmax(fn))
    peak = float(fn[i])
    impulse = float(np.sum(fn) * BIN)
    impulse_p = float(np.sum(fp) * BIN)
    both = np.intersect1d(tf, tp)
    a, b = fn[np.isin(tf, both)], fp[np.isin(tp, both)]
    impact = a >= 0.1 * peak
    sensors = {}
    for name, s in gauges.items():
        if s.kind == "wall_pressure" and s.at is not None:
            _, d = read_csv(run_dir / f"{name}.csv")
            ts, ps = binned(d["t"], d["p"])
            j = int(np.argmax(ps)) if ps.size else None  # a sensor the water never reached: dry throughout
            sensors[name] = dict(
                y=float(s.at[1]),
                peak_over_rho_g_h0=float(ps[j] / p_scale) if j is not None else None,
                t_peak=float(ts[j]) if j is not None else None,
                wet_samples=int(np.isfinite(d["p"]).sum()),
            )
    return dict(
        dx=deck.particles.dx,
        h0_over_dx=h0 / deck.particles.dx,
        force_scale=f_scale,
        peak_force=peak / f_scale,
        t_peak=float(tf[i]),
        peak_pressure_force=float(fp.max() / f_scale),
        impulse=impulse / f_scale,
        impulse_pressure=impulse_p / f_scale,
        impulse_ratio=impulse_p / impulse if impulse else math.nan,
        impact_rms_over_peak=float(np.sqrt(np.mean((b[impact] - a[impact]) ** 2)) / peak) if impact.any() else None,
        sensors=sensors,
        series=dict(  # the binned signals for the chart, to 4 decimals (a fraction of a per cent of the peak)
            t=np.round(tf, 4).tolist(),
            fn=np.round(fn / f_scale, 4).tolist(),
            t_p=np.round(tp, 4).tolist(),
            fp=np.round(fp / f_scale, 4).tolist(),
        ),
    )


def convergence(runs):
    """Spread and convergence of the peak force and the impulse over the runs (coarse to fine)."""
    out = {}
    for key in ("peak_force", "impulse"):
        v = [r[key] for r in runs]
        out[key] = dict(
            values=v,
            spread=float((max(v) - min(v)) / np.mean(v)),
            converging=bool(len(v) == 3 and abs(v[2] - v[1]) < abs(v[1] - v[0])),
        )
    return out


def plot(res, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4.5))
    for k, (name, r) in enumerate(res["runs"].items()):
        s = r["series"]
        ax.plot(s["t"], s["fn"], f"C{k}-", lw=1, label=f"{name} (h0/{r['h0_over_dx']:.0f}): force gauge")
        ax.plot(s["t_p"], s["fp"], f"C{k}:", lw=1, label=f"{name}: wall pressure x face length")
    t_peak = [r["t_peak"] for r in res["runs"].values()]
    ax.set_xlim(min(t_peak) - 0.6, max(t_peak) + 1.2)
    ax.set(
        xlabel="t [s]",
        ylabel="force on the wall / (rho g h0^2 / 2)",
        title=f"Breaking solitary wave on a wall at the shoreline, bins of {BIN * 1e3:g} ms",
    )
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    from wcsph.deck.load import read_toml
    from wcsph.tools.validation.common import case_args, existing_run, fresh_run

    def extra(ap):
        ap.add_argument("--variant", action="append", default=None, help="coarse, medium, default (all three)")
        ap.add_argument("--score-only", action="store_true", help="score the runs already in --runs")

    args = case_args(__doc__, argv, extra=extra)
    runner = existing_run if args.score_only else fresh_run
    runs = {}
    for v in args.variant or VARIANTS:
        sets = [] if v == "default" else [f"{k}={x!r}" for k, x in read_toml(DECK)["variants"][v].items()]
        deck, _, info = runner(DECK, sets + list(args.sets), args.runs / f"beach_wall_{v}")
        r = score(args.runs / f"beach_wall_{v}", deck)
        r.update(wall_s=info.get("wall_s"), n_particles=info.get("n_particles"), status=info.get("status"))
        runs[v] = r
        print(
            f"{v}: h0/dx = {r['h0_over_dx']:.0f}, {r['status']}: peak force {r['peak_force']:.3f} at "
            f"{r['t_peak']:.3f} s (pressure force's peak {r['peak_pressure_force']:.3f}), impulse "
            f"{r['impulse']:.4f} s (pressure's / force's: {r['impulse_ratio']:.3f}; RMS over the impact "
            f"{r['impact_rms_over_peak']:.3f} of the peak), in rho g h0^2 / 2"
        )
    res = dict(deck=DECK.name, bin_s=BIN, runs=runs, sets=list(args.sets))
    if len(runs) == 3:
        res["convergence"] = convergence(list(runs.values()))
        for key, c in res["convergence"].items():
            print(f"{key}: {c['values']}, spread {100 * c['spread']:.1f} %, converging: {c['converging']}")
    plot(res, args.out / "beach_wall_load.png")
    (args.out / "beach_wall_load.json").write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
