"""A sweep file: a base deck and the grid of overrides that makes its points.

    name = "dam_break_resolution"
    deck = "../decks/dam_break_martin_moyce.toml"   # relative to this file
    out  = "runs/dam_break_resolution"              # default runs/<name>, relative to the working folder

    [set]                                  # applied to every point
    "output.enabled" = false

    [grid]                                 # every combination of these (same key paths as --set)
    "particles.dx" = [0.00475, 0.00285]
    "physics.viscosity.kind" = ["artificial", "laminar_sps"]

    [[grids]]                              # optional: more grids; the points are the union of all grids
    "time.cfl" = [0.2, 0.8]

    [[cases]]                              # optional: each grid point is run once per case
    label = "mls"
    "physics.density_filter.kind" = "mls"

    [run]
    numba_threads = 1                      # threads of each point's solver
    timeout_s = 1800                       # a point still running then is stopped and recorded
    compare = true                         # score each point against its deck's [reference]

    [cluster]
    workers = 2                            # local Dask workers [cores // numba_threads]

Each point's deck is validated before anything runs, so a misspelt key stops
the sweep at once with the sweep key and the deck key named.
"""

import hashlib
import itertools
import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from wcsph.deck.load import literal, read_toml, validate
from wcsph.errors import DeckError

Scalar = Any


class _Run(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    numba_threads: int = Field(1, ge=1, le=256, description="threads of each point's solver")
    timeout_s: float | None = Field(None, gt=0, description="stop a point still running after this [s]")
    compare: bool = Field(True, description="score each point against the [reference] of its deck")


class _Cluster(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    workers: int | None = Field(None, ge=1, le=1024, description="local Dask workers [cores // numba_threads]")


class SweepFile(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)
    name: str = Field(pattern=r"^[A-Za-z0-9_.-]+$")
    deck: str
    out: str | None = None
    set: dict[str, Scalar] = Field(default_factory=dict)
    grid: dict[str, list[Scalar]] = Field(default_factory=dict)
    grids: list[dict[str, list[Scalar]]] = Field(default_factory=list)
    cases: list[dict[str, Scalar]] = Field(default_factory=list)
    run: _Run = Field(default_factory=_Run)
    cluster: _Cluster = Field(default_factory=_Cluster)
    report: dict[str, Any] = Field(default_factory=dict, description="for the charts made from the table")


@dataclass
class Point:
    label: str
    overrides: dict  # key path -> value (what distinguishes this point)
    sets: list  # every --set string, the fixed [set] first
    folder: Path
    deck_sha: str = ""  # of the point's whole deck: a point whose deck changed is run again


@dataclass
class Plan:
    name: str
    deck: Path
    out: Path
    points: list
    run: _Run
    cluster: _Cluster
    keys: list = field(default_factory=list)  # override key paths in table order
    report: dict = field(default_factory=dict)


def _short(key, value):
    if isinstance(value, dict):
        value = value.get("kind", "table")
    text = f"{key.split('.')[-1]}={value}"
    return re.sub(r"[^A-Za-z0-9_.=+-]", "", text)


def label_of(overrides):
    """A readable, unique folder name for a point: its short key=value pairs and a hash of them all."""
    digest = hashlib.sha1(repr(sorted(overrides.items())).encode()).hexdigest()[:6]
    body = "_".join(_short(k, v) for k, v in overrides.items())[:120]
    return f"{body}-{digest}" if body else f"base-{digest}"


def load_plan(path, out=None, workers=None, threads=None):
    path = Path(path)
    data = read_toml(path, what="SWEEP")
    try:
        spec = SweepFile.model_validate(data)
    except ValidationError as exc:
        raise DeckError(
            [
                (".".join(map(str, e["loc"])) or "<sweep>", e.get("input"), e["msg"])
                for e in exc.errors(include_url=False)
            ]
        ) from None
    grids = ([spec.grid] if spec.grid else []) + spec.grids
    for i, grid in enumerate(grids):
        for key, values in grid.items():
            if not values:
                raise DeckError(
                    (f"grid.{key}" if grid is spec.grid else f"grids[{i}].{key}", values, "needs at least one value")
                )
    deck_path = (path.parent / spec.deck).resolve()
    if not deck_path.exists():
        raise DeckError(("deck", spec.deck, f"no such deck ({deck_path})"))
    if threads is not None:
        spec.run.numba_threads = threads
    if workers is not None:
        spec.cluster.workers = workers
    out_dir = Path(out) if out else Path(spec.out) if spec.out else Path("runs") / spec.name
    base = read_toml(deck_path)
    fixed = [f"{k}={literal(v)}" for k, v in spec.set.items()]
    keys = []
    for grid in grids:
        keys += [k for k in grid if k not in keys]
    for case in spec.cases:
        keys += [k for k in case if k != "label" and k not in keys]
    points, seen = [], set()
    combos = [dict(zip(g, c)) for g in (grids or [{}]) for c in itertools.product(*g.values())]
    for combo in combos:
        for case in spec.cases or [{}]:
            over = dict(combo)
            over.update({k: v for k, v in case.items() if k != "label"})
            label = label_of(over)
            if case.get("label"):
                label = f"{case['label']}_{label}"
            if label in seen:
                continue
            seen.add(label)
            sets = fixed + [f"{k}={literal(v)}" for k, v in over.items()]
            try:
                deck = validate(_copy(base), sets)
            except DeckError as e:
                raise DeckError([(f"point {label}: {p}", v, a) for p, v, a in e.problems]) from None
            points.append(Point(label, over, sets, out_dir / "points" / label, deck_identity(deck)))
    return Plan(spec.name, deck_path, out_dir, points, spec.run, spec.cluster, keys, spec.report)


def deck_identity(deck):
    """A hash of what a point runs: its deck with the overrides applied.

    Left out: names, comments, variants, and the run-time ``checks`` (they stop a run, they do not
    change one that finishes; ``--rerun-failed`` retries the points they stopped).
    """
    data = deck.model_dump(mode="json", exclude={"name", "description", "variants", "derived", "checks"})
    return hashlib.sha1(json.dumps(data, sort_keys=True).encode()).hexdigest()[:12]


def _copy(data):
    import copy

    return copy.deepcopy(data)


def default_workers(numba_threads):
    return max(1, (os.cpu_count() or 1) // numba_threads)
