"""wcsph against PySPH 1.0b2 on the same dam break, like for like: medians of several alternating runs.

    python -m wcsph.tools.pareto.headtohead --pysph-python .pysph-venv/bin/python [--dx 0.00114] [--repeats 3]

The Pareto chart runs every point once, with other points beside it on the
machine.  This runs only the two codes, one after the other, each on one
thread, ``--repeats`` times in turn, and reports the median solve time (no
compilation) of each and their ratio: wcsph with the paper's settings (CFL
0.2) and at CFL 0.4, each with the predictor-corrector and with Verlet, PySPH
with its own adaptive step.  Both are scored by the
same surge-front function.  Writes ``docs/validation/pysph_head_to_head.json``.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from wcsph.io import atomic
from wcsph.tools.pareto.tasks import pysph_point

ROOT = Path(__file__).resolve().parents[3]
DECK = ROOT / "decks" / "dam_break_martin_moyce.toml"


#: wcsph's runs: label -> (CFL, integrator)
RUNS = {
    "wcsph_cfl0.2": (0.2, "predictor_corrector"),
    "wcsph_cfl0.4": (0.4, "predictor_corrector"),
    "wcsph_verlet_cfl0.2": (0.2, "verlet"),
    "wcsph_verlet_cfl0.4": (0.4, "verlet"),
}


def wcsph_once(dx, cfl, folder, integrator="predictor_corrector"):
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    cmd = [
        sys.executable,
        "-m",
        "wcsph.cli",
        "run",
        str(DECK),
        "--variant",
        "paper",
        "--set",
        f"particles.dx={dx!r}",
        "--set",
        f"time.cfl={cfl!r}",
        "--set",
        f'time.integrator="{integrator}"',
        "--set",
        "output.enabled=false",
        "--out",
        str(folder),
        "--force",
        "--quiet",
    ]
    subprocess.run(cmd, env=env, check=True, capture_output=True, text=True)
    from wcsph.tools.compare import compare

    info = json.loads((folder / "run.json").read_text())
    return info["step_wall_s"], info["steps"], compare(folder)["metrics"]["rms"]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m wcsph.tools.pareto.headtohead", description=__doc__.splitlines()[0])
    ap.add_argument("--pysph-python", required=True)
    ap.add_argument("--dx", type=float, default=0.00114, help="the paper's a/50 [0.00114]")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "validation" / "pysph_head_to_head.json")
    args = ap.parse_args(argv)
    times = {**{k: [] for k in RUNS}, "pysph": []}
    steps, errors = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for i in range(args.repeats):
            for label, (cfl, integrator) in RUNS.items():
                t, n, e = wcsph_once(args.dx, cfl, tmp / label, integrator)
                times[label].append(t)
                steps[label], errors[label] = n, e
            row = pysph_point(args.pysph_python, args.dx, str(tmp / f"p{i}"))
            if row["status"] != "done":
                print(
                    f"PySPH's run {i + 1} ({args.pysph_python}, dx = {args.dx:g} m) did not finish: "
                    f"{row['status']}, {row.get('message', '')}; {args.out} is left as it was",
                    file=sys.stderr,
                )
                return 1
            times["pysph"].append(row["step_wall_s"])
            steps["pysph"], errors["pysph"] = row["steps"], row["m_rms"]
            print(f"round {i + 1}: " + ", ".join(f"{k} {v[-1]:.2f} s" for k, v in times.items()), flush=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    res = {
        "dx": args.dx,
        "repeats": args.repeats,
        "threads": 1,
        "times_s": times,
        "median_s": med,
        "steps": steps,
        "surge_front_rms": errors,
        "pysph_over_wcsph": {k: med["pysph"] / med[k] for k in RUNS},
        "per_particle_step_wcsph_over_pysph": med["pysph"]
        / steps["pysph"]
        / (med["wcsph_cfl0.2"] / steps["wcsph_cfl0.2"]),
    }
    atomic.write_json(args.out, res)
    print(
        json.dumps(
            {
                k: res[k]
                for k in (
                    "median_s",
                    "steps",
                    "surge_front_rms",
                    "pysph_over_wcsph",
                    "per_particle_step_wcsph_over_pysph",
                )
            },
            indent=1,
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
