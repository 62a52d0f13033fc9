"""Straight line segment from ``start`` to ``end``."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validate import LENGTH_EPS, FloatArray, as_vec3, readonly
from .base import Path, clamp_s, clamp_s_array
from .errors import PathError
from .frames import reference_normal


class Line(Path):
    """r(s) = start + s (end - start), s ∈ [0, 1]; L = ‖end - start‖ [m].

    Curvature is zero everywhere, so the frame is the (trivially constant)
    rotation-minimising frame: t = unit(end - start), n = the component of
    world -z perpendicular to t (world +x if t ∥ z), b = t x n.
    """

    kind = "line"

    def __init__(self, start: Any, end: Any, *, name: str | None = None) -> None:
        self.start = as_vec3(start, "start")  # (3,) [m]
        self.end = as_vec3(end, "end")  # (3,) [m]
        delta = self.end - self.start
        self._length = float(np.linalg.norm(delta))
        if self._length < LENGTH_EPS:
            raise PathError("end", "must differ from start (zero-length line)")
        self.name = self.kind if name is None else str(name)
        t = readonly(delta / self._length)
        n = readonly(reference_normal(t))
        self._t = t
        self._delta = readonly(delta)
        self._R = readonly(np.column_stack((t, n, np.cross(t, n))))  # (3, 3)
        self._sx, self._sy, self._sz = (float(v) for v in self.start)
        self._dx, self._dy, self._dz = (float(v) for v in delta)
        self._freeze()

    @property
    def length(self) -> float:
        return self._length

    def position(self, s: float) -> FloatArray:
        s = clamp_s(s)
        return np.array((self._sx + s * self._dx, self._sy + s * self._dy, self._sz + s * self._dz))

    def tangent(self, s: float) -> FloatArray:
        clamp_s(s)
        return self._t.copy()

    def frame_at(self, s: float) -> tuple[FloatArray, FloatArray]:
        s = clamp_s(s)
        r = np.array((self._sx + s * self._dx, self._sy + s * self._dy, self._sz + s * self._dz))
        return r, self._R.copy()

    def frame_into(self, s: float, r_out: FloatArray, R_out: FloatArray) -> None:
        s = clamp_s(s)
        r_out[0] = self._sx + s * self._dx
        r_out[1] = self._sy + s * self._dy
        r_out[2] = self._sz + s * self._dz
        R_out[:] = self._R

    def curvature(self, s: float) -> float:
        clamp_s(s)
        return 0.0

    def positions(self, s: Any) -> FloatArray:
        s = clamp_s_array(s)
        return self.start + s[:, None] * self._delta

    def frames(self, s: Any) -> FloatArray:
        s = clamp_s_array(s)
        return np.broadcast_to(self._R, (s.size, 3, 3)).copy()

    def _derivatives(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        r = self.start + s[:, None] * self._delta
        r1 = np.broadcast_to(self._delta, r.shape)
        return r, r1, np.zeros_like(r)

    def _coarse_s(self) -> FloatArray:
        return np.linspace(0.0, 1.0, 3)

    def _params(self) -> dict[str, Any]:
        return {"start": self.start.tolist(), "end": self.end.tolist()}
