"""Reference data shipped in ``decks/reference/``: CSVs whose ``#`` lines carry the provenance."""
import csv
import io
from pathlib import Path

import numpy as np

REFERENCE_DIR = Path(__file__).resolve().parent.parent / "decks" / "reference"


def read_csv(path):
    """(header comment lines, {column: float array}) of a reference CSV."""
    path = Path(path)
    if not path.is_absolute() and not path.exists():
        path = REFERENCE_DIR / path
    comments, rows = [], []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            comments.append(line[1:].strip())
        elif line.strip():
            rows.append(line)
    reader = csv.reader(io.StringIO("\n".join(rows)))
    header = next(reader)
    data = np.array([[float(v) if v.strip() else np.nan for v in r] for r in reader], dtype=float)
    return comments, {name: data[:, i] for i, name in enumerate(header)}
