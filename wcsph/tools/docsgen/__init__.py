"""The pages of the docs site that are generated from the code and the committed data.

``python -m wcsph.tools.docsgen`` (run by ``make docs`` before ``mkdocs build --strict``) writes the deck reference
from the pydantic model's JSON Schema, the command-line reference from click, the performance page from
``docs/performance/*.json``, the validation report from ``docs/validation/*.json``, copies CHANGELOG.md into
the site, and renders the README's headline table.  Nothing here changes a run's results (``NOT_SOLVER``).
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
DOCS = ROOT / "docs"
