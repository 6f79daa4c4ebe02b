"""Every command and code block of the tutorials runs, as the page shows it, so the pages cannot go stale.

Each page's fenced blocks run in order in a scratch folder that sees the project's decks and examples:
``sh`` lines as shell commands (``wcsph`` and ``python`` are this environment's), ``python`` blocks with this
interpreter, and ``toml`` blocks whose first line is ``# file: NAME`` are written to NAME first. ``COARSE``
adds ``--set`` options to a page's ``wcsph run`` lines where the shipped resolution would be too slow here.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TUTORIALS = ROOT / "docs" / "tutorials"
COARSE = {"wave-flume.md": ["--set", "particles.dx=0.04"]}
BLOCK = re.compile(r"^```(\w+)[^\n]*\n(.*?)^```", re.M | re.S)


def blocks(page):
    return [(lang, body) for lang, body in BLOCK.findall(page.read_text()) if lang in ("sh", "python", "toml")]


def _run(cmd, cwd, env, **kw):
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=600, **kw)
    assert res.returncode == 0, f"{cmd}\n{res.stdout[-2000:]}\n{res.stderr[-3000:]}"
    return res


@pytest.mark.slow
@pytest.mark.parametrize("name", ["dam-break.md", "wave-flume.md", "sweep.md"])
def test_tutorial_runs_as_written(name, tmp_path):
    page = TUTORIALS / name
    for sub in ("decks", "examples"):
        (tmp_path / sub).symlink_to(ROOT / sub)
    bindir = str(Path(sys.executable).parent)
    env = dict(
        os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""), NUMBA_NUM_THREADS="1", PYTHONPATH=str(ROOT)
    )
    ran = 0
    for lang, body in blocks(page):
        if lang == "toml":
            first = body.splitlines()[0]
            if first.startswith("# file:"):
                (tmp_path / first.split(":", 1)[1].strip()).write_text(body)
            continue
        if lang == "python":
            _run([sys.executable, "-c", body], tmp_path, env)
            ran += 1
            continue
        for line in body.splitlines():
            line = line.split(" #", 1)[0].strip()
            if not line:
                continue
            args = line.split()
            if args[0] == "python":
                args[0] = sys.executable
            elif args[0] == "wcsph":  # the installed entry point, as the page says to call it
                args[0] = str(Path(bindir) / "wcsph")
                if args[1] == "run":
                    args += COARSE.get(name, [])
            _run(args, tmp_path, env)
            ran += 1
    assert ran >= 3
    if name == "dam-break.md":
        _outputs_are_documented(tmp_path / "runs" / "tutorial_dam_break")


def _outputs_are_documented(run):
    """Every file a run wrote and every key of its run.json is on the output-files reference page."""
    import json

    page = (ROOT / "docs" / "reference" / "outputs.md").read_text()
    files = {
        re.sub(r"_\d{6}\.vtu$", "_000000.vtu", p.name)
        for p in run.iterdir()
        if not p.name.startswith("render_") and p.suffix != ".png"
    }
    assert {"particles.pvd", "run.json", "resolved.toml", "checkpoint.npz", "metrics.json"} <= files
    missing = [f for f in sorted(files) if f not in page]
    import meshio

    frame = meshio.read(sorted(run.glob("particles_*.vtu"))[-1])
    fields = set(frame.point_data)
    assert {"velocity", "pressure", "density", "kind", "id"} <= fields
    listing = page.split("particles_000000.vtu", 1)[1].split("surge_front.csv", 1)[0]
    missing += [f"frame field {f}" for f in sorted(fields) if f not in listing]
    keys = [k for k in json.loads((run / "run.json").read_text()) if f"`{k}`" not in page]
    assert missing == [] and keys == [], f"not on docs/reference/outputs.md: {missing + keys}"


def test_every_tutorial_is_tested():
    assert {p.name for p in TUTORIALS.glob("*.md")} == {"dam-break.md", "wave-flume.md", "sweep.md"}
