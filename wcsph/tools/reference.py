"""Reference data shipped in ``decks/reference/``: CSVs whose ``#`` lines carry the provenance."""

import csv
import io
from pathlib import Path

import numpy as np

REFERENCE_DIR = Path(__file__).resolve().parents[2] / "decks" / "reference"


def _bad(fields, n):
    try:
        return len(fields) != n or not all(float(v) or True for v in fields if v.strip())
    except ValueError:
        return True


class MalformedCSV(ValueError):
    """A CSV whose rows do not parse: the message names the file and the line."""


def read_csv(path):
    """(header comment lines, {column: float array}) of a reference or gauge CSV; a row that is not numbers,
    or has another number of fields than the header, raises MalformedCSV naming the file and the line."""
    path = Path(path)
    if not path.is_absolute() and not path.exists():
        path = REFERENCE_DIR / path
    comments, rows = [], []
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    for number, line in enumerate(lines, 1):
        if line.startswith("#"):
            comments.append(line[1:].strip())
        elif line.strip():
            rows.append((number, line))
    if not rows:
        raise MalformedCSV(f"{path}: no header row")
    header = next(csv.reader(io.StringIO(rows[0][1])))
    data = []
    for number, line in rows[1:]:
        fields = next(csv.reader(io.StringIO(line)))
        if number == len(lines) and not text.endswith("\n") and _bad(fields, len(header)):
            break  # the line a killed run was writing: not a malformed file
        if len(fields) != len(header):
            raise MalformedCSV(
                f"{path} line {number}: {len(fields)} fields where the header "
                f"({', '.join(header)}) has {len(header)}: {line[:60]!r}"
            )
        try:
            data.append([float(v) if v.strip() else np.nan for v in fields])
        except ValueError:
            raise MalformedCSV(f"{path} line {number}: not numbers: {line[:60]!r}") from None
    data = np.array(data, dtype=float).reshape(len(data), len(header))
    return comments, {name: data[:, i] for i, name in enumerate(header)}
