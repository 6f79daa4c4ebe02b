"""``docs/reference/deck.md``: every deck key, from the deck model's JSON Schema (the one ``wcsph schema`` prints).

One section per TOML table (one per ``kind`` where a table is a choice of kinds), one row per key: its type,
default, bounds and description, all read from the schema, so the reference cannot drift from the model.
"""

import json

from wcsph.tools.docsgen import DOCS

OUT = DOCS / "reference" / "deck.md"


def schema():
    from wcsph.deck.model import Deck

    return Deck.model_json_schema()


class _Walker:
    def __init__(self, sch):
        self.defs = sch.get("$defs", {})
        self.sections = []  # (path, kind or None, description, rows)

    def resolve(self, node):
        while "$ref" in node:
            node = {**self.defs[node["$ref"].rsplit("/", 1)[-1]], **{k: v for k, v in node.items() if k != "$ref"}}
        return node

    def shape(self, node):
        """('table', def) | ('tables', [defs]) | ('array', shape) | ('scalar', node), and nullable."""
        nullable = False
        if "anyOf" in node:
            opts = [o for o in node["anyOf"] if o.get("type") != "null"]
            nullable = len(opts) < len(node["anyOf"])
            if len(opts) == 1:
                inner, _ = self.shape({**opts[0], **{k: v for k, v in node.items() if k != "anyOf"}})
                return inner, nullable
        if "oneOf" in node:
            return ("tables", [self.resolve(o) for o in node["oneOf"]]), nullable
        if "$ref" in node:
            d = self.resolve(node)
            if d.get("type") == "object" and "properties" in d:
                return ("table", d), nullable
        if node.get("type") == "array" and isinstance(node.get("items"), dict):
            inner, _ = self.shape(node["items"])
            if inner[0] in ("table", "tables"):
                return ("array", inner), nullable
        return ("scalar", node), nullable

    def table(self, path, d, kind=None):
        rows = []
        self.sections.append((path, kind, d.get("description", ""), rows))
        required = set(d.get("required", []))
        for key, prop in d["properties"].items():
            full = f"{path}.{key}" if path else key
            (what, inner), nullable = self.shape(prop)
            if what == "table":
                rows.append(
                    (
                        full,
                        "table" + (", optional" if nullable else ""),
                        _default(prop, key in required),
                        "",
                        inner.get("description", "") or prop.get("description", ""),
                        _anchor(full),
                    )
                )
                self.table(full, inner)
            elif what == "tables" or (what == "array" and inner[0] == "tables"):
                arr = what == "array"
                defs = inner[1] if arr else inner
                kinds = ", ".join(f"`{_kind(x)}`" for x in defs)
                p = full + "[]" if arr else full
                rows.append(
                    (
                        full,
                        ("array of tables" if arr else "table")
                        + f", kind = {kinds}"
                        + (", optional" if nullable else ""),
                        _default(prop, key in required),
                        _bounds(prop),
                        prop.get("description", ""),
                        _anchor(p, _kind(defs[0])),
                    )
                )
                for x in defs:
                    self.table(p, x, _kind(x))
            elif what == "array":
                p = full + "[]"
                rows.append(
                    (
                        full,
                        "array of tables",
                        _default(prop, key in required),
                        _bounds(prop),
                        prop.get("description", "") or inner[1].get("description", ""),
                        _anchor(p),
                    )
                )
                self.table(p, inner[1])
            else:
                text = prop.get("description", "")
                if not text and key == "kind":
                    text = (
                        "selects this form of the table"
                        if "const" in inner
                        else "which model; [Theory](../theory.md) has its equations"
                    )
                rows.append(
                    (
                        full,
                        _type(inner) + (", optional" if nullable else ""),
                        _default(prop, key in required),
                        _bounds(inner),
                        text,
                        None,
                    )
                )


def _kind(d):
    k = d.get("properties", {}).get("kind", {})
    return k.get("const") or (k.get("enum") or ["?"])[0]


def _anchor(path, kind=None):
    if not path:
        return "t-top"
    return (
        "t-"
        + path.replace(".", "-").replace("[]", "").replace("_", "-")
        + (f"-{kind}".replace("_", "-") if kind else "")
    )


