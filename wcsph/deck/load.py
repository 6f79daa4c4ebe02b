"""Read a TOML deck, apply ``--set key.path=value`` overrides, validate.

Every failure becomes a :class:`DeckError` whose lines name the key path, the
value and what is allowed, with the nearest valid key for a misspelling.
Override values are parsed as TOML literals (``0.002``, ``true``,
``"mls"``, ``[0.0, 1.0]``); a bare word is taken as a string.  Nothing is
ever evaluated as code.
"""

import difflib
import re
import types
import typing
from pathlib import Path

import tomli_w
from pydantic import BaseModel, ValidationError

from wcsph.deck.model import Deck
from wcsph.errors import MISSING, DeckError

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

_KEY = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_-]*(\[\d+\])?$")
#: the names gauges get when the deck gives none (deck.py), for ``gauges.NAME.key``
_DEFAULT_NAMES = {"surge_front": "surge_front", "crest": "crest", "runup": "runup"}


def parse_value(text):
    """A TOML literal, or the bare text as a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _tokens(path):
    out = []
    for part in path.split("."):
        if not _KEY.match(part):
            raise DeckError((path, MISSING, "an override key must look like table.key, list[0].key or gauges.NAME.key"))
        m = re.match(r"^([\w-]+)\[(\d+)\]$", part)
        if m:
            out += [m.group(1), int(m.group(2))]
        else:
            out.append(part)
    return out


def _by_name(items, name, path, value):
    """The entry of a list of tables whose ``name`` is ``name`` (a gauge), or a DeckError listing the names."""
    names = [(e.get("name") or _DEFAULT_NAMES.get(e.get("kind"))) if isinstance(e, dict) else None for e in items]
    if name in names:
        return names.index(name)
    known = ", ".join(str(n) for n in names if n) or "none"
    raise DeckError(
        (
            path,
            value,
            f"no entry named '{name}' in this list (its names: {known}); entries are "
            "addressed by name (gauges.NAME.key) or index (list[0].key)",
        )
    )


def _merge(old, new):
    """An inline table set over a table: the keys it names are set (tables within merged the same way), the
    others kept; a table whose ``kind`` changes is replaced whole (its other keys belong to the old kind)."""
    if not (isinstance(old, dict) and isinstance(new, dict)) or ("kind" in new and new["kind"] != old.get("kind")):
        return new
    out = dict(old)
    for k, v in new.items():
        out[k] = _merge(old[k], v) if k in old else v
    return out


def apply_override(data, path, value):
    """Set ``data[a][b]...`` = value for the dotted ``path``, creating tables as needed; a table value is
    merged into the table there (``_merge``)."""
    toks = _tokens(path)
    node = data
    for i, tok in enumerate(toks[:-1]):
        nxt = toks[i + 1]
        if isinstance(node, list) and isinstance(tok, str):
            tok = _by_name(node, tok, path, value)
        if isinstance(tok, int):
            if not isinstance(node, list) or tok >= len(node):
                raise DeckError((path, value, f"index {tok} does not exist in the deck"))
            node = node[tok]
            continue
        if not isinstance(node, dict):
            raise DeckError((path, value, f"'{tok}' is not inside a table"))
        if tok not in node:
            node[tok] = [] if isinstance(nxt, int) else {}
        node = node[tok]
    last = toks[-1]
    if isinstance(node, list) and isinstance(last, str):
        last = _by_name(node, last, path, value)
    if isinstance(last, int):
        if not isinstance(node, list) or last >= len(node):
            raise DeckError((path, value, f"index {last} does not exist in the deck"))
        node[last] = _merge(node[last], value)
    elif isinstance(node, dict):
        node[last] = _merge(node[last], value) if last in node else value
    else:
        raise DeckError((path, value, f"'{last}' is not inside a table"))


def read_toml(path, what="DECK"):
    """The TOML file at ``path`` as a dict; errors name it as the command line's ``what`` (DECK, SWEEP)."""
    path = Path(path)
    noun = what.lower()
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DeckError((what, str(path), f"{noun} file not found")) from None
    except (OSError, UnicodeDecodeError) as e:
        raise DeckError((what, str(path), f"cannot read the {noun} file: {e}")) from None
    text = text[1:] if text.startswith("\ufeff") else text  # a UTF-8 byte-order mark (Windows editors): not TOML's
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise DeckError((what, str(path), f"not valid TOML: {e}")) from None


