"""The paper's case 3: regular waves from a bottom-hinged flap against linear (Biesel) theory.

Wave heights come from zero up-crossing analysis of the elevation gauge one
wavelength from the paddle: wave n is the trace between up-crossings n and
n + 1 after the wave front arrives, H_n = max - min, T_n = the crossing
interval.  Scored: waves 2 and 3 (the paper's second and third periods)
against the target H (goal: within 5 %) and T (within 1 %).  Beside the two
periods, ``T_train_ratio``: the period of waves 2 and 3 together (the time from
up-crossing 2 to up-crossing 4, halved), which the timing noise of a single
crossing moves half as much; it is reported, not scored.  Beside them,
``first_harmonic_ratio``: 2 a1 / H from a fit of harmonics 1-3 over those two
periods, the amplitude linear theory predicts (crest-to-trough H of a steep wave
also holds its bound harmonics).  The gauge two depths
from the flap (``eta_2d``) is scored the same way (``near``), to tell the wave the
flap makes from what propagation does to it.

Each case is three runs, at the deck's CFL and at x 0.995 and x 1.005 (``--no-ensemble``: one).
``--variant fine`` (the default; d/40, runs/validation/flap_waves_fine*) writes
docs/validation/flap_waves.{png,json}; ``--variant none`` (the deck as shipped, d/20,
runs/validation/flap_waves*) writes docs/validation/flap_waves_default.{png,json}.
"""

import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
DECK = ROOT / "decks" / "flap_waves.toml"


def zero_up_crossings(t, eta):
    ok = np.isfinite(eta)
    t, eta = t[ok], eta[ok]
    s = np.sign(eta)
    i = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    return t[i] - eta[i] * (t[i + 1] - t[i]) / (eta[i + 1] - eta[i]), t, eta  # linear interpolation


def waves_at(t, eta, threshold):
    """[(t_start, H, T)] for every wave between consecutive up-crossings, from the first above threshold."""
    ups, t, eta = zero_up_crossings(t, eta)
    out = []
    for a, b in zip(ups[:-1], ups[1:]):
        sel = (t >= a) & (t <= b)
        if sel.sum() > 3:
            out.append((float(a), float(eta[sel].max() - eta[sel].min()), float(b - a)))
    first = next((i for i, w in enumerate(out) if w[1] > threshold), None)
    return out[first:] if first is not None else []


def first_harmonic(t, eta, t0, period, n_periods=2):
    """2 a1 of a least-squares fit of the mean and harmonics 1-3 of 1/period over [t0, t0 + n T]."""
    sel = (t >= t0) & (t < t0 + n_periods * period) & np.isfinite(eta)
    if sel.sum() < 20:
        return float("nan")
    w = 2 * np.pi / period
    tt = t[sel]
    cols = [np.ones_like(tt)] + [f(k * w * tt) for k in (1, 2, 3) for f in (np.cos, np.sin)]
    c, *_ = np.linalg.lstsq(np.stack(cols, 1), eta[sel], rcond=None)
    return float(2 * np.hypot(c[1], c[2]))


def score(run_dir, deck, gauge="eta_1L"):
    from wcsph.tools.reference import read_csv
    from wcsph.tools.validation.common import gauge_surface

    notes, g = read_csv(Path(run_dir) / f"{gauge}.csv")
    w = deck.wavemaker
    found = waves_at(g["t"], g["eta"], 0.2 * w.height)
    pick = found[1:3]
    res = dict(
        target_H=w.height,
        target_T=w.period,
        gauge_surface=gauge_surface(notes),
        waves=[dict(t=a, H=h, T=T) for a, h, T in found],
    )
    tl, el = linear_at(deck, gauge)
    g["eta_linear"] = np.interp(g["t"], tl, el)
    lin = waves_at(tl, el, 0.2 * w.height)[1:3]
    if len(pick) == 2:
        res.update(
            H_ratio=[h / w.height for _, h, _ in pick],
            T_ratio=[T / w.period for _, _, T in pick],
            T_train_ratio=sum(T for _, _, T in pick) / (2 * w.period),
        )
        # linear theory's H is twice the first harmonic: crest-to-trough also holds the 2nd and 3rd
        res["first_harmonic_ratio"] = first_harmonic(g["t"], g["eta"], pick[0][0], w.period) / w.height
        # the same waves of linear theory with its dispersive start-up, which are not yet the target
        res["linear"] = dict(
            H_ratio=[h / w.height for _, h, _ in lin],
            T_ratio=[T / w.period for _, _, T in lin],
            first_harmonic_ratio=first_harmonic(tl, el, lin[0][0], w.period) / w.height,
        )
        res["H_ratio_vs_linear"] = [h / hl for (_, h, _), (_, hl, _) in zip(pick, lin)]
    near = Path(run_dir) / "eta_2d.csv"
    if gauge == "eta_1L" and near.exists():
        _, g2 = read_csv(near)
        w2 = waves_at(g2["t"], g2["eta"], 0.2 * w.height)[1:5]
        t2, e2 = linear_at(deck, "eta_2d")
        res["near"] = dict(
            gauge="eta_2d",
            H_ratio=[h / w.height for _, h, _ in w2],
            T_ratio=[T / w.period for _, _, T in w2],
            linear_H_ratio=[h / w.height for _, h, _ in waves_at(t2, e2, 0.2 * w.height)[1:5]],
        )
    return res, g


