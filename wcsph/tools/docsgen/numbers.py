"""Numbers quoted in the docs, read from the committed data at build time.

A hand-written page quotes a measured number as ``{{ n:FILE:KEY.PATH:FORMAT }}``: FILE is a JSON file under
``docs/`` (``validation/pareto_dam_break.json``), KEY.PATH the keys and list indices down to the value
(``cheapest_meeting_requirement.errors.m_rms``, ``ensemble.0.cfl``), FORMAT a Python format spec (``.1%``,
``.2f``; ``%`` is written with a space before it, as the docs do). ``{{ headline_table }}`` is the table of
headline results that the README carries too, ``{{ decks_table }}`` every deck in ``decks/`` with its own
description, ``{{ make_targets }}`` the Makefile's targets with their comments.  The MkDocs hook
(``wcsph/tools/docsgen/mkdocs_hooks.py``) expands them on every page; a placeholder that does not resolve fails the
build.
"""

import json
import re

from wcsph.tools.docsgen import DOCS

PLACEHOLDER = re.compile(r"\{\{\s*(n:[^}]+?|headline_table|decks_table|make_targets)\s*\}\}")


class MissingNumber(LookupError):
    pass


def lookup(file, path):
    target = DOCS / file
    if not target.exists():
        raise MissingNumber(f"{file}: no such data file under docs/")
    value = json.loads(target.read_text())
    for part in path.split("."):
        try:
            value = value[int(part)] if isinstance(value, list) else value[part]
        except (KeyError, IndexError, ValueError, TypeError) as e:
            raise MissingNumber(f"{file}: no {path!r} (stopped at {part!r})") from e
    return value


def fmt(value, spec):
    if spec.endswith("%"):
        return format(value, spec)[:-1] + " %"
    return format(value, spec) if spec else str(value)


def number(token):
    """'n:FILE:PATH:SPEC' -> the formatted value."""
    _, file, path, *spec = token.split(":")
    return fmt(lookup(file.strip(), path.strip()), spec[0].strip() if spec else "")


def expand(markdown):
    def sub(m):
        token = m.group(1)
        if token == "headline_table":
            from wcsph.tools.docsgen.headline import table

            return table(links=False)
        if token == "decks_table":
            return decks_table()
        if token == "make_targets":
            return make_targets()
        return number(token)

    return PLACEHOLDER.sub(sub, markdown)


def decks_table():
    """Every deck in ``decks/`` with its own ``description`` and variants: the list cannot miss a new deck."""
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib

    rows = ["| deck | what | variants |", "|---|---|---|"]
    for path in sorted((DOCS.parent / "decks").glob("*.toml")):
        d = tomllib.loads(path.read_text())
        variants = ", ".join(f"`--variant {v}`" for v in d.get("variants", {})) or "-"
        rows.append(f"| `decks/{path.name}` | {d.get('description', '').replace('|', '/')} | {variants} |")
    return "\n".join(rows)


def make_targets():
    """The Makefile's targets with the ``##`` comment above each, as a table: the Makefile is the source."""
    rows = ["| target | what it does |", "|---|---|"]
    notes = []
    for line in (DOCS.parent / "Makefile").read_text().splitlines():
        if line.startswith("## "):
            notes.append(line[3:].strip())
            continue
        m = re.match(r"^([a-z][\w-]*):(?!=)", line)
        if m and notes:
            text = " ".join(notes).replace("|", "/").replace("<", "&lt;")
            rows.append(f"| `make {m.group(1)}` | {text} |")
        if not line.startswith("#") and not re.match(r"^[A-Z_]+\s*\?=", line):  # a knob's default keeps them
            notes = []
    return "\n".join(rows)


def placeholders(markdown):
    return [m.group(1) for m in PLACEHOLDER.finditer(markdown)]
