"""What every validation case does first: a fresh run of a deck into its own folder."""
from pathlib import Path


def fresh_run(deck_path, sets, run_dir):
    """Run ``deck_path`` with ``--set`` overrides into an emptied ``run_dir``: (deck, scene, run info)."""
    import wcsph  # noqa: F401
    from wcsph.deck_load import load_deck
    from wcsph.progress import Reporter
    from wcsph.scene import build
    from wcsph.simulation import run

    deck_path, run_dir = Path(deck_path), Path(run_dir)
    deck = load_deck(deck_path, sets)
    scene = build(deck, deck_path.parent)
    run_dir.mkdir(parents=True, exist_ok=True)
    for f in run_dir.glob("*"):
        if f.is_file():
            f.unlink()
    info = run(scene, run_dir, Reporter("plain"))
    return deck, scene, info
