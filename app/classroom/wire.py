"""A :class:`~app.web.snapshot.Snapshot` packed for the pipe from a worker to the server.

Pickled as it is, a snapshot is a dataclass of eight small NumPy arrays, and each array costs
its own pickle reduction on both sides; with 30 sessions at 25 Hz that is 750 snapshots a
second through the server's one process. Packed, the arrays travel as one float64 vector and
the scalars and strings as a plain tuple, which pickles in a fraction of the time.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any

import numpy as np

from app.web.snapshot import Snapshot

# Fixed-shape arrays, then the per-body poses (their count travels with the packet).
_FIXED = (("tcp", (3,)), ("r_d", (3,)), ("R_tnb", (3, 3)), ("f_ext", (3,)), ("f_tnb", (3,)),
          ("push", (3,)))  # fmt: skip
_ARRAYS = {name for name, _ in _FIXED} | {"body_xpos", "body_xmat"}
_OTHERS = tuple(f.name for f in fields(Snapshot) if f.name not in _ARRAYS)

Packed = tuple[np.ndarray, int, tuple[Any, ...]]


def pack(snap: Snapshot) -> Packed:
    """(all arrays in one vector, number of bodies, the other fields in order)."""
    parts = [np.ravel(getattr(snap, name)) for name, _ in _FIXED]
    parts += [np.ravel(snap.body_xpos), np.ravel(snap.body_xmat)]
    return np.concatenate(parts), len(snap.body_xpos), tuple(getattr(snap, n) for n in _OTHERS)


def unpack(packed: Packed) -> Snapshot:
    flat, nbody, others = packed
    values: dict[str, Any] = dict(zip(_OTHERS, others, strict=True))
    i = 0
    for name, shape in _FIXED:
        n = int(np.prod(shape))
        values[name] = flat[i : i + n].reshape(shape)
        i += n
    values["body_xpos"] = flat[i : i + 3 * nbody].reshape(nbody, 3)
    i += 3 * nbody
    values["body_xmat"] = flat[i : i + 9 * nbody].reshape(nbody, 3, 3)
    return Snapshot(**values)
