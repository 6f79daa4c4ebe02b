"""Checkpoint files: the whole state of a run in one ``.npz``, written atomically.

Arrays: every persistent particle field (in the solver's cell order) and the
positions at the last neighbour-list build, so that a resumed run rebuilds the
very same list and continues bit for bit.  ``meta`` (JSON) holds the solver's
scalars (step, time, dt, Verlet-list bookkeeping, counters), the driver's
schedule (frames written, next frame and gauge times, the collection entries)
and the resolved deck the run was made from.
"""

import json

import numpy as np

from wcsph.io.atomic import replace_atomic

NAME = "checkpoint.npz"
FORMAT = 1


def write(path, arrays, meta):
    meta = dict(meta, format=FORMAT)
    blob = np.frombuffer(json.dumps(meta).encode("utf-8"), dtype=np.uint8)

    def _w(tmp):
        with open(tmp, "wb") as f:
            np.savez(f, _meta=blob, **arrays)

    replace_atomic(path, _w)


def read(path):
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(bytes(z["_meta"]).decode("utf-8"))
        arrays = {k: z[k].copy() for k in z.files if k != "_meta"}
    if meta.get("format") != FORMAT:
        raise ValueError(f"{path}: checkpoint format {meta.get('format')} is not {FORMAT}")
    return arrays, meta
