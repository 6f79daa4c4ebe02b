"""Post-process a wcsph run with pyvista: the pressure at points, frame by frame, and a picture.

    python examples/probe_pyvista.py RUN_DIR --point X Y [--point X Y ...] [--radius R]

Reads ``particles.pvd`` (the same collection ParaView opens), keeps the fluid (point data ``kind`` == 0)
and interpolates ``pressure`` onto each point with a Gaussian kernel of radius R (default 2 h, from the
run's resolved.toml), as ParaView's *Point Interpolator* does. Writes RUN/probes_pyvista.csv (t, one
pressure column per point; NaN where no fluid particle is within R, as in the deck's gauges). For pictures, use
``wcsph render RUN --time T``. Deck gauges (``kind = "probe"``) do this while the run goes;
this is for points you think of afterwards.
"""

import argparse
import csv
import sys
from pathlib import Path

import numpy as np
import tomllib


def smoothing_length(run):
    with open(Path(run) / "resolved.toml", "rb") as f:
        return float(tomllib.load(f)["derived"]["h"])


def fluid(mesh):
    """The fluid particles of one frame as a PolyData."""
    import pyvista as pv

    keep = np.asarray(mesh.point_data["kind"]) == 0
    cloud = pv.PolyData(np.asarray(mesh.points)[keep])
    for name in ("pressure", "density", "velocity"):
        cloud.point_data[name] = np.asarray(mesh.point_data[name])[keep]
    return cloud


def probe(cloud, points, radius):
    """Gaussian-weighted pressure at each point; NaN where no fluid particle lies within ``radius``."""
    import pyvista as pv

    targets = pv.PolyData(np.column_stack([points, np.zeros(len(points))]))
    got = targets.interpolate(cloud, radius=radius, sharpness=2.0, strategy="null_value", null_value=np.nan)
    return np.asarray(got.point_data["pressure"], float)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path)
    ap.add_argument("--point", nargs=2, type=float, action="append", metavar=("X", "Y"), required=True)
    ap.add_argument("--radius", type=float, default=None, help="interpolation radius [m] [2 h]")
    args = ap.parse_args(argv)
    if not (args.run / "particles.pvd").exists():
        sys.exit(f"error: {args.run}/particles.pvd not found (was output.enabled false?)")
    import pyvista as pv

    points = np.array(args.point, float)
    radius = args.radius or 2.0 * smoothing_length(args.run)
    reader = pv.get_reader(str(args.run / "particles.pvd"))
    rows = []
    for t in reader.time_values:
        reader.set_active_time_value(t)
        cloud = fluid(reader.read()[0])
        rows.append([t, *probe(cloud, points, radius)])
    out = args.run / "probes_pyvista.csv"
    with open(out, "w", newline="") as f:
        f.write(f"# pressure [Pa] interpolated from the fluid particles, Gaussian, radius {radius:g} m\n")
        w = csv.writer(f)
        w.writerow(["t"] + [f"p({x:g},{y:g})" for x, y in points])
        for r in rows:
            w.writerow([f"{r[0]:.6g}"] + [f"{v:.6g}" for v in r[1:]])
    print(f"wrote {out} ({len(rows)} frames)")


if __name__ == "__main__":
    main()
