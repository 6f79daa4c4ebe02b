"""``wcsph compare RUN``: score a finished run against the reference its deck names.

The deck's ``[reference]`` table says what to compare (``kind``):
  surge_front  surge front against an experiment (RMS and max relative error, with and without the best shift)
  solitary     crest height, celerity and profile of a piston-made solitary wave against sech^2
  wave_height  wave heights and periods at a gauge against a regular wavemaker's target
  breaking     breaking point, breaker type and Green's law shoaling of a solitary wave on a beach
The numbers are printed and written to ``RUN/metrics.json`` (atomically).
"""
import json
import warnings
from pathlib import Path

import numpy as np

from wcsph.deck_load import load_deck
from wcsph.errors import MISSING, DeckError, ScoreError
from wcsph.io import atomic


def _surge(run_dir, deck, ref):
    from wcsph.reference import read_csv
    from wcsph.validation.surge import nondimensional, score

    _, d = read_csv(run_dir / f"{ref.gauge}.csv")
    T, Z = nondimensional(d["t"], d["x_front"], ref.a, ref.height, g=abs(deck.physics.gravity[1]))
    return score(T, Z, reference=ref.file, z_max=ref.z_max).as_dict()


def _solitary(run_dir, deck, ref, derived):
    from wcsph.validation.solitary import score

    res = score(run_dir, deck, derived)
    return {k: v for k, v in res.items() if not isinstance(v, dict)}


def _wave_height(run_dir, deck, ref):
    from wcsph.validation.flap import score

    res, _ = score(run_dir, deck, gauge=ref.gauge)
    for key in ("H_ratio", "T_ratio"):  # scalars too, for sweep tables: waves 2 and 3, and the worst
        vals = res.get(key, [])
        for i, v in enumerate(vals):
            res[f"{key}_{i + 2}"] = v
        res[f"{key[0]}_error_max"] = max((abs(1 - v) for v in vals), default=float("nan"))
    return res


def compare(run_dir):
    run_dir = Path(run_dir)
    deck_file = run_dir / "resolved.toml"
    if not deck_file.exists():
        raise DeckError(("RUN", str(run_dir), "not a wcsph run folder (no resolved.toml)"))
    deck = load_deck(deck_file)
    ref = deck.reference
    if ref is None:
        raise DeckError(("reference", MISSING, "the run's deck names no [reference] to compare with"))
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # empty means of a short run: reported below
            metrics = _score(run_dir, deck, ref)
    except FileNotFoundError as e:
        raise ScoreError(f"{run_dir} cannot be scored against its [reference] kind = {ref.kind!r}: "
                         f"{Path(e.filename).name if e.filename else e} is missing") from None
    except (ValueError, IndexError, ZeroDivisionError) as e:  # empty or too short records
        try:
            info = json.loads((run_dir / "run.json").read_text())
            how = f"it ended ({info.get('status')}) at t = {info.get('t', float('nan')):.4g} s of time.t_end = {deck.time.t_end:g} s"
        except (OSError, ValueError):
            how = "it has no readable run.json"
        raise ScoreError(f"{run_dir} cannot be scored against its [reference] kind = {ref.kind!r}: {how}, too "
                         f"few data for it ({type(e).__name__}: {e})") from None
    out = dict(reference=ref.model_dump(), metrics=metrics)
    atomic.write_json(run_dir / "metrics.json", out)
    return out


def _score(run_dir, deck, ref):
    if ref.kind == "surge_front":
        metrics = _surge(run_dir, deck, ref)
    elif ref.kind == "solitary":
        from wcsph.scene import derive

        metrics = _solitary(run_dir, deck, ref, derive(deck))
    elif ref.kind == "breaking":
        from wcsph.validation.beach import score

        metrics = {k: v for k, v in score(run_dir, deck).items() if not isinstance(v, dict)}
        metrics["plunging"] = int(metrics["breaker"] == "plunging")
        if metrics.get("Hb_over_hb") is not None:
            metrics["Hb_over_hb_vs_grilli"] = metrics["Hb_over_hb"] / metrics["grilli_Hb_over_hb"]
    else:
        metrics = _wave_height(run_dir, deck, ref)
    return metrics
