"""Small validation helpers shared by the path constructors (raise PathError)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from .errors import PathError

FloatArray = npt.NDArray[np.float64]

#: Maximum number of points / waypoints accepted by Polyline and Spline.
MAX_POINTS = 10_000
#: Lengths below this are treated as degenerate [m].
LENGTH_EPS = 1e-9


def readonly(a: FloatArray) -> FloatArray:
    """Return ``a`` with its writeable flag cleared (in place)."""
    a.flags.writeable = False
    return a


def as_float(value: Any, field: str, *, gt: float | None = None, ge: float | None = None) -> float:
    """Validate a finite real number (bool rejected), optionally with bounds."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.number)):
        raise PathError(field, f"must be a number (got {value!r})")
    try:
        x = float(value)
    except (OverflowError, ValueError, TypeError):
        raise PathError(field, f"must be a finite number (got {value!r})") from None
    if not math.isfinite(x):
        raise PathError(field, f"must be a finite number (got {value!r})")
    if gt is not None and not x > gt:
        raise PathError(field, f"must be > {gt:g} (got {value!r})")
    if ge is not None and not x >= ge:
        raise PathError(field, f"must be >= {ge:g} (got {value!r})")
    return x


def as_vec3(value: Any, field: str) -> FloatArray:
    """Validate a finite 3-vector; returns a read-only (3,) float64 array."""
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise PathError(field, "must be a sequence of 3 finite numbers") from None
    if a.shape != (3,):
        raise PathError(field, f"must have shape (3,) (got {a.shape})")
    if not np.all(np.isfinite(a)):
        raise PathError(field, "must contain only finite numbers")
    return readonly(a)


def as_unit3(value: Any, field: str) -> FloatArray:
    """Validate a non-zero finite 3-vector and normalise it; read-only (3,)."""
    a = as_vec3(value, field)
    norm = float(np.linalg.norm(a))
    if norm < 1e-12:
        raise PathError(field, "must be a non-zero vector")
    return readonly(a / norm)


def as_points(value: Any, field: str, *, min_points: int = 2) -> FloatArray:
    """Validate an (N, 3) point list: finite, N in [min_points, MAX_POINTS],
    no two consecutive points closer than LENGTH_EPS. Read-only (N, 3)."""
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)):
        raise PathError(field, "must be a list of [x, y, z] points")
    if len(value) > MAX_POINTS:
        raise PathError(field, f"too many points ({len(value)} > {MAX_POINTS})")
    if len(value) < min_points:
        raise PathError(field, f"needs at least {min_points} points (got {len(value)})")
    try:
        a = np.array(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise PathError(field, "must be a list of [x, y, z] points") from None
    if a.ndim != 2 or a.shape[1] != 3:
        raise PathError(field, f"must have shape (N, 3) (got {a.shape})")
    bad = np.flatnonzero(~np.all(np.isfinite(a), axis=1))
    if bad.size:
        raise PathError(f"{field}[{bad[0]}]", "must contain only finite numbers")
    seg = np.linalg.norm(np.diff(a, axis=0), axis=1)
    short = np.flatnonzero(seg < LENGTH_EPS)
    if short.size:
        i = int(short[0]) + 1
        raise PathError(f"{field}[{i}]", f"coincides with {field}[{i - 1}]")
    return readonly(a)