def literal(value):
    """A value as the TOML literal an override parses back to (tables inline)."""
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{_bare(k)} = {literal(v)}" for k, v in value.items()) + " }"
    return tomli_w.dumps({"v": value}).strip()[len("v = ") :]


def _bare(key):
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else literal(str(key))


def variant_overrides(data, variant):
    """The ``[variants.NAME]`` table of a deck as override strings."""
    table = data.get("variants", {}) if isinstance(data.get("variants", {}), dict) else {}
    if variant not in table or not isinstance(table[variant], dict):
        allowed = ", ".join(sorted(table)) or "none: the deck has no [variants]"
        raise DeckError(("--variant", variant, f"no such variant in the deck; its variants: {allowed}"))
    return [f"{k}={literal(v)}" for k, v in table[variant].items()]


def load_deck(path, overrides=(), variant=None):
    """Deck from a TOML file with a variant's and then ``key.path=value`` overrides applied."""
    data = read_toml(path)
    if not variant:
        return validate(data, overrides)
    sets = variant_overrides(data, variant)
    try:
        return validate(data, sets + list(overrides))
    except DeckError as e:  # name the variant where its own keys are the trouble
        keys = tuple(item.split("=", 1)[0] for item in sets)
        raise DeckError(
            [
                (
                    k,
                    v,
                    f"{a} (from --variant {variant}: the deck's [variants.{variant}])"
                    if str(k).startswith(keys)
                    else a,
                )
                for k, v, a in e.problems
            ]
        ) from None


def variant_decks(path, overrides=()):
    """{name: Deck} of every ``[variants]`` entry (then ``overrides``) of the deck at ``path``; a DeckError
    names the variant of each problem."""
    import copy

    data = read_toml(path)
    table = data.get("variants", {})
    decks, problems = {}, []
    for name in sorted(table) if isinstance(table, dict) else []:
        try:
            decks[name] = validate(copy.deepcopy(data), variant_overrides(data, name) + list(overrides))
        except DeckError as e:
            problems += [(f"variants.{name}: {k}", v, a) for k, v, a in e.problems]
    if problems:
        raise DeckError(problems)
    return decks


def validate(data, overrides=()):
    kinds = []  # tables whose kind an override switched: their other keys may belong to the former kind
    for item in overrides:
        if "=" not in item:
            raise DeckError((item, MISSING, "--set takes key.path=value"))
        key, text = item.split("=", 1)
        key = key.strip()
        if key.split(".")[0] == "derived":
            raise DeckError(
                (
                    key,
                    text.strip(),
                    "[derived] is what wcsph computes and writes into resolved.toml; "
                    "it is ignored on load: set the deck key it comes from (c0: physics.eos.coef)",
                )
            )
        apply_override(data, key, parse_value(text.strip()))
        if key.endswith(".kind"):
            kinds.append((key[: -len(".kind")], text.strip()))
    try:
        return Deck.model_validate(data)
    except ValidationError as exc:
        problems = _problems(exc)
        for i, (path, value, msg) in enumerate(problems):
            table, kind = next(((t, k) for t, k in kinds if path.startswith(t + ".")), (None, None))
            if table is not None and msg.startswith("unknown key"):
                problems[i] = (
                    path,
                    value,
                    msg + f"; --set {table}.kind keeps the table's other keys: to switch "
                    f"kind, set the whole table, e.g. --set '{table}={{kind = {literal(parse_value(kind))}}}'",
                )
        raise DeckError(problems) from None


# --- error rendering ---------------------------------------------------------------------------
#: a union as typing.Union[A, B] and as A | B (types.UnionType before Python 3.14; the model uses the latter)
_UNIONS = (typing.Union, types.UnionType)


