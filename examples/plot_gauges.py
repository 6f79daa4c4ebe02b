"""Plot every gauge of a wcsph run, with its theory column where it has one.

    python examples/plot_gauges.py RUN_DIR [--out gauges.png] [--t0 T0]

A gauge CSV (one per ``[[gauges]]`` entry in the deck) starts with '#' lines (what it measures, then the
units), then a header row ``t,<value>[,<value>_theory]`` and one row per sample; NaN marks a dry point.
This script reads them with nothing but numpy, draws one panel per gauge (measured solid, theory dashed)
and prints, for each gauge with a theory column, the RMS and largest difference from t0 on.
"""

import argparse
import sys
from pathlib import Path

import numpy as np


def read_gauge(path):
    """(description, units, {column: array}) of one gauge CSV."""
    notes, units, skip = [], "", 0
    with open(path, encoding="utf-8") as f:
        for line in f:
            skip += 1
            if not line.startswith("#"):
                header = line.strip().split(",")
                break
            text = line[1:].strip()
            if text.startswith("units:"):
                units = text[len("units:") :].strip()
            else:
                notes.append(text)
        else:
            raise ValueError(f"{path}: no header row")
    data = np.loadtxt(path, delimiter=",", skiprows=skip, ndmin=2)
    if data.shape[0] == 0:
        data = np.empty((0, len(header)))
    return " ".join(notes), units, {name: data[:, i] for i, name in enumerate(header)}


def gauges(run):
    """Every gauge CSV in a run folder: those whose first line says so (removed.csv and files that
    other scripts left there are not gauges)."""
    found = []
    for path in sorted(Path(run).glob("*.csv")):
        with open(path, encoding="utf-8") as f:
            if f.readline().startswith("# wcsph gauge"):
                found.append(path)
    return found


def differences(cols, t0=0.0):
    """{value column: (rms, max |difference|, samples)} for each column that has a ``_theory`` twin."""
    out = {}
    t = cols["t"]
    for name in cols:
        theory = cols.get(name + "_theory")
        if name == "t" or theory is None:
            continue
        ok = (t >= t0) & np.isfinite(cols[name]) & np.isfinite(theory)
        diff = cols[name][ok] - theory[ok]
        out[name] = (
            float(np.sqrt(np.mean(diff**2))) if diff.size else float("nan"),
            float(np.max(np.abs(diff))) if diff.size else float("nan"),
            int(diff.size),
        )
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="a run folder written by wcsph run")
    ap.add_argument("--out", type=Path, default=None, help="PNG to write [RUN/gauges.png]")
    ap.add_argument("--t0", type=float, default=0.0, help="compare with theory from this time on [s]")
    args = ap.parse_args(argv)
    files = gauges(args.run)
    if not files:
        sys.exit(f"error: {args.run} holds no gauge CSV (does its deck have [[gauges]]?)")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(files), 1, figsize=(9, 2.4 * len(files)), sharex=True, squeeze=False)
    for ax, path in zip(axes[:, 0], files):
        what, units, cols = read_gauge(path)
        t = cols["t"]
        for name, values in cols.items():
            if name == "t" or name.endswith("_theory"):
                continue
            ax.plot(t, values, lw=1.2, label=name)
            if name + "_theory" in cols:
                ax.plot(t, cols[name + "_theory"], "--", lw=1.0, label=name + " (theory)")
        ax.set_title(path.stem, fontsize=9, loc="left")
        ax.set_ylabel(units.split(",")[1].strip() if "," in units else "")
        ax.legend(fontsize=7, loc="upper right")
        for name, (rms, worst, n) in differences(cols, args.t0).items():
            print(
                f"{path.stem:>16} {name:>10}: RMS(measured - theory) = {rms:.4g}, max {worst:.4g} "
                f"over {n} samples from t = {args.t0:g} s"
            )
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    out = args.out or args.run / "gauges.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