def _type(node):
    if "const" in node:
        return f'"{node["const"]}"'
    if "enum" in node:
        return "one of " + ", ".join(f'"{v}"' for v in node["enum"])
    t = node.get("type")
    if t == "array":
        n = (node.get("minItems"), node.get("maxItems"))
        item = node.get("items", {})
        it = _type(item) if item else "value"
        return f"array of {n[0]} {it}" if n[0] == n[1] and n[0] else f"array of {it}"
    if t == "object":
        return "table of overrides" if node.get("additionalProperties") else "table"
    if isinstance(t, list):
        return " or ".join(t)
    if "anyOf" in node:
        return " or ".join(_type(o) for o in node["anyOf"])
    return {"number": "float", "integer": "integer", "string": "string", "boolean": "boolean"}.get(t, t or "any")


def _default(prop, required):
    if required:
        return "required"
    if "default" not in prop:
        return ""
    v = prop["default"]
    if isinstance(v, dict) and v:
        return "see below"
    return "none" if v is None else f"`{json.dumps(v)}`"


_BOUND = (
    ("minimum", ">= {}"),
    ("exclusiveMinimum", "> {}"),
    ("maximum", "<= {}"),
    ("exclusiveMaximum", "< {}"),
    ("minLength", "length >= {}"),
    ("maxLength", "length <= {}"),
    ("pattern", "matches `{}`"),
)


def _bounds(node):
    out = [f.format(node[k]) for k, f in _BOUND if k in node]
    if node.get("type") == "array":
        lo, hi = node.get("minItems"), node.get("maxItems")
        if lo is not None and lo != hi:
            out.append(f"{lo} or more entries")
        if hi is not None and lo != hi:
            out.append(f"{hi} or fewer entries")
        item = node.get("items", {})
        if isinstance(item, dict):
            out += [f"each {b}" for b in (f.format(item[k]) for k, f in _BOUND if k in item)]
    return ", ".join(out)


def _cell(text):
    """Text for a table cell: pipes escaped everywhere; outside `code`, brackets (not links) and angle brackets
    (not HTML) too."""
    parts = " ".join(str(text).split()).split("`")
    for i in range(0, len(parts), 2):
        parts[i] = parts[i].replace("[", "\\[").replace("]", "\\]").replace("<", "&lt;")
    return "`".join(parts).replace("|", "\\|")


def sections(sch=None):
    """[(table path, kind or None, description, rows)] in the order a reader meets them."""
    sch = sch or schema()
    w = _Walker(sch)
    w.table("", sch)
    return w.sections


def render(sch=None):
    sch = sch or schema()
    out = [
        "# Deck reference",
        "",
        "Generated from the deck model (`wcsph/deck/model.py`, `deck_physics.py`) by "
        "`python -m wcsph.tools.docsgen`: the "
        "same JSON Schema that `wcsph schema` prints and that editors use. Every key, its type, default, "
        "bounds and description. Units are SI. A key's full path is what `--set` and `[variants]` take "
        "(`fluid[0].x` for the first `[[fluid]]` block). Unknown keys are errors. The guide "
        "[A deck, key by key](../guide/decks.md) walks through a shipped deck.",
        "",
    ]
    for path, kind, desc, rows in sections(sch):
        name = path.replace("[]", "") or "top level"
        arr = path.endswith("[]")
        head = (f"[[{name}]]" if arr else f"[{name}]") if path else "Top level"
        title = f"`{head}`" + (f' kind = "{kind}"' if kind else "")
        anchor = _anchor(path, kind)
        out += [f"## {title} {{#{anchor}}}", ""]
        if desc:
            out += [_cell(desc), ""]
        out += ["| key | type | default | bounds | description |", "|---|---|---|---|---|"]
        for full, typ, default, bounds, text, link in rows:
            key = f"[`{full}`](#{link})" if link else f"`{full}`"
            out.append(f"| {key} | {_cell(typ)} | {_cell(default)} | {_cell(bounds)} | {_cell(text) or '-'} |")
        out.append("")
    return "\n".join(out)


def write(path=OUT):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render())
    return path
