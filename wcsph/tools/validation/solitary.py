"""The paper's case 4: a piston-generated solitary wave against the sech^2 solitary wave.

``score(run_dir, deck)`` measures, from the run's gauges and frames:
  crest_ratio_10h  max elevation at the gauge ten depths from the paddle / H0   (goal: within 3 %)
  celerity_ratio   crest speed (least squares over 5 h0 < x_crest < 20 h0) / sqrt(g (h0 + H0))   (within 2 %);
                   the crest-passage timing between the gauges at 10 h0 and 15 h0 is reported beside it
                   (celerity_gauges_ratio); the two differ by a few per cent where the top particle flickers
  profile_rms      RMS of eta_sim - eta_sech2 over +-3.8/k around the crest, crest-aligned, / H0 (at most 5 %),
                   the surface read like the elevation gauge: where the fluid volume fraction is 1/2
                   (wcsph.engine.surface);
                   the crest is the eta-weighted mean x of the points above 0.7 of the peak (beside it,
                   profile_rms_at_highest_point aligns on the highest point alone)
``make validate`` runs ``decks/solitary_piston.toml`` and writes docs/validation/solitary_*.
"""

import json
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from wcsph.engine.kinds import FLUID

ROOT = Path(__file__).resolve().parents[3]
DECK = ROOT / "decks" / "solitary_piston.toml"


def surface_profile(vtu, deck, level, x_range, method="kernel"):
    """(x, eta) of the free surface from a frame, every dx.

    ``method = "kernel"``: where the fluid volume fraction is 1/2 (:mod:`wcsph.engine.surface`; the frame has
    no masses, so each particle's volume is dx^2, exact at the surface where rho = rho0 to 0.1 %);
    ``"top"``: the top fluid particle within +-dx, + dx/2 (the +-dx window: a window of one dx
    misses the surface particle where the particles are disordered, spikes of -0.5 H0).
    """
    import meshio

    from wcsph.engine.kernels import KERNELS
    from wcsph.engine.surface import surface_along

    dx = deck.particles.dx
    m = meshio.read(vtu)
    kind = np.asarray(m.point_data["kind"], np.int64)
    xs = np.arange(x_range[0] + 0.5 * dx, x_range[1], dx)
    if method == "kernel":
        x, y = np.ascontiguousarray(m.points[:, 0]), np.ascontiguousarray(m.points[:, 1])
        vol = np.full(x.shape, dx * dx)
        eta = surface_along(x, y, vol, kind, xs, deck.particles.h_over_dx * dx, KERNELS[deck.physics.kernel.kind])
        return xs, eta - level
    fl = kind == FLUID
    x, y = m.points[fl, 0], m.points[fl, 1]
    order = np.argsort(x)
    x, y = x[order], y[order]
    lo = np.searchsorted(x, xs - dx)
    hi = np.searchsorted(x, xs + dx)
    top = np.array([y[a:b].max() + 0.5 * dx - level if b > a else np.nan for a, b in zip(lo, hi)])
    return xs, top


def peak_time(t, eta):
    """Time of the crest passage: the eta-weighted mean time of the samples above 0.7 of the peak,
    in the run of samples around the maximum (robust to the flicker of the top particle)."""
    e = np.nan_to_num(eta, nan=0.0)
    i = int(np.argmax(e))
    lo = i
    while lo > 0 and e[lo - 1] > 0.7 * e[i]:
        lo -= 1
    hi = i
    while hi < len(e) - 1 and e[hi + 1] > 0.7 * e[i]:
        hi += 1
    w = e[lo : hi + 1]
    return float(np.sum(t[lo : hi + 1] * w) / np.sum(w))


