"""``make validate``: the paper's dam breaks (cases 1 and 2), scored against Martin & Moyce.

Runs ``decks/dam_break_martin_moyce.toml --variant paper`` (a/dx = 50, the paper's table 1)
and, for the convergence picture, the same deck at a/dx = 20, 33 and 100.
Writes under ``--out`` (default ``docs/validation``):
  dam_break_surge_front.csv   T, Z simulated (each resolution) and Martin & Moyce table 2, relative errors
  dam_break_surge_front.png   Z(T) against the experiments and Ritter's bound
  dam_break_snapshots.png     particles at four times (paper resolution), coloured by pressure
  dam_break.json              RMS / max relative error for Z <= 4, without and with the best-fit shift,
                              wall time and particle-steps/s per resolution
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from wcsph.engine.kinds import FLUID

ROOT = Path(__file__).resolve().parents[3]
DECK = ROOT / "decks" / "dam_break_martin_moyce.toml"
RESOLUTIONS = {20: False, 33: False, 50: True, 100: False}  # a/dx -> the paper's (frames kept)


def run_case(a_over_dx, out, frames):
    from wcsph.deck.load import load_deck, read_toml, variant_overrides
    from wcsph.tools.validation.common import fresh_run

    deck = load_deck(DECK)
    a = deck.fluid[0].x[1] - deck.fluid[0].x[0]
    sets = variant_overrides(read_toml(DECK), "paper")  # the paper's settings; a/dx = 50 is its resolution
    sets += [] if a_over_dx == 50 else [f"particles.dx={a / a_over_dx!r}"]
    sets += ["output.every=0.02"] if frames else ["output.enabled=false"]
    deck, _, info = fresh_run(DECK, sets, out)
    return deck, info


ISSA = ROOT / "decks" / "dam_break_issa.toml"
MM_SQUARE = "mm1952_n1_square_a2.25in_surge_front.csv"


def issa(out_dir, runs_dir):
    """Case 2: the square column (laminar + SPS) at the paper's dx = 0.5 cm, against MM's n = 1 data."""
    from wcsph.tools.reference import read_csv
    from wcsph.tools.render import render_frames
    from wcsph.tools.validation.common import fresh_run
    from wcsph.tools.validation.surge import nondimensional, score

    run_dir = runs_dir / "dam_break_issa"
    from wcsph.deck.load import read_toml, variant_overrides

    deck, _, info = fresh_run(ISSA, variant_overrides(read_toml(ISSA), "paper"), run_dir)  # the paper's table 2
    a = deck.fluid[0].x[1] - deck.fluid[0].x[0]
    _, d = read_csv(run_dir / "surge_front.csv")
    T, Z = nondimensional(d["t"], d["x_front"], a, a)
    s = score(T, Z, reference=MM_SQUARE, z_max=3.0)
    res = dict(
        s.as_dict(),
        n_particles=info["n_particles"],
        steps=info["steps"],
        wall_s=info["wall_s"],
        particle_steps_per_s=info["particle_steps_per_s"],
        dx=deck.particles.dx,
    )
    (out_dir / "dam_break_issa.json").write_text(json.dumps(res, indent=2))
    print(
        f"Issa square column: RMS {s.rms:.2%}, max {s.max:.2%} (no shift); shift {s.shift:+.3f}: RMS "
        f"{s.rms_shifted:.2%}; {info['wall_s']:.0f} s",
        flush=True,
    )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    _, mm = read_csv(MM_SQUARE)
    fig, ax = plt.subplots(figsize=(6.0, 4.2), dpi=120)
    ax.plot(T, Z, label=f"wcsph laminar + SPS, dx = 0.5 cm: RMS {s.rms:.1%} ({s.rms_shifted:.1%} after {s.shift:+.2f})")
    ax.plot(mm["T"], mm["Z"], "ko", ms=4, label="Martin & Moyce 1952, square column")
    ax.set(
        xlabel="T = t sqrt(g/a)",
        ylabel="Z = x_front / a",
        xlim=(0, 2.6),
        ylim=(1, 3.1),
        title="Case 2: square column a = 30 cm, tank 90 cm",
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5)
    fig.tight_layout()
    fig.savefig(out_dir / "dam_break_issa_surge_front.png")
    plt.close(fig)
    for t in (0.16, 0.485, 0.89):
        render_frames(run_dir, [t], field="pressure", out=out_dir / f"dam_break_issa_t{t:g}.png", size=(900, 600))
    return res


def main(argv=None):
    from wcsph.tools.reference import read_csv
    from wcsph.tools.validation.surge import MM_TABLE2, nondimensional, score

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "validation")
    ap.add_argument("--runs", type=Path, default=ROOT / "runs" / "validation")
    ap.add_argument("--only-paper", action="store_true", help="skip the other resolutions")
    ap.add_argument("--case", choices=["martin_moyce", "issa", "all"], default="all")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.case in ("issa", "all"):
        issa(args.out, args.runs)
        if args.case == "issa":
            return 0
    _, mm = read_csv(MM_TABLE2)
    results, curves = {}, {}
    for n, frames in RESOLUTIONS.items():
        if args.only_paper and n != 50:
            continue
        deck, info = run_case(n, args.runs / f"a_over_dx_{n}", frames)
        a, height = deck.fluid[0].x[1] - deck.fluid[0].x[0], deck.fluid[0].y[1] - deck.fluid[0].y[0]
        _, d = read_csv(args.runs / f"a_over_dx_{n}" / "surge_front.csv")
        T, Z = nondimensional(d["t"], d["x_front"], a, height, g=abs(deck.physics.gravity[1]))
        s = score(T, Z)
        curves[n] = (T, Z)
        results[n] = dict(
            s.as_dict(),
            dx=deck.particles.dx,
            n_particles=info["n_particles"],
            steps=info["steps"],
            wall_s=info["wall_s"],
            step_wall_s=info["step_wall_s"],
            particle_steps_per_s=info["particle_steps_per_s"],
        )
        print(
            f"a/dx = {n}: RMS {s.rms:.2%}, max {s.max:.2%} (no shift); best shift {s.shift:+.3f}: RMS "
            f"{s.rms_shifted:.2%}, max {s.max_shifted:.2%}; {info['wall_s']:.0f} s",
            flush=True,
        )
    keep = mm["Z"] <= 4.0
    cols = {"T_exp": mm["T"][keep], "Z_exp": mm["Z"][keep]}
    for n, (T, Z) in curves.items():
        z = np.interp(cols["T_exp"], T, Z)
        cols[f"Z_sim_a{n}"] = z
        cols[f"rel_err_a{n}"] = (z - cols["Z_exp"]) / cols["Z_exp"]
    header = (
        "# Surge front of the paper's dam break (a = 5.7 cm, height 2a, tank 4a) against Martin & Moyce (1952)\n"
        "# table 2 (decks/reference/mm1952_n2sq2_a2.25in_surge_front_table2.csv), points with Z <= 4.\n"
        "# Z = x_front / a, T = t sqrt(2 g / a); Z_sim_aN: wcsph at a/dx = N, no time shift. Made by make validate.\n"
    )
    names = list(cols)
    rows = np.column_stack([cols[k] for k in names])
    with open(args.out / "dam_break_surge_front.csv", "w") as f:
        f.write(header + ",".join(names) + "\n")
        np.savetxt(f, rows, delimiter=",", fmt="%.5f")
    (args.out / "dam_break.json").write_text(json.dumps({str(k): v for k, v in results.items()}, indent=2))
    _plot(curves, mm, args.out / "dam_break_surge_front.png", results)
    if 50 in curves:
        _snapshots(args.runs / "a_over_dx_50", args.out / "dam_break_snapshots.png")
    print(f"wrote {args.out}")
    return 0


def _plot(curves, mm, path, results):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from wcsph.tools.reference import read_csv

    fig, ax = plt.subplots(figsize=(6.4, 4.6), dpi=120)
    T = np.linspace(0, 3.5, 50)
    ax.plot(T, 1 + 2 * T, ":", color="0.6", label="Ritter (dry bed), upper bound")
    for n, (Ts, Zs) in sorted(curves.items()):
        r = results[n]
        ax.plot(
            Ts,
            Zs,
            lw=1.6 if n == 50 else 1.0,
            label=f"wcsph a/dx = {n}{' (paper)' if n == 50 else ''}: RMS {r['rms']:.1%}",
        )
    ax.plot(mm["T"], mm["Z"], "ko", ms=5, label="Martin & Moyce 1952, table 2")
    _, ko = read_csv("koshizuka_oka_1996_surge_front_experiment.csv")
    ax.plot(ko["T"], ko["Z"], "s", mfc="none", color="C3", ms=5, label="Koshizuka & Oka 1996, experiment")
    ax.set(
        xlabel="T = t sqrt(2g/a)",
        ylabel="Z = x_front / a",
        xlim=(0, 3.5),
        ylim=(1, 4.3),
        title="Dam break: surge front (Z <= 4 scored)",
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper left")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _snapshots(run_dir, path):
    import matplotlib

    matplotlib.use("Agg")
    import xml.etree.ElementTree as ET

    import matplotlib.pyplot as plt
    import meshio

    entries = [
        (float(d.get("timestep")), d.get("file")) for d in ET.parse(run_dir / "particles.pvd").getroot().iter("DataSet")
    ]
    want = [0.0, 0.06, 0.12, 0.18]
    picks = [min(entries, key=lambda e: abs(e[0] - t)) for t in want]
    fig, axes = plt.subplots(2, 2, figsize=(8, 4.6), dpi=120, sharex=True, sharey=True)
    for ax, (t, f) in zip(axes.ravel(), picks):
        m = meshio.read(run_dir / f)
        fl = m.point_data["kind"] == FLUID
        sc = ax.scatter(
            m.points[fl, 0], m.points[fl, 1], c=m.point_data["pressure"][fl], s=0.3, cmap="viridis", vmin=0, vmax=1200
        )
        w = ~fl
        ax.scatter(m.points[w, 0], m.points[w, 1], c="0.3", s=0.2)
        ax.set_title(f"t = {t:.3f} s (T = {t * np.sqrt(2 * 9.81 / 0.057):.2f})", fontsize=9)
        ax.set_aspect("equal")
    fig.colorbar(sc, ax=axes, label="pressure [Pa]", shrink=0.8)
    fig.savefig(path)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
