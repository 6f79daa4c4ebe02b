"""What a resumed run compares: the checkpointed ``resolved.toml`` against the deck's, key by key, and which keys
may differ (``time.t_end``, ``time.max_steps``)."""

from pathlib import Path

import tomli_w

from wcsph.scene.build import resolved

#: deck keys a resumed run may change
RESUMABLE = {("time", "t_end"), ("time", "max_steps"), ("derived", "steps_estimate")}
#: where resolved.toml holds a wavemaker's motion file (absolute since 2026-12-18)
MOTION_FILE = {("wavemaker", "path"), ("derived", "wavemaker", "file")}


def resolved_text(scene):
    return tomli_w.dumps(resolved(scene.deck, scene.derived))


_NO_DEFAULT = object()


def _default(deck, path):
    """The schema's default for the deck key at ``path``, or _NO_DEFAULT (required, in a list, or derived)."""
    from pydantic import BaseModel

    obj = deck
    for key in path[:-1]:
        obj = getattr(obj, key, None)
    field = type(obj).model_fields.get(path[-1]) if isinstance(obj, BaseModel) else None
    return _NO_DEFAULT if field is None or field.is_required() else field.get_default(call_default_factory=True)


def differences(a, b, path=(), deck=None):
    """(key, checkpointed, now) of each resolved-deck value that differs.  A key the checkpoint lacks (a
    later version added it) is no difference when it holds its default, which is how the older run behaved."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            yield from differences(a.get(k), b.get(k), path + (k,), deck)
    elif a is None and deck is not None and b == _default(deck, path):
        return
    elif (
        path in MOTION_FILE and isinstance(a, str) and not Path(a).is_absolute() and Path(a).name == Path(b or "").name
    ):
        return  # a checkpoint from before 2026-12-18 kept the motion file's path as given, relative to where it ran
    elif a != b and path[-2:] not in RESUMABLE and path not in RESUMABLE:
        yield ".".join(map(str, path)), a, b
