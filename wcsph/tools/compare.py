"""``wcsph compare RUN``: score a finished run against the reference its deck names.

The deck's ``[reference]`` table says what to compare (``kind``):
  surge_front  surge front against an experiment (RMS and max relative error, with and without the best shift)
  solitary     crest height, celerity and profile of a piston-made solitary wave against sech^2
  wave_height  wave heights and periods at a gauge against a regular wavemaker's target
  breaking     breaking point, breaker type and Green's law shoaling of a solitary wave on a beach
  wall_pressure  a wall sensor's impact time, plateau and peak against an experiment, with the goals
The numbers are printed and written to ``RUN/metrics.json`` (atomically).
"""

import json
import warnings
from pathlib import Path

import numpy as np

from wcsph.deck.load import load_deck
from wcsph.errors import MISSING, DeckError, ScoreError
from wcsph.io import atomic
from wcsph.tools.reference import MalformedCSV


def _surge(run_dir, deck, ref):
    from wcsph.tools.reference import read_csv
    from wcsph.tools.validation.surge import nondimensional, score

    _, d = read_csv(run_dir / f"{ref.gauge}.csv")
    T, Z = nondimensional(d["t"], d["x_front"], ref.a, ref.height, g=abs(deck.physics.gravity[1]))
    return score(T, Z, reference=ref.file, z_max=ref.z_max).as_dict()


def _solitary(run_dir, deck, ref, derived):
    from wcsph.tools.validation.solitary import score

    res = score(run_dir, deck, derived)
    return {k: v for k, v in res.items() if not isinstance(v, dict)}


def _wave_height(run_dir, deck, ref):
    from wcsph.tools.validation.flap import score

    res, _ = score(run_dir, deck, gauge=ref.gauge)
    for key in ("H_ratio", "T_ratio"):  # scalars too, for sweep tables: waves 2 and 3, and the worst
        vals = res.get(key, [])
        for i, v in enumerate(vals):
            res[f"{key}_{i + 2}"] = v
        res[f"{key[0]}_error_max"] = max((abs(1 - v) for v in vals), default=float("nan"))
    return res


def _status(run_dir, deck):
    """(status, t reached) from run.json; ("unknown", nan) where it is missing or unreadable."""
    try:
        info = json.loads((run_dir / "run.json").read_text())
        return str(info.get("status", "unknown")), float(info.get("t", float("nan")))
    except (OSError, ValueError, TypeError):
        return "unknown", float("nan")


def compare(run_dir, partial=False):
    """Score the run in ``run_dir``; one that is not ``done`` only with ``partial`` (then metrics.json says
    ``"complete": false`` and the time reached)."""
    run_dir = Path(run_dir)
    deck_file = run_dir / "resolved.toml"
    if not deck_file.exists():
        raise DeckError(("RUN", str(run_dir), "not a wcsph run folder (no resolved.toml)"))
    deck = load_deck(deck_file)
    ref = deck.reference
    if ref is None:
        raise DeckError(("reference", MISSING, "the run's deck names no [reference] to compare with"))
    status, t_reached = _status(run_dir, deck)
    complete = status == "done"
    if not complete and not partial:
        where = (
            "it has no readable run.json"
            if status == "unknown"
            else f"it ended {status} at t = {t_reached:.6g} s of time.t_end = {deck.time.t_end:g} s"
        )
        raise ScoreError(
            f"{run_dir} is not a finished run ({where}): its scores would be of part of the run; "
            'pass --partial to score it anyway (metrics.json then says "complete": false)'
        )
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # empty means of a short run: reported below
            metrics = _score(run_dir, deck, ref)
    except FileNotFoundError as e:
        raise ScoreError(
            f"{run_dir} cannot be scored against its [reference] kind = {ref.kind!r}: "
            f"{Path(e.filename).name if e.filename else e} is missing"
        ) from None
    except MalformedCSV as e:
        raise ScoreError(f"{run_dir} cannot be scored: {e}") from None
    except (ValueError, IndexError, ZeroDivisionError) as e:  # empty or too short records
        how = (
            "it has no readable run.json"
            if status == "unknown"
            else f"it ended ({status}) at t = {t_reached:.4g} s of time.t_end = {deck.time.t_end:g} s"
        )
        raise ScoreError(
            f"{run_dir} cannot be scored against its [reference] kind = {ref.kind!r}: {how}, too "
            f"few data for it ({type(e).__name__}: {e})"
        ) from None
    out = dict(
        reference=ref.model_dump(),
        complete=complete,
        status=status,
        t_reached=t_reached,
        t_end=deck.time.t_end,
        metrics=metrics,
    )
    atomic.write_json(run_dir / "metrics.json", out)
    return out


def _score(run_dir, deck, ref):
    if ref.kind == "surge_front":
        metrics = _surge(run_dir, deck, ref)
    elif ref.kind == "solitary":
        from wcsph.scene.build import derive

        metrics = _solitary(run_dir, deck, ref, derive(deck))
    elif ref.kind == "wall_pressure":
        from wcsph.tools.validation.wall_pressure import score

        metrics = score(run_dir, deck, ref)
    elif ref.kind == "breaking":
        from wcsph.tools.validation.beach import score

        metrics = {k: v for k, v in score(run_dir, deck).items() if not isinstance(v, dict)}
        metrics["plunging"] = int(metrics["breaker"] == "plunging")
        if metrics.get("Hb_over_hb") is not None:
            metrics["Hb_over_hb_vs_grilli"] = metrics["Hb_over_hb"] / metrics["grilli_Hb_over_hb"]
    else:
        metrics = _wave_height(run_dir, deck, ref)
    return metrics
