"""Circle (or circular arc of ``turns`` turns) in the plane ⟂ ``normal``."""

from __future__ import annotations

from typing import Any

from ._validate import FloatArray
from .helix import _Coil


class Circle(_Coil):
    """r(s) = c + R (cos φ e1 + sin φ e2), φ = start_angle + 2π turns s.

    (e1, e2) is the in-plane basis of :func:`paths.frames.plane_basis` (for
    normal = +z: e1 = +x, e2 = +y), so the motion is counter-clockwise about
    ``normal``. L = 2π R turns [m]. Frenet frame in closed form: n points to
    the centre, b = ``normal`` (unit), κ = 1/R. ``turns`` may be fractional
    (an arc) or > 1 (the circle is traversed repeatedly).
    """

    kind = "circle"

    def __init__(
        self,
        center: Any,
        radius: float,
        normal: Any = (0.0, 0.0, 1.0),
        start_angle: float = 0.0,
        turns: float = 1.0,
        *,
        name: str | None = None,
    ) -> None:
        self._setup(center, radius, turns, 0.0, start_angle, normal, "normal", name)
        self._freeze()

    def _params(self) -> dict[str, Any]:
        return {
            "center": self.center.tolist(),
            "radius": self.radius,
            "normal": self._axis_in.tolist(),
            "start_angle": self.start_angle,
            "turns": self.turns,
        }

    @property
    def normal(self) -> FloatArray:
        """(3,) unit plane normal (= binormal)."""
        return self._a
