"""``run.json``: what ran, on what, how fast, and how it ended."""

import functools
import hashlib
import json
import platform
import subprocess
from pathlib import Path

import numba

import wcsph


def deck_hash(resolved_text):
    return hashlib.sha256(resolved_text.encode("utf-8")).hexdigest()[:16]


#: what does not change a run's results: the package's ``tools/`` (scoring, charts, sweeps, pictures, benchmarks,
#: docs) and the command line that only dispatches to the layers below
NOT_SOLVER = ("tools", "cli.py")


@functools.lru_cache(maxsize=1)
def code_sha():
    """A hash of the source that makes a run's results: every module of the package outside ``tools/``.
    Unlike the git commit it does not change with the docs or the tests, and it sees uncommitted edits."""
    root = Path(__file__).resolve().parent.parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root)
        if rel.parts[0] in NOT_SOLVER:
            continue
        h.update(str(rel.as_posix()).encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def git_commit():
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


def base_info(deck, derived, resolved_text, threads, layer):
    return {
        "wcsph_version": wcsph.__version__,
        "git_commit": git_commit(),
        "code_sha": code_sha(),
        "deck_name": deck.name,
        "deck_hash": deck_hash(resolved_text),
        "numba_version": numba.__version__,
        "python": platform.python_version(),
        "threads": threads,
        "threading_layer": layer,
        "n_particles": derived.n_particles,
        "n_fluid": derived.n_fluid,
        "t_end": deck.time.t_end,
        "status": "running",
    }


def dumps(info):
    return json.dumps(info, indent=2)