def linear_at(deck, gauge):
    """(t, eta) of linear theory at the deck's gauge ``gauge``, with the dispersive start-up of the ramped
    flap (``Regular.linear_wave``): waves 2 and 3 at one wavelength are 1.033 and 1.006 of the target."""
    import math

    from wcsph.engine.boundaries.wavemakers import make_law

    w = deck.wavemaker
    x = next(s.x for s in deck.gauges if s.name == gauge)
    return make_law(w, math.hypot(*deck.physics.gravity)).linear_wave(x - w.x0, deck.time.t_end)


#: --variant -> (its run folders' prefix under --runs, its JSON and PNG name under --out)
NAMES = {"fine": ("flap_waves_fine", "flap_waves"), "none": ("flap_waves", "flap_waves_default")}


def _summary(res):
    """The ensemble's numbers of one run: worst errors and the first harmonic."""
    hr, tr = res.get("H_ratio", [float("nan")] * 2), res.get("T_ratio", [float("nan")] * 2)
    return dict(
        H_ratio=hr,
        T_ratio=tr,
        H_ratio_vs_linear=res.get("H_ratio_vs_linear"),
        H_error_max=max(abs(1 - v) for v in hr),
        T_error_max=max(abs(1 - v) for v in tr),
        T_train_ratio=res.get("T_train_ratio", float("nan")),
        first_harmonic_ratio=res.get("first_harmonic_ratio"),
    )


def main(argv=None):
    from wcsph.tools.validation.common import case_args, cfl_ensemble, existing_run, fresh_run

    def extra(ap):
        ap.add_argument("--score-only", action="store_true", help="score the runs already in --runs, run nothing")
        ap.add_argument(
            "--no-ensemble",
            action="store_true",
            help="skip the two runs at CFL x 0.995 and x 1.005 that measure the metrics' spread",
        )
        ap.add_argument(
            "--variant",
            default="fine",
            help="the deck's variant: 'fine' (d/40, the default) or 'none' (the deck as shipped, d/20)",
        )

    args = case_args(__doc__, argv, extra=extra)
    from wcsph.deck.load import read_toml, variant_overrides

    sets = [*(variant_overrides(read_toml(DECK), args.variant) if args.variant != "none" else []), *args.sets]
    prefix, stem = NAMES.get(args.variant, (f"flap_waves_{args.variant}",) * 2)
    out = args.runs / prefix
    deck, scene, info = (existing_run if args.score_only else fresh_run)(DECK, sets, out)
    wave = scene.derived.wavemaker
    res, g = score(out, deck)
    res.update(
        wall_s=info["wall_s"],
        threads=info.get("threads"),
        n_particles=info["n_particles"],
        dx=deck.particles.dx,
        stroke=wave["stroke"],
        wavelength=wave["wavelength"],
        cfl=deck.time.cfl,
        variant=args.variant,
        gradient_correction=deck.physics.gradient_correction.kind,
    )
    if not args.no_ensemble:

        def member(cfl):
            run_dir = args.runs / f"{prefix}_cfl{cfl:g}"
            d2, _, _ = (existing_run if args.score_only else fresh_run)(DECK, [*sets, f"time.cfl={cfl!r}"], run_dir)
            return _summary(score(run_dir, d2)[0])

        res["ensemble"], res["ensemble_stats"] = cfl_ensemble(
            deck.time.cfl,
            _summary(res),
            member,
            ("H_error_max", "T_error_max", "T_train_ratio", "first_harmonic_ratio"),
        )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 3.8), dpi=120)
    ax.plot(g["t"], g["eta"], label="wcsph, gauge one wavelength from the flap")
    ax.plot(g["t"], g["eta_linear"], "k--", lw=0.8, label="linear theory with its dispersive start-up")
    for wv in res["waves"][1:3]:
        ax.axvspan(wv["t"], wv["t"] + wv["T"], color="C1", alpha=0.12)
    hr = res.get("H_ratio", [float("nan")] * 2)
    ax.set(
        xlabel="t [s]",
        ylabel="eta [m]",
        title=f"Case 3: flap, d = 4 m (d/dx = {4.0 / deck.particles.dx:.0f}), T = 4.7 s, H = 1.02 m\n"
        f"waves 2, 3: H/H_target = {hr[0]:.3f}, {hr[1]:.3f}; against linear theory "
        + ", ".join(f"{v:.3f}" for v in res.get("H_ratio_vs_linear", [float("nan")] * 2)),
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out / f"{stem}.png")
    plt.close(fig)
    (args.out / f"{stem}.json").write_text(json.dumps(res, indent=2))
    print(json.dumps({k: v for k, v in res.items() if k != "waves"}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