def _unwrap(tp):
    """Strip Annotated/Optional; return (origin, args)."""
    while typing.get_origin(tp) is typing.Annotated:
        tp = typing.get_args(tp)[0]
    return tp


def _members(tp):
    tp = _unwrap(tp)
    if typing.get_origin(tp) in _UNIONS:
        return [m for a in typing.get_args(tp) for m in _members(a)]
    return [tp]


def _walk(loc):
    """Follow ``loc`` through the schema; return (clean path, model at the end or None, tags)."""
    node = Deck
    parts = []
    i = 0
    while i < len(loc):
        tok = loc[i]
        i += 1
        members = _members(node) if node is not None else []
        if isinstance(tok, int):
            parts.append(f"[{tok}]")
            inner = None
            for m in members:
                if typing.get_origin(m) is list:
                    inner = typing.get_args(m)[0]
            node = inner
            continue
        models = [m for m in members if isinstance(m, type) and issubclass(m, BaseModel)]
        tagged = [
            m
            for m in models
            if "kind" in m.model_fields and tok in typing.get_args(_unwrap(m.model_fields["kind"].annotation))
        ]
        if len(models) > 1 and tagged:  # a discriminator tag in the loc, not a key
            node = tagged[0]
            continue
        model = models[0] if models else None
        parts.append(("." if parts else "") + str(tok))
        node = model.model_fields[tok].annotation if model is not None and tok in model.model_fields else None
    models = [m for m in _members(node)] if node is not None else []
    models = [m for m in models if isinstance(m, type) and issubclass(m, BaseModel)]
    parent = None
    return "".join(parts), (models[0] if len(models) == 1 else parent)


def _tags(loc):
    """The kinds the schema allows at ``loc`` (a discriminated union), as pydantic lists them."""
    node = Deck
    for tok in loc:
        members = _members(node)
        if isinstance(tok, int):
            node = next((typing.get_args(m)[0] for m in members if typing.get_origin(m) is list), None)
            continue
        model = next(
            (m for m in members if isinstance(m, type) and issubclass(m, BaseModel) and tok in m.model_fields), None
        )
        node = model.model_fields[tok].annotation if model is not None else None
        if node is None:
            return ""
    kinds = [
        a
        for m in _members(node)
        if isinstance(m, type) and issubclass(m, BaseModel) and "kind" in m.model_fields
        for a in typing.get_args(_unwrap(m.model_fields["kind"].annotation))
    ]
    return ", ".join(repr(k) for k in kinds)


def _parent_model(loc):
    _, model = _walk(loc[:-1])
    return model


def _problems(exc):
    out = []
    for err in exc.errors(include_url=False):
        loc = err["loc"]
        path, _ = _walk(loc)
        kind = err["type"]
        value = err.get("input", MISSING)
        if kind == "extra_forbidden":
            parent = _parent_model(loc)
            allowed = sorted(parent.model_fields) if parent else []
            hint = difflib.get_close_matches(str(loc[-1]), allowed, n=1, cutoff=0.6)
            msg = "unknown key"
            if hint:
                msg += f" (did you mean '{hint[0]}'?)"
            if allowed:
                msg += f"; allowed here: {', '.join(allowed)}"
            out.append((path, value, msg))
        elif kind == "missing":
            out.append((path, MISSING, "required key is missing"))
        elif kind in ("union_tag_invalid", "union_tag_not_found"):
            ctx = err.get("ctx", {})
            tags = ctx.get("expected_tags", "") or _tags(loc)
            tag = ctx.get("tag", value if not isinstance(value, dict) else value.get("kind", MISSING))
            out.append((path + ".kind", tag, f"kind must be one of {tags}"))
        elif kind == "string_pattern_mismatch":
            out.append(
                (
                    path,
                    value,
                    "must be a file name: letters, digits, '.', '_' and '-', starting with a letter "
                    "or digit (it names the run's folder or a gauge's CSV)",
                )
            )
        elif kind == "literal_error":
            out.append((path, value, f"must be one of {err.get('ctx', {}).get('expected', '')}"))
        else:
            out.append((path, value, err["msg"][0].lower() + err["msg"][1:]))
    return out