def score(run_dir, deck, derived, method="kernel"):
    from wcsph.tools.reference import read_csv

    run_dir = Path(run_dir)
    w = deck.wavemaker
    H, h, g = w.height, w.depth, math.hypot(*deck.physics.gravity)
    k = derived.wavemaker["k"]
    c_th = math.sqrt(g * (h + H))
    level = next(f.level for f in deck.fluid if f.kind == "still_water")
    from wcsph.tools.validation.common import gauge_surface

    notes, e10 = read_csv(run_dir / "eta_10h.csv")
    _, e15 = read_csv(run_dir / "eta_15h.csv")
    _, cr = read_csv(run_dir / "crest.csv")
    crest_ratio = float(np.nanmax(e10["eta"]) / H)
    x0 = w.x0
    sel = (cr["x_crest"] > x0 + 5 * h) & (cr["x_crest"] < x0 + 20 * h) & (cr["eta_crest"] > 0.5 * H)
    fit = float(np.polyfit(cr["t"][sel], cr["x_crest"][sel], 1)[0]) if sel.sum() > 5 else float("nan")
    gauge_x = [spec.x for spec in deck.gauges if spec.name in ("eta_10h", "eta_15h")]
    t10, t15 = (peak_time(g["t"], g["eta"]) for g in (e10, e15))
    gauges_speed = (gauge_x[1] - gauge_x[0]) / (t15 - t10)
    # profile at the frame whose crest is nearest 15 h0 from the paddle
    entries = [
        (float(d.get("timestep")), d.get("file")) for d in ET.parse(run_dir / "particles.pvd").getroot().iter("DataSet")
    ]
    target = x0 + 15 * h
    xc_at = lambda t: np.interp(t, cr["t"], cr["x_crest"])  # noqa: E731
    t_prof, f_prof = min(entries, key=lambda e: abs(xc_at(e[0]) - target) if e[0] > 0.5 else np.inf)
    half = 3.8 / k
    xs, eta = surface_profile(run_dir / f_prof, deck, level, (x0, deck.fluid[0].x[1]), method)
    ok = np.isfinite(eta)
    # the crest: the eta-weighted mean x of the run of points above 0.7 of the peak (as the gauges' crest
    # passage); the highest point alone can sit on a bump of the front face (13 cm ahead of the crest in one run)
    xc = peak_time(xs[ok], eta[ok])
    x_top = float(xs[np.nanargmax(eta)])

    def rms_at(centre):
        win = (xs > centre - half) & (xs < centre + half) & ok
        return float(np.sqrt(np.mean((eta[win] - H / np.cosh(k * (xs[win] - centre)) ** 2) ** 2)) / H)

    rms = rms_at(xc)
    return dict(
        crest_ratio_10h=crest_ratio,
        celerity=fit,
        celerity_theory=c_th,
        celerity_ratio=fit / c_th,
        celerity_gauges_ratio=gauges_speed / c_th,
        profile_rms=rms,
        profile_rms_at_highest_point=rms_at(x_top),
        profile_time=t_prof,
        gauge_surface=gauge_surface(notes),
        profile_surface=method,
        profile_crest_x=float(xc),
        H0=H,
        h0=h,
        k=k,
        profile=dict(x=xs.tolist(), eta=[None if not np.isfinite(v) else float(v) for v in eta]),
        crest=dict(t=cr["t"].tolist(), x=cr["x_crest"].tolist(), eta=cr["eta_crest"].tolist()),
    )


def plot(result, path, label=""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    H, h, k = result["H0"], result["h0"], result["k"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8), dpi=120)
    xs = np.array(result["profile"]["x"])
    eta = np.array([np.nan if v is None else v for v in result["profile"]["eta"]])
    xc = result["profile_crest_x"]
    a.plot((xs - xc) / h, eta / H, ".", ms=3, label=f"wcsph {label}".strip())
    xx = np.linspace(-12, 12, 400)
    a.plot(xx, 1 / np.cosh(k * h * xx) ** 2, "k-", lw=1, label="sech$^2$ (crest-aligned)")
    a.set(
        xlabel="(x - x_crest) / h0",
        ylabel="eta / H0",
        xlim=(-12, 12),
        ylim=(-0.2, 1.2),
        title=f"profile at t = {result['profile_time']:.2f} s: RMS {result['profile_rms']:.1%} of H0",
    )
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
    cr = result["crest"]
    x = np.array(cr["x"])
    sel = (np.array(cr["eta"]) > 0.2 * H) & (x > 2 * h)
    b.plot(x[sel] / h, np.array(cr["eta"])[sel] / H, "-", label="crest height")
    b.axhline(1.0, color="k", lw=1, label="H0")
    b.axvline(10, color="0.6", ls=":")
    b.set(
        xlabel="crest position x / h0",
        ylabel="crest height / H0",
        title=f"at 10 h0: {result['crest_ratio_10h']:.3f} H0; celerity {result['celerity_ratio']:.3f} of theory",
    )
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


#: the three metrics the ensemble (validation.common.cfl_ensemble) spreads
METRICS = ("crest_ratio_10h", "celerity_ratio", "profile_rms")


def main(argv=None):
    from wcsph.tools.validation.common import case_args, cfl_ensemble, existing_run, fresh_run

    def extra(ap):
        ap.add_argument(
            "--no-ensemble",
            action="store_true",
            help="skip the two runs at CFL x 0.995 and x 1.005 that measure the metrics' spread",
        )
        ap.add_argument("--score-only", action="store_true", help="score the runs already in --runs, run nothing")

    args = case_args(__doc__, argv, extra=extra)
    if args.score_only:
        fresh_run = existing_run  # noqa: F811
    out = args.runs / "solitary_piston"
    deck, scene, info = fresh_run(DECK, args.sets, out)
    res = score(out, deck, scene.derived)
    res.update(wall_s=info["wall_s"], n_particles=info["n_particles"], dx=deck.particles.dx, cfl=deck.time.cfl)
    args.out.mkdir(parents=True, exist_ok=True)
    plot(res, args.out / "solitary_piston.png", f"dx = h0/{res['h0'] / deck.particles.dx:.0f}")
    small = {k: v for k, v in res.items() if k not in ("profile", "crest")}
    if not args.no_ensemble:

        def member(cfl):
            run_dir = args.runs / f"solitary_piston_cfl{cfl:g}"
            d2, sc2, _ = fresh_run(DECK, [*args.sets, f"time.cfl={cfl!r}"], run_dir)
            r2 = score(run_dir, d2, sc2.derived)
            return {k: r2[k] for k in METRICS}

        small["ensemble"], small["ensemble_stats"] = cfl_ensemble(
            deck.time.cfl, {k: res[k] for k in METRICS}, member, METRICS
        )
    (args.out / "solitary_piston.json").write_text(json.dumps(small, indent=2))
    print(json.dumps(small, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
