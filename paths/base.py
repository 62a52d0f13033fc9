"""Abstract base class :class:`Path` and the shared closest-point search.

Conventions: positions in metres, s is the normalised arc length in [0, 1]
(values outside are clamped; NaN raises ValueError). Derivatives are taken
with respect to s, so ‖dr/ds‖ = L (the path length).
"""

from __future__ import annotations

import abc
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from .closest import closest

FloatArray = npt.NDArray[np.float64]


def clamp_s(s: float) -> float:
    """Clamp a scalar s to [0, 1]; raise ValueError for NaN."""
    if s != s:
        raise ValueError("s must not be NaN")
    return 0.0 if s < 0.0 else (1.0 if s > 1.0 else float(s))


def clamp_s_array(s: Any) -> FloatArray:
    """Flatten ``s`` to (N,) float64 and clamp to [0, 1]; ValueError for NaN."""
    a = np.asarray(s, dtype=np.float64).reshape(-1)
    if np.isnan(a).any():
        raise ValueError("s must not contain NaN")
    return np.clip(a, 0.0, 1.0)


class Path(abc.ABC):
    """A 3D curve r_p(s), s ∈ [0, 1] normalised arc length, positions in metres.

    Instances are immutable (attribute assignment after construction raises
    AttributeError; array attributes are read-only).
    """

    kind: ClassVar[str] = ""
    name: str
    _frozen: bool = False

    # ------------------------------------------------------------ immutability
    def _freeze(self) -> None:
        object.__setattr__(self, "_frozen", True)

    def __setattr__(self, key: str, value: Any) -> None:
        if self._frozen:
            raise AttributeError(f"{type(self).__name__} is immutable")
        object.__setattr__(self, key, value)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Path):
            return NotImplemented
        return self.to_spec() == other.to_spec()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r}, length={self.length:.6g})"

    # ---------------------------------------------------------------- abstract
    @property
    @abc.abstractmethod
    def length(self) -> float:
        """Total arc length L [m]."""

    @abc.abstractmethod
    def position(self, s: float) -> FloatArray:
        """(3,) point r_p(s) [m]."""

    @abc.abstractmethod
    def tangent(self, s: float) -> FloatArray:
        """(3,) unit tangent t(s)."""

    @abc.abstractmethod
    def frame_at(self, s: float) -> tuple[FloatArray, FloatArray]:
        """(r (3,), R (3, 3)) with R's columns t, n, b (right-handed)."""

    def frame_into(self, s: float, r_out: FloatArray, R_out: FloatArray) -> None:
        """:meth:`frame_at` written into r_out (3,) and R_out (3, 3), for per-tick callers
        that keep their own buffers (closed-form paths override it to allocate nothing)."""
        r, R = self.frame_at(s)
        r_out[:] = r
        R_out[:] = R

    @abc.abstractmethod
    def curvature(self, s: float) -> float:
        """Curvature κ(s) [1/m]."""

    @abc.abstractmethod
    def positions(self, s: Any) -> FloatArray:
        """(N, 3) points for s (N,) (input is flattened and clamped)."""

    @abc.abstractmethod
    def frames(self, s: Any) -> FloatArray:
        """(N, 3, 3) frames (columns t, n, b) for s (N,)."""

    @abc.abstractmethod
    def _derivatives(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(r, dr/ds, d²r/ds²), each (N, 3), for clamped s (N,)."""

    @abc.abstractmethod
    def _params(self) -> dict[str, Any]:
        """Constructor parameters as JSON-compatible values (the file params)."""

    @abc.abstractmethod
    def _coarse_s(self) -> FloatArray:
        """(M,) increasing s samples (0 and 1 included) dense enough that the
        chord polyline resolves the curve for the closest-point search."""

    # ---------------------------------------------------------------- concrete
    def to_spec(self) -> dict[str, Any]:
        """The path-file document (format "guidesim-path", version 1)."""
        return {
            "format": "guidesim-path",
            "version": 1,
            "name": self.name,
            "type": self.kind,
            "params": self._params(),
        }

    def sample(self, n: int) -> FloatArray:
        """(n, 3) positions at n evenly spaced s in [0, 1] (n >= 1)."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"n must be a positive integer (got {n!r})")
        if n == 1:
            return self.positions(np.zeros(1))
        return self.positions(np.linspace(0.0, 1.0, int(n)))

    def tangents(self, s: Any) -> FloatArray:
        """(N, 3) unit tangents for s (N,)."""
        _, r1, _ = self._derivatives(clamp_s_array(s))
        return r1 / np.linalg.norm(r1, axis=1)[:, None]

    def distance_to(self, points: Any) -> FloatArray:
        """(N,) shortest distance [m] from each point (N, 3) to the curve,
        minimised over s ∈ [0, 1] (paper eq. 23)."""
        return self._closest(points)[1]

    def closest_s(self, points: Any) -> FloatArray:
        """(N,) the s ∈ [0, 1] of the closest curve point for each point (N, 3)."""
        return self._closest(points)[0]

    def _closest(self, points: Any) -> tuple[FloatArray, FloatArray]:
        """(s (N,), distance (N,)) via :func:`paths.closest.closest`."""
        p = np.asarray(points, dtype=np.float64)
        if p.ndim == 1:
            p = p.reshape(1, -1)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"points must have shape (N, 3) (got {p.shape})")
        if not np.all(np.isfinite(p)):
            raise ValueError("points must be finite")
        return closest(self, p)
