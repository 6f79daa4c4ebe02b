"""The PySPH points of the Pareto chart, as tasks on the sweep's Dask cluster.

Each runs ``pysph_dambreak.py`` with PySPH's own Python in a child process and
scores its surge front with the same function and the same experiment as
``wcsph compare`` (:func:`wcsph.tools.validation.surge.score`).
"""

import json
import os
import subprocess
import time
from pathlib import Path

from wcsph.io import atomic

SCRIPT = Path(__file__).with_name("pysph_dambreak.py")
A, HEIGHT = 0.057, 0.114


def pysph_point(python, dx, folder, timeout_s=3600):
    from wcsph.tools.reference import read_csv
    from wcsph.tools.validation.surge import MM_TABLE2, nondimensional, score

    folder = Path(folder).resolve()
    # run in the point's folder: an interpreter given as a relative path (the Makefile's .pysph-venv/bin/python)
    # is the caller's, so resolve it first; a bare name is left to PATH
    python = os.path.abspath(python) if os.sep in str(python) else str(python)
    done = folder / "point.json"
    if done.exists():
        row = json.loads(done.read_text())
        if row.get("status") == "done":
            return row
    folder.mkdir(parents=True, exist_ok=True)
    label = f"pysph_dx={dx:g}"
    row = {"point": label, "code": "pysph", "particles.dx": dx}
    t0 = time.perf_counter()
    try:
        proc = subprocess.run(
            [str(python), str(SCRIPT), "--dx", repr(dx), "--out", str(folder)],
            capture_output=True,
            text=True,
            timeout=timeout_s,
            cwd=folder,
        )
        rc, err = proc.returncode, (proc.stderr or proc.stdout).strip()
    except (subprocess.TimeoutExpired, OSError) as e:
        rc, err = -1, str(e)
    row.update(wall_s=round(time.perf_counter() - t0, 3), exit_code=rc)
    if rc != 0 or not (folder / "pysph.json").exists():
        row.update(status="error", message=err.splitlines()[-1] if err else f"exit {rc}")
        return row
    info = json.loads((folder / "pysph.json").read_text())
    _, d = read_csv(folder / "surge_front.csv")
    T, Z = nondimensional(d["t"], d["x_front"], A, HEIGHT)
    s = score(T, Z, reference=MM_TABLE2, z_max=4.0)
    row.update(
        status="done" if info.get("finite") else "unstable",
        steps=info["steps"],
        n_particles=info["n_particles"],
        step_wall_s=info["step_wall_s"],
        compile_s=info["setup_s"],
        particle_steps_per_s=info["particle_steps_per_s"],
        **{f"m_{k}": v for k, v in s.as_dict().items()},
    )
    atomic.write_json(done, row)
    return row
